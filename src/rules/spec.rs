//! Rule file (`rules/*.yaml`): serde types, validation with file:line:col, and the resolved
//! [`RuleSet`] the evaluator works on (defaults applied, scope parsed).

use crate::config::validate::{Validate, Validator};
use crate::config::{self, yaml::Locator};
use crate::error::Error;
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::path::PathBuf;

/// The rule-file version this build reads.
pub const RULES_VERSION: u32 = 1;

/// A rule file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleFile {
    /// Rule-file format version; this build reads 1. Put it first: an unknown version is refused
    /// before the rest of the file is read.
    #[serde(deserialize_with = "known_version")]
    #[schemars(range(min = 1, max = 1))]
    pub version: u32,
    /// Name shown in reports and JUnit suites (default: the file name without `.yaml`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text: who agreed these criteria, for which vehicle class.
    #[serde(default)]
    pub description: String,
    /// Values every rule takes unless it sets its own.
    #[serde(default)]
    pub defaults: DefaultsSpec,
    pub rules: Vec<RuleSpec>,
}

/// Refuse other versions while deserialising, so that a file of a newer format gets this message
/// rather than an error about a field this build does not know.
fn known_version<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = u32::deserialize(d)?;
    if v != RULES_VERSION {
        return Err(serde::de::Error::custom(format!(
            "rule file version {v} not supported by this build (reads {RULES_VERSION})"
        )));
    }
    Ok(v)
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DefaultsSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub severity: Option<Severity>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scope: Option<String>,
    /// Reliability of `lnm_km` rules, % (90 → L10); without it they use the report's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reliability_pct: Option<f64>,
    /// Basis of `exceedance_cycles` rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per: Option<Per>,
}

/// One acceptance criterion: `metric` at `scope` must be ≥ `min` or ≤ `max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleSpec {
    /// Unique within the file; names the JUnit test case.
    pub id: String,
    pub description: String,
    pub metric: MetricName,
    /// `each_bearing`, `worst_bearing`, `each_row`, `worst_row`, a bearing
    /// `axlebox<N>_<left|right>` (N = axle 1..4) or a row `axlebox<N>_<left|right>.row<1|2>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scope: Option<String>,
    /// Lower limit: the value must be ≥ min. Give exactly one of `min` and `max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Upper limit: the value must be ≤ max.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// Change against a baseline report (`check --baseline BASE/report.json`): the value may
    /// fall at most this many per cent below the baseline's, target by target (for lives and
    /// S0, where a drop is a loss). Instead of `min`/`max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_drop_pct_vs_baseline: Option<f64>,
    /// Change against a baseline report: the value may rise at most this many per cent above the
    /// baseline's (for loads, stresses and damage). Instead of `min`/`max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rise_pct_vs_baseline: Option<f64>,
    /// `error` fails the check (exit 1); `warning` is shown only. Default `error`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub severity: Option<Severity>,
    /// Where the limit comes from (standard and clause, contract, or "guideline (not from a
    /// standard): …").
    pub source: String,
    /// `lnm_km` only: reliability, % in [90, 99.95].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reliability_pct: Option<f64>,
    /// `exceedance_cycles` only: load level of the roller–outer-raceway contact, kN.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_kn: Option<f64>,
    /// `exceedance_cycles` only: cycles per 1000 km or over the design life.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per: Option<Per>,
    /// Uncertainty studies only: judge the metric at this percentile of its values over the
    /// samples (5 → the 5th percentile), in [0, 100].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantile: Option<f64>,
    /// Uncertainty studies only: the rule must pass in at least this share of the samples, in
    /// (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_pass_probability: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub enum Per {
    #[serde(rename = "1000_km")]
    Per1000Km,
    #[serde(rename = "design_life")]
    DesignLife,
}

