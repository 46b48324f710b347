//! The bearing between a wheelset journal and its axle box, in vehicle coordinates.
//!
//! Frames. Vehicle: x forward, y left, z up. Bearing (see [`crate::bearing`]): roller angles φ
//! from the top, clockwise seen from the axle end; "horizontal" points to φ = +90°; positive
//! axial displacement closes row 1. Seen from its own axle end, a left bearing's φ = +90° points
//! backwards (−x) and a right bearing's forwards (+x). Row 1 is the **outboard** row of a
//! back-to-back (TDO) unit, whose outboard row carries journal loads directed inboard, so the
//! axial coordinate is the inboard journal displacement: −y on the left, +y on the right.
//! The inner ring turns with the wheel (about +y when running forward): seen from the axle end
//! the rollers move counter-clockwise on the left and clockwise on the right, so the cage angle is
//! −ω_c t on the left and +ω_c t on the right.

use crate::bearing::{BearingEvaluation, BearingModel, Operating, RingDisplacement, RingTilt};

/// Horizontal bearing axis in vehicle x, per side (0 left, 1 right).
pub const HORIZONTAL_SIGN: [f64; 2] = [-1.0, 1.0];
/// Axial bearing coordinate in vehicle y, per side (inboard positive).
pub const AXIAL_SIGN: [f64; 2] = [-1.0, 1.0];
/// Direction of cage rotation in the bearing's angle convention, per side.
pub const CAGE_SIGN: [f64; 2] = [-1.0, 1.0];

/// Journal-minus-box displacement in vehicle coordinates → bearing ring displacement.
#[inline]
pub fn to_bearing(side: usize, d: [f64; 3]) -> RingDisplacement {
    RingDisplacement {
        horizontal: HORIZONTAL_SIGN[side] * d[0],
        vertical: d[2],
        axial: AXIAL_SIGN[side] * d[1],
    }
}

/// Force on the inner ring in bearing coordinates → the same force in vehicle coordinates.
#[inline]
pub fn to_vehicle(side: usize, f: [f64; 3]) -> [f64; 3] {
    [HORIZONTAL_SIGN[side] * f[0], AXIAL_SIGN[side] * f[2], f[1]]
}

/// Evaluate one axle-box bearing: `d` is the journal displacement minus the box displacement
/// (vehicle frame, m), `cage_angle` the unsigned cage angle ω_c t (rad). Returns the force on the
/// journal (vehicle frame, N); the box receives the opposite. Roller loads stay in `out`.
/// Static (no contact damping): see [`journal_force_damped`] for the running bearing.
#[inline]
pub fn journal_force(
    model: &BearingModel,
    side: usize,
    d: [f64; 3],
    cage_angle: f64,
    op: &Operating,
    out: &mut BearingEvaluation,
) -> [f64; 3] {
    journal_force_damped(model, side, d, None, cage_angle, op, out)
}

/// [`journal_force`] with the journal-minus-box velocity `d_dot` (vehicle frame, m/s), which
/// adds the rollers' contact damping ([`BearingModel::evaluate_damped`]).
#[inline]
pub fn journal_force_damped(
    model: &BearingModel,
    side: usize,
    d: [f64; 3],
    d_dot: Option<[f64; 3]>,
    cage_angle: f64,
    op: &Operating,
    out: &mut BearingEvaluation,
) -> [f64; 3] {
    // The row phase of row 2 is built into the model's base angles.
    let c = CAGE_SIGN[side] * cage_angle;
    let v = d_dot.map(|v| to_bearing(side, v));
    model.evaluate_damped(&to_bearing(side, d), v.as_ref(), [c, c], op, false, out);
    to_vehicle(side, out.force_on_inner)
}

/// Journal-minus-box slope [dx/dy, dz/dy] (vehicle frame, rad) → bearing ring tilt: the
/// bearing's axial coordinate is ±y and its horizontal axis ±x (see [`to_bearing`]).
#[inline]
pub fn tilt_to_bearing(side: usize, slope: [f64; 2]) -> RingTilt {
    RingTilt {
        horizontal: HORIZONTAL_SIGN[side] * AXIAL_SIGN[side] * slope[0],
        vertical: AXIAL_SIGN[side] * slope[1],
    }
}

