//! Roller–raceway contact: one roller's force balance and all rollers of a bearing at once.
//!
//! # Model
//! Each tapered roller touches the cup (outer raceway, load Q_e at α_e), the cone (inner raceway,
//! Q_i at α_i) and the cone's guide flange (Q_f at α_f). Its force balance in the axial plane
//! (paper eq. 1, printed with a typo; Harris, *Rolling Bearing Analysis*, tapered rollers) is
//!
//! ```text
//! axial:   Q_e sin α_e − Q_i sin α_i − Q_f sin α_f = 0
//! radial:  Q_e cos α_e − Q_i cos α_i + Q_f cos α_f − F_rad = 0
//! ```
//!
//! with F_rad the outward radial body force on the roller: centrifugal force (eq. 2) minus the
//! radial component of its weight, `F_c − m_r g cos φ` (φ from the top). Eliminating Q_f gives
//! `Q_i = a Q_e − b F_rad`, a = sin(α_e+α_f)/sin(α_i+α_f), b = sin α_f / sin(α_i+α_f).
//!
//! Compatibility: the inner ring's displacement relative to the outer ring, projected on the cup
//! contact normal and less the clearance (eq. 9), is the roller's total approach δ_n, shared by
//! the outer and inner contacts in series, each with Palmgren's law Q = K δ^(10/9) (eq. 6):
//! `δ_n = (Q_e/K)^0.9 + (Q_i/K)^0.9`.
//!
//! **Simplification, stated:** the roller has one degree of freedom, along the cup normal; the
//! inner contact's deformation is counted along the same normal (the normals differ by
//! α_e − α_i = 1.67°, cos = 0.9996); roller tilt and skew, cage forces and friction are not
//! modelled. A crowned roller's load–approach law is its aligned lamina law
//! ([`super::profile::ProfileLaw`]): the tilt of the rings moves a roller's centre approach
//! only; how the tilt spreads the load along the roller is left to the life's laminae
//! (`life::laminae`).
//!
//! When δ_n is below the deformation that F_rad alone causes, the roller touches one ring only
//! and carries no load between the rings: with F_rad > 0 it is held on the cup with
//! Q_e = (b/a) F_rad (the paper's "small contact collision" of unloaded rollers with the outer
//! raceway); with F_rad < 0 (slow, near the top) it rests on the cone with Q_i = −b F_rad.
//!
//! The force the roller exerts on the inner ring follows from its balance: `−Q_e g + F_rad e_r`,
//! where `g = ∂δ_n/∂d` is the approach gradient (radial part cos α_e e_r, axial part ±sin α_e)
//! and e_r the roller's radial unit vector.

use super::geometry::{BearingGeometry, G};
use super::profile::{Laminae, ProfileLaw};
#[cfg(target_arch = "x86_64")]
use crate::cpu::Avx;
use crate::cpu::{F64x4, Isa, Portable};
use std::sync::Arc;

/// Loads of one roller, N.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RollerLoad {
    /// Roller–outer-raceway (cup) normal load Q_e.
    pub outer: f64,
    /// Roller–inner-raceway (cone) normal load Q_i.
    pub inner: f64,
    /// dQ_e/dδ_n, N/m (0 when the roller carries no load between the rings).
    pub stiffness: f64,
}

/// (u, w, did not leave the domain) of G groups of four rollers ([`RollerContactLaw::newton_lanes`]).
type NewtonGroups<const G: usize> = ([[f64; 4]; G], [[f64; 4]; G], [[bool; 4]; G]);

/// A roller's contact-law state between evaluations, the next Newton start: the last solution
/// (u, w) ((0, 0): none) and, for a crowned roller, the approach δ_n it solved and
/// 1 / (u A'(u) + w A'(w)), the inverse of d/ds [A(s u) + A(s w)] at s = 1, by which the next
/// start is scaled to the new approach (see [`RollerContactLaw::loads_warm`]). A
/// straight roller's start is scaled from (u, w) alone and leaves the other two at 0.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WarmStart {
    pub uw: [f64; 2],
    delta: f64,
    inv_rate: f64,
}

/// Per-roller contact law with the constants precomputed (no allocation, no trigonometry per call).
#[derive(Debug, Clone)]
pub struct RollerContactLaw {
    /// Palmgren stiffness of one contact, N/m^(10/9).
    pub k: f64,
    /// Q_i = a Q_e − b F_rad.
    pub a: f64,
    pub b: f64,
    /// b / a (the same double as the quotient computed in place).
    b_over_a: f64,
    a_pow: f64,
    /// a^0.1
    a_tenth: f64,
    sin_e: f64,
    sin_i: f64,
    sin_f: f64,
    /// The crowned roller's tabulated law (approach A(u) per contact instead of u⁹); None for
    /// a straight roller, whose law is Palmgren's.
    pub profile: Option<Arc<ProfileLaw>>,
}

impl RollerContactLaw {
    pub fn new(g: &BearingGeometry) -> Self {
        let k = g.contact_stiffness();
        let profile = ProfileLaw::shared(&Laminae::new(g, &g.profile), k);
        RollerContactLaw {
            profile,
            ..Self::straight(g)
        }
    }

    /// Palmgren's law of a straight roller loaded along its whole length, whatever the
    /// geometry's profile.
    pub fn straight(g: &BearingGeometry) -> Self {
        let (ae, ai, af) = (g.alpha_outer, g.alpha_inner, g.alpha_flange);
        let a = (ae + af).sin() / (ai + af).sin();
        let b = af.sin() / (ai + af).sin();
        RollerContactLaw {
            k: g.contact_stiffness(),
            a,
            b,
            b_over_a: b / a,
            a_pow: a.powf(0.9),
            a_tenth: a.powf(0.1),
            sin_e: ae.sin(),
            sin_i: ai.sin(),
            sin_f: af.sin(),
            profile: None,
        }
    }

    /// Roller–flange (cone rib) normal load Q_f of a roller's loads, from its balance (not
    /// stored in [`RollerLoad`]: the dynamics never reads it, and its division per roller per
    /// step would be a measurable share of the bearing evaluation). NaN for non-finite loads.
    pub fn flange_load(&self, r: &RollerLoad) -> f64 {
        if r.outer.is_nan() {
            return f64::NAN;
        }
        self.flange(r.outer, r.inner)
    }

    fn flange(&self, qe: f64, qi: f64) -> f64 {
        ((qe * self.sin_e - qi * self.sin_i) / self.sin_f).max(0.0)
    }

    /// Loads for a total approach `delta` (m, positive = interference) and an outward radial
    /// body force `f_rad` (N).
    ///
    /// Solved in the variables u = δ_o^(1/9), w = δ_i^(1/9), in which both Palmgren laws are
    /// polynomials (Q_e = K u¹⁰, Q_i = K w¹⁰): Newton on
    /// `u⁹ + w⁹ = δ_n`, `w¹⁰ = a u¹⁰ − b F_rad/K`, started from the exact solution without body
    /// force. Two cube roots per loaded roller, no `powf`; 3–4 iterations.
    #[inline]
    pub fn loads(&self, delta: f64, f_rad: f64) -> RollerLoad {
        self.loads_warm(delta, f_rad, &mut WarmStart::default())
    }

    /// [`RollerContactLaw::loads`] started from `warm`, the state of a nearby solution (e.g. the
    /// same roller's previous time step) when its (u, w) are both positive, else from the
    /// body-force-free solution; the solution's state is written back into `warm` ((0, 0) when
    /// the roller carries no load between the rings). Newton stops once its step is below 10⁻⁹ of u and w: the
    /// convergence is quadratic (the next step would be ~10⁻¹⁷ of u, below rounding), so the
    /// result is that of the fully converged iteration.
    #[inline]
    pub fn loads_warm(&self, delta: f64, f_rad: f64, warm: &mut WarmStart) -> RollerLoad {
        // Approach ≤ 0: the rings do not squeeze the roller (the threshold is ≥ 0).
        if delta <= 0.0 {
            *warm = WarmStart::default();
            return self.one_ring(f_rad);
        }
        if let Some(p) = &self.profile {
            return self.loads_profiled(p, delta, f_rad, warm);
        }
        let uw = &mut warm.uw;
        let beta = self.b * f_rad / self.k; // Q_i/K = a Q_e/K − β
                                            // The warm start when it is close (its approach within a factor 2 of δ_n); if Newton
                                            // leaves the domain from there, the cold start.
        let (start, warm) = self.newton_start(delta, uw);
        let solved = self.newton(delta, beta, start).or_else(|| {
            if warm {
                self.newton(delta, beta, self.cold_start(delta))
            } else {
                None
            }
        });
        let Some([u, w]) = solved else {
            // Near the one-ring threshold the inner contact vanishes: bracketed fallback.
            return self.loads_bracketed(delta, f_rad);
        };
        self.finish(delta, f_rad, u, w, uw)
    }