/// What a rule measures (report fields; kN and MPa as named).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MetricName {
    /// Basic rating life (raceway method), km. Bearing and row.
    L10Km,
    /// Basic rating life, years. Bearing.
    L10Years,
    /// ISO 281 basic rating life from the dynamic equivalent load, L10 = (C/P_eq)^(10/3), km.
    /// Bearing. (The standard's figure, usually several times below the raceway method's
    /// `l10_km` at the low P/C of axle boxes: see the README.)
    L10Iso281Km,
    /// Modified life a1 · a_ISO · L10, km, at `reliability_pct` (default: the report's). Bearing.
    LnmKm,
    /// Dynamic equivalent load P_eq, kN. Bearing.
    PEqKn,
    /// Largest roller–outer-raceway load, kN. Bearing and row.
    PeakOuterContactLoadKn,
    /// Largest Hertz contact stress, MPa. Bearing and row.
    PeakContactStressMpa,
    /// Static safety factor S0 = C0/P0,max. Bearing.
    StaticSafetyS0,
    /// Load cycles reaching `level_kn` (`per` 1000 km or design life); at bearing scope the sum
    /// of both rows. Bearing and row.
    ExceedanceCycles,
    /// Damage (fraction of L10) per reprofiling interval. Bearing.
    DamagePerReprofilingCycle,
    /// Share of running with a wheel off the rail, %: each condition's largest contact-loss
    /// share of its window, averaged with the conditions' distance weights. Route (`scope: route`).
    WheelContactLossPct,
    /// Largest share of a condition's window in which a wheel is off the rail, %. Route.
    MaxWheelContactLossPct,
    /// Largest wheel unloading ratio ΔQ/Q = (mean − min)/mean of any wheel in any condition.
    /// Route.
    WheelUnloadingRatio,
}

impl MetricName {
    pub const ALL: [MetricName; 13] = [
        MetricName::L10Km,
        MetricName::L10Years,
        MetricName::L10Iso281Km,
        MetricName::LnmKm,
        MetricName::PEqKn,
        MetricName::PeakOuterContactLoadKn,
        MetricName::PeakContactStressMpa,
        MetricName::StaticSafetyS0,
        MetricName::ExceedanceCycles,
        MetricName::DamagePerReprofilingCycle,
        MetricName::WheelContactLossPct,
        MetricName::MaxWheelContactLossPct,
        MetricName::WheelUnloadingRatio,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            MetricName::L10Km => "l10_km",
            MetricName::L10Years => "l10_years",
            MetricName::L10Iso281Km => "l10_iso281_km",
            MetricName::LnmKm => "lnm_km",
            MetricName::PEqKn => "p_eq_kn",
            MetricName::PeakOuterContactLoadKn => "peak_outer_contact_load_kn",
            MetricName::PeakContactStressMpa => "peak_contact_stress_mpa",
            MetricName::StaticSafetyS0 => "static_safety_s0",
            MetricName::ExceedanceCycles => "exceedance_cycles",
            MetricName::DamagePerReprofilingCycle => "damage_per_reprofiling_cycle",
            MetricName::WheelContactLossPct => "wheel_contact_loss_pct",
            MetricName::MaxWheelContactLossPct => "max_wheel_contact_loss_pct",
            MetricName::WheelUnloadingRatio => "wheel_unloading_ratio",
        }
    }

    /// Whether this is a route-level (wheel–rail) metric, evaluated only with `scope: route`.
    pub fn is_route_metric(self) -> bool {
        matches!(
            self,
            MetricName::WheelContactLossPct
                | MetricName::MaxWheelContactLossPct
                | MetricName::WheelUnloadingRatio
        )
    }

    /// Whether the report has a per-row value of this metric.
    pub fn has_row_value(self) -> bool {
        matches!(
            self,
            MetricName::L10Km
                | MetricName::PeakOuterContactLoadKn
                | MetricName::PeakContactStressMpa
                | MetricName::ExceedanceCycles
        )
    }

    /// Unit shown next to values ("" for dimensionless).
    pub fn unit(self) -> &'static str {
        match self {
            MetricName::L10Km | MetricName::LnmKm | MetricName::L10Iso281Km => "km",
            MetricName::L10Years => "years",
            MetricName::PEqKn | MetricName::PeakOuterContactLoadKn => "kN",
            MetricName::PeakContactStressMpa => "MPa",
            MetricName::ExceedanceCycles => "cycles",
            MetricName::WheelContactLossPct | MetricName::MaxWheelContactLossPct => "%",
            MetricName::StaticSafetyS0
            | MetricName::DamagePerReprofilingCycle
            | MetricName::WheelUnloadingRatio => "",
        }
    }
}

