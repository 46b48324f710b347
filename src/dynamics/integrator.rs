//! Zhai's explicit two-step integration method (Zhai 1996; formulas.md §9) over a general state
//! layout, with static equilibrium, time-step selection and divergence detection.
//!
//! ```text
//! X₊ = X + V Δt + (½ + ψ) A Δt² − ψ A₋ Δt²
//! V₊ = V + (1 + φ) A Δt − φ A₋ Δt
//! A₊ = M⁻¹ F(t₊, X₊, V₊)
//! ```
//! ψ = φ = ½, and ψ = φ = 0 on the first step (which has no A₋). Nonlinear forces (Hertz contact,
//! rollers) are evaluated at the predicted state without iteration, as the method intends.
//! Stable for ω_max Δt < 2 without damping.

use crate::error::Error;

/// A mechanical system with a diagonal mass matrix (modal or lumped coordinates).
pub trait Dynamics {
    /// Number of degrees of freedom.
    fn dofs(&self) -> usize;
    /// Diagonal of the mass matrix (kg, kg·m² or modal masses).
    fn mass(&self) -> &[f64];
    /// Generalised forces at time `t` for positions `x` and velocities `v`, written into `f`
    /// (overwrite, do not add). Must not allocate: it runs every step.
    fn forces(&mut self, t: f64, x: &[f64], v: &[f64], f: &mut [f64]);
    /// Human-readable name of degree of freedom `i` (for error messages).
    fn dof_name(&self, i: usize) -> String;
    /// Called after every accepted step (e.g. to move a track window); may change `x`, `v` and
    /// the stored previous acceleration consistently. Default: nothing.
    fn after_step(
        &mut self,
        _t: f64,
        _x: &mut [f64],
        _v: &mut [f64],
        _a: &mut [f64],
        _a_prev: &mut [f64],
    ) {
    }
    /// A fault that the last [`forces`](Dynamics::forces) call found in a sub-model, as (what,
    /// detail): e.g. a bearing whose load is non-finite or absurd while the state still looks
    /// finite. Checked after every step, so it must only read a stored flag. Default: none.
    fn fault(&self) -> Option<(String, String)> {
        None
    }
    /// Where the system is at time `t`, appended to error messages (e.g. ", leading wheelset at
    /// 1234.5 m"). Default: nothing.
    fn location(&self, _t: f64) -> String {
        String::new()
    }
}

/// Integrator parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZhaiParams {
    pub psi: f64,
    pub phi: f64,
}

impl Default for ZhaiParams {
    fn default() -> Self {
        ZhaiParams { psi: 0.5, phi: 0.5 }
    }
}

/// The integrator's state.
pub struct Zhai {
    pub params: ZhaiParams,
    pub dt: f64,
    pub t: f64,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    a_prev: Vec<f64>,
    f: Vec<f64>,
    pub steps: u64,
    first: bool,
    /// |x| above which a state counts as runaway, per DOF (set from the static state).
    pub runaway: Vec<f64>,
}

impl Zhai {
    /// Start from positions `x0` and velocities `v0` (normally the static equilibrium, v0 = 0).
    pub fn new<S: Dynamics>(sys: &mut S, dt: f64, x0: Vec<f64>, v0: Vec<f64>) -> Self {
        let n = sys.dofs();
        let mut z = Zhai {
            params: ZhaiParams::default(),
            dt,
            t: 0.0,
            x: x0,
            v: v0,
            a: vec![0.0; n],
            a_prev: vec![0.0; n],
            f: vec![0.0; n],
            steps: 0,
            first: true,
            runaway: vec![f64::INFINITY; n],
        };
        z.eval(sys);
        z
    }

    fn eval<S: Dynamics>(&mut self, sys: &mut S) {
        sys.forces(self.t, &self.x, &self.v, &mut self.f);
        let m = sys.mass();
        for ((a, f), m) in self.a.iter_mut().zip(&self.f).zip(m) {
            *a = f / m;
        }
    }

    /// Degree of freedom `i` finite and inside its runaway bound.
    fn dof_ok(&self, i: usize) -> bool {
        let xi = self.x[i];
        xi.is_finite()
            && self.v[i].is_finite()
            && self.a[i].is_finite()
            && xi.abs() <= self.runaway[i]
    }

