//! Maintenance-interval planning (`axlelife plan`): the route assessed at every wheel
//! reprofiling interval of a sweep, each interval's report checked against the rules, and the
//! longest interval at which every error-severity rule passes recommended.
//!
//! The sweep ([`crate::route::sweep`]) expands the route once per interval on the common polygon
//! grid, so the intervals share their simulated conditions (and the cache). Per interval the
//! route report is aggregated exactly as `axlelife run` does it and the rules are evaluated with
//! [`crate::rules::evaluate()`], so `plan` and `run --rules` can never disagree about one interval.
//!
//! `plan.json` (this module's [`Plan`]) is a contract with users' scripts: fields are added, not
//! renamed; `schema_version` is bumped otherwise. Run-dependent fields live under `timing`.

pub mod build;
pub mod cost;
pub mod render;
pub mod uncertain;

use crate::error::Error;
use crate::report::Report;
use crate::route::expand::PolygonNode;
use crate::rules::{Outcome, RuleSet, Severity, Verdict};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Version of `plan.json` this build writes.
pub const PLAN_SCHEMA_VERSION: u32 = 1;
pub use crate::report::PLAN_KIND;

/// `plan.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    pub schema_version: u32,
    pub kind: String,
    pub tool: crate::report::ToolInfo,
    pub route: String,
    /// SHA-256 over every input file of the route and the tool version (as report.json).
    pub input_digest: String,
    pub rules_name: String,
    pub rules_file: String,
    /// Reprofiling intervals of the sweep, km, ascending.
    pub intervals_km: Vec<f64>,
    /// Common polygon-mileage grid of the quadrature, km.
    pub polygon_grid_km: f64,
    /// How the cycle average is integrated and its error (text for the reader).
    pub quadrature: String,
    /// Reliability of `replacement_km`, %: the highest `reliability_pct` of the rule file's
    /// `lnm_km` rules, else the route's `reliability_pct`.
    pub replacement_reliability_pct: f64,
    /// Where `replacement_reliability_pct` came from.
    pub replacement_reliability_source: String,
    /// Longest interval at which every error-severity rule passes; absent when none passes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recommended_interval_km: Option<f64>,
    /// Why this interval (or none) is recommended, in words.
    pub recommendation: String,
    /// Why, as a keyword: `cost_optimum` (the lowest total cost per km of the rule-feasible
    /// intervals, with no cheaper neighbour inside the sweep; of equal costs the shorter
    /// interval), `rule_limit` (a neighbouring interval fails an error-severity rule: without
    /// costs the next longer one, with costs a cheaper one on either side), `sweep_end` (the
    /// sweep's end: the longest interval passes, or the cost still falls past the sweep's
    /// first or last interval) or `none_feasible`.
    pub recommendation_reason: String,
    /// Error-severity rules that fail at the next longer interval of the sweep (what limits the
    /// recommendation); empty when the recommendation is the sweep's longest interval.
    pub limiting_rules: Vec<String>,
    pub intervals: Vec<IntervalResult>,
    /// Distinct conditions simulated or read for the whole sweep.
    pub conditions: usize,
    /// Every seed used, ascending.
    pub seeds: Vec<u64>,
    /// The sweep starts from measured wheels (`plan --from-measured`, or the route's
    /// `wheels.measured_file`): each interval is then the km from the measurement until
    /// reprofiling, and the recommendation is when reprofiling is due. Absent: the usual sweep
    /// from freshly reprofiled wheels.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_measured: Option<FromMeasured>,
    /// The maintenance costs behind `intervals[].cost_per_km`; absent without costs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub costs: Option<PlanCosts>,
    /// `plan --uncertainty`: the recommendation is judged over the samples of the route's
    /// uncertainty design ([`uncertain`]); the rows stay the route's own values. Absent
    /// otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<uncertain::PlanUncertainty>,
    /// Run-dependent fields, not covered by byte identity.
    pub timing: crate::report::Timing,
}

/// The cost inputs of a plan and how they are used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanCosts {
    /// Where they came from: `route maintenance block` or the `--costs` file as given.
    pub source: String,
    pub currency: String,
    /// Wheelsets and bearings of the simulated car, by which the unit prices are multiplied.
    pub wheelsets: f64,
    pub bearings: f64,
    /// The inputs as read.
    pub inputs: crate::config::MaintenanceSpec,
    /// The cost model in words.
    pub model: String,
    /// The interval of lowest total cost over the whole sweep, rules aside.
    pub cheapest_interval_km: f64,
}

