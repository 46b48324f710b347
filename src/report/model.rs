//! Types of `report.json`. See the module documentation of [`crate::report`].

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The version this build writes and the only one it reads.
pub const SCHEMA_VERSION: u32 = 1;
/// Value of `plan.json`'s `kind` (so that a plan given where a report is expected, or the reverse, is refused clearly).
pub const PLAN_KIND: &str = "axlelife-maintenance-plan";
/// `kind` of uncertainty.json (`axlelife uncertainty`).
pub const STUDY_KIND: &str = "axlelife-uncertainty";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Report {
    pub schema_version: u32,
    pub tool: ToolInfo,
    pub route: RouteInfo,
    /// SHA-256 (hex) over every input file's bytes and the tool version.
    pub input_digest: String,
    /// Every seed used by a simulated condition, ascending.
    pub seeds: Vec<u64>,
    /// Reliability of `lnm_km`, % (90 → L10).
    pub reliability_pct: f64,
    /// Components by built-in name or path as given in the route file.
    pub vehicle: String,
    pub bearing: String,
    pub track: String,
    /// Life method of `l10_km`: how the damage was summed (text for the reader).
    pub method: String,
    pub conditions: Vec<ConditionInfo>,
    /// All eight axle-box bearings, `axlebox1_left` … `axlebox4_right` (wheelset 1–4, bogie-major,
    /// leading first; left then right).
    pub bearings: Vec<BearingReport>,
    /// Id of the bearing with the smallest `l10_km`.
    pub worst_bearing: String,
    /// Numerical health over all conditions (absent in reports before model revision 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub numerical_health: Option<RouteNumericalHealth>,
    // --- Sign-off sections: all optional, so that reports without them still read. ---
    /// `seeds` as decimal strings: they exceed 2^53, where tools that read JSON numbers as
    /// doubles lose digits.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seeds_text: Vec<String>,
    /// The acceptance verdicts when the run was given rules (`run --rules`); the same checks
    /// `axlelife check` prints for this report and rule set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verdicts: Option<Verdicts>,
    /// What the life was computed from: segments, load states, polygon growth, bearing, vehicle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Inputs>,
    /// Which tool, model and input files made the report (no wall-clock data: see `timing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
    /// Limits of validity and convergence of the results.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validity: Option<Validity>,
    /// Run-dependent fields (wall time, cache use): not covered by byte identity.
    pub timing: Timing,
    /// What the report covers: the ids of its bearings and conditions (absent in reports
    /// written before reports were sealed). See [`crate::report::verify`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage: Option<Coverage>,
    /// SHA-256 (hex) of the report's canonical JSON without this field and without `timing`
    /// ([`crate::report::verify::content_digest`]); `check` refuses a report whose content
    /// does not match it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub content_digest: Option<String>,
}

/// The bearings and conditions a report covers, by id, in report order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Coverage {
    pub bearings: Vec<String>,
    pub conditions: Vec<String>,
}

// ===== Sign-off section types =====

/// Verdicts of a rule set on this report: the fields of `axlelife check --format json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Verdicts {
    pub rules_name: String,
    /// The rule file as given (path or built-in name).
    pub rules_file: String,
    pub summary: VerdictSummary,
    /// 0 when no error-severity rule fails, 1 otherwise (the exit code of `check`).
    pub exit_code: u8,
    pub checks: Vec<VerdictCheck>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VerdictSummary {
    pub checks: usize,
    pub passed: usize,
    pub failed: usize,
    pub warnings: usize,
}

/// One rule at one scope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VerdictCheck {
    pub rule_id: String,
    pub description: String,
    pub metric: String,
    pub unit: String,
    /// `error` or `warning`.
    pub severity: String,
    pub scope: String,
    pub target: String,
    pub value: f64,
    /// `min` or `max`.
    pub comparator: String,
    pub limit: f64,
    /// Positive passes; absent when the limit is 0.
    pub margin_pct: Option<f64>,
    /// `pass`, `fail` or `warning`.
    pub verdict: String,
    pub source: String,
}

