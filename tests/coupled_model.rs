//! The coupled vehicle–track–bearing model: statics.

use axlelife::config::{self, VehicleSpec};
use axlelife::dynamics::coupled::{CoupledModel, Curve, NoTangentialContact, TangentialContact};
use axlelife::dynamics::creep::WheelRailContactModel;
use axlelife::dynamics::integrator::{static_equilibrium, Dynamics, Restrained};

/// The paper's vehicle, slab track and bearing on a perfect track with round wheels.
fn build(
    speed: f64,
    tangential: Box<dyn TangentialContact>,
    curve: Curve,
) -> (CoupledModel, VehicleSpec) {
    CoupledModel::paper_on_smooth_track(speed, 0.0, |_| tangential, curve).unwrap()
}

fn model(speed: f64) -> (CoupledModel, VehicleSpec) {
    build(speed, Box::new(NoTangentialContact), Curve::STRAIGHT)
}

fn model_with_creep(speed: f64) -> (CoupledModel, VehicleSpec) {
    model_in_curve(speed, Curve::STRAIGHT)
}

fn model_in_curve(speed: f64, curve: Curve) -> (CoupledModel, VehicleSpec) {
    CoupledModel::paper_on_smooth_track(
        speed,
        0.0,
        |v| Box::new(WheelRailContactModel::for_vehicle(v).unwrap()),
        curve,
    )
    .unwrap()
}

#[test]
fn static_equilibrium_shares_the_weight_between_the_eight_bearings() {
    let (mut m, v) = model(0.0);
    let n = m.dofs();
    // Without tangential contact nothing holds the vehicle laterally on the rails: hold the
    // wheelsets' lateral coordinates for this vertical analysis.
    let held = m.wheelset_lateral_dofs();
    let x0 = m.initial_guess(&v);
    let p0 = m.layout.bearing_borne_mass() / 8.0 * 9.80665;
    let x = {
        let mut r = Restrained {
            inner: &mut m,
            held,
        };
        static_equilibrium(&mut r, x0, 1e-6 * p0).unwrap()
    };
    let zero = vec![0.0; n];
    let mut f = vec![0.0; n];
    m.forces(0.0, &x, &zero, &mut f);
    for (k, ev) in m.last.bearings.iter().enumerate() {
        // Vertical force the rollers put on the journal (bearing frame: force_on_inner[1] < 0
        // pushes the journal down): it must equal the bearing's share of the borne weight.
        let fv = -ev.force_on_inner[1];
        // Within 0.5 %; here the residual of the static solve is 1e-6 of the load.
        assert!(
            (fv / p0 - 1.0).abs() < 5e-3,
            "bearing {k}: {fv} N vs {p0} N"
        );
        // Both rows alike on straight track without excitation (0.5 %).
        let q1 = ev.rollers[0].iter().map(|r| r.outer).fold(0.0, f64::max);
        let q2 = ev.rollers[1].iter().map(|r| r.outer).fold(0.0, f64::max);
        assert!(
            (q1 / q2 - 1.0).abs() < 5e-3,
            "bearing {k}: rows {q1} vs {q2}"
        );
    }
    // Each wheel carries a quarter of the bogie's share plus its half wheelset.
    let per_wheel = (m.layout.bearing_borne_mass() / 8.0 + 1627.0 / 2.0) * 9.80665;
    for nf in m.last.normal_force.iter().flatten().flatten() {
        assert!((nf / per_wheel - 1.0).abs() < 5e-3, "{nf} vs {per_wheel}");
    }
}

