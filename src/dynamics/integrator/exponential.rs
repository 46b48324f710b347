//! The exponential two-step rule along one stiff damper (see the parent module's doc): the
//! motion along the damper direction g obeys u̇ = −κu + N(t), u = gᵀv, κ = c gᵀM⁻¹g; the step
//! integrates the linear part exactly and N(t) as the straight line through its values at the
//! last two step starts (an exponential Adams–Bashforth rule, ETD2; Cox & Matthews 2002,
//! docs/references.md §22).

/// The exponential integrator's weights φ₁, φ₂, φ₃ at z = κΔt ≥ 0:
/// φ₁ = (1 − e⁻ᶻ)/z, φ₂ = (z − 1 + e⁻ᶻ)/z², φ₃ = (z²/2 − z + 1 − e⁻ᶻ)/z³
/// (1, ½, ⅙ at z = 0).
pub fn phi_functions(z: f64) -> [f64; 3] {
    if z < 0.1 {
        // The closed forms lose digits to cancellation (φ₃: 2e-13 relative at z = 0.02, 1e-14
        // at 0.1); the series φₖ = Σ (−z)ʲ/(j + k)! to j = 9 is exact to 1e-16 relative here
        // (next term z¹⁰/(10 + k)!).
        let series = |k: u32| {
            let mut fact = (1..=k).map(f64::from).product::<f64>();
            let (mut term_z, mut sum) = (1.0, 0.0);
            for j in 0..=9 {
                sum += term_z / fact;
                term_z *= -z;
                fact *= f64::from(j + k + 1);
            }
            sum
        };
        return [series(1), series(2), series(3)];
    }
    let e = (-z).exp_m1(); // e⁻ᶻ − 1
    [
        -e / z,
        (z + e) / (z * z),
        (0.5 * z * z - z - e) / (z * z * z),
    ]
}

/// What the step knows along one damper direction g: u = gᵀv and gᵀa (a = M⁻¹F, which holds
/// the damper's own −κu) at this step's start, and both at the previous step's start, with
/// the previous u taken along this step's g and weighted with this step's κ below.
#[derive(Debug, Clone, Copy)]
pub struct Along {
    pub u: f64,
    pub acc: f64,
    /// `None` on a step without a previous one (the first, or after the dampers changed).
    pub previous: Option<(f64, f64)>,
}