/// The inputs of the life, as the model used them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    pub segments: Vec<SegmentInput>,
    pub load_states: Vec<LoadStateInput>,
    /// Polygon states of the reprofiling cycle: mileage since reprofiling, quadrature weight,
    /// largest harmonic amplitude.
    pub polygon_states: Vec<PolygonStateInput>,
    /// The polygon growth orders as given in the route file.
    pub polygon_growth: serde_json::Value,
    pub bearing: BearingInput,
    pub vehicle: VehicleInput,
    pub track: String,
    /// κ and e_C of ISO 281 (absent: not given, a_ISO = 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lubrication: Option<LubricationInput>,
    pub simulation: SimulationInput,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SegmentInput {
    pub name: String,
    pub length_km: f64,
    pub speed_kmh: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_radius_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_mm: Option<f64>,
    /// Irregularity: spectrum name (× scale) or measured file.
    pub irregularity: String,
    /// Dipped joints per km (0: none).
    pub dipped_joints_per_km: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoadStateInput {
    pub name: String,
    pub payload_kg: f64,
    /// Share of the mileage, 0..1.
    pub share: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PolygonStateInput {
    pub mileage_km: f64,
    pub weight: f64,
    pub max_amplitude_mm: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BearingInput {
    pub name: String,
    /// Basic dynamic radial load rating C, N, and where it comes from.
    pub c_n: f64,
    pub c_source: String,
    /// Basic static radial load rating C0, N.
    pub c0_n: f64,
    pub c0_source: String,
    pub rollers_per_row: u32,
    pub pitch_diameter_mm: f64,
    pub roller_mean_diameter_mm: f64,
    pub roller_effective_length_mm: f64,
    pub contact_angle_outer_deg: f64,
    /// The operating diametral clearance the model ran with, µm.
    pub radial_clearance_um: f64,
    /// How the bearing file's `mounting` gives it (absent: the file gives it directly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_from_mounting: Option<ClearanceDerivation>,
}

/// The operating clearance's steps from the bearing's mounting, diametral µm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ClearanceDerivation {
    /// The unmounted axial play × tan α_e.
    pub unmounted_um: f64,
    /// Taken by the cones' interference on the journal.
    pub journal_fit_um: f64,
    /// Taken by the cup's interference in the housing.
    pub housing_fit_um: f64,
    /// Taken by the cones running warmer than the cup.
    pub thermal_um: f64,
    /// What is left: the clearance the model ran with.
    pub operating_um: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleInput {
    pub name: String,
    pub car_body_mass_kg: f64,
    pub bogie_frame_mass_kg: f64,
    pub wheelset_mass_kg: f64,
    pub wheel_diameter_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LubricationInput {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ec: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu40_mm2_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu100_mm2_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_c: Option<f64>,
    /// ISO 281 contamination level (snake_case), when e_C follows from it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contamination: Option<String>,
}

impl LubricationInput {
    /// The lubrication in words: "κ = 1.5, e_C = 0.5", or the oil and the contamination level.
    pub fn describe(&self) -> String {
        let viscosity = match (
            self.kappa,
            self.nu40_mm2_s,
            self.nu100_mm2_s,
            self.temperature_c,
        ) {
            (Some(k), ..) => format!("κ = {k}"),
            (None, Some(a), Some(b), Some(t)) => format!(
                "oil ν40 = {a} mm²/s, ν100 = {b} mm²/s at {t} °C (κ per condition from its speed)"
            ),
            _ => "κ not given".into(),
        };
        let ec = match (self.ec, &self.contamination) {
            (Some(e), _) => format!("e_C = {e}"),
            (None, Some(c)) => format!("e_C of {c} (ISO 281 guide value)"),
            (None, None) => "e_C not given".into(),
        };
        format!("{viscosity}, {ec}")
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationInput {
    pub window_s: f64,
    pub settle_s: f64,
    pub output_rate_hz: f64,
    pub seeds_per_condition: u32,
}

/// Where the report comes from. Deterministic: paths of the invocation and wall-clock data are
/// under `timing`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    pub tool: String,
    pub version: String,
    pub model_revision: u32,
    /// The command that made the report, with its result-relevant arguments (route by name).
    pub command: String,
    /// Every input file with the SHA-256 of its bytes (their combination: `input_digest`).
    pub input_files: Vec<InputFile>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    /// `route`, `vehicle`, `bearing`, `track` or `segment <name>`.
    pub kind: String,
    /// Built-in name, or the file name as referenced.
    pub name: String,
    pub builtin: bool,
    pub sha256: String,
}

/// Validity notes and the convergence verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Validity {
    pub notes: Vec<ValidityNote>,
    pub convergence: ConvergenceSummary,
    /// Running with a wheel off the rail (absent in reports before model revision 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_loss: Option<ContactLossSummary>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ValidityNote {
    /// Short key: `a_iso`, `life_methods`, `single_seed`, …
    pub topic: String,
    pub text: String,
}

/// Convergence over all bearings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceSummary {
    /// `converged`, `not_converged`, or `seed_spread_not_estimated` (one seed per condition:
    /// the half-window spread alone cannot show convergence over the irregularity samples).
    pub status: String,
    /// Limit on either spread for `converged`, %.
    pub limit_pct: f64,
    pub seeds_per_condition: u32,
    pub max_half_window_spread_pct: f64,
    pub max_half_window_spread_bearing: String,
    /// Absent with one seed per condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seed_spread_pct: Option<f64>,
    /// The widest seed-to-seed interval of a bearing's damage, its half-width over the damage,
    /// % (`bearings[].convergence.l10_seed_interval`); absent with one seed per condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seed_interval_pct: Option<f64>,
    pub text: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ToolInfo {
    pub name: String,
    pub version: String,
    /// Simulation-model revision that computed the condition results (part of every condition
    /// id; see `route::MODEL_REVISION`). Absent in reports from before it existed.
    #[serde(default)]
    pub model_revision: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RouteInfo {
    pub name: String,
    pub description: String,
    pub length_km: f64,
    pub annual_km: f64,
    pub design_life_km: f64,
    pub design_life_years: f64,
    pub reprofiling_interval_km: f64,
}

/// One simulated condition and its weight in the route.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConditionInfo {
    /// Stable content-hash id (also the cache key).
    pub id: String,
    pub segment: String,
    pub load_state: String,
    /// Index of the polygon state in the reprofiling-cycle quadrature.
    pub polygon_state: usize,
    /// Mileage since reprofiling at this quadrature node, km.
    pub polygon_mileage_km: f64,
    /// Amplitude of the largest polygon harmonic at this node, mm.
    pub polygon_amplitude_mm: f64,
    pub seed: u64,
    pub speed_kmh: f64,
    /// Route kilometres this condition stands for per design life.
    pub weight_km: f64,
    /// Evaluated window (after settling), s.
    pub simulated_s: f64,
    /// Passengers on the car body, kg.
    pub payload_kg: f64,
    /// Curve radius, m: positive for a left-hand curve, negative for a right-hand one (absent on
    /// straight track).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_radius_m: Option<f64>,
    /// Spacing of the dipped joints in the window, m (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dipped_joint_spacing_m: Option<f64>,
    /// Largest damage per km (raceway method) of the eight bearings in this condition, 1/km.
    pub max_damage_per_km: f64,
    /// ISO 281 viscosity ratio κ of this condition (its speed, the oil at the route's
    /// temperature); absent unless the route gives the oil.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
    /// a_ISO of the bearing this condition damages most, at its equivalent load; absent unless
    /// the route gives the oil.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_iso: Option<f64>,
    /// Normal wheel–rail forces of the eight wheels in this condition (absent in reports from
    /// before model revision 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_rail: Option<WheelRailInfo>,
    /// High-frequency check of the condition's internal force channels at every step (absent
    /// in reports before model revision 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub numerical_health: Option<crate::dynamics::health::NumericalHealth>,
    /// Where this condition's results leave the model's validated range:
    /// `wheel_contact_loss` (a wheel leaves the rail: the bearing loads include landing impacts),
    /// `numerically_unhealthy` (the high-frequency check failed). Empty: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub validity_flags: Vec<String>,
}

/// Flag of a condition in which a wheel leaves the rail.
pub const FLAG_WHEEL_CONTACT_LOSS: &str = "wheel_contact_loss";
/// Flag of a condition whose numerical health check failed.
pub const FLAG_NUMERICALLY_UNHEALTHY: &str = "numerically_unhealthy";

/// The route's running with a wheel off the rail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactLossSummary {
    /// Conditions flagged `wheel_contact_loss`, of `conditions`.
    pub flagged_conditions: usize,
    pub conditions: usize,
    /// Share of the design distance that the flagged conditions stand for, %.
    pub design_distance_share_pct: f64,
    /// Share of all running with some wheel off the rail, %: each condition's largest
    /// per-wheel contact-loss share weighted with its distance.
    pub running_share_pct: f64,
    /// Largest [`BearingReport::contact_loss_damage_share_pct`] of the bearings, % (and which).
    pub max_bearing_damage_share_pct: f64,
    pub max_bearing_damage_share_bearing: String,
}

/// The route's numerical health: the worst condition's high-frequency share and every
/// condition above the threshold ([`crate::dynamics::health`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RouteNumericalHealth {
    pub conditions_checked: usize,
    /// Ids of the conditions whose share exceeds the threshold (empty: all healthy).
    pub unhealthy_conditions: Vec<String>,
    pub worst_condition: String,
    pub worst_channel: String,
    /// Share of fluctuation energy above a quarter of the step rate in the worst channel, 0–1.
    pub worst_hf_energy_share: f64,
    pub threshold: f64,
    pub healthy: bool,
}

/// Normal (vertical) wheel–rail forces of one condition, over its evaluated window, sampled at
/// the observer rate: the extremes over the eight wheels. Contact loss (a wheel off the rail)
/// means the bearing loads of the condition come from impacts when the wheel lands again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WheelRailInfo {
    /// Smallest normal force of any wheel, N (0: contact lost).
    pub min_normal_force_n: f64,
    /// Largest normal force of any wheel, N.
    pub max_normal_force_n: f64,
    /// Mean normal force over the wheels and the window (the static wheel load on straight
    /// track), N.
    pub mean_normal_force_n: f64,
    /// Largest wheel unloading ratio ΔQ/Q = (mean − min)/mean of any wheel (1: contact lost).
    pub max_unloading_ratio: f64,
    /// Largest dynamic factor max/mean of any wheel.
    pub max_dynamic_factor: f64,
    /// Largest share of the window in which a wheel has no contact, %.
    pub max_contact_loss_pct: f64,
    /// The wheel with the largest unloading ratio, `wheel{1..4}_{left|right}`.
    pub worst_wheel: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BearingReport {
    /// `axlebox{1..4}_{left|right}`: wheelset number (the coupled model's channel prefix) and side.
    pub id: String,
    /// 1–8, bogie-major, leading axle first, left before right.
    pub axle_box: u32,
    pub side: String,
    /// Basic rating life from the roller loads (raceway method), km and years.
    pub l10_km: f64,
    pub l10_years: f64,
    /// Modified life L_nm = a1 · a_ISO · L10 at the report's `reliability_pct`, km.
    pub lnm_km: f64,
    /// Life modification factor a_ISO used in `lnm_km` (rules recompute L_nm at another
    /// reliability as a1(R) · a_iso · l10_km).
    pub a_iso: f64,
    /// ISO 281 rating life from the dynamic equivalent load P_eq (side by side), km.
    pub l10_iso281_km: f64,
    /// Life from rainflow/Miner of every roller's outer-raceway load (exponent 4), km.
    pub l10_rainflow_km: f64,
    /// Dynamic equivalent load of the bearing's F_r, F_a history (ISO 281), N.
    pub p_eq_n: f64,
    /// Static safety factor S0 = C0 / P0,max.
    pub static_safety_s0: f64,
    /// Largest roller–outer-raceway load of either row over all conditions, N.
    pub peak_outer_contact_load_n: f64,
    /// Largest Hertz line-contact stress (inner or outer raceway), MPa.
    pub peak_contact_stress_mpa: f64,
    /// Damage (fraction of L10) per reprofiling interval, averaged over the cycle.
    pub damage_per_reprofiling_cycle: f64,
    pub rows: Vec<RowReport>,
    pub damage_by_segment: Vec<DamageShare>,
    pub damage_by_polygon_state: Vec<DamageShare>,
    /// Share of this bearing's damage (raceway method) from conditions in which a wheel leaves
    /// the rail, %: the part of the life that rests on the impact loads of landing wheels
    /// (absent in reports before model revision 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_loss_damage_share_pct: Option<f64>,
    pub convergence: Convergence,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RowReport {
    /// 1 (outboard) or 2 (inboard).
    pub row: u32,
    pub l10_km: f64,
    pub peak_outer_contact_load_n: f64,
    pub peak_contact_stress_mpa: f64,
    /// Maximum load of the roller passing each outer-raceway position (paper Fig. 20).
    pub max_outer_contact_load_by_position: Vec<PositionLoad>,
    /// Exceedance of the roller–outer-raceway load, extrapolated to the design life.
    pub exceedance: Vec<ExceedancePoint>,
    /// Generalised Pareto tail of the cycle peaks (absent when it could not be fitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tail_fit: Option<TailFit>,
}

/// GPD fit of the roller-load cycle peaks above a threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TailFit {
    pub threshold_n: f64,
    pub sigma_n: f64,
    /// Shape ξ (< 0: bounded tail).
    pub xi: f64,
    /// Cycles per km with a peak above the threshold.
    pub rate_per_km: f64,
    /// Peak roller load reached once (on average) in the design life by the fitted GPD, N (may
    /// exceed `bound_n`: the tabulated tail never does).
    pub level_once_in_design_life_n: f64,
    // --- Tail diagnostics: defaulted, so that reports without them still read. ---
    /// How the threshold was chosen.
    #[serde(default)]
    pub threshold_method: String,
    /// Whether the chosen threshold passed the parameter-stability test (false: no candidate did
    /// and the highest fitted one is used).
    #[serde(default)]
    pub threshold_stable: bool,
    /// Level exceeded by 10 % of the cycles: the upper edge of the bulk, N.
    #[serde(default)]
    pub bulk_upper_n: f64,
    /// The candidate thresholds of the diagnostic, ascending.
    #[serde(default)]
    pub candidates: Vec<TailCandidate>,
    /// Observed (unweighted) cycle peaks above the threshold in the simulated windows.
    #[serde(default)]
    pub excesses: f64,
    /// Physical upper bound of the roller load, N: the tail is never tabulated above it.
    #[serde(default)]
    pub bound_n: f64,
    /// What the bound is.
    #[serde(default)]
    pub bound_basis: String,
    /// Highest tabulated tail level, N: the once-in-the-design-life level, or the bound when
    /// that lies below it.
    #[serde(default)]
    pub tail_end_n: f64,
    /// Cycles the fitted GPD puts above `bound_n` in the design life (0 for a tail bounded
    /// below it): above 1 the fit extrapolates into loads the bearing cannot carry statically.
    #[serde(default)]
    pub cycles_above_bound_design_life: f64,
    /// Upper end of the fitted distribution u − σ/ξ for ξ < 0, N (absent: unbounded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub endpoint_n: Option<f64>,
    /// Design mileage over the simulated distance that represents it (the route-weighted
    /// record): how far the tail extrapolates in return period.
    #[serde(default)]
    pub extrapolation_factor: f64,
    /// Confidence level of `level_lower_n` / `level_upper_n` in the tail rows, %.
    #[serde(default)]
    pub confidence_pct: f64,
}

/// One candidate threshold of the tail's parameter-stability / mean-excess diagnostic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TailCandidate {
    pub threshold_n: f64,
    /// Share of the cycles with a peak above the threshold, %.
    pub exceeded_pct: f64,
    /// Observed cycle peaks above the threshold.
    pub excesses: f64,
    /// Mean excess over the threshold, N (linear in the threshold where the GPD holds).
    pub mean_excess_n: f64,
    pub xi: f64,
    /// Standard error of ξ (absent when the likelihood is not regular there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xi_se: Option<f64>,
    /// Modified scale σ − ξ u, N (constant above a threshold where the GPD holds).
    pub sigma_star_n: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PositionLoad {
    /// −Z/2..Z/2, 0 at the top, clockwise seen from the axle end.
    pub position: i64,
    pub value_n: f64,
}

/// Number of load cycles (rainflow, roller–outer-raceway load) whose peak reaches `level_n`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExceedancePoint {
    pub level_n: f64,
    pub cycles_per_1000_km: f64,
    pub cycles_design_life: f64,
    /// `counted` inside the simulated range, `tail_fit` extrapolated (GPD).
    pub basis: String,
    /// Tail rows: confidence band of the level at these cycles (delta method on the fit's σ, ξ;
    /// the sampling of the simulated record only, not the model), N; capped at the bound.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_lower_n: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_upper_n: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DamageShare {
    pub name: String,
    /// Fraction of the bearing's route damage, 0..1.
    pub share: f64,
}

/// How converged the life is: the damage estimated from each half of every condition's window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Convergence {
    /// |D_first_half − D_second_half| / D per condition, averaged with the conditions' shares
    /// of the route damage, %.
    pub half_window_spread_pct: f64,
    /// (max − min)/mean of the damage between seeds of the same condition, averaged with the
    /// conditions' shares of the route damage, % (0 with one seed).
    pub seed_spread_pct: f64,
    /// The L10's confidence interval from the seed-to-seed variance of every condition's damage;
    /// absent with one seed per condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l10_seed_interval: Option<SeedInterval>,
}

