//! The raceway method of ISO/TS 16281 on laminae (docs/references.md §3, §28): every roller's
//! contact with each raceway cut into n_s laminae along its length, the lamina loads from the
//! contact's approach, the roller profile and the raceways' misalignment, and the life from the
//! lamina loads with the lamina capacities and stress-riser factors.
//!
//! - Contact approach: from the roller's load by the contact law the dynamics uses (the
//!   profile's, [`crate::bearing::profile::ProfileLaw`]; Palmgren's for a straight roller), so
//!   the aligned laminae carry exactly the roller's load.
//! - Lamina approach: d_k = δ_c + (ψ/2) x_k − P_k, ψ the misalignment of the raceways along the
//!   roller (the ring tilt's component on the roller's radial direction), half to each
//!   contact; lamina load q_k = k_s d_k^(10/9).
//! - Lamina capacities q_c = Q_c (1/n_s)^(7/9), Q_c the raceway ratings of
//!   [`super::RacewayRatings`] with λν = 0.83 divided out, as the standard does once the laminae
//!   and the stress risers carry the edge effects.
//! - Equivalent lamina loads: the rotating inner ring meets every roller,
//!   q_ei,k = (Σ_t w (1/Z) Σ_j (f_k q_jk)^4 / Σ w)^(1/4); each outer-raceway position p keeps its
//!   own history, q_ee,pk = (Σ_t w (f_k q_pk)^4.5 / Σ w)^(1/4.5).
//! - Life of a row: L = [Σ_k (q_ei,k/q_ci)^(9/2) + Σ_p (1/Z) Σ_k (q_ee,pk/q_ce)^(9/2)]^(−8/9);
//!   rows combine with the Weibull slope 9/8.
//!
//! - Peak pressure: the accumulator also keeps each lamina's largest approach per row and
//!   raceway, so that the reports' peak contact stress is the Hertz pressure of the most loaded
//!   lamina (its load times its stress-riser factor), not of the roller load spread evenly.
//!
//! The accumulator keeps, per lamina, the time sums of d^(40/9) (inner, for q^4) and d^5
//! (outer, q^4.5 = k_s^4.5 d^5) in µm; the constant factors (f_k k_s)^m are applied once, in
//! [`RacewayAccumulator::life`]. A sample costs one tenth root per contact and, per lamina, a
//! ninth root (inner) or four multiplications (outer); nothing is allocated.

use super::raceway::{combine, RacewayRatings, WEIBULL_SLOPE};
use crate::bearing::profile::{Laminae, ProfileLaw};
use crate::bearing::{BearingGeometry, Raceway};
use crate::config::{ProfileShape, RollerProfileSpec};
#[cfg(target_arch = "x86_64")]
use crate::cpu::Avx;
use crate::cpu::{F64x4, Isa, Portable};
use std::sync::Arc;

/// What the lamina accumulation needs of a bearing, built once per bearing.
#[derive(Debug, Clone)]
pub struct LaminaModel {
    pub laminae: Laminae,
    law: Option<Arc<ProfileLaw>>,
    /// Palmgren stiffness K of one contact, N/m^(10/9).
    k: f64,
    /// Half the lamina centres, µm (the contact's share of the misalignment times x).
    half_x_um: Vec<f64>,
    drop_um: Vec<f64>,
    /// Stiffness of one lamina k_s, N/µm^(10/9).
    k_s: f64,
    /// Per lamina (f_k k_s)^4 and (f_k k_s)^4.5 with k_s in N/µm^(10/9).
    factor4: Vec<f64>,
    factor45: Vec<f64>,
}

impl LaminaModel {
    pub fn new(g: &BearingGeometry) -> Self {
        let laminae = Laminae::new(g, &g.profile);
        let k = g.contact_stiffness();
        let law = ProfileLaw::shared(&laminae, k);
        // k_s in N/µm^(10/9): N/m^(10/9) × (1e-6)^(10/9).
        let k_s = laminae.k_lamina * 1e-6f64.powf(10.0 / 9.0);
        let factor = |f: f64, m: f64| (f * k_s).powf(m);
        LaminaModel {
            half_x_um: laminae.x.iter().map(|x| 0.5 * x * 1e6).collect(),
            drop_um: laminae.drop.iter().map(|p| p * 1e6).collect(),
            factor4: laminae.riser.iter().map(|&f| factor(f, 4.0)).collect(),
            factor45: laminae.riser.iter().map(|&f| factor(f, 4.5)).collect(),
            laminae,
            law,
            k,
            k_s,
        }
    }

