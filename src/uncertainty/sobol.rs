//! The Sobol design of a study (`--method sobol`) and its variance-based sensitivity indices
//! (docs/references.md §30).
//!
//! Saltelli's scheme: two point sets A and B of N points each in the d inputs' probability
//! space, from one seeded, Owen-scrambled Sobol' sequence of dimension 2d (A its first d
//! coordinates, B the next d), and for every input i the set A_B⁽ⁱ⁾, A with column i taken from
//! B. The model runs N(d + 2) times, in the order A, B, A_B⁽¹⁾ … A_B⁽ᵈ⁾. Every run is a draw of
//! the inputs' joint distribution (each coordinate is uniform on its own), so the study's
//! spreads, rank correlations and rule probabilities are taken over all runs, which are not
//! independent of each other.
//!
//! With f_A, f_B, f_ABi the outputs less their mean over A and B, and V their variance there:
//! - first order (Saltelli et al. 2010): S_i = mean(f_B · (f_ABi − f_A)) / V;
//! - total effect (Jansen 1999): S_Ti = mean((f_A − f_ABi)²) / (2V).

use crate::config::uncertainty::{U_MAX, U_MIN};

/// Most points of one Sobol' set (the sequence generator's limit, 2¹⁶).
pub const MAX_BASE_SAMPLES: usize = 1 << 16;

/// `n` points of a seeded Owen-scrambled Sobol' sequence in `dims` ≤ 256 dimensions,
/// `points[j][k]`, each coordinate moved to the middle of its 2⁻²⁴ cell (the generator's
/// resolution) and kept within the design's probability range.
pub fn sobol_points(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let seed32 = (seed ^ (seed >> 32)) as u32;
    let half_cell = 0.5 / (1u64 << 24) as f64;
    (0..n)
        .map(|j| {
            (0..dims)
                .map(|k| {
                    let x = sobol_burley::sample(j as u32, k as u32, seed32) as f64;
                    (x + half_cell).clamp(U_MIN, U_MAX)
                })
                .collect()
        })
        .collect()
}

/// Saltelli's N(d + 2) points in the order A, B, A_B⁽¹⁾ … A_B⁽ᵈ⁾ (`design[run][input]`).
pub fn saltelli(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    let base = sobol_points(n, 2 * d, seed);
    let a: Vec<Vec<f64>> = base.iter().map(|p| p[..d].to_vec()).collect();
    let b: Vec<Vec<f64>> = base.iter().map(|p| p[d..].to_vec()).collect();
    let mut runs = Vec::with_capacity(n * (d + 2));
    runs.extend(a.iter().cloned());
    runs.extend(b.iter().cloned());
    for i in 0..d {
        runs.extend(a.iter().zip(&b).map(|(ra, rb)| {
            let mut r = ra.clone();
            r[i] = rb[i];
            r
        }));
    }
    runs
}

/// Runs of a Saltelli design with `n` base points over `d` inputs.
pub fn runs(n: usize, d: usize) -> usize {
    n * (d + 2)
}

