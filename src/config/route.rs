//! Route profile (`profiles/routes/*.yaml`): the components, the service (annual km, design
//! life), the passenger load states, the wheels (reprofiling interval, polygon growth, flats),
//! the simulation window and the segments of the line. See `route::expand` for how a route
//! becomes weighted simulation conditions.
//!
//! Checks that need the file system or the spectrum library (an unknown spectrum name, a missing
//! measured file) are made by [`RouteSpec::validate`] too, so that every problem of the file is
//! reported at once and before any simulation starts.

use super::excitation::{
    DipShape, FlatShape, GrowthOrderSpec, RailDipSpec, RailSide, WheelFlatSpec,
};
use super::validate::{Validate, Validator};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RouteSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Built-in vehicle name or path (relative to this file).
    pub vehicle: String,
    /// Built-in bearing name or path (relative to this file).
    pub bearing: String,
    /// Built-in track name or path (relative to this file).
    pub track: String,
    /// Route-level seed: every condition's seed is derived from it and the condition's content.
    #[serde(default = "default_seed")]
    pub seed: u64,
    pub service: ServiceSpec,
    /// Reliability of the modified life L_nm, % (a1 of ISO 281:2007), 90–99.95.
    #[serde(default = "default_reliability")]
    pub reliability_pct: f64,
    /// Lubrication for a_ISO (ISO 281); without it a_ISO = 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lubrication: Option<LubricationSpec>,
    /// Passenger load states with their shares of the mileage (shares are normalised).
    pub load_states: Vec<LoadStateSpec>,
    pub wheels: WheelsSpec,
    #[serde(default)]
    pub simulation: SimulationSpec,
    pub segments: Vec<SegmentSpec>,
    /// Maintenance costs and the wheel diameter budget for `plan`'s cost per km (optional;
    /// `plan --costs FILE` gives them from a file instead).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maintenance: Option<super::maintenance::MaintenanceSpec>,
    /// Uncertain inputs for `axlelife uncertainty` (optional; `run` and `plan` use the shipped
    /// values).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<super::uncertainty::UncertaintySpec>,
}

/// Names of the built-in irregularity spectra (`excitation::Spectrum::builtin` builds each;
/// a test there checks that the two agree).
pub const BUILTIN_SPECTRA: &[&str] = &[
    "cn-hsr-ballastless",
    "de-high-speed-low",
    "de-high-speed-high",
    "fra-class-1",
    "fra-class-2",
    "fra-class-3",
    "fra-class-4",
    "fra-class-5",
    "fra-class-6",
];

/// Longest route name (it names the report folder).
pub const MAX_NAME_CHARS: usize = 100;
/// Most segments in one route.
pub const MAX_SEGMENTS: usize = 10_000;
/// Most load states in one route.
pub const MAX_LOAD_STATES: usize = 100;

fn default_seed() -> u64 {
    1
}
fn default_reliability() -> f64 {
    90.0
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ServiceSpec {
    /// Mileage per year, km.
    pub annual_km: f64,
    /// Design life, km (give this or `design_life_years`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_life_km: Option<f64>,
    /// Design life, years (give this or `design_life_km`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_life_years: Option<f64>,
}

impl ServiceSpec {
    /// Design life in km (validated: exactly one of the two is given).
    pub fn design_km(&self) -> f64 {
        match (self.design_life_km, self.design_life_years) {
            (Some(k), _) => k,
            (None, Some(y)) => y * self.annual_km,
            (None, None) => f64::NAN,
        }
    }
}

/// Lubrication for ISO 281's a_ISO: the viscosity ratio κ directly, or the oil (the grease's
/// base oil) by its viscosities at 40 and 100 °C and the operating temperature, from which κ
/// follows per condition (its speed); and the contamination factor e_C directly or by
/// ISO 281's contamination level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LubricationSpec {
    /// Viscosity ratio κ (0.1–100; above 4 taken as 4), the same for every condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
    /// Contamination factor e_C (0–1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ec: Option<f64>,
    /// The oil's kinematic viscosity at 40 °C, mm²/s (with `nu100_mm2_s` and `temperature_c`
    /// instead of `kappa`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu40_mm2_s: Option<f64>,
    /// The oil's kinematic viscosity at 100 °C, mm²/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu100_mm2_s: Option<f64>,
    /// Operating temperature of the bearing, °C.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_c: Option<f64>,
    /// ISO 281's contamination level (instead of `ec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contamination: Option<Contamination>,
    /// An ISO viscosity grade: not enough on its own (see the validation message).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iso_vg: Option<f64>,
}

