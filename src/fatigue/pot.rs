//! Peaks over threshold: declustering and a generalised Pareto (GPD) maximum-likelihood fit, with
//! the level exceeded once in a given distance (docs/references.md §5).
//!
//! GPD of the excesses y = x − u > 0: F(y) = 1 − (1 + ξ y/σ)^(−1/ξ) (ξ → 0: 1 − e^(−y/σ)).
//! The fit maximises the profile log-likelihood over θ = ξ/σ (Grimshaw 1993): for fixed θ the
//! MLE of ξ is ξ(θ) = mean(ln(1 + θ y)) in closed form, so ℓ(θ) = −n [ln(ξ(θ)/θ) + 1 + ξ(θ)]
//! is one-dimensional. It is searched on a dense logarithmic grid on both sides of θ = 0
//! (θ > −1/y_max) and refined by golden-section search; ξ → 0 (θ → 0) is the exponential limit
//! ℓ = −n (ln ȳ + 1), evaluated with `ln_1p` so that the profile is continuous through 0. The
//! fit is restricted to ξ ≥ −1, where the likelihood is bounded.

use crate::error::Error;

/// Excesses over `threshold` of the cluster maxima of `samples` (runs declustering): a cluster
/// starts when a sample exceeds the threshold and ends once `run` consecutive samples are at or
/// below it (`run` ≥ 1). Returns the excesses (peak − threshold) in history order.
pub fn decluster_peaks(samples: &[f64], threshold: f64, run: usize) -> Vec<f64> {
    let run = run.max(1);
    let mut out = Vec::new();
    let mut in_cluster = false;
    let mut peak = f64::NEG_INFINITY;
    let mut below = 0usize;
    for &x in samples {
        if x > threshold {
            if !in_cluster {
                in_cluster = true;
                peak = x;
            } else if x > peak {
                peak = x;
            }
            below = 0;
        } else if in_cluster {
            below += 1;
            if below >= run {
                out.push(peak - threshold);
                in_cluster = false;
                below = 0;
            }
        }
    }
    if in_cluster {
        out.push(peak - threshold);
    }
    out
}

/// A fitted GPD tail above `threshold`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GpdFit {
    pub threshold: f64,
    /// Scale σ > 0.
    pub sigma: f64,
    /// Shape ξ (0: exponential tail, > 0 heavy, < 0 bounded).
    pub xi: f64,
    /// Number of excesses (Σ weights).
    pub n: f64,
    /// Maximised log-likelihood.
    pub log_likelihood: f64,
}

/// Log-likelihood of excesses `y` (weights `w`) for (σ, ξ); −∞ outside the support.
pub fn gpd_log_likelihood(y: &[f64], w: &[f64], sigma: f64, xi: f64) -> f64 {
    if sigma <= 0.0 {
        return f64::NEG_INFINITY;
    }
    let mut l = 0.0;
    for (&yi, &wi) in y.iter().zip(w) {
        let t = xi * yi / sigma;
        if t <= -1.0 {
            return f64::NEG_INFINITY;
        }
        let log_term = if xi.abs() < 1e-12 {
            yi / sigma
        } else {
            (1.0 / xi + 1.0) * t.ln_1p()
        };
        l -= wi * (sigma.ln() + log_term);
    }
    l
}

/// Profile: (ℓ, ξ, σ) at θ.
fn profile(y: &[f64], w: &[f64], n: f64, theta: f64) -> (f64, f64, f64) {
    if theta == 0.0 {
        let mean = y.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / n;
        return (-n * (mean.ln() + 1.0), 0.0, mean);
    }
    let xi = y
        .iter()
        .zip(w)
        .map(|(&a, &b)| b * (theta * a).ln_1p())
        .sum::<f64>()
        / n;
    let sigma = xi / theta;
    if sigma.is_nan() || sigma <= 0.0 || !xi.is_finite() || xi < -1.0 {
        return (f64::NEG_INFINITY, xi, sigma);
    }
    (-n * (sigma.ln() + 1.0 + xi), xi, sigma)
}