fn route_metric_names() -> String {
    MetricName::ALL
        .iter()
        .filter(|m| m.is_route_metric())
        .map(|m| m.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn row_metric_names() -> String {
    MetricName::ALL
        .iter()
        .filter(|m| m.has_row_value())
        .map(|m| m.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Where a rule is evaluated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Scope {
    /// Once per bearing.
    EachBearing,
    /// The bearing with the worst value of the rule's metric (smallest for `min`, largest for
    /// `max`; the first in report order on a tie).
    WorstBearing,
    /// Once per row of every bearing.
    EachRow,
    /// The row with the worst value.
    WorstRow,
    /// One bearing by id, e.g. `axlebox3_left`.
    Bearing(String),
    /// One row of one bearing, e.g. `axlebox3_left.row1`.
    Row { bearing: String, row: u32 },
    /// The route as a whole (the wheel–rail metrics).
    Route,
}

/// The scope forms, for messages.
pub const SCOPE_FORMS: &str = "each_bearing, worst_bearing, each_row, worst_row, \
    axlebox<N>_<left|right> (one bearing, N = axle 1..4), axlebox<N>_<left|right>.row<1|2> (one row), \
    route (the wheel–rail metrics)";

impl Scope {
    /// Parse the scope syntax; `None` if it is not one of [`SCOPE_FORMS`].
    pub fn parse(s: &str) -> Option<Scope> {
        match s {
            "each_bearing" => return Some(Scope::EachBearing),
            "worst_bearing" => return Some(Scope::WorstBearing),
            "each_row" => return Some(Scope::EachRow),
            "worst_row" => return Some(Scope::WorstRow),
            "route" => return Some(Scope::Route),
            _ => {}
        }
        let (bearing, row) = match s.split_once('.') {
            Some((b, r)) => (b, Some(r)),
            None => (s, None),
        };
        if !is_bearing_id(bearing) {
            return None;
        }
        match row {
            None => Some(Scope::Bearing(bearing.to_string())),
            Some("row1") => Some(Scope::Row {
                bearing: bearing.to_string(),
                row: 1,
            }),
            Some("row2") => Some(Scope::Row {
                bearing: bearing.to_string(),
                row: 2,
            }),
            Some(_) => None,
        }
    }

    pub fn is_row(&self) -> bool {
        matches!(self, Scope::EachRow | Scope::WorstRow | Scope::Row { .. })
    }
}

impl fmt::Display for Scope {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scope::EachBearing => f.write_str("each_bearing"),
            Scope::WorstBearing => f.write_str("worst_bearing"),
            Scope::EachRow => f.write_str("each_row"),
            Scope::WorstRow => f.write_str("worst_row"),
            Scope::Bearing(b) => f.write_str(b),
            Scope::Row { bearing, row } => write!(f, "{bearing}.row{row}"),
            Scope::Route => f.write_str("route"),
        }
    }
}

/// `axlebox{N}_{left|right}`, N = axle 1..4: the form of [`crate::report::BearingReport`] ids (a
/// four-axle car has `axlebox1_left` … `axlebox4_right`; which exist is checked on the report).
fn is_bearing_id(s: &str) -> bool {
    let Some(rest) = s.strip_prefix("axlebox") else {
        return false;
    };
    let Some((n, side)) = rest.split_once('_') else {
        return false;
    };
    // Axle 1–4 (bogie-major, leading first) and side: the report's bearing ids.
    matches!(n, "1" | "2" | "3" | "4") && matches!(side, "left" | "right")
}

impl Validate for RuleFile {
    fn validate(&self, v: &mut Validator) {
        if let Some(n) = &self.name {
            if n.trim().is_empty() {
                v.fail("name", "\"\"", "must not be empty");
            }
        }
        v.nested("defaults", |v| {
            if let Some(s) = &self.defaults.scope {
                if Scope::parse(s).is_none() {
                    v.fail("scope", s, format!("unknown scope; valid: {SCOPE_FORMS}"));
                }
            }
            v.optional(
                "reliability_pct",
                self.defaults.reliability_pct,
                check_reliability,
            );
        });
        if self.rules.is_empty() {
            v.fail("rules", "[]", "a rule file needs at least one rule");
        }
        let mut seen = std::collections::HashSet::new();
        for (i, r) in self.rules.iter().enumerate() {
            v.nested(format!("rules[{i}]"), |v| r.check(&self.defaults, v));
            if !seen.insert(r.id.as_str()) {
                v.fail(&format!("rules[{i}].id"), &r.id, "duplicate rule id");
            }
        }
    }
}

fn check_reliability(v: &mut Validator, field: &str, r: f64) {
    if let Err(Error::Input(errs)) = crate::life::iso281::a1(r, field) {
        for e in errs {
            v.fail(field, r, e.message);
        }
    }
}

impl RuleSpec {
    fn check(&self, d: &DefaultsSpec, v: &mut Validator) {
        if self.id.trim().is_empty() {
            v.fail("id", "\"\"", "must not be empty");
        } else if self.id.chars().any(|c| c.is_whitespace()) {
            v.fail(
                "id",
                &self.id,
                "must not contain spaces (it names a JUnit test case)",
            );
        }
        if self.description.trim().is_empty() {
            v.fail("description", "\"\"", "must not be empty");
        }
        if self.source.trim().is_empty() {
            v.fail(
                "source",
                "\"\"",
                "must say where the limit comes from (a standard, a contract, or \
                 \"guideline (not from a standard): …\")",
            );
        }
        let limits: Vec<(&str, f64)> = [
            ("min", self.min),
            ("max", self.max),
            ("max_drop_pct_vs_baseline", self.max_drop_pct_vs_baseline),
            ("max_rise_pct_vs_baseline", self.max_rise_pct_vs_baseline),
        ]
        .into_iter()
        .filter_map(|(n, x)| x.map(|x| (n, x)))
        .collect();
        match limits.as_slice() {
            [] => v.fail(
                "",
                &self.id,
                "needs a limit: `min` (value must be ≥), `max` (value must be ≤), or a change                  against a baseline report: `max_drop_pct_vs_baseline` / `max_rise_pct_vs_baseline`",
            ),
            [("min", _), ("max", _)] => v.fail(
                "max",
                &self.id,
                "give either `min` or `max`, not both (write two rules for a band)",
            ),
            [_, (second, _), ..] => v.fail(
                second,
                &self.id,
                format!(
                    "give one limit per rule, not {} (write two rules)",
                    limits.iter().map(|l| l.0).collect::<Vec<_>>().join(" and ")
                ),
            ),
            [(name, x)] if name.ends_with("_vs_baseline") => {
                if v.finite(name, *x) && !(0.0..=1000.0).contains(x) {
                    v.fail(name, x, "must be a percentage in [0, 1000]");
                }
            }
            [(name, x)] => {
                v.finite(name, *x);
            }
        }
        match self.scope.as_ref().or(d.scope.as_ref()) {
            None => v.fail(
                "scope",
                &self.id,
                format!("needs a scope (or `defaults.scope`); valid: {SCOPE_FORMS}"),
            ),
            Some(s) => match Scope::parse(s) {
                None if self.scope.is_some() => {
                    v.fail("scope", s, format!("unknown scope; valid: {SCOPE_FORMS}"))
                }
                // An unknown default scope is reported once, at `defaults.scope`.
                None => {}
                Some(Scope::Route) if !self.metric.is_route_metric() => v.fail(
                    "scope",
                    s,
                    format!(
                        "metric `{}` is per bearing; `scope: route` takes: {}",
                        self.metric.as_str(),
                        route_metric_names()
                    ),
                ),
                Some(sc) if sc != Scope::Route && self.metric.is_route_metric() => v.fail(
                    "scope",
                    s,
                    format!(
                        "metric `{}` belongs to the route (the wheels), not to a bearing: \
                         use `scope: route`",
                        self.metric.as_str()
                    ),
                ),
                Some(sc) if sc.is_row() && !self.metric.has_row_value() => v.fail(
                    "scope",
                    s,
                    format!(
                        "metric `{}` has no row-level value; row scopes take: {}",
                        self.metric.as_str(),
                        row_metric_names()
                    ),
                ),
                Some(_) => {}
            },
        }
        let m = self.metric.as_str();
        if self.metric == MetricName::LnmKm {
            v.optional("reliability_pct", self.reliability_pct, check_reliability);
        } else if let Some(r) = self.reliability_pct {
            v.fail(
                "reliability_pct",
                r,
                format!("only `lnm_km` takes it, not `{m}`"),
            );
        }
        if self.metric == MetricName::ExceedanceCycles {
            match self.level_kn {
                None => v.fail("level_kn", &self.id, "`exceedance_cycles` needs `level_kn`"),
                Some(x) => v.positive("level_kn", x),
            }
            if self.per.or(d.per).is_none() {
                v.fail(
                    "per",
                    &self.id,
                    "`exceedance_cycles` needs `per`: 1000_km or design_life (or `defaults.per`)",
                );
            }
        } else {
            if let Some(x) = self.level_kn {
                v.fail(
                    "level_kn",
                    x,
                    format!("only `exceedance_cycles` takes it, not `{m}`"),
                );
            }
            if self.per.is_some() {
                v.fail("per", m, "only `exceedance_cycles` takes it");
            }
        }
        self.check_study_statistic(v);
    }

    /// `quantile` and `min_pass_probability`: one at most, in range, and not on a change
    /// against a baseline (a study has no baseline).
    fn check_study_statistic(&self, v: &mut Validator) {
        if let Some(q) = self.quantile {
            if v.finite("quantile", q) && !(0.0..=100.0).contains(&q) {
                v.fail(
                    "quantile",
                    q,
                    "must be a percentile in [0, 100] (5 → the 5th percentile)",
                );
            }
        }
        if let Some(p) = self.min_pass_probability {
            if v.finite("min_pass_probability", p) && !(p > 0.0 && p <= 1.0) {
                v.fail("min_pass_probability", p, "must be a probability in (0, 1]");
            }
        }
        if self.quantile.is_some() && self.min_pass_probability.is_some() {
            v.fail(
                "min_pass_probability",
                &self.id,
                "give either `quantile` or `min_pass_probability`, not both (write two rules)",
            );
        }
        let baseline =
            self.max_drop_pct_vs_baseline.is_some() || self.max_rise_pct_vs_baseline.is_some();
        if baseline {
            for (name, given) in [
                ("quantile", self.quantile.is_some()),
                ("min_pass_probability", self.min_pass_probability.is_some()),
            ] {
                if given {
                    v.fail(
                        name,
                        &self.id,
                        "a change against a baseline is checked on one report, not over an \
                         uncertainty study's samples",
                    );
                }
            }
        }
    }
}

/// A limit on the change against a baseline report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BaselineLimit {
    /// `max_drop_pct_vs_baseline`: value = (base − new)/|base| · 100.
    Drop,
    /// `max_rise_pct_vs_baseline`: value = (new − base)/|base| · 100.
    Rise,
}

impl BaselineLimit {
    /// The rule-file field.
    pub fn field(self) -> &'static str {
        match self {
            BaselineLimit::Drop => "max_drop_pct_vs_baseline",
            BaselineLimit::Rise => "max_rise_pct_vs_baseline",
        }
    }
    /// How the checked value is named in tables.
    pub fn label(self) -> &'static str {
        match self {
            BaselineLimit::Drop => "drop vs baseline",
            BaselineLimit::Rise => "rise vs baseline",
        }
    }
}