/// Measured start state of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FromMeasured {
    /// The measured wheel file as given.
    pub file: String,
    pub sha256: String,
    /// The wheels' mileage since reprofiling when measured; the growth law continues from it.
    pub km_since_reprofiling: f64,
    /// What the intervals mean.
    pub meaning: String,
}

/// One reprofiling interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IntervalResult {
    pub interval_km: f64,
    /// Every error-severity rule passes.
    pub passes: bool,
    pub worst_bearing: String,
    /// Smallest L10 of the eight bearings (raceway method), km and years.
    pub worst_l10_km: f64,
    pub worst_l10_years: f64,
    /// Smallest ISO 281 P_eq rating life of the eight bearings, km.
    pub worst_l10_iso281_km: f64,
    /// Bearing replacement / inspection point: the smallest L_nm of the eight bearings at
    /// `replacement_reliability_pct`, km and years, and the bearing it belongs to.
    pub replacement_km: f64,
    pub replacement_years: f64,
    pub replacement_bearing: String,
    /// Largest damage (fraction of L10) per reprofiling cycle of the eight bearings.
    pub worst_damage_per_reprofiling_cycle: f64,
    /// Largest share of a condition's window in which a wheel has no contact with the rail, %,
    /// over this interval's conditions (absent for results from before model revision 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_wheel_contact_loss_pct: Option<f64>,
    /// `max_contact_loss_pct` of the interval's conditions averaged with their distance weights:
    /// roughly the share of running in which the worst wheel of the car is off the rail, %.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_wheel_contact_loss_pct: Option<f64>,
    /// Polygon states of the reprofiling cycle (growth law) and their quadrature weights.
    pub polygon_states: Vec<PolygonState>,
    /// Conditions this interval uses.
    pub conditions: usize,
    /// Every bearing's lives at this interval.
    pub bearings: Vec<BearingLife>,
    /// Every rule's verdict and smallest margin at this interval (rule order).
    pub rules: Vec<RuleResult>,
    pub failed_rules: Vec<String>,
    pub warning_rules: Vec<String>,
    /// Life-cycle cost per car-km at this interval ([`cost`]); absent without costs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_per_km: Option<cost::CostPerKm>,
    /// What the interval consumes (cuts, wheel diameter, reprofilings, renewals); absent
    /// without costs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maintenance: Option<cost::IntervalMaintenance>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PolygonState {
    /// Mileage since reprofiling, km.
    pub mileage_km: f64,
    /// Weight in the cycle average (the weights of an interval sum to 1).
    pub weight: f64,
    /// Amplitude of each polygon harmonic at this mileage, mm (the route's order); with
    /// measured wheels one value, the largest amplitude of any order on any wheel.
    pub amplitudes_mm: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BearingLife {
    pub id: String,
    pub l10_km: f64,
    pub lnm_km: f64,
    pub damage_per_reprofiling_cycle: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleResult {
    pub rule_id: String,
    pub metric: String,
    pub severity: Severity,
    /// Worst verdict over the rule's scopes: fail (or warning) if any scope misses the limit.
    pub verdict: Verdict,
    /// Smallest margin over the rule's scopes, % (positive passes); absent when the limit is 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin_pct: Option<f64>,
    /// The scope target with the smallest margin, its value and the limit.
    pub target: String,
    pub value: f64,
    pub limit: f64,
    /// How much of the limit the value uses: value/limit for a `max` rule, limit/value for a
    /// `min` rule, so that below 1 passes and 1 is the limit; absent when value or limit is not
    /// positive (a ratio would not mean that).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utilisation: Option<f64>,
}

/// The reliability of the replacement point for a rule set (see [`Plan`]).
pub fn replacement_reliability(rules: &RuleSet, route_reliability_pct: f64) -> (f64, String) {
    let best = rules
        .rules
        .iter()
        .filter_map(|r| match r.metric {
            crate::rules::Metric::LnmKm {
                reliability_pct: Some(p),
            } => Some((p, r.id.clone())),
            _ => None,
        })
        .max_by(|a, b| a.0.total_cmp(&b.0));
    match best {
        Some((p, id)) => (p, format!("rule {id} (lnm_km)")),
        None => (
            route_reliability_pct,
            "the route's reliability_pct (the rule file has no lnm_km rule with reliability_pct)"
                .into(),
        ),
    }
}

/// value/limit of a `max` rule, limit/value of a `min` rule (see [`RuleResult::utilisation`]).
fn utilisation(c: crate::rules::Comparator, value: f64, limit: f64) -> Option<f64> {
    let r = match c {
        crate::rules::Comparator::Max => value / limit,
        crate::rules::Comparator::Min => limit / value,
    };
    (value > 0.0 && limit > 0.0 && r.is_finite()).then_some(r)
}

/// Summarise one rule's checks (all scopes) into its worst verdict and smallest margin.
/// The ids of the rules whose verdict is `v`, in rule order.
fn rule_ids(results: &[RuleResult], v: Verdict) -> Vec<String> {
    results
        .iter()
        .filter(|r| r.verdict == v)
        .map(|r| r.rule_id.clone())
        .collect()
}

fn rule_results(rules: &RuleSet, outcome: &Outcome) -> Vec<RuleResult> {
    rules
        .rules
        .iter()
        .filter_map(|rule| {
            let checks: Vec<_> = outcome
                .checks
                .iter()
                .filter(|c| c.rule_id == rule.id)
                .collect();
            let rank = |v: Verdict| match v {
                Verdict::Pass => 0,
                Verdict::Warn => 1,
                Verdict::Fail => 2,
            };
            // The check with the worst verdict, then the smallest margin (value order when the
            // margin is undefined).
            let key = |c: &&crate::rules::Check| {
                let m = c.margin_pct.unwrap_or(match rule.comparator {
                    crate::rules::Comparator::Min => c.value - c.limit,
                    crate::rules::Comparator::Max => c.limit - c.value,
                });
                (std::cmp::Reverse(rank(c.verdict)), m)
            };
            let worst = checks
                .iter()
                .min_by(|a, b| {
                    let (ra, ma) = key(a);
                    let (rb, mb) = key(b);
                    ra.cmp(&rb).then(ma.total_cmp(&mb))
                })
                .copied()?;
            Some(RuleResult {
                rule_id: rule.id.clone(),
                metric: worst.metric.clone(),
                severity: rule.severity,
                verdict: worst.verdict,
                margin_pct: worst.margin_pct,
                target: worst.target.clone(),
                value: worst.value,
                limit: worst.limit,
                utilisation: utilisation(rule.comparator, worst.value, worst.limit),
            })
        })
        .collect()
}

/// The interval result of one report and its rule outcome.
pub fn interval_result(
    report: &Report,
    rules: &RuleSet,
    outcome: &Outcome,
    nodes: &[PolygonNode],
    replacement_pct: f64,
) -> Result<IntervalResult, Error> {
    let a1_r = crate::life::a1(replacement_pct, "reliability_pct")?;
    let worst = report
        .bearings
        .iter()
        .min_by(|a, b| a.l10_km.total_cmp(&b.l10_km))
        .ok_or_else(|| Error::Other("the report has no bearing".into()))?;
    let (replacement_bearing, replacement_km) = report
        .bearings
        .iter()
        .map(|b| (b.id.clone(), a1_r * b.a_iso * b.l10_km))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("non-empty");
    let annual = report.route.annual_km;
    let rules_res = rule_results(rules, outcome);
    let failed_rules = rule_ids(&rules_res, Verdict::Fail);
    let warning_rules = rule_ids(&rules_res, Verdict::Warn);
    Ok(IntervalResult {
        interval_km: report.route.reprofiling_interval_km,
        passes: failed_rules.is_empty(),
        worst_bearing: worst.id.clone(),
        worst_l10_km: worst.l10_km,
        worst_l10_years: worst.l10_years,
        worst_l10_iso281_km: report
            .bearings
            .iter()
            .map(|b| b.l10_iso281_km)
            .fold(f64::INFINITY, f64::min),
        replacement_km,
        replacement_years: replacement_km / annual,
        replacement_bearing,
        worst_damage_per_reprofiling_cycle: report
            .bearings
            .iter()
            .map(|b| b.damage_per_reprofiling_cycle)
            .fold(0.0, f64::max),
        max_wheel_contact_loss_pct: report.max_wheel_contact_loss_pct(),
        mean_wheel_contact_loss_pct: report.wheel_contact_loss_pct(),
        polygon_states: nodes
            .iter()
            .map(|n| PolygonState {
                mileage_km: n.mileage_km,
                weight: n.weight,
                amplitudes_mm: if n.wheels.is_empty() {
                    n.harmonics.iter().map(|h| h.amplitude_mm).collect()
                } else {
                    vec![n.amplitude_mm()]
                },
            })
            .collect(),
        conditions: report.conditions.len(),
        bearings: report
            .bearings
            .iter()
            .map(|b| BearingLife {
                id: b.id.clone(),
                l10_km: b.l10_km,
                lnm_km: b.lnm_km,
                damage_per_reprofiling_cycle: b.damage_per_reprofiling_cycle,
            })
            .collect(),
        rules: rules_res,
        failed_rules,
        warning_rules,
        cost_per_km: None,
        maintenance: None,
    })
}

/// A plan's recommendation: the interval (None when no interval passes), the sentence, the
/// error rules that stop it, and the reason keyword of [`Plan::recommendation_reason`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    pub interval_km: Option<f64>,
    pub text: String,
    pub limiting_rules: Vec<String>,
    pub reason: &'static str,
}

