//! The coupled vehicle–track–bearing model (55 vehicle DOFs, 8 bearings × 34 rollers, vertical
//! and lateral rail windows under both bogies, modes to 2 kHz) at 250 km/h: time per step and
//! simulated seconds per wall second.
//!
//! Tangential contact: the creep model (Kalker + Shen–Hedrick–Elkins, flange, inclined normal).

use axlelife::config::VehicleSpec;
use axlelife::dynamics::coupled::{CoupledModel, Curve};
use axlelife::dynamics::creep::WheelRailContactModel;
use axlelife::dynamics::integrator::{
    choose_time_step, static_equilibrium, Dynamics, Zhai, DEFAULT_STEP_SAFETY,
};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

fn model(speed: f64) -> (CoupledModel, VehicleSpec) {
    CoupledModel::paper_on_smooth_track(
        speed,
        0.0,
        |v| Box::new(WheelRailContactModel::for_vehicle(v).unwrap()),
        Curve::STRAIGHT,
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let (mut m, v) = model(250.0 / 3.6);
    let x0 = m.initial_guess(&v);
    let n = m.dofs();
    let rs = &mut m;
    let x = static_equilibrium(rs, x0, 1e-3).unwrap();
    let dt = choose_time_step(rs, &x, DEFAULT_STEP_SAFETY);
    let mut z = Zhai::new(rs, dt, x.clone(), vec![0.0; n]);
    let mut g = c.benchmark_group("coupled_vehicle");
    let steps = 200u64;
    g.throughput(Throughput::Elements(steps));
    g.bench_function(format!("200_steps_dt_{dt:.2e}_{n}_dofs"), |b| {
        b.iter(|| {
            for _ in 0..steps {
                z.step(rs).unwrap();
            }
            black_box(rs.last.bearings[0].max_outer())
        })
    });
    g.throughput(Throughput::Elements(1));
    let vv = vec![0.0; n];
    let mut f = vec![0.0; n];
    g.bench_function("force_evaluation", |b| {
        b.iter(|| {
            rs.forces(0.01, black_box(&x), &vv, &mut f);
            black_box(f[0])
        })
    });
    g.finish();
    // The track windows' own forces (the support transforms), four rails of each kind as in
    // one force evaluation, at the static state.
    let mut g = c.benchmark_group("track_windows");
    let (nv, nl) = (rs.track_v.dofs(), rs.track_l.dofs());
    let base = rs.layout.offset + rs.layout.dofs;
    g.throughput(Throughput::Elements(4));
    let xv: Vec<Vec<f64>> = (0..4)
        .map(|r| x[base + r * nv..base + (r + 1) * nv].to_vec())
        .collect();
    let lb = base + 4 * nv;
    let xl: Vec<Vec<f64>> = (0..4)
        .map(|r| x[lb + r * nl..lb + (r + 1) * nl].to_vec())
        .collect();
    let mut fv = vec![0.0; nv];
    let mut fl = vec![0.0; nl];
    let zv = vec![1e-3; nv.max(nl)];
    g.bench_function(format!("vertical_4_rails_{nv}_dofs"), |b| {
        b.iter(|| {
            for q in &xv {
                rs.track_v.forces(black_box(q), &zv[..nv], &mut fv);
            }
            black_box(fv[0])
        })
    });
    g.bench_function(format!("lateral_4_rails_{nl}_dofs"), |b| {
        b.iter(|| {
            for q in &xl {
                rs.track_l.forces(black_box(q), &zv[..nl], &mut fl);
            }
            black_box(fl[0])
        })
    });
    g.finish();
    println!("coupled_vehicle: {n} DOFs, dt = {dt:.3e} s; simulated s per wall s = (steps/s) × dt");
}

criterion_group!(benches, bench);
criterion_main!(benches);