    pub fn n(&self) -> usize {
        self.laminae.n()
    }

    /// Approach of a contact that carries `load` (N), µm: the inverse of the contact law.
    #[inline(always)]
    pub fn approach_um(&self, load: f64) -> f64 {
        if load.is_nan() || load <= 0.0 {
            return 0.0;
        }
        let u = tenth_root(load / self.k);
        let a = match &self.law {
            Some(p) => p.approach(u).0,
            None => u.powi(9),
        };
        a * 1e6
    }

    /// [`Self::approach_um`] of four loads, lane by lane the scalar's operations in their order
    /// (so each lane's bits are the scalar's; test
    /// `four_lane_approach_equals_the_scalar_one_to_the_bit`). The scalar is one long chain of
    /// dependent multiplies and three divisions per contact; four contacts side by side keep
    /// the core busy.
    #[inline(always)]
    fn approach_um_lanes<I: Isa>(&self, isa: I, load: [f64; 4]) -> [f64; 4] {
        let loaded = load.map(|q| q > 0.0);
        let x = std::array::from_fn(|l| if loaded[l] { load[l] } else { self.k });
        let u = tenth_root_lanes(isa, isa.load(x) / isa.splat(self.k));
        let a = match &self.law {
            Some(p) => p.approach_lanes(isa, u).0,
            None => {
                let u2 = u * u;
                let u4 = u2 * u2;
                u * (u4 * u4)
            }
        };
        let d = (a * isa.splat(1e6)).to_array();
        std::array::from_fn(|l| if loaded[l] { d[l] } else { 0.0 })
    }

    /// Lamina loads (N) of a contact carrying `load` with raceway misalignment `slope` (rad)
    /// along it, into `out`.
    pub fn lamina_loads(&self, load: f64, slope: f64, out: &mut [f64]) {
        if load.is_nan() || load <= 0.0 {
            out.iter_mut().for_each(|q| *q = 0.0);
            return;
        }
        let (d0, k_s) = (self.approach_um(load), self.k_s);
        for (k, q) in out.iter_mut().enumerate() {
            let d = (d0 + slope * self.half_x_um[k] - self.drop_um[k]).max(0.0);
            *q = k_s * d * ninth_root(d);
        }
    }

    /// The largest stress-riser-weighted lamina load max_k f_k q_k (N) of a contact carrying
    /// `load` with misalignment `slope`, and that lamina's index: the load behind the contact's
    /// peak pressure.
    pub fn peak_lamina_load(&self, load: f64, slope: f64) -> (f64, usize) {
        let mut q = vec![0.0; self.n()];
        self.lamina_loads(load, slope, &mut q);
        q.iter()
            .zip(&self.laminae.riser)
            .map(|(q, f)| q * f)
            .enumerate()
            .fold(
                (0.0, 0),
                |best, (k, v)| if v > best.0 { (v, k) } else { best },
            )
    }

    /// The stress-riser-weighted load f_k k_s d^(10/9) (N) of lamina `k` at approach `d_um`.
    fn riser_load(&self, k: usize, d_um: f64) -> f64 {
        self.laminae.riser[k] * self.k_s * d_um * ninth_root(d_um)
    }

    /// Peak Hertz pressure (Pa) on `raceway` of an aligned roller carrying `load` (N): that of
    /// its most loaded lamina, stress riser included.
    pub fn aligned_peak_pressure(&self, g: &BearingGeometry, load: f64, raceway: Raceway) -> f64 {
        let (q_k, _) = self.peak_lamina_load(load, 0.0);
        g.lamina_contact_stress(q_k, self.n(), raceway).p0
    }

    /// Adds `weight` · d_k^(40/9) of a contact at centre approach `d0` (µm) to `acc` (n
    /// entries), the inner ring's q^4, and raises `peak` (n entries) to the laminae's
    /// approaches.
    #[inline(always)]
    fn add_inner(&self, d0: f64, slope: f64, weight: f64, acc: &mut [f64], peak: &mut [f64]) {
        self.add_contact(d0, slope, weight, acc, peak, |d, w| {
            let r = ninth_root(d);
            let (d2, r2) = (d * d, r * r);
            w * (d2 * d2) * (r2 * r2)
        });
    }