    /// Loads from the converged (u, w), or the bracketed fallback when the cone load is not
    /// positive; writes (u, w) into `uw` on success (it holds (0, 0) on entry).
    #[inline]
    fn finish(&self, delta: f64, f_rad: f64, u: f64, w: f64, uw: &mut [f64; 2]) -> RollerLoad {
        let u9 = u.powi(9);
        let qe = self.k * u9 * u;
        let qi = self.k * u9 * u * self.a - self.b * f_rad;
        if qi <= 0.0 {
            return self.loads_bracketed(delta, f_rad);
        }
        *uw = [u, w];
        RollerLoad {
            outer: qe,
            inner: qi,
            stiffness: (10.0 / 9.0) * self.k * u / (1.0 + self.a * u / w),
        }
    }

    /// The Newton start of a roller squeezed between the rings (`delta` > 0, or NaN), as
    /// [`RollerContactLaw::loads_warm`] picks it: the previous solution in `uw`, scaled to the
    /// new approach, when its approach s is within a factor 2 of δ_n, else the body-force-free
    /// solution. Clears `uw` (the solve writes it back on success); returns the start and
    /// whether it was warm.
    ///
    /// The scaling: without body force the solution is (u, w) ∝ δ^(1/9), so the previous
    /// (u, w) times (δ/s)^(1/9) ≈ 1 + (δ − s)/(9 s) (first order; exact scaling up to the
    /// change of the body force and O(((δ − s)/s)²)). That removes the first-order part of the
    /// start's error: for approach changes of 1e-3 to 1e-2 (a step's worth) Newton takes 2.0
    /// instead of 2.9–3.0 iterations (test `scaled_warm_start_saves_an_iteration`).
    #[inline]
    fn newton_start(&self, delta: f64, uw: &mut [f64; 2]) -> ([f64; 2], bool) {
        let start = *uw;
        *uw = [0.0; 2];
        if start[0] > 0.0 && start[1] > 0.0 {
            let (u3, w3) = (
                start[0] * start[0] * start[0],
                start[1] * start[1] * start[1],
            );
            let s = u3 * u3 * u3 + w3 * w3 * w3;
            if s >= 0.5 * delta && s <= 2.0 * delta {
                let scale = 1.0 + (delta - s) / (9.0 * s);
                return ([start[0] * scale, start[1] * scale], true);
            }
        }
        (self.cold_start(delta), false)
    }

    /// Rollers per call of [`Self::solve_squeezed`]: two groups of four on the AVX path.
    #[inline(always)]
    const fn squeezed_batch<I: Isa>() -> usize {
        if I::AVX {
            8
        } else {
            4
        }
    }

    /// Exact start for F_rad = 0: w = a^0.1 u, u⁹ (1 + a^0.9) = δ.
    #[inline]
    fn cold_start(&self, delta: f64) -> [f64; 2] {
        let u = (delta / (1.0 + self.a_pow)).cbrt().cbrt();
        [u, u * self.a_tenth]
    }