/// A bearing's L10 between irregularity samples: the route damage D = Σ f_c d_c with each
/// condition's damage the mean of its seeds, Var(D) = Σ f_c² s_c² over the seeds' sample
/// variances s_c², and Student's t at the Welch–Satterthwaite degrees of freedom
/// (docs/references.md §32). It covers the sampling of the track irregularity only, not the
/// model's or the inputs' uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeedInterval {
    /// Two-sided confidence, %.
    pub confidence_pct: f64,
    /// L10 at the upper bound of the damage, km.
    pub l10_low_km: f64,
    /// L10 at the lower bound of the damage, km; absent when that bound reaches zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l10_high_km: Option<f64>,
    /// Half-width of the damage's interval over the damage, %.
    pub half_width_pct: f64,
    /// Welch–Satterthwaite degrees of freedom of Var(D).
    pub degrees_of_freedom: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    pub wall_time_s: f64,
    pub conditions_simulated: usize,
    pub conditions_from_cache: usize,
    /// Simulated seconds (settling + window) of the conditions simulated in this run.
    pub simulated_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Cache entries that failed their checksum and were recomputed.
    pub corrupt_cache_entries: Vec<String>,
    /// The full command line of the run (paths differ between runs of the same inputs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub command_line: Vec<String>,
}

