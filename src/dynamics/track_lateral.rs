//! Flexible track, lateral: each rail's lateral bending (Euler–Bernoulli, I_lat) and torsion
//! (Saint-Venant, GJ) as modal beams on the same window as the vertical model, held at every
//! support by the lateral fastener (acting at the rail foot, below the shear centre) and by the
//! pad's resistance to rail roll (the vertical pad stiffness spread over the foot width:
//! k_θ = k_v w²/12, c_θ = c_v w²/12).
//!
//! Kinematics (small rotations, θ positive about the travel direction x): a point at height h
//! above the shear centre moves laterally by y − h θ. The foot (h = −h_f) moves y + h_f θ; the
//! head's contact point (h = h_h) moves y − h_h θ, where the wheel's lateral force acts.
//!
//! **Simplifications, stated:** the slab or sleeper does not move laterally (lateral fasteners act
//! on rigid ground); no coupling of lateral bending and torsion inside the beam other than through
//! the forces' lever arms; no warping torsion (its stiffness matters above ~2 kHz for this rail).

use super::modal_beam::{dot2, BeamKind, ModalBeam, SupportGrid};
use super::track::{rail_forces, Kelvin, RailForces, TrackOptions};
use crate::config::track::TrackSpec;

#[derive(Debug, Clone)]
pub struct LateralTrack {
    pub bending: ModalBeam,
    pub torsion: ModalBeam,
    pub spacing: f64,
    pub support_x: Vec<f64>,
    /// Lateral fastener per support.
    pub fastener: Kelvin,
    /// Pad resistance to rail roll per support (N·m/rad, N·m·s/rad).
    pub roll_pad: Kelvin,
    /// Foot below the shear centre, m.
    pub h_foot: f64,
    /// Head contact point above the shear centre, m.
    pub h_head: f64,
    /// Modal ↔ support transforms (supports at (i + ½)·spacing, see [`SupportGrid`]).
    grid: SupportGrid,
}

impl LateralTrack {
    pub fn new(spec: &TrackSpec, opt: &TrackOptions) -> Self {
        let r = &spec.rail;
        let spacing = spec.fastener.spacing_m;
        let length = spacing * opt.supports as f64;
        let bending = ModalBeam::new(
            BeamKind::Bending,
            length,
            r.mass_per_m_kg,
            r.youngs_modulus_pa * r.second_moment_lateral_m4,
            opt.f_max_hz,
            opt.supports,
        );
        let shear_modulus = r.youngs_modulus_pa / (2.0 * (1.0 + r.poisson_ratio));
        let torsion = ModalBeam::new(
            BeamKind::Torsion,
            length,
            r.polar_inertia_kg_m2_per_m,
            shear_modulus * r.torsion_constant_m4,
            opt.f_max_hz,
            opt.supports,
        );
        let w2 = r.foot_width_m * r.foot_width_m / 12.0;
        let support_x: Vec<f64> = (0..opt.supports)
            .map(|i| (i as f64 + 0.5) * spacing)
            .collect();
        let grid = SupportGrid::new(opt.supports);
        LateralTrack {
            bending,
            torsion,
            spacing,
            support_x,
            fastener: Kelvin::from(&spec.fastener.lateral),
            roll_pad: Kelvin {
                k: spec.fastener.vertical.stiffness_n_per_m * w2,
                c: spec.fastener.vertical.damping_n_s_per_m * w2,
            },
            h_foot: r.foot_below_shear_centre_m,
            h_head: r.head_above_shear_centre_m,
            grid,
        }
    }

    /// Degrees of freedom of one rail: lateral modes, then torsion modes.
    pub fn dofs(&self) -> usize {
        self.bending.modes() + self.torsion.modes()
    }

    pub fn masses(&self) -> Vec<f64> {
        let mut m = vec![self.bending.modal_mass; self.bending.modes()];
        m.extend(std::iter::repeat_n(
            self.torsion.modal_mass,
            self.torsion.modes(),
        ));
        m
    }

    /// Internal and support forces of one rail (overwrites `f`), on the folded coefficients of
    /// [`SupportGrid`], where the support laws are diagonal: O(supports + modes) instead of
    /// O(supports × modes), no allocation.
    pub fn forces(&self, x: &[f64], v: &[f64], f: &mut [f64]) {
        rail_forces(self, x, v, f)
    }
}

impl RailForces for LateralTrack {
    fn scratch_len(&self) -> usize {
        6 * self.grid.supports()
    }

