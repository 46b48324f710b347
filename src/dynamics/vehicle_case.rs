//! A `model: vehicle` simulation case: the full coupled model on one speed, curve and excitation,
//! reduced to the summary the `simulate` command writes (peak roller loads per bearing and row,
//! the paper's Fig. 20 maximum load per outer-raceway position, roller-load and axle-box
//! acceleration spectra, row alternation). No file I/O here.

use super::cases::{run_vehicle, VehicleRun, VehicleRunInfo};
use super::coupled::{bearing_names, Curve};
use super::excitation_input::{OneWheel, RailInput, RoundWheel, WheelProfile};
use super::observers::{ChannelStats, Observer, Recorder, Statistics};
use crate::config::case::{CreepDampers, IrregularitySpec, PolygonSide, RailRoughnessSpec};
use crate::config::{track::TrackSpec, BearingSpec, CaseSpec, VehicleSpec};
use crate::error::Error;
use crate::excitation::defects::TrackDefects;
use crate::excitation::polygon::{Harmonic, WheelPolygon};
use crate::excitation::spectra::Spectrum;
use crate::excitation::synthesis::synthesise;
use serde::Serialize;

/// The roller whose outer-raceway load spectrum the summary reports (roller 0, row 1 of axle
/// box 1 left; every roller of a bearing sees the same loads shifted in time).
pub const SPECTRUM_ROLLER_CHANNEL: &str = "axlebox1_left_row1_roller0_outer_load_n";
/// The axle-box acceleration whose spectrum the summary reports (the paper's Fig. 4 sensor:
/// lateral, on the leading axle box).
pub const SPECTRUM_ACCELERATION_CHANNEL: &str = "axlebox1_left_box_lateral_acceleration_m_s2";
/// The bearing force whose spectrum and band energies the summary reports.
pub const SPECTRUM_RADIAL_FORCE_CHANNEL: &str = "axlebox1_left_radial_force_n";

/// Relative margin by which a row's total roller load must exceed the other's to count as the
/// more loaded one (1 %: above the roller-phase ripple of the sums, ~0.2 %).
pub const ROW_LEAD_MARGIN: f64 = 0.01;

/// Lines reported per spectrum.
const LINES: usize = 20;
/// Above this frequency the "high-frequency" lines are searched (polygon passing lines lie at
/// 400–900 Hz; the cage harmonics dominate below), Hz.
const HIGH_FREQUENCY_FROM_HZ: f64 = 100.0;

/// Everything about the case that is not a component file.
pub struct VehicleCaseInputs<'a> {
    pub case: &'a CaseSpec,
    pub vehicle: &'a VehicleSpec,
    pub track: &'a TrackSpec,
    pub bearing: &'a BearingSpec,
    /// The irregularity spectrum, already loaded (name resolution is the caller's).
    pub spectrum: Option<Spectrum>,
    pub seed: u64,
    pub duration_s: f64,
    /// Channels (by index into the model's channel names) to record in full.
    pub record: Vec<usize>,
    /// Measured wheels (`excitation.measured_wheels_file`, read by the caller): each wheel's own
    /// harmonics, added to the case's polygon. Empty: none.
    pub measured_wheels: Vec<crate::excitation::measured_wheel::WheelHarmonics>,
}

/// A wheelset whose two wheels have their own radius functions (measured wheels, plus the
/// case's polygon where it applies).
struct TwoWheels([WheelPolygon; 2]);

