//! `simulate` for `model: vehicle` cases: the full coupled model → summary.json (peak roller
//! loads, Fig. 20 position maxima, spectra, row alternation) and histories.parquet.

use super::simulate::{Options, Simulation};
use crate::config::{self, track::TrackSpec, BearingSpec, CaseSpec, Loaded, VehicleSpec};
use crate::dynamics::coupled::channel_names_for;
use crate::dynamics::vehicle_case::{
    run_vehicle_case, step_check, BearingForces, BearingRowValue, PositionValue, RowShare,
    SpectrumSummary, VehicleCaseInputs, VehicleCaseResult, WheelForceSummary,
};
use crate::excitation::spectra::Spectrum;
use crate::Error;
use serde::Serialize;

#[derive(Serialize)]
struct CurveSummary {
    radius_m: f64,
    cant_mm: f64,
    /// Lateral acceleration not compensated by the cant (positive: deficiency), m/s².
    uncompensated_acceleration_m_s2: f64,
}

#[derive(Serialize)]
struct ChannelSummary {
    channel: String,
    mean: f64,
    rms: f64,
    min: f64,
    max: f64,
}

#[derive(Serialize)]
struct Summary {
    case: String,
    model: &'static str,
    seed: u64,
    speed_kmh: f64,
    duration_s: f64,
    settle_s: f64,
    curve: Option<CurveSummary>,
    payload_kg: f64,
    excitation: Vec<String>,
    /// Static share of the bearing-borne weight per bearing, N.
    static_bearing_load_n: f64,
    /// Largest roller–outer-raceway load over both rows and all bearings, N.
    peak_outer_contact_load_max_n: f64,
    peak_outer_contact_load_n: Vec<BearingRowValue>,
    max_outer_contact_load_by_position: Vec<PositionValue>,
    bearing_forces: Vec<BearingForces>,
    most_loaded_row: Vec<RowShare>,
    roller_load_spectrum_peaks_hz: Vec<f64>,
    roller_load_spectrum_high_frequency_peaks_hz: Vec<f64>,
    axlebox_lateral_acceleration_peaks_hz: Vec<f64>,
    roller_load_spectrum: SpectrumSummary,
    axlebox_lateral_acceleration_spectrum: SpectrumSummary,
    bearing_radial_force_spectrum: SpectrumSummary,
    wheel_rail_forces: Vec<WheelForceSummary>,
    cage_frequency_hz: f64,
    inner_ring_frequency_hz: f64,
    channels: Vec<ChannelSummary>,
    histories: Vec<String>,
    output_rate_hz: f64,
    dofs: usize,
    track_modes_per_rail: usize,
    track_window_m: f64,
    track_window_moves: u64,
    time_step_s: f64,
    #[serde(flatten)]
    time_step: crate::dynamics::simulate::TimeStepReport,
    numerical_health: crate::dynamics::health::NumericalHealth,
    steps: u64,
    simulated_s: f64,
    /// Timing fields (vary between runs): wall_time_s, realtime_factor, static_solve_wall_s.
    wall_time_s: f64,
    realtime_factor: f64,
    static_solve_wall_s: f64,
}

/// A spectrum file named in a case: built-in name, or a path relative to the case file.
fn load_spectrum(name: &str, loaded: &Loaded<CaseSpec>) -> Result<Spectrum, Error> {
    let field = "excitation.track_irregularity.spectrum";
    if Spectrum::builtin(name).is_some() {
        return Spectrum::load(name);
    }
    if !(name.ends_with(".csv") || name.contains(['/', '\\'])) {
        // Not a built-in and not a path: the error lists the built-ins, at the case's line.
        return Err(match Spectrum::load(name) {
            Err(e) => config::field_error(loaded, field, name, e.to_string()),
            Ok(_) => config::field_error(loaded, field, name, "not a spectrum"),
        });
    }
    let resolved = match &loaded.source {
        config::Source::File { path } if std::path::Path::new(name).is_relative() => path
            .parent()
            .map(|d| d.join(name).to_string_lossy().into_owned())
            .unwrap_or_else(|| name.to_string()),
        _ => name.to_string(),
    };
    Spectrum::load(&resolved).map_err(|e| match e {
        Error::Input(_) | Error::Io { .. } => {
            config::field_error(loaded, field, name, e.to_string())
        }
        other => other,
    })
}