/// Warning-severity rules that fail at the recommended interval, for its sentence (so that the
/// headline never hides them; they do not limit the recommendation).
fn warnings_note(r: &IntervalResult) -> String {
    if r.warning_rules.is_empty() {
        String::new()
    } else {
        format!(" (with warnings: {})", r.warning_rules.join(", "))
    }
}

/// No interval passes: the shortest one's failures.
fn none_feasible(intervals: &[IntervalResult]) -> Recommendation {
    let first = intervals.first();
    Recommendation {
        interval_km: None,
        text: format!(
            "no interval of the sweep passes every error-severity rule; even the shortest ({} km) \
             fails {}",
            first.map_or(0.0, |r| r.interval_km),
            first.map_or(String::new(), |r| r.failed_rules.join(", "))
        ),
        limiting_rules: first.map_or(Vec::new(), |r| r.failed_rules.clone()),
        reason: "none_feasible",
    }
}

/// Recommendation over the interval results (ascending interval): with costs
/// the cheapest rule-feasible interval, else the longest passing one.
pub fn recommend(intervals: &[IntervalResult], currency: Option<&str>) -> Recommendation {
    match currency {
        Some(c) if intervals.iter().all(|r| r.cost_per_km.is_some()) => {
            recommend_by_cost(intervals, c)
        }
        _ => recommend_longest(intervals),
    }
}