impl Report {
    /// The bearing named by `worst_bearing`.
    pub fn worst(&self) -> crate::Result<&BearingReport> {
        self.bearings
            .iter()
            .find(|b| b.id == self.worst_bearing)
            .ok_or_else(|| crate::Error::Other("no bearing in the report".into()))
    }

    /// Every condition's wheel–rail data with its distance weight, or `None` when a condition
    /// has none (a report from before model revision 2).
    fn wheel_rail_weighted(&self) -> Option<Vec<(&WheelRailInfo, f64)>> {
        if self.conditions.is_empty() {
            return None;
        }
        self.conditions
            .iter()
            .map(|c| c.wheel_rail.as_ref().map(|w| (w, c.weight_km)))
            .collect()
    }

    /// Share of running with a wheel off the rail, %: each condition's `max_contact_loss_pct`
    /// averaged with the conditions' distance weights.
    pub fn wheel_contact_loss_pct(&self) -> Option<f64> {
        let v = self.wheel_rail_weighted()?;
        let total: f64 = v.iter().map(|(_, km)| km).sum();
        (total > 0.0).then(|| {
            v.iter()
                .map(|(w, km)| w.max_contact_loss_pct * km)
                .sum::<f64>()
                / total
        })
    }

    /// Largest `max_contact_loss_pct` of the conditions, %.
    pub fn max_wheel_contact_loss_pct(&self) -> Option<f64> {
        let v = self.wheel_rail_weighted()?;
        Some(
            v.iter()
                .map(|(w, _)| w.max_contact_loss_pct)
                .fold(0.0, f64::max),
        )
    }