/// [`super::simulate::simulate`] of a `model: vehicle` case.
pub(super) fn simulate(
    loaded: &Loaded<CaseSpec>,
    options: &Options,
    vehicle: &VehicleSpec,
    track: &TrackSpec,
    progress: &mut dyn FnMut(&str, f64),
) -> crate::Result<Simulation> {
    let case = &loaded.value;
    let Some(bearing_ref) = &case.bearing else {
        return Err(config::field_error(
            loaded,
            "bearing",
            "missing",
            "`model: vehicle` needs a bearing",
        ));
    };
    let bearing =
        config::load_referenced::<BearingSpec, _>("bearing", bearing_ref, loaded, "bearing")?.value;
    check_curve(loaded, vehicle)?;
    let names = channel_names_for(&bearing);
    let record = recorded_channels(loaded, &names)?;
    let (duration, seed) = options.duration_and_seed(case)?;
    let measured_wheels = measured_wheels(loaded, vehicle)?;
    let spectrum = match &case.excitation.track_irregularity {
        Some(t) => Some(load_spectrum(&t.spectrum, loaded)?),
        None => None,
    };
    let label = format!("simulating {}", case.name);
    let inputs = |case, record: Vec<usize>| VehicleCaseInputs {
        case,
        vehicle,
        track,
        bearing: &bearing,
        spectrum: spectrum.clone(),
        seed,
        duration_s: duration,
        record,
        measured_wheels: measured_wheels.clone(),
    };
    let r = run_vehicle_case(inputs(case, record.clone()), |f| progress(&label, f))?;
    let mut summary = summarise(case, &r, &record, &names, seed, duration);
    if options.step_check {
        let label = format!("step check of {} at half the step", case.name);
        let e = step_check(inputs(case, Vec::new()), &r, |f| progress(&label, f))?;
        summary.numerical_health.step_error = Some(e);
    }
    let line = format!(
        "{}: peak roller–outer-raceway load {:.2} kN (static bearing load {:.1} kN), {} steps of {:.2e} s, {:.2} simulated s per wall s",
        case.name,
        summary.peak_outer_contact_load_max_n / 1e3,
        r.info.static_bearing_load_n / 1e3,
        r.info.run.steps,
        r.info.run.time_step_s,
        summary.realtime_factor
    );
    Simulation::new(
        &case.name,
        &summary,
        &summary.numerical_health,
        (summary.histories.clone(), r.recorder),
        line,
    )
}

/// A curve that no steady equilibrium can take is refused before the static solve (the same
/// limit as for route segments, `route::max_uncompensated_acceleration`).
fn check_curve(loaded: &Loaded<CaseSpec>, vehicle: &VehicleSpec) -> crate::Result<()> {
    let case = &loaded.value;
    if let Some(c) = &case.curve {
        let limit = crate::route::max_uncompensated_acceleration(vehicle);
        let acc = crate::route::uncompensated_acceleration(
            case.speed_kmh,
            c.radius_m,
            c.cant_mm,
            vehicle.wheel_rail.contact_spacing_m,
        );
        if acc.abs() > limit {
            return Err(config::field_error(
                loaded,
                "speed_kmh",
                crate::render::num_exact(case.speed_kmh),
                format!(
                    "uncompensated lateral acceleration {acc:.2} m/s² in the {} m curve with {} mm \
                     cant is beyond what the wheel–rail contact can carry ({limit:.2} m/s² for this \
                     vehicle): there is no steady curving equilibrium",
                    c.radius_m, c.cant_mm
                ),
            ));
        }
    }
    Ok(())
}

/// Indices of the case's `output.channels` among the model's channel `names`.
fn recorded_channels(loaded: &Loaded<CaseSpec>, names: &[String]) -> crate::Result<Vec<usize>> {
    let case = &loaded.value;
    let mut record = Vec::new();
    for (i, ch) in case.output.channels.iter().enumerate() {
        match names.iter().position(|c| c == ch) {
            Some(j) => record.push(j),
            None => {
                return Err(config::field_error(
                    loaded,
                    &format!("output.channels[{i}]"),
                    ch,
                    "unknown channel; the vehicle model has per bearing (axlebox1_left … \
                     axlebox8_right) `_radial_force_n`, `_axial_force_n`, \
                     `_row{1,2}_max_outer_load_n`, `_row{r}_pos{-8..8}_outer_load_n`, \
                     `_row{r}_roller{0..16}_outer_load_n`, `_row{r}_roller{j}_inner_load_n`, \
                     `_box_lateral_acceleration_m_s2`, `_box_vertical_acceleration_m_s2`, and \
                     per wheel `wheel{1..4}_{left,right}_normal_force_n`, `_lateral_force_n`",
                ))
            }
        }
    }
    Ok(record)
}