    /// The loads of up to four squeezed rollers, `idx` (≤ 4 indices into the per-roller
    /// slices), from their approach, body force, β = b F_rad/K and [`Self::newton_start`]:
    /// into `out[j]` and `warm[j]`, the same numbers to the bit as
    /// [`RollerContactLaw::loads_warm`].
    ///
    /// Why four at once: the scalar Newton is one chain of dependent multiplies and a division
    /// per iteration (latency-bound); here the rollers' iterations run side by side in the
    /// lanes of one vector ([`Self::newton_lanes`]), each lane doing the scalar iteration's
    /// operations in the scalar order and stopping where it stops. The rare fallbacks (a warm
    /// start that leaves the domain: the cold start; no solution there: the bracketed solve)
    /// are scalar, as in [`RollerContactLaw::loads_warm`]. The inputs are read from slices
    /// written well before (a vector built from just-stored scalars stalls on store
    /// forwarding, which cost more than the iterations).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn solve_squeezed<I: Isa>(
        &self,
        isa: I,
        idx: &[usize],
        delta: &[f64],
        f_rad: &[f64],
        beta: &[f64],
        start: &[[f64; 2]],
        warm_used: &[bool],
        out: &mut [RollerLoad],
        warm: &mut [WarmStart],
    ) {
        debug_assert!(!idx.is_empty() && idx.len() <= Self::squeezed_batch::<I>());
        // Missing lanes repeat the first roller; their results are dropped.
        let lane = |l: usize| idx[l.min(idx.len() - 1)];
        let four =
            |v: &[f64], g: usize| -> [f64; 4] { std::array::from_fn(|l| v[lane(4 * g + l)]) };
        let start4 =
            |c: usize, g: usize| -> [f64; 4] { std::array::from_fn(|l| start[lane(4 * g + l)][c]) };
        let (mut u, mut w, mut ok) = ([0.0; 8], [0.0; 8], [false; 8]);
        let mut put = |g: usize, (ug, wg, og): ([f64; 4], [f64; 4], [bool; 4])| {
            u[4 * g..4 * g + 4].copy_from_slice(&ug);
            w[4 * g..4 * g + 4].copy_from_slice(&wg);
            ok[4 * g..4 * g + 4].copy_from_slice(&og);
        };
        let p = self.profile.as_deref();
        // The crowned rollers' stiffness and inverse scale rate at the lanes' solutions (for
        // the lanes that solved).
        let (mut kq, mut inv_rate) = ([0.0; 8], [0.0; 8]);
        if idx.len() <= 4 {
            let args = (
                [four(delta, 0)],
                [four(beta, 0)],
                [start4(0, 0)],
                [start4(1, 0)],
            );
            let (ug, wg, og) = match p {
                None => self.newton_lanes::<I, 1>(isa, args.0, args.1, args.2, args.3),
                Some(p) => {
                    self.newton_profiled_lanes::<I, 1>(isa, p, args.0, args.1, args.2, args.3)
                }
            };
            put(0, (ug[0], wg[0], og[0]));
        } else {
            let args = (
                [four(delta, 0), four(delta, 1)],
                [four(beta, 0), four(beta, 1)],
                [start4(0, 0), start4(0, 1)],
                [start4(1, 0), start4(1, 1)],
            );
            let (ug, wg, og) = match p {
                None => self.newton_lanes::<I, 2>(isa, args.0, args.1, args.2, args.3),
                Some(p) => {
                    self.newton_profiled_lanes::<I, 2>(isa, p, args.0, args.1, args.2, args.3)
                }
            };
            for g in 0..2 {
                put(g, (ug[g], wg[g], og[g]));
            }
        }
        if let Some(p) = p {
            for g in 0..idx.len().div_ceil(4) {
                let (ug, wg) = (&u[4 * g..4 * g + 4], &w[4 * g..4 * g + 4]);
                let (k, r) = self.profiled_stiffness_lanes(
                    isa,
                    p,
                    ug.try_into().expect("four"),
                    wg.try_into().expect("four"),
                );
                kq[4 * g..4 * g + 4].copy_from_slice(&k);
                inv_rate[4 * g..4 * g + 4].copy_from_slice(&r);
            }
        }
        for (l, &j) in idx.iter().enumerate() {
            let (d, f) = (delta[j], f_rad[j]);
            let lanes = ok[l].then_some([u[l], w[l]]);
            let stiffness = ok[l].then_some((kq[l], inv_rate[l]));
            out[j] = match p {
                None => {
                    let solved = lanes.or_else(|| {
                        warm_used[j]
                            .then(|| self.newton(d, beta[j], self.cold_start(d)))
                            .flatten()
                    });
                    match solved {
                        Some([u, w]) => self.finish(d, f, u, w, &mut warm[j].uw),
                        None => self.loads_bracketed(d, f),
                    }
                }
                Some(p) => {
                    let solved = lanes.or_else(|| {
                        warm_used[j]
                            .then(|| {
                                self.newton_profiled(p, d, beta[j], self.cold_start_profiled(p, d))
                            })
                            .flatten()
                    });
                    self.finish_profiled(p, d, f, solved, stiffness, &mut warm[j])
                }
            };
        }
    }

    /// [`RollerContactLaw::loads_warm`] of up to eight rollers (`uw.len()` of them) through
    /// the batched path of the bearing evaluation ([`Self::solve_squeezed`], in batches of
    /// [`Self::squeezed_batch`] as its pass 2 takes them), into `out`: for the bit-identity
    /// test.
    #[cfg(test)]
    fn loads_warm_batched<I: Isa>(
        &self,
        isa: I,
        delta: &[f64; 8],
        f_rad: &[f64; 8],
        warm: &mut [WarmStart],
        out: &mut [RollerLoad],
    ) {
        let n = warm.len();
        let mut beta = [0.0; 8];
        let mut start = [[0.0; 2]; 8];
        let mut warm_used = [false; 8];
        let mut idx = Vec::new();
        for l in 0..n {
            if delta[l] <= 0.0 {
                warm[l] = WarmStart::default();
                out[l] = self.one_ring(f_rad[l]);
                continue;
            }
            beta[l] = self.b * f_rad[l] / self.k;
            (start[l], warm_used[l]) = match self.profile.as_deref() {
                Some(p) => self.newton_start_profiled(p, delta[l], &mut warm[l]),
                None => self.newton_start(delta[l], &mut warm[l].uw),
            };
            idx.push(l);
        }
        for batch in idx.chunks(Self::squeezed_batch::<I>()) {
            self.solve_squeezed(
                isa, batch, delta, f_rad, &beta, &start, &warm_used, out, warm,
            );
        }
    }

    /// [`RollerContactLaw::newton`] on G groups of four lanes: each lane does the scalar
    /// iteration's operations in its order (IEEE lane-wise, no fused multiply-add) and stops
    /// at the scalar iteration's test, so each lane's (u, w) is the scalar result to the bit.
    /// Returns (u, w, did not leave the domain) per group. The groups run side by side because
    /// an iteration is one chain of dependent multiplies and a division: one group leaves the
    /// core idle most of the time.
    #[inline(always)]
    fn newton_lanes<I: Isa, const G: usize>(
        &self,
        isa: I,
        delta: [[f64; 4]; G],
        beta: [[f64; 4]; G],
        u0: [[f64; 4]; G],
        w0: [[f64; 4]; G],
    ) -> NewtonGroups<G> {
        let v = |a: [f64; 4]| isa.load(a);
        let (delta, beta) = (delta.map(v), beta.map(v));
        let (mut u, mut w) = (u0.map(v), w0.map(v));
        let mut run = [isa.splat(f64::from_bits(u64::MAX)); G];
        let mut failed = [isa.splat(0.0); G];
        let a = isa.splat(self.a);
        let (one, nine, ten, ninety) = (
            isa.splat(1.0),
            isa.splat(9.0),
            isa.splat(10.0),
            isa.splat(90.0),
        );
        let ten_a = isa.splat(10.0 * self.a);
        let tol = isa.splat(1e-9);
        for _ in 0..30 {
            if run.iter().all(|r| r.bitmask() == 0) {
                break;
            }
            for g in 0..G {
                let (u, w, run, failed) = (&mut u[g], &mut w[g], &mut run[g], &mut failed[g]);
                let (u2, w2) = (*u * *u, *w * *w);
                let (u4, w4) = (u2 * u2, w2 * w2);
                let (u8, w8) = (u4 * u4, w4 * w4);
                let (u9, w9) = (u8 * *u, w8 * *w);
                let (u10, w10) = (u9 * *u, w9 * *w);
                let g1 = u9 + w9 - delta[g];
                let g2 = w10 - a * u10 + beta[g];
                let inv_det = one / (ninety * u8 * w8 * (*w + a * *u));
                let du = -(ten * w9 * g1 - nine * w8 * g2) * inv_det;
                let dw = -(nine * u8 * g2 + ten_a * u9 * g1) * inv_det;
                newton_lane_step(isa, (u, w), (du, dw), run, failed, tol);
            }
        }
        newton_groups(u, w, failed)
    }

    /// Newton on `u⁹ + w⁹ = δ_n`, `w¹⁰ = a u¹⁰ − β` from `start`; None when an iterate leaves
    /// u, w > 0. Stops when both steps are below 10⁻⁹ of u and w: the convergence is quadratic
    /// (the next step would be ~10⁻¹⁷ of u, below rounding), so this is the fully converged
    /// iterate.
    #[inline]
    fn newton(&self, delta: f64, beta: f64, start: [f64; 2]) -> Option<[f64; 2]> {
        self.newton_counted(delta, beta, start).map(|(uw, _)| uw)
    }

    /// [`Self::newton`] and the number of iterations it took.
    #[inline]
    fn newton_counted(&self, delta: f64, beta: f64, start: [f64; 2]) -> Option<([f64; 2], usize)> {
        let [mut u, mut w] = start;
        let mut iterations = 0;
        for _ in 0..30 {
            iterations += 1;
            let (u2, w2) = (u * u, w * w);
            let (u4, w4) = (u2 * u2, w2 * w2);
            let (u8, w8) = (u4 * u4, w4 * w4);
            let (u9, w9) = (u8 * u, w8 * w);
            let (u10, w10) = (u9 * u, w9 * w);
            let g1 = u9 + w9 - delta;
            let g2 = w10 - self.a * u10 + beta;
            // J = [9u⁸, 9w⁸; −10 a u⁹, 10 w⁹], det = 90 u⁸ w⁸ (w + a u) > 0.
            let inv_det = 1.0 / (90.0 * u8 * w8 * (w + self.a * u));
            let du = -(10.0 * w9 * g1 - 9.0 * w8 * g2) * inv_det;
            let dw = -(9.0 * u8 * g2 + 10.0 * self.a * u9 * g1) * inv_det;
            let (un, wn) = (u + du, w + dw);
            if !(un > 0.0 && wn > 0.0) {
                return None;
            }
            u = un;
            w = wn;
            // Quadratic convergence: after a step of relative size ε the error is about
            // (9/2) ε², so a step below 1e-9 leaves ~5e-18, under rounding. (A 1e-13 test
            // would take one more iteration, about a quarter of the bearing's cost, for nothing.)
            if du.abs() <= 1e-9 * u && dw.abs() <= 1e-9 * w {
                break;
            }
        }
        Some(([u, w], iterations))
    }

    /// [`Self::loads_warm`] of a crowned roller (`p` its tabulated law) squeezed by `delta` > 0:
    /// Newton on A(u) + A(w) = δ_n, w¹⁰ = a u¹⁰ − β (Q_e = K u¹⁰, Q_i = K w¹⁰ as for the
    /// straight roller, whose A is u⁹), from the previous solution in `warm` scaled to the new
    /// approach or from the straight roller's solution scaled to the crown's approach; the
    /// bracketed solve where Newton leaves the domain (near the one-ring threshold).
    fn loads_profiled(
        &self,
        p: &ProfileLaw,
        delta: f64,
        f_rad: f64,
        warm: &mut WarmStart,
    ) -> RollerLoad {
        let beta = self.b * f_rad / self.k;
        let (start, was_warm) = self.newton_start_profiled(p, delta, warm);
        let solved = self.newton_profiled(p, delta, beta, start).or_else(|| {
            if was_warm {
                self.newton_profiled(p, delta, beta, self.cold_start_profiled(p, delta))
            } else {
                None
            }
        });
        self.finish_profiled(p, delta, f_rad, solved, None, warm)
    }

    /// The crowned roller's Newton start (`delta` > 0, or NaN): the previous solution in
    /// `warm`, scaled to the new approach, when its approach is within a factor 2 of δ_n, else
    /// [`Self::cold_start_profiled`]. Clears `warm` (the solve writes it back on success);
    /// returns the start and whether it was warm.
    ///
    /// The scaling, as the straight roller's ([`Self::newton_start`]) but with the crown's law:
    /// s (u, w) has the approach A(s u) + A(s w) ≈ δ_prev + (s − 1)(u A'(u) + w A'(w)), so
    /// s = 1 + (δ_n − δ_prev) / (u A'(u) + w A'(w)) takes out the first-order part of the
    /// start's error (exact up to the change of the body force and O(((δ_n − δ_prev)/δ_prev)²));
    /// the rate was stored with the solution, so the start costs no table lookup. Newton then
    /// takes about one iteration fewer (test `scaled_crowned_warm_start_saves_an_iteration`).
    #[inline]
    fn newton_start_profiled(
        &self,
        p: &ProfileLaw,
        delta: f64,
        warm: &mut WarmStart,
    ) -> ([f64; 2], bool) {
        let prev = std::mem::take(warm);
        let [u, w] = prev.uw;
        if u > 0.0 && w > 0.0 && prev.delta >= 0.5 * delta && prev.delta <= 2.0 * delta {
            let scale = 1.0 + (delta - prev.delta) * prev.inv_rate;
            ([u * scale, w * scale], true)
        } else {
            (self.cold_start_profiled(p, delta), false)
        }
    }

    /// The straight roller's body-force-free solution scaled to the crown's approach.
    fn cold_start_profiled(&self, p: &ProfileLaw, delta: f64) -> [f64; 2] {
        let [u, w] = self.cold_start(delta);
        let r = delta / (p.approach(u).0 + p.approach(w).0);
        let scale = r.cbrt().cbrt();
        [u * scale, w * scale]
    }

    /// The crowned roller's loads from Newton's (u, w) (`warm` written on success; it is the
    /// default on entry), or the bracketed solve where Newton failed or the cone load is not
    /// positive. `stiffness`: the stiffness and inverse scale rate at (u, w) when the lanes
    /// computed them ([`Self::profiled_stiffness`]).
    #[inline]
    fn finish_profiled(
        &self,
        p: &ProfileLaw,
        delta: f64,
        f_rad: f64,
        solved: Option<[f64; 2]>,
        stiffness: Option<(f64, f64)>,
        warm: &mut WarmStart,
    ) -> RollerLoad {
        match solved {
            Some([u, w]) => {
                let qe = self.k * u.powi(10);
                let qi = self.a * qe - self.b * f_rad;
                if qi <= 0.0 {
                    return self.loads_bracketed_profiled(p, delta, f_rad);
                }
                let (stiffness, inv_rate) =
                    stiffness.unwrap_or_else(|| self.profiled_stiffness(p, u, w));
                *warm = WarmStart {
                    uw: [u, w],
                    delta,
                    inv_rate,
                };
                RollerLoad {
                    outer: qe,
                    inner: qi,
                    stiffness,
                }
            }
            None => self.loads_bracketed_profiled(p, delta, f_rad),
        }
    }

    /// [`Self::profiled_stiffness`] of four (u, w) > 0, lane by lane the scalar's bits.
    #[inline(always)]
    fn profiled_stiffness_lanes<I: Isa>(
        &self,
        isa: I,
        p: &ProfileLaw,
        u: [f64; 4],
        w: [f64; 4],
    ) -> ([f64; 4], [f64; 4]) {
        let (ten_k, one) = (isa.splat(10.0 * self.k), isa.splat(1.0));
        let (u, w) = (isa.load(u), isa.load(w));
        let (u2, w2) = (u * u, w * w);
        let (u4, w4) = (u2 * u2, w2 * w2);
        let (dau, daw) = (p.approach_lanes(isa, u).1, p.approach_lanes(isa, w).1);
        let per_load_u = dau / (ten_k * (u4 * u4 * u));
        let per_load_w = daw / (ten_k * (w4 * w4 * w));
        (
            (one / (per_load_u + isa.splat(self.a) * per_load_w)).to_array(),
            (one / (u * dau + w * daw)).to_array(),
        )
    }

    /// At (u, w) of a crowned roller: dQ_e/dδ_n = 1 / (dA/dQ_e + a dA/dQ_i) (0 where w = 0,
    /// the bracketed solve's inner contact at its threshold), and the inverse scale rate
    /// 1 / (u A'(u) + w A'(w)) of [`WarmStart`].
    fn profiled_stiffness(&self, p: &ProfileLaw, u: f64, w: f64) -> (f64, f64) {
        let slope_per_load = |x: f64| {
            if x > 0.0 {
                let da = p.approach(x).1;
                (da, da / (10.0 * self.k * x.powi(9)))
            } else {
                (0.0, f64::INFINITY)
            }
        };
        let ((dau, per_load_u), (daw, per_load_w)) = (slope_per_load(u), slope_per_load(w));
        (
            1.0 / (per_load_u + self.a * per_load_w),
            1.0 / (u * dau + w * daw),
        )
    }

    /// Newton on the crowned roller's two equations from `start`; None when an iterate leaves
    /// u, w > 0. Stops when both steps are below 10⁻⁹ of u and w, as the straight roller's.
    fn newton_profiled(
        &self,
        p: &ProfileLaw,
        delta: f64,
        beta: f64,
        start: [f64; 2],
    ) -> Option<[f64; 2]> {
        self.newton_profiled_counted(p, delta, beta, start)
            .map(|(uw, _)| uw)
    }

    /// [`Self::newton_profiled`] and the number of iterations it took.
    fn newton_profiled_counted(
        &self,
        p: &ProfileLaw,
        delta: f64,
        beta: f64,
        start: [f64; 2],
    ) -> Option<([f64; 2], usize)> {
        let [mut u, mut w] = start;
        for iterations in 1..=40 {
            let ((au, dau), (aw, daw)) = (p.approach(u), p.approach(w));
            let (u9, w9) = (u.powi(9), w.powi(9));
            let g1 = au + aw - delta;
            let g2 = w9 * w - self.a * u9 * u + beta;
            // J = [A'(u), A'(w); −10 a u⁹, 10 w⁹], det = 10 (A'(u) w⁹ + a A'(w) u⁹) > 0.
            let inv_det = 1.0 / (10.0 * (dau * w9 + self.a * daw * u9));
            let du = -(10.0 * w9 * g1 - daw * g2) * inv_det;
            let dw = -(dau * g2 + 10.0 * self.a * u9 * g1) * inv_det;
            let (un, wn) = (u + du, w + dw);
            if !(un > 0.0 && wn > 0.0) {
                return None;
            }
            u = un;
            w = wn;
            if du.abs() <= 1e-9 * u && dw.abs() <= 1e-9 * w {
                return Some(([u, w], iterations));
            }
        }
        // No convergence in 40 steps (not seen): the bracketed solve decides.
        None
    }

    /// [`Self::newton_profiled`] on G groups of four lanes, as [`Self::newton_lanes`] is
    /// [`Self::newton`]'s: each lane does the scalar iteration's operations in its order and
    /// stops at its test, so its (u, w) is the scalar result to the bit; a lane that leaves the
    /// domain or has not converged after the scalar's 40 iterations is marked failed.
    #[inline(always)]
    fn newton_profiled_lanes<I: Isa, const G: usize>(
        &self,
        isa: I,
        p: &ProfileLaw,
        delta: [[f64; 4]; G],
        beta: [[f64; 4]; G],
        u0: [[f64; 4]; G],
        w0: [[f64; 4]; G],
    ) -> NewtonGroups<G> {
        let v = |a: [f64; 4]| isa.load(a);
        let (delta, beta) = (delta.map(v), beta.map(v));
        let (mut u, mut w) = (u0.map(v), w0.map(v));
        let mut run = [isa.splat(f64::from_bits(u64::MAX)); G];
        let mut failed = [isa.splat(0.0); G];
        let (a, one, ten) = (isa.splat(self.a), isa.splat(1.0), isa.splat(10.0));
        let ten_a = isa.splat(10.0 * self.a);
        let tol = isa.splat(1e-9);
        for _ in 0..40 {
            if run.iter().all(|r| r.bitmask() == 0) {
                break;
            }
            for g in 0..G {
                let (u, w, run, failed) = (&mut u[g], &mut w[g], &mut run[g], &mut failed[g]);
                let ((au, dau), (aw, daw)) = (p.approach_lanes(isa, *u), p.approach_lanes(isa, *w));
                let (u2, w2) = (*u * *u, *w * *w);
                let (u4, w4) = (u2 * u2, w2 * w2);
                let (u9, w9) = (u4 * u4 * *u, w4 * w4 * *w);
                let g1 = au + aw - delta[g];
                let g2 = w9 * *w - a * u9 * *u + beta[g];
                let inv_det = one / (ten * (dau * w9 + a * daw * u9));
                let du = -(ten * w9 * g1 - daw * g2) * inv_det;
                let dw = -(dau * g2 + ten_a * u9 * g1) * inv_det;
                newton_lane_step(isa, (u, w), (du, dw), run, failed, tol);
            }
        }
        // Lanes still running did not converge: the scalar returns None for them.
        for g in 0..G {
            failed[g] = failed[g] | run[g];
        }
        newton_groups(u, w, failed)
    }

    /// Safeguarded Newton in u on h(u) = A(u) + A(w(u)) − δ_n, w(u) = (a u¹⁰ − β)^(1/10),
    /// increasing on [u_min, δ_n^(1/9)]: the crowned roller's fallback, as
    /// [`Self::loads_bracketed`] is the straight one's.
    fn loads_bracketed_profiled(&self, p: &ProfileLaw, delta: f64, f_rad: f64) -> RollerLoad {
        if !delta.is_finite() {
            return Self::NON_FINITE;
        }
        let beta = self.b * f_rad / self.k;
        let w_of = |u: f64| (self.a * u.powi(10) - beta).max(0.0).powf(0.1);
        let u_min = if beta > 0.0 {
            (beta / self.a).powf(0.1)
        } else {
            0.0
        };
        let h = |u: f64| p.approach(u).0 + p.approach(w_of(u)).0 - delta;
        if h(u_min) >= 0.0 {
            return self.one_ring(f_rad);
        }
        let (mut lo, mut hi) = (u_min, delta.powf(1.0 / 9.0).max(u_min));
        while h(hi) < 0.0 {
            hi *= 2.0;
        }
        let mut u = 0.5 * (lo + hi);
        for _ in 0..200 {
            let w = w_of(u);
            let value = h(u);
            if value > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let slope = if w > 0.0 {
                p.approach(u).1 + p.approach(w).1 * self.a * (u / w).powi(9)
            } else {
                f64::INFINITY
            };
            let mut next = u - value / slope;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let step = (next - u).abs();
            u = next;
            if step <= 1e-13 * u || hi - lo <= 1e-13 * hi {
                break;
            }
        }
        let w = w_of(u);
        let qe = self.k * u.powi(10);
        RollerLoad {
            outer: qe,
            inner: (self.a * qe - self.b * f_rad).max(0.0),
            stiffness: self.profiled_stiffness(p, u, w).0,
        }
    }

    /// The roller touches one ring only and carries no load between the rings.
    fn one_ring(&self, f_rad: f64) -> RollerLoad {
        let qe = (self.b_over_a * f_rad).max(0.0);
        let qi = (-self.b * f_rad).max(0.0);
        RollerLoad {
            outer: qe,
            inner: qi,
            stiffness: 0.0,
        }
    }

    /// The loads of a diverged state (a non-finite approach): non-finite, which the coupled
    /// model's guard reports.
    const NON_FINITE: RollerLoad = RollerLoad {
        outer: f64::NAN,
        inner: f64::NAN,
        stiffness: 0.0,
    };

    /// Safeguarded scalar Newton in t = δ_o on h(t) = t + (a t^(10/9) − β)^0.9 − δ, increasing on
    /// [t_min, δ] with h(t_min) < 0 ≤ h(δ); used where the polynomial Newton would leave the
    /// domain (rollers at the edge of the loaded zone).
    fn loads_bracketed(&self, delta: f64, f_rad: f64) -> RollerLoad {
        // A non-finite approach (a diverged state) has no solution: non-finite loads, which the
        // coupled model's guard reports (and no bracket, whose clamp would panic on NaN).
        if !delta.is_finite() {
            return Self::NON_FINITE;
        }
        let k = self.k;
        let beta = self.b * f_rad / k;
        let (t_min, threshold) = if beta > 0.0 {
            let t_min = (beta / self.a).powf(0.9);
            (t_min, t_min)
        } else {
            (0.0, (-beta).powf(0.9))
        };
        if delta <= threshold {
            return self.one_ring(f_rad);
        }
        let (mut lo, mut hi) = (t_min, delta);
        let mut t = (delta / (1.0 + self.a_pow)).clamp(lo, hi);
        let mut dh = 1.0 + self.a_pow;
        for _ in 0..200 {
            let t19 = t.powf(1.0 / 9.0);
            let s = self.a * t * t19 - beta; // Q_i / K
            let (h, d) = if s > 0.0 {
                let s09 = s.powf(0.9);
                (t + s09 - delta, 1.0 + self.a * t19 * s09 / s)
            } else {
                (t - delta, f64::INFINITY)
            };
            dh = d;
            if h == 0.0 {
                break;
            }
            if h > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            // At or below the threshold (s ≤ 0) there is no Newton step: bisect. (Ending the loop
            // here would leave a start clamped to t_min with the one-ring loads although δ_n is
            // above the threshold.)
            let mut next = if d.is_finite() {
                t - h / d
            } else {
                0.5 * (lo + hi)
            };
            if !(next >= lo && next <= hi) {
                next = 0.5 * (lo + hi);
            }
            let step = (next - t).abs();
            t = next;
            if step <= 1e-13 * delta || hi - lo <= 1e-13 * delta {
                break;
            }
        }
        let t19 = t.powf(1.0 / 9.0);
        let qe = k * t * t19;
        let qi = (self.a * qe - self.b * f_rad).max(0.0);
        RollerLoad {
            outer: qe,
            inner: qi,
            stiffness: k * (10.0 / 9.0) * t19 / dh,
        }
    }
}

