//! Route assessment: a route profile becomes weighted simulation conditions ([`expand`]); each
//! condition is simulated with streaming observers ([`condition`]), cached on disk by its content
//! hash ([`cache`]), run in parallel ([`execute`]); the results are summed into the life report
//! ([`aggregate`]).
//!
//! Every check of the inputs happens in [`load`] and [`expand::expand`], before any simulation.

pub mod aggregate;
pub mod cache;
pub mod condition;
pub mod execute;
pub mod expand;
pub mod merge;
pub mod rail_samples;
pub mod shard;
pub mod signoff;
pub mod sweep;
pub mod uncertain;

use crate::config::{self, BearingSpec, Loaded, RouteSpec, TrackSpec, VehicleSpec};
use crate::error::{Error, InputError};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

pub use crate::provenance::{hex, sha256_hex, MODEL_REVISION, TOOL_VERSION};

/// A file a segment refers to (measured profile or spectrum CSV), read once.
#[derive(Debug, Clone)]
pub struct ReferencedFile {
    pub path: PathBuf,
    pub sha256: String,
}

/// A route file with its components loaded and every referenced file checked.
#[derive(Debug, Clone)]
pub struct RouteInputs {
    pub route: Loaded<RouteSpec>,
    pub vehicle: Loaded<VehicleSpec>,
    pub bearing: Loaded<BearingSpec>,
    pub track: Loaded<TrackSpec>,
    /// Per segment: the measured file or spectrum CSV, when it uses one.
    pub segment_files: Vec<Option<ReferencedFile>>,
    /// SHA-256 over every input file's bytes and the tool version.
    pub input_digest: String,
    /// SHA-256 over what the files *mean*: the canonical JSON of the parsed route, vehicle,
    /// bearing and track, the referenced CSV files' digests, the tool version and the model
    /// revision. Unchanged by comments, formatting, key order or `250` vs `250.0`; `merge`
    /// compares it, so a comment edit between `conditions` and `merge` is not a stale result.
    pub content_digest: String,
    /// Measured wheels (route `wheels.measured_file`, or `plan --from-measured`).
    pub measured_wheels: Option<MeasuredWheelsInput>,
}

/// Measured wheels of a route: every wheel's harmonics (model convention) from the file.
#[derive(Debug, Clone)]
pub struct MeasuredWheelsInput {
    pub path: PathBuf,
    pub sha256: String,
    pub wheels: Vec<crate::excitation::measured_wheel::WheelHarmonics>,
    /// The wheels' mileage since reprofiling when measured (`@km_since_reprofiling`, default 0):
    /// the growth law continues from there.
    pub km_since_reprofiling: f64,
    /// Grow the measured state with the growth law over the reprofiling cycle (interval
    /// sweeps); `false`: the measured state alone (`run`).
    pub grow: bool,
    /// What the dynamics leaves out of or changes in the measurement
    /// ([`crate::excitation::measured_wheel::MeasuredWheels::dynamics_warnings`]).
    pub warnings: Vec<String>,
    /// The route's own `wheels.measured_file` that this file (`plan --from-measured`) replaces.
    pub replaces: Option<PathBuf>,
}

/// Something in a route's inputs that is legal but probably not what its author meant: printed
/// as a warning by the commands that assess the route and kept in the report's validity notes.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteWarning {
    /// Short key of the report's validity note.
    pub topic: &'static str,
    /// `file:line:column: ` of the input it is about (empty when there is no place in a file).
    pub at: String,
    pub text: String,
}

/// The warnings of a route's inputs (see [`RouteWarning`]).
pub fn warnings(inputs: &RouteInputs) -> Vec<RouteWarning> {
    let mut out = Vec::new();
    let w = &inputs.route.value.wheels;
    if w.polygon.is_empty() {
        let stays = if inputs.measured_wheels.is_some() {
            "stay as measured"
        } else {
            "stay round"
        };
        out.push(RouteWarning {
            topic: "reprofiling_interval",
            at: location(&inputs.route, "wheels.reprofiling_interval_km"),
            text: format!(
                "`wheels.reprofiling_interval_km` ({} km) changes no load: the route has no \
                 `wheels.polygon` growth, so the wheels {stays} at every mileage and only the \
                 figures per interval (damage per reprofiling) scale with it; a `plan` sweep finds \
                 every interval alike. Add `wheels.polygon` for a polygon that grows between \
                 reprofilings.",
                w.reprofiling_interval_km
            ),
        });
    }
    if let Some(m) = &inputs.measured_wheels {
        if let Some(old) = &m.replaces {
            out.push(RouteWarning {
                topic: "measured_wheels_replaced",
                at: location(&inputs.route, "wheels.measured_file"),
                text: format!(
                    "--from-measured {} replaces the route's `wheels.measured_file` ({}); the \
                     route's file is not used",
                    file_name(&m.path),
                    file_name(old)
                ),
            });
        }
        for text in &m.warnings {
            out.push(RouteWarning {
                topic: "measured_wheels_dynamics",
                at: String::new(),
                text: text.clone(),
            });
        }
    }
    out
}

