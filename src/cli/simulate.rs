use crate::config::{self, case::CaseModel, track::TrackSpec, CaseSpec, Validator, VehicleSpec};
use crate::dynamics::cases::{run_wheelset, WheelsetRun};
use crate::dynamics::excitation_input::RailInput;
use crate::dynamics::wheelset::WHEELSET_CHANNELS;
use crate::excitation::defects::TrackDefects;
use crate::excitation::polygon::{Harmonic, WheelPolygon};
use crate::report_io::{write_atomic, write_parquet};
use crate::Error;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Case file (built-in case name or path).
    pub case: String,
    /// Output folder (a directory, created if missing) for summary.json and histories.parquet.
    #[arg(long)]
    pub out: PathBuf,
    /// Override the case's simulated duration, s.
    #[arg(long, allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
    /// Override the case's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// No progress on stderr (otherwise a bar on a terminal, timestamped lines in a log).
    #[arg(long, short)]
    pub quiet: bool,
    /// Also run the case at half the time step and estimate the integration error of every
    /// result channel's peak and RMS from the difference (Richardson, with the order of the
    /// case's creep step): `numerical_health.step_error` in the summary, and a warning for a
    /// channel class beyond 2 %. About triples the run time. `model: vehicle` cases.
    #[arg(long)]
    pub step_check: bool,
    /// Result on stdout as `--format text|json|markdown` (`--json` = json): text two lines,
    /// json the summary (as summary.json), markdown the summary as tables.
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

#[derive(Serialize)]
struct ChannelSummary {
    channel: String,
    mean: f64,
    rms: f64,
    std: f64,
    min: f64,
    max: f64,
    t_of_max_s: f64,
}

#[derive(Serialize)]
struct WheelForce {
    wheel: &'static str,
    peak_n: f64,
    min_n: f64,
    rms_n: f64,
    mean_n: f64,
}

#[derive(Serialize)]
struct Summary {
    case: String,
    model: CaseModel,
    seed: u64,
    speed_kmh: f64,
    duration_s: f64,
    settle_s: f64,
    static_wheel_load_n: f64,
    wheel_rail_force: Vec<WheelForce>,
    channels: Vec<ChannelSummary>,
    histories: Vec<String>,
    output_rate_hz: f64,
    track_modes_per_rail: usize,
    track_window_m: f64,
    track_window_moves: u64,
    time_step_s: f64,
    #[serde(flatten)]
    time_step: crate::dynamics::simulate::TimeStepReport,
    numerical_health: crate::dynamics::health::NumericalHealth,
    steps: u64,
    simulated_s: f64,
    /// Timing fields (vary between runs): wall_time_s, realtime_factor.
    wall_time_s: f64,
    realtime_factor: f64,
}

/// A finished simulation: its summary (`summary.json`) and recorded histories
/// (`histories.parquet`).
pub struct Simulation {
    /// The case's name.
    pub case: String,
    /// `summary.json` without its final newline.
    pub summary_json: String,
    /// The summary as a JSON value (for the Markdown form).
    pub summary: serde_json::Value,
    pub health: crate::dynamics::health::NumericalHealth,
    /// Names of the recorded channels (the histories' columns after `time_s`).
    pub histories: Vec<String>,
    pub recorder: crate::dynamics::observers::Recorder,
    /// The one-line result printed by the CLI.
    pub line: String,
}

impl Simulation {
    pub(super) fn new(
        case: &str,
        summary: &impl Serialize,
        health: &crate::dynamics::health::NumericalHealth,
        (histories, recorder): (Vec<String>, crate::dynamics::observers::Recorder),
        line: String,
    ) -> crate::Result<Simulation> {
        let other = |e: serde_json::Error| Error::Other(e.to_string());
        Ok(Simulation {
            case: case.to_string(),
            summary_json: serde_json::to_string_pretty(summary).map_err(other)?,
            summary: serde_json::to_value(summary).map_err(other)?,
            health: health.clone(),
            histories,
            recorder,
            line,
        })
    }