/// ISO 281:2007's contamination levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Contamination {
    ExtremeCleanliness,
    HighCleanliness,
    NormalCleanliness,
    SlightContamination,
    TypicalContamination,
    SevereContamination,
    VerySevereContamination,
}

impl Contamination {
    pub fn name(self) -> &'static str {
        match self {
            Contamination::ExtremeCleanliness => "extreme_cleanliness",
            Contamination::HighCleanliness => "high_cleanliness",
            Contamination::NormalCleanliness => "normal_cleanliness",
            Contamination::SlightContamination => "slight_contamination",
            Contamination::TypicalContamination => "typical_contamination",
            Contamination::SevereContamination => "severe_contamination",
            Contamination::VerySevereContamination => "very_severe_contamination",
        }
    }
}

/// The oil of a lubrication given by its viscosities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oil {
    pub nu40_mm2_s: f64,
    pub nu100_mm2_s: f64,
    pub temperature_c: f64,
}

impl LubricationSpec {
    /// The oil, when the viscosity ratio follows from it.
    pub fn oil(&self) -> Option<Oil> {
        Some(Oil {
            nu40_mm2_s: self.nu40_mm2_s?,
            nu100_mm2_s: self.nu100_mm2_s?,
            temperature_c: self.temperature_c?,
        })
    }