/// The file name of `p` (reports do not depend on where the command ran).
fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into())
}

/// Print the warnings of a route's inputs to stderr, one `warning:` line each.
pub fn print_warnings(inputs: &RouteInputs) {
    for w in warnings(inputs) {
        eprintln!("warning: {}{}", w.at, w.text);
    }
}

/// `file:line:column: ` of a field of a loaded file (just `file: ` when it cannot be located).
fn location<T>(loaded: &Loaded<T>, field: &str) -> String {
    let path = loaded.source.display_path();
    match config::yaml::Locator::new(&loaded.text).locate(field) {
        Some((l, c)) => format!("{}:{l}:{c}: ", path.display()),
        None => format!("{}: ", path.display()),
    }
}

/// Read a measured wheel file for a route on a vehicle with wheels of `diameter_mm` (used when
/// the file has no `@wheel_diameter_mm`, and compared with it when it has one); every one of
/// the eight wheels must be in it.
pub fn read_measured_wheels(
    path: &std::path::Path,
    diameter_mm: Option<f64>,
) -> Result<MeasuredWheelsInput, Error> {
    let m = crate::excitation::measured_wheel::read(path, diameter_mm)?;
    let missing = m.missing_wheels();
    if !missing.is_empty() {
        return Err(InputError::new(format!(
            "a route needs all eight wheels of the car; the file lacks {} (it has {})",
            missing.join(", "),
            m.wheels
                .iter()
                .map(|w| w.position.id())
                .collect::<Vec<_>>()
                .join(", ")
        ))
        .in_file(path)
        .into());
    }
    Ok(MeasuredWheelsInput {
        path: path.to_path_buf(),
        sha256: m.sha256.clone(),
        wheels: m.harmonics(),
        km_since_reprofiling: m.km_since_reprofiling.unwrap_or(0.0),
        grow: false,
        warnings: m.dynamics_warnings(diameter_mm),
        replaces: None,
    })
}

/// The route's inputs with the measured wheels of `path` (`plan --from-measured`; relative to
/// the working directory), replacing any of the route file's; the digests cover the file.
pub fn with_measured_wheels(
    inputs: &RouteInputs,
    path: &std::path::Path,
) -> Result<RouteInputs, Error> {
    let d = inputs.vehicle.value.wheelset.wheel_diameter_m * 1000.0;
    let mut m = read_measured_wheels(path, Some(d)).map_err(|e| from_measured_error(e, path))?;
    m.replaces = inputs.measured_wheels.as_ref().map(|old| old.path.clone());
    let mut i = inputs.clone();
    let extend =
        |digest: &str| sha256_hex(format!("{digest}\nmeasured wheels {}", m.sha256).as_bytes());
    i.input_digest = extend(&i.input_digest);
    i.content_digest = extend(&i.content_digest);
    i.measured_wheels = Some(m);
    Ok(i)
}

/// An error reading the `--from-measured` file: located at the flag when it is about the file
/// as a whole (see [`at_reference`]).
fn from_measured_error(e: Error, path: &std::path::Path) -> Error {
    let flag = |message: String| {
        InputError::new(message)
            .field("--from-measured")
            .value(path.display())
    };
    match e {
        Error::Io { source, .. } => flag(format!("cannot read the file: {source}")).into(),
        Error::Input(v) => Error::Input(
            v.into_iter()
                .map(|x| {
                    if x.line.is_none() && x.field.is_none() {
                        flag(x.message)
                    } else {
                        x
                    }
                })
                .collect(),
        ),
        other => other,
    }
}

/// Operating viscosities the tool accepts, mm²/s: beyond them the oil's two reference values
/// were extrapolated far outside any oil (the Walther law overflows).
const VISCOSITY_RANGE_MM2_S: (f64, f64) = (0.5, 1e6);