/// `≥ min` or `≤ max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Comparator {
    Min,
    Max,
}

impl Comparator {
    /// `a` is worse than `b`: smaller for a lower limit, larger for an upper one.
    pub fn is_worse(self, a: f64, b: f64) -> bool {
        match self {
            Comparator::Min => a < b,
            Comparator::Max => a > b,
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Comparator::Min => "≥",
            Comparator::Max => "≤",
        }
    }
}

/// A metric with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Metric {
    L10Km,
    L10Years,
    L10Iso281Km,
    /// `None`: the report's `lnm_km` as it is.
    LnmKm {
        reliability_pct: Option<f64>,
    },
    PEqKn,
    PeakOuterContactLoadKn,
    PeakContactStressMpa,
    StaticSafetyS0,
    ExceedanceCycles {
        level_kn: f64,
        per: Per,
    },
    DamagePerReprofilingCycle,
    WheelContactLossPct,
    MaxWheelContactLossPct,
    WheelUnloadingRatio,
}

impl Metric {
    pub fn name(&self) -> MetricName {
        match self {
            Metric::L10Km => MetricName::L10Km,
            Metric::L10Years => MetricName::L10Years,
            Metric::L10Iso281Km => MetricName::L10Iso281Km,
            Metric::LnmKm { .. } => MetricName::LnmKm,
            Metric::PEqKn => MetricName::PEqKn,
            Metric::PeakOuterContactLoadKn => MetricName::PeakOuterContactLoadKn,
            Metric::PeakContactStressMpa => MetricName::PeakContactStressMpa,
            Metric::StaticSafetyS0 => MetricName::StaticSafetyS0,
            Metric::ExceedanceCycles { .. } => MetricName::ExceedanceCycles,
            Metric::DamagePerReprofilingCycle => MetricName::DamagePerReprofilingCycle,
            Metric::WheelContactLossPct => MetricName::WheelContactLossPct,
            Metric::MaxWheelContactLossPct => MetricName::MaxWheelContactLossPct,
            Metric::WheelUnloadingRatio => MetricName::WheelUnloadingRatio,
        }
    }
}

