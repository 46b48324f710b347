//! The roller profile and the laminae of ISO/TS 16281 (docs/references.md §28).
//!
//! Each roller–raceway contact is cut into n_s laminae of length L_we/n_s along the contact
//! line. Lamina k, centred at x_k (measured along the contact line from its middle, positive
//! towards increasing bearing-axial coordinate), is a Palmgren spring of the contact's
//! stiffness shared out by length, k_s = K/n_s, squeezed by the contact's approach less the
//! roller's profile drop P_k and the misalignment's linear part:
//!
//! ```text
//! q_k = k_s · (δ_c − ψ_c x_k − P_k)₊^(10/9)
//! ```
//!
//! with δ_c the contact's approach at the roller centre and ψ_c its share of the misalignment.
//! Inner and outer contact each take half the raceways' misalignment (the roller aligns itself
//! between them, as the standard's combined-approach form δ − ψ x − 2P implies). The drops are
//! measured from the highest lamina, so that a roller starts to carry load at zero approach;
//! the sampled reference profile's two central laminae sit 0.013 µm below its crown, which
//! this moves into the approach (a 0.03 µm clearance change for the shipped bearing).

use super::geometry::BearingGeometry;
use crate::config::{ProfileShape, RollerProfileSpec};
use crate::cpu::{F64x4, Isa};
use crate::memo::Memo;
use std::convert::Infallible;
use std::sync::Arc;

/// ISO/TS 16281's reference crown coefficient for tapered rollers, in P = k D_we ln(…).
pub const ISO_REFERENCE_TAPERED: f64 = 0.00045;

/// The laminae of one roller–raceway contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Laminae {
    /// Lamina centres x_k along the contact line, m (−L/2 < x < L/2, increasing).
    pub x: Vec<f64>,
    /// Profile drop P_k of each lamina below the highest one, m.
    pub drop: Vec<f64>,
    /// Stress-riser factors f_k (1 without them).
    pub riser: Vec<f64>,
    /// Stiffness of one lamina of one contact, N/m^(10/9): K/n_s.
    pub k_lamina: f64,
    /// The profile as given, for reports.
    pub spec: RollerProfileSpec,
}

impl Laminae {
    pub fn new(g: &BearingGeometry, spec: &RollerProfileSpec) -> Self {
        let n = spec.laminae as usize;
        let l = g.roller_length;
        let x: Vec<f64> = (0..n)
            .map(|k| (k as f64 + 0.5 - 0.5 * n as f64) * l / n as f64)
            .collect();
        let raw: Vec<f64> = x
            .iter()
            .map(|&x| profile_drop(spec, g.roller_diameter, l, x))
            .collect();
        let lowest = raw.iter().copied().fold(f64::INFINITY, f64::min);
        let riser = (1..=n)
            .map(|k| {
                if spec.stress_risers {
                    stress_riser(k, n)
                } else {
                    1.0
                }
            })
            .collect();
        Laminae {
            drop: raw.iter().map(|p| p - lowest).collect(),
            x,
            riser,
            k_lamina: g.contact_stiffness() / n as f64,
            spec: *spec,
        }
    }

    /// Number of laminae n_s.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Whether the profile is straight (every drop 0): the contact law is Palmgren's.
    pub fn is_straight(&self) -> bool {
        self.drop.iter().all(|&p| p == 0.0)
    }

    /// Lamina loads for contact approach `delta` (m) and misalignment share `psi` (rad) into
    /// `out` (n_s entries); returns their sum, the contact load (N).
    pub fn loads(&self, delta: f64, psi: f64, out: &mut [f64]) -> f64 {
        let mut sum = 0.0;
        for ((q, &x), &p) in out.iter_mut().zip(&self.x).zip(&self.drop) {
            let d = delta - psi * x - p;
            *q = if d > 0.0 {
                self.k_lamina * d * d.powf(1.0 / 9.0)
            } else {
                0.0
            };
            sum += *q;
        }
        sum
    }

