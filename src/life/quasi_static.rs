//! Raceway-method damage of a load–revolution spectrum from quasi-static roller loads: each
//! load step is balanced by the bearing model with the cage at rest and without gravity, and
//! every roller's inner and outer contact load is added to the raceway accumulator.

use super::{LoadStep, RacewayAccumulator};
use crate::bearing::{solve, AppliedLoad, BearingGeometry, BearingModel, Operating};
use crate::error::Error;

/// The accumulated raceway loads of a spectrum and the largest roller loads met.
pub struct QuasiStaticLoads {
    pub accumulator: RacewayAccumulator,
    pub q_max_inner_n: f64,
    pub q_max_outer_n: f64,
}

/// Balance every step of `steps` on bearing `g`; an error carries the index of the step whose
/// load the solver could not balance. A step without weight or load adds zero loads (its
/// revolutions still count).
pub fn raceway_loads(
    g: &BearingGeometry,
    steps: &[LoadStep],
) -> Result<QuasiStaticLoads, (usize, Error)> {
    let model = BearingModel::new(g.clone());
    let op = Operating {
        cage_angular_speed: 0.0,
        gravity: false,
    };
    let mut acc = RacewayAccumulator::new(g.rows, g.z);
    let (mut q_in, mut q_out) = (0.0_f64, 0.0_f64);
    let zeros = vec![0.0; g.z];
    for (i, s) in steps.iter().enumerate() {
        if s.revolutions <= 0.0 || (s.radial_n == 0.0 && s.axial_n == 0.0) {
            acc.add(s.revolutions.max(0.0), &[&zeros, &zeros], &[&zeros, &zeros]);
            continue;
        }
        let load = AppliedLoad {
            horizontal: 0.0,
            vertical: s.radial_n,
            axial: s.axial_n,
        };
        let sol = solve(&model, &load, &op).map_err(|e| (i, e))?;
        let rollers = &sol.evaluation.rollers;
        let inner: Vec<Vec<f64>> = rollers
            .iter()
            .map(|row| row.iter().map(|q| q.inner).collect())
            .collect();
        let outer: Vec<Vec<f64>> = rollers
            .iter()
            .map(|row| row.iter().map(|q| q.outer).collect())
            .collect();
        // With the cage angle 0 roller j sits at outer-raceway position j in every step.
        acc.add(
            s.revolutions,
            &[&inner[0], &inner[1]],
            &[&outer[0], &outer[1]],
        );
        q_in = q_in.max(inner.iter().flatten().copied().fold(0.0, f64::max));
        q_out = q_out.max(outer.iter().flatten().copied().fold(0.0, f64::max));
    }
    Ok(QuasiStaticLoads {
        accumulator: acc,
        q_max_inner_n: q_in,
        q_max_outer_n: q_out,
    })
}
