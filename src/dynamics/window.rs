//! Long runs on a finite track: the track window moves forward with the vehicle in whole
//! fastener spacings.
//!
//! When the leading wheel comes within `front_margin` of the window's end, the window is moved
//! forward by n fastener spacings so that the trailing wheel is `back_margin` from its start.
//! The rail's deflection is re-expanded on the new window's modes,
//! q'_j = Σ_k T_jk q_k, T_jk = (2/L) ∫₀^(L−d) sin(kπ(ξ+d)/L) sin(jπξ/L) dξ, d = n·spacing,
//! which is exact for the part of the old window that the new one keeps; the dropped part
//! (behind the train) and the new part (ahead, undisturbed) hold no deflection when the margins
//! exceed ~10 decay lengths of the rail (1/β ≈ 0.7 m). Support masses shift by n indices (on
//! their sine coordinates, an exact S × S map); the new supports ahead start at rest.
//! Velocities and the integrator's stored accelerations are transformed the same way, so the
//! two-step method continues without a restart.

use super::modal_beam::ModalBeam;
use super::track::VerticalTrack;
use super::track_lateral::LateralTrack;
use std::f64::consts::PI;

/// When and how far to move a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowPolicy {
    pub front_margin: f64,
    pub back_margin: f64,
}

impl Default for WindowPolicy {
    /// 8 m each: e^(−8/0.73) ≈ 2·10⁻⁵ of the deflection under a wheel remains at the ends.
    fn default() -> Self {
        WindowPolicy {
            front_margin: 8.0,
            back_margin: 8.0,
        }
    }
}

/// Modal transfer of one beam for a shift of `supports` fastener spacings.
#[derive(Debug, Clone)]
pub struct ModalShift {
    /// Row-major N×N.
    t: Vec<f64>,
    modes: usize,
    scratch: Vec<f64>,
}

impl ModalShift {
    pub fn new(beam: &ModalBeam, distance: f64) -> Self {
        let n = beam.modes();
        let l = beam.length;
        let lp = l - distance;
        let mut t = vec![0.0; n * n];
        for j in 1..=n {
            for k in 1..=n {
                let c = k as f64 * PI * distance / l;
                let integral = |m: i64| -> f64 {
                    if m == 0 {
                        lp * c.cos()
                    } else {
                        let a = m as f64 * PI / l;
                        ((a * lp + c).sin() - c.sin()) / a
                    }
                };
                t[(j - 1) * n + (k - 1)] =
                    (integral(k as i64 - j as i64) - integral(k as i64 + j as i64)) / l;
            }
        }
        ModalShift {
            t,
            modes: n,
            scratch: vec![0.0; n],
        }
    }

    /// Re-expand the modal coordinates `q` (first N entries) on the moved window.
    pub fn apply(&mut self, q: &mut [f64]) {
        let n = self.modes;
        for j in 0..n {
            let row = &self.t[j * n..(j + 1) * n];
            self.scratch[j] = row.iter().zip(&q[..n]).map(|(a, b)| a * b).sum();
        }
        q[..n].copy_from_slice(&self.scratch);
    }
}

/// Window move of the vertical track: modal re-expansion plus the support chains.
#[derive(Debug, Clone)]
pub struct WindowShift {
    pub supports: usize,
    pub distance: f64,
    modal: ModalShift,
    /// The support masses' shift by `supports` indices in sine coordinates (row-major S×S):
    /// ζ'_j = Σ_k A_jk ζ_k, A_jk = (1/g_j) Σ_{s < S−d} sin(j θ_s) sin(k θ_{s+d}), which is
    /// z'_s = z_{s+d} exactly (the sine table is orthogonal), with the d new supports at rest.
    chain: Vec<f64>,
    scratch: Vec<f64>,
}

impl WindowShift {
    pub fn new(track: &VerticalTrack, supports: usize) -> Self {
        let distance = supports as f64 * track.spacing;
        let sn = track.support_x.len();
        // sin(j θ_s), row j − 1.
        let sines: Vec<f64> = (1..=sn)
            .flat_map(|j| (0..sn).map(move |s| (j, s)))
            .map(|(j, s)| track.support_sine(j, s))
            .collect();
        let kept = sn.saturating_sub(supports);
        let mut chain = vec![0.0; sn * sn];
        for j in 0..sn {
            let row_j = &sines[j * sn..j * sn + kept];
            for k in 0..sn {
                let row_k = &sines[k * sn + supports.min(sn)..(k + 1) * sn];
                let sum: f64 = row_j.iter().zip(row_k).map(|(a, b)| a * b).sum();
                chain[j * sn + k] = sum / track.sine_gram(j + 1);
            }
        }
        WindowShift {
            supports,
            distance,
            modal: ModalShift::new(&track.beam, distance),
            chain,
            scratch: vec![0.0; 2 * sn],
        }
    }