/// The longest passing interval, and the error rules failing at the next longer one.
fn recommend_longest(intervals: &[IntervalResult]) -> Recommendation {
    let Some(i) = intervals.iter().rposition(|r| r.passes) else {
        return none_feasible(intervals);
    };
    let rec = &intervals[i];
    let warnings = warnings_note(rec);
    match intervals.get(i + 1) {
        None => Recommendation {
            interval_km: Some(rec.interval_km),
            text: format!(
                "{} km, the longest interval of the sweep{warnings}: every error-severity rule \
                 passes at every interval, so the sweep's upper end limits the recommendation, not \
                 the rules (extend --intervals-km to look further)",
                rec.interval_km
            ),
            limiting_rules: Vec::new(),
            reason: "sweep_end",
        },
        Some(next) => {
            let gaps = intervals[..i].iter().any(|r| !r.passes);
            Recommendation {
                interval_km: Some(rec.interval_km),
                text: format!(
                    "{} km: every error-severity rule passes{warnings}; at {} km {} fails{}",
                    rec.interval_km,
                    next.interval_km,
                    next.failed_rules.join(", "),
                    if gaps {
                        " (some shorter intervals fail: the verdict is not monotone in the \
                         interval — see the table)"
                    } else {
                        ""
                    }
                ),
                limiting_rules: next.failed_rules.clone(),
                reason: "rule_limit",
            }
        }
    }
}