    /// Adds `weight` · d_k^5 of a contact at centre approach `d0` (µm) to `acc` (n entries),
    /// the outer ring's q^4.5, and raises `peak` (n entries) to the laminae's approaches.
    #[inline(always)]
    fn add_outer(&self, d0: f64, slope: f64, weight: f64, acc: &mut [f64], peak: &mut [f64]) {
        self.add_contact(d0, slope, weight, acc, peak, |d, w| {
            let d2 = d * d;
            w * d2 * d2 * d
        });
    }

    /// Adds `term(d_k, weight)` over the laminae of a loaded contact at centre approach `d0`
    /// (µm, [`Self::approach_um`] of its load) with misalignment `slope` to `acc`, and keeps in
    /// `peak` the largest approach d_k met.
    #[inline(always)]
    fn add_contact(
        &self,
        d0: f64,
        slope: f64,
        weight: f64,
        acc: &mut [f64],
        peak: &mut [f64],
        term: impl Fn(f64, f64) -> f64,
    ) {
        let (a, b) = self.touching(d0, slope);
        let (hx, dp) = (&self.half_x_um[a..b], &self.drop_um[a..b]);
        let (acc, peak) = (&mut acc[a..b], &mut peak[a..b]);
        for k in 0..b - a {
            let d = (d0 + slope * hx[k] - dp[k]).max(0.0);
            acc[k] += term(d, weight);
            peak[k] = peak[k].max(d);
        }
    }

    /// The laminae a..b outside which no lamina touches at centre approach `d0` (µm) and
    /// misalignment `slope`: the outermost laminae with a positive approach and everything
    /// between. The ones outside would add exactly 0 to the sums and leave the peaks as they
    /// are, so skipping them changes no bit; a lightly loaded crowned roller touches on a few
    /// central laminae only.
    #[inline(always)]
    fn touching(&self, d0: f64, slope: f64) -> (usize, usize) {
        let n = self.n();
        let d = |k: usize| d0 + slope * self.half_x_um[k] - self.drop_um[k];
        let a = (0..n).find(|&k| d(k) > 0.0).unwrap_or(n);
        let b = (a..n).rev().find(|&k| d(k) > 0.0).map_or(a, |k| k + 1);
        (a, b)
    }
}

/// The raceway method in words, for reports: laminae, profile, stress risers, tilt.
pub fn raceway_method_name(p: &RollerProfileSpec) -> String {
    let profile = match p.shape {
        ProfileShape::IsoReference => {
            "the ISO/TS 16281 reference profile P = 0.00045 D_we ln(1/(1 − (2x/L_we)²))".to_string()
        }
        ProfileShape::Logarithmic => format!(
            "a logarithmic crown P = {} D_we ln(1/(1 − (2x/L_we)²))",
            p.log_coefficient.unwrap_or(0.0)
        ),
        ProfileShape::Circular => format!(
            "a circular crown of {} µm drop at the roller ends",
            p.crown_drop_um.unwrap_or(0.0)
        ),
        ProfileShape::Straight => "straight rollers (no crown)".to_string(),
    };
    format!(
        "ISO/TS 16281 raceway method on laminae: {} laminae per roller–raceway contact, {profile}, \
         stress-riser factors {}, the ring tilt of the dynamics as a linear approach along each \
         roller, λν divided out of the raceway ratings",
        p.laminae,
        if p.stress_risers { "on" } else { "off" }
    )
}

/// x^(1/9) for normal x > 0 (three Halley steps from an exponent-field estimate); for x = 0 a value below 1e-30, which the
/// callers multiply by x.
#[inline(always)]
pub fn ninth_root(x: f64) -> f64 {
    halley_root::<9>(x)
}

/// x^(1/10) for normal x > 0 (three Halley steps from an exponent-field estimate).
#[inline(always)]
pub fn tenth_root(x: f64) -> f64 {
    halley_root::<10>(x)
}