    /// `dir/summary.json` and `dir/histories.parquet` (time plus the recorded channels),
    /// atomically; `dir` is created if missing.
    pub fn write(&self, dir: &std::path::Path) -> crate::Result<()> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let json = format!("{}\n", self.summary_json);
        write_atomic(&dir.join("summary.json"), json.as_bytes())?;
        let mut cols: Vec<(&str, &[f64])> = vec![("time_s", &self.recorder.time)];
        for (n, d) in self.histories.iter().zip(&self.recorder.data) {
            cols.push((n.as_str(), d.as_slice()));
        }
        write_parquet(&dir.join("histories.parquet"), &cols)
    }

    /// The warnings of an unhealthy run (numerical health, the step check's error estimate).
    pub fn warnings(&self) -> Vec<String> {
        let step = self.health.step_error.as_ref();
        crate::dynamics::simulate::health_warning(&self.health)
            .into_iter()
            .chain(step.and_then(crate::dynamics::step_error::step_error_warning))
            .collect()
    }
}

/// What `simulate` may change about a case (the command's options).
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The simulated duration instead of the case's, s.
    pub duration_s: Option<f64>,
    /// The seed instead of the case's.
    pub seed: Option<u64>,
    /// Also run at half the time step and estimate the integration error (`model: vehicle`).
    pub step_check: bool,
}

impl Options {
    /// The simulated duration and seed: the overrides, else the case's; the duration must
    /// outlast the case's settling time.
    pub(crate) fn duration_and_seed(&self, case: &CaseSpec) -> crate::Result<(f64, u64)> {
        let duration = self.duration_s.unwrap_or(case.duration_s);
        if case.settle_s >= duration {
            return Err(crate::InputError::new(format!(
                "must be longer than the case's settle_s = {}",
                case.settle_s
            ))
            .field("--duration-s")
            .value(duration)
            .into());
        }
        Ok((duration, self.seed.unwrap_or(case.seed)))
    }
}

pub fn run(a: SimulateArgs) -> crate::Result<u8> {
    let loaded = config::load::<CaseSpec>("case", &a.case);
    let options = Options {
        duration_s: a.duration_s,
        seed: a.seed,
        step_check: a.step_check,
    };
    check_options(&options)?;
    let loaded = loaded?;
    // Before any simulation: an unusable output folder is found now, not after the run.
    crate::report_io::check_output_dir(&a.out, "--out")?;
    let mode = super::progress::Mode::detect(a.quiet);
    let bar: std::cell::RefCell<Option<(String, super::progress::Reporter)>> = Default::default();
    let mut progress = |label: &str, f: f64| {
        let mut b = bar.borrow_mut();
        if b.as_ref().is_none_or(|(l, _)| l != label) {
            if let Some((_, old)) = b.take() {
                old.finish();
            }
            *b = Some((
                label.to_string(),
                super::progress::Reporter::single(mode, label.into()),
            ));
        }
        if let Some((_, r)) = b.as_ref() {
            r.fraction(f);
        }
    };
    let sim = simulate(&loaded, &options, &mut progress);
    if let Some((_, r)) = bar.borrow_mut().take() {
        r.finish();
    }
    let sim = sim?;
    sim.write(&a.out)?;
    for w in sim.warnings() {
        eprintln!("{w}");
    }
    let title = format!("Simulation: {}", sim.case);
    match a.output.get() {
        super::output_format::OutputFormat::Json => println!("{}", sim.summary_json),
        f => super::output_format::emit(f, &title, &sim.summary, || {
            println!("{}", sim.line);
            println!(
                "wrote {}/summary.json and histories.parquet",
                a.out.display()
            );
        })?,
    }
    Ok(super::EXIT_OK)
}

/// The options' own checks (`run` reports them before a bad case file).
fn check_options(o: &Options) -> crate::Result<()> {
    let mut cli = Validator::for_cli();
    cli.optional("--duration-s", o.duration_s, |v, f, x| {
        v.range(f, x, 1e-4, 600.0)
    });
    cli.finish()
}