/// The rule-feasible interval of lowest total cost per km (the shorter one on a tie), and why:
/// `rule_limit` when a neighbouring interval is cheaper but fails an error rule, `sweep_end`
/// when the cost still falls past the sweep's first or last interval, else `cost_optimum`.
fn recommend_by_cost(intervals: &[IntervalResult], currency: &str) -> Recommendation {
    let total = |r: &IntervalResult| r.cost_per_km.map_or(f64::INFINITY, |c| c.total);
    let mut best: Option<usize> = None;
    for (i, r) in intervals.iter().enumerate().filter(|(_, r)| r.passes) {
        if best.is_none_or(|b| total(r) < total(&intervals[b])) {
            best = Some(i);
        }
    }
    let Some(i) = best else {
        return none_feasible(intervals);
    };
    let rec = &intervals[i];
    let c = rec.cost_per_km.expect("costs checked by recommend");
    let n = crate::render::num;
    let head = format!(
        "{} km: the lowest life-cycle cost of the rule-feasible intervals, {} {currency} per car-km \
         (reprofiling {}, wheel {}, bearing {}, risk {}){}",
        rec.interval_km,
        n(c.total),
        n(c.reprofiling),
        n(c.wheel),
        n(c.bearing),
        n(c.risk),
        warnings_note(rec)
    );
    let cheaper = |k: usize| intervals.get(k).is_some_and(|r| total(r) < c.total);
    // A cheaper neighbour that fails a rule: the longer one first, then the shorter one.
    let blocked = [i + 1, i.wrapping_sub(1)]
        .into_iter()
        .find(|&k| cheaper(k) && !intervals[k].passes);
    let (reason, tail, limiting) = match intervals.get(i + 1) {
        _ if blocked.is_some() => {
            let b = &intervals[blocked.expect("checked")];
            (
                "rule_limit",
                format!(
                    "; the cheaper {} km fails {}",
                    b.interval_km,
                    b.failed_rules.join(", ")
                ),
                b.failed_rules.clone(),
            )
        }
        None if intervals.len() == 1 || i > 0 && !cheaper(i - 1) => (
            "sweep_end",
            "; the cost still falls at the sweep's longest interval (extend --intervals-km to \
             look further)"
                .to_string(),
            Vec::new(),
        ),
        _ if i == 0 && intervals.len() > 1 && !cheaper(1) => (
            "sweep_end",
            "; the cost still falls towards the sweep's shortest interval (extend \
             --intervals-km to look further)"
                .to_string(),
            Vec::new(),
        ),
        _ => (
            "cost_optimum",
            "; every error-severity rule passes".to_string(),
            Vec::new(),
        ),
    };
    Recommendation {
        interval_km: Some(rec.interval_km),
        text: format!("{head}{tail}"),
        limiting_rules: limiting,
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(km: f64, failed: &[&str], warnings: &[&str]) -> IntervalResult {
        IntervalResult {
            interval_km: km,
            passes: failed.is_empty(),
            worst_bearing: "axlebox1_left".into(),
            worst_l10_km: 1e8,
            worst_l10_years: 200.0,
            worst_l10_iso281_km: 1e7,
            replacement_km: 5e7,
            replacement_years: 100.0,
            replacement_bearing: "axlebox1_left".into(),
            worst_damage_per_reprofiling_cycle: 1e-3,
            max_wheel_contact_loss_pct: None,
            mean_wheel_contact_loss_pct: None,
            polygon_states: Vec::new(),
            conditions: 1,
            bearings: Vec::new(),
            rules: Vec::new(),
            failed_rules: failed.iter().map(|s| s.to_string()).collect(),
            warning_rules: warnings.iter().map(|s| s.to_string()).collect(),
            cost_per_km: None,
            maintenance: None,
        }
    }

    #[test]
    fn recommendation_names_the_limiting_rule_and_the_warnings_at_the_interval() {
        let rows = [
            row(100_000.0, &[], &[]),
            row(150_000.0, &[], &["wheels-on-the-rail"]),
            row(200_000.0, &["stress"], &["wheels-on-the-rail"]),
        ];
        let r = recommend(&rows, None);
        let (km, why, limiting) = (r.interval_km, r.text, r.limiting_rules);
        assert_eq!(r.reason, "rule_limit");
        assert_eq!(km, Some(150_000.0));
        assert_eq!(limiting, vec!["stress".to_string()]);
        assert_eq!(
            why,
            "150000 km: every error-severity rule passes (with warnings: wheels-on-the-rail); at \
             200000 km stress fails"
        );
        // Without warnings the sentence has no parenthesis.
        let r = recommend(&rows[..1], None);
        assert_eq!(r.reason, "sweep_end");
        let why = r.text;
        assert!(
            why.starts_with("100000 km, the longest interval of the sweep:"),
            "{why}"
        );
        // Nothing passes.
        let r = recommend(&rows[2..], None);
        assert_eq!(r.reason, "none_feasible");
        let (km, why, limiting) = (r.interval_km, r.text, r.limiting_rules);
        assert_eq!(km, None);
        assert!(
            why.contains("even the shortest (200000 km) fails stress"),
            "{why}"
        );
        assert_eq!(limiting, vec!["stress".to_string()]);
    }

    fn costed(km: f64, total: f64, failed: &[&str]) -> IntervalResult {
        let mut r = row(km, failed, &[]);
        r.cost_per_km = Some(cost::CostPerKm {
            reprofiling: total,
            wheel: 0.0,
            bearing: 0.0,
            risk: 0.0,
            total,
        });
        r
    }

    #[test]
    fn with_costs_the_cheapest_feasible_interval_is_recommended_and_the_reason_named() {
        // Interior optimum.
        let rows = [
            costed(1e5, 0.3, &[]),
            costed(2e5, 0.2, &[]),
            costed(3e5, 0.25, &[]),
        ];
        let r = recommend(&rows, Some("EUR"));
        assert_eq!((r.interval_km, r.reason), (Some(2e5), "cost_optimum"));
        assert!(
            r.text.starts_with("200000 km: the lowest life-cycle cost"),
            "{}",
            r.text
        );
        assert!(r.text.contains("0.2 EUR per car-km"), "{}", r.text);
        // The cheaper longer interval fails a rule.
        let rows = [
            costed(1e5, 0.3, &[]),
            costed(2e5, 0.2, &[]),
            costed(3e5, 0.1, &["stress"]),
        ];
        let r = recommend(&rows, Some("EUR"));
        assert_eq!((r.interval_km, r.reason), (Some(2e5), "rule_limit"));
        assert_eq!(r.limiting_rules, vec!["stress".to_string()]);
        // Falling to the last interval, or rising from the first: the sweep's end.
        let rows = [costed(1e5, 0.3, &[]), costed(2e5, 0.2, &[])];
        assert_eq!(recommend(&rows, Some("EUR")).reason, "sweep_end");
        let rows = [costed(1e5, 0.1, &[]), costed(2e5, 0.2, &[])];
        let r = recommend(&rows, Some("EUR"));
        assert_eq!((r.interval_km, r.reason), (Some(1e5), "sweep_end"));
        assert!(r.text.contains("shortest interval"), "{}", r.text);
        // The cheaper shorter neighbour fails: the rules, not the cost, stop it.
        let rows = [
            costed(1e5, 0.1, &["stress"]),
            costed(2e5, 0.2, &[]),
            costed(3e5, 0.3, &[]),
        ];
        let r = recommend(&rows, Some("EUR"));
        assert_eq!((r.interval_km, r.reason), (Some(2e5), "rule_limit"));
        assert!(
            r.text.ends_with("the cheaper 100000 km fails stress"),
            "{}",
            r.text
        );
        // Equal costs: the shorter interval, a cost optimum.
        let rows = [
            costed(1e5, 0.3, &[]),
            costed(2e5, 0.2, &[]),
            costed(3e5, 0.2, &[]),
            costed(4e5, 0.3, &[]),
        ];
        let r = recommend(&rows, Some("EUR"));
        assert_eq!((r.interval_km, r.reason), (Some(2e5), "cost_optimum"));
        // Nothing feasible.
        let rows = [costed(1e5, 0.1, &["stress"])];
        assert_eq!(recommend(&rows, Some("EUR")).reason, "none_feasible");
        // Without costs: the longest passing interval, as before.
        let rows = [costed(1e5, 0.1, &[]), costed(2e5, 0.2, &[])];
        assert_eq!(recommend(&rows, None).interval_km, Some(2e5));
    }
}