#[test]
fn roller_loads_cycle_with_the_cage_while_position_loads_stay() {
    use axlelife::dynamics::integrator::{choose_time_step, Zhai, DEFAULT_STEP_SAFETY};
    use axlelife::dynamics::observers::Observable;
    let speed = 250.0 / 3.6;
    let (mut m, v) = model(speed);
    let held = m.wheelset_lateral_dofs();
    let x0 = m.initial_guess(&v);
    let n = m.dofs();
    let names = m.channel_names();
    let roller0 = names
        .iter()
        .position(|c| c == "axlebox1_right_row1_roller0_outer_load_n")
        .unwrap();
    let pos0 = names
        .iter()
        .position(|c| c == "axlebox1_right_row1_pos0_outer_load_n")
        .unwrap();
    let pos8 = names
        .iter()
        .position(|c| c == "axlebox1_right_row1_pos8_outer_load_n")
        .unwrap();
    let mut rs = Restrained {
        inner: &mut m,
        held,
    };
    let x = static_equilibrium(&mut rs, x0, 1e-3).unwrap();
    let dt = choose_time_step(&mut rs, &x, DEFAULT_STEP_SAFETY);
    let mut z = Zhai::new(&mut rs, dt, x, vec![0.0; n]);
    let mut vals = vec![0.0; names.len()];
    let (mut r_min, mut r_max, mut p0_min, mut p8_max) =
        (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    // One cage revolution (f_c = 10.3 Hz at 250 km/h) after 0.02 s of settling.
    let steps = (0.12 / dt) as usize;
    for i in 0..steps {
        z.step(&mut rs).unwrap();
        if z.t < 0.02 || i % 5 != 0 {
            continue;
        }
        rs.inner.channel_values(z.t, &z.x, &z.v, &z.a, &mut vals);
        r_min = r_min.min(vals[roller0]);
        r_max = r_max.max(vals[roller0]);
        p0_min = p0_min.min(vals[pos0]);
        p8_max = p8_max.max(vals[pos8]);
    }
    // A roller goes round with the cage: loaded at the top (several kN), nearly unloaded at the
    // bottom (its centrifugal force only, ~90 N).
    assert!(r_max > 5000.0, "roller max {r_max}");
    assert!(r_min < 200.0, "roller min {r_min}");
    // The top position always has a loaded roller under it, the bottom never.
    assert!(p0_min > 4000.0, "position 0 min {p0_min}");
    assert!(p8_max < 200.0, "position 8 max {p8_max}");
}

#[test]
fn with_creep_contact_the_vehicle_stands_on_the_track_without_restraints() {
    // At 250 km/h the inclined contacts' gravitational stiffness and the creep forces hold the
    // vehicle laterally: the static solve needs no restraint and still shares the weight between
    // the eight bearings within 0.5 %.
    let speed = 250.0 / 3.6;
    let (mut m, v) = model_with_creep(speed);
    let x0 = m.initial_guess(&v);
    let n = m.dofs();
    let p0 = m.layout.bearing_borne_mass() / 8.0 * 9.80665;
    let x = static_equilibrium(&mut m, x0, 1e-6 * p0).unwrap();
    let mut f = vec![0.0; n];
    m.forces(0.0, &x, &vec![0.0; n], &mut f);
    for (k, ev) in m.last.bearings.iter().enumerate() {
        let fv = -ev.force_on_inner[1];
        assert!((fv / p0 - 1.0).abs() < 5e-3, "bearing {k}: {fv} vs {p0}");
    }
    // Symmetric vehicle on a straight, perfect track: no lateral force at any wheel beyond the
    // inward components of the inclined normal forces, which cancel per wheelset.
    for ws in m.last.lateral_force.iter().flatten() {
        assert!(
            (ws[0] + ws[1]).abs() < 1e-3 * p0,
            "net lateral force {ws:?}"
        );
    }
}

#[test]
fn a_lateral_kick_of_the_leading_wheelset_dies_out_at_250_kmh() {
    use axlelife::dynamics::integrator::{choose_time_step, Zhai, DEFAULT_STEP_SAFETY};
    let speed = 250.0 / 3.6;
    let (mut m, v) = model_with_creep(speed);
    let x0 = m.initial_guess(&v);
    let n = m.dofs();
    let x = static_equilibrium(&mut m, x0, 1e-3).unwrap();
    let dt = choose_time_step(&mut m, &x, DEFAULT_STEP_SAFETY);
    let mut vel = vec![0.0; n];
    let yw = m.layout.mb.bodies[m.layout.idx.wheelsets[0][0]].dofs[1].unwrap();
    vel[yw] = 0.05; // 5 cm/s lateral kick
    let mut z = Zhai::new(&mut m, dt, x, vel);
    let (mut early, mut late) = (0.0f64, 0.0f64);
    for _ in 0..(1.0 / dt) as usize {
        z.step(&mut m).unwrap();
        let y = z.x[yw].abs();
        if z.t < 0.2 {
            early = early.max(y);
        } else if z.t > 0.7 {
            late = late.max(y);
        }
    }
    // Below the critical speed the kinematic oscillation is damped: after 0.7 s the excursion
    // has fallen below 60 % of the first one (measured: 0.40 mm → 0.19 mm), and the kick never
    // comes near the 8 mm flange clearance. (With Table 1's coil spring alone as the axle-box's
    // longitudinal guidance the same kick grows: the vehicle hunts.)
    assert!(late < 0.6 * early, "early {early} m, late {late} m");
    assert!(early < 2e-3, "{early} m");
}

#[test]
fn a_7000_m_curve_with_cant_deficiency_loads_every_bearing_axially_by_the_lateral_balance() {
    // 350 km/h on R = 7000 m (to the left) with 100 mm cant: V²/R = 1.350 m/s², g·sin φ =
    // 0.657 m/s² (φ over the 1.493 m contact spacing), so 0.69 m/s² are uncompensated, pushing
    // every body outwards (−y). Hand check of the steady state: the axle boxes, bogie frames and
    // car body are carried laterally only through the bearings, so the bearings' lateral forces
    // on the journals sum to that mass times the lateral frame acceleration (sign: outwards).
    let speed = 350.0 / 3.6;
    let v0 = config::load::<VehicleSpec>("vehicle", "crh-paper")
        .unwrap()
        .value;
    let spacing = v0.wheel_rail.contact_spacing_m;
    let curve = Curve::new(7000.0, 0.100, spacing);
    let a = curve.body_acceleration(speed);
    let unc = curve.uncompensated_acceleration(speed);
    assert!((unc - (speed * speed / 7000.0 - 9.80665 * 0.1 / spacing)).abs() < 0.01 * unc);
    let (mut m, v) = model_in_curve(speed, curve);
    let x0 = m.initial_guess(&v);
    let n = m.dofs();
    let borne = m.layout.bearing_borne_mass();
    let p0 = borne / 8.0 * 9.80665;
    let x = static_equilibrium(&mut m, x0, 1e-6 * p0).unwrap();
    let mut f = vec![0.0; n];
    m.forces(0.0, &x, &vec![0.0; n], &mut f);
    let fy: Vec<f64> = m.last.journal_forces.iter().map(|j| j[1]).collect();
    let total: f64 = fy.iter().sum();
    let expect = borne * a[0];
    eprintln!("expected {expect:.0} N, bearings {fy:.0?}, total {total:.0} N");
    // The static solve's residual is 1e-6 of the load: 0.5 % leaves room for nothing else.
    assert!((total / expect - 1.0).abs() < 5e-3, "{total} vs {expect}");
    assert!(expect < 0.0, "outwards = −y for a left curve");
    for (k, f) in fy.iter().enumerate() {
        // Every bearing takes a share of the same sign; the primary suspension's lateral
        // stiffness spreads a bogie's load over its two axles, not exactly evenly (the leading
        // and trailing wheelsets steer differently).
        assert!(
            *f < 0.0 && (f / (expect / 8.0)) > 0.5 && (f / (expect / 8.0)) < 1.5,
            "bearing {k}: {f} N of {expect} N"
        );
        // The bearing's axial load is that lateral force (its radial plane is vertical).
        let ev = &m.last.bearings[k];
        assert!((ev.force_on_inner[2].abs() / f.abs() - 1.0).abs() < 1e-6);
    }
    // The vertical share is still carried within 0.5 % of the cant-plane weight per bearing
    // on average (roll moves load to the outer side).
    let fv: f64 = m.last.bearings.iter().map(|e| -e.force_on_inner[1]).sum();
    assert!((fv / (-borne * a[1]) - 1.0).abs() < 5e-3, "{fv}");
    let outer: f64 = (0..8)
        .filter(|k| k % 2 == 1)
        .map(|k| -m.last.bearings[k].force_on_inner[1])
        .sum();
    assert!(
        outer > 0.5 * fv,
        "cant deficiency loads the outer (right) side: {outer} of {fv}"
    );
}

/// The static Jacobian with the rail windows as linear parts (16 projection differences
/// instead of 1264 columns) against the column-by-column Jacobian at the static state of the
/// paper's model with creep, and the condensed solve against the dense LU.
#[test]
fn structured_static_jacobian_matches_the_column_differences_of_the_coupled_model() {
    use axlelife::dynamics::integrator::static_jacobian::{CondensedParts, StaticJacobian};
    let (mut m, v) = model_with_creep(250.0 / 3.6);
    let n = m.dofs();
    let x0 = m.initial_guess(&v);
    let p0 = m.layout.bearing_borne_mass() / 8.0 * 9.80665;
    let mut x = static_equilibrium(&mut m, x0, 1e-6 * p0).unwrap();
    let parts = m.static_linear_parts();
    assert_eq!(parts.len(), 4);
    assert!(parts.iter().all(|p| p.directions.len() == 4));
    let mut f = vec![0.0; n];
    m.forces(0.0, &x, &vec![0.0; n], &mut f);
    let structured = StaticJacobian::new(&mut m, &mut x, &f, &parts);
    assert_eq!(structured.border.len(), n - 4 * parts[0].dofs.len());
    let js = structured.dense(&parts);
    // The rail columns against central differences with a 1e-10 step (rail modal coordinates
    // and chain displacements are 1e-7..1e-4 m; force rounding ~1e-10 N gives ~1 N/m, the
    // curvature of the Hertz law over 1e-10 m ~1e-6 relative): entries within 1e-4 of the
    // column's largest entry. A missed dependence would be off by O(1). (The vehicle columns
    // are differenced the same way in both and need no check.)
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let zero = vec![0.0; n];
    for c in parts.iter().flat_map(|p| p.dofs.iter().copied()) {
        let keep = x[c];
        let h = 1e-10;
        x[c] = keep + h;
        m.forces(0.0, &x, &zero, &mut fp);
        x[c] = keep - h;
        m.forces(0.0, &x, &zero, &mut fm);
        x[c] = keep;
        let reference: Vec<f64> = (0..n).map(|r| (fp[r] - fm[r]) / (2.0 * h)).collect();
        let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = (0..n)
            .map(|r| (reference[r] - js[(r, c)]).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= 1e-4 * scale,
            "column {c} ({}): {err} of {scale}",
            m.dof_name(c)
        );
    }
    let cp = CondensedParts::new(n, &parts).expect("the rail windows hold as parts");
    let fac = cp.factorise(&structured).expect("factorises");
    let r = nalgebra::DVector::from_fn(n, |i, _| f[i] + (i as f64).sin());
    let a = cp.solve(&fac, &r).unwrap();
    let b = js.lu().solve(&r).unwrap();
    // Two exact solves of the same matrix, in different orders of elimination: they differ by
    // rounding times the condition number (stiffnesses from ~1e3 N/m on the car body to ~1e9
    // N/m at the contacts, so ~1e6 × 1e-16); 1e-8 of the solution leaves room and would still
    // catch a wrong Woodbury or Schur term, which is off by O(1).
    let err = (&a - &b).amax();
    assert!(err <= 1e-8 * b.amax(), "{err} of {}", b.amax());
}