    /// Every degree of freedom finite and inside its runaway bound (no early exit, no
    /// short-circuit: the pass vectorises).
    fn state_ok(&self) -> bool {
        let mut bad = false;
        for (((x, v), a), r) in self.x.iter().zip(&self.v).zip(&self.a).zip(&self.runaway) {
            bad |= !(x.is_finite() & v.is_finite() & a.is_finite()) | (x.abs() > *r);
        }
        !bad
    }

    /// One step. Fails, naming the time and the degree of freedom, when the state becomes
    /// non-finite or runs away.
    pub fn step<S: Dynamics>(&mut self, sys: &mut S) -> Result<(), Error> {
        let dt = self.dt;
        let (psi, phi) = if self.first {
            (0.0, 0.0)
        } else {
            (self.params.psi, self.params.phi)
        };
        let dt2 = dt * dt;
        // Iterators rather than indices: no bounds checks, so the loop vectorises.
        for (((x, v), &a), &ap) in self
            .x
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(&self.a)
            .zip(&self.a_prev)
        {
            *x += *v * dt + (0.5 + psi) * a * dt2 - psi * ap * dt2;
            *v += (1.0 + phi) * a * dt - phi * ap * dt;
        }
        std::mem::swap(&mut self.a, &mut self.a_prev);
        self.t += dt;
        self.eval(sys);
        self.first = false;
        self.steps += 1;
        // Divergence check every step: one branch-free pass over the state (vectorises), and
        // only when it finds something the search for the first offending degree of freedom.
        if !self.state_ok() {
            let i = (0..self.x.len())
                .find(|&i| !self.dof_ok(i))
                .unwrap_or_default();
            return Err(Error::numerical(
                "time integration",
                format!(
                    "state diverged at t = {:.6} s (step {}{}) in degree of freedom {} ({}): x = {:e}, v = {:e}; reduce the time step (Δt = {:e} s)",
                    self.t,
                    self.steps,
                    sys.location(self.t),
                    i,
                    sys.dof_name(i),
                    self.x[i],
                    self.v[i],
                    self.dt
                ),
            ));
        }
        // A sub-model's own check (a stored flag; see `Dynamics::fault`).
        if let Some((what, detail)) = sys.fault() {
            return Err(Error::numerical(
                what,
                format!(
                    "{detail} at t = {:.6} s (step {}{}); the state is running away: reduce the time step (Δt = {:e} s) or check the stiffness and load inputs",
                    self.t,
                    self.steps,
                    sys.location(self.t),
                    self.dt
                ),
            ));
        }
        sys.after_step(
            self.t,
            &mut self.x,
            &mut self.v,
            &mut self.a,
            &mut self.a_prev,
        );
        Ok(())
    }
}

/// Static equilibrium: positions at which all forces vanish with zero velocity, by Newton's
/// method with a finite-difference Jacobian (dense; run once per simulation).
pub fn static_equilibrium<S: Dynamics>(
    sys: &mut S,
    x0: Vec<f64>,
    tol_force: f64,
) -> Result<Vec<f64>, Error> {
    use nalgebra::{DMatrix, DVector};
    let n = sys.dofs();
    let zero = vec![0.0; n];
    let mut x = x0;
    let mut f = vec![0.0; n];
    let mut fp = vec![0.0; n];
    for iter in 0..50 {
        sys.forces(0.0, &x, &zero, &mut f);
        let res = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if res <= tol_force {
            return Ok(x);
        }
        let mut j = DMatrix::<f64>::zeros(n, n);
        for c in 0..n {
            let h = 1e-9 * x[c].abs().max(1e-6);
            let keep = x[c];
            x[c] = keep + h;
            sys.forces(0.0, &x, &zero, &mut fp);
            x[c] = keep;
            for r in 0..n {
                j[(r, c)] = (fp[r] - f[r]) / h;
            }
        }
        let rhs = DVector::from_iterator(n, f.iter().map(|v| -v));
        let dx = j.lu().solve(&rhs).ok_or_else(|| {
            Error::numerical(
                "static equilibrium",
                format!("singular stiffness at Newton iteration {iter}"),
            )
        })?;
        // Backtrack on the force residual (Hertz contact is stiff and one-sided).
        let mut lambda = 1.0;
        let mut xn = x.clone();
        loop {
            for i in 0..n {
                xn[i] = x[i] + lambda * dx[i];
            }
            sys.forces(0.0, &xn, &zero, &mut fp);
            let rn = fp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if rn < res || lambda < 1e-6 {
                break;
            }
            lambda *= 0.5;
        }
        x.copy_from_slice(&xn);
    }
    sys.forces(0.0, &x, &zero, &mut f);
    let (imax, res) = f.iter().enumerate().fold((0, 0.0f64), |(bi, bm), (i, v)| {
        if v.abs() > bm {
            (i, v.abs())
        } else {
            (bi, bm)
        }
    });
    Err(Error::numerical(
        "static equilibrium",
        format!(
            "no convergence in 50 Newton iterations; largest force residual {res:e} in {}",
            sys.dof_name(imax)
        ),
    ))
}