    fn validate(&self, v: &mut Validator) {
        let oil = [self.nu40_mm2_s, self.nu100_mm2_s, self.temperature_c];
        let given = oil.iter().filter(|x| x.is_some()).count();
        if self.iso_vg.is_some() {
            v.fail(
                "iso_vg",
                self.iso_vg.unwrap_or(0.0),
                "a viscosity grade fixes the viscosity at 40 °C only; give the oil's (the \
                 grease's base oil's) nu40_mm2_s and nu100_mm2_s from its data sheet, with \
                 temperature_c",
            );
        }
        match (self.kappa, given) {
            (Some(k), 0) => v.range("kappa", k, 0.1, 100.0),
            (None, 3) => {}
            (Some(_), _) => v.fail(
                "kappa",
                "kappa and the oil",
                "give either kappa or nu40_mm2_s, nu100_mm2_s and temperature_c, not both",
            ),
            (None, _) if self.iso_vg.is_none() => v.fail(
                "nu40_mm2_s",
                format!("{given} of nu40_mm2_s, nu100_mm2_s, temperature_c"),
                "give kappa, or all three of nu40_mm2_s, nu100_mm2_s and temperature_c",
            ),
            (None, _) => {}
        }
        v.optional("nu40_mm2_s", self.nu40_mm2_s, |v, f, x| {
            v.range(f, x, 2.0, 10_000.0)
        });
        v.optional("nu100_mm2_s", self.nu100_mm2_s, |v, f, x| {
            v.range(f, x, 1.0, 1_000.0)
        });
        v.optional("temperature_c", self.temperature_c, |v, f, x| {
            v.range(f, x, -40.0, 150.0)
        });
        if let (Some(a), Some(b)) = (self.nu40_mm2_s, self.nu100_mm2_s) {
            if a.is_finite() && b.is_finite() && b >= a {
                v.fail(
                    "nu100_mm2_s",
                    b,
                    format!("must be below nu40_mm2_s ({a}): oils thin when hot"),
                );
            }
        }
        match (self.ec, self.contamination) {
            (Some(e), None) => v.range("ec", e, 0.0, 1.0),
            (None, Some(_)) => {}
            (Some(_), Some(_)) => v.fail(
                "ec",
                "ec and contamination",
                "give either ec or contamination, not both",
            ),
            (None, None) => v.fail(
                "ec",
                "none",
                "give ec (0–1) or contamination (extreme_cleanliness, high_cleanliness, \
                 normal_cleanliness, slight_contamination, typical_contamination, \
                 severe_contamination, very_severe_contamination)",
            ),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoadStateSpec {
    pub name: String,
    /// Passengers and luggage on the car body, kg.
    pub payload_kg: f64,
    /// Share of the mileage run in this state (normalised over all states).
    pub share: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WheelsSpec {
    /// Mileage between wheel reprofilings, km: the polygon grows from its state after turning
    /// and is removed at this mileage.
    pub reprofiling_interval_km: f64,
    /// Polygon harmonics and their growth with km since reprofiling (same on every wheel).
    /// Empty: round wheels.
    #[serde(default)]
    pub polygon: Vec<GrowthOrderSpec>,
    /// Spacing of the common polygon-mileage grid on which the polygon state is sampled, km
    /// (independent of the interval, so that interval sweeps reuse the simulated conditions).
    #[serde(default = "default_grid_km")]
    pub polygon_grid_km: f64,
    /// Wheel flats present on the route (optional).
    #[serde(default)]
    pub flats: Vec<FlatOnWheelSpec>,
    /// Measured wheel out-of-roundness CSV (relative to this file; format in
    /// docs/measured-wheels-and-baselines.md) of all eight wheels. `run` then uses the measured
    /// wheels, each with its own harmonics, as the current state instead of the growth law
    /// (one polygon state); a reprofiling sweep (`plan`) starts from them and adds the growth
    /// law's increase from `@km_since_reprofiling` on top of the measured amplitudes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_file: Option<String>,
}

fn default_grid_km() -> f64 {
    25_000.0
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FlatOnWheelSpec {
    /// Wheelset 1–4 (bogie-major, leading first).
    pub wheelset: u32,
    /// Which wheel of the wheelset.
    #[serde(default)]
    pub side: RailSide,
    pub shape: FlatShape,
    /// Flat length, mm.
    pub length_mm: f64,
    /// Depth, mm (rounded flats only; a fresh flat's depth follows from its length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_mm: Option<f64>,
}

/// Simulated window of every condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time that is evaluated (after settling), s.
    #[serde(default = "default_window")]
    pub window_s: f64,
    /// Settling time before the window (start transient), s.
    #[serde(default = "default_settle")]
    pub settle_s: f64,
    /// Output (observer) rate, Hz.
    #[serde(default = "default_rate")]
    pub output_rate_hz: f64,
    /// Seeds (independent irregularity samples) per condition.
    #[serde(default = "default_seeds")]
    pub seeds_per_condition: u32,
    /// Fixed time step, s; absent: chosen from the stiffest element.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step_s: Option<f64>,
}

fn default_window() -> f64 {
    1.0
}
fn default_settle() -> f64 {
    0.4
}
fn default_rate() -> f64 {
    4000.0
}
/// The allowed `simulation.seeds_per_condition` (also `--seeds-per-condition`).
pub const SEEDS_PER_CONDITION: std::ops::RangeInclusive<u32> = 1..=16;

/// What an error says of a seeds-per-condition value outside [`SEEDS_PER_CONDITION`].
pub fn seeds_per_condition_allowed() -> String {
    format!(
        "must be {}–{}",
        SEEDS_PER_CONDITION.start(),
        SEEDS_PER_CONDITION.end()
    )
}

/// Two: the fewest that give a seed-to-seed interval of the lives (docs/references.md §32).
fn default_seeds() -> u32 {
    2
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            window_s: default_window(),
            settle_s: default_settle(),
            output_rate_hz: default_rate(),
            seeds_per_condition: default_seeds(),
            time_step_s: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    pub name: String,
    pub length_km: f64,
    pub speed_kmh: f64,
    /// Curve radius, m (absent: straight track).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_radius_m: Option<f64>,
    /// Cant (superelevation) in the curve, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_mm: Option<f64>,
    /// Which way the curve turns: `left` (the default, as before this field existed), `right`,
    /// or `both` (half of the segment's mileage each way: a line whose curves turn both ways
    /// loads the left and right axle boxes alike).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_hand: Option<CurveHand>,
    /// Track irregularity: a spectrum with a scale, or a measured profile file.
    pub irregularity: IrregularitySpec,
    /// Local defects (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub defects: Option<DefectsSpec>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IrregularitySpec {
    /// Built-in spectrum name (see `axlelife spectra`) or a spectrum CSV path (relative to this
    /// file). Give this or `measured_file`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<String>,
    /// Amplitude scale of the spectrum (PSD × scale²).
    #[serde(default = "default_scale")]
    pub scale: f64,
    /// Measured irregularity CSV (relative to this file); the window is taken from its start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_file: Option<String>,
    /// Short-wave rail roughness (ISO 3095:2013 limit levels shifted by `offset_db`, down to
    /// `min_wavelength_m`) added below the irregularity's shortest wavelength, both rails
    /// independent; absent: none. The geometry spectra stop at 1–2 m (≈ 35–70 Hz at speed),
    /// so without it the roller loads miss the short-wave excitation (see the README).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_roughness: Option<super::case::RailRoughnessSpec>,
}

fn default_scale() -> f64 {
    1.0
}

/// Direction of a curve (seen in the direction of travel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CurveHand {
    Left,
    Right,
    Both,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DefectsSpec {
    /// Dipped joints or welds per km of track.
    pub dipped_joints_per_km: f64,
    /// Shape of each joint.
    pub joint: JointSpec,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    pub shape: DipShape,
    pub length_m: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_mm: Option<f64>,
    /// Total dip angle 2α, mrad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub total_angle_mrad: Option<f64>,
    #[serde(default)]
    pub rail: RailSide,
}

/// What a route name may be, for messages.
pub const ROUTE_NAME_RULE: &str = "letters, digits, `-`, `_` and `.` only, starting with a \
     letter or digit, at most 100 characters (it names the report folder)";

/// Whether `name` may name a route: it becomes a folder name (`reports/<name>/`,
/// `merge --out DIR/<name>/`), so no path separators, no `.`/`..`, no hidden names.
pub fn is_route_name(name: &str) -> bool {
    name.chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
        && name.starts_with(|c: char| c.is_ascii_alphanumeric())
        && name.len() <= MAX_NAME_CHARS
}

impl Validate for RouteSpec {
    fn validate(&self, v: &mut Validator) {
        if self.name.trim().is_empty() {
            v.fail("name", "\"\"", "must not be empty");
        } else if !is_route_name(&self.name) {
            v.fail("name", format!("{:?}", self.name), ROUTE_NAME_RULE);
        }
        v.nested("service", |v| {
            let s = &self.service;
            // At least 1 km: a mileage near 0 gives lives in years beyond the float range.
            if v.finite("annual_km", s.annual_km) && !(1.0..=5e6).contains(&s.annual_km) {
                v.fail(
                    "annual_km",
                    s.annual_km,
                    format!("must be in [1, 5e6] km{}", metres_hint(s.annual_km, 5e6)),
                );
            }
            match (s.design_life_km, s.design_life_years) {
                (Some(k), None) => {
                    if v.finite("design_life_km", k) && !(1.0..=1e8).contains(&k) {
                        v.fail(
                            "design_life_km",
                            k,
                            format!("must be in [1, 1e8] km{}", metres_hint(k, 1e8)),
                        );
                    }
                }
                (None, Some(y)) => {
                    if v.finite("design_life_years", y) && !(0.01..=100.0).contains(&y) {
                        v.fail("design_life_years", y, "must be in [0.01, 100] years");
                    }
                }
                _ => v.fail(
                    "design_life_km",
                    "design_life_km and design_life_years",
                    "give exactly one of design_life_km and design_life_years",
                ),
            }
        });
        v.range("reliability_pct", self.reliability_pct, 90.0, 99.95);
        if let Some(m) = &self.maintenance {
            v.nested("maintenance", |v| m.validate(v));
        }
        if let Some(u) = &self.uncertainty {
            v.nested("uncertainty", |v| u.validate(v));
        }
        if let Some(l) = &self.lubrication {
            v.nested("lubrication", |v| l.validate(v));
        }
        if self.load_states.is_empty() {
            v.fail("load_states", "[]", "needs at least one load state");
        }
        if self.load_states.len() > MAX_LOAD_STATES {
            v.fail(
                "load_states",
                self.load_states.len(),
                format!("at most {MAX_LOAD_STATES} load states"),
            );
        }
        let mut seen = std::collections::HashSet::new();
        for (i, l) in self.load_states.iter().enumerate() {
            v.nested(format!("load_states[{i}]"), |v| {
                if l.name.trim().is_empty() {
                    v.fail("name", "\"\"", "must not be empty");
                }
                v.range("payload_kg", l.payload_kg, 0.0, 50_000.0);
                v.range("share", l.share, 0.0, 1e6);
            });
            if !seen.insert(l.name.as_str()) {
                v.fail(&format!("load_states[{i}].name"), &l.name, "duplicate name");
            }
        }
        if !self.load_states.is_empty()
            && self.load_states.iter().map(|l| l.share).sum::<f64>() <= 0.0
        {
            v.fail("load_states", "shares", "the shares sum to 0");
        }
        v.nested("wheels", |v| {
            let w = &self.wheels;
            if v.finite("reprofiling_interval_km", w.reprofiling_interval_km)
                && !(w.reprofiling_interval_km > 0.0 && w.reprofiling_interval_km <= 2e6)
            {
                v.fail(
                    "reprofiling_interval_km",
                    w.reprofiling_interval_km,
                    "must be in (0, 2e6] km",
                );
            }
            if v.finite("polygon_grid_km", w.polygon_grid_km)
                && !(w.polygon_grid_km >= 100.0 && w.polygon_grid_km <= 1e6)
            {
                v.fail("polygon_grid_km", w.polygon_grid_km, "must be in [100, 1e6] km");
            }
            if w.reprofiling_interval_km.is_finite()
                && w.polygon_grid_km.is_finite()
                && w.polygon_grid_km > 0.0
                && w.reprofiling_interval_km / w.polygon_grid_km > 200.0
            {
                v.fail(
                    "polygon_grid_km",
                    w.polygon_grid_km,
                    "gives more than 200 polygon states per reprofiling interval; use a coarser grid",
                );
            }
            v.each("polygon", &w.polygon);
            let mut seen = std::collections::HashSet::new();
            for (i, o) in w.polygon.iter().enumerate() {
                if !seen.insert(o.order) {
                    v.fail(&format!("polygon[{i}].order"), o.order, "duplicate order");
                }
            }
            for (i, f) in w.flats.iter().enumerate() {
                v.nested(format!("flats[{i}]"), |v| {
                    if !(1..=4).contains(&f.wheelset) {
                        v.fail("wheelset", f.wheelset, "must be 1–4");
                    }
                    let spec = WheelFlatSpec {
                        shape: f.shape,
                        length_mm: f.length_mm,
                        depth_mm: f.depth_mm,
                        first_contact_m: 0.0,
                    };
                    spec.validate(v);
                });
            }
        });
        v.nested("simulation", |v| {
            let s = &self.simulation;
            v.range("window_s", s.window_s, 0.01, 60.0);
            v.range("settle_s", s.settle_s, 0.0, 10.0);
            v.range("output_rate_hz", s.output_rate_hz, 500.0, 1e5);
            if !SEEDS_PER_CONDITION.contains(&s.seeds_per_condition) {
                v.fail(
                    "seeds_per_condition",
                    s.seeds_per_condition,
                    seeds_per_condition_allowed(),
                );
            }
            v.optional("time_step_s", s.time_step_s, |v, f, x| {
                v.range(f, x, 1e-7, 1e-3)
            });
        });
        if self.segments.is_empty() {
            v.fail("segments", "[]", "needs at least one segment");
        }
        if self.segments.len() > MAX_SEGMENTS {
            v.fail(
                "segments",
                self.segments.len(),
                format!("at most {MAX_SEGMENTS} segments per route (merge similar segments)"),
            );
        }
        let mut seen = std::collections::HashSet::new();
        for (i, s) in self.segments.iter().enumerate() {
            v.item(format!("segments[{i}]"), s);
            if !seen.insert(s.name.as_str()) {
                v.fail(&format!("segments[{i}].name"), &s.name, "duplicate name");
            }
        }
    }
}

/// A km value above its limit by a factor near 1000 was probably written in metres.
fn metres_hint(x: f64, max: f64) -> String {
    if x > max && x / 1000.0 <= max {
        format!(" (metres written in a km field? {x} m = {} km)", x / 1000.0)
    } else {
        String::new()
    }
}

impl Validate for SegmentSpec {
    fn validate(&self, v: &mut Validator) {
        if self.name.trim().is_empty() {
            v.fail("name", "\"\"", "must not be empty");
        }
        if v.finite("length_km", self.length_km) && !(self.length_km > 0.0 && self.length_km <= 1e5)
        {
            v.fail(
                "length_km",
                self.length_km,
                format!("must be in (0, 1e5] km{}", metres_hint(self.length_km, 1e5)),
            );
        }
        if v.finite("speed_kmh", self.speed_kmh)
            && !(self.speed_kmh > 0.0 && self.speed_kmh <= 450.0)
        {
            v.fail("speed_kmh", self.speed_kmh, "must be in (0, 450] km/h");
        }
        v.optional("curve_radius_m", self.curve_radius_m, |v, f, x| {
            if x > 0.0 && x <= 100.0 {
                // 0.15–100: a radius in km written in the m field.
                v.fail(
                    f,
                    x,
                    format!(
                        "must be in [150, 1000000] m (a radius in km? {x} km = {} m)",
                        x * 1000.0
                    ),
                );
            } else {
                v.range(f, x, 150.0, 1e6)
            }
        });
        v.optional("cant_mm", self.cant_mm, |v, f, x| v.range(f, x, 0.0, 200.0));
        if let (Some(hand), None) = (self.curve_hand, self.curve_radius_m) {
            v.fail(
                "curve_hand",
                format!("{hand:?}").to_lowercase(),
                "curve_hand needs curve_radius_m",
            );
        }
        if self.cant_mm.is_some() && self.curve_radius_m.is_none() {
            v.fail(
                "cant_mm",
                self.cant_mm.unwrap_or(0.0),
                "cant needs curve_radius_m",
            );
        }
        v.nested("irregularity", |v| {
            let irr = &self.irregularity;
            match (&irr.spectrum, &irr.measured_file) {
                (Some(s), None) => {
                    let is_path = s.ends_with(".csv") || s.contains(['/', '\\']);
                    if !is_path && !BUILTIN_SPECTRA.contains(&s.as_str()) {
                        v.fail(
                            "spectrum",
                            s,
                            format!(
                                "unknown spectrum; built-ins: {} (or a .csv path)",
                                BUILTIN_SPECTRA.join(", ")
                            ),
                        );
                    }
                    v.range("scale", irr.scale, 0.0, 10.0);
                }
                (None, Some(_)) => {
                    if irr.scale != 1.0 {
                        v.fail(
                            "scale",
                            irr.scale,
                            "applies to a spectrum, not a measured file",
                        );
                    }
                }
                _ => v.fail(
                    "spectrum",
                    "spectrum and measured_file",
                    "give exactly one of spectrum and measured_file",
                ),
            }
            if let Some(r) = &irr.rail_roughness {
                v.item("rail_roughness", r);
            }
        });
        if let Some(d) = &self.defects {
            v.nested("defects", |v| {
                v.range("dipped_joints_per_km", d.dipped_joints_per_km, 0.0, 100.0);
                let j = &d.joint;
                v.nested("joint", |v| {
                    let spec = RailDipSpec {
                        shape: j.shape,
                        position_m: 0.0,
                        length_m: j.length_m,
                        depth_mm: j.depth_mm,
                        total_angle_mrad: j.total_angle_mrad,
                        rail: j.rail,
                    };
                    spec.validate(v);
                });
            });
        }
    }
}