/// Inner-ring displacement relative to the outer ring, m.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RingDisplacement {
    /// Horizontal (longitudinal) component, towards outer-raceway angle +90°.
    pub horizontal: f64,
    /// Vertical component, towards position 0 (the top).
    pub vertical: f64,
    /// Axial component; positive closes row 1 and opens row 2 (the sign of eq. 9).
    pub axial: f64,
}

impl RingDisplacement {
    pub fn as_array(&self) -> [f64; 3] {
        [self.horizontal, self.vertical, self.axial]
    }
    pub fn from_array(a: [f64; 3]) -> Self {
        RingDisplacement {
            horizontal: a[0],
            vertical: a[1],
            axial: a[2],
        }
    }
}

/// Tilt (misalignment) of the inner ring's axis relative to the outer ring's: the slopes of the
/// inner ring's radial displacement along the bearing's axial coordinate, rad (small angles).
/// A rigid ring that tilts so also moves axially by −r·(slope · e_r) at radius r: with the
/// tapered rows' contact angle this is what gives a double-row bearing its moment stiffness.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RingTilt {
    /// d(horizontal displacement)/d(axial coordinate).
    pub horizontal: f64,
    /// d(vertical displacement)/d(axial coordinate).
    pub vertical: f64,
}

/// Running state that sets the body forces on the rollers.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Operating {
    /// Cage angular speed ω_c, rad/s (0: at rest).
    pub cage_angular_speed: f64,
    /// Include roller weight (radial component m g cos φ).
    pub gravity: bool,
}