/// The oil of a route's lubrication checked before any simulation: its viscosity at the
/// operating temperature within [`VISCOSITY_RANGE_MM2_S`], and κ ≥ 0.1 (ISO 281's a_ISO range)
/// at every segment's speed.
fn lubrication_errors(route: &Loaded<RouteSpec>, v: &VehicleSpec, b: &BearingSpec) -> Vec<Error> {
    use crate::life::lubrication::{rated_viscosity, viscosity_at};
    let r = &route.value;
    let Some(oil) = r.lubrication.as_ref().and_then(|l| l.oil()) else {
        return Vec::new();
    };
    let nu = viscosity_at(oil.nu40_mm2_s, oil.nu100_mm2_s, oil.temperature_c);
    let (lo, hi) = VISCOSITY_RANGE_MM2_S;
    if !(nu >= lo && nu <= hi) {
        return vec![config::field_error(
            route,
            "lubrication.temperature_c",
            oil.temperature_c,
            format!(
                "the oil's viscosity at this temperature comes out as {} mm²/s from nu40_mm2_s \
                 and nu100_mm2_s, outside {lo}–{hi} mm²/s",
                crate::render::num_exact(nu)
            ),
        )];
    }
    let d_pw_mm = crate::bearing::BearingGeometry::from_spec(b).pitch_diameter * 1e3;
    let wheel = v.wheelset.wheel_diameter_m;
    r.segments
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let n_rpm = s.speed_kmh / 3.6 / (std::f64::consts::PI * wheel) * 60.0;
            let kappa = nu / rated_viscosity(n_rpm, d_pw_mm);
            (kappa < 0.1).then(|| {
                config::field_error(
                    route,
                    &format!("segments[{i}].speed_kmh"),
                    s.speed_kmh,
                    format!(
                        "with the route's oil (ν = {} mm²/s at {} °C) κ = {} at {:.0} r/min, below \
                         0.1, outside ISO 281's a_ISO range: a thicker oil or a lower temperature",
                        crate::render::num(nu),
                        oil.temperature_c,
                        crate::render::num(kappa),
                        n_rpm
                    ),
                )
            })
        })
        .collect()
}

fn looks_like_path(s: &str) -> bool {
    s.ends_with(".csv") || s.contains(['/', '\\'])
}

/// Load a route by built-in name or path, its components, and check every referenced file.
/// All problems that can be found without simulating are reported here (exit code 2).
pub fn load(name_or_path: &str) -> Result<RouteInputs, Error> {
    load_loaded(config::load::<RouteSpec>("route", name_or_path)?)
}