/// Fit a GPD to positive `excesses` over `threshold`, optionally weighted (weights ≥ 0, e.g.
/// rainflow counts). Needs at least 10 excesses with positive spread.
pub fn fit_gpd(threshold: f64, excesses: &[f64], weights: Option<&[f64]>) -> Result<GpdFit, Error> {
    let ones;
    let w = match weights {
        Some(w) => w,
        None => {
            ones = vec![1.0; excesses.len()];
            &ones
        }
    };
    if w.len() != excesses.len() {
        return Err(Error::Other(
            "fit_gpd: weights and excesses differ in length".into(),
        ));
    }
    let (mut y, mut ww) = (Vec::new(), Vec::new());
    for (&a, &b) in excesses.iter().zip(w) {
        if a > 0.0 && a.is_finite() && b > 0.0 {
            y.push(a);
            ww.push(b);
        }
    }
    let n: f64 = ww.iter().sum();
    if y.len() < 10 {
        return Err(Error::numerical(
            "generalised Pareto fit",
            format!(
                "{} positive excesses over the threshold {threshold}; at least 10 are needed (lower the threshold or use a longer record)",
                y.len()
            ),
        ));
    }
    let ymax = y.iter().copied().fold(0.0, f64::max);
    let ymean = y.iter().zip(&ww).map(|(a, b)| a * b).sum::<f64>() / n;
    // Grid in t = θ·y_max: negative side −1 < t < 0 approaching −1 geometrically, positive side
    // up to 1e6 (ξ up to ≈ ln 1e6 ≈ 14: any realistic heavy tail).
    let mut grid: Vec<f64> = Vec::with_capacity(200);
    for k in 1..=60 {
        grid.push(-(1.0 - 10f64.powf(-(k as f64) / 6.0)));
    }
    for k in -60..=36 {
        let t = 10f64.powf(k as f64 / 6.0);
        grid.push(-t.min(0.5)); // dense near 0 on the negative side too
        grid.push(t);
    }
    grid.push(0.0);
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let eval = |t: f64| profile(&y, &ww, n, t / ymax).0;
    let (mut best, mut best_l) = (0usize, f64::NEG_INFINITY);
    for (i, &t) in grid.iter().enumerate() {
        let l = eval(t);
        if l > best_l {
            best_l = l;
            best = i;
        }
    }
    if !best_l.is_finite() {
        return Err(Error::numerical(
            "generalised Pareto fit",
            "the likelihood is not finite anywhere",
        ));
    }
    // Golden-section refinement between the grid neighbours of the best point.
    let mut a = grid[best.saturating_sub(1)];
    let mut b = grid[(best + 1).min(grid.len() - 1)];
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut lc, mut ld) = (eval(c), eval(d));
    for _ in 0..200 {
        if (b - a).abs() < 1e-14 * (1.0 + a.abs()) {
            break;
        }
        if lc > ld {
            b = d;
            d = c;
            ld = lc;
            c = b - g * (b - a);
            lc = eval(c);
        } else {
            a = c;
            c = d;
            lc = ld;
            d = a + g * (b - a);
            ld = eval(d);
        }
    }
    let mut t = 0.5 * (a + b);
    if eval(t) < best_l {
        t = grid[best];
    }
    let (l, xi, sigma) = profile(&y, &ww, n, t / ymax);
    let (sigma, xi) = if xi.abs() < 1e-9 {
        (ymean, 0.0)
    } else {
        (sigma, xi)
    };
    Ok(GpdFit {
        threshold,
        sigma,
        xi,
        n,
        log_likelihood: l,
    })
}

impl GpdFit {
    /// Probability that an excess exceeds `y` ≥ 0.
    pub fn survival(&self, y: f64) -> f64 {
        if y <= 0.0 {
            return 1.0;
        }
        if self.xi.abs() < 1e-12 {
            (-y / self.sigma).exp()
        } else {
            let t = 1.0 + self.xi * y / self.sigma;
            if t <= 0.0 {
                0.0
            } else {
                t.powf(-1.0 / self.xi)
            }
        }
    }