/// One evaluation of a whole bearing.
#[derive(Debug, Clone)]
pub struct BearingEvaluation {
    /// `rollers[row][j]`: loads of roller j (roller 0 is at the cage angle) of row 0 (row 1) and
    /// row 1 (row 2).
    pub rollers: [Vec<RollerLoad>; 2],
    /// Roller angles φ (from the top, clockwise positive), rad, same layout.
    pub angles: [Vec<f64>; 2],
    /// Force that the rollers exert on the inner ring: [horizontal, vertical, axial], N.
    pub force_on_inner: [f64; 3],
    /// Generalised force of the rollers on the inner ring conjugate to its tilt
    /// [`RingTilt`] [horizontal, vertical], N·m: the bearing's moment on the journal.
    pub moment_on_inner: [f64; 2],
    /// Tangent stiffness −∂F/∂d, N/m, symmetric (row-major 3×3), when requested.
    pub stiffness: [[f64; 3]; 3],
    /// Per roller, the state of the last solution of its contact law, (u, w) =
    /// (δ_o^(1/9), δ_i^(1/9)) with what scales it to a new approach: the next evaluation's
    /// Newton start ((0, 0): none).
    warm: [Vec<WarmStart>; 2],
    /// Per-roller intermediate values of one row (see [`BearingModel::evaluate_tilted`]).
    scratch: RowScratch,
}

/// One row's per-roller values between the passes of [`BearingModel::evaluate_tilted`].
#[derive(Debug, Clone, Default)]
struct RowScratch {
    cphi: Vec<f64>,
    sphi: Vec<f64>,
    delta: Vec<f64>,
    f_rad: Vec<f64>,
    beta: Vec<f64>,
    start: Vec<[f64; 2]>,
    warm_used: Vec<bool>,
    /// Rollers squeezed between the rings (δ_n > 0), in roller order (the first of them).
    squeezed: Vec<usize>,
}

impl BearingEvaluation {
    pub fn new(z: usize) -> Self {
        BearingEvaluation {
            rollers: [
                vec![RollerLoad::default(); z],
                vec![RollerLoad::default(); z],
            ],
            angles: [vec![0.0; z], vec![0.0; z]],
            force_on_inner: [0.0; 3],
            moment_on_inner: [0.0; 2],
            stiffness: [[0.0; 3]; 3],
            warm: [vec![WarmStart::default(); z], vec![WarmStart::default(); z]],
            scratch: RowScratch {
                cphi: vec![0.0; z],
                sphi: vec![0.0; z],
                delta: vec![0.0; z],
                f_rad: vec![0.0; z],
                beta: vec![0.0; z],
                start: vec![[0.0; 2]; z],
                warm_used: vec![false; z],
                squeezed: vec![0; z],
            },
        }
    }

    /// Largest roller–outer-raceway load over both rows, N.
    pub fn max_outer(&self) -> f64 {
        self.rollers
            .iter()
            .flatten()
            .map(|r| r.outer)
            .fold(0.0, f64::max)
    }
}

/// A bearing ready for repeated evaluation: geometry, contact law and the rollers' base angles.
#[derive(Debug, Clone)]
pub struct BearingModel {
    pub geometry: BearingGeometry,
    pub law: RollerContactLaw,
    /// cos/sin of 2πj/Z (+ row phase for row 2), per row.
    base_cos: [Vec<f64>; 2],
    base_sin: [Vec<f64>; 2],
    base_angle: [Vec<f64>; 2],
    cos_e: f64,
    sin_e: f64,
    /// Normal clearance per roller, (C_r/2) cos α_e.
    normal_clearance: f64,
    /// Per row, ∂δ/∂(tilt · e_r): the lever of a tilt on the roller's approach,
    /// a_k cos α_e − s_k R_c sin α_e with a_k the row's axial position (row 1 outboard, −e) and
    /// R_c the cup contact radius. Both rows' levers point away from the bearing centre by
    /// e cos α_e + R_c sin α_e: the O (back-to-back) arrangement's pressure-centre spread.
    tilt_lever: [f64; 2],
    /// Per row, the axial position a_k of the roller centres, m.
    row_axial: [f64; 2],
}

/// Axial sign of each row in eq. 9: row 1 closes with +δ_a, row 2 with −δ_a.
pub const ROW_AXIAL_SIGN: [f64; 2] = [1.0, -1.0];