impl WheelProfile for TwoWheels {
    #[inline]
    fn radius_deviation(&self, wheel: usize, beta: f64) -> f64 {
        self.0[wheel].radius_deviation(beta)
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct BearingRowValue {
    pub bearing: String,
    pub row: u32,
    pub value: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PositionValue {
    pub bearing: String,
    pub row: u32,
    pub position: i64,
    pub value: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct BearingForces {
    pub bearing: String,
    pub radial_mean_n: f64,
    pub radial_max_n: f64,
    pub axial_mean_n: f64,
    pub axial_min_n: f64,
    pub axial_max_n: f64,
}

/// Share of the time each row carried clearly more load than the other: its rollers' outer
/// loads summed exceed the other row's by more than [`ROW_LEAD_MARGIN`]. The rest of the time
/// neither leads (with no axial load both rows carry the same and neither share grows).
#[derive(Debug, Clone, Serialize)]
pub struct RowShare {
    pub bearing: String,
    pub row1_share: f64,
    pub row2_share: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct SpectrumLine {
    pub frequency_hz: f64,
    pub amplitude: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct SpectrumSummary {
    pub channel: String,
    /// Strongest lines over the whole band, strongest first.
    pub lines: Vec<SpectrumLine>,
    /// Strongest lines above 100 Hz (polygon passing lines), strongest first.
    pub high_frequency_lines: Vec<SpectrumLine>,
    pub resolution_hz: f64,
    /// Where the fluctuation's energy sits: RMS (channel unit) below 100 Hz (car body, bogie,
    /// P2 and track geometry), 100–800 Hz (the paper's track effect, polygon and wheelset
    /// lines) and above 800 Hz up to the output's Nyquist frequency (contact resonances).
    pub band_rms: Vec<BandRms>,
}

#[derive(Debug, Clone, Serialize)]
pub struct BandRms {
    pub from_hz: f64,
    pub to_hz: f64,
    pub rms: f64,
}

/// The bands of [`SpectrumSummary::band_rms`], Hz (the last one ends at the Nyquist frequency).
pub const ENERGY_BANDS_HZ: [f64; 3] = [0.0, 100.0, 800.0];

#[derive(Debug, Clone, Serialize)]
pub struct WheelForceSummary {
    pub wheel: String,
    pub normal_peak_n: f64,
    pub normal_min_n: f64,
    pub normal_mean_n: f64,
    pub lateral_mean_n: f64,
    pub lateral_peak_abs_n: f64,
}

/// The result of a vehicle case.
pub struct VehicleCaseResult {
    pub info: VehicleRunInfo,
    pub stats: Vec<ChannelStats>,
    pub recorder: Recorder,
    pub peak_outer_contact_load_n: Vec<BearingRowValue>,
    pub max_outer_contact_load_by_position: Vec<PositionValue>,
    pub bearing_forces: Vec<BearingForces>,
    pub most_loaded_row: Vec<RowShare>,
    pub roller_load_spectrum: SpectrumSummary,
    pub axlebox_lateral_acceleration_spectrum: SpectrumSummary,
    /// The resultant radial force of the leading axle box's bearing (axlebox1_left).
    pub bearing_radial_force_spectrum: SpectrumSummary,
    pub wheel_forces: Vec<WheelForceSummary>,
    pub uncompensated_acceleration_m_s2: f64,
}

/// Counts, per bearing, the samples in which each row carries clearly more load (see
/// [`RowShare`]).
struct RowAlternation {
    /// First channel of row 1's and row 2's per-roller outer loads, per bearing.
    rows: Vec<(usize, usize)>,
    z: usize,
    row1: Vec<u64>,
    row2: Vec<u64>,
    samples: u64,
}

impl Observer for RowAlternation {
    fn sample(&mut self, _t: f64, values: &[f64]) {
        self.samples += 1;
        for (k, &(a, b)) in self.rows.iter().enumerate() {
            let s1: f64 = values[a..a + self.z].iter().sum();
            let s2: f64 = values[b..b + self.z].iter().sum();
            if s1 > s2 * (1.0 + ROW_LEAD_MARGIN) {
                self.row1[k] += 1;
            } else if s2 > s1 * (1.0 + ROW_LEAD_MARGIN) {
                self.row2[k] += 1;
            }
        }
    }
}

fn index_of(names: &[String], name: &str) -> Result<usize, Error> {
    names
        .iter()
        .position(|c| c == name)
        .ok_or_else(|| Error::Other(format!("the coupled model has no channel `{name}`")))
}

fn spectrum(channel: &str, x: &[f64], rate: f64) -> SpectrumSummary {
    let nyquist = 0.5 * rate;
    let to = |v: Vec<crate::signal::Line>| {
        v.into_iter()
            .map(|l| SpectrumLine {
                frequency_hz: l.frequency_hz,
                amplitude: l.amplitude,
            })
            .collect()
    };
    let res = if x.len() > 1 {
        rate / x.len() as f64
    } else {
        f64::NAN
    };
    SpectrumSummary {
        channel: channel.to_string(),
        lines: to(crate::signal::strongest_lines(
            x,
            rate,
            0.5,
            nyquist,
            LINES,
            2.0 * res,
        )),
        high_frequency_lines: to(crate::signal::strongest_lines(
            x,
            rate,
            HIGH_FREQUENCY_FROM_HZ,
            nyquist,
            LINES,
            2.0 * res,
        )),
        resolution_hz: res,
        band_rms: {
            let bands: Vec<(f64, f64)> = (0..ENERGY_BANDS_HZ.len())
                .map(|i| {
                    (
                        ENERGY_BANDS_HZ[i],
                        ENERGY_BANDS_HZ.get(i + 1).copied().unwrap_or(nyquist),
                    )
                })
                .collect();
            crate::signal::band_rms(x, rate, &bands)
                .into_iter()
                .zip(&bands)
                .map(|(rms, &(from_hz, to_hz))| BandRms {
                    from_hz,
                    to_hz,
                    rms,
                })
                .collect()
        },
    }
}

/// The irregularity sample: long enough for the whole run plus the vehicle's length, and at
/// least 2 km so that the spectrum's longest wavelengths fit the periodic sample.
fn irregularity(
    spec: &IrregularitySpec,
    spectrum: &Spectrum,
    speed: f64,
    duration: f64,
    start_m: f64,
    seed: u64,
) -> Result<crate::excitation::profile::RailIrregularity, Error> {
    let length = (start_m.abs() + speed * duration + 100.0).max(2000.0);
    let grid = synthesise(
        &spectrum.clone().with_scale(spec.scale),
        length,
        spec.dx_m,
        seed,
    )?;
    Ok(grid.to_rail_irregularity())
}

/// The rail-roughness sample: ISO 3095 levels bridged to the geometry spectrum at its shortest
/// wavelength (when there is one: a measured profile has none), on a grid of a quarter of the
/// shortest roughness wavelength, `length_m` long, with a seed of its own derived from `seed`.
/// Shared by `simulate` cases and route conditions.
pub(crate) fn rail_roughness(
    spec: &RailRoughnessSpec,
    geometry: Option<&Spectrum>,
    length_m: f64,
    seed: u64,
    contact_half_length_m: f64,
) -> Result<crate::excitation::profile::RailIrregularity, Error> {
    use crate::excitation::spectra::Component;
    let bridge = geometry.and_then(|geometry| {
        let lam = geometry.band.min_m;
        let f = 1.0 / lam;
        (lam >= 0.4).then(|| {
            let s = geometry.scale * geometry.scale;
            let per_rail = geometry.component(Component::Vertical).model.psd(f)
                + 0.25 * geometry.component(Component::CrossLevel).model.psd(f);
            (lam, s * per_rail)
        })
    });
    let r = crate::excitation::roughness::rail_roughness(
        spec.offset_db,
        spec.min_wavelength_m,
        bridge,
        Some(contact_half_length_m),
    );
    let grid = synthesise(
        &r,
        length_m,
        spec.min_wavelength_m / 4.0,
        seed ^ 0x5EED_0F2A_11AA_u64,
    )?;
    Ok(grid.to_rail_irregularity())
}

/// Semi-length of the wheel–rail contact patch in the rolling direction at the static wheel
/// load (the vehicle's whole mass with `payload_kg` over eight wheels), m: the patch length of
/// the roughness contact filter.
pub(crate) fn contact_half_length_m(vehicle: &VehicleSpec, payload_kg: f64) -> Result<f64, Error> {
    let m = vehicle.car_body.mass_kg
        + payload_kg
        + 2.0 * vehicle.bogie_frame.mass_kg
        + 4.0 * vehicle.wheelset.mass_kg
        + 8.0 * vehicle.axle_box.mass_kg;
    let load = m * crate::bearing::geometry::G / 8.0;
    let contact = crate::dynamics::creep::WheelRailContactModel::for_vehicle(vehicle)?;
    Ok(contact.semi_axes(load).0)
}

/// Run a `model: vehicle` case.
pub fn run_vehicle_case(
    inp: VehicleCaseInputs,
    progress: impl FnMut(f64),
) -> Result<VehicleCaseResult, Error> {
    let case = inp.case;
    let speed = case.speed_kmh / 3.6;
    let rail = rail_input(&inp, speed)?;
    let wheels = wheel_profiles(&inp);
    let curve = match &case.curve {
        Some(c) => Curve::new(
            c.radius_m,
            c.cant_mm / 1000.0,
            inp.vehicle.wheel_rail.contact_spacing_m,
        ),
        None => Curve::STRAIGHT,
    };
    // Channel layout is known before the run (names do not depend on the state).
    let names = super::coupled::channel_names_for(inp.bearing);
    let z = crate::bearing::BearingGeometry::from_spec(inp.bearing).z;
    let rows = row_first_roller_channels(&names, z)?;
    let mut record = inp.record.clone();
    for name in [
        SPECTRUM_ROLLER_CHANNEL,
        SPECTRUM_ACCELERATION_CHANNEL,
        SPECTRUM_RADIAL_FORCE_CHANNEL,
    ] {
        record.push(index_of(&names, name)?);
    }
    let mut stats = Statistics::new(names.len(), 0.0);
    let mut rec = Recorder::new(record);
    let mut alt = RowAlternation {
        row1: vec![0; rows.len()],
        row2: vec![0; rows.len()],
        rows,
        z,
        samples: 0,
    };
    let info = {
        let mut obs: [&mut dyn Observer; 3] = [&mut stats, &mut rec, &mut alt];
        run_vehicle(
            VehicleRun {
                vehicle: inp.vehicle,
                track: inp.track,
                bearing: inp.bearing,
                speed_m_s: speed,
                duration_s: inp.duration_s,
                settle_s: case.settle_s,
                start_m: case.start_m,
                time_step_s: case.time_step_s,
                creep_dampers: case.integrator.creep_dampers,
                output_rate_hz: case.output.rate_hz,
                curve,
                payload_kg: case.payload_kg,
                rail: Box::new(rail),
                wheels,
            },
            &mut obs,
            progress,
        )?
    };
    debug_assert_eq!(info.channel_names, names);
    let summary = BearingSummaries::new(&stats.channels, &names, &alt, z)?;
    let wheel_forces = wheel_force_summaries(&stats.channels, &names)?;
    let nrec = rec.data.len();
    let rate = info.output_rate_hz;
    let roller_load_spectrum = spectrum(SPECTRUM_ROLLER_CHANNEL, &rec.data[nrec - 3], rate);
    let axlebox_lateral_acceleration_spectrum =
        spectrum(SPECTRUM_ACCELERATION_CHANNEL, &rec.data[nrec - 2], rate);
    let bearing_radial_force_spectrum =
        spectrum(SPECTRUM_RADIAL_FORCE_CHANNEL, &rec.data[nrec - 1], rate);
    // Drop the spectrum channels unless they were asked for.
    rec.selected.truncate(inp.record.len());
    rec.data.truncate(inp.record.len());
    Ok(VehicleCaseResult {
        stats: stats.channels,
        recorder: rec,
        peak_outer_contact_load_n: summary.peaks,
        max_outer_contact_load_by_position: summary.by_position,
        bearing_forces: summary.forces,
        most_loaded_row: summary.row_shares,
        roller_load_spectrum,
        axlebox_lateral_acceleration_spectrum,
        bearing_radial_force_spectrum,
        wheel_forces,
        uncompensated_acceleration_m_s2: curve.uncompensated_acceleration(speed),
        info,
    })
}

/// The step check of a finished run (`full`, from the same `inp`): the case again at half the
/// step, sampled at the run's own instants (the rate it actually used, 1/(d Δt), is every 2d
/// half steps), and the Richardson estimate of the run's error with the order of its creep
/// step ([`super::step_error`]).
pub fn step_check(
    inp: VehicleCaseInputs,
    full: &VehicleCaseResult,
    progress: impl FnMut(f64),
) -> Result<super::step_error::StepError, Error> {
    let dt = full.info.run.time_step_s;
    let mut half = CaseSpec {
        time_step_s: Some(dt / 2.0),
        ..inp.case.clone()
    };
    half.output.rate_hz = full.info.output_rate_hz;
    let order = match inp.case.integrator.creep_dampers {
        CreepDampers::BackwardEuler => 1,
        CreepDampers::Exponential | CreepDampers::Explicit => 2,
    };
    let h = run_vehicle_case(
        VehicleCaseInputs {
            case: &half,
            record: Vec::new(),
            ..inp
        },
        progress,
    )?;
    if h.info.output_rate_hz != full.info.output_rate_hz {
        return Err(Error::Other(format!(
            "the step check sampled at {} Hz, the run at {} Hz: not the same instants",
            h.info.output_rate_hz, full.info.output_rate_hz
        )));
    }
    let names = &full.info.channel_names;
    Ok(super::step_error::step_error(
        names,
        &full.stats,
        &h.stats,
        (dt, dt / 2.0),
        order,
    ))
}

/// The rail input of a case: its random irregularity, short-wave roughness and dipped joints.
fn rail_input(inp: &VehicleCaseInputs, speed: f64) -> Result<RailInput, Error> {
    let case = inp.case;
    let dips = case
        .excitation
        .dipped_joints
        .iter()
        .map(|d| d.build())
        .collect::<crate::Result<Vec<_>>>()?;
    let irr = match (&case.excitation.track_irregularity, &inp.spectrum) {
        (Some(s), Some(sp)) => Some(irregularity(
            s,
            sp,
            speed,
            inp.duration_s,
            case.start_m,
            inp.seed,
        )?),
        (Some(_), None) => {
            return Err(Error::Other(
                "track_irregularity given but no spectrum loaded".into(),
            ))
        }
        _ => None,
    };
    let roughness = match (&case.excitation.track_irregularity, &inp.spectrum) {
        (Some(s), Some(sp)) => match &s.rail_roughness {
            Some(r) => Some(rail_roughness(
                r,
                Some(sp),
                (case.start_m.abs() + speed * inp.duration_s + 100.0).max(500.0),
                inp.seed,
                contact_half_length_m(inp.vehicle, case.payload_kg)?,
            )?),
            None => None,
        },
        _ => None,
    };
    Ok(RailInput {
        irregularity: irr.map(std::sync::Arc::new),
        roughness: roughness.map(std::sync::Arc::new),
        defects: TrackDefects::new(dips),
    })
}

/// The four wheelsets' wheel profiles: round, the case's polygon on one or both wheels, or
/// measured harmonics (plus the case's polygon where it applies).
fn wheel_profiles(inp: &VehicleCaseInputs) -> Vec<Box<dyn WheelProfile>> {
    let ex = &inp.case.excitation;
    let radius = inp.vehicle.wheelset.wheel_diameter_m / 2.0;
    let harmonics: Vec<Harmonic> = ex
        .wheel_polygon
        .iter()
        .copied()
        .map(Harmonic::from)
        .collect();
    (1..=4u32)
        .map(|w| {
            let on = ex.polygon_wheelsets.is_empty() || ex.polygon_wheelsets.contains(&w);
            if inp.measured_wheels.iter().any(|m| m.wheelset == w) {
                return Box::new(measured_wheelset(inp, w, on, radius, &harmonics))
                    as Box<dyn WheelProfile>;
            }
            let polygon = WheelPolygon::new(radius, harmonics.clone());
            match (on && !harmonics.is_empty(), ex.polygon_side) {
                (false, _) => Box::new(RoundWheel) as Box<dyn WheelProfile>,
                (true, PolygonSide::Both) => Box::new(polygon),
                (true, PolygonSide::Left) => Box::new(OneWheel { polygon, wheel: 0 }),
                (true, PolygonSide::Right) => Box::new(OneWheel { polygon, wheel: 1 }),
            }
        })
        .collect()
}

/// Wheelset `w` with measured wheels: per side the measured harmonics, plus the case's polygon
/// when it is `on` this wheelset and side.
fn measured_wheelset(
    inp: &VehicleCaseInputs,
    w: u32,
    on: bool,
    radius: f64,
    harmonics: &[Harmonic],
) -> TwoWheels {
    use crate::excitation::measured_wheel::WheelSide;
    let side = |k: usize, s: WheelSide| {
        let poly_here = on
            && match inp.case.excitation.polygon_side {
                PolygonSide::Both => true,
                PolygonSide::Left => k == 0,
                PolygonSide::Right => k == 1,
            };
        let mut h: Vec<Harmonic> = if poly_here {
            harmonics.to_vec()
        } else {
            Vec::new()
        };
        h.extend(
            inp.measured_wheels
                .iter()
                .filter(|m| m.wheelset == w && m.side == s)
                .flat_map(|m| m.harmonics.iter().copied().map(Harmonic::from)),
        );
        WheelPolygon::new(radius, h)
    };
    TwoWheels([side(0, WheelSide::Left), side(1, WheelSide::Right)])
}

/// Per bearing, the channel indices of roller 0's outer load in row 1 and row 2 (the
/// per-roller channels of a row are consecutive, see `coupled::channels`).
fn row_first_roller_channels(names: &[String], z: usize) -> Result<Vec<(usize, usize)>, Error> {
    let mut rows = Vec::new();
    for b in bearing_names() {
        let a = index_of(names, &format!("{b}_row1_roller0_outer_load_n"))?;
        let c = index_of(names, &format!("{b}_row2_roller0_outer_load_n"))?;
        debug_assert_eq!(
            names[a + z - 1],
            format!("{b}_row1_roller{}_outer_load_n", z - 1)
        );
        rows.push((a, c));
    }
    Ok(rows)
}

/// The per-bearing summaries of a vehicle case, from the channel statistics.
struct BearingSummaries {
    peaks: Vec<BearingRowValue>,
    by_position: Vec<PositionValue>,
    forces: Vec<BearingForces>,
    row_shares: Vec<RowShare>,
}

impl BearingSummaries {
    fn new(
        st: &[ChannelStats],
        names: &[String],
        alt: &RowAlternation,
        z: usize,
    ) -> Result<Self, Error> {
        let get = |name: &str| -> Result<&ChannelStats, Error> { Ok(&st[index_of(names, name)?]) };
        let mut out = BearingSummaries {
            peaks: Vec::new(),
            by_position: Vec::new(),
            forces: Vec::new(),
            row_shares: Vec::new(),
        };
        let mut positions: Vec<i64> = (0..z)
            .map(|j| crate::bearing::position_of_roller(j, z))
            .collect();
        positions.sort_unstable();
        for (k, b) in bearing_names().into_iter().enumerate() {
            for row in 1..=2u32 {
                out.peaks.push(BearingRowValue {
                    bearing: b.clone(),
                    row,
                    value: get(&format!("{b}_row{row}_max_outer_load_n"))?.max,
                });
                for &p in &positions {
                    out.by_position.push(PositionValue {
                        bearing: b.clone(),
                        row,
                        position: p,
                        value: get(&format!("{b}_row{row}_pos{p}_outer_load_n"))?.max,
                    });
                }
            }
            let r = get(&format!("{b}_radial_force_n"))?;
            let a = get(&format!("{b}_axial_force_n"))?;
            out.forces.push(BearingForces {
                bearing: b.clone(),
                radial_mean_n: r.mean,
                radial_max_n: r.max,
                axial_mean_n: a.mean,
                axial_min_n: a.min,
                axial_max_n: a.max,
            });
            let n = alt.samples.max(1) as f64;
            out.row_shares.push(RowShare {
                bearing: b,
                row1_share: alt.row1[k] as f64 / n,
                row2_share: alt.row2[k] as f64 / n,
            });
        }
        Ok(out)
    }
}

/// Per wheel, the peak, minimum and mean normal force and the lateral force.
fn wheel_force_summaries(
    st: &[ChannelStats],
    names: &[String],
) -> Result<Vec<WheelForceSummary>, Error> {
    let get = |name: &str| -> Result<&ChannelStats, Error> { Ok(&st[index_of(names, name)?]) };
    let mut out = Vec::new();
    for w in 1..=4 {
        for s in ["left", "right"] {
            let nf = get(&format!("wheel{w}_{s}_normal_force_n"))?;
            let lf = get(&format!("wheel{w}_{s}_lateral_force_n"))?;
            out.push(WheelForceSummary {
                wheel: format!("wheel{w}_{s}"),
                normal_peak_n: nf.max,
                normal_min_n: nf.min,
                normal_mean_n: nf.mean,
                lateral_mean_n: lf.mean,
                lateral_peak_abs_n: lf.max.abs().max(lf.min.abs()),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_paper_vehicles_contact_patch_sets_the_roughness_filter() {
        // Hertz at the static wheel load (≈ 55 kN empty): a ≈ 6–7 mm in the rolling direction
        // for a 0.46 m wheel on a CHN60 head (the usual 12–14 mm patch length of a high-speed
        // wheel); with 10 t of payload the patch grows as N^(1/3).
        let v = crate::config::load::<crate::config::VehicleSpec>("vehicle", "crh-paper")
            .unwrap()
            .value;
        let a0 = super::contact_half_length_m(&v, 0.0).unwrap();
        let a1 = super::contact_half_length_m(&v, 10_000.0).unwrap();
        eprintln!(
            "contact semi-length: {:.3} mm empty, {:.3} mm with 10 t",
            a0 * 1e3,
            a1 * 1e3
        );
        assert!((5e-3..8e-3).contains(&a0), "{a0}");
        assert!(a1 > a0 && a1 < a0 * 1.1, "{a1}");
    }
}
