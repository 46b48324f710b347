//! A rail as an Euler–Bernoulli beam (or a torsion bar) of finite length L with simply supported
//! ends, by modal superposition: w(x, t) = Σ_k q_k(t) sin(kπx/L), k = 1..N.
//!
//! The modes are orthogonal with modal mass μL/2 and modal stiffness EI(kπ/L)⁴·L/2 (bending) or
//! GJ(kπ/L)²·L/2 (torsion, μ = polar mass inertia per metre). Point forces enter through the mode
//! shapes at their position. Discrete supports and wheels are external to the beam.
//!
//! The number of modes is chosen from a cut-off frequency: every mode whose free-beam frequency
//! lies below `f_max` is kept (the issue requires at least every mode up to 2 kHz).

pub use super::dot::{dot1, dot2};
use std::f64::consts::PI;
use wide::f64x4;

/// What the beam's modes describe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeamKind {
    /// Bending with stiffness EI (N·m²) and mass per metre μ (kg/m).
    Bending,
    /// Saint-Venant torsion with stiffness GJ (N·m²) and polar inertia per metre μ (kg·m).
    Torsion,
}

#[derive(Debug, Clone)]
pub struct ModalBeam {
    pub kind: BeamKind,
    pub length: f64,
    /// μ: mass (or polar inertia) per metre.
    pub mass_per_length: f64,
    /// EI or GJ.
    pub stiffness: f64,
    /// Modal mass, the same for every mode: μL/2.
    pub modal_mass: f64,
    /// Modal stiffness per mode.
    pub modal_stiffness: Vec<f64>,
    /// Natural angular frequency per mode, rad/s.
    pub omega: Vec<f64>,
}

impl ModalBeam {
    /// Beam with every mode below `f_max` (Hz), at least `min_modes`.
    pub fn new(
        kind: BeamKind,
        length: f64,
        mass_per_length: f64,
        stiffness: f64,
        f_max: f64,
        min_modes: usize,
    ) -> Self {
        let wmax = 2.0 * PI * f_max;
        // Highest k with ω_k ≤ ω_max.
        let kmax = match kind {
            BeamKind::Bending => {
                (length / PI) * (wmax / (stiffness / mass_per_length).sqrt()).sqrt()
            }
            BeamKind::Torsion => (length / PI) * wmax / (stiffness / mass_per_length).sqrt(),
        };
        let n = (kmax.floor() as usize).max(min_modes).max(1);
        let modal_mass = mass_per_length * length / 2.0;
        let mut modal_stiffness = Vec::with_capacity(n);
        let mut omega = Vec::with_capacity(n);
        for k in 1..=n {
            let kn = k as f64 * PI / length;
            let ks = match kind {
                BeamKind::Bending => stiffness * kn.powi(4) * length / 2.0,
                BeamKind::Torsion => stiffness * kn * kn * length / 2.0,
            };
            modal_stiffness.push(ks);
            omega.push((ks / modal_mass).sqrt());
        }
        ModalBeam {
            kind,
            length,
            mass_per_length,
            stiffness,
            modal_mass,
            modal_stiffness,
            omega,
        }
    }

    pub fn modes(&self) -> usize {
        self.modal_stiffness.len()
    }

    /// Mode shapes sin(kπx/L), k = 1..N, at `x` (m from the beam's start), written into `out`
    /// by the Chebyshev recurrence sin((k+1)θ) = 2 cos θ sin(kθ) − sin((k−1)θ): one sin_cos per
    /// call. Outside [0, L] the shapes are zero.
    pub fn shapes(&self, x: f64, out: &mut [f64]) {
        let n = self.modes();
        debug_assert!(out.len() >= n);
        self.shapes_up_to(x, &mut out[..n]);
    }