impl fmt::Display for Metric {
    /// The metric with its parameters, e.g. `exceedance_cycles(≥ 30 kN, per 1000 km)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::LnmKm {
                reliability_pct: Some(r),
            } => write!(f, "lnm_km({r} %)"),
            Metric::ExceedanceCycles { level_kn, per } => {
                let per = match per {
                    Per::Per1000Km => "per 1000 km",
                    Per::DesignLife => "design life",
                };
                write!(f, "exceedance_cycles(≥ {level_kn} kN, {per})")
            }
            m => f.write_str(m.name().as_str()),
        }
    }
}

/// A validated rule with its defaults applied.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub id: String,
    pub description: String,
    pub metric: Metric,
    pub scope: Scope,
    pub comparator: Comparator,
    pub limit: f64,
    pub severity: Severity,
    pub source: String,
    /// Line and column of the rule in its file (for evaluation errors).
    pub location: Option<(usize, usize)>,
    /// The limit is on the change against a baseline report (`comparator` is then `Max` and
    /// `limit` the percentage).
    pub baseline: Option<BaselineLimit>,
    /// How an uncertainty study judges the rule; `None`: a plain rule (every sample).
    pub study: Option<StudyStatistic>,
}

/// How a rule is judged over the samples of an uncertainty study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StudyStatistic {
    /// `quantile: q`: the metric's q-th percentile over the samples against the limit.
    Quantile(f64),
    /// `min_pass_probability: p`: the share of samples in which the rule passes, at least p.
    PassProbability(f64),
}