/// The measured wheels of `excitation.measured_wheels_file`, none without one.
fn measured_wheels(
    loaded: &Loaded<CaseSpec>,
    vehicle: &VehicleSpec,
) -> crate::Result<Vec<crate::excitation::measured_wheel::WheelHarmonics>> {
    let case = &loaded.value;
    Ok(match &case.excitation.measured_wheels_file {
        Some(m) => {
            let path = config::resolve_data_path(m, &loaded.source);
            let w = crate::route::read_measured_wheels(
                &path,
                Some(vehicle.wheelset.wheel_diameter_m * 1000.0),
            )
            .map_err(|e| {
                crate::route::at_reference(e, loaded, "excitation.measured_wheels_file", m)
            })?;
            for text in &w.warnings {
                eprintln!("warning: {text}");
            }
            w.wheels
        }
        None => Vec::new(),
    })
}

/// The case's `summary.json`.
fn summarise(
    case: &CaseSpec,
    r: &VehicleCaseResult,
    record: &[usize],
    names: &[String],
    seed: u64,
    duration: f64,
) -> Summary {
    let mut excitation = Vec::new();
    if !case.excitation.wheel_polygon.is_empty() {
        excitation.push("wheel_polygon".to_string());
    }
    if case.excitation.track_irregularity.is_some() {
        excitation.push("track_irregularity".to_string());
    }
    if !case.excitation.dipped_joints.is_empty() {
        excitation.push("dipped_joints".to_string());
    }
    let peak_max = r
        .peak_outer_contact_load_n
        .iter()
        .map(|p| p.value)
        .fold(0.0, f64::max);
    let freqs = |s: &SpectrumSummary, high: bool| -> Vec<f64> {
        let l = if high {
            &s.high_frequency_lines
        } else {
            &s.lines
        };
        l.iter().map(|l| l.frequency_hz).collect()
    };
    Summary {
        case: case.name.clone(),
        model: "vehicle",
        seed,
        speed_kmh: case.speed_kmh,
        duration_s: duration,
        settle_s: case.settle_s,
        curve: case.curve.map(|c| CurveSummary {
            radius_m: c.radius_m,
            cant_mm: c.cant_mm,
            uncompensated_acceleration_m_s2: r.uncompensated_acceleration_m_s2,
        }),
        payload_kg: case.payload_kg,
        excitation,
        static_bearing_load_n: r.info.static_bearing_load_n,
        peak_outer_contact_load_max_n: peak_max,
        peak_outer_contact_load_n: r.peak_outer_contact_load_n.clone(),
        max_outer_contact_load_by_position: r.max_outer_contact_load_by_position.clone(),
        bearing_forces: r.bearing_forces.clone(),
        most_loaded_row: r.most_loaded_row.clone(),
        roller_load_spectrum_peaks_hz: freqs(&r.roller_load_spectrum, false),
        roller_load_spectrum_high_frequency_peaks_hz: freqs(&r.roller_load_spectrum, true),
        axlebox_lateral_acceleration_peaks_hz: freqs(
            &r.axlebox_lateral_acceleration_spectrum,
            false,
        ),
        roller_load_spectrum: r.roller_load_spectrum.clone(),
        axlebox_lateral_acceleration_spectrum: r.axlebox_lateral_acceleration_spectrum.clone(),
        bearing_radial_force_spectrum: r.bearing_radial_force_spectrum.clone(),
        wheel_rail_forces: r.wheel_forces.clone(),
        cage_frequency_hz: r.info.cage_frequency_hz,
        inner_ring_frequency_hz: r.info.inner_ring_frequency_hz,
        channels: record
            .iter()
            .map(|&i| {
                let s = &r.stats[i];
                ChannelSummary {
                    channel: names[i].clone(),
                    mean: s.mean,
                    rms: s.rms(),
                    min: s.min,
                    max: s.max,
                }
            })
            .collect(),
        histories: record.iter().map(|&i| names[i].clone()).collect(),
        output_rate_hz: r.info.output_rate_hz,
        dofs: r.info.dofs,
        track_modes_per_rail: r.info.track_modes_per_rail,
        track_window_m: r.info.track_window_m,
        track_window_moves: r.info.window_moves,
        time_step_s: r.info.run.time_step_s,
        time_step: crate::dynamics::simulate::TimeStepReport::new(&r.info.run),
        numerical_health: r.info.run.health.clone(),
        steps: r.info.run.steps,
        simulated_s: r.info.run.simulated_s,
        wall_time_s: r.info.run.wall_time_s,
        realtime_factor: r.info.run.realtime_factor(),
        static_solve_wall_s: r.info.static_solve_wall_s,
    }
}