/// [`tenth_root`] of four x, lane by lane its operations in their order: the estimate per lane,
/// the Halley steps on the lanes (v¹⁰ as `powi` forms it, v² v⁸).
#[inline(always)]
fn tenth_root_lanes<I: Isa>(isa: I, x: I::F64x4) -> I::F64x4 {
    let mut v = isa.load(x.to_array().map(root_estimate::<10>));
    let (lo, hi) = (isa.splat(9.0), isa.splat(11.0));
    for _ in 0..3 {
        let v2 = v * v;
        let v4 = v2 * v2;
        let vp = v2 * (v4 * v4);
        v = v * ((lo * vp + hi * x) / (hi * vp + lo * x));
    }
    v
}

/// The exponent-field estimate of x^(1/P) (within 6 % for normal x > 0): the bits' offset
/// from 1.0 divided by P.
#[inline(always)]
fn root_estimate<const P: i32>(x: f64) -> f64 {
    const ONE: i64 = 0x3ff0_0000_0000_0000;
    let bits = x.to_bits() as i64;
    f64::from_bits(((bits - ONE) / P as i64 + ONE) as u64)
}

/// x^(1/P) for normal x > 0: an exponent-field estimate (within 6 %) refined by three Halley
/// steps on v^P = x, v ← v ((P−1)v^P + (P+1)x)/((P+1)v^P + (P−1)x) (cubic convergence: 6 % →
/// 2e-3 → 1e-7 → rounding). Branch-free, so loops over laminae vectorise.
#[inline(always)]
fn halley_root<const P: i32>(x: f64) -> f64 {
    let mut v = root_estimate::<P>(x);
    let (lo, hi) = ((P - 1) as f64, (P + 1) as f64);
    for _ in 0..3 {
        let vp = v.powi(P);
        v *= (lo * vp + hi * x) / (hi * vp + lo * x);
    }
    v
}

/// Per row and lamina, the time sums of the raceway method on laminae. Streaming and
/// allocation-free after construction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RacewayAccumulator {
    rows: usize,
    z: usize,
    laminae: usize,
    weight: f64,
    /// `inner[row * n + k]`: Σ w (1/Z) Σ_j d_jk^(40/9), d in µm.
    inner: Vec<f64>,
    /// `outer[(row * z + p) * n + k]`: Σ w d_pk^5.
    outer: Vec<f64>,
    /// `peak_inner[row * n + k]`, `peak_outer[row * n + k]`: the largest approach d_k (µm) that
    /// lamina k of any contact of the row met on the inner and on the outer raceway.
    peak_inner: Vec<f64>,
    peak_outer: Vec<f64>,
}

/// One sample of a row: per roller its inner-raceway load and the misalignment along it, per
/// outer-raceway position the load and misalignment of the roller there (N, rad).
#[derive(Debug, Clone, Copy)]
pub struct RowSample<'a> {
    pub inner: &'a [f64],
    pub inner_slope: &'a [f64],
    pub outer: &'a [f64],
    pub outer_slope: &'a [f64],
}

/// `visit(j, d0)` for each contact j with a positive load in `loads`, in order, d0 its centre
/// approach in µm, the approaches computed four contacts at a time.
#[inline(always)]
fn for_loaded_contacts<I: Isa>(
    isa: I,
    m: &LaminaModel,
    loads: &[f64],
    mut visit: impl FnMut(usize, f64),
) {
    for (c, chunk) in loads.chunks(4).enumerate() {
        let four = std::array::from_fn(|l| chunk.get(l).copied().unwrap_or(0.0));
        let d0 = m.approach_um_lanes(isa, four);
        for (l, &q) in chunk.iter().enumerate() {
            if q > 0.0 {
                visit(4 * c + l, d0[l]);
            }
        }
    }
}

/// Raceway-method result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RacewayLife {
    /// Bearing life L10, 10⁶ inner-ring revolutions.
    pub l10_mrev: f64,
    /// Per row: inner-ring life, outer-ring life, row life (10⁶ rev).
    pub inner_mrev: Vec<f64>,
    pub outer_mrev: Vec<f64>,
    pub row_mrev: Vec<f64>,
    /// Per row and lamina: the inner ring's equivalent lamina load q_ei,k (N).
    pub q_ei_lamina_n: Vec<Vec<f64>>,
    /// Per row and lamina: the outer ring's equivalent lamina load over its positions,
    /// (Σ_p (1/Z) q_ee,pk^4.5)^(1/4.5) (N).
    pub q_ee_lamina_n: Vec<Vec<f64>>,
    /// Lamina capacities q_ci, q_ce (N).
    pub q_ci_lamina_n: f64,
    pub q_ce_lamina_n: f64,
}