    /// sin(kπx/L) for k = 1..=out.len(), whatever the beam's own mode count (beams of one length
    /// share one evaluation; the first N values are those of [`ModalBeam::shapes`]).
    ///
    /// The Chebyshev recurrence run with stride 4, sin((k+4)θ) = 2 cos 4θ sin(kθ) − sin((k−4)θ),
    /// on four lanes at once: four independent chains a quarter as long as the sequential
    /// recurrence's one dependent chain (which was the costliest part of the coupled model's
    /// force evaluation outside the bearings and the track). The first eight values come from
    /// the sequential recurrence. A rounding error at one step grows at most linearly with the
    /// number of later steps (|sin(mφ)/sin φ| ≤ m), as for the sequential recurrence: the test
    /// bounds the error by 1e-12 up to k = 400, no worse than the sequential recurrence.
    pub fn shapes_up_to(&self, x: f64, out: &mut [f64]) {
        let n = out.len();
        if !(0.0..=self.length).contains(&x) {
            out.fill(0.0);
            return;
        }
        let theta = PI * x / self.length;
        let (s1, c1) = theta.sin_cos();
        let two_c = 2.0 * c1;
        let mut head = [0.0f64; 8];
        let (mut prev, mut cur) = (0.0, s1);
        for h in head.iter_mut() {
            *h = cur;
            let next = two_c * cur - prev;
            prev = cur;
            cur = next;
        }
        let m = n.min(8);
        out[..m].copy_from_slice(&head[..m]);
        if n <= 8 {
            return;
        }
        // cos 4θ from the library, not from sin 2θ: the recurrence's coefficient error grows
        // with k (1 − 2 sin² 2θ gave 4e-12 at k = 400, the direct cosine 5e-13).
        let two_c4 = f64x4::splat(2.0 * (4.0 * theta).cos());
        let mut prev = f64x4::from([head[0], head[1], head[2], head[3]]);
        let mut cur = f64x4::from([head[4], head[5], head[6], head[7]]);
        let mut chunks = out[8..].chunks_exact_mut(4);
        for o in &mut chunks {
            let next = two_c4 * cur - prev;
            o.copy_from_slice(&next.to_array());
            prev = cur;
            cur = next;
        }
        let rest = chunks.into_remainder();
        let next = (two_c4 * cur - prev).to_array();
        let r = rest.len();
        rest.copy_from_slice(&next[..r]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_matches_direct_sines() {
        let b = ModalBeam::new(BeamKind::Bending, 30.0, 60.64, 6.624e6, 2000.0, 1);
        let mut s = vec![0.0; b.modes()];
        for &x in &[0.0, 0.325, 7.77, 15.0, 29.99] {
            b.shapes(x, &mut s);
            for (k, v) in s.iter().enumerate() {
                let direct = ((k + 1) as f64 * PI * x / 30.0).sin();
                // Recurrence error grows ~k·ε; 1e-10 bounds it for a few hundred modes.
                assert!((v - direct).abs() < 1e-10, "k={k} x={x}: {v} vs {direct}");
            }
        }
    }

    /// The stride-4 recurrence against direct sines up to k = 400 (several times the mode counts
    /// used), at positions that include θ near multiples of π/4 (where sin 4θ ≈ 0 and a
    /// recurrence's error growth is largest): within 1e-12. Measured: 4.7e-13 at k ≤ 400 and
    /// 5.9e-14 at k ≤ 141; the sequential recurrence has 8.3e-13 and 6.5e-14 there.
    #[test]
    fn stride_four_recurrence_matches_direct_sines() {
        let b = ModalBeam::new(BeamKind::Bending, 30.0, 60.64, 6.624e6, 2000.0, 1);
        let mut s = vec![0.0; 400];
        let mut worst = 0.0f64;
        for &x in &[
            0.0,
            1e-9,
            0.325,
            7.5,
            7.5 + 1e-7,
            7.77,
            15.0,
            22.5,
            29.99,
            30.0,
        ] {
            for n in [1usize, 7, 8, 9, 12, 13, 400] {
                b.shapes_up_to(x, &mut s[..n]);
                for (k, v) in s[..n].iter().enumerate() {
                    let direct = ((k + 1) as f64 * PI * x / 30.0).sin();
                    worst = worst.max((v - direct).abs());
                }
            }
        }
        assert!(worst < 1e-12, "largest error {worst:e}");
    }

    #[test]
    fn mode_count_covers_the_cutoff() {
        // CHN60 vertical: √(EI/μ) = 330.5 m²/s; 2 kHz ⇒ kπ/L ≤ 6.166 rad/m ⇒ N = ⌊6.166·30/π⌋ = 58.
        let b = ModalBeam::new(BeamKind::Bending, 30.0, 60.64, 6.624e6, 2000.0, 1);
        assert_eq!(b.modes(), 58);
        assert!(*b.omega.last().unwrap() <= 2.0 * PI * 2000.0);
        let next = {
            let kn = 59.0 * PI / 30.0;
            (6.624e6 * kn.powi(4) / 60.64).sqrt()
        };
        assert!(next > 2.0 * PI * 2000.0);
    }
}

/// Equally spaced point supports on a simply supported modal beam, with the modal ↔ support
/// transforms done on folded coefficients (the hot path of every track force evaluation).
///
/// The window's S supports sit at x_s = (s + ½) L/S, so every mode shape there is
/// φ_k(x_s) = sin(k θ_s), θ_s = π(s + ½)/S, and with k = 2S m + r (0 ≤ r < 2S):
///
/// ```text
/// sin(k θ_s) = (−1)^m sin(r θ_s),   sin((2S − r) θ_s) = sin(r θ_s),   sin(2S m θ_s) = 0
/// ```
///
/// (2S θ_s = (2s + 1)π). Hence the support displacements of any number N of modes depend on S
/// folded coefficients only, q̃_j = Σ_{k → j} ±q_k (j = 1..S), w_s = Σ_j sin(j θ_s) q̃_j, and the
/// modal forces of support forces f_s are F_k = ±F̃_j, F̃_j = Σ_s sin(j θ_s) f_s (zero for the
/// modes with a node at every support). This is an exact identity: the same numbers as summing
/// over all N modes and all supports, in a different order of summation, with S × S instead of
/// S × N products per transform. A second exact symmetry halves that again:
/// sin(j θ_{S−1−s}) = (−1)^(j+1) sin(j θ_s), so the even and odd j give the supports s and
/// S − 1 − s together.
#[derive(Debug, Clone)]
pub struct SupportGrid {
    supports: usize,
    /// Supports computed directly: s = 0..half (their mirrors S − 1 − s follow).
    half: usize,
    /// Number of odd j (1, 3, …) among j = 1..S; the folded coefficients are stored with the
    /// odd j first, then the even j ("permuted order").
    n_odd: usize,
    /// Supports per column of `cols`: `half` rounded up to a multiple of [`LANES`] (the padding
    /// rows are zero and their results are dropped).
    half_pad: usize,
    /// Column-major table, `cols[p * half_pad + s] = sin(j_p θ_s)`, p in permuted order.
    cols: Vec<f64>,
    /// The same table by blocks of [`LANES`] folded coefficients, per parity (odd j, then even
    /// j), each parity padded with zeros to whole blocks and interleaved by support:
    /// `blocks[q][(s * nb_q + b) * LANES + i] = sin(j_{p(b, i)} θ_s)` for the nb_q blocks of
    /// parity q (so that several blocks' sums read one row per support).
    blocks: [Vec<f64>; 2],
    /// Per parity, the permuted position of each block's first lane, and how many of its lanes
    /// are real.
    block_start: [Vec<(usize, usize)>; 2],
}

impl SupportGrid {
    /// Supports at (s + ½) L/S, s = 0..S.
    pub fn new(supports: usize) -> Self {
        assert!(supports > 0);
        let s_n = supports;
        let half = s_n.div_ceil(2);
        let n_odd = s_n.div_ceil(2);
        let half_pad = half.next_multiple_of(LANES);
        let table = |p: usize, s: usize| {
            let j = Self::j_of(p, n_odd);
            let theta = PI * (s as f64 + 0.5) / s_n as f64;
            (j as f64 * theta).sin()
        };
        let mut cols = vec![0.0; s_n * half_pad];
        for p in 0..s_n {
            for s in 0..half {
                cols[p * half_pad + s] = table(p, s);
            }
        }
        let mut blocks = [Vec::new(), Vec::new()];
        let mut block_start = [Vec::new(), Vec::new()];
        for (q, (first, end)) in [(0, n_odd), (n_odd, s_n)].into_iter().enumerate() {
            block_start[q] = (first..end)
                .step_by(LANES)
                .map(|p0| (p0, (end - p0).min(LANES)))
                .collect();
            for s in 0..half {
                for &(p0, lanes) in &block_start[q] {
                    for i in 0..LANES {
                        blocks[q].push(if i < lanes { table(p0 + i, s) } else { 0.0 });
                    }
                }
            }
        }
        SupportGrid {
            supports,
            half,
            n_odd,
            half_pad,
            cols,
            blocks,
            block_start,
        }
    }

    /// j (1..S) of permuted position p.
    fn j_of(p: usize, n_odd: usize) -> usize {
        if p < n_odd {
            2 * p + 1
        } else {
            2 * (p - n_odd) + 2
        }
    }

    pub fn supports(&self) -> usize {
        self.supports
    }

    /// Σ_s sin²(j θ_s) for the folded coefficient j (1..S): S/2 for j < S, S for j = S
    /// (sin(S θ_s) = ±1). The table is orthogonal, Σ_s sin(j θ_s) sin(j' θ_s) = 0 for j ≠ j'
    /// (the DST-II basis), so a support law that is the same at every support and depends only
    /// on the rail's own motion there (the lateral fastener on fixed ground) acts on each
    /// folded coefficient alone: the modal forces of w ↦ k w are k · gram(j) · q̃_j, with no
    /// transform to the supports and back (see [`crate::dynamics::track_lateral`]).
    pub fn gram(&self, j: usize) -> f64 {
        debug_assert!((1..=self.supports).contains(&j));
        if j == self.supports {
            self.supports as f64
        } else {
            0.5 * self.supports as f64
        }
    }

    /// Folded coefficients of one modal vector in natural order: `out[j − 1] = Σ ±q[k − 1]`
    /// over the modes k that fold onto j (j = 1..S), summed from 0 in increasing k.
    ///
    /// The modes fold in runs: k = 2Sm + r gives j = r for r = 1..S (ascending) and
    /// j = 2S − r for r = S + 1..2S − 1 (descending), with the sign (−1)^m, and the mode
    /// r = 0 has a node at every support. So the fold is a few contiguous (or reversed)
    /// vector adds, no index table.
    #[inline(always)]
    pub fn fold_natural(&self, q: &[f64], out: &mut [f64]) {
        let sn = self.supports;
        let out = &mut out[..sn];
        out.fill(0.0);
        self.for_each_run(q.len(), |k0, len, ascending, positive| {
            let q = &q[k0..k0 + len];
            match (ascending, positive) {
                (true, true) => out[..len].iter_mut().zip(q).for_each(|(o, x)| *o += x),
                (true, false) => out[..len].iter_mut().zip(q).for_each(|(o, x)| *o -= x),
                (false, true) => out[sn - 1 - len..sn - 1]
                    .iter_mut()
                    .rev()
                    .zip(q)
                    .for_each(|(o, x)| *o += x),
                (false, false) => out[sn - 1 - len..sn - 1]
                    .iter_mut()
                    .rev()
                    .zip(q)
                    .for_each(|(o, x)| *o -= x),
            }
        });
    }

    /// `f[k − 1] −= ±ft[j − 1]` for every mode k = 1..f.len() that folds onto j, with `ft` in
    /// natural order (the transpose of [`SupportGrid::fold_natural`]); modes with a node at
    /// every support are left as they are.
    #[inline(always)]
    pub fn unfold_natural_sub(&self, ft: &[f64], f: &mut [f64]) {
        let sn = self.supports;
        let ft = &ft[..sn];
        self.for_each_run(f.len(), |k0, len, ascending, positive| {
            let f = &mut f[k0..k0 + len];
            match (ascending, positive) {
                (true, true) => f.iter_mut().zip(&ft[..len]).for_each(|(o, x)| *o -= x),
                (true, false) => f.iter_mut().zip(&ft[..len]).for_each(|(o, x)| *o += x),
                (false, true) => f
                    .iter_mut()
                    .zip(ft[sn - 1 - len..sn - 1].iter().rev())
                    .for_each(|(o, x)| *o -= x),
                (false, false) => f
                    .iter_mut()
                    .zip(ft[sn - 1 - len..sn - 1].iter().rev())
                    .for_each(|(o, x)| *o += x),
            }
        });
    }

    /// The runs of [`SupportGrid::fold_natural`] for `modes` modes, in increasing k:
    /// `run(first 0-based mode, length, ascending j, sign +)`.
    #[inline(always)]
    fn for_each_run(&self, modes: usize, mut run: impl FnMut(usize, usize, bool, bool)) {
        let sn = self.supports;
        let (mut k0, mut positive) = (0, true);
        while k0 < modes {
            let len = (modes - k0).min(sn);
            run(k0, len, true, positive);
            k0 += len;
            let len = modes.saturating_sub(k0).min(sn - 1);
            if len > 0 {
                run(k0, len, false, positive);
            }
            // Skip the mode k = 2S(m + 1): a node at every support.
            k0 += len + 1;
            positive = !positive;
        }
    }

    /// Natural-order vectors ([`SupportGrid::fold_natural`]) in the permuted, interleaved
    /// layout of [`SupportGrid::to_supports`]: `out[p][r] = nat[r][j_p − 1]`, odd j first.
    #[inline(always)]
    pub fn permute<const R: usize>(&self, nat: [&[f64]; R], out: &mut [[f64; R]]) {
        let (odd, even) = out[..self.supports].split_at_mut(self.n_odd);
        for (p, o) in odd.iter_mut().enumerate() {
            for r in 0..R {
                o[r] = nat[r][2 * p];
            }
        }
        for (p, o) in even.iter_mut().enumerate() {
            for r in 0..R {
                o[r] = nat[r][2 * p + 1];
            }
        }
    }

    /// The inverse of [`SupportGrid::permute`] for one vector: permuted `ft` (as
    /// [`SupportGrid::from_supports`] writes it) into natural order.
    #[inline(always)]
    pub fn unpermute(&self, ft: &[f64], nat: &mut [f64]) {
        let (odd, even) = ft[..self.supports].split_at(self.n_odd);
        for (p, &v) in odd.iter().enumerate() {
            nat[2 * p] = v;
        }
        for (p, &v) in even.iter().enumerate() {
            nat[2 * p + 1] = v;
        }
    }

    /// Support values of R folded vectors at once: `w[r][s] = Σ_j sin(j θ_s) q̃[j][r]`, with
    /// the folded vectors interleaved as [`SupportGrid::permute`] writes them (`q` has length S,
    /// `w[r]` length S).
    ///
    /// Register-blocked: [`LANES`] supports × R vectors of accumulators live in registers while
    /// the loop runs over the folded coefficients. Each accumulator still sums its terms in
    /// the order p = 0, 1, …, so the result is bit-identical to the plain double loop.
    #[inline]
    pub fn to_supports<const R: usize>(&self, q: &[[f64; R]], w: [&mut [f64]; R]) {
        crate::cpu::avx_dispatch!(
            self.to_supports_avx(q, w),
            self.to_supports_with::<Portable, R, 2>(q, w)
        )
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn to_supports_avx<const R: usize>(&self, q: &[[f64; R]], w: [&mut [f64]; R]) {
        self.to_supports_with::<Avx, R, 3>(q, w)
    }

    /// [`SupportGrid::to_supports`] with kernel `K`, `B` blocks of [`LANES`] supports at a time
    /// (B × R independent accumulators hide the add latency; each still sums over the folded
    /// coefficients in order, so B does not change a bit).
    #[inline(always)]
    fn to_supports_with<K: ColumnKernel, const R: usize, const B: usize>(
        &self,
        q: &[[f64; R]],
        w: [&mut [f64]; R],
    ) {
        let (sn, h, hp, no) = (self.supports, self.half, self.half_pad, self.n_odd);
        let (q_odd, q_even) = q[..sn].split_at(no);
        let (c_odd, c_even) = self.cols.split_at(no * hp);
        let mut s0 = 0;
        while s0 + B * LANES <= hp {
            let offsets = std::array::from_fn(|b| s0 + b * LANES);
            let odd = K::column_sums::<R, B>(c_odd, hp, offsets, q_odd);
            let even = K::column_sums::<R, B>(c_even, hp, offsets, q_even);
            for r in 0..R {
                Self::store_mirrored(sn, h, s0, &odd[r], &even[r], &mut *w[r]);
            }
            s0 += B * LANES;
        }
        while s0 < h {
            let odd = K::column_sums::<R, 1>(c_odd, hp, [s0], q_odd);
            let even = K::column_sums::<R, 1>(c_even, hp, [s0], q_even);
            for r in 0..R {
                Self::store_mirrored(sn, h, s0, &odd[r], &even[r], &mut *w[r]);
            }
            s0 += LANES;
        }
    }

    /// Support values from the odd-j and even-j sums of the supports s0.. (below `h`): odd j
    /// give sin(j θ_{S−1−s}) = +sin(j θ_s), even j −sin(j θ_s).
    #[inline(always)]
    fn store_mirrored(
        sn: usize,
        h: usize,
        s0: usize,
        odd: &[[f64; LANES]],
        even: &[[f64; LANES]],
        w: &mut [f64],
    ) {
        for (b, (o, e)) in odd.iter().zip(even).enumerate() {
            for i in 0..LANES {
                let s = s0 + b * LANES + i;
                if s >= h {
                    return;
                }
                w[s] = o[i] + e[i];
                let mirror = sn - 1 - s;
                if mirror != s {
                    w[mirror] = o[i] - e[i];
                }
            }
        }
    }

    /// Folded modal forces (permuted order, length S) of R sets of support forces at once:
    /// `out[r][j] = Σ_s sin(j θ_s) f[r][s]`.
    ///
    /// Register-blocked over [`LANES`] folded coefficients × R; each accumulator sums over
    /// s = 0, 1, … in order, bit-identical to the plain loop.
    #[inline]
    pub fn from_supports<const R: usize>(&self, f: [&[f64]; R], out: [&mut [f64]; R]) {
        crate::cpu::avx_dispatch!(
            self.folded_from_supports_avx(f, out),
            self.folded_from_supports_with::<Portable, R, 2>(f, out)
        )
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn folded_from_supports_avx<const R: usize>(
        &self,
        f: [&[f64]; R],
        out: [&mut [f64]; R],
    ) {
        self.folded_from_supports_with::<Avx, R, 3>(f, out)
    }

    /// [`SupportGrid::from_supports`] with kernel `K`, `B` blocks of [`LANES`] folded
    /// coefficients at a time (as in [`SupportGrid::to_supports_with`]: every sum still runs
    /// over the supports in order).
    #[inline(always)]
    fn folded_from_supports_with<K: ColumnKernel, const R: usize, const B: usize>(
        &self,
        f: [&[f64]; R],
        out: [&mut [f64]; R],
    ) {
        let (sn, h) = (self.supports, self.half);
        // The mirrored supports' sums (odd j) and differences (even j).
        let mirrored = |r: usize, s: usize| {
            let mirror = sn - 1 - s;
            if mirror != s {
                (f[r][s] + f[r][mirror], f[r][s] - f[r][mirror])
            } else {
                (f[r][s], f[r][s])
            }
        };
        if h > MIRROR_CHUNK {
            // Windows beyond 2 × MIRROR_CHUNK supports: the plain loop (same sums, same order).
            for (r, or) in out.into_iter().enumerate() {
                or[..sn].fill(0.0);
                for s in 0..h {
                    let (plus, minus) = mirrored(r, s);
                    for (q, v) in [plus, minus].into_iter().enumerate() {
                        let nb = self.block_start[q].len();
                        for (b, &(p0, lanes)) in self.block_start[q].iter().enumerate() {
                            let t = &self.blocks[q][(s * nb + b) * LANES..];
                            for i in 0..lanes {
                                or[p0 + i] += t[i] * v;
                            }
                        }
                    }
                }
            }
            return;
        }
        let mut plus = [[0.0f64; R]; MIRROR_CHUNK];
        let mut minus = [[0.0f64; R]; MIRROR_CHUNK];
        for s in 0..h {
            for r in 0..R {
                (plus[s][r], minus[s][r]) = mirrored(r, s);
            }
        }
        let mut out = out;
        for (q, pm) in [&plus[..h], &minus[..h]].into_iter().enumerate() {
            let starts = &self.block_start[q];
            let stride = starts.len() * LANES;
            let table = &self.blocks[q];
            let mut put = |b0: usize, acc: &[[f64; LANES]], r: usize| {
                for (b, a) in acc.iter().enumerate() {
                    let (p0, lanes) = starts[b0 + b];
                    out[r][p0..p0 + lanes].copy_from_slice(&a[..lanes]);
                }
            };
            let mut b0 = 0;
            while b0 + B <= starts.len() {
                let offsets = std::array::from_fn(|b| (b0 + b) * LANES);
                let acc = K::column_sums::<R, B>(table, stride, offsets, pm);
                for (r, a) in acc.iter().enumerate() {
                    put(b0, a, r);
                }
                b0 += B;
            }
            while b0 < starts.len() {
                let acc = K::column_sums::<R, 1>(table, stride, [b0 * LANES], pm);
                for (r, a) in acc.iter().enumerate() {
                    put(b0, a, r);
                }
                b0 += 1;
            }
        }
    }
}

/// Accumulators per row of the register-blocked support transforms (two SSE2 registers, one
/// AVX register): with R ≤ 4 vectors the R × LANES accumulators fit the 16 vector registers.
const LANES: usize = 4;

/// Supports whose mirrored sums [`SupportGrid::from_supports`] keeps on the stack (windows of
/// up to 2 × 64 supports take the register-blocked path).
const MIRROR_CHUNK: usize = 64;

/// The inner kernel of the support transforms on one instruction set:
/// `acc[r][b][i] = Σ_p table[p * stride + offsets[b] + i] · x[p][r]`, p in order, for B blocks
/// of [`LANES`] rows of a column-major table. The accumulators are returned by value so that
/// they stay in registers (an accumulator array behind a reference is kept in memory), and `x`
/// is interleaved so that the loop body has no bounds check between the multiply-adds. Each
/// lane is an IEEE multiply then add (no fused multiply-add), so every kernel gives the same
/// bits as the scalar loop on every target.
trait ColumnKernel {
    fn column_sums<const R: usize, const B: usize>(
        table: &[f64],
        stride: usize,
        offsets: [usize; B],
        x: &[[f64; R]],
    ) -> [[[f64; LANES]; B]; R];
}

/// Any target: `wide`'s portable vectors (SSE2 on baseline x86-64).
struct Portable;

impl ColumnKernel for Portable {
    #[inline(always)]
    fn column_sums<const R: usize, const B: usize>(
        table: &[f64],
        stride: usize,
        offsets: [usize; B],
        x: &[[f64; R]],
    ) -> [[[f64; LANES]; B]; R] {
        // Explicit vectors: the compiler does not pair the scalar multiply-adds by itself.
        let mut acc = [[f64x4::ZERO; B]; R];
        for (column, c) in table.chunks_exact(stride).zip(x) {
            let cols = offsets.map(|o| {
                let col: [f64; LANES] = column[o..o + LANES].try_into().expect("LANES rows");
                f64x4::from(col)
            });
            for r in 0..R {
                let cr = f64x4::splat(c[r]);
                for b in 0..B {
                    acc[r][b] += cols[b] * cr;
                }
            }
        }
        acc.map(|a| a.map(|v| v.to_array()))
    }
}

/// x86-64 with AVX, chosen at run time ([`crate::cpu::avx_available`]): the same multiplies and adds in
/// the same order on 4-wide registers, so the same bits as [`Portable`]. The build stays
/// baseline x86-64: no CPU requirement for users.
#[cfg(target_arch = "x86_64")]
struct Avx;

#[cfg(target_arch = "x86_64")]
impl ColumnKernel for Avx {
    #[inline(always)]
    fn column_sums<const R: usize, const B: usize>(
        table: &[f64],
        stride: usize,
        offsets: [usize; B],
        x: &[[f64; R]],
    ) -> [[[f64; LANES]; B]; R] {
        use std::arch::x86_64::{
            _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
            _mm256_storeu_pd,
        };
        assert!(offsets.iter().all(|&o| o + LANES <= stride));
        let columns = (table.len() / stride).min(x.len());
        // SAFETY: only reached from functions compiled with AVX enabled, which are only called
        // after the run-time check; every load is of LANES f64 inside column p < `columns` of
        // `stride` values (offsets asserted above), and x[p] is in bounds for p < `columns`.
        unsafe {
            // Plain loops and raw pointers, no closures: an intrinsic inlines only into code
            // compiled with AVX (a closure is not), and the slice checks kept the columns on
            // the stack.
            let mut acc = [[_mm256_setzero_pd(); B]; R];
            let t = table.as_ptr();
            for p in 0..columns {
                let col = t.add(p * stride);
                let c = x.get_unchecked(p);
                let mut cols = [_mm256_setzero_pd(); B];
                for b in 0..B {
                    cols[b] = _mm256_loadu_pd(col.add(offsets[b]));
                }
                for r in 0..R {
                    let cr = _mm256_set1_pd(c[r]);
                    for b in 0..B {
                        acc[r][b] = _mm256_add_pd(acc[r][b], _mm256_mul_pd(cols[b], cr));
                    }
                }
            }
            let mut out = [[[0.0; LANES]; B]; R];
            for r in 0..R {
                for b in 0..B {
                    _mm256_storeu_pd(out[r][b].as_mut_ptr(), acc[r][b]);
                }
            }
            out
        }
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Run `f` with a zeroed per-thread scratch buffer of `len` values (allocated on the first call
/// only; the track force routines take `&self` and must not allocate per step).
#[inline]
pub fn with_scratch<T>(len: usize, f: impl FnOnce(&mut [f64]) -> T) -> T {
    SCRATCH.with_borrow_mut(|buf| {
        if buf.len() < len {
            buf.resize(len, 0.0);
        }
        f(&mut buf[..len])
    })
}

#[cfg(test)]
mod grid_tests {
    use super::*;

    /// The run-time AVX path of the support transforms gives the portable path's bits (the
    /// results must not depend on the CPU: the cache key does not name it). Skipped, with a
    /// note, on a CPU without AVX.
    #[test]
    fn avx_and_portable_support_transforms_agree_to_the_bit() {
        #[cfg(target_arch = "x86_64")]
        {
            if !crate::cpu::avx_available() {
                eprintln!("no AVX on this CPU: only the portable path exists here");
                return;
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for supports in [1usize, 7, 40, 41, 44, 131] {
                let g = SupportGrid::new(supports);
                let q: Vec<[f64; 2]> = (0..supports)
                    .map(|p| [(p as f64 * 0.77).sin() * 1e-4, (p as f64 * 0.31).cos()])
                    .collect();
                let (mut a0, mut a1) = (vec![0.0; supports], vec![0.0; supports]);
                let (mut b0, mut b1) = (vec![0.0; supports], vec![0.0; supports]);
                g.to_supports_with::<Portable, 2, 2>(&q, [&mut a0, &mut a1]);
                // SAFETY: AVX checked above.
                unsafe { g.to_supports_avx::<2>(&q, [&mut b0, &mut b1]) };
                assert_eq!(
                    (bits(&a0), bits(&a1)),
                    (bits(&b0), bits(&b1)),
                    "S={supports}"
                );
                let f0: Vec<f64> = (0..supports)
                    .map(|s| (s as f64 * 0.7).sin() * 1e3)
                    .collect();
                let f1: Vec<f64> = (0..supports)
                    .map(|s| (s as f64 * 1.9).cos() * 1e2)
                    .collect();
                g.folded_from_supports_with::<Portable, 2, 2>([&f0, &f1], [&mut a0, &mut a1]);
                // SAFETY: AVX checked above.
                unsafe { g.folded_from_supports_avx::<2>([&f0, &f1], [&mut b0, &mut b1]) };
                assert_eq!(
                    (bits(&a0), bits(&a1)),
                    (bits(&b0), bits(&b1)),
                    "S={supports}"
                );
            }
        }
    }

    /// Direct sums over every mode and support against the folded transforms, for odd and even
    /// support counts and mode counts beyond 2S (several folds, nodes at every support).
    #[test]
    fn folded_transforms_equal_the_direct_sums() {
        for (supports, modes) in [
            (41usize, 141usize),
            (40, 52),
            (7, 40),
            (1, 5),
            (70, 300),
            (131, 400),
        ] {
            let length = 0.65 * supports as f64;
            let beam = ModalBeam::new(BeamKind::Bending, length, 60.0, 1e6, 1.0, modes);
            assert_eq!(beam.modes(), modes);
            let g = SupportGrid::new(supports);
            let q: Vec<f64> = (0..modes)
                .map(|k| ((k * 37 % 11) as f64 - 5.0) * 1e-4)
                .collect();
            let fs: Vec<f64> = (0..supports)
                .map(|s| (s as f64 * 0.7).sin() * 1e3)
                .collect();
            let mut w = vec![0.0; supports];
            let mut nat = vec![0.0; supports];
            let mut qt = vec![[0.0]; supports];
            g.fold_natural(&q, &mut nat);
            g.permute([&nat], &mut qt);
            g.to_supports(&qt, [&mut w]);
            let mut ft = vec![0.0; supports];
            g.from_supports([&fs], [&mut ft]);
            g.unpermute(&ft, &mut nat);
            let mut modal = vec![0.0; modes];
            g.unfold_natural_sub(&nat, &mut modal);
            let mut phi = vec![0.0; modes];
            let mut direct_modal = vec![0.0; modes];
            for s in 0..supports {
                let x = (s as f64 + 0.5) * 0.65;
                for (k, p) in phi.iter_mut().enumerate() {
                    *p = ((k + 1) as f64 * PI * x / length).sin();
                }
                let ws: f64 = phi.iter().zip(&q).map(|(a, b)| a * b).sum();
                let scale = q.iter().map(|v| v.abs()).sum::<f64>();
                assert!(
                    (w[s] - ws).abs() <= 1e-13 * scale,
                    "S={supports} s={s}: {} vs {ws}",
                    w[s]
                );
                for (d, p) in direct_modal.iter_mut().zip(&phi) {
                    *d -= fs[s] * p;
                }
            }
            let scale = fs.iter().map(|v| v.abs()).sum::<f64>();
            for k in 0..modes {
                assert!(
                    (modal[k] - direct_modal[k]).abs() <= 1e-13 * scale,
                    "S={supports} k={k}: {} vs {}",
                    modal[k],
                    direct_modal[k]
                );
            }
        }
    }
}
