//! Execution of the conditions: cache look-up, parallel simulation (rayon) of the misses, cache
//! write, results in condition-id order (so that aggregation never depends on scheduling).

use super::cache::{Cache, Lookup};
use super::condition::{simulate_condition, Condition, ConditionObserver, ConditionResult};
use crate::dynamics::excitation_input::{RailProfile, WheelProfile};
use crate::dynamics::observers::Observer;
use crate::error::Error;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What the dynamics adapter returns.
pub struct DynamicsRun {
    pub observer: ConditionObserver,
    pub positions: Vec<i64>,
    pub time_step_s: f64,
    pub steps: u64,
    pub output_rate_hz: f64,
    pub wall_time_s: f64,
    pub numerical_health: crate::dynamics::health::NumericalHealth,
}

/// Rail spacing used to turn a cant in mm into the track plane's angle: the nominal contact
/// spacing of the vehicle file, m.
fn rail_spacing_m(c: &Condition) -> f64 {
    c.vehicle.wheel_rail.contact_spacing_m
}

/// Run the full vehicle ([`crate::dynamics::cases::run_vehicle`]) for `c`: static (steady-curving)
/// equilibrium, settle + window of integration, samples after settling into the observer made by
/// `make_observer(channel names, positions, output rate)`. Curves are taken to the left (the
/// route file gives no hand); cant raises the outer rail.
pub fn run_dynamics(
    c: &Condition,
    start_m: f64,
    rail: Box<dyn RailProfile>,
    wheels: Vec<Box<dyn WheelProfile>>,
    make_observer: impl FnOnce(&[String], &[i64], f64) -> Result<ConditionObserver, Error>,
    progress: impl FnMut(f64),
) -> Result<DynamicsRun, Error> {
    use crate::dynamics::cases::{run_vehicle, VehicleRun};
    use crate::dynamics::coupled::Curve;
    let start = std::time::Instant::now();
    let curve = match c.curve_radius_m {
        Some(r) => Curve::new(r, c.cant_mm * 1e-3, rail_spacing_m(c)),
        None => Curve::STRAIGHT,
    };
    // Channel layout and raceway positions of the model, for the observer. The raceway sums
    // are weighted by the nominal revolutions per sample; the weight is the same for every
    // sample of a run and cancels out of the equivalent loads.
    let names = channel_names(c);
    let z = crate::bearing::BearingGeometry::from_spec(&c.bearing).z;
    let mut positions: Vec<i64> = (0..z)
        .map(|j| crate::bearing::position_of_roller(j, z))
        .collect();
    positions.sort_unstable();
    let mut observer = make_observer(&names, &positions, c.output_rate_hz)?;
    let info = {
        let mut list: [&mut dyn Observer; 1] = [&mut observer];
        run_vehicle(
            VehicleRun {
                vehicle: &c.vehicle,
                track: &c.track,
                bearing: &c.bearing,
                speed_m_s: c.speed_m_s(),
                duration_s: c.settle_s + c.window_s,
                settle_s: c.settle_s,
                start_m,
                time_step_s: c.time_step_s,
                creep_dampers: Default::default(),
                output_rate_hz: c.output_rate_hz,
                curve,
                payload_kg: c.payload_kg,
                rail,
                wheels,
            },
            &mut list,
            progress,
        )?
    };
    if info.channel_names != names {
        return Err(Error::Other(
            "the coupled model's channels differ from the expected layout".into(),
        ));
    }
    Ok(DynamicsRun {
        observer,
        positions,
        time_step_s: info.run.time_step_s,
        steps: info.run.steps,
        output_rate_hz: info.output_rate_hz,
        wall_time_s: start.elapsed().as_secs_f64(),
        numerical_health: info.run.health,
    })
}

/// Channel names of the coupled model for a condition's bearing (the layout of
/// `impl Observable for CoupledModel`), built from a model without excitation.
fn channel_names(c: &Condition) -> Vec<String> {
    use crate::dynamics::coupled::{CoupledBuild, CoupledModel, Curve, NoTangentialContact};
    use crate::dynamics::excitation_input::{round_wheels, SmoothRail};
    use crate::dynamics::observers::Observable;
    CoupledModel::build(CoupledBuild {
        vehicle: &c.vehicle,
        track: &c.track,
        bearing: &c.bearing,
        speed: c.speed_m_s(),
        start_m: 0.0,
        rail: Box::new(SmoothRail),
        wheels: round_wheels(4),
        tangential: Box::new(NoTangentialContact),
        curve: Curve::STRAIGHT,
    })
    .channel_names()
}

/// How the results were obtained.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExecutionStats {
    pub simulated: usize,
    pub from_cache: usize,
    /// Cache entries that failed their checksum (recomputed), by id.
    pub corrupt: Vec<String>,
    /// Simulated seconds (settle + window) of the conditions simulated now.
    pub simulated_s: f64,
}

