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
//!
//! **Stiff dampers.** The velocity update is the two-step Adams–Bashforth rule, which is stable
//! for a damping rate κ = c/m only while κΔt < 1 (0.94 at ωΔt = 0.5). The wheel–rail creep force
//! is such a damper between a heavy wheelset and the light rail head (c = f22/V ≈ 1e5 N·s/m on
//! ≈ 3 kg of modal mass: κΔt ≈ 1.5 at 250 km/h, more at lower speed), so a system may declare
//! rank-one dampers c g gᵀ ([`ImplicitDamper`]) that the step treats linearly implicitly
//! (a W-method): both acceleration combinations of the step are multiplied by
//! P = Π (I + Δt c M⁻¹ g gᵀ)⁻¹ (Sherman–Morrison, O(len g) each):
//!
//! ```text
//! X₊ = X + V Δt + P[(½ + ψ) A − ψ A₋] Δt²
//! V₊ = V + P[(1 + φ) A − φ A₋] Δt
//! ```
//!
//! Forces are still evaluated in full at the predicted state, so a steady state is exact and
//! motions slow against 1/κ are untouched (P → I on them to O(Δt/τ)); only the fast relaxation
//! along M⁻¹g, whose time constant m/c (≈ 27 µs) is below the model's resolution anyway, is
//! damped instead of amplified. Stability (scalar model a = −ω²x − κv with the damper implicit):
//! spectral radius ≤ 1 for every κΔt ≥ 0 and ωΔt ≤ 1.5 (checked in the tests below and in
//! `tests/numerical_integrity.rs` on the coupled model); P is an M-norm contraction, so several
//! dampers applied in sequence stay stable. Accuracy: first order along the damper direction
//! (a W-method with the exact Jacobian there), second order elsewhere.

pub use super::static_jacobian::LinearPart;
use super::static_jacobian::{CondensedFactors, CondensedParts, StaticJacobian};
use crate::error::Error;

/// A velocity-proportional coupling f = −c g (gᵀv) that the integrator treats linearly
/// implicitly (see the module doc): g has a few scattered entries `head` and one contiguous
/// block `block` starting at state index `block_start`; `c` ≥ 0 is the tangent damping
/// coefficient −∂f/∂(gᵀv) at the last force evaluation. The force itself stays in
/// [`Dynamics::forces`]; this only tells the step how stiff it is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImplicitDamper {
    /// What it is (for step-limit reports), e.g. "wheel 1 left lateral creep".
    pub name: String,
    pub c: f64,
    pub head: Vec<(usize, f64)>,
    pub block_start: usize,
    pub block: Vec<f64>,
    /// Σ over the block of g² / m, when the system computes it as it fills the block (the
    /// coupled model: its blocks are mode shapes on modes of one modal mass, so two dot
    /// products it has at hand); `None`: the integrator sums it every step. Checked against
    /// the sum to 1e-12 in builds with debug assertions (two sums of a few hundred positive
    /// terms in different orders agree to ~1e-13; the mode shapes are recomputed per step, so
    /// a stale or wrong declaration differs at order one).
    pub block_inverse_mass: Option<f64>,
}

impl ImplicitDamper {
    /// gᵀ w (the block on the sixteen accumulators of [`super::dot`]: it is a few hundred
    /// terms).
    #[inline]
    fn dot(&self, w: &[f64]) -> f64 {
        let head: f64 = self.head.iter().map(|&(i, g)| g * w[i]).sum();
        let o = self.block_start;
        head + super::dot::dot1(&self.block, &w[o..o + self.block.len()])
    }

    /// (gᵀ a, gᵀ b) in one pass over the block, each summed exactly as [`Self::dot`] sums it.
    #[inline(always)]
    fn dot_pair(&self, a: &[f64], b: &[f64]) -> (f64, f64) {
        let ha: f64 = self.head.iter().map(|&(i, g)| g * a[i]).sum();
        let hb: f64 = self.head.iter().map(|&(i, g)| g * b[i]).sum();
        let o = self.block_start;
        let n = self.block.len();
        let (da, db) = super::dot::dot2(&self.block, &a[o..o + n], &b[o..o + n]);
        (ha + da, hb + db)
    }

    /// [`Self::apply_inverse`] on `a` and on `b` in one pass over the block: the same numbers
    /// (the two updates are independent).
    #[inline(always)]
    fn apply_inverse_pair(
        &self,
        dt: f64,
        inv_m: &[f64],
        g_minv_g: f64,
        a: &mut [f64],
        b: &mut [f64],
    ) {
        let hc = dt * self.c;
        if hc <= 0.0 {
            return;
        }
        let (da, db) = self.dot_pair(a, b);
        let sa = da * hc / (1.0 + hc * g_minv_g);
        let sb = db * hc / (1.0 + hc * g_minv_g);
        for &(i, g) in &self.head {
            a[i] -= sa * g * inv_m[i];
            b[i] -= sb * g * inv_m[i];
        }
        let o = self.block_start;
        let n = self.block.len();
        for (((x, y), g), im) in a[o..o + n]
            .iter_mut()
            .zip(b[o..o + n].iter_mut())
            .zip(&self.block)
            .zip(&inv_m[o..o + n])
        {
            *x -= sa * g * im;
            *y -= sb * g * im;
        }
    }

    /// gᵀ M⁻¹ g: the inverse of the effective mass the damper acts on, 1/kg: the block's part
    /// as declared ([`Self::block_inverse_mass`]) or summed on four accumulators (a single sum
    /// of a few hundred terms is one chain of dependent adds; eight of them per step cost 3 %
    /// of a coupled-model step).
    #[inline(always)]
    pub fn inverse_mass(&self, inv_m: &[f64]) -> f64 {
        let head: f64 = self.head.iter().map(|&(i, g)| g * g * inv_m[i]).sum();
        let block = match self.block_inverse_mass {
            Some(block) => {
                debug_assert!(
                    {
                        let sum = self.block_sum(inv_m);
                        (block - sum).abs() <= 1e-12 * sum.abs()
                    },
                    "{}: the declared block inverse mass {block:e} is not the sum {:e}",
                    self.name,
                    self.block_sum(inv_m)
                );
                block
            }
            None => self.block_sum(inv_m),
        };
        head + block
    }

