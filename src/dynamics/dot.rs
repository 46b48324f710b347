//! Dot products of the hot path (wheel–rail projections onto the rail modes, the implicit
//! dampers' gᵀw) on sixteen independent accumulators.
//!
//! Why sixteen: a sum of a few hundred terms on one accumulator is one chain of dependent adds
//! (4 cycles each); four accumulators are one AVX register, still one chain. Sixteen are four
//! independent AVX chains (eight SSE2 ones), so the adds overlap. Each accumulator lane is its
//! own scalar sum in a fixed order, reduced by a fixed pairwise tree, so every CPU path gives
//! the same bits.

/// Lanes: term k goes to accumulator k mod 16.
const LANES: usize = 16;

/// Pairwise sum of the accumulators: (l, l + 8), then (l, l + 4), (l, l + 2), (l, l + 1).
#[inline(always)]
fn reduce(mut s: [f64; LANES]) -> f64 {
    let mut width = LANES / 2;
    while width > 0 {
        for l in 0..width {
            s[l] += s[l + width];
        }
        width /= 2;
    }
    s[0]
}

/// φ·a over the common length.
#[inline(always)]
pub fn dot1(phi: &[f64], a: &[f64]) -> f64 {
    let n = phi.len().min(a.len());
    let (phi, a) = (&phi[..n], &a[..n]);
    let mut s = [0.0f64; LANES];
    let (pc, ac) = (phi.chunks_exact(LANES), a.chunks_exact(LANES));
    let (pr, ar) = (pc.remainder(), ac.remainder());
    for (p, x) in pc.zip(ac) {
        for l in 0..LANES {
            s[l] += p[l] * x[l];
        }
    }
    for ((s, p), x) in s.iter_mut().zip(pr).zip(ar) {
        *s += p * x;
    }
    reduce(s)
}

/// (φ·a, φ·b) over the common length in one pass, each summed exactly as [`dot1`] sums it.
#[inline(always)]
pub fn dot2(phi: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let n = phi.len().min(a.len()).min(b.len());
    let (phi, a, b) = (&phi[..n], &a[..n], &b[..n]);
    let mut sa = [0.0f64; LANES];
    let mut sb = [0.0f64; LANES];
    let (pc, ac, bc) = (
        phi.chunks_exact(LANES),
        a.chunks_exact(LANES),
        b.chunks_exact(LANES),
    );
    let (pr, ar, br) = (pc.remainder(), ac.remainder(), bc.remainder());
    for ((p, x), y) in pc.zip(ac).zip(bc) {
        for l in 0..LANES {
            sa[l] += p[l] * x[l];
            sb[l] += p[l] * y[l];
        }
    }
    for (((sa, sb), p), (x, y)) in sa
        .iter_mut()
        .zip(sb.iter_mut())
        .zip(pr)
        .zip(ar.iter().zip(br))
    {
        *sa += p * x;
        *sb += p * y;
    }
    (reduce(sa), reduce(sb))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a compensated (Kahan–Babuška) reference sum: each term passes through one
    /// product, at most ⌈n/16⌉ adds in its lane and four levels of the tree, so the error is
    /// below (⌈n/16⌉ + 5) ε Σ|φ a| (Higham §3.1 and §4.2, to first order); the bound is
    /// asserted, and dot2's two sums must be dot1's bits.
    #[test]
    fn sixteen_lane_dots_match_a_compensated_sum() {
        fn reference(p: &[f64], a: &[f64]) -> (f64, f64) {
            let (mut sum, mut c, mut abs) = (0.0f64, 0.0f64, 0.0f64);
            for (x, y) in p.iter().zip(a) {
                let t = x * y;
                abs += t.abs();
                let s = sum + t;
                c += if sum.abs() >= t.abs() {
                    (sum - s) + t
                } else {
                    (t - s) + sum
                };
                sum = s;
            }
            (sum + c, abs)
        }
        for n in [0usize, 1, 3, 15, 16, 17, 31, 52, 111, 112, 223, 600] {
            let phi: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos()).collect();
            let b: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
            let (x, y) = dot2(&phi, &a, &b);
            assert_eq!(x.to_bits(), dot1(&phi, &a).to_bits(), "n={n}");
            assert_eq!(y.to_bits(), dot1(&phi, &b).to_bits(), "n={n}");
            for (got, other) in [(x, &a), (y, &b)] {
                let (exact, abs) = reference(&phi, other);
                let bound = (n.div_ceil(16) as f64 + 5.0) * f64::EPSILON * abs;
                assert!((got - exact).abs() <= bound, "n={n}: {got} vs {exact}");
            }
        }
        // Unequal lengths: the common prefix.
        assert_eq!(dot1(&[1.0, 2.0, 3.0], &[1.0, 1.0]), 3.0);
    }
}