/// [`load`] for a route file already read and validated (e.g. a YAML text given to the Python
/// package): its components and referenced files, checked as [`load`] does.
pub fn load_loaded(route: config::Loaded<RouteSpec>) -> Result<RouteInputs, Error> {
    let r = &route.value;
    let mut errors: Vec<InputError> = Vec::new();
    let comp = |name: &str| config::resolve_relative(name, &route.source);
    let vehicle = config::load::<VehicleSpec>("vehicle", &comp(&r.vehicle))
        .map_err(|e| prefix(e, &route, "vehicle", &r.vehicle));
    let bearing = config::load::<BearingSpec>("bearing", &comp(&r.bearing))
        .map_err(|e| prefix(e, &route, "bearing", &r.bearing));
    let track = config::load::<TrackSpec>("track", &comp(&r.track))
        .map_err(|e| prefix(e, &route, "track", &r.track));
    let mut segment_files = Vec::with_capacity(r.segments.len());
    for (i, s) in r.segments.iter().enumerate() {
        let irr = &s.irregularity;
        let (field, reference) = match (&irr.measured_file, &irr.spectrum) {
            (Some(m), _) => ("measured_file", m.clone()),
            (None, Some(sp)) if looks_like_path(sp) => ("spectrum", sp.clone()),
            _ => {
                segment_files.push(None);
                continue;
            }
        };
        let field = format!("segments[{i}].irregularity.{field}");
        let path = config::resolve_data_path(&reference, &route.source);
        match crate::input::read_bytes(&path, crate::input::MAX_CSV_BYTES) {
            Ok(bytes) => {
                // Parse now so that a bad file fails before any simulation.
                let check = if irr.measured_file.is_some() {
                    crate::excitation::measured::import(&path, Default::default()).and_then(|m| {
                        let d = &m.distance_m;
                        let span = d[d.len() - 1] - d[0];
                        let sim = &r.simulation;
                        let need = s.speed_kmh / 3.6 * (sim.settle_s + sim.window_s)
                            + condition::MEASURED_MARGIN_M;
                        if span < need {
                            Err(config::field_error(
                                &route,
                                &field,
                                &reference,
                                format!(
                                    "the profile covers {span:.1} m; the window at {} km/h needs {need:.1} m",
                                    s.speed_kmh
                                ),
                            ))
                        } else {
                            Ok(())
                        }
                    })
                } else {
                    crate::excitation::Spectrum::from_csv(&path).map(|_| ())
                };
                if let Err(e) = check {
                    absorb(&mut errors, e);
                }
                segment_files.push(Some(ReferencedFile {
                    path,
                    sha256: sha256_hex(&bytes),
                }));
            }
            Err(e) => {
                absorb(
                    &mut errors,
                    config::field_error(
                        &route,
                        &field,
                        &reference,
                        format!(
                            "cannot read {}: {}",
                            path.display(),
                            match &e {
                                Error::Io { source, .. } => source.to_string(),
                                Error::Input(v) if !v.is_empty() => v[0].message.clone(),
                                other => other.to_string(),
                            }
                        ),
                    ),
                );
                segment_files.push(None);
            }
        }
    }
    if let Ok(v) = &vehicle {
        for e in curving_errors(&route, &v.value) {
            absorb(&mut errors, e);
        }
    }
    if let (Ok(v), Ok(b)) = (&vehicle, &bearing) {
        for e in lubrication_errors(&route, &v.value, &b.value) {
            absorb(&mut errors, e);
        }
    }
    let mut measured_wheels = None;
    if let Some(m) = &r.wheels.measured_file {
        let path = config::resolve_data_path(m, &route.source);
        let d = vehicle
            .as_ref()
            .ok()
            .map(|v| v.value.wheelset.wheel_diameter_m * 1000.0);
        match read_measured_wheels(&path, d) {
            Ok(w) => measured_wheels = Some(w),
            Err(e) => absorb(
                &mut errors,
                at_reference(e, &route, "wheels.measured_file", m),
            ),
        }
    }
    let (vehicle, bearing, track) = match (vehicle, bearing, track) {
        (Ok(v), Ok(b), Ok(t)) if errors.is_empty() => (v, b, t),
        (v, b, t) => {
            for e in [v.err(), b.err(), t.err()].into_iter().flatten() {
                absorb(&mut errors, e);
            }
            return Err(Error::Input(errors));
        }
    };
    let mut h = Sha256::new();
    h.update(format!("axlelife {TOOL_VERSION} model {MODEL_REVISION}\n").as_bytes());
    for t in [&route.text, &vehicle.text, &bearing.text, &track.text] {
        h.update((t.len() as u64).to_le_bytes());
        h.update(t.as_bytes());
    }
    for f in segment_files.iter().flatten() {
        h.update(f.sha256.as_bytes());
    }
    if let Some(m) = &measured_wheels {
        h.update(m.sha256.as_bytes());
    }
    let input_digest = hex(&h.finalize());
    let mut h = Sha256::new();
    h.update(format!("axlelife {TOOL_VERSION} model {MODEL_REVISION}\n").as_bytes());
    for json in [
        serde_json::to_string(&route.value),
        serde_json::to_string(&vehicle.value),
        serde_json::to_string(&bearing.value),
        serde_json::to_string(&track.value),
    ] {
        let json = json.map_err(|e| Error::Other(format!("canonical JSON of an input: {e}")))?;
        h.update((json.len() as u64).to_le_bytes());
        h.update(json.as_bytes());
    }
    for f in segment_files.iter().flatten() {
        h.update(f.sha256.as_bytes());
    }
    if let Some(m) = &measured_wheels {
        h.update(m.sha256.as_bytes());
    }
    let content_digest = hex(&h.finalize());
    Ok(RouteInputs {
        route,
        vehicle,
        bearing,
        track,
        segment_files,
        input_digest,
        content_digest,
        measured_wheels,
    })
}

fn absorb(errors: &mut Vec<InputError>, e: Error) {
    match e {
        Error::Input(v) => errors.extend(v),
        other => errors.push(InputError::new(other.to_string())),
    }
}

/// Largest uncompensated lateral acceleration a vehicle can take in steady curving, m/s²: the
/// quasi-static overturning limit g·(s/2)/h (s the contact spacing, h the car body's centre of
/// gravity above the rail head), where the inner wheels unload completely (ΔQ/Q = a·h/(g·s/2)
/// reaches 1), and at most 0.8·g, the net lateral-to-vertical force ratio ΣY/ΣQ = a/g beyond
/// which the flanges climb (the Y/Q ≤ 0.8 derailment criterion of EN 14363). Beyond it the
/// coupled model's static equilibrium has no solution, so it is refused before simulating.
pub fn max_uncompensated_acceleration(v: &VehicleSpec) -> f64 {
    use crate::bearing::geometry::G;
    let overturn = G * 0.5 * v.wheel_rail.contact_spacing_m / v.geometry.car_body_cg_height_m;
    overturn.min(0.8 * G)
}