    /// Contact load and its derivative with respect to the approach at (`delta`, `psi`).
    fn load_and_slope(&self, delta: f64, psi: f64) -> (f64, f64) {
        let (mut q, mut dq) = (0.0, 0.0);
        for (&x, &p) in self.x.iter().zip(&self.drop) {
            let d = delta - psi * x - p;
            if d > 0.0 {
                let r = d.powf(1.0 / 9.0);
                q += d * r;
                dq += r;
            }
        }
        (self.k_lamina * q, self.k_lamina * (10.0 / 9.0) * dq)
    }

    /// The approach at which the contact carries `load` (N, ≥ 0) with misalignment share
    /// `psi`: the one root of the increasing, convex load–approach relation, by Newton from
    /// above (which cannot overshoot a convex increasing function) with a bisection guard.
    /// Exact to 1e-13 of the approach.
    pub fn approach_for_load(&self, load: f64, psi: f64) -> f64 {
        // Below `lo` no lamina touches; at `lo` + the straight roller's approach for the whole
        // load on the first touching lamina, the load is exceeded.
        let lo = self
            .x
            .iter()
            .zip(&self.drop)
            .map(|(&x, &p)| p + psi * x)
            .fold(f64::INFINITY, f64::min);
        if load.is_nan() || load <= 0.0 {
            return lo;
        }
        let mut hi = lo + (load / self.k_lamina).powf(0.9);
        let mut lo = lo;
        let mut d = hi;
        for _ in 0..200 {
            let (q, dq) = self.load_and_slope(d, psi);
            let h = q - load;
            if h > 0.0 {
                hi = d;
            } else {
                lo = d;
            }
            let mut next = if dq > 0.0 {
                d - h / dq
            } else {
                0.5 * (lo + hi)
            };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let step = (next - d).abs();
            d = next;
            if step <= 1e-13 * d.abs() || hi - lo <= 1e-13 * hi.abs() {
                break;
            }
        }
        d
    }

    /// Number of laminae with load in a distribution.
    pub fn loaded(loads: &[f64]) -> usize {
        loads.iter().filter(|&&q| q > 0.0).count()
    }
}

/// Profile drop at x (m) of a roller of mean diameter `d_we` and effective length `l` (m).
fn profile_drop(spec: &RollerProfileSpec, d_we: f64, l: f64, x: f64) -> f64 {
    let xi2 = (2.0 * x / l).powi(2);
    match spec.shape {
        ProfileShape::IsoReference => ISO_REFERENCE_TAPERED * d_we * (1.0 / (1.0 - xi2)).ln(),
        ProfileShape::Logarithmic => {
            spec.log_coefficient.unwrap_or(ISO_REFERENCE_TAPERED) * d_we * (1.0 / (1.0 - xi2)).ln()
        }
        ProfileShape::Circular => spec.crown_drop_um.unwrap_or(0.0) * 1e-6 * xi2,
        ProfileShape::Straight => 0.0,
    }
}