impl BearingModel {
    pub fn new(geometry: BearingGeometry) -> Self {
        let z = geometry.z;
        let mut base_cos = [Vec::with_capacity(z), Vec::with_capacity(z)];
        let mut base_sin = [Vec::with_capacity(z), Vec::with_capacity(z)];
        let mut base_angle = [Vec::with_capacity(z), Vec::with_capacity(z)];
        for (row, phase) in [0.0, geometry.row_phase].into_iter().enumerate() {
            for j in 0..z {
                let a = phase + 2.0 * std::f64::consts::PI * j as f64 / z as f64;
                base_cos[row].push(a.cos());
                base_sin[row].push(a.sin());
                base_angle[row].push(a);
            }
        }
        let (cos_e, sin_e) = (geometry.alpha_outer.cos(), geometry.alpha_outer.sin());
        let row_axial = ROW_AXIAL_SIGN.map(|s| -s * geometry.row_offset);
        let tilt_lever = [0, 1].map(|k| {
            row_axial[k] * cos_e - ROW_AXIAL_SIGN[k] * geometry.cup_contact_radius * sin_e
        });
        BearingModel {
            tilt_lever,
            row_axial,
            law: RollerContactLaw::new(&geometry),
            cos_e: geometry.alpha_outer.cos(),
            sin_e: geometry.alpha_outer.sin(),
            normal_clearance: 0.5 * geometry.radial_clearance * geometry.alpha_outer.cos(),
            base_cos,
            base_sin,
            base_angle,
            geometry,
        }
    }

    /// Evaluate every roller of both rows for ring displacement `d` with the cages at angles
    /// `cage_angle` (rad, of roller 0 of each row). Writes into `out` (no allocation, one
    /// `sin_cos` per row: roller angles come from precomputed base angles by the addition
    /// theorem); the stiffness matrix is filled only when `with_stiffness`. This is the routine
    /// the quasi-static solver and the dynamics core both call. Each roller's contact Newton
    /// starts from its solution in the previous evaluation with the same `out` (successive time
    /// steps or solver iterations are close), see [`RollerContactLaw::loads_warm`].
    pub fn evaluate(
        &self,
        d: &RingDisplacement,
        cage_angle: [f64; 2],
        op: &Operating,
        with_stiffness: bool,
        out: &mut BearingEvaluation,
    ) {
        self.evaluate_damped(d, None, cage_angle, op, with_stiffness, out)
    }

    /// [`BearingModel::evaluate`] with the inner ring moving at `d_dot` (m/s, same frame) relative
    /// to the outer ring: every roller loaded between the rings adds the contact damping force
    /// β k_j δ̇_j along its cup normal (k_j = dQ_e/dδ, β = [`BearingGeometry::contact_damping`],
    /// δ̇_j the approach rate), clipped so that a contact never pulls (Q_e ≥ 0); the cone and
    /// rib loads follow from the roller's balance with the damped Q_e. `None`: no damping (the
    /// quasi-static solver). Summed over the rollers this is β K_t ḋ for the rollers in contact:
    /// stiffness-proportional damping of the bearing as a whole.
    pub fn evaluate_damped(
        &self,
        d: &RingDisplacement,
        d_dot: Option<&RingDisplacement>,
        cage_angle: [f64; 2],
        op: &Operating,
        with_stiffness: bool,
        out: &mut BearingEvaluation,
    ) {
        const NO_TILT: RingTilt = RingTilt {
            horizontal: 0.0,
            vertical: 0.0,
        };
        self.evaluate_tilted(
            d,
            &NO_TILT,
            d_dot.map(|v| (v, &NO_TILT)),
            cage_angle,
            op,
            with_stiffness,
            out,
        )
    }

    /// [`BearingModel::evaluate_damped`] with the inner ring also tilted by `tilt` (and tilting
    /// at the rate given with the velocity): each row's roller centres sit at their axial
    /// position a_k, so a tilt moves them radially by a_k·tilt and, at the cup contact radius,
    /// axially (see [`RingTilt`]). Fills [`BearingEvaluation::moment_on_inner`]. With zero tilt
    /// the forces are bit-identical to the untilted evaluation. **Stated simplification:** the
    /// tilt acts on each roller as a whole (its approach at the roller's centre, through the
    /// aligned contact law); its load distribution along the roller (edge loading) is the
    /// life's, from the laminae (against the standard's tilted-lamina statics the static life
    /// differs by at most 3 % for 0.2–1 mrad, tests/laminae_golden.rs).
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_tilted(
        &self,
        d: &RingDisplacement,
        tilt: &RingTilt,
        d_dot: Option<(&RingDisplacement, &RingTilt)>,
        cage_angle: [f64; 2],
        op: &Operating,
        with_stiffness: bool,
        out: &mut BearingEvaluation,
    ) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx) = Avx::detect() {
            // SAFETY: the token proves that this CPU has AVX.
            return unsafe {
                self.evaluate_tilted_avx(avx, d, tilt, d_dot, cage_angle, op, with_stiffness, out)
            };
        }
        self.evaluate_tilted_impl(
            Portable,
            d,
            tilt,
            d_dot,
            cage_angle,
            op,
            with_stiffness,
            out,
        )
    }

    /// [`BearingModel::evaluate_tilted`] compiled with AVX enabled (see [`crate::cpu`]: the
    /// same bits).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[allow(clippy::too_many_arguments)]
    fn evaluate_tilted_avx(
        &self,
        avx: Avx,
        d: &RingDisplacement,
        tilt: &RingTilt,
        d_dot: Option<(&RingDisplacement, &RingTilt)>,
        cage_angle: [f64; 2],
        op: &Operating,
        with_stiffness: bool,
        out: &mut BearingEvaluation,
    ) {
        self.evaluate_tilted_impl(avx, d, tilt, d_dot, cage_angle, op, with_stiffness, out)
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn evaluate_tilted_impl<I: Isa>(
        &self,
        isa: I,
        d: &RingDisplacement,
        tilt: &RingTilt,
        d_dot: Option<(&RingDisplacement, &RingTilt)>,
        cage_angle: [f64; 2],
        op: &Operating,
        with_stiffness: bool,
        out: &mut BearingEvaluation,
    ) {
        let tilt_rate = d_dot.map_or(RingTilt::default(), |(_, t)| *t);
        let d_dot = d_dot.map(|(v, _)| v);
        let beta = self.geometry.contact_damping;
        let fc = self.geometry.centrifugal_force(op.cage_angular_speed);
        let weight = if op.gravity {
            self.geometry.roller_mass * G
        } else {
            0.0
        };
        let mut f = [0.0; 3];
        let mut m = [0.0; 2];
        let mut kmat = [[0.0; 3]; 3];
        // The rows' cages usually share one angle (the dynamics core passes the same): one
        // sin_cos then.
        let first = cage_angle[0].sin_cos();
        let cage_sin_cos = [
            first,
            if cage_angle[1].to_bits() == cage_angle[0].to_bits() {
                first
            } else {
                cage_angle[1].sin_cos()
            },
        ];
        for row in 0..2 {
            let lever = self.tilt_lever[row];
            let a_k = self.row_axial[row];
            let (sc, cc) = cage_sin_cos[row];
            let s_ax = ROW_AXIAL_SIGN[row];
            let axial_part = s_ax * d.axial * self.sin_e - self.normal_clearance;
            let axial_rate = d_dot.map_or(0.0, |v| s_ax * v.axial * self.sin_e);
            let rollers = &mut out.rollers[row];
            let angles = &mut out.angles[row];
            let warm = &mut out.warm[row];
            let sr = &mut out.scratch;
            let z = self.geometry.z;
            let law = &self.law;
            // Slices of length z up front: no bounds checks or reloads in the loops.
            let (rollers, warm, angles) = (&mut rollers[..z], &mut warm[..z], &mut angles[..z]);
            let (cphi_s, sphi_s) = (&mut sr.cphi[..z], &mut sr.sphi[..z]);
            let (delta_s, f_rad_s, beta_s) =
                (&mut sr.delta[..z], &mut sr.f_rad[..z], &mut sr.beta[..z]);
            let (start_s, warm_used_s) = (&mut sr.start[..z], &mut sr.warm_used[..z]);
            let (base_cos, base_sin) = (&self.base_cos[row][..z], &self.base_sin[row][..z]);
            let squeezed = &mut sr.squeezed[..z];
            let mut n_squeezed = 0;
            // Pass 1: every roller's approach and body force (branch-free, so it vectorises).
            let (dv, dh) = (d.vertical * self.cos_e, d.horizontal * self.cos_e);
            let (tv, th) = (lever * tilt.vertical, lever * tilt.horizontal);
            for j in 0..z {
                // φ = cage angle + base angle, by the addition theorem (no trig per roller).
                let (bc, bs) = (base_cos[j], base_sin[j]);
                let (c, s) = (cc * bc - sc * bs, sc * bc + cc * bs);
                cphi_s[j] = c;
                sphi_s[j] = s;
                delta_s[j] = (dv * c + dh * s) + axial_part + (tv * c + th * s);
                f_rad_s[j] = fc - weight * c;
            }
            // The unloaded rollers' loads, and the squeezed ones' Newton starts.
            for j in 0..z {
                let (delta, f_rad) = (delta_s[j], f_rad_s[j]);
                // As in `RollerContactLaw::loads_warm`: approach ≤ 0, the rings do not squeeze
                // the roller.
                if delta <= 0.0 {
                    warm[j] = WarmStart::default();
                    rollers[j] = law.one_ring(f_rad);
                } else {
                    beta_s[j] = law.b * f_rad / law.k;
                    (start_s[j], warm_used_s[j]) = match law.profile.as_deref() {
                        Some(p) => law.newton_start_profiled(p, delta, &mut warm[j]),
                        None => law.newton_start(delta, &mut warm[j].uw),
                    };
                    squeezed[n_squeezed] = j;
                    n_squeezed += 1;
                }
            }
            // Pass 2: the squeezed rollers' contact laws, four (eight with AVX) at a time.
            for idx in squeezed[..n_squeezed].chunks(RollerContactLaw::squeezed_batch::<I>()) {
                law.solve_squeezed(
                    isa,
                    idx,
                    delta_s,
                    f_rad_s,
                    beta_s,
                    start_s,
                    warm_used_s,
                    rollers,
                    warm,
                );
            }
            // Pass 3: contact damping of the rollers loaded between the rings (stiffness > 0:
            // squeezed ones; the others carry the one-ring loads, stiffness 0), and every
            // roller's outer-raceway load into `qe_s` (reusing the approach's slots).
            if let Some(v) = d_dot.filter(|_| beta > 0.0) {
                let (rv, rh) = (v.vertical * self.cos_e, v.horizontal * self.cos_e);
                let (trv, trh) = (lever * tilt_rate.vertical, lever * tilt_rate.horizontal);
                for &j in &squeezed[..n_squeezed] {
                    let r = &mut rollers[j];
                    if r.stiffness > 0.0 {
                        let (c, s) = (cphi_s[j], sphi_s[j]);
                        let rate = (rv * c + rh * s) + axial_rate + (trv * c + trh * s);
                        let qe = (r.outer + beta * r.stiffness * rate).max(0.0);
                        r.outer = qe;
                        r.inner = (law.a * qe - law.b * f_rad_s[j]).max(0.0);
                    }
                }
            }
            let qe_s = delta_s;
            for (q, r) in qe_s.iter_mut().zip(rollers.iter()) {
                *q = r.outer;
            }
            if with_stiffness {
                for (j, r) in rollers.iter().enumerate() {
                    if r.stiffness > 0.0 {
                        let g = [
                            sphi_s[j] * self.cos_e,
                            cphi_s[j] * self.cos_e,
                            s_ax * self.sin_e,
                        ];
                        for (p, kp) in kmat.iter_mut().enumerate() {
                            for (q, kpq) in kp.iter_mut().enumerate() {
                                *kpq += r.stiffness * g[p] * g[q];
                            }
                        }
                    }
                }
            }
            // Pass 4: the forces on the inner ring, on four lanes (roller j in lane j mod 4,
            // reduced pairwise: the same bits on every CPU path). Per roller, with
            // g = (sin φ cos α, cos φ cos α, ±sin α): the force −Q_e g + F_rad e_r and the moment
            // conjugate to the tilt, (F_rad a_k − Q_e lever) e_r.
            let levers = RowLevers {
                cos_e: self.cos_e,
                a_k,
                lever,
            };
            let [fs, fcs, qs, ms, mc] = row_sums(
                isa,
                &levers,
                &cphi_s[..z],
                &sphi_s[..z],
                &f_rad_s[..z],
                &qe_s[..z],
            );
            f[0] += fs;
            f[1] += fcs;
            f[2] -= s_ax * self.sin_e * qs;
            m[0] += ms;
            m[1] += mc;
            let base_angle = &self.base_angle[row][..z];
            for (a, &b) in angles.iter_mut().zip(base_angle) {
                *a = cage_angle[row] + b;
            }
        }
        out.force_on_inner = f;
        out.moment_on_inner = m;
        if with_stiffness {
            out.stiffness = kmat;
        }
    }
}