    #[inline(always)]
    fn forces_with(&self, x: &[f64], v: &[f64], f: &mut [f64], buf: &mut [f64]) {
        let (ny, nt) = (self.bending.modes(), self.torsion.modes());
        let (xy, xt) = x[..ny + nt].split_at(ny);
        let (vy, vt) = v[..ny + nt].split_at(ny);
        let (fy, ft) = f[..ny + nt].split_at_mut(ny);
        for ((f, k), x) in fy.iter_mut().zip(&self.bending.modal_stiffness).zip(xy) {
            *f = -k * x;
        }
        for ((f, k), x) in ft.iter_mut().zip(&self.torsion.modal_stiffness).zip(xt) {
            *f = -k * x;
        }
        let g = &self.grid;
        let sn = g.supports();
        let (y, buf) = buf.split_at_mut(sn);
        let (yd, buf) = buf.split_at_mut(sn);
        let (th, buf) = buf.split_at_mut(sn);
        let (thd, buf) = buf.split_at_mut(sn);
        let (qy, buf) = buf.split_at_mut(sn);
        let qt = &mut buf[..sn];
        // Folded bending and torsion coordinates (natural order j = 1..S).
        g.fold_natural(xy, y);
        g.fold_natural(vy, yd);
        g.fold_natural(xt, th);
        g.fold_natural(vt, thd);
        // The support laws are the same at every support and act on fixed ground, so on the
        // orthogonal sine table they act on each folded coefficient alone
        // ([`SupportGrid::gram`]): the fastener force and the moment about the shear centre of
        // the support motion sin(j θ_s) (q̃_j, q̃_j'), times Σ_s sin²(j θ_s).
        let (hf, kf, cf) = (self.h_foot, self.fastener.k, self.fastener.c);
        let (kr, cr) = (self.roll_pad.k, self.roll_pad.c);
        let law = |y: f64, yd: f64, th: f64, thd: f64, gram: f64| {
            let fl = kf * (y + hf * th) + cf * (yd + hf * thd);
            let m = hf * fl + kr * th + cr * thd;
            (gram * fl, gram * m)
        };
        let half = g.gram(1);
        // Iterators, not indices: no bounds checks, so the loop vectorises.
        for (((oy, ot), (&y, &yd)), (&th, &thd)) in qy[..sn - 1]
            .iter_mut()
            .zip(qt[..sn - 1].iter_mut())
            .zip(y.iter().zip(yd.iter()))
            .zip(th.iter().zip(thd.iter()))
        {
            (*oy, *ot) = law(y, yd, th, thd, half);
        }
        let l = sn - 1;
        (qy[l], qt[l]) = law(y[l], yd[l], th[l], thd[l], g.gram(sn));
        g.unfold_natural_sub(qy, fy);
        g.unfold_natural_sub(qt, ft);
    }
}

impl LateralTrack {
    /// [`LateralTrack::forces`] the direct way, summing over every support and mode with the
    /// mode shapes at the supports (the reference for the folded transforms).
    pub fn forces_direct(&self, x: &[f64], v: &[f64], f: &mut [f64]) {
        let (ny, nt) = (self.bending.modes(), self.torsion.modes());
        let (xy, xt) = x.split_at(ny);
        let (vy, vt) = v.split_at(ny);
        let (fy, ft) = f.split_at_mut(ny);
        for k in 0..ny {
            fy[k] = -self.bending.modal_stiffness[k] * xy[k];
        }
        for k in 0..nt {
            ft[k] = -self.torsion.modal_stiffness[k] * xt[k];
        }
        let mut py = vec![0.0; ny];
        let mut pt = vec![0.0; nt];
        for &xs in &self.support_x {
            self.bending.shapes(xs, &mut py);
            self.torsion.shapes(xs, &mut pt);
            let (y, yd) = dot2(&py, xy, vy);
            let (th, thd) = dot2(&pt, xt, vt);
            let foot = y + self.h_foot * th;
            let foot_d = yd + self.h_foot * thd;
            let fl = self.fastener.k * foot + self.fastener.c * foot_d;
            let m = self.h_foot * fl + self.roll_pad.k * th + self.roll_pad.c * thd;
            for k in 0..ny {
                fy[k] -= fl * py[k];
            }
            for k in 0..nt {
                ft[k] -= m * pt[k];
            }
        }
    }

    /// Static response (lateral displacement of the head point, rail roll) at `x_obs` to a
    /// lateral force `fy` at the head and a torque `mx` about the shear centre, both at `x_load`.
    /// Dense solve; for tests and characteristics.
    pub fn static_response(&self, x_load: f64, fy: f64, mx: f64, x_obs: f64) -> (f64, f64) {
        let n = self.dofs();
        let (ny, nt) = (self.bending.modes(), self.torsion.modes());
        // Stiffness matrix column by column from the force routine (it is linear).
        let mut k = nalgebra::DMatrix::<f64>::zeros(n, n);
        let zero = vec![0.0; n];
        let mut e = vec![0.0; n];
        let mut f = vec![0.0; n];
        for j in 0..n {
            e[j] = 1.0;
            self.forces(&e, &zero, &mut f);
            for i in 0..n {
                k[(i, j)] = -f[i];
            }
            e[j] = 0.0;
        }
        let mut py = vec![0.0; ny];
        let mut pt = vec![0.0; nt];
        self.bending.shapes(x_load, &mut py);
        self.torsion.shapes(x_load, &mut pt);
        // Lateral force at the head: generalised force on bending fy φ, on torsion −h_h fy φ.
        let mut rhs = nalgebra::DVector::zeros(n);
        for i in 0..ny {
            rhs[i] = fy * py[i];
        }
        for i in 0..nt {
            rhs[ny + i] = (mx - self.h_head * fy) * pt[i];
        }
        let u = k
            .lu()
            .solve(&rhs)
            .unwrap_or_else(|| nalgebra::DVector::zeros(n));
        self.bending.shapes(x_obs, &mut py);
        self.torsion.shapes(x_obs, &mut pt);
        let y: f64 = (0..ny).map(|i| py[i] * u[i]).sum();
        let th: f64 = (0..nt).map(|i| pt[i] * u[ny + i]).sum();
        (y - self.h_head * th, th)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{self, track::TrackSpec};

    #[test]
    fn folded_support_forces_equal_the_direct_sums() {
        for (name, supports) in [("crts2-slab", 41usize), ("ballasted-zhai2004", 44)] {
            let spec = config::load::<TrackSpec>("track", name).unwrap().value;
            let t = LateralTrack::new(
                &spec,
                &TrackOptions {
                    supports,
                    f_max_hz: 2000.0,
                },
            );
            crate::dynamics::track::assert_folded_equals_direct(
                name,
                t.dofs(),
                |x, v, f| t.forces(x, v, f),
                |x, v, f| t.forces_direct(x, v, f),
            );
        }
    }
}