/// ISO/TS 16281's stress-riser factor of lamina k (1-based) of n:
/// f_k = 1 − 0.01 / ln(1.985 |(2k − n − 1)/(2n − 2)|). 2.328 at the end laminae of 30, 1.13 at
/// the next, 1.003 in the middle: the edge-stress concentration that a lamina spring does not
/// resolve. For odd n the middle lamina's argument is 0: the factor's limit there, 1.
pub fn stress_riser(k: usize, n: usize) -> f64 {
    let a = (1.985 * ((2.0 * k as f64 - n as f64 - 1.0) / (2.0 * n as f64 - 2.0)).abs()).ln();
    if a.is_finite() {
        1.0 - 0.01 / a
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    fn laminae(spec: RollerProfileSpec) -> Laminae {
        let b = config::load::<config::BearingSpec>("bearing", "tbu-130x240x160").unwrap();
        Laminae::new(&BearingGeometry::from_spec(&b.value), &spec)
    }

    #[test]
    fn straight_laminae_add_up_to_palmgren() {
        // A straight, aligned contact: n_s springs of K/n_s each at the same approach are one
        // Palmgren contact, Q = K δ^(10/9) (to rounding, 1e-12).
        let spec = RollerProfileSpec {
            shape: ProfileShape::Straight,
            ..Default::default()
        };
        let l = laminae(spec);
        let mut q = vec![0.0; l.n()];
        let delta = 5e-6;
        let sum = l.loads(delta, 0.0, &mut q);
        let k = l.k_lamina * l.n() as f64;
        assert!((sum / (k * delta.powf(10.0 / 9.0)) - 1.0).abs() < 1e-12);
        assert!(l.is_straight());
    }

    #[test]
    fn approach_for_load_inverts_the_lamina_law() {
        let l = laminae(RollerProfileSpec::default());
        let mut q = vec![0.0; l.n()];
        for &(load, psi) in &[(10.0, 0.0), (7300.0, 0.0), (7300.0, 2e-4), (60e3, -5e-4)] {
            let d = l.approach_for_load(load, psi);
            let sum = l.loads(d, psi, &mut q);
            assert!((sum / load - 1.0).abs() < 1e-11, "{load} {psi}: {sum}");
        }
    }

    #[test]
    fn stress_risers_are_the_standards_values() {
        // Hand values of f_k = 1 − 0.01/ln(1.985 |(2k−n−1)/(2n−2)|) for n = 30.
        assert!((stress_riser(1, 30) - 2.32833).abs() < 1e-5);
        assert!((stress_riser(2, 30) - 1.12660).abs() < 1e-5);
        assert!((stress_riser(15, 30) - 1.00296).abs() < 1e-5);
        assert_eq!(stress_riser(30, 30), stress_riser(1, 30));
        assert_eq!(stress_riser(6, 11), 1.0);
    }

    #[test]
    fn a_shared_law_is_the_law_built_once() {
        let l = laminae(RollerProfileSpec::default());
        let k = l.k_lamina * l.n() as f64;
        let (a, b) = (ProfileLaw::shared(&l, k), ProfileLaw::shared(&l, k));
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(*a, ProfileLaw::new(&l, k).unwrap());
        // Another stiffness: another law.
        let c = ProfileLaw::shared(&l, 2.0 * k).unwrap();
        assert_eq!(*c, ProfileLaw::new(&l, 2.0 * k).unwrap());
        assert_ne!(*a, *c);
    }

    #[test]
    fn tabulated_law_follows_the_lamina_law() {
        // The dynamics' tabulated law against the lamina law: relative approach error below
        // 1e-3 everywhere (measured on 16× the table's resolution, up to 400 MN).
        let l = laminae(RollerProfileSpec::default());
        let k = l.k_lamina * l.n() as f64;
        let law = ProfileLaw::new(&l, k).unwrap();
        // 1e-3 everywhere; the largest, 5.7e-4, is at 36 N, where the second pair of
        // laminae starts to touch (the law's slope jumps there in all but value).
        let error = law.fit_error(&l, k);
        assert!(error < 1e-3, "{error}");
        // Slope by central difference at a few loads.
        for s in [0.3, 0.7, 1.0, 1.6, 3.0] {
            let u = s * law.u0();
            let e = 1e-6 * u;
            let fd = (law.approach(u + e).0 - law.approach(u - e).0) / (2.0 * e);
            assert!((law.approach(u).1 / fd - 1.0).abs() < 1e-4, "{s}");
        }
        assert!(ProfileLaw::new(
            &laminae(RollerProfileSpec {
                shape: ProfileShape::Straight,
                ..Default::default()
            }),
            k
        )
        .is_none());
    }

    #[test]
    fn reference_crown_leaves_the_roller_ends_free_at_the_papers_peak_load() {
        // 7.3 kN on one contact of the shipped roller: 22 of 30 laminae touch (the golden
        // data's most loaded roller, tests/golden/laminae).
        let l = laminae(RollerProfileSpec::default());
        let mut q = vec![0.0; l.n()];
        let d = l.approach_for_load(7255.0, 0.0);
        l.loads(d, 0.0, &mut q);
        assert_eq!(Laminae::loaded(&q), 22);
        assert_eq!(q[0], 0.0);
    }
}

/// The aligned load–approach law of one contact from its laminae, tabulated for the time
/// stepping: approach A(u) = u⁹ H(u/u₀) at load Q = K u¹⁰ (u = (Q/K)^(1/10), K the contact's
/// Palmgren stiffness, so H ≡ 1 is the straight roller). u₀⁹ is the profile's mean drop, the
/// approach the crown adds once the whole length carries load. H is a cubic Hermite table on
/// a uniform grid of s = u/u₀ with the exact values and slopes of the lamina law at its nodes;
/// beyond the table the crown's extra approach stays at its last value (A = u⁹ + E, within
/// 0.1 % of the lamina law there). The dynamics and the life's lamina loads thus describe one
/// roller; the table's largest error against the lamina law is [`ProfileLaw::fit_error`].
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileLaw {
    u0: f64,
    inv_u0: f64,
    inv_step: f64,
    /// Per interval [s_i, s_i+1): the cubic H = c0 + c1 t + c2 t² + c3 t³ in t = (s − s_i)·inv_step,
    /// from the Hermite data (exact values and slopes of the lamina law at the nodes).
    cubic: Vec<[f64; 4]>,
    /// The crown's extra approach A − u⁹ at the table's end, m.
    tail: f64,
}

/// Laws kept by [`ProfileLaw::shared`] (40 kB each).
pub const SHARED_LAWS: usize = 16;

/// Table end in s = u/u₀ and nodes per unit of s.
const TABLE_S_MAX: f64 = 2.5;
const TABLE_NODES_PER_S: f64 = 512.0;

impl ProfileLaw {
    /// The law of `laminae` with contact stiffness `k` (N/m^(10/9)); None for a straight
    /// profile (Palmgren's law, H ≡ 1).
    pub fn new(laminae: &Laminae, k: f64) -> Option<Self> {
        if laminae.is_straight() {
            return None;
        }
        let mean_drop = laminae.drop.iter().sum::<f64>() / laminae.n() as f64;
        let u0 = mean_drop.powf(1.0 / 9.0);
        let nodes = (TABLE_S_MAX * TABLE_NODES_PER_S).round() as usize + 1;
        let step = 1.0 / TABLE_NODES_PER_S;
        let data: Vec<(f64, f64)> = (0..nodes)
            .map(|i| exact_h(laminae, k, u0, i as f64 * step))
            .collect();
        // Hermite on each interval, as a cubic in t ∈ [0, 1): slopes scaled by the step.
        let cubic = data
            .windows(2)
            .map(|w| {
                let ((h0, d0), (h1, d1)) = (w[0], w[1]);
                let (m0, m1) = (d0 * step, d1 * step);
                [
                    h0,
                    m0,
                    3.0 * (h1 - h0) - 2.0 * m0 - m1,
                    2.0 * (h0 - h1) + m0 + m1,
                ]
            })
            .collect();
        let s_max = (nodes - 1) as f64 * step;
        let u_end = s_max * u0;
        Some(ProfileLaw {
            u0,
            inv_u0: 1.0 / u0,
            inv_step: TABLE_NODES_PER_S,
            cubic,
            tail: u_end.powi(9) * (data[nodes - 1].0 - 1.0),
        })
    }

    /// [`Self::new`], shared: the law of the same laminae and stiffness built once per
    /// process (every condition of a route builds its bearing's law twice, for the dynamics
    /// and for the life, about 6 ms each), keyed by the exact inputs ([`crate::memo`]); the
    /// last [`SHARED_LAWS`] laws are kept.
    pub fn shared(laminae: &Laminae, k: f64) -> Option<Arc<Self>> {
        static LAWS: Memo<Option<Arc<ProfileLaw>>> = Memo::new(SHARED_LAWS, |_| 1);
        let key = format!("{laminae:?} {}", k.to_bits());
        let Ok(law) = LAWS.get_or_make(key, || {
            Ok::<_, Infallible>(Self::new(laminae, k).map(Arc::new))
        });
        law
    }

    /// Approach A(u) and its slope dA/du.
    #[inline(always)]
    pub fn approach(&self, u: f64) -> (f64, f64) {
        let u2 = u * u;
        let u4 = u2 * u2;
        let u8 = u4 * u4;
        let u9 = u8 * u;
        let x = u * self.inv_u0 * self.inv_step;
        if x.is_nan() || x >= self.cubic.len() as f64 {
            return (u9 + self.tail, 9.0 * u8);
        }
        // x ≥ 0 for u ≥ 0; a negative u (never passed) would land in the first interval.
        let i = x as usize;
        let t = x - i as f64;
        let [c0, c1, c2, c3] = self.cubic[i];
        let h = ((c3 * t + c2) * t + c1) * t + c0;
        let dh_dt = (3.0 * c3 * t + 2.0 * c2) * t + c1;
        (
            u9 * h,
            9.0 * u8 * h + u9 * dh_dt * self.inv_step * self.inv_u0,
        )
    }

    /// [`Self::approach`] of four u at once, lane by lane the scalar operations in their order
    /// (so each lane's bits are the scalar's): the table rows looked up per lane and
    /// transposed, the cubic evaluated on the lanes, the tail selected where u is past the
    /// table (or NaN).
    #[inline(always)]
    pub fn approach_lanes<I: Isa>(&self, isa: I, u: I::F64x4) -> (I::F64x4, I::F64x4) {
        let u2 = u * u;
        let u4 = u2 * u2;
        let u8 = u4 * u4;
        let u9 = u8 * u;
        let (inv_u0, inv_step) = (isa.splat(self.inv_u0), isa.splat(self.inv_step));
        let x = u * inv_u0 * inv_step;
        // x < len, false for NaN: the scalar's `x.is_nan() || x >= len` is the tail.
        let in_table = isa.splat(self.cubic.len() as f64).gt(x);
        let x = in_table.select(x, isa.splat(0.0));
        let lanes = x.to_array();
        // As the scalar `x as usize`: x ≥ 0 truncated (a negative x, never passed, gives row 0).
        let row = |l: usize| &self.cubic[lanes[l] as usize];
        let [c0, c1, c2, c3] = isa.columns([row(0), row(1), row(2), row(3)]);
        let t = x - x.trunc();
        let h = ((c3 * t + c2) * t + c1) * t + c0;
        let dh_dt = (isa.splat(3.0) * c3 * t + isa.splat(2.0) * c2) * t + c1;
        let nine_u8 = isa.splat(9.0) * u8;
        let table = (u9 * h, nine_u8 * h + u9 * dh_dt * inv_step * inv_u0);
        let tail = (u9 + isa.splat(self.tail), nine_u8);
        (
            in_table.select(table.0, tail.0),
            in_table.select(table.1, tail.1),
        )
    }

    /// The profile's approach scale u₀ (u₀⁹ = the mean crown drop, m).
    pub fn u0(&self) -> f64 {
        self.u0
    }

    /// Largest relative approach error of the table against the lamina law of `laminae`
    /// (stiffness `k`), on a grid 16 times finer than the table's and past its end up to
    /// s = 4: the fit error the reports state (about 0.2 s to measure).
    pub fn fit_error(&self, laminae: &Laminae, k: f64) -> f64 {
        let fine = (4.0 * TABLE_NODES_PER_S * 16.0) as usize;
        (1..=fine)
            .map(|i| {
                let s = i as f64 / (TABLE_NODES_PER_S * 16.0);
                let u = s * self.u0;
                let exact = laminae.approach_for_load(k * u.powi(10), 0.0);
                (self.approach(u).0 / exact - 1.0).abs()
            })
            .fold(0.0, f64::max)
    }
}

/// H(s) = A/u⁹ and dH/ds of the lamina law at s = u/u₀.
fn exact_h(laminae: &Laminae, k: f64, u0: f64, s: f64) -> (f64, f64) {
    if s == 0.0 {
        // Only the laminae without drop touch: δ = (Q/(m k_s))^0.9 = (n/m)^0.9 u⁹, flat in s.
        let m = laminae.drop.iter().filter(|&&p| p == 0.0).count() as f64;
        return ((laminae.n() as f64 / m).powf(0.9), 0.0);
    }
    let u = s * u0;
    let q = k * u.powi(10);
    let delta = laminae.approach_for_load(q, 0.0);
    let (_, dq_ddelta) = laminae.load_and_slope(delta, 0.0);
    let da_du = 10.0 * k * u.powi(9) / dq_ddelta;
    let u9 = u.powi(9);
    let h = delta / u9;
    (h, u0 * (da_du - 9.0 * u.powi(8) * h) / u9)
}