    /// Largest wheel unloading ratio ΔQ/Q of the conditions.
    pub fn max_wheel_unloading_ratio(&self) -> Option<f64> {
        let v = self.wheel_rail_weighted()?;
        Some(
            v.iter()
                .map(|(w, _)| w.max_unloading_ratio)
                .fold(0.0, f64::max),
        )
    }

    /// One sentence on wheel–rail contact over the conditions (for the readable reports), or
    /// `None` when the report has no wheel data (made before model revision 2).
    pub fn wheel_rail_summary(&self) -> Option<String> {
        let with: Vec<(&ConditionInfo, &WheelRailInfo)> = self
            .conditions
            .iter()
            .filter_map(|c| c.wheel_rail.as_ref().map(|w| (c, w)))
            .collect();
        if with.is_empty() {
            return None;
        }
        let max_u = with
            .iter()
            .map(|(_, w)| w.max_unloading_ratio)
            .fold(0.0, f64::max);
        let max_f = with
            .iter()
            .map(|(_, w)| w.max_dynamic_factor)
            .fold(0.0, f64::max);
        let lost: Vec<_> = with
            .iter()
            .filter(|(_, w)| w.max_contact_loss_pct > 0.0)
            .collect();
        let Some((c, w)) = lost.iter().max_by(|a, b| {
            a.1.max_contact_loss_pct
                .total_cmp(&b.1.max_contact_loss_pct)
        }) else {
            return Some(format!(
                "No wheel loses contact with the rail in any condition: largest wheel unloading \
                 ratio ΔQ/Q = {max_u:.2}, largest dynamic factor {max_f:.2}."
            ));
        };
        let km: f64 = lost.iter().map(|(c, _)| c.weight_km).sum();
        let total: f64 = with.iter().map(|(c, _)| c.weight_km).sum();
        Some(format!(
            "A wheel loses contact with the rail in {} of {} conditions ({:.1} % of the design \
             life's distance); worst {} in condition {} ({}, {:.0} km/h, polygon {:.0} km since \
             reprofiling, {:.3} mm): no contact for {:.1} % of the window, wheel load up to {:.0} kN \
             ({:.1} × its mean). The bearing loads of these conditions are impact loads when the \
             wheel lands again: they depend strongly on the polygon amplitudes and on the model's \
             roller contacts (elastic, with the bearing's contact damping) and rigid wheelsets, so \
             check them against measured axle-box loads before relying on them. Largest dynamic factor over all conditions {max_f:.2}.",
            lost.len(),
            with.len(),
            100.0 * km / total.max(f64::MIN_POSITIVE),
            w.worst_wheel,
            c.id,
            c.segment,
            c.speed_kmh,
            c.polygon_mileage_km,
            c.polygon_amplitude_mm,
            w.max_contact_loss_pct,
            w.max_normal_force_n / 1e3,
            w.max_dynamic_factor,
        ))
    }
}