    /// Expected number of exceedances of `level` in `distance`, given `rate` threshold
    /// exceedances per unit distance: λ_u s (1 + ξ (x−u)/σ)^(−1/ξ).
    pub fn exceedances(&self, level: f64, rate: f64, distance: f64) -> f64 {
        rate * distance * self.survival(level - self.threshold)
    }

    /// Level exceeded once (on average) in `distance`: u + (σ/ξ)[(λ_u s)^ξ − 1], ξ → 0:
    /// u + σ ln(λ_u s). Written with `exp_m1` so that it is continuous through ξ = 0.
    pub fn level_once_in(&self, rate: f64, distance: f64) -> f64 {
        let m = rate * distance;
        let lm = m.ln();
        if self.xi.abs() < 1e-12 {
            self.threshold + self.sigma * lm
        } else {
            self.threshold + self.sigma / self.xi * (self.xi * lm).exp_m1()
        }
    }
}

/// Covariance of (σ, ξ) of a fit from the observed information: the numerical Hessian of the
/// log-likelihood of `excesses` with `weights` scaled so that they sum to `n_eff` (the number of
/// observed excesses the weights stand for). `None` when the Hessian is not negative definite
/// (e.g. ξ ≤ −0.5, where the likelihood is not regular).
pub fn gpd_covariance(
    fit: &GpdFit,
    excesses: &[f64],
    weights: &[f64],
    n_eff: f64,
) -> Option<[[f64; 2]; 2]> {
    let wsum: f64 = weights.iter().sum();
    if !(wsum > 0.0 && n_eff > 0.0) || fit.xi <= -0.5 {
        return None;
    }
    let w: Vec<f64> = weights.iter().map(|x| x * n_eff / wsum).collect();
    let l = |s: f64, x: f64| gpd_log_likelihood(excesses, &w, s, x);
    let (s, x) = (fit.sigma, fit.xi);
    let (hs, hx) = (1e-4 * s, 1e-4);
    let l0 = l(s, x);
    let dss = (l(s + hs, x) - 2.0 * l0 + l(s - hs, x)) / (hs * hs);
    let dxx = (l(s, x + hx) - 2.0 * l0 + l(s, x - hx)) / (hx * hx);
    let dsx = (l(s + hs, x + hx) - l(s + hs, x - hx) - l(s - hs, x + hx) + l(s - hs, x - hx))
        / (4.0 * hs * hx);
    // Information I = −H; covariance = I⁻¹.
    let (a, b, d) = (-dss, -dsx, -dxx);
    let det = a * d - b * b;
    if !(a > 0.0 && d > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    Some([[d / det, -b / det], [-b / det, a / det]])
}

impl GpdFit {
    /// Level x with `n` expected exceedances in `distance` (rate λ_u per unit distance):
    /// u + (σ/ξ)[(λ_u s / n)^ξ − 1]. The inverse of [`GpdFit::exceedances`].
    pub fn level_with(&self, n: f64, rate: f64, distance: f64) -> f64 {
        self.level_once_in(rate, distance / n)
    }

    /// Upper end of the support: u − σ/ξ for ξ < 0, +∞ otherwise.
    pub fn endpoint(&self) -> f64 {
        if self.xi < 0.0 {
            self.threshold - self.sigma / self.xi
        } else {
            f64::INFINITY
        }
    }

    /// Standard deviation of [`GpdFit::level_with`] by the delta method from the covariance of
    /// (σ, ξ) (the rate taken as known).
    pub fn level_sd(&self, cov: &[[f64; 2]; 2], n: f64, rate: f64, distance: f64) -> f64 {
        let m = rate * distance / n;
        let lm = m.ln();
        let (s, x) = (self.sigma, self.xi);
        // x(σ, ξ) = u + σ g(ξ), g = (m^ξ − 1)/ξ (→ ln m at ξ = 0).
        let (g, dg) = if x.abs() < 1e-6 {
            (lm, 0.5 * lm * lm)
        } else {
            let mx = (x * lm).exp();
            ((mx - 1.0) / x, (mx * lm * x - (mx - 1.0)) / (x * x))
        };
        let grad = [g, s * dg];
        let var = grad[0] * grad[0] * cov[0][0]
            + 2.0 * grad[0] * grad[1] * cov[0][1]
            + grad[1] * grad[1] * cov[1][1];
        var.max(0.0).sqrt()
    }
}

/// One candidate threshold of the parameter-stability diagnostic.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ThresholdCandidate {
    pub threshold: f64,
    /// Weighted mean of the excesses over the threshold (mean-excess / mean residual life).
    pub mean_excess: f64,
    /// Number of observed excesses (unweighted).
    pub excesses: f64,
    pub xi: f64,
    /// Standard error of ξ (NaN when the information matrix is not regular).
    pub xi_se: f64,
    pub sigma: f64,
    /// Modified scale σ* = σ − ξ u: constant above a threshold where the GPD holds.
    pub sigma_star: f64,
    /// Standard error of σ* (NaN when the information matrix is not regular).
    pub sigma_star_se: f64,
}