/// `simulate`'s computation without its output (the Python package calls it too): the case
/// (`model: wheelset` or `vehicle`) with its vehicle and track run, `progress(label, fraction)`
/// told how far (the label names the phase: the run, then the step check).
pub fn simulate(
    loaded: &config::Loaded<CaseSpec>,
    options: &Options,
    progress: &mut dyn FnMut(&str, f64),
) -> crate::Result<Simulation> {
    check_options(options)?;
    let case = &loaded.value;
    let vehicle =
        config::load_referenced::<VehicleSpec, _>("vehicle", &case.vehicle, loaded, "vehicle")?
            .value;
    let track =
        config::load_referenced::<TrackSpec, _>("track", &case.track, loaded, "track")?.value;
    if case.model == CaseModel::Vehicle {
        return super::simulate_vehicle::simulate(loaded, options, &vehicle, &track, progress);
    }
    if options.step_check {
        return Err(
            crate::InputError::new("the step check needs a `model: vehicle` case")
                .field("--step-check")
                .into(),
        );
    }
    let mut record = Vec::new();
    for (i, ch) in case.output.channels.iter().enumerate() {
        match WHEELSET_CHANNELS.iter().position(|c| c == ch) {
            Some(j) => record.push(j),
            None => {
                return Err(config::field_error(
                    loaded,
                    &format!("output.channels[{i}]"),
                    ch,
                    format!(
                        "unknown channel; the {} model has: {}",
                        "wheelset",
                        WHEELSET_CHANNELS.join(", ")
                    ),
                ))
            }
        }
    }
    let (duration, seed) = options.duration_and_seed(case)?;
    let dips = case
        .excitation
        .dipped_joints
        .iter()
        .map(|d| d.build())
        .collect::<crate::Result<Vec<_>>>()?;
    let rail = RailInput {
        irregularity: None,
        roughness: None,
        defects: TrackDefects::new(dips),
    };
    let wheel = WheelPolygon::new(
        vehicle.wheelset.wheel_diameter_m / 2.0,
        case.excitation
            .wheel_polygon
            .iter()
            .copied()
            .map(Harmonic::from)
            .collect(),
    );
    let label = format!("simulating {}", case.name);
    let result = run_wheelset(
        WheelsetRun {
            vehicle: &vehicle,
            track: &track,
            speed_m_s: case.speed_kmh / 3.6,
            duration_s: duration,
            settle_s: case.settle_s,
            start_m: case.start_m,
            time_step_s: case.time_step_s,
            output_rate_hz: case.output.rate_hz,
            record,
            rail: Box::new(rail),
            wheel: Box::new(wheel),
        },
        |f| progress(&label, f),
    )?;
    let stat = |name: &str| {
        let i = result
            .channel_names
            .iter()
            .position(|c| c == name)
            .expect("channel exists");
        result.channel_stats[i]
    };
    let wheel = |wheel: &'static str, ch: &str| {
        let s = stat(ch);
        WheelForce {
            wheel,
            peak_n: s.max,
            min_n: s.min,
            rms_n: s.rms(),
            mean_n: s.mean,
        }
    };
    let summary = Summary {
        case: case.name.clone(),
        model: case.model,
        seed,
        speed_kmh: case.speed_kmh,
        duration_s: duration,
        settle_s: case.settle_s,
        static_wheel_load_n: result.static_wheel_load_n,
        wheel_rail_force: vec![
            wheel("left", "wheel_rail_force_left_n"),
            wheel("right", "wheel_rail_force_right_n"),
        ],
        channels: result
            .channel_names
            .iter()
            .zip(&result.channel_stats)
            .map(|(n, s)| ChannelSummary {
                channel: n.clone(),
                mean: s.mean,
                rms: s.rms(),
                std: s.std(),
                min: s.min,
                max: s.max,
                t_of_max_s: s.t_max,
            })
            .collect(),
        histories: result.recorded.clone(),
        output_rate_hz: result.output_rate_hz,
        track_modes_per_rail: result.track_modes,
        track_window_m: result.track_window_m,
        track_window_moves: result.window_moves,
        time_step_s: result.run.time_step_s,
        time_step: crate::dynamics::simulate::TimeStepReport::new(&result.run),
        numerical_health: result.run.health.clone(),
        steps: result.run.steps,
        simulated_s: result.run.simulated_s,
        wall_time_s: result.run.wall_time_s,
        realtime_factor: result.run.realtime_factor(),
    };
    let line = format!(
        "{}: peak wheel–rail force {:.1} kN (static {:.1} kN), {} steps of {:.2e} s, {:.2} simulated s per wall s",
        case.name,
        summary.wheel_rail_force[0].peak_n.max(summary.wheel_rail_force[1].peak_n) / 1e3,
        result.static_wheel_load_n / 1e3,
        result.run.steps,
        result.run.time_step_s,
        summary.realtime_factor
    );
    Simulation::new(
        &case.name,
        &summary,
        &summary.numerical_health,
        (result.recorded, result.recorder),
        line,
    )
}