impl fmt::Display for StudyStatistic {
    /// As written in the rule file: `quantile: 5`, `min_pass_probability: 0.95`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StudyStatistic::Quantile(q) => write!(f, "quantile: {q}"),
            StudyStatistic::PassProbability(p) => write!(f, "min_pass_probability: {p}"),
        }
    }
}

/// A validated rule file, ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleSet {
    pub name: String,
    pub description: String,
    /// File the rules came from (repository path for a built-in).
    pub origin: PathBuf,
    pub rules: Vec<Rule>,
}

impl RuleSet {
    /// An error naming every rule with `quantile` or `min_pass_probability`, for a command
    /// (`command`) that judges one report: checked before any simulation. `remedy` says what
    /// to run instead.
    pub fn refuse_study_rules(&self, command: &str, remedy: &str) -> Result<(), Error> {
        let errors: Vec<crate::error::InputError> = self
            .rules
            .iter()
            .filter_map(|r| {
                let stat = r.study?;
                let mut e = crate::error::InputError::new(format!(
                    "rule `{}` has `{stat}`, which judges the samples of an uncertainty study; \
                     `{command}` judges one report: {remedy}",
                    r.id
                ))
                .in_file(&self.origin);
                if let Some((l, c)) = r.location {
                    e = e.at(l, c);
                }
                Some(e)
            })
            .collect();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(Error::Input(errors))
        }
    }
}