/// Result of [`select_threshold`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdChoice {
    pub candidates: Vec<ThresholdCandidate>,
    /// Index of the chosen candidate.
    pub chosen: usize,
    /// Whether the chosen threshold passed the stability test (false: none did; the highest
    /// fitted candidate is used).
    pub stable: bool,
}

/// Smallest number of observed excesses a candidate threshold must leave.
pub const MIN_EXCESSES: f64 = 50.0;
/// Absolute floor of the ξ-stability tolerance (a binned, physical record is never exactly
/// GPD; ξ differences below this do not change the tail materially).
pub const XI_TOLERANCE: f64 = 0.05;

/// Relative floor of the σ* tolerance.
pub const SIGMA_STAR_TOLERANCE: f64 = 0.05;
/// Number of higher candidates a threshold's parameters must agree with.
pub const STABILITY_WINDOW: usize = 2;

/// Threshold by parameter stability over `candidates` (ascending levels): fit the GPD at each
/// candidate that leaves at least [`MIN_EXCESSES`] observed excesses and 10 distinct values, and
/// choose the lowest candidate whose shape ξ and modified scale σ* = σ − ξu agree with those of
/// the next [`STABILITY_WINDOW`] higher candidates, within 1.96 of the higher one's standard
/// error (floors [`XI_TOLERANCE`] and [`SIGMA_STAR_TOLERANCE`]·σ*): both are constant in the
/// threshold where the excesses are GPD, and drift where the bulk still shapes them. Data as weighted values (`values`, `weights` for the route-weighted rates,
/// `observed` for the unweighted counts behind them). `None` when no candidate can be fitted.
pub fn select_threshold(
    values: &[f64],
    weights: &[f64],
    observed: &[f64],
    candidates: &[f64],
) -> Option<ThresholdChoice> {
    let mut fitted = Vec::new();
    for &u in candidates {
        let (mut y, mut w) = (Vec::new(), Vec::new());
        let mut n_obs = 0.0;
        for ((&x, &wi), &o) in values.iter().zip(weights).zip(observed) {
            if x > u && wi > 0.0 {
                y.push(x - u);
                w.push(wi);
                n_obs += o;
            }
        }
        if n_obs < MIN_EXCESSES || y.len() < 10 {
            continue;
        }
        let Ok(fit) = fit_gpd(u, &y, Some(&w)) else {
            continue;
        };
        let wsum: f64 = w.iter().sum();
        let mean_excess = y.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>() / wsum;
        let cov = gpd_covariance(&fit, &y, &w, n_obs);
        let se = cov.map_or(f64::NAN, |c| c[1][1].sqrt());
        let star_se = cov.map_or(f64::NAN, |c| {
            (c[0][0] + u * u * c[1][1] - 2.0 * u * c[0][1])
                .max(0.0)
                .sqrt()
        });
        fitted.push(ThresholdCandidate {
            threshold: u,
            mean_excess,
            excesses: n_obs,
            xi: fit.xi,
            xi_se: se,
            sigma: fit.sigma,
            sigma_star: fit.sigma - fit.xi * u,
            sigma_star_se: star_se,
        });
    }
    if fitted.is_empty() {
        return None;
    }
    let stable_at = |k: usize| {
        let a = &fitted[k];
        fitted[k + 1..].iter().take(STABILITY_WINDOW).all(|c| {
            let se = |x: f64| if x.is_finite() { x } else { 0.0 };
            (c.xi - a.xi).abs() <= (1.96 * se(c.xi_se)).max(XI_TOLERANCE)
                && (c.sigma_star - a.sigma_star).abs()
                    <= (1.96 * se(c.sigma_star_se)).max(SIGMA_STAR_TOLERANCE * a.sigma_star.abs())
        })
    };
    // The highest candidate is trivially "stable" (nothing above it): it only counts when there
    // is a single candidate.
    let last = fitted.len() - 1;
    let found = (0..last).find(|&k| stable_at(k));
    let (chosen, stable) = match found {
        Some(k) => (k, true),
        None => (last, fitted.len() == 1),
    };
    Some(ThresholdChoice {
        candidates: fitted,
        chosen,
        stable,
    })
}