/// The bearing's moment on the inner ring (conjugate to [`RingTilt`]) → the generalised force
/// conjugate to the journal slope [dx/dy, dz/dy] in vehicle coordinates, N·m (the map is its own
/// transpose: every factor is ±1).
#[inline]
pub fn moment_to_vehicle(side: usize, m: [f64; 2]) -> [f64; 2] {
    [
        HORIZONTAL_SIGN[side] * AXIAL_SIGN[side] * m[0],
        AXIAL_SIGN[side] * m[1],
    ]
}

/// Force and slope-conjugate moment of one axle-box bearing on its journal, vehicle frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JournalLoad {
    /// Force on the journal [x, y, z], N (the box receives the opposite).
    pub force: [f64; 3],
    /// Generalised force conjugate to the journal-minus-box slope [dx/dy, dz/dy], N·m.
    pub moment: [f64; 2],
}

/// [`journal_force_damped`] with the journal's slope relative to the box's bore: `slope` =
/// [dx/dy, dz/dy] of the journal minus the box's, and its rate (with `d_dot`).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn journal_load(
    model: &BearingModel,
    side: usize,
    d: [f64; 3],
    slope: [f64; 2],
    rate: Option<([f64; 3], [f64; 2])>,
    cage_angle: f64,
    op: &Operating,
    out: &mut BearingEvaluation,
) -> JournalLoad {
    let c = CAGE_SIGN[side] * cage_angle;
    let v = rate.map(|(v, s)| (to_bearing(side, v), tilt_to_bearing(side, s)));
    model.evaluate_tilted(
        &to_bearing(side, d),
        &tilt_to_bearing(side, slope),
        v.as_ref().map(|(a, b)| (a, b)),
        [c, c],
        op,
        false,
        out,
    );
    JournalLoad {
        force: to_vehicle(side, out.force_on_inner),
        moment: moment_to_vehicle(side, out.moment_on_inner),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::BearingGeometry;
    use crate::config::{self, BearingSpec};

    fn model() -> BearingModel {
        let s = config::load::<BearingSpec>("bearing", "tbu-130x240x160")
            .unwrap()
            .value;
        BearingModel::new(BearingGeometry::from_spec(&s))
    }

    #[test]
    fn frames_are_mutually_inverse_and_mirror_left_right() {
        for side in 0..2 {
            let d = [1e-6, -2e-6, 3e-6];
            let r = to_bearing(side, d);
            let back = to_vehicle(side, [r.horizontal, r.vertical, r.axial]);
            for k in 0..3 {
                assert!((back[k] - d[k]).abs() < 1e-18);
            }
        }
        // Inboard journal motion closes row 1 on both sides.
        assert!(to_bearing(0, [0.0, -1e-6, 0.0]).axial > 0.0);
        assert!(to_bearing(1, [0.0, 1e-6, 0.0]).axial > 0.0);
    }

    #[test]
    fn journal_pushed_up_into_the_box_is_pushed_back_down() {
        let m = model();
        let mut ev = BearingEvaluation::new(m.geometry.z);
        let op = Operating::default();
        for side in 0..2 {
            // Journal 25 µm up, 5 µm forward, 3 µm inboard relative to the box.
            let inboard = if side == 0 { -3e-6 } else { 3e-6 };
            let f = journal_force(&m, side, [5e-6, inboard, 25e-6], 0.3, &op, &mut ev);
            assert!(f[2] < -1e3, "vertical restoring force {f:?}");
            assert!(f[0] < 0.0, "longitudinal restoring force {f:?}");
            assert!(f[1] * inboard < 0.0, "axial restoring force {f:?}");
            // Row 1 (outboard) carries the inboard journal displacement.
            let q1 = ev.rollers[0].iter().map(|r| r.outer).fold(0.0, f64::max);
            let q2 = ev.rollers[1].iter().map(|r| r.outer).fold(0.0, f64::max);
            assert!(q1 > q2, "side {side}: row 1 {q1} vs row 2 {q2}");
        }
        // Mirror symmetry: with the same unsigned cage angle (both cages driven by the same
        // axle) and mirrored displacements, the left and right forces are mirror images in y.
        let fl = journal_force(&m, 0, [5e-6, -3e-6, 25e-6], 0.3, &op, &mut ev);
        let fr = journal_force(&m, 1, [5e-6, 3e-6, 25e-6], 0.3, &op, &mut ev);
        let tol = 1e-9 * fl[2].abs();
        assert!(
            (fl[0] - fr[0]).abs() < tol
                && (fl[1] + fr[1]).abs() < tol
                && (fl[2] - fr[2]).abs() < tol,
            "{fl:?} vs {fr:?}"
        );
    }
}
