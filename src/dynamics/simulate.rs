//! The time-stepping loop: integrate a system from a given state for a duration, pushing
//! decimated channel samples to observers.

use super::health::{HealthMonitor, NumericalHealth};
use super::integrator::{Dynamics, StepLimits, Zhai};
use super::observers::{Observable, Observer};
use crate::error::Error;
use std::time::Instant;

/// What one run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    pub time_step_s: f64,
    pub steps: u64,
    pub simulated_s: f64,
    pub wall_time_s: f64,
    /// Output samples pushed to the observers.
    pub samples: u64,
    /// High-frequency check of the internal force channels at every step after settling.
    pub health: NumericalHealth,
    /// What limits the automatic time step (None when the step was given).
    pub step_limits: Option<StepLimits>,
}

impl RunStats {
    /// Simulated seconds per wall-clock second.
    pub fn realtime_factor(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.simulated_s / self.wall_time_s
        } else {
            f64::INFINITY
        }
    }
}

/// Integrate `sys` from (`x0`, `v0`) for `duration` s with time step `dt`, sampling the channels
/// every `decimate` steps (and at t = 0) into every observer, and checking the system's health
/// channels at every step from `settle_s` on.
#[allow(clippy::too_many_arguments)]
pub fn run<S: Dynamics + Observable>(
    sys: &mut S,
    x0: Vec<f64>,
    v0: Vec<f64>,
    dt: f64,
    duration: f64,
    decimate: u64,
    settle_s: f64,
    observers: &mut [&mut dyn Observer],
    mut progress: impl FnMut(f64),
) -> Result<(RunStats, Zhai), Error> {
    let start = Instant::now();
    let mut z = Zhai::new(sys, dt, x0, v0);
    let mut health = HealthMonitor::new(sys.health_channel_names(), settle_s);
    let mut hv = vec![0.0; health.len()];
    // Runaway: any coordinate beyond 1 m (or rad) of the static state is not a railway any more.
    for (r, x) in z.runaway.iter_mut().zip(&z.x) {
        *r = x.abs() + 1.0;
    }
    let mut values = vec![0.0; sys.channel_names().len()];
    let mut samples = 0u64;
    let steps = (duration / dt).round() as u64;
    let push = |sys: &S, z: &Zhai, values: &mut [f64], observers: &mut [&mut dyn Observer]| {
        sys.channel_values(z.t, &z.x, &z.v, &z.a, values);
        for o in observers.iter_mut() {
            o.sample(z.t, values);
        }
    };
    push(sys, &z, &mut values, observers);
    samples += 1;
    let report_every = (steps / 100).max(1);
    for i in 1..=steps {
        z.step(sys)?;
        if !health.is_empty() {
            sys.health_channel_values(&mut hv);
            health.push(z.t, &hv);
        }
        if i % decimate == 0 {
            push(sys, &z, &mut values, observers);
            samples += 1;
        }
        if i % report_every == 0 {
            progress(i as f64 / steps as f64);
        }
    }
    let stats = RunStats {
        time_step_s: dt,
        steps,
        simulated_s: steps as f64 * dt,
        wall_time_s: start.elapsed().as_secs_f64(),
        samples,
        health: health.report(dt),
        step_limits: None,
    };
    Ok((stats, z))
}

/// The step-limit fields of a summary: `time_step_limits` (subsystem → s, the explicit limit
/// each imposes at the default safety), `time_step_limited_by`, and per implicitly treated
/// damper the step an explicit update would need (`explicit_step_limits_of_implicit_dampers`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimeStepReport {
    pub time_step_limits: std::collections::BTreeMap<String, f64>,
    /// The subsystem whose limit is the automatic step ("given" when the case set the step).
    pub time_step_limited_by: String,
    pub explicit_step_limits_of_implicit_dampers: std::collections::BTreeMap<String, f64>,
    /// Per subsystem: highest natural frequency (rad/s) and explicit damping rate (1/s) with
    /// the other subsystems held, from which its limit follows.
    pub time_step_limit_details: std::collections::BTreeMap<String, SubsystemLimitDetail>,
}

/// See [`TimeStepReport::time_step_limit_details`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SubsystemLimitDetail {
    pub omega_max_rad_s: f64,
    pub damping_rate_max_per_s: f64,
    pub limit_s: f64,
}

impl TimeStepReport {
    pub fn new(stats: &RunStats) -> Self {
        match &stats.step_limits {
            Some(l) => TimeStepReport {
                time_step_limits: l
                    .subsystems
                    .iter()
                    .map(|s| (s.name.clone(), s.limit_s))
                    .collect(),
                time_step_limited_by: l.limited_by.clone(),
                explicit_step_limits_of_implicit_dampers: l
                    .implicit_explicit_equivalent
                    .iter()
                    .cloned()
                    .collect(),
                time_step_limit_details: l
                    .subsystems
                    .iter()
                    .map(|s| {
                        (
                            s.name.clone(),
                            SubsystemLimitDetail {
                                omega_max_rad_s: s.omega_max,
                                damping_rate_max_per_s: s.damping_rate_max,
                                limit_s: s.limit_s,
                            },
                        )
                    })
                    .collect(),
            },
            None => TimeStepReport {
                time_step_limits: Default::default(),
                time_step_limited_by: "given".to_string(),
                explicit_step_limits_of_implicit_dampers: Default::default(),
                time_step_limit_details: Default::default(),
            },
        }
    }
}

/// A warning line for stderr when a run is numerically unhealthy.
pub fn health_warning(h: &NumericalHealth) -> Option<String> {
    (!h.healthy).then(|| {
        format!(
            "warning: numerically unhealthy run: {:.1} % of the fluctuation of {} lies above {:.0} Hz (a quarter of the step rate; threshold {:.1} %): the results are not converged in the time step",
            100.0 * h.hf_energy_share,
            h.worst_channel,
            h.from_hz,
            100.0 * h.threshold
        )
    })
}