/// Increments (Δ(gᵀx), Δu) over a step of `dt` along a damper of rate `kappa` ≥ 0.
///
/// The rest of the acceleration N = gᵀa + κu is extrapolated linearly from its last two
/// values, both built with the current κ (κ follows the normal force, which the polygon
/// modulates at a few hundred hertz: with each value's own κ the rule is first order). The
/// velocity increment is ETD2's, (e⁻ᶻ − 1)u + Δt[(φ₁ + φ₂)N − φ₂N₋]. The position increment
/// Δt φ₁u + Δt²(w₁N + w₂N₋) blends Zhai's weights (1, −½), which the other degrees of freedom
/// use, at z → 0 with the exact integral's (φ₂ + φ₃, −φ₃) at z → ∞ through 1/(1 + z); the
/// weights sum to φ₂ either way, so a constant N is integrated exactly. The exact weights
/// alone make the scalar test equation unstable from ωΔt ≈ 0.25; with the blend it is stable
/// for ωΔt ≤ 1 at every κΔt (tests below), and second order as κΔt → 0 (at κΔt ≈ 1 the
/// position's error falls between first and second order: `zhai.rs` tests). Without a
/// previous step N is held constant (ETD1).
pub fn increments(dt: f64, kappa: f64, s: Along) -> (f64, f64) {
    let z = kappa * dt;
    let [p1, p2, p3] = phi_functions(z);
    let n = s.acc + kappa * s.u;
    // e⁻ᶻ − 1 = −z φ₁.
    let decay = -z * p1;
    match s.previous {
        None => (dt * p1 * s.u + dt * dt * p2 * n, decay * s.u + dt * p1 * n),
        Some((u_prev, acc_prev)) => {
            let n_prev = acc_prev + kappa * u_prev;
            let blend = 1.0 / (1.0 + z);
            let w1 = p2 + p3 + blend * (p2 - p3);
            let w2 = -p3 - blend * (p2 - p3);
            (
                dt * p1 * s.u + dt * dt * (w1 * n + w2 * n_prev),
                decay * s.u + dt * ((p1 + p2) * n - p2 * n_prev),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_functions_match_their_closed_forms_and_limits() {
        assert_eq!(phi_functions(0.0), [1.0, 0.5, 1.0 / 6.0]);
        // At the switch the two forms agree to 1e-13 (the closed form of φ₃ is good to about
        // 1e-14 there).
        let z: f64 = 0.1 - 1e-12;
        let below = phi_functions(z);
        let e = (-z).exp_m1();
        let closed = [
            -e / z,
            (z + e) / (z * z),
            (0.5 * z * z - z - e) / (z * z * z),
        ];
        for k in 0..3 {
            assert!(
                (below[k] - closed[k]).abs() < 1e-13 * closed[k],
                "φ{}",
                k + 1
            );
        }
        // Large z: φₖ → 1/z, 1/z, 1/(2z) − 1/z² ….
        let [p1, p2, p3] = phi_functions(1e4);
        assert!((p1 * 1e4 - 1.0).abs() < 1e-12);
        assert!((p2 * 1e4 - (1.0 - 1e-4)).abs() < 1e-12);
        assert!((p3 * 1e4 - (0.5 - 1e-4 + 1e-8)).abs() < 1e-12);
    }

    /// u̇ = −κu + N(t) with N = cos(Ωt), u(0) = 0, integrated to t = 1 by [`increments`] alone
    /// (with the explicit rule of the other degrees of freedom there is nothing else): the
    /// error against the exact solution.
    fn forced_decay_error(kappa: f64, dt: f64) -> f64 {
        let omega = 7.0_f64;
        let steps = (1.0 / dt).round() as usize;
        let (mut u, mut prev) = (0.0_f64, None);
        for k in 0..steps {
            let t = k as f64 * dt;
            let acc = -kappa * u + (omega * t).cos();
            let (_, du) = increments(
                dt,
                kappa,
                Along {
                    u,
                    acc,
                    previous: prev,
                },
            );
            prev = Some((u, acc));
            u += du;
        }
        // u(t) = [κ cos Ωt + Ω sin Ωt − κ e^{−κt}]/(κ² + Ω²).
        let exact = (kappa * omega.cos() + omega * omega.sin() - kappa * (-kappa).exp())
            / (kappa * kappa + omega * omega);
        (u - exact).abs()
    }

    #[test]
    fn the_velocity_rule_is_second_order_at_every_stiffness() {
        // Halving the step divides the error by 4 (2nd order) within 15 %, from a non-stiff
        // (κΔt ≈ 0.01) to a very stiff damper (κΔt ≈ 50): ETD2's error is O(Δt²) uniformly in
        // κ, where backward Euler's is O(Δt) (the step dependence this rule removes).
        for kappa in [1.0, 40.0, 5e3] {
            let e1 = forced_decay_error(kappa, 0.01);
            let e2 = forced_decay_error(kappa, 0.005);
            let ratio = e1 / e2;
            assert!(
                (3.4..4.6).contains(&ratio),
                "κ {kappa}: {e1:e} / {e2:e} = {ratio}"
            );
        }
    }

    /// Spectral radius of one step of the scalar test equation ẍ = −ω²x − κẋ (all of it along
    /// the damper, N = −ω²x) at ωΔt = `wh`, κΔt = `q`: state (x, uΔt, x₋, u₋Δt).
    fn spectral_radius(wh: f64, q: f64) -> f64 {
        let step = |s: [f64; 4]| {
            let (x, u, xp, up) = (s[0], s[1], s[2], s[3]);
            let acc = -wh * wh * x - q * u;
            let acc_prev = -wh * wh * xp - q * up;
            let (dx, du) = increments(
                1.0,
                q,
                Along {
                    u,
                    acc,
                    previous: Some((up, acc_prev)),
                },
            );
            [x + dx, u + du, x, u]
        };
        let cols: Vec<[f64; 4]> = (0..4)
            .map(|c| {
                let mut e = [0.0; 4];
                e[c] = 1.0;
                step(e)
            })
            .collect();
        let m = nalgebra::Matrix4::from_fn(|r, c| cols[c][r]);
        m.complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_test_equation_is_stable_for_omega_dt_up_to_one_at_every_kappa_dt() {
        for i in 0..=20 {
            for q in [0.0, 0.01, 0.1, 0.5, 1.0, 1.6, 3.0, 10.0, 100.0, 1e4] {
                let wh = i as f64 / 20.0;
                if i == 0 && q == 0.0 {
                    // A free mass: the double eigenvalue 1 of a drift, which the eigensolver
                    // returns to √ε only.
                    continue;
                }
                let r = spectral_radius(wh, q);
                assert!(r <= 1.0 + 1e-9, "ωΔt {wh}, κΔt {q}: {r}");
            }
        }
    }
}