/// Uncompensated lateral acceleration of a steady curve, m/s² (the track-plane component of
/// the centripetal acceleration minus the cant's share of gravity; negative: cant excess).
pub fn uncompensated_acceleration(speed_kmh: f64, radius_m: f64, cant_mm: f64, rail_m: f64) -> f64 {
    use crate::bearing::geometry::G;
    let v = speed_kmh / 3.6;
    let phi = (cant_mm * 1e-3 / rail_m).clamp(-1.0, 1.0).asin();
    v * v / radius_m.abs() * phi.cos() - G * phi.sin()
}

/// Segments whose curve cannot be run at their speed (see [`max_uncompensated_acceleration`]),
/// each reported at the segment's `speed_kmh`.
fn curving_errors(route: &Loaded<RouteSpec>, v: &VehicleSpec) -> Vec<Error> {
    let limit = max_uncompensated_acceleration(v);
    let rail = v.wheel_rail.contact_spacing_m;
    let mut out = Vec::new();
    if !(limit.is_finite() && limit > 0.0 && rail > 0.0) {
        return out;
    }
    for (i, s) in route.value.segments.iter().enumerate() {
        let Some(r) = s.curve_radius_m else { continue };
        let cant = s.cant_mm.unwrap_or(0.0);
        let a = uncompensated_acceleration(s.speed_kmh, r, cant, rail);
        if a.abs() > limit {
            let v_max = {
                // Speed at which |a| reaches the limit (cant deficiency side).
                use crate::bearing::geometry::G;
                let phi = (cant * 1e-3 / rail).clamp(-1.0, 1.0).asin();
                ((limit + G * phi.sin()) * r.abs() / phi.cos())
                    .max(0.0)
                    .sqrt()
                    * 3.6
            };
            out.push(config::field_error(
                route,
                &format!("segments[{i}].speed_kmh"),
                crate::render::num_exact(s.speed_kmh),
                format!(
                    "uncompensated lateral acceleration {a:.2} m/s² in the {r} m curve with {cant} \
                     mm cant is beyond what the wheel–rail contact can carry ({limit:.2} m/s² for \
                     this vehicle: the inner wheels lift off, ΔQ/Q = 1, or the flanges climb, \
                     Y/Q > 0.8); there is no steady curving equilibrium. At most {v_max:.0} km/h \
                     in this curve, or a larger radius or more cant",
                ),
            ));
        }
    }
    out
}

/// A component that failed to load: say which route field referred to it.
fn prefix(e: Error, route: &Loaded<RouteSpec>, field: &str, value: &str) -> Error {
    match e {
        Error::Input(v) if v.iter().all(|x| x.file.is_none()) => {
            let msg = v
                .iter()
                .map(|x| x.message.clone())
                .collect::<Vec<_>>()
                .join("; ");
            config::field_error(route, field, value, msg)
        }
        other => at_reference(other, route, field, value),
    }
}

/// An error reading the file that `field` (= `value`) of `loaded` names, located at that field
/// when it is about the file as a whole (it cannot be opened or read, is a directory, FIFO or
/// device, is too large): the field is what the user has to change. Errors inside the file
/// (with a line) keep their own location.
pub fn at_reference<T>(e: Error, loaded: &Loaded<T>, field: &str, value: &str) -> Error {
    let whole_file = |x: &InputError| x.line.is_none() && x.field.is_none();
    match e {
        Error::Io { path, source } => config::field_error(
            loaded,
            field,
            value,
            format!("cannot read {}: {source}", path.display()),
        ),
        Error::Input(v) if v.iter().any(whole_file) => Error::Input(
            v.into_iter()
                .map(|x| {
                    if !whole_file(&x) {
                        return x;
                    }
                    let what = x
                        .file
                        .as_ref()
                        .map_or_else(String::new, |f| format!("{} ", f.display()));
                    match config::field_error(loaded, field, value, format!("{what}{}", x.message))
                    {
                        Error::Input(mut located) if located.len() == 1 => located.remove(0),
                        _ => x,
                    }
                })
                .collect(),
        ),
        other => other,
    }
}