/// Highest natural angular frequency of the system linearised at `x` (rad/s), by power iteration
/// on M⁻¹K with finite-difference stiffness-vector products. Damping is ignored (it only lowers
/// the stability limit slightly: ω Δt < 1.8 at 5 % damping against 2 undamped).
pub fn highest_frequency<S: Dynamics>(sys: &mut S, x: &[f64]) -> f64 {
    let n = sys.dofs();
    let zero = vec![0.0; n];
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    sys.forces(0.0, x, &zero, &mut f0);
    let m: Vec<f64> = sys.mass().to_vec();
    // Deterministic start vector with every component present.
    let mut u: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let mut lambda = 0.0;
    let mut xp = x.to_vec();
    for _ in 0..300 {
        let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
        for v in u.iter_mut() {
            *v /= norm;
        }
        let h = 1e-9;
        for i in 0..n {
            xp[i] = x[i] + h * u[i];
        }
        sys.forces(0.0, &xp, &zero, &mut f1);
        // w = M⁻¹ K u = −M⁻¹ (F(x + h u) − F(x))/h
        let mut w: Vec<f64> = (0..n).map(|i| -(f1[i] - f0[i]) / h / m[i]).collect();
        // |w| for unit u converges to the dominant eigenvalue of M⁻¹K.
        let l = w.iter().map(|v| v * v).sum::<f64>().sqrt();
        std::mem::swap(&mut u, &mut w);
        if (l - lambda).abs() <= 1e-4 * l.abs() {
            lambda = l;
            break;
        }
        lambda = l;
    }
    lambda.max(0.0).sqrt()
}

/// Default fraction of the stability limit 2/ω_max used as the time step. Zhai's method with
/// ψ = φ = ½ is second-order accurate and gains energy slowly in undamped oscillation (its
/// velocity update is the two-step Adams–Bashforth rule); at 0.25 the undamped wheelset-on-track
/// test drifts by 0.08 % of its vibration energy in one simulated second (0.7 gives 0.6 %),
/// inside the 0.1 % the energy check requires. Override per case with `time_step_s`.
pub const DEFAULT_STEP_SAFETY: f64 = 0.25;

/// Time step from the stiffest element: `safety` × 2/ω_max at the state `x`.
pub fn choose_time_step<S: Dynamics>(sys: &mut S, x: &[f64], safety: f64) -> f64 {
    safety * 2.0 / highest_frequency(sys, x)
}

/// A system with some coordinates held at zero by stiff restraints (k = 1e9 per coordinate):
/// for sub-analyses such as vertical statics with the lateral coordinates held. Not for time
/// integration of a running vehicle (the restraint is an extra stiffness).
pub struct Restrained<'a, S: Dynamics> {
    pub inner: &'a mut S,
    pub held: Vec<usize>,
}

impl<S: Dynamics> Dynamics for Restrained<'_, S> {
    fn dofs(&self) -> usize {
        self.inner.dofs()
    }
    fn mass(&self) -> &[f64] {
        self.inner.mass()
    }
    fn forces(&mut self, t: f64, x: &[f64], v: &[f64], f: &mut [f64]) {
        self.inner.forces(t, x, v, f);
        for &i in &self.held {
            f[i] -= 1e9 * x[i];
        }
    }
    fn dof_name(&self, i: usize) -> String {
        self.inner.dof_name(i)
    }
    fn fault(&self) -> Option<(String, String)> {
        self.inner.fault()
    }
    fn location(&self, t: f64) -> String {
        self.inner.location(t)
    }
}