/// Load a rule file by path or built-in name (`multiple-unit-guideline`, `reprofiling-planning`,
/// `strict-example`).
pub fn load(name_or_path: &str) -> Result<RuleSet, Error> {
    let loaded = config::load::<RuleFile>("rules", name_or_path)?;
    Ok(resolve(
        &loaded.value,
        loaded.source.display_path(),
        &loaded.text,
    ))
}

/// Parse and validate rule-file `text` read from `origin`.
pub fn parse(text: &str, origin: &std::path::Path) -> Result<RuleSet, Error> {
    let file: RuleFile = config::parse(text, origin)?;
    Ok(resolve(&file, origin.to_path_buf(), text))
}

/// Apply defaults to a validated file (validation guarantees every `expect` below).
fn resolve(file: &RuleFile, origin: PathBuf, text: &str) -> RuleSet {
    let locator = Locator::new(text);
    let d = &file.defaults;
    let rules = file
        .rules
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let metric = match r.metric {
                MetricName::L10Km => Metric::L10Km,
                MetricName::L10Years => Metric::L10Years,
                MetricName::L10Iso281Km => Metric::L10Iso281Km,
                MetricName::LnmKm => Metric::LnmKm {
                    reliability_pct: r.reliability_pct.or(d.reliability_pct),
                },
                MetricName::PEqKn => Metric::PEqKn,
                MetricName::PeakOuterContactLoadKn => Metric::PeakOuterContactLoadKn,
                MetricName::PeakContactStressMpa => Metric::PeakContactStressMpa,
                MetricName::StaticSafetyS0 => Metric::StaticSafetyS0,
                MetricName::ExceedanceCycles => Metric::ExceedanceCycles {
                    level_kn: r.level_kn.expect("validated"),
                    per: r.per.or(d.per).expect("validated"),
                },
                MetricName::DamagePerReprofilingCycle => Metric::DamagePerReprofilingCycle,
                MetricName::WheelContactLossPct => Metric::WheelContactLossPct,
                MetricName::MaxWheelContactLossPct => Metric::MaxWheelContactLossPct,
                MetricName::WheelUnloadingRatio => Metric::WheelUnloadingRatio,
            };
            let scope = r.scope.as_ref().or(d.scope.as_ref()).expect("validated");
            let (comparator, limit, baseline) = match (
                r.min,
                r.max,
                r.max_drop_pct_vs_baseline,
                r.max_rise_pct_vs_baseline,
            ) {
                (Some(x), ..) => (Comparator::Min, x, None),
                (None, Some(x), ..) => (Comparator::Max, x, None),
                (None, None, Some(x), _) => (Comparator::Max, x, Some(BaselineLimit::Drop)),
                (None, None, None, x) => (
                    Comparator::Max,
                    x.expect("validated"),
                    Some(BaselineLimit::Rise),
                ),
            };
            Rule {
                id: r.id.clone(),
                description: r.description.clone(),
                metric,
                scope: Scope::parse(scope).expect("validated"),
                comparator,
                limit,
                severity: r.severity.or(d.severity).unwrap_or(Severity::Error),
                source: r.source.clone(),
                location: locator.locate(&format!("rules[{i}]")),
                baseline,
                study: match (r.quantile, r.min_pass_probability) {
                    (Some(q), _) => Some(StudyStatistic::Quantile(q)),
                    (None, Some(p)) => Some(StudyStatistic::PassProbability(p)),
                    (None, None) => None,
                },
            }
        })
        .collect();
    let name = file.name.clone().unwrap_or_else(|| {
        origin
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "rules".to_string())
    });
    RuleSet {
        name,
        description: file.description.clone(),
        origin,
        rules,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const OK: &str = "version: 1\nrules:\n  - id: a\n    description: d\n    metric: l10_km\n    scope: each_bearing\n    min: 1.0e6\n    source: s\n";

    #[test]
    fn every_builtin_rule_set_parses_and_validates() {
        let rule_sets = crate::config::BUILTINS.iter().filter(|b| b.kind == "rules");
        let mut n = 0;
        for b in rule_sets {
            let r = parse(b.text, Path::new(b.path));
            assert!(r.is_ok(), "{}: {}", b.path, r.unwrap_err());
            n += 1;
        }
        assert!(n > 0, "no built-in rule set found");
    }

    #[test]
    fn scope_syntax() {
        assert_eq!(Scope::parse("each_row"), Some(Scope::EachRow));
        assert_eq!(
            Scope::parse("axlebox3_left"),
            Some(Scope::Bearing("axlebox3_left".into()))
        );
        assert_eq!(
            Scope::parse("axlebox4_right.row2"),
            Some(Scope::Row {
                bearing: "axlebox4_right".into(),
                row: 2
            })
        );
        for bad in [
            "axlebox9_left",
            "axlebox3",
            "axlebox3_left.row3",
            "row1",
            "all",
            "",
        ] {
            assert_eq!(Scope::parse(bad), None, "{bad}");
        }
        for s in [
            "each_bearing",
            "worst_row",
            "axlebox1_right",
            "axlebox2_left.row1",
        ] {
            assert_eq!(Scope::parse(s).unwrap().to_string(), s);
        }
    }

    #[test]
    fn parses_and_applies_defaults() {
        let text = format!("{OK}defaults:\n  severity: warning\n");
        let rs = parse(&text, Path::new("r.yaml")).unwrap();
        assert_eq!(rs.name, "r");
        assert_eq!(rs.rules[0].severity, Severity::Warning);
        assert_eq!(rs.rules[0].comparator, Comparator::Min);
        assert_eq!(rs.rules[0].location.map(|l| l.0), Some(3));
    }

    #[test]
    fn version_is_checked_first() {
        let text = OK.replace("version: 1", "version: 2\nnew_field: 1");
        let e = parse(&text, Path::new("r.yaml")).unwrap_err().to_string();
        assert!(e.contains("r.yaml:1:"), "{e}");
        assert!(
            e.contains("rule file version 2 not supported by this build (reads 1)"),
            "{e}"
        );
    }
}