/// One Newton step of the lanes still running (`run`), as the scalar loop takes it: a lane
/// whose step leaves u, w > 0 stops and is marked `failed`, the others move to (u + du, w + dw)
/// and stop once both steps are below `tol` of the new u and w.
#[inline(always)]
fn newton_lane_step<I: Isa>(
    isa: I,
    (u, w): (&mut I::F64x4, &mut I::F64x4),
    (du, dw): (I::F64x4, I::F64x4),
    run: &mut I::F64x4,
    failed: &mut I::F64x4,
    tol: I::F64x4,
) {
    let zero = isa.splat(0.0);
    let (un, wn) = (*u + du, *w + dw);
    let inside = un.gt(zero) & wn.gt(zero);
    *failed = *failed | inside.and_not(*run);
    *run = *run & inside;
    *u = run.select(un, *u);
    *w = run.select(wn, *w);
    let done = du.abs().le(tol * *u) & dw.abs().le(tol * *w);
    *run = done.and_not(*run);
}

/// The lane Newtons' result: (u, w, did not fail) per group.
#[inline(always)]
fn newton_groups<V: F64x4, const G: usize>(
    u: [V; G],
    w: [V; G],
    failed: [V; G],
) -> NewtonGroups<G> {
    (
        u.map(F64x4::to_array),
        w.map(F64x4::to_array),
        failed.map(|f| {
            let f = f.bitmask();
            std::array::from_fn(|l| f & (1 << l) == 0)
        }),
    )
}

/// What pass 4 of [`BearingModel::evaluate_tilted`] needs of a row: cos α_e, the row's axial
/// position a_k and its tilt lever.
#[derive(Debug, Clone, Copy)]
struct RowLevers {
    cos_e: f64,
    a_k: f64,
    lever: f64,
}