/// First-order and total-effect indices (S_i, S_Ti) of every input from the outputs `y` of
/// the runs of [`saltelli`] (`n` base points, `d` inputs). NaN when the output does not vary
/// beyond rounding (a standard deviation below 10⁻¹⁰ of 1 + |mean|).
pub fn indices(y: &[f64], n: usize, d: usize) -> Vec<(f64, f64)> {
    assert_eq!(y.len(), runs(n, d), "one output per run of the design");
    let both = &y[..2 * n];
    let mean = both.iter().sum::<f64>() / both.len() as f64;
    let var = both.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / both.len() as f64;
    // Centred outputs: the first-order estimator's variance grows with the mean² otherwise (a
    // life's logarithm sits near 17 with a spread of tenths).
    let y: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let (fa, fb) = (&y[..n], &y[n..2 * n]);
    (0..d)
        .map(|i| {
            let fab = &y[(2 + i) * n..(3 + i) * n];
            let first = (0..n).map(|j| fb[j] * (fab[j] - fa[j])).sum::<f64>() / n as f64;
            let total = (0..n).map(|j| (fa[j] - fab[j]).powi(2)).sum::<f64>() / n as f64;
            if var.sqrt() > 1e-10 * (1.0 + mean.abs()) {
                (first / var, total / (2.0 * var))
            } else {
                (f64::NAN, f64::NAN)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model at every run of a design over inputs uniform on [lo, hi].
    fn outputs(design: &[Vec<f64>], lo: f64, hi: f64, f: impl Fn(&[f64]) -> f64) -> Vec<f64> {
        design
            .iter()
            .map(|u| {
                let x: Vec<f64> = u.iter().map(|p| lo + (hi - lo) * p).collect();
                f(&x)
            })
            .collect()
    }

    #[test]
    fn ishigami_indices_match_the_analytic_values() {
        // Ishigami function, a = 7, b = 0.1, inputs uniform on [−π, π]: analytic indices
        // (Ishigami & Homma 1990; Saltelli et al. 2010) S = (0.3139, 0.4424, 0),
        // S_T = (0.5576, 0.4424, 0.2437). With 4096 scrambled Sobol' points the estimators'
        // errors are about 0.01 (measured: at most 0.0045); the tolerance 0.02 is twice the typical error.
        let (n, d) = (4096, 3);
        let design = saltelli(n, d, 2026);
        let pi = std::f64::consts::PI;
        let y = outputs(&design, -pi, pi, |x| {
            x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
        });
        let s = indices(&y, n, d);
        let expected = [(0.3139, 0.5576), (0.4424, 0.4424), (0.0, 0.2437)];
        for (k, ((s1, st), (e1, et))) in s.iter().zip(expected).enumerate() {
            assert!((s1 - e1).abs() < 0.02, "S{}: {s1} vs {e1}", k + 1);
            assert!((st - et).abs() < 0.02, "ST{}: {st} vs {et}", k + 1);
        }
    }

    #[test]
    fn a_linear_model_splits_its_variance_by_the_squared_coefficients() {
        // y = 1 x1 + 2 x2 + 3 x3, x uniform: S_i = S_Ti = c_i² / Σ c² = 1/14, 4/14, 9/14.
        let (n, d) = (1024, 3);
        let design = saltelli(n, d, 7);
        let y = outputs(&design, 0.0, 1.0, |x| x[0] + 2.0 * x[1] + 3.0 * x[2]);
        for (k, (s1, st)) in indices(&y, n, d).iter().enumerate() {
            let e = [1.0, 4.0, 9.0][k] / 14.0;
            assert!(
                (s1 - e).abs() < 0.01 && (st - e).abs() < 0.01,
                "{k}: {s1} {st} {e}"
            );
        }
    }

    #[test]
    fn an_output_that_varies_only_by_rounding_has_no_indices() {
        let (n, d) = (8, 2);
        let y: Vec<f64> = (0..runs(n, d))
            .map(|j| 17.3 + 1e-15 * (j % 3) as f64)
            .collect();
        assert!(indices(&y, n, d)
            .iter()
            .all(|(s, t)| s.is_nan() && t.is_nan()));
    }

    #[test]
    fn the_design_is_seeded_ordered_and_inside_the_probability_range() {
        let (n, d) = (16, 2);
        let a = saltelli(n, d, 1);
        assert_eq!(a.len(), runs(n, d));
        assert_eq!(a, saltelli(n, d, 1));
        assert_ne!(a, saltelli(n, d, 2));
        // A_B⁽²⁾ is A with column 2 from B.
        for j in 0..n {
            assert_eq!(a[3 * n + j][0], a[j][0]);
            assert_eq!(a[3 * n + j][1], a[n + j][1]);
        }
        assert!(a.iter().flatten().all(|&u| (U_MIN..=U_MAX).contains(&u)));
        // Each coordinate of a scrambled Sobol' set of 16 points has one point in each
        // sixteenth of (0, 1).
        for k in 0..2 * d {
            let mut cells: Vec<usize> = sobol_points(n, 2 * d, 1)
                .iter()
                .map(|p| (p[k] * n as f64) as usize)
                .collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..n).collect::<Vec<_>>());
        }
    }
}