/// Peaks-over-threshold fit of the largest rainflow ranges: the threshold is the range below
/// which lies the share `1 − tail_fraction` of the total cycle count, and the excesses over it
/// are fitted weighted by their cycle counts. Rainflow cycles are separate closed loops, so the
/// ranges are not declustered.
pub fn fit_range_tail(cycles: &[super::Cycle], tail_fraction: f64) -> Result<GpdFit, Error> {
    let total: f64 = cycles.iter().map(|c| c.count).sum();
    let mut rc: Vec<(f64, f64)> = cycles.iter().map(|c| (c.range(), c.count)).collect();
    rc.sort_by(|p, q| q.0.total_cmp(&p.0));
    let want = tail_fraction * total;
    let (mut acc, mut u) = (0.0, 0.0);
    for &(r, c) in &rc {
        if acc >= want {
            u = r;
            break;
        }
        acc += c;
    }
    let (y, w): (Vec<f64>, Vec<f64>) = rc
        .iter()
        .filter(|p| p.0 > u)
        .map(|p| (p.0 - u, p.1))
        .unzip();
    fit_gpd(u, &y, Some(&w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn sample_gpd(n: usize, sigma: f64, xi: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u: f64 = rng.random::<f64>();
                // Inverse CDF of the GPD.
                if xi == 0.0 {
                    -sigma * (1.0 - u).ln()
                } else {
                    sigma / xi * ((1.0 - u).powf(-xi) - 1.0)
                }
            })
            .collect()
    }

    #[test]
    fn recovers_known_parameters() {
        for (sigma, xi) in [(2.0, 0.2), (1.0, 0.0), (3.0, -0.25)] {
            let y = sample_gpd(20_000, sigma, xi, 7);
            let f = fit_gpd(10.0, &y, None).unwrap();
            // Standard errors at n = 20 000 are ≈ (1+ξ)/√n ≈ 0.009 for ξ and ≈ 1.4 %·σ for σ;
            // 0.04 and 6 % are four of them, loose enough for any seed, tight enough to catch
            // a wrong sign or a factor.
            assert!((f.xi - xi).abs() < 0.04, "xi {} vs {xi}", f.xi);
            assert!(
                (f.sigma / sigma - 1.0).abs() < 0.06,
                "sigma {} vs {sigma}",
                f.sigma
            );
        }
    }

    #[test]
    fn fit_is_a_local_maximum_of_the_likelihood() {
        let y = sample_gpd(3000, 1.5, 0.1, 11);
        let w = vec![1.0; y.len()];
        let f = fit_gpd(0.0, &y, None).unwrap();
        let l0 = gpd_log_likelihood(&y, &w, f.sigma, f.xi);
        // The fitted point's likelihood matches the profile value (1e-6 relative: same formula
        // evaluated two ways).
        assert!(
            (l0 - f.log_likelihood).abs() < 1e-6 * l0.abs(),
            "{l0} {}",
            f.log_likelihood
        );
        for (ds, dx) in [
            (1.01, 0.0),
            (0.99, 0.0),
            (1.0, 0.01),
            (1.0, -0.01),
            (1.01, 0.01),
        ] {
            let l = gpd_log_likelihood(&y, &w, f.sigma * ds, f.xi + dx);
            assert!(l < l0, "perturbation ({ds},{dx}) raised ℓ: {l} > {l0}");
        }
    }

    #[test]
    fn return_level_is_continuous_in_xi() {
        let f = |xi| GpdFit {
            threshold: 5.0,
            sigma: 2.0,
            xi,
            n: 100.0,
            log_likelihood: 0.0,
        };
        let l0 = f(0.0).level_once_in(3.0, 1000.0);
        assert!((l0 - (5.0 + 2.0 * 3000f64.ln())).abs() < 1e-12);
        // Within 1e-6 of ξ = 0 the level changes by O(ξ σ ln²(λs)/2) ≈ 6e-5: continuous.
        assert!((f(1e-6).level_once_in(3.0, 1000.0) - l0).abs() < 1e-4);
        assert!((f(-1e-6).level_once_in(3.0, 1000.0) - l0).abs() < 1e-4);
        // Exceeded once: the expected exceedances at that level is 1 (round trip, 1e-9).
        let g = f(0.3);
        let lvl = g.level_once_in(3.0, 1000.0);
        assert!((g.exceedances(lvl, 3.0, 1000.0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn runs_declustering() {
        let x = [0.0, 2.0, 3.0, 0.5, 2.5, 0.0, 0.0, 4.0, 0.0];
        // run 1: every down-crossing ends a cluster.
        assert_eq!(decluster_peaks(&x, 1.0, 1), vec![2.0, 1.5, 3.0]);
        // run 2: the single sample at 0.5 does not end the first cluster.
        assert_eq!(decluster_peaks(&x, 1.0, 2), vec![2.0, 3.0]);
    }

    #[test]
    fn return_level_inverts_exceedances_and_the_band_widens_outwards() {
        let y = sample_gpd(5000, 2.0, -0.1, 5);
        let f = fit_gpd(10.0, &y, None).unwrap();
        let w = vec![1.0; y.len()];
        let cov = gpd_covariance(&f, &y, &w, y.len() as f64).unwrap();
        // SE of ξ at n = 5000 ≈ (1+ξ)/√n ≈ 0.013; the numerical Hessian gets it within 30 %.
        let se = cov[1][1].sqrt();
        assert!((se / (0.9 / 5000f64.sqrt()) - 1.0).abs() < 0.3, "se {se}");
        let lvl = f.level_with(10.0, 3.0, 1000.0);
        assert!((f.exceedances(lvl, 3.0, 1000.0) - 10.0).abs() < 1e-9);
        let near = f.level_sd(&cov, 1000.0, 3.0, 1000.0);
        let far = f.level_sd(&cov, 1.0, 3.0, 1000.0);
        assert!(far > near && near >= 0.0, "{near} {far}");
        assert!(f.endpoint() > lvl);
    }

    #[test]
    fn threshold_choice_skips_a_non_gpd_bulk() {
        // Bulk: many values uniform on 0..10 (not GPD above 0); tail: GPD above 10 (ξ = −0.2).
        let mut v: Vec<f64> = (0..100_000)
            .map(|k| 10.0 * (k as f64 + 0.5) / 100_000.0)
            .collect();
        v.extend(sample_gpd(4000, 3.0, -0.2, 9).into_iter().map(|e| 10.0 + e));
        let w = vec![1.0; v.len()];
        let cands: Vec<f64> = (0..12).map(|k| 2.0 * k as f64).collect();
        let c = select_threshold(&v, &w, &w, &cands).unwrap();
        let u = c.candidates[c.chosen].threshold;
        assert!(c.stable);
        assert!(
            u >= 10.0,
            "threshold {u} inside the bulk: {:?}",
            c.candidates
        );
        assert!(
            (c.candidates[c.chosen].xi + 0.2).abs() < 0.1,
            "{u} {:?}",
            c.candidates
        );
    }
}