    /// Apply to one rail's slice of a state vector (positions, velocities or accelerations).
    pub fn apply(&mut self, track: &VerticalTrack, rail: &mut [f64]) {
        let n = track.modes();
        self.modal.apply(&mut rail[..n]);
        let sn = track.support_x.len();
        let (old, new) = self.scratch.split_at_mut(sn);
        for e in 0..track.chain_masses.len() {
            for (j, o) in old.iter_mut().enumerate() {
                *o = rail[track.chain_dof(j + 1, e)];
            }
            for (row, o) in self.chain.chunks_exact(sn).zip(new.iter_mut()) {
                *o = row.iter().zip(&*old).map(|(a, b)| a * b).sum();
            }
            for (j, o) in new.iter().enumerate() {
                rail[track.chain_dof(j + 1, e)] = *o;
            }
        }
    }
}

/// Window move of the lateral track (bending and torsion modes; no support masses).
#[derive(Debug, Clone)]
pub struct LateralShift {
    bending: ModalShift,
    torsion: ModalShift,
}

impl LateralShift {
    pub fn new(track: &LateralTrack, supports: usize) -> Self {
        let distance = supports as f64 * track.spacing;
        LateralShift {
            bending: ModalShift::new(&track.bending, distance),
            torsion: ModalShift::new(&track.torsion, distance),
        }
    }

    pub fn apply(&mut self, track: &LateralTrack, rail: &mut [f64]) {
        let ny = track.bending.modes();
        let (y, t) = rail.split_at_mut(ny);
        self.bending.apply(y);
        self.torsion.apply(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{self, track::TrackSpec};
    use crate::dynamics::track::TrackOptions;

    #[test]
    fn shift_reproduces_a_shape_inside_the_kept_part() {
        let s = config::load::<TrackSpec>("track", "crts2-slab")
            .unwrap()
            .value;
        let t = VerticalTrack::new(
            &s,
            &TrackOptions {
                supports: 40,
                f_max_hz: 2000.0,
            },
        );
        let n = t.modes();
        // A static deflection bowl at 15 m, moved back by 10 spacings (6.5 m).
        let (_, k, _) = t.matrices();
        let mut phi = vec![0.0; n];
        t.beam.shapes(15.0, &mut phi);
        let mut f = nalgebra::DVector::zeros(t.dofs());
        for i in 0..n {
            f[i] = -1e5 * phi[i];
        }
        let u = k.lu().solve(&f).unwrap();
        let mut state: Vec<f64> = u.iter().copied().collect();
        let before = |x: f64, st: &[f64]| -> f64 {
            let mut p = vec![0.0; n];
            t.beam.shapes(x, &mut p);
            p.iter().zip(st).map(|(a, b)| a * b).sum()
        };
        let w_ref: Vec<f64> = (0..50)
            .map(|i| before(10.0 + 0.2 * i as f64, &state))
            .collect();
        // A slab displacement at every support (the bowl's own slab is ~1e-3 of the rail).
        for j in 1..=40 {
            state[t.chain_dof(j, 0)] += 1e-6 * (j as f64).sin();
        }
        let chain_before = t.support_displacements(&state);
        let mut sh = WindowShift::new(&t, 10);
        sh.apply(&t, &mut state);
        for (i, w) in w_ref.iter().enumerate() {
            let x_new = 10.0 + 0.2 * i as f64 - 6.5;
            let w_new = before(x_new, &state);
            // 1e-3 of the peak: modal truncation of the re-expanded bowl at 2 kHz.
            assert!(
                (w_new - w).abs() < 1e-3 * w_ref.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                "{x_new}: {w_new} vs {w}"
            );
        }
        // The support masses move by exactly 10 supports (1e-12: rounding of the S × S sums);
        // the 10 new ones ahead are at rest.
        let chain_after = t.support_displacements(&state);
        let scale = chain_before.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for s in 0..40 {
            let expect = if s < 30 { chain_before[s + 10] } else { 0.0 };
            assert!(
                (chain_after[s] - expect).abs() < 1e-12 * scale,
                "support {s}: {} vs {expect}",
                chain_after[s]
            );
        }
    }
}