/// Pass 4 of a row: over its rollers, the sums of (F_rad − Q_e cos α) sin φ,
/// (F_rad − Q_e cos α) cos φ, Q_e, and of the tilt arm (F_rad a_k − Q_e lever) times sin φ and
/// cos φ, on four lanes (roller j in lane j mod 4), each lane reduced pairwise: the same bits
/// on every CPU path. The AVX copy runs the four lanes in one register (the compiler kept the
/// lane loop scalar, with its accumulators in memory: 27 instructions per roller, 16 % of the
/// bearing); the tail and the portable path run the same operations lane by lane. A function
/// of slices, so that the compiler knows they do not overlap.
#[inline(always)]
fn row_sums<I: Isa>(
    isa: I,
    lv: &RowLevers,
    cphi: &[f64],
    sphi: &[f64],
    f_rad: &[f64],
    outer: &[f64],
) -> [f64; 5] {
    let z = cphi.len();
    let (sphi, f_rad, outer) = (&sphi[..z], &f_rad[..z], &outer[..z]);
    let mut v = [isa.splat(0.0); 5];
    let (cos_e, a_k, lever) = (isa.splat(lv.cos_e), isa.splat(lv.a_k), isa.splat(lv.lever));
    let ld = |x: &[f64], j: usize| {
        let four: &[f64; 4] = x[j..j + 4].try_into().expect("four elements");
        isa.load(*four)
    };
    let mut done = 0;
    while done + 4 <= z {
        let j = done;
        let (c, s, fr, q) = (ld(cphi, j), ld(sphi, j), ld(f_rad, j), ld(outer, j));
        let radial = fr - q * cos_e;
        let arm = fr * a_k - q * lever;
        v[0] = v[0] + radial * s;
        v[1] = v[1] + radial * c;
        v[2] = v[2] + q;
        v[3] = v[3] + arm * s;
        v[4] = v[4] + arm * c;
        done += 4;
    }
    let mut acc = v.map(F64x4::to_array);
    for j in done..z {
        let (c, s, fr, q, l) = (cphi[j], sphi[j], f_rad[j], outer[j], j % 4);
        let radial = fr - q * lv.cos_e;
        let arm = fr * lv.a_k - q * lv.lever;
        acc[0][l] += radial * s;
        acc[1][l] += radial * c;
        acc[2][l] += q;
        acc[3][l] += arm * s;
        acc[4][l] += arm * c;
    }
    acc.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{self, BearingSpec};

    /// Deterministic uniform numbers in [0, 1) (xorshift64).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn law() -> RollerContactLaw {
        let spec = config::load::<BearingSpec>("bearing", "tbu-130x240x160")
            .unwrap()
            .value;
        // The straight roller's law: the batched path that these tests pin is Palmgren's.
        RollerContactLaw::straight(&BearingGeometry::from_spec(&spec))
    }

    /// The batched contact law (four portable lanes; one or two groups of four AVX lanes, 1 to
    /// 8 rollers per batch) against the scalar one, to the bit, over approaches from
    /// unloaded through the one-ring threshold to heavy load, body forces of both signs, warm
    /// starts near, far and absent, and a non-finite approach: every field of every load and
    /// every written-back warm start identical (the coupled model's results depend on it).
    #[test]
    fn four_lane_contact_law_equals_the_scalar_one_to_the_bit() {
        batched_law_equals_the_scalar_one_to_the_bit(&law());
    }

    /// [`four_lane_contact_law_equals_the_scalar_one_to_the_bit`] for the shipped bearing's
    /// crowned roller (its tabulated law, approaches inside and past the table).
    #[test]
    fn four_lane_crowned_contact_law_equals_the_scalar_one_to_the_bit() {
        let spec = config::load::<BearingSpec>("bearing", "tbu-130x240x160")
            .unwrap()
            .value;
        let law = RollerContactLaw::new(&BearingGeometry::from_spec(&spec));
        assert!(law.profile.is_some(), "the shipped roller is crowned");
        batched_law_equals_the_scalar_one_to_the_bit(&law);
    }

    fn batched_law_equals_the_scalar_one_to_the_bit(law: &RollerContactLaw) {
        let mut next = uniform(0x9e37_79b9_7f4a_7c15u64);
        // The portable four lanes, and the AVX copy where the CPU has AVX.
        // (`host_has_avx`: see build.rs; without AVX only the portable lanes exist.)
        let paths: &[bool] = if cfg!(host_has_avx) {
            assert!(crate::cpu::avx_available(), "built with AVX, run without");
            &[false, true]
        } else {
            &[false]
        };
        let mut checked = 0;
        for case in 0..4000 {
            let n = 1 + case % 8;
            let mut delta = [0.0; 8];
            let mut f_rad = [0.0; 8];
            let mut uw = vec![WarmStart::default(); n];
            for l in 0..n {
                delta[l] = match case % 7 {
                    0 => -1e-6 * next(),
                    1 => 1e-9 * next(),
                    2 => f64::NAN,
                    _ => 1e-7 * (1.0 + 600.0 * next() * next()),
                };
                if case % 11 == 3 {
                    delta[l] = 0.0;
                }
                f_rad[l] = 400.0 * (next() - 0.3);
                // Warm starts: none, a nearby solution, or one far off.
                let base = law.loads_warm(delta[l].abs().max(1e-8), f_rad[l], &mut uw[l]);
                let _ = base;
                let [u, w] = uw[l].uw;
                match case % 3 {
                    0 => uw[l] = WarmStart::default(),
                    1 => {}
                    _ => uw[l].uw = [u * (0.5 + next()), w * (0.5 + next())],
                }
                if case % 13 == 5 {
                    uw[l].uw = [1e-3, 1e-9];
                }
            }
            let mut scalar_uw = uw.clone();
            let scalar: Vec<RollerLoad> = (0..n)
                .map(|l| law.loads_warm(delta[l], f_rad[l], &mut scalar_uw[l]))
                .collect();
            for &avx in paths {
                let mut uw = uw.clone();
                let mut out = [RollerLoad::default(); 8];
                if avx {
                    let avx = crate::cpu::Avx::detect().expect("checked above");
                    law.loads_warm_batched(avx, &delta, &f_rad, &mut uw, &mut out[..n]);
                } else {
                    law.loads_warm_batched(Portable, &delta, &f_rad, &mut uw, &mut out[..n]);
                }
                for l in 0..n {
                    let (a, b) = (scalar[l], out[l]);
                    let bits = |r: RollerLoad| [r.outer, r.inner, r.stiffness].map(|v| v.to_bits());
                    assert_eq!(
                        bits(a),
                        bits(b),
                        "case {case} lane {l} (AVX {avx}): {a:?} vs {b:?}"
                    );
                    let bits =
                        |s: WarmStart| [s.uw[0], s.uw[1], s.delta, s.inv_rate].map(f64::to_bits);
                    assert_eq!(
                        bits(scalar_uw[l]),
                        bits(uw[l]),
                        "case {case} lane {l} (AVX {avx}): warm start"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 18000 * paths.len());
    }

    /// Mean Newton iterations, from the previous solution as it is and from the scaled start,
    /// over 2000 rollers solved at an approach drawn by `delta0` and a body force in
    /// −120…280 N, then moved by a relative `rel` in approach and up to ±`df` N in body force;
    /// asserts that both starts reach the same solution (to 1e-12 of u and w: both stop after
    /// a step below 1e-9, leaving ~1e-17).
    fn warm_start_iterations(
        law: &RollerContactLaw,
        next: &mut impl FnMut() -> f64,
        rel: f64,
        delta0: fn(&mut dyn FnMut() -> f64) -> f64,
        df: f64,
    ) -> (f64, f64) {
        let solve = |delta: f64, beta: f64, start: [f64; 2]| match law.profile.as_deref() {
            Some(p) => law.newton_profiled_counted(p, delta, beta, start),
            None => law.newton_counted(delta, beta, start),
        };
        let (mut raw_iterations, mut scaled_iterations, mut cases) = (0, 0, 0);
        for _ in 0..2000 {
            let delta0 = delta0(next);
            let f_rad0 = 400.0 * (next() - 0.3);
            let mut warm = WarmStart::default();
            law.loads_warm(delta0, f_rad0, &mut warm);
            let delta = delta0 * (1.0 + rel * (2.0 * next() - 1.0));
            let f_rad = f_rad0 + df * (2.0 * next() - 1.0);
            let beta = law.b * f_rad / law.k;
            let Some((raw, n_raw)) = solve(delta, beta, warm.uw) else {
                continue;
            };
            let (start, was_warm) = match law.profile.as_deref() {
                Some(p) => law.newton_start_profiled(p, delta, &mut warm),
                None => law.newton_start(delta, &mut warm.uw),
            };
            assert!(was_warm);
            let (scaled, n_scaled) = solve(delta, beta, start).unwrap();
            for k in 0..2 {
                assert!(
                    (raw[k] - scaled[k]).abs() <= 1e-12 * raw[k],
                    "{raw:?} {scaled:?}"
                );
            }
            raw_iterations += n_raw;
            scaled_iterations += n_scaled;
            cases += 1;
        }
        assert!(cases > 1900);
        let per_call = |n: usize| n as f64 / cases as f64;
        let (raw, scaled) = (per_call(raw_iterations), per_call(scaled_iterations));
        eprintln!("relative change {rel:e}: {raw:.2} → {scaled:.2} iterations ({cases} rollers)");
        (raw, scaled)
    }

    /// The warm start scaled to the new approach ([`RollerContactLaw::newton_start`]) against
    /// the previous solution as it is, for a roller whose approach changes by a step's worth
    /// (relative 1e-4 to 1e-2; at the automatic step the coupled model's rollers change by
    /// ~1e-3 per step) and whose body force changes by 1 N: the same solution, and fewer
    /// iterations.
    #[test]
    fn scaled_warm_start_saves_an_iteration() {
        let law = law();
        let mut next = uniform(0x2545_f491_4f6c_dd1du64);
        for rel in [1e-4, 1e-3, 1e-2] {
            let (raw, scaled) =
                warm_start_iterations(&law, &mut next, rel, |n| 1e-6 * (1.0 + 60.0 * n()), 1.0);
            // Measured: 2.06 → 2.03 (1e-4), 2.88 → 2.03 (1e-3), 2.99 → 2.07 (1e-2): two
            // iterations is the floor (the first step is never below 1e-9).
            let saved = if rel >= 1e-3 { 0.7 } else { 0.0 };
            assert!(
                scaled <= raw - saved,
                "relative change {rel:e}: {raw:.2} → {scaled:.2}"
            );
        }
    }

    /// [`scaled_warm_start_saves_an_iteration`] for the shipped bearing's crowned roller
    /// ([`RollerContactLaw::newton_start_profiled`]): its start scaled by the stored rate
    /// against the previous solution as it is, over approaches from light load (a few central
    /// laminae touching) to heavy, with the body force changed by up to ±0.05 N (a step's
    /// worth: the roller's weight, about 5 N, times the change of cos φ over a step, below
    /// 4e-3): the same solution, and fewer iterations.
    #[test]
    fn scaled_crowned_warm_start_saves_an_iteration() {
        let spec = config::load::<BearingSpec>("bearing", "tbu-130x240x160")
            .unwrap()
            .value;
        let law = RollerContactLaw::new(&BearingGeometry::from_spec(&spec));
        assert!(law.profile.is_some(), "the shipped roller is crowned");
        let mut next = uniform(0x5851_f42d_4c95_7f2du64);
        for rel in [1e-4, 1e-3, 1e-2] {
            let light_to_heavy = |n: &mut dyn FnMut() -> f64| 1e-6 * (0.5 + 60.0 * n() * n());
            let (raw, scaled) = warm_start_iterations(&law, &mut next, rel, light_to_heavy, 0.05);
            // Measured: 2.12 → 2.06 (1e-4), 2.90 → 2.11 (1e-3), 3.03 → 2.43 (1e-2). The crown's
            // law is not a power law, so the scaled start keeps a second-order error, which at
            // 1e-2 sometimes needs a third iteration (the straight roller's scaling is exact
            // without body force).
            let saved = if rel >= 1e-3 { 0.5 } else { 0.0 };
            assert!(
                scaled <= raw - saved,
                "relative change {rel:e}: {raw:.2} → {scaled:.2}"
            );
        }
    }
}