impl RacewayAccumulator {
    pub fn new(rows: usize, z: usize, laminae: usize) -> Self {
        RacewayAccumulator {
            rows,
            z,
            laminae,
            weight: 0.0,
            inner: vec![0.0; rows * laminae],
            outer: vec![0.0; rows * z * laminae],
            peak_inner: vec![0.0; rows * laminae],
            peak_outer: vec![0.0; rows * laminae],
        }
    }

    /// One sample of weight `revolutions` (> 0), `rows[row]` as [`RowSample`] (slices of Z).
    /// Non-positive loads are no contact. The lamina loops run 4-wide where the CPU has AVX
    /// (the same bits, [`crate::cpu`]).
    pub fn add(&mut self, m: &LaminaModel, revolutions: f64, rows: &[RowSample]) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx) = Avx::detect() {
            // SAFETY: the token proves that this CPU has AVX.
            return unsafe { self.add_avx(avx, m, revolutions, rows) };
        }
        self.add_impl(Portable, m, revolutions, rows)
    }

    /// [`Self::add`] compiled with AVX enabled.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn add_avx(&mut self, avx: Avx, m: &LaminaModel, revolutions: f64, rows: &[RowSample]) {
        self.add_impl(avx, m, revolutions, rows)
    }

    /// The contacts' centre approaches four at a time ([`LaminaModel::approach_um_lanes`]),
    /// then each loaded contact's laminae; a contact without load (≤ 0 or NaN) adds nothing.
    #[inline(always)]
    fn add_impl<I: Isa>(&mut self, isa: I, m: &LaminaModel, revolutions: f64, rows: &[RowSample]) {
        debug_assert_eq!(m.n(), self.laminae);
        self.weight += revolutions;
        let (n, z) = (self.laminae, self.z);
        let w_inner = revolutions / z as f64;
        for (row, s) in rows.iter().enumerate().take(self.rows) {
            let rn = row * n..(row + 1) * n;
            let (acc, peak) = (
                &mut self.inner[rn.clone()],
                &mut self.peak_inner[rn.clone()],
            );
            for_loaded_contacts(isa, m, &s.inner[..z], |j, d0| {
                m.add_inner(d0, s.inner_slope[j], w_inner, acc, peak);
            });
            let peak = &mut self.peak_outer[rn];
            let outer = &mut self.outer;
            for_loaded_contacts(isa, m, &s.outer[..z], |p, d0| {
                let at = (row * z + p) * n;
                m.add_outer(
                    d0,
                    s.outer_slope[p],
                    revolutions,
                    &mut outer[at..at + n],
                    peak,
                );
            });
        }
    }

    /// The accumulator of both `self`'s and `other`'s samples (the same bearing and laminae):
    /// the weights and sums added, the peaks the larger of the two. Equal to one accumulator
    /// fed every sample up to the order of the additions.
    pub fn merged(&self, other: &Self) -> Self {
        debug_assert_eq!(
            (self.rows, self.z, self.laminae),
            (other.rows, other.z, other.laminae)
        );
        let add = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x + y).collect();
        let max = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x.max(*y)).collect();
        RacewayAccumulator {
            rows: self.rows,
            z: self.z,
            laminae: self.laminae,
            weight: self.weight + other.weight,
            inner: add(&self.inner, &other.inner),
            outer: add(&self.outer, &other.outer),
            peak_inner: max(&self.peak_inner, &other.peak_inner),
            peak_outer: max(&self.peak_outer, &other.peak_outer),
        }
    }

    /// Per row, the largest stress-riser-weighted lamina load max_k f_k q_k met on the inner
    /// and on the outer raceway, N: the loads behind the rows' peak contact pressures.
    pub fn peak_lamina_loads(&self, m: &LaminaModel) -> Vec<[f64; 2]> {
        let n = self.laminae;
        let peak = |v: &[f64], row: usize| {
            (0..n)
                .map(|k| m.riser_load(k, v[row * n + k]))
                .fold(0.0, f64::max)
        };
        (0..self.rows)
            .map(|row| [peak(&self.peak_inner, row), peak(&self.peak_outer, row)])
            .collect()
    }

    /// Per row, the peak Hertz pressures (Pa) of the inner and the outer raceway: those of the
    /// laminae behind [`Self::peak_lamina_loads`].
    pub fn peak_pressures_pa(&self, m: &LaminaModel, g: &BearingGeometry) -> Vec<[f64; 2]> {
        let p = |q: f64, r: Raceway| g.lamina_contact_stress(q, m.n(), r).p0;
        self.peak_lamina_loads(m)
            .iter()
            .map(|&[i, o]| [p(i, Raceway::Inner), p(o, Raceway::Outer)])
            .collect()
    }

    /// Lives from the accumulated sums.
    pub fn life(&self, m: &LaminaModel, r: &RacewayRatings) -> RacewayLife {
        let (n, z, w) = (self.laminae, self.z, self.weight);
        let scale = (1.0 / n as f64).powf(7.0 / 9.0);
        let (qci, qce) = (r.q_ci_n * scale, r.q_ce_n * scale);
        let e = 4.0 * WEIBULL_SLOPE;
        let mut out = RacewayLife {
            l10_mrev: f64::INFINITY,
            inner_mrev: Vec::new(),
            outer_mrev: Vec::new(),
            row_mrev: Vec::new(),
            q_ei_lamina_n: Vec::new(),
            q_ee_lamina_n: Vec::new(),
            q_ci_lamina_n: qci,
            q_ce_lamina_n: qce,
        };
        let life_of = |s: f64| {
            if s > 0.0 {
                s.powf(-1.0 / WEIBULL_SLOPE)
            } else {
                f64::INFINITY
            }
        };
        for row in 0..self.rows {
            let qei: Vec<f64> = (0..n)
                .map(|k| (m.factor4[k] * self.inner[row * n + k] / w).powf(0.25))
                .collect();
            let mut qee_pow = vec![0.0; n];
            for p in 0..z {
                for (k, acc) in qee_pow.iter_mut().enumerate() {
                    *acc += m.factor45[k] * self.outer[(row * z + p) * n + k] / w / z as f64;
                }
            }
            let qee: Vec<f64> = qee_pow.iter().map(|s| s.powf(1.0 / 4.5)).collect();
            let s_inner: f64 = qei.iter().map(|q| (q / qci).powf(e)).sum();
            let s_outer: f64 = qee.iter().map(|q| (q / qce).powf(e)).sum();
            out.inner_mrev.push(life_of(s_inner));
            out.outer_mrev.push(life_of(s_outer));
            out.row_mrev.push(life_of(s_inner + s_outer));
            out.q_ei_lamina_n.push(qei);
            out.q_ee_lamina_n.push(qee);
        }
        out.l10_mrev = combine(out.row_mrev.iter().map(|&l| (l, 1.0)));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    fn geometry(profile: RollerProfileSpec) -> BearingGeometry {
        let b = config::load::<config::BearingSpec>("bearing", "tbu-130x240x160").unwrap();
        let mut g = BearingGeometry::from_spec(&b.value);
        g.profile = profile;
        g
    }

    #[test]
    fn ninth_root_is_exact_to_rounding() {
        for &x in &[1e-300, 1e-30, 1e-6, 0.3, 1.0, 7.5, 1e5, 1e200] {
            let v = ninth_root(x);
            assert!((v / x.powf(1.0 / 9.0) - 1.0).abs() < 1e-14, "{x}");
            assert!((tenth_root(x) / x.powf(0.1) - 1.0).abs() < 1e-14, "{x}");
        }
        assert!(ninth_root(0.0) < 1e-30);
    }

    /// [`LaminaModel::approach_um_lanes`] (portable lanes, and AVX lanes where the CPU has AVX)
    /// against [`LaminaModel::approach_um`], to the bit, for the shipped crowned roller and a
    /// straight one: loads from none (0, negative, NaN) through light (inside the crown's
    /// table) to past the table, four at a time in every lane position.
    #[test]
    fn four_lane_approach_equals_the_scalar_one_to_the_bit() {
        let crowned = LaminaModel::new(&geometry(RollerProfileSpec::default()));
        assert!(crowned.law.is_some(), "the default roller is crowned");
        let straight = LaminaModel::new(&geometry(RollerProfileSpec {
            shape: ProfileShape::Straight,
            ..Default::default()
        }));
        assert!(straight.law.is_none());
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for case in 0..20_000 {
            let load: [f64; 4] = std::array::from_fn(|_| match case % 9 {
                0 => 0.0,
                1 => -100.0 * next(),
                2 => f64::NAN,
                // Past the crown's table (u beyond its range) up to 2e6 N.
                3 => 2e6 * next(),
                _ => 10f64.powf(-3.0 + 8.0 * next()),
            });
            let load = if case % 5 == 4 {
                [load[0], 0.0, load[2], f64::NAN]
            } else {
                load
            };
            for m in [&crowned, &straight] {
                let scalar = load.map(|q| m.approach_um(q).to_bits());
                assert_eq!(
                    m.approach_um_lanes(Portable, load).map(f64::to_bits),
                    scalar
                );
                #[cfg(target_arch = "x86_64")]
                if let Some(avx) = Avx::detect() {
                    assert_eq!(m.approach_um_lanes(avx, load).map(f64::to_bits), scalar);
                }
                checked += 4;
            }
        }
        assert_eq!(checked, 160_000);
    }

    #[test]
    fn straight_aligned_laminae_give_the_whole_roller_method() {
        // Straight rollers, no stress risers, no tilt: the lamina sum is the whole-roller
        // raceway life, (Q_c/Q_e)^4 with Q_e the exponent-4 (inner) and per-position 4.5
        // (outer) means: here every roller carries 5 kN at every position, so the row's
        // life is (Σ (Q/Q_c)^4.5 over both rings)^(−8/9) (to 1e-9: the tenth and ninth roots).
        let g = geometry(RollerProfileSpec {
            shape: ProfileShape::Straight,
            stress_risers: false,
            ..Default::default()
        });
        let m = LaminaModel::new(&g);
        let r = RacewayRatings::from_rating(934.7e3, &g, 0.83);
        let mut acc = RacewayAccumulator::new(2, g.z, m.n());
        let q = vec![5000.0; g.z];
        let zero = vec![0.0; g.z];
        let s = RowSample {
            inner: &q,
            inner_slope: &zero,
            outer: &q,
            outer_slope: &zero,
        };
        acc.add(&m, 1.0, &[s, s]);
        let life = acc.life(&m, &r);
        let row = ((5000.0 / r.q_ci_n).powf(4.5) + (5000.0 / r.q_ce_n).powf(4.5)).powf(-8.0 / 9.0);
        assert!((life.row_mrev[0] / row - 1.0).abs() < 1e-9);
    }

    #[test]
    fn merged_halves_are_the_whole_window() {
        // Samples of varied loads and tilts split between two accumulators and merged, against
        // one accumulator fed them all: the sums agree to rounding (1e-13 relative), the peaks
        // and the lives exactly or to rounding.
        let g = geometry(RollerProfileSpec::default());
        let m = LaminaModel::new(&g);
        let r = RacewayRatings::from_rating(934.7e3, &g, 0.83);
        let (mut whole, mut halves) = (
            RacewayAccumulator::new(2, g.z, m.n()),
            [0, 1].map(|_| RacewayAccumulator::new(2, g.z, m.n())),
        );
        for i in 0..40 {
            let q: Vec<f64> = (0..g.z)
                .map(|j| 200.0 * ((i * 7 + j * 3) % 50) as f64)
                .collect();
            let psi: Vec<f64> = (0..g.z)
                .map(|j| 1e-4 * ((i + j) % 5) as f64 - 2e-4)
                .collect();
            let s = RowSample {
                inner: &q,
                inner_slope: &psi,
                outer: &q,
                outer_slope: &psi,
            };
            whole.add(&m, 0.5 + 0.01 * i as f64, &[s, s]);
            halves[i / 20].add(&m, 0.5 + 0.01 * i as f64, &[s, s]);
        }
        let merged = halves[0].merged(&halves[1]);
        let close = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-13 * x.abs().max(y.abs()))
        };
        assert!(close(&merged.inner, &whole.inner) && close(&merged.outer, &whole.outer));
        assert_eq!(
            (&merged.peak_inner, &merged.peak_outer),
            (&whole.peak_inner, &whole.peak_outer)
        );
        assert!((merged.weight / whole.weight - 1.0).abs() < 1e-14);
        let (lm, lw) = (merged.life(&m, &r), whole.life(&m, &r));
        assert!((lm.l10_mrev / lw.l10_mrev - 1.0).abs() < 1e-12);
    }

    #[test]
    fn aligned_lamina_loads_add_up_to_the_roller_load() {
        let g = geometry(RollerProfileSpec::default());
        let m = LaminaModel::new(&g);
        let mut q = vec![0.0; m.n()];
        for load in [50.0, 2000.0, 7300.0, 40e3] {
            m.lamina_loads(load, 0.0, &mut q);
            let sum: f64 = q.iter().sum();
            // The tabulated law's fit error (below 1e-3 in approach, 10/9 of it in load).
            assert!((sum / load - 1.0).abs() < 1.2e-3, "{load}: {sum}");
        }
    }

    #[test]
    fn misalignment_shortens_the_life() {
        // The same loads with a tilted ring: edge loading on the laminae shortens the life,
        // more for a straight roller than for a crowned one.
        for shape in [ProfileShape::IsoReference, ProfileShape::Straight] {
            let g = geometry(RollerProfileSpec {
                shape,
                ..Default::default()
            });
            let m = LaminaModel::new(&g);
            let r = RacewayRatings::from_rating(934.7e3, &g, 0.83);
            let q = vec![6000.0; g.z];
            let mut lives = Vec::new();
            for tilt in [0.0, 2e-4, 5e-4] {
                let slope = vec![tilt; g.z];
                let s = RowSample {
                    inner: &q,
                    inner_slope: &slope,
                    outer: &q,
                    outer_slope: &slope,
                };
                let mut acc = RacewayAccumulator::new(2, g.z, m.n());
                acc.add(&m, 1.0, &[s, s]);
                lives.push(acc.life(&m, &r).l10_mrev);
            }
            assert!(
                lives[1] < lives[0] && lives[2] < lives[1],
                "{shape:?}: {lives:?}"
            );
        }
    }

    #[test]
    fn skipping_the_laminae_out_of_contact_changes_no_bit() {
        // Every lamina evaluated, as the sums are defined, against the accumulator, which
        // evaluates only the touching range: loads from 1 N to 40 kN, tilts up to ±1 mrad.
        let g = geometry(RollerProfileSpec::default());
        let m = LaminaModel::new(&g);
        let (n, z) = (m.n(), g.z);
        let mut acc = RacewayAccumulator::new(2, z, n);
        let mut want = RacewayAccumulator::new(2, z, n);
        let mut x = 0.37_f64;
        let mut next = || {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-6, 1.0 - 1e-6);
            x
        };
        for _ in 0..50 {
            let q: Vec<f64> = (0..z).map(|_| 40e3 * next().powi(4)).collect();
            let psi: Vec<f64> = (0..z).map(|_| 2e-3 * (next() - 0.5)).collect();
            let s = RowSample {
                inner: &q,
                inner_slope: &psi,
                outer: &q,
                outer_slope: &psi,
            };
            acc.add(&m, 0.7, &[s, s]);
            want.weight += 0.7;
            for row in 0..2 {
                for j in 0..z {
                    if q[j] <= 0.0 {
                        continue;
                    }
                    let d0 = m.approach_um(q[j]);
                    for k in 0..n {
                        let d = (d0 + psi[j] * m.half_x_um[k] - m.drop_um[k]).max(0.0);
                        let r = ninth_root(d);
                        let (d2, r2) = (d * d, r * r);
                        want.inner[row * n + k] += 0.7 / z as f64 * (d2 * d2) * (r2 * r2);
                        want.outer[(row * z + j) * n + k] += 0.7 * d2 * d2 * d;
                        let i = row * n + k;
                        want.peak_inner[i] = want.peak_inner[i].max(d);
                        want.peak_outer[i] = want.peak_outer[i].max(d);
                    }
                }
            }
        }
        assert!(acc == want);
    }
}