impl ExecutionStats {
    /// The `timing` block of a report, plan or study made from these results.
    pub fn timing(
        &self,
        wall_time_s: f64,
        threads: usize,
        command_line: Vec<String>,
    ) -> crate::report::Timing {
        crate::report::Timing {
            wall_time_s,
            conditions_simulated: self.simulated,
            conditions_from_cache: self.from_cache,
            simulated_s: self.simulated_s,
            threads,
            corrupt_cache_entries: self.corrupt.clone(),
            command_line,
        }
    }
}

/// Progress of a batch: conditions done and the fraction of simulated time done.
pub trait Progress: Sync {
    fn update(&self, done: usize, total: usize, fraction: f64);
    /// Whether to stop: checked before each condition is simulated, so that a stop leaves
    /// only whole conditions in the cache ([`execute`] then returns [`Error::Interrupted`]).
    fn stop_requested(&self) -> bool {
        false
    }
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn update(&self, _done: usize, _total: usize, _fraction: f64) {}
}

/// Run every condition (from the cache where possible) on `threads` threads. Results are in the
/// order of `conditions`.
pub fn execute(
    conditions: &[Condition],
    ids: &[String],
    cache: Option<&Cache>,
    threads: usize,
    progress: &dyn Progress,
) -> Result<(Vec<ConditionResult>, ExecutionStats), Error> {
    let mut stats = ExecutionStats::default();
    let mut results: Vec<Option<ConditionResult>> = vec![None; conditions.len()];
    if let Some(cache) = cache {
        for (i, id) in ids.iter().enumerate() {
            match cache.get(id) {
                Lookup::Hit(r) => {
                    results[i] = Some(*r);
                    stats.from_cache += 1;
                }
                Lookup::Miss => {}
                Lookup::Corrupt(why) => {
                    let keep = if crate::report_io::not_a_regular_file(&cache.path_of(id)).is_some()
                    {
                        " (the entry is not a regular file, so it is left as it is and the result \
                         is not cached)"
                    } else {
                        ""
                    };
                    eprintln!("warning: cache entry {id} is corrupt ({why}); recomputing it{keep}");
                    stats.corrupt.push(id.clone());
                }
            }
        }
    }
    // In the order that runs conditions on the same track sample one after the other (the
    // samples are then synthesised once: `rail_samples`).
    let missing: Vec<usize> = (0..conditions.len())
        .filter(|&i| results[i].is_none())
        .collect();
    let refs: Vec<&Condition> = missing.iter().map(|&i| &conditions[i]).collect();
    let todo: Vec<usize> = super::rail_samples::rail_order(&refs)
        .into_iter()
        .map(|k| missing[k])
        .collect();
    // Progress by simulated time: every condition weighs its settle + window.
    let cost: Vec<f64> = todo
        .iter()
        .map(|&i| conditions[i].settle_s + conditions[i].window_s)
        .collect();
    let total_cost: f64 = cost.iter().sum();
    let partial = Mutex::new(vec![0.0; todo.len()]);
    let done = AtomicUsize::new(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| Error::Other(format!("thread pool: {e}")))?;
    progress.update(0, todo.len(), 0.0);
    let computed: Vec<Result<ConditionResult, Error>> = pool.install(|| {
        todo.par_iter()
            .enumerate()
            .map(|(slot, &i)| {
                if progress.stop_requested() {
                    return Err(Error::Interrupted);
                }
                let c = &conditions[i];
                let report = |f: f64| {
                    let frac = {
                        let mut p = partial.lock().expect("progress lock");
                        p[slot] = f;
                        p.iter().zip(&cost).map(|(a, b)| a * b).sum::<f64>() / total_cost
                    };
                    progress.update(done.load(Ordering::Relaxed), todo.len(), frac);
                };
                let r = simulate_condition(c, report);
                if let (Ok(res), Some(cache)) = (&r, cache) {
                    cache.put(res)?;
                }
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                {
                    let mut p = partial.lock().expect("progress lock");
                    p[slot] = 1.0;
                }
                let frac = {
                    let p = partial.lock().expect("progress lock");
                    p.iter().zip(&cost).map(|(a, b)| a * b).sum::<f64>() / total_cost
                };
                progress.update(n, todo.len(), frac);
                r
            })
            .collect()
    });
    for (&i, r) in todo.iter().zip(computed) {
        let r = r.map_err(|e| match e {
            Error::Numerical { what, detail } => Error::Numerical {
                what,
                detail: format!("{detail} (condition {})", ids[i]),
            },
            other => other,
        })?;
        results[i] = Some(r);
        stats.simulated += 1;
        stats.simulated_s += conditions[i].settle_s + conditions[i].window_s;
    }
    Ok((
        results
            .into_iter()
            .map(|r| r.expect("every condition has a result"))
            .collect(),
        stats,
    ))
}