    /// Σ over the block of g² / m.
    #[inline(always)]
    fn block_sum(&self, inv_m: &[f64]) -> f64 {
        let b = &inv_m[self.block_start..self.block_start + self.block.len()];
        let mut acc = [0.0; 4];
        let (mut cg, mut cm) = (self.block.chunks_exact(4), b.chunks_exact(4));
        for (g, im) in (&mut cg).zip(&mut cm) {
            for k in 0..4 {
                acc[k] += g[k] * g[k] * im[k];
            }
        }
        let mut s = 0.0;
        for (g, im) in cg.remainder().iter().zip(cm.remainder()) {
            s += g * g * im;
        }
        s + (acc[0] + acc[1]) + (acc[2] + acc[3])
    }

    /// [`Self::inverse_mass`] of every damper, into `out`.
    #[inline(always)]
    pub fn inverse_masses(dampers: &[ImplicitDamper], inv_m: &[f64], out: &mut Vec<f64>) {
        // A plain loop: `extend(map(..))` compiled as a separate (non-AVX) function.
        out.clear();
        for d in dampers {
            out.push(d.inverse_mass(inv_m));
        }
    }

    /// w ← (I + dt c M⁻¹ g gᵀ)⁻¹ w for the given gᵀM⁻¹g (the reference for
    /// [`Self::apply_inverse_pair`], which the step uses).
    #[cfg(test)]
    fn apply_inverse(&self, dt: f64, inv_m: &[f64], g_minv_g: f64, w: &mut [f64]) {
        let hc = dt * self.c;
        if hc <= 0.0 {
            return;
        }
        let s = self.dot(w) * hc / (1.0 + hc * g_minv_g);
        for &(i, g) in &self.head {
            w[i] -= s * g * inv_m[i];
        }
        let o = self.block_start;
        let n = self.block.len();
        for ((wi, g), im) in w[o..o + n]
            .iter_mut()
            .zip(&self.block)
            .zip(&inv_m[o..o + n])
        {
            *wi -= s * g * im;
        }
    }
}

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
    /// Stiff velocity couplings of the last [`forces`](Dynamics::forces) evaluation that the
    /// step treats implicitly (see the module doc). Default: none.
    fn implicit_dampers(&self) -> &[ImplicitDamper] {
        &[]
    }
    /// Groups of degrees of freedom for the per-subsystem step limits (name, state indices).
    /// Default: the whole system as one group.
    fn dof_groups(&self) -> Vec<(String, Vec<usize>)> {
        vec![("system".to_string(), (0..self.dofs()).collect())]
    }
    /// Number of internal force channels checked for numerical health at every step (see
    /// [`super::health`]). Default: none.
    fn health_channel_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Values of the health channels at the last force evaluation, written into `out`.
    fn health_channel_values(&self, _out: &mut [f64]) {}
    /// Diagonal blocks of the static stiffness that couple to each other only through the
    /// remaining coordinates (the border): e.g. each rail window's coordinates, coupled to the
    /// others only through the vehicle. [`static_equilibrium`] then eliminates the blocks one by
    /// one (Schur complement on the border) instead of factorising the whole Jacobian; it
    /// checks the claim on every Jacobian and factorises densely when it does not hold.
    /// Default: none.
    fn static_blocks(&self) -> Vec<Vec<usize>> {
        Vec::new()
    }
    /// Coordinate sets on which the forces at time 0 and zero velocity depend linearly through
    /// a constant stiffness acting on the set's own rows, and otherwise only through a few scalar
    /// projections dᵀq of the set's coordinates: a rail window, whose own forces are −K q and
    /// which meets the wheels only through the rail-head displacements under them.
    /// [`StaticJacobian`] then gets the set's columns from one force evaluation per projection
    /// instead of one per coordinate, and [`static_equilibrium`] condenses the sets onto their
    /// projections (see [`super::static_jacobian`]). Default: none (every column by finite
    /// differences).
    fn static_linear_parts(&mut self) -> Vec<LinearPart> {
        Vec::new()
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
    /// 1/m per DOF and scratch for the implicit-damper step.
    inv_m: Vec<f64>,
    ax: Vec<f64>,
    av: Vec<f64>,
    /// gᵀM⁻¹g per implicit damper (scratch).
    gmg: Vec<f64>,
    /// The state ranges [start, end) that the implicit dampers touch (blocks and heads, sorted
    /// and merged), for the damper structure described by `damper_shape`.
    damper_cover: Vec<(usize, usize)>,
    /// Per damper: block start, block length, head length, head indices (what `damper_cover`
    /// was computed from; the coupled model keeps it fixed, so it is rebuilt only on change).
    damper_shape: Vec<usize>,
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
            inv_m: sys.mass().iter().map(|m| 1.0 / m).collect(),
            ax: vec![0.0; n],
            av: vec![0.0; n],
            gmg: Vec::new(),
            damper_cover: Vec::new(),
            damper_shape: Vec::new(),
            steps: 0,
            first: true,
            runaway: vec![f64::INFINITY; n],
        };
        z.eval(sys);
        z
    }

    fn eval<S: Dynamics>(&mut self, sys: &mut S) {
        sys.forces(self.t, &self.x, &self.v, &mut self.f);
        for ((a, f), im) in self.a.iter_mut().zip(&self.f).zip(&self.inv_m) {
            *a = f * im;
        }
    }

    /// [`Self::eval`], then whether every degree of freedom is finite and inside its runaway
    /// bound.
    fn eval_checked<S: Dynamics>(&mut self, sys: &mut S) -> bool {
        sys.forces(self.t, &self.x, &self.v, &mut self.f);
        crate::cpu::avx_dispatch!(
            self.accelerations_checked_avx(),
            self.accelerations_checked_impl()
        )
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn accelerations_checked_avx(&mut self) -> bool {
        self.accelerations_checked_impl()
    }

    /// The accelerations from the forces and the divergence check in one pass over the state
    /// (no early exit, no short-circuit: the pass vectorises).
    #[inline(always)]
    fn accelerations_checked_impl(&mut self) -> bool {
        let mut bad = false;
        for (((((a, f), im), x), v), r) in self
            .a
            .iter_mut()
            .zip(&self.f)
            .zip(&self.inv_m)
            .zip(&self.x)
            .zip(&self.v)
            .zip(&self.runaway)
        {
            *a = f * im;
            // Finite and inside the runaway bound, as floating-point compares (|y| ≤ MAX is
            // false exactly for ±∞ and NaN; `is_finite` compiles to integer compares, which
            // AVX does only on half registers): x finite with |x| ≤ r, v and a finite.
            let ok = (x.abs() <= r.min(f64::MAX)) & (v.abs() <= f64::MAX) & (a.abs() <= f64::MAX);
            bad |= !ok;
        }
        !bad
    }

    /// Degree of freedom `i` finite and inside its runaway bound.
    fn dof_ok(&self, i: usize) -> bool {
        let xi = self.x[i];
        xi.is_finite()
            && self.v[i].is_finite()
            && self.a[i].is_finite()
            && xi.abs() <= self.runaway[i]
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn predict_avx(&mut self, dampers: &[ImplicitDamper], psi: f64, phi: f64) {
        self.predict_impl(dampers, psi, phi)
    }

    /// The step's update of positions and velocities from the accelerations (see the module
    /// doc), with the implicit dampers' correction.
    fn predict(&mut self, dampers: &[ImplicitDamper], psi: f64, phi: f64) {
        crate::cpu::avx_dispatch!(
            self.predict_avx(dampers, psi, phi),
            self.predict_impl(dampers, psi, phi)
        )
    }

    #[inline(always)]
    fn predict_impl(&mut self, dampers: &[ImplicitDamper], psi: f64, phi: f64) {
        let dt = self.dt;
        let dt2 = dt * dt;
        if dampers.is_empty() {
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
        } else {
            // The explicit increments ax, av are stored only where a damper acts; elsewhere
            // the update uses them at once (the same operations, so the same numbers).
            if !Self::shape_matches(dampers, &self.damper_shape) {
                (self.damper_shape, self.damper_cover) = Self::damper_cover(dampers);
            }
            let n = self.x.len();
            let mut done = 0;
            for &(start, end) in self.damper_cover.iter().chain(&[(n, n)]) {
                for (((x, v), &a), &ap) in self.x[done..start]
                    .iter_mut()
                    .zip(self.v[done..start].iter_mut())
                    .zip(&self.a[done..start])
                    .zip(&self.a_prev[done..start])
                {
                    let ax = (0.5 + psi) * a - psi * ap;
                    let av = (1.0 + phi) * a - phi * ap;
                    *x += *v * dt + ax * dt2;
                    *v += av * dt;
                }
                for (((ax, av), &a), &ap) in self.ax[start..end]
                    .iter_mut()
                    .zip(self.av[start..end].iter_mut())
                    .zip(&self.a[start..end])
                    .zip(&self.a_prev[start..end])
                {
                    *ax = (0.5 + psi) * a - psi * ap;
                    *av = (1.0 + phi) * a - phi * ap;
                }
                done = end;
            }
            ImplicitDamper::inverse_masses(dampers, &self.inv_m, &mut self.gmg);
            for (d, &gmg) in dampers.iter().zip(&self.gmg) {
                d.apply_inverse_pair(dt, &self.inv_m, gmg, &mut self.ax, &mut self.av);
            }
            for &(start, end) in &self.damper_cover {
                for (((x, v), &ax), &av) in self.x[start..end]
                    .iter_mut()
                    .zip(self.v[start..end].iter_mut())
                    .zip(&self.ax[start..end])
                    .zip(&self.av[start..end])
                {
                    *x += *v * dt + ax * dt2;
                    *v += av * dt;
                }
            }
        }
    }

    /// Whether `shape` describes the dampers' blocks and heads (see `damper_shape`).
    fn shape_matches(dampers: &[ImplicitDamper], shape: &[usize]) -> bool {
        let mut it = shape.iter().copied();
        for d in dampers {
            if it.next() != Some(d.block_start)
                || it.next() != Some(d.block.len())
                || it.next() != Some(d.head.len())
            {
                return false;
            }
            for &(i, _) in &d.head {
                if it.next() != Some(i) {
                    return false;
                }
            }
        }
        it.next().is_none()
    }

    /// The dampers' shape and the sorted, merged ranges of the state they touch.
    #[cold]
    fn damper_cover(dampers: &[ImplicitDamper]) -> (Vec<usize>, Vec<(usize, usize)>) {
        let mut shape = Vec::new();
        let mut ranges = Vec::new();
        for d in dampers {
            shape.extend([d.block_start, d.block.len(), d.head.len()]);
            shape.extend(d.head.iter().map(|&(i, _)| i));
            ranges.push((d.block_start, d.block_start + d.block.len()));
            ranges.extend(d.head.iter().map(|&(i, _)| (i, i + 1)));
        }
        ranges.sort_unstable();
        let mut cover: Vec<(usize, usize)> = Vec::with_capacity(ranges.len());
        for (start, end) in ranges {
            match cover.last_mut() {
                Some(last) if start <= last.1 => last.1 = last.1.max(end),
                _ => cover.push((start, end)),
            }
        }
        (shape, cover)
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
        self.predict(sys.implicit_dampers(), psi, phi);
        std::mem::swap(&mut self.a, &mut self.a_prev);
        self.t += dt;
        let ok = self.eval_checked(sys);
        self.first = false;
        self.steps += 1;
        // Divergence check every step: one branch-free pass over the state (vectorises, fused
        // with the accelerations), and only when it finds something the search for the first
        // offending degree of freedom.
        if !ok {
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
/// method with a finite-difference Jacobian ([`StaticJacobian`]: the columns of the system's
/// [`Dynamics::static_linear_parts`] from one difference per projection), factorised with those
/// parts condensed onto their projections when they hold, else by block elimination when the
/// system declares [`Dynamics::static_blocks`], else densely. A factorisation is reused for the
/// following iterations (chord steps, one force evaluation each) as long as each step reduces
/// the residual at least fourfold; otherwise, or when its step finds no decrease, the Jacobian
/// is rebuilt. The converged state meets the same tolerance either way.
pub fn static_equilibrium<S: Dynamics>(
    sys: &mut S,
    x0: Vec<f64>,
    tol_force: f64,
) -> Result<Vec<f64>, Error> {
    use nalgebra::DVector;
    let n = sys.dofs();
    let zero = vec![0.0; n];
    let mut x = x0;
    let mut f = vec![0.0; n];
    let mut fp = vec![0.0; n];
    // Stall detection (deterministic, unlike a wall-clock cap): Newton has failed when the line
    // search with a fresh Jacobian finds no decrease in 3 consecutive iterations, or when 10
    // Jacobians reduce the residual by less than half (a state with no equilibrium nearby, e.g.
    // a curve whose uncompensated acceleration the contact cannot carry).
    let mut no_decrease = 0;
    let mut history: Vec<f64> = Vec::new();
    let blocks = sys.static_blocks();
    let parts = sys.static_linear_parts();
    let condensed = CondensedParts::new(n, &parts);
    let blocked = (!blocks.is_empty()).then(|| BlockArrow::new(n, blocks));
    let mut fact: Option<Factorization> = None;
    let mut prev_res = f64::INFINITY;
    let mut iterations = 0;
    for iter in 0..200 {
        iterations = iter + 1;
        sys.forces(0.0, &x, &zero, &mut f);
        let res = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if res <= tol_force {
            return Ok(x);
        }
        let stale = fact.is_some() && res > 0.25 * prev_res;
        let fresh = fact.is_none() || stale;
        if fresh {
            history.push(res);
            let k = history.len() - 1;
            if no_decrease >= 3 || (k >= 10 && res > 0.5 * history[k - 10]) {
                break;
            }
            let sj = StaticJacobian::new(sys, &mut x, &f, &parts);
            fact = Some(match condensed.as_ref().and_then(|c| c.factorise(&sj)) {
                Some(cf) => Factorization::Condensed(cf),
                None => {
                    let j = sj.dense(&parts);
                    match &blocked {
                        Some(b) if b.holds_for(&j) => match b.factorise(&j) {
                            Some(bf) => Factorization::Blocks(bf),
                            None => Factorization::Dense(j.lu()),
                        },
                        _ => Factorization::Dense(j.lu()),
                    }
                }
            });
        }
        let rhs = DVector::from_iterator(n, f.iter().map(|v| -v));
        let Some(dx) = fact
            .as_ref()
            .and_then(|fa| fa.solve(&rhs, condensed.as_ref()))
        else {
            if !fresh {
                // An older factorisation failed here: rebuild at this state.
                fact = None;
                continue;
            }
            return Err(Error::numerical(
                "static equilibrium",
                format!("singular stiffness at Newton iteration {iter}"),
            ));
        };
        // Backtrack on the force residual (Hertz contact is stiff and one-sided).
        let mut lambda = 1.0;
        let mut xn = x.clone();
        let mut decreased = false;
        loop {
            for i in 0..n {
                xn[i] = x[i] + lambda * dx[i];
            }
            sys.forces(0.0, &xn, &zero, &mut fp);
            let rn = fp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if rn < res {
                decreased = true;
                break;
            }
            if lambda < 1e-6 {
                break;
            }
            lambda *= 0.5;
        }
        if decreased {
            if fresh {
                no_decrease = 0;
            }
            x.copy_from_slice(&xn);
            prev_res = res;
        } else if !fresh {
            // The step of an older factorisation found no decrease: rebuild here.
            fact = None;
        } else {
            no_decrease += 1;
            x.copy_from_slice(&xn);
            fact = None;
        }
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
            "no convergence after {iterations} Newton iterations ({} Jacobians; {}); largest force residual {res:e} N in {} (tolerance {tol_force:e} N): no static equilibrium near the start state",
            history.len(),
            if no_decrease >= 3 {
                "the line search found no decrease"
            } else if iterations >= 200 {
                "iteration limit"
            } else {
                "the residual stalled"
            },
            sys.dof_name(imax)
        ),
    ))
}

/// A factorised static Jacobian, reused over chord iterations.
enum Factorization {
    Dense(nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>),
    Blocks(BlockFactors),
    /// The linear parts condensed onto their projections (with the parts' constant factors).
    Condensed(CondensedFactors),
}

impl Factorization {
    fn solve(
        &self,
        r: &nalgebra::DVector<f64>,
        parts: Option<&CondensedParts>,
    ) -> Option<nalgebra::DVector<f64>> {
        let x = match self {
            Factorization::Dense(lu) => lu.solve(r)?,
            Factorization::Blocks(b) => b.solve(r)?,
            Factorization::Condensed(c) => parts?.solve(c, r)?,
        };
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// A block-arrow partition of a square matrix: diagonal blocks that touch each other only
/// through a border (every index in no block). Solving J x = r then costs one LU per block plus
/// one on the border's Schur complement S = D − Σ C_k A_k⁻¹ B_k, instead of one LU of the whole
/// J: for the coupled model (four rail windows of ~320 coordinates, a border of 71 vehicle
/// coordinates) about a tenth of the dense factorisation's work.
struct BlockArrow {
    blocks: Vec<Vec<usize>>,
    border: Vec<usize>,
    /// Block number of each index (`usize::MAX`: border).
    owner: Vec<usize>,
}

impl BlockArrow {
    fn new(n: usize, blocks: Vec<Vec<usize>>) -> Self {
        let mut owner = vec![usize::MAX; n];
        for (k, b) in blocks.iter().enumerate() {
            for &i in b {
                owner[i] = k;
            }
        }
        let border = (0..n).filter(|&i| owner[i] == usize::MAX).collect();
        BlockArrow {
            blocks,
            border,
            owner,
        }
    }

    /// Whether J has no entry between two different blocks. Finite differences of forces that
    /// do not depend on a coordinate are exactly zero, so the test is exact.
    fn holds_for(&self, j: &nalgebra::DMatrix<f64>) -> bool {
        self.blocks.iter().enumerate().all(|(k, b)| {
            b.iter().all(|&c| {
                let col = j.column(c);
                col.iter()
                    .zip(&self.owner)
                    .all(|(v, &o)| *v == 0.0 || o == k || o == usize::MAX)
            })
        })
    }

    /// Factorise J: one LU per block, A_k⁻¹ B_k, and the LU of the border's Schur complement.
    fn factorise(&self, j: &nalgebra::DMatrix<f64>) -> Option<BlockFactors> {
        use nalgebra::DMatrix;
        let sub = |rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |a, b| j[(rows[a], cols[b])])
        };
        let mut s = sub(&self.border, &self.border);
        let mut parts = Vec::with_capacity(self.blocks.len());
        for b in &self.blocks {
            let lu = sub(b, b).lu();
            let x = lu.solve(&sub(b, &self.border))?;
            let c = sub(&self.border, b);
            s -= &c * &x;
            parts.push((lu, x, c));
        }
        Some(BlockFactors {
            blocks: self.blocks.clone(),
            border: self.border.clone(),
            parts,
            schur: s.lu(),
        })
    }

    #[cfg(test)]
    fn solve(
        &self,
        j: &nalgebra::DMatrix<f64>,
        r: &nalgebra::DVector<f64>,
    ) -> Option<nalgebra::DVector<f64>> {
        self.factorise(j)?.solve(r)
    }
}

type BlockPart = (
    nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    nalgebra::DMatrix<f64>,
    nalgebra::DMatrix<f64>,
);

/// The factors of a [`BlockArrow`] Jacobian: per block its LU, X_k = A_k⁻¹ B_k and C_k; the
/// border's Schur complement's LU.
struct BlockFactors {
    blocks: Vec<Vec<usize>>,
    border: Vec<usize>,
    parts: Vec<BlockPart>,
    schur: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl BlockFactors {
    fn solve(&self, r: &nalgebra::DVector<f64>) -> Option<nalgebra::DVector<f64>> {
        use nalgebra::DVector;
        let nb = self.border.len();
        let mut rb = DVector::from_fn(nb, |a, _| r[self.border[a]]);
        let mut ys = Vec::with_capacity(self.blocks.len());
        for (b, (lu, _, c)) in self.blocks.iter().zip(&self.parts) {
            let y = lu.solve(&DVector::from_fn(b.len(), |a, _| r[b[a]]))?;
            rb -= c * &y;
            ys.push(y);
        }
        let xb = self.schur.solve(&rb)?;
        let mut out = DVector::zeros(r.len());
        for (a, &i) in self.border.iter().enumerate() {
            out[i] = xb[a];
        }
        for ((b, (_, x, _)), y) in self.blocks.iter().zip(&self.parts).zip(ys) {
            let xk = y - x * &xb;
            for (a, &i) in b.iter().enumerate() {
                out[i] = xk[a];
            }
        }
        out.iter().all(|v| v.is_finite()).then_some(out)
    }
}

/// Largest eigenvalue magnitude of a linear operator restricted to the coordinates `mask`, by
/// power iteration (deterministic start vector with every masked component present; 300
/// iterations at most, relative change 1e-4).
fn power_iteration(n: usize, mask: &[usize], mut apply: impl FnMut(&[f64], &mut [f64])) -> f64 {
    let mut u = vec![0.0; n];
    for &i in mask {
        u[i] = 1.0 + ((i * 7919) % 13) as f64 / 13.0;
    }
    let mut w = vec![0.0; n];
    let mut lambda = 0.0;
    for _ in 0..300 {
        let norm = mask.iter().map(|&i| u[i] * u[i]).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            break;
        }
        for &i in mask {
            u[i] /= norm;
        }
        apply(&u, &mut w);
        // Restricted to the mask: the other coordinates are held (clamped).
        let l = mask.iter().map(|&i| w[i] * w[i]).sum::<f64>().sqrt();
        u.fill(0.0);
        for &i in mask {
            u[i] = w[i];
        }
        if (l - lambda).abs() <= 1e-4 * l.abs() {
            return l;
        }
        lambda = l;
    }
    lambda
}

/// Highest natural angular frequency of the system linearised at `x` (rad/s), by power iteration
/// on M⁻¹K with finite-difference stiffness-vector products, over the coordinates `mask` (the
/// others held). Damping is not part of it: see [`step_limits`].
pub fn highest_frequency_of<S: Dynamics>(sys: &mut S, x: &[f64], mask: &[usize]) -> f64 {
    let n = sys.dofs();
    let zero = vec![0.0; n];
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    sys.forces(0.0, x, &zero, &mut f0);
    let m: Vec<f64> = sys.mass().to_vec();
    let mut xp = x.to_vec();
    let h = 1e-9;
    let lambda = power_iteration(n, mask, |u, w| {
        for i in 0..n {
            xp[i] = x[i] + h * u[i];
        }
        sys.forces(0.0, &xp, &zero, &mut f1);
        // w = M⁻¹ K u = −M⁻¹ (F(x + h u) − F(x))/h
        for i in 0..n {
            w[i] = -(f1[i] - f0[i]) / h / m[i];
        }
    });
    lambda.max(0.0).sqrt()
}

/// Highest natural angular frequency of the whole system linearised at `x` (rad/s).
pub fn highest_frequency<S: Dynamics>(sys: &mut S, x: &[f64]) -> f64 {
    let all: Vec<usize> = (0..sys.dofs()).collect();
    highest_frequency_of(sys, x, &all)
}

/// Largest damping rate κ = eigenvalue of M⁻¹C (1/s) of the explicitly integrated damping at
/// `x` over the coordinates `mask`: finite-difference velocity products −∂F/∂v·u minus the part
/// of the declared [`ImplicitDamper`]s, which the step treats implicitly.
pub fn highest_damping_rate_of<S: Dynamics>(sys: &mut S, x: &[f64], mask: &[usize]) -> f64 {
    let n = sys.dofs();
    let zero = vec![0.0; n];
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    sys.forces(0.0, x, &zero, &mut f0);
    let implicit: Vec<ImplicitDamper> = sys.implicit_dampers().to_vec();
    let m: Vec<f64> = sys.mass().to_vec();
    let mut vp = vec![0.0; n];
    // 1 µm/s: far inside the linear creep range (creepage ~1e-8), far above rounding.
    let h = 1e-6;
    let lambda = power_iteration(n, mask, |u, w| {
        for i in 0..n {
            vp[i] = h * u[i];
        }
        sys.forces(0.0, x, &vp, &mut f1);
        for i in 0..n {
            w[i] = -(f1[i] - f0[i]) / h;
        }
        for d in &implicit {
            let s = d.c * d.dot(u);
            for &(i, g) in &d.head {
                w[i] -= s * g;
            }
            for (k, g) in d.block.iter().enumerate() {
                w[d.block_start + k] -= s * g;
            }
        }
        for i in 0..n {
            w[i] /= m[i];
        }
    });
    lambda.max(0.0)
}

/// Default fraction of the stability limit used as the time step. Zhai's method with
/// ψ = φ = ½ is second-order accurate and gains energy slowly in undamped oscillation (its
/// velocity update is the two-step Adams–Bashforth rule); at 0.25 the undamped wheelset-on-track
/// test drifts by 0.08 % of its vibration energy in one simulated second (0.7 gives 0.6 %),
/// inside the 0.1 % the energy check requires. Override per case with `time_step_s`.
pub const DEFAULT_STEP_SAFETY: f64 = 0.25;

/// One subsystem's explicit stability limit.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsystemLimit {
    pub name: String,
    /// Highest natural angular frequency with the other subsystems held, rad/s.
    pub omega_max: f64,
    /// Highest explicit damping rate (eigenvalue of M⁻¹C), 1/s.
    pub damping_rate_max: f64,
    /// safety × min(2/ω_max, 1/κ_max), s.
    pub limit_s: f64,
}

/// What limits the time step: every subsystem's explicit limit, the whole system's, and the
/// step that the implicitly treated dampers would need if they were explicit.
#[derive(Debug, Clone, PartialEq)]
pub struct StepLimits {
    pub safety: f64,
    /// Per [`Dynamics::dof_groups`] group, then the whole system ("whole_system").
    pub subsystems: Vec<SubsystemLimit>,
    /// Per implicit damper: 1/(c gᵀM⁻¹g), the Adams–Bashforth limit it would impose (s); not a
    /// limit of this integrator.
    pub implicit_explicit_equivalent: Vec<(String, f64)>,
    /// The smallest of the subsystem limits, s.
    pub dt: f64,
    pub limited_by: String,
}

/// Explicit stability limit for the highest frequency ω and damping rate κ: the undamped limit
/// ωΔt < 2 and the Adams–Bashforth damper limit κΔt < 1, each scaled by `safety`. The safety
/// margin covers their combination: at ωΔt ≤ 0.5 and κΔt ≤ 0.25 the step's spectral radius is
/// ≤ 1 (test `combined_limits_are_stable`); the exact damped limit at ωΔt = 0.5 is κΔt = 0.94.
pub fn explicit_limit(omega: f64, kappa: f64, safety: f64) -> f64 {
    let a = if omega > 0.0 {
        2.0 / omega
    } else {
        f64::INFINITY
    };
    let b = if kappa > 0.0 {
        1.0 / kappa
    } else {
        f64::INFINITY
    };
    safety * a.min(b)
}

/// The time step and the limit each subsystem imposes, at the state `x` (normally the static
/// equilibrium at the running speed, so that the creep tangents are those of the running state).
pub fn step_limits<S: Dynamics>(sys: &mut S, x: &[f64], safety: f64) -> StepLimits {
    let n = sys.dofs();
    let mut groups = sys.dof_groups();
    if groups.len() > 1 || groups.first().map(|g| g.1.len()) != Some(n) {
        groups.push(("whole_system".to_string(), (0..n).collect()));
    } else {
        groups[0].0 = "whole_system".to_string();
    }
    let mut subsystems = Vec::with_capacity(groups.len());
    for (name, mask) in &groups {
        let omega = highest_frequency_of(sys, x, mask);
        let kappa = highest_damping_rate_of(sys, x, mask);
        subsystems.push(SubsystemLimit {
            name: name.clone(),
            omega_max: omega,
            damping_rate_max: kappa,
            limit_s: explicit_limit(omega, kappa, safety),
        });
    }
    // The implicit dampers at the running state.
    let zero = vec![0.0; n];
    let mut f = vec![0.0; n];
    sys.forces(0.0, x, &zero, &mut f);
    let inv_m: Vec<f64> = sys.mass().iter().map(|m| 1.0 / m).collect();
    let implicit_explicit_equivalent = sys
        .implicit_dampers()
        .iter()
        .map(|d| {
            let k = d.c * d.inverse_mass(&inv_m);
            (
                d.name.clone(),
                if k > 0.0 { 1.0 / k } else { f64::INFINITY },
            )
        })
        .collect();
    let best = subsystems
        .iter()
        .min_by(|a, b| a.limit_s.total_cmp(&b.limit_s))
        .expect("at least one group");
    StepLimits {
        safety,
        dt: best.limit_s,
        limited_by: best.name.clone(),
        implicit_explicit_equivalent,
        subsystems,
    }
}

/// Time step from the stiffest element and the fastest explicit damping: the smallest
/// subsystem limit of [`step_limits`].
pub fn choose_time_step<S: Dynamics>(sys: &mut S, x: &[f64], safety: f64) -> f64 {
    step_limits(sys, x, safety).dt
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
    /// The inner system's parts, as long as no held coordinate is in one (the restraint's
    /// stiffness would then be part of L).
    fn static_linear_parts(&mut self) -> Vec<LinearPart> {
        let parts = self.inner.static_linear_parts();
        if parts
            .iter()
            .any(|p| p.dofs.iter().any(|i| self.held.contains(i)))
        {
            Vec::new()
        } else {
            parts
        }
    }
    fn fault(&self) -> Option<(String, String)> {
        self.inner.fault()
    }
    fn location(&self, t: f64) -> String {
        self.inner.location(t)
    }
    fn implicit_dampers(&self) -> &[ImplicitDamper] {
        self.inner.implicit_dampers()
    }
    fn dof_groups(&self) -> Vec<(String, Vec<usize>)> {
        self.inner.dof_groups()
    }
    fn health_channel_names(&self) -> Vec<String> {
        self.inner.health_channel_names()
    }
    fn health_channel_values(&self, out: &mut [f64]) {
        self.inner.health_channel_values(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paired damper update equals two single updates to the bit (block lengths with and
    /// without a remainder, a head entry, zero and non-zero damping).
    #[test]
    fn paired_damper_update_equals_two_single_updates() {
        for (len, c) in [(219usize, 3.0e5), (8, 1.0e4), (5, 0.0)] {
            let n = len + 6;
            let d = ImplicitDamper {
                name: "test".into(),
                c,
                head: vec![(1, 1.0)],
                block_start: 4,
                block: (0..len)
                    .map(|k| ((k * 7 % 13) as f64 - 6.0) * 0.1)
                    .collect(),
                block_inverse_mass: None,
            };
            let inv_m: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
            let a0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b0: Vec<f64> = (0..n).map(|i| (i as f64 * 1.1).cos()).collect();
            let gmg = d.inverse_mass(&inv_m);
            // The four-accumulator sum against a plain one. Both sum n positive terms (each
            // product two roundings of ε/2), so each is within (n + 1)ε/2 of the exact sum in
            // any order (Higham, Accuracy and Stability of Numerical Algorithms, §4.2): they
            // agree to (n + 1)ε; the bound allows twice that.
            let plain: f64 = d.head.iter().map(|&(i, g)| g * g * inv_m[i]).sum::<f64>()
                + d.block
                    .iter()
                    .enumerate()
                    .map(|(k, g)| g * g * inv_m[4 + k])
                    .sum::<f64>();
            let terms = (d.head.len() + d.block.len()) as f64;
            let bound = 2.0 * (terms + 1.0) * f64::EPSILON;
            assert!((gmg - plain).abs() <= bound * plain, "{gmg} vs {plain}");
            // A declared block inverse mass replaces the block's sum.
            let declared = ImplicitDamper {
                block_inverse_mass: Some(d.block_sum(&inv_m)),
                ..d.clone()
            };
            assert_eq!(declared.inverse_mass(&inv_m), gmg);
            let (mut a1, mut b1) = (a0.clone(), b0.clone());
            d.apply_inverse(4e-5, &inv_m, gmg, &mut a1);
            d.apply_inverse(4e-5, &inv_m, gmg, &mut b1);
            let (mut a2, mut b2) = (a0.clone(), b0.clone());
            d.apply_inverse_pair(4e-5, &inv_m, gmg, &mut a2, &mut b2);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a1), bits(&a2), "len {len}");
            assert_eq!(bits(&b1), bits(&b2), "len {len}");
            if c > 0.0 {
                assert_ne!(bits(&a1), bits(&a0), "the update must change something");
            }
        }
    }

    #[test]
    fn block_arrow_elimination_solves_like_the_dense_lu_and_refuses_a_coupled_matrix() {
        use nalgebra::{DMatrix, DVector};
        // Three blocks of 7, 5, 6 coordinates, interleaved with a border of 4, diagonally
        // dominant with deterministic pseudo-random entries.
        let n = 22;
        let blocks: Vec<Vec<usize>> = vec![
            (0..7).map(|i| 3 * i % n).collect(),
            vec![1, 4, 10, 13, 16],
            vec![2, 5, 8, 11, 20, 17],
        ];
        let a = BlockArrow::new(n, blocks.clone());
        assert_eq!(a.border.len(), 4);
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut j = DMatrix::<f64>::zeros(n, n);
        for r in 0..n {
            for c in 0..n {
                let (or, oc) = (a.owner[r], a.owner[c]);
                if or == oc || or == usize::MAX || oc == usize::MAX {
                    j[(r, c)] = rnd();
                }
            }
            j[(r, r)] += 10.0;
        }
        let rhs = DVector::from_fn(n, |_, _| rnd());
        assert!(a.holds_for(&j));
        let dense = j.clone().lu().solve(&rhs).unwrap();
        let blocked = a.solve(&j, &rhs).unwrap();
        // Both are backward stable on a well-conditioned matrix: agreement to rounding.
        assert!(
            (&dense - &blocked).amax() < 1e-12 * dense.amax(),
            "{dense} vs {blocked}"
        );
        // One entry between blocks 0 and 1: the partition no longer holds.
        j[(blocks[0][2], blocks[1][3])] = 1e-3;
        assert!(!a.holds_for(&j));
    }

    /// One mass on a spring (ω) and a damper c to ground, optionally declared implicit.
    struct Oscillator {
        m: [f64; 1],
        k: f64,
        c: f64,
        dampers: Vec<ImplicitDamper>,
    }

    impl Oscillator {
        fn new(omega: f64, kappa: f64, implicit: bool) -> Self {
            let m = 2.8;
            let c = kappa * m;
            Oscillator {
                m: [m],
                k: m * omega * omega,
                c,
                dampers: if implicit {
                    vec![ImplicitDamper {
                        name: "d".into(),
                        c,
                        head: vec![(0, 1.0)],
                        block_start: 0,
                        block: Vec::new(),
                        block_inverse_mass: None,
                    }]
                } else {
                    Vec::new()
                },
            }
        }
    }

    impl Dynamics for Oscillator {
        fn dofs(&self) -> usize {
            1
        }
        fn mass(&self) -> &[f64] {
            &self.m
        }
        fn forces(&mut self, _t: f64, x: &[f64], v: &[f64], f: &mut [f64]) {
            f[0] = -self.k * x[0] - self.c * v[0];
        }
        fn dof_name(&self, _i: usize) -> String {
            "x".into()
        }
        fn implicit_dampers(&self) -> &[ImplicitDamper] {
            &self.dampers
        }
    }

    /// Largest |v|·dt over the last 100 of `steps` steps, from x = 1, v = 1/dt (a growing mode
    /// shows in the velocity; with ω = 0 the position only drifts to its rest).
    fn late_amplitude(omega: f64, kappa: f64, implicit: bool, dt: f64, steps: usize) -> f64 {
        let mut s = Oscillator::new(omega, kappa, implicit);
        let mut z = Zhai::new(&mut s, dt, vec![1.0], vec![1.0 / dt]);
        z.runaway = vec![1e30];
        let mut late: f64 = 0.0;
        for i in 0..steps {
            if z.step(&mut s).is_err() {
                return f64::INFINITY;
            }
            if i + 100 >= steps {
                late = late.max((z.v[0] * dt).abs());
            }
        }
        late
    }

    #[test]
    fn explicit_damper_alternates_beyond_kappa_dt_one_and_the_implicit_one_never_does() {
        let dt = 4e-5;
        // κΔt = 1.5 (the creep damper at 250 km/h), no spring: the explicit velocity update
        // z² − (1 − 1.5q) z − 0.5q = 0 has the root z = −1.69 at q = 1.5, an alternation that
        // grows 1.69× per step (10⁹¹ after 400 steps); the implicit one decays.
        assert!(late_amplitude(0.0, 1.5 / dt, false, dt, 400) > 1e6);
        for q in [0.5, 1.5, 5.0, 50.0, 1e4] {
            for wh in [0.0, 0.5, 1.0, 1.5] {
                let a = late_amplitude(wh / dt, q / dt, true, dt, 4000);
                assert!(a <= 1.0 + 1e-9, "κΔt {q}, ωΔt {wh}: amplitude {a}");
            }
        }
    }

    #[test]
    fn implicit_damper_keeps_slow_damped_motion_accurate() {
        // ω = 2π·5 Hz, ζ = 0.3 on a step where κΔt ≪ 1: the implicit and explicit updates agree
        // with the exact free decay to 1e-3 of the amplitude (both second-order accurate in
        // the slow motion; the implicit factor differs from 1 by κΔt = 8e-4).
        let dt = 4e-5;
        let omega = 2.0 * std::f64::consts::PI * 5.0;
        let zeta = 0.3;
        let kappa = 2.0 * zeta * omega;
        let steps = 5000; // 0.2 s
        let exact = {
            let wd = omega * (1.0 - zeta * zeta).sqrt();
            let t = steps as f64 * dt;
            (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
        };
        for implicit in [false, true] {
            let mut s = Oscillator::new(omega, kappa, implicit);
            let mut z = Zhai::new(&mut s, dt, vec![1.0], vec![0.0]);
            for _ in 0..steps {
                z.step(&mut s).unwrap();
            }
            assert!(
                (z.x[0] - exact).abs() < 1e-3,
                "implicit {implicit}: {} vs {exact}",
                z.x[0]
            );
        }
    }

    /// Spectral radius of one explicit Zhai step (ψ = φ = ½) of a = −ω²x − κv, for ωΔt, κΔt.
    fn spectral_radius(wh: f64, q: f64) -> f64 {
        // State (x, vΔt, aΔt²) after one step, as columns of the step's matrix.
        let step = |x: f64, v: f64, ap: f64| {
            let a = -wh * wh * x - q * v;
            [x + v + a - 0.5 * ap, v + 1.5 * a - 0.5 * ap, a]
        };
        let cols = [
            step(1.0, 0.0, 0.0),
            step(0.0, 1.0, 0.0),
            step(0.0, 0.0, 1.0),
        ];
        let m = nalgebra::Matrix3::from_fn(|r, c| cols[c][r]);
        m.complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn combined_limits_are_stable() {
        // At the default safety (ωΔt ≤ 0.5, κΔt ≤ 0.25) every combination is stable; the
        // exact damped limit at ωΔt = 0.5 lies at κΔt = 0.94 (so the margin is 3.7×).
        for i in 0..=20 {
            for j in 0..=20 {
                let (wh, q) = (0.5 * i as f64 / 20.0, 0.25 * j as f64 / 20.0);
                let r = spectral_radius(wh, q);
                assert!(r <= 1.0 + 1e-9, "ωΔt {wh}, κΔt {q}: {r}");
            }
        }
        assert!(spectral_radius(0.5, 0.93) <= 1.0 + 1e-9);
        assert!(spectral_radius(0.5, 0.95) > 1.0);
        assert!(spectral_radius(0.0, 1.01) > 1.0);
        // explicit_limit is the smaller of the two, times the safety.
        assert_eq!(explicit_limit(100.0, 10.0, 0.25), 0.25 * 0.02);
        assert_eq!(explicit_limit(100.0, 1000.0, 0.25), 0.25 * 0.001);
    }
}
