//! Rules against a report: metric lookup, scope expansion, verdicts.

use super::spec::{BaselineLimit, Comparator, Metric, Per, Rule, RuleSet, Scope, Severity};
use crate::error::{Error, InputError};
use crate::report::{
    BearingReport, ExceedancePoint, Report, RowReport, VerdictCheck, VerdictSummary, Verdicts,
};
use serde::Serialize;

/// Result of one rule at one scope.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Pass,
    /// An error-severity rule is not met.
    Fail,
    /// A warning-severity rule is not met (shown, does not fail the check).
    #[serde(rename = "warning")]
    Warn,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "FAIL",
            Verdict::Warn => "warning",
        }
    }
}

/// One evaluated rule × scope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    pub rule_id: String,
    pub description: String,
    /// The metric with its parameters, e.g. `exceedance_cycles(≥ 30 kN, per 1000 km)`.
    pub metric: String,
    pub unit: &'static str,
    pub severity: Severity,
    /// The rule's scope as written (`each_bearing`, `axlebox3_left.row1`, …).
    pub scope: String,
    /// What was evaluated: a bearing id or `bearing.rowN`.
    pub target: String,
    pub value: f64,
    pub comparator: Comparator,
    pub limit: f64,
    /// (value − limit)/|limit| · 100 for `min`, (limit − value)/|limit| · 100 for `max`;
    /// positive passes. `None` when the limit is 0.
    pub margin_pct: Option<f64>,
    pub verdict: Verdict,
    pub source: String,
}

impl Check {
    /// `each_bearing` → `axlebox1_left`; `worst_bearing` → `worst_bearing (axlebox3_left)`.
    pub fn scope_label(&self) -> String {
        if self.scope == self.target {
            self.scope.clone()
        } else if self.scope.starts_with("each_") {
            self.target.clone()
        } else {
            format!("{} ({})", self.scope, self.target)
        }
    }
}

/// All checks of a rule set against one report, in rule order then report order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    pub rules_name: String,
    pub rules_file: String,
    pub route: String,
    pub checks: Vec<Check>,
}

/// Counts of an [`Outcome`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Summary {
    pub checks: usize,
    pub passed: usize,
    pub failed: usize,
    pub warnings: usize,
}

impl Outcome {
    pub fn summary(&self) -> Summary {
        let n = |v| self.checks.iter().filter(|c| c.verdict == v).count();
        Summary {
            checks: self.checks.len(),
            passed: n(Verdict::Pass),
            failed: n(Verdict::Fail),
            warnings: n(Verdict::Warn),
        }
    }

    /// 0 when no error-severity rule fails (warnings allowed), 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        if self.checks.iter().any(|c| c.verdict == Verdict::Fail) {
            crate::error::EXIT_RULE_FAILED
        } else {
            crate::error::EXIT_OK
        }
    }
}

/// Evaluate every rule. Problems that make a rule impossible to evaluate (a `min` exceedance rule
/// above the exceedance table, a bearing the report does not have) are input errors, all reported at once.
pub fn evaluate(rules: &RuleSet, report: &Report) -> Result<Outcome, Error> {
    evaluate_with_baseline(rules, report, None)
}

/// [`evaluate`] with a baseline report for the rules that limit the change against one
/// (`max_drop_pct_vs_baseline`, `max_rise_pct_vs_baseline`); such a rule without a baseline is
/// an error. The caller checks that the two reports are comparable
/// ([`crate::report::diff::check_comparable`]).
pub fn evaluate_with_baseline(
    rules: &RuleSet,
    report: &Report,
    baseline: Option<&Report>,
) -> Result<Outcome, Error> {
    let mut checks = Vec::new();
    let mut errors = Vec::new();
    for rule in &rules.rules {
        match evaluate_rule(rule, report, baseline) {
            Ok(mut c) => checks.append(&mut c),
            Err(msg) => errors.push(rule_error(rules, rule, &msg)),
        }
    }
    if !errors.is_empty() {
        return Err(Error::Input(errors));
    }
    Ok(Outcome {
        rules_name: rules.name.clone(),
        rules_file: rules.origin.display().to_string(),
        route: report.route.name.clone(),
        checks,
    })
}

fn evaluate_rule(
    rule: &Rule,
    report: &Report,
    baseline: Option<&Report>,
) -> Result<Vec<Check>, String> {
    if let Some(stat) = rule.study {
        return Err(format!(
            "`{stat}` judges the metric over the samples of an uncertainty study, and one \
             report has one value: check the study (`axlelife check --rules R \
             STUDY/uncertainty.json`, or `axlelife uncertainty ROUTE --rules R`)"
        ));
    }
    let values = target_values(rule, report)?;
    let values = match (rule.baseline, baseline) {
        (None, _) => values,
        (Some(_), None) => {
            return Err(format!(
                "`{}` compares with a baseline report: give `check --baseline BASE/report.json`",
                rule.baseline.map_or("", |b| b.field())
            ))
        }
        (Some(kind), Some(base)) => {
            let base_values =
                target_values(rule, base).map_err(|e| format!("in the baseline report: {e}"))?;
            let mut out = Vec::with_capacity(values.len());
            for (i, (target, v)) in values.into_iter().enumerate() {
                // Route scope: one target each, named after each report's route.
                let b = if rule.scope == Scope::Route {
                    base_values.get(i).map(|x| x.1)
                } else {
                    base_values.iter().find(|x| x.0 == target).map(|x| x.1)
                };
                let Some(b) = b else {
                    return Err(format!("the baseline report has no `{target}`"));
                };
                if b == 0.0 {
                    return Err(format!(
                        "{} of {target} is 0 in the baseline: no relative change",
                        rule.metric
                    ));
                }
                let change = (v - b) / b.abs() * 100.0;
                if !change.is_finite() {
                    return Err(format!(
                        "{} of {target} changes from {} to {}: the relative change is beyond \
                         the float range, so it cannot be checked against a limit",
                        rule.metric,
                        crate::render::num_exact(b),
                        crate::render::num_exact(v)
                    ));
                }
                out.push((
                    target,
                    match kind {
                        BaselineLimit::Drop => 0.0 - change,
                        BaselineLimit::Rise => change,
                    },
                ));
            }
            out
        }
    };
    Ok(pick_worst(rule, values)
        .into_iter()
        .map(|(target, value)| judge(rule, target, value))
        .collect())
}

/// The (target, value) pairs a rule judges in one report: every target of its scope, or the
/// worst one for a `worst_*` scope. (No baseline: the values of the metric itself.)
pub fn scoped_values(rule: &Rule, report: &Report) -> Result<Vec<(String, f64)>, String> {
    target_values(rule, report).map(|v| pick_worst(rule, v))
}

/// A `worst_*` scope's one target (the smallest value for `min`, the largest for `max`); the
/// values unchanged for other scopes.
fn pick_worst(rule: &Rule, values: Vec<(String, f64)>) -> Vec<(String, f64)> {
    match rule.scope {
        Scope::WorstBearing | Scope::WorstRow => {
            // Strict comparison keeps the first of equal values (deterministic).
            let mut worst = values[0].clone();
            for (t, v) in &values[1..] {
                if rule.comparator.is_worse(*v, worst.1) {
                    worst = (t.clone(), *v);
                }
            }
            vec![worst]
        }
        _ => values,
    }
}

/// The error of a rule that cannot be evaluated, located at the rule in its file.
pub fn rule_error(rules: &RuleSet, rule: &Rule, msg: &str) -> InputError {
    let mut e = InputError::new(format!("rule `{}`: {msg}", rule.id)).in_file(&rules.origin);
    if let Some((l, c)) = rule.location {
        e = e.at(l, c);
    }
    e
}

/// (target label, value) for every target of the rule's scope, in report order (before a
/// `worst_*` scope picks one).
fn target_values(rule: &Rule, report: &Report) -> Result<Vec<(String, f64)>, String> {
    if report.bearings.is_empty() {
        return Err("the report has no bearings".into());
    }
    let bearing = |id: &str| {
        report.bearings.iter().find(|b| b.id == id).ok_or_else(|| {
            let ids: Vec<&str> = report.bearings.iter().map(|b| b.id.as_str()).collect();
            format!(
                "the report has no bearing `{id}`; it has {}",
                ids.join(", ")
            )
        })
    };
    // (target label, value) for every target of the scope, in report order.
    let values: Vec<(String, f64)> = match &rule.scope {
        Scope::EachBearing | Scope::WorstBearing => report
            .bearings
            .iter()
            .map(|b| -> Result<(String, f64), String> {
                Ok((
                    b.id.clone(),
                    bearing_value(&rule.metric, rule.comparator, b, report)?,
                ))
            })
            .collect::<Result<_, String>>()?,
        Scope::Bearing(id) => {
            let b = bearing(id.as_str())?;
            vec![(
                b.id.clone(),
                bearing_value(&rule.metric, rule.comparator, b, report)?,
            )]
        }
        Scope::EachRow | Scope::WorstRow => {
            let mut v = Vec::new();
            for b in &report.bearings {
                for r in &b.rows {
                    v.push((
                        format!("{}.row{}", b.id, r.row),
                        row_value(&rule.metric, rule.comparator, b, r)?,
                    ));
                }
            }
            v
        }
        Scope::Row { bearing: id, row } => {
            let b = bearing(id.as_str())?;
            let r = b
                .rows
                .iter()
                .find(|r| r.row == *row)
                .ok_or_else(|| format!("bearing `{id}` has no row {row} in the report"))?;
            vec![(
                format!("{id}.row{row}"),
                row_value(&rule.metric, rule.comparator, b, r)?,
            )]
        }
        Scope::Route => vec![(
            report.route.name.clone(),
            route_value(&rule.metric, report)?,
        )],
    };
    if values.is_empty() {
        return Err("the report's bearings have no rows".into());
    }
    if let Some((t, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
        return Err(format!(
            "{} of {t} is {v}, not a finite number",
            rule.metric
        ));
    }
    Ok(values)
}

fn judge(rule: &Rule, target: String, value: f64) -> Check {
    judge_against(rule, target, value, rule.comparator, rule.limit)
}

/// The check of `value` at `target` against `comparator` `limit` (the rule's own, or a study's
/// pass probability), with the rule's severity, metric label and source.
pub fn judge_against(
    rule: &Rule,
    target: String,
    value: f64,
    comparator: Comparator,
    limit: f64,
) -> Check {
    let (ok, signed) = match comparator {
        Comparator::Min => (value >= limit, value - limit),
        Comparator::Max => (value <= limit, limit - value),
    };
    let margin_pct = (limit != 0.0).then(|| signed / limit.abs() * 100.0);
    let verdict = match (ok, rule.severity) {
        (true, _) => Verdict::Pass,
        (false, Severity::Error) => Verdict::Fail,
        (false, Severity::Warning) => Verdict::Warn,
    };
    Check {
        rule_id: rule.id.clone(),
        description: rule.description.clone(),
        metric: match rule.baseline {
            None => rule.metric.to_string(),
            Some(b) => format!("{} {}", rule.metric, b.label()),
        },
        unit: match rule.baseline {
            None => rule.metric.name().unit(),
            Some(_) => "%",
        },
        severity: rule.severity,
        scope: rule.scope.to_string(),
        target,
        value,
        comparator,
        limit,
        margin_pct,
        verdict,
        source: rule.source.clone(),
    }
}

fn bearing_value(
    m: &Metric,
    comparator: Comparator,
    b: &BearingReport,
    report: &Report,
) -> Result<f64, String> {
    Ok(match *m {
        Metric::L10Km => b.l10_km,
        Metric::L10Years => b.l10_years,
        Metric::L10Iso281Km => b.l10_iso281_km,
        Metric::LnmKm { reliability_pct } => match reliability_pct {
            Some(r) if r != report.reliability_pct => {
                let a1 =
                    crate::life::iso281::a1(r, "reliability_pct").map_err(|e| e.to_string())?;
                a1 * b.a_iso * b.l10_km
            }
            _ => b.lnm_km,
        },
        Metric::PEqKn => b.p_eq_n / 1000.0,
        Metric::PeakOuterContactLoadKn => b.peak_outer_contact_load_n / 1000.0,
        Metric::PeakContactStressMpa => b.peak_contact_stress_mpa,
        Metric::StaticSafetyS0 => b.static_safety_s0,
        Metric::ExceedanceCycles { level_kn, per } => {
            if b.rows.is_empty() {
                return Err(format!("bearing `{}` has no rows in the report", b.id));
            }
            let mut sum = 0.0;
            for r in &b.rows {
                sum += exceedance_for(comparator, &r.exceedance, level_kn, per)
                    .map_err(|e| format!("{}.row{}: {e}", b.id, r.row))?;
            }
            sum
        }
        Metric::DamagePerReprofilingCycle => b.damage_per_reprofiling_cycle,
        // Rule validation gives the route metrics only `scope: route`.
        Metric::WheelContactLossPct
        | Metric::MaxWheelContactLossPct
        | Metric::WheelUnloadingRatio => {
            return Err(format!(
                "metric `{}` belongs to the route: use `scope: route`",
                m.name().as_str()
            ))
        }
    })
}

/// A route-level (wheel–rail) metric of the report.
fn route_value(m: &Metric, report: &Report) -> Result<f64, String> {
    let v = match *m {
        Metric::WheelContactLossPct => report.wheel_contact_loss_pct(),
        Metric::MaxWheelContactLossPct => report.max_wheel_contact_loss_pct(),
        Metric::WheelUnloadingRatio => report.max_wheel_unloading_ratio(),
        _ => {
            return Err(format!(
                "metric `{}` is per bearing, not a route metric",
                m.name().as_str()
            ))
        }
    };
    v.ok_or_else(|| {
        "the report has no wheel–rail data for every condition (it was made before simulation-model \
         revision 2): run the route again with this axlelife"
            .to_string()
    })
}

fn row_value(
    m: &Metric,
    comparator: Comparator,
    b: &BearingReport,
    r: &RowReport,
) -> Result<f64, String> {
    Ok(match *m {
        Metric::L10Km => r.l10_km,
        Metric::PeakOuterContactLoadKn => r.peak_outer_contact_load_n / 1000.0,
        Metric::PeakContactStressMpa => r.peak_contact_stress_mpa,
        Metric::ExceedanceCycles { level_kn, per } => {
            exceedance_for(comparator, &r.exceedance, level_kn, per)
                .map_err(|e| format!("{}.row{}: {e}", b.id, r.row))?
        }
        // Rule validation refuses row scopes for the other metrics.
        _ => {
            return Err(format!(
                "metric `{}` has no row-level value",
                m.name().as_str()
            ))
        }
    })
}

/// [`exceedance`] for a rule with `comparator`. Above the table's top level (the level reached
/// once in the design life, or just above the largest counted peak when the fitted tail is
/// bounded) the curve can only fall further, so for a `max` rule the count at the top is a valid
/// upper bound and is used: the rule passes when even the bound is within the limit. A `min`
/// rule above the table cannot be decided and stays an error.
pub fn exceedance_for(
    comparator: Comparator,
    table: &[ExceedancePoint],
    level_kn: f64,
    per: Per,
) -> Result<f64, String> {
    let top = table.iter().max_by(|a, b| a.level_n.total_cmp(&b.level_n));
    match top {
        Some(t) if comparator == Comparator::Max && level_kn * 1000.0 > t.level_n => {
            Ok(match per {
                Per::Per1000Km => t.cycles_per_1000_km,
                Per::DesignLife => t.cycles_design_life,
            })
        }
        _ => exceedance(table, level_kn, per),
    }
}

/// Cycles reaching `level_kn`, interpolated log-linearly in the count between the table's two
/// neighbouring levels (exceedance curves are close to straight on a log scale); linear where a
/// neighbour's count is 0. A level outside the table is an error, never a silent 0.
pub fn exceedance(table: &[ExceedancePoint], level_kn: f64, per: Per) -> Result<f64, String> {
    let count = |p: &ExceedancePoint| match per {
        Per::Per1000Km => p.cycles_per_1000_km,
        Per::DesignLife => p.cycles_design_life,
    };
    let mut pts: Vec<(f64, f64)> = table
        .iter()
        .map(|p| (p.level_n / 1000.0, count(p)))
        .collect();
    if pts.is_empty() {
        return Err("the exceedance table is empty".into());
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
    if !(lo..=hi).contains(&level_kn) {
        return Err(format!(
            "level_kn = {level_kn} is outside the exceedance table ({lo} – {hi} kN)"
        ));
    }
    if let Some(&(_, n)) = pts.iter().find(|p| p.0 == level_kn) {
        return Ok(n);
    }
    let i = pts.partition_point(|p| p.0 < level_kn);
    let ((l0, n0), (l1, n1)) = (pts[i - 1], pts[i]);
    let t = (level_kn - l0) / (l1 - l0);
    Ok(if n0 > 0.0 && n1 > 0.0 {
        (n0.ln() + t * (n1.ln() - n0.ln())).exp()
    } else {
        n0 + t * (n1 - n0)
    })
}

/// The verdicts of an evaluated rule set, field for field what `check --format json` prints.
pub fn verdicts(o: &Outcome) -> Verdicts {
    let s = o.summary();
    Verdicts {
        rules_name: o.rules_name.clone(),
        rules_file: o.rules_file.clone(),
        summary: VerdictSummary {
            checks: s.checks,
            passed: s.passed,
            failed: s.failed,
            warnings: s.warnings,
        },
        exit_code: o.exit_code(),
        checks: o
            .checks
            .iter()
            .map(|c| VerdictCheck {
                rule_id: c.rule_id.clone(),
                description: c.description.clone(),
                metric: c.metric.clone(),
                unit: c.unit.to_string(),
                severity: json_str(&c.severity),
                scope: c.scope.clone(),
                target: c.target.clone(),
                value: c.value,
                comparator: json_str(&c.comparator),
                limit: c.limit,
                margin_pct: c.margin_pct,
                verdict: json_str(&c.verdict),
                source: c.source.clone(),
            })
            .collect(),
    }
}

/// A unit enum as its JSON string (through serde, so exactly what `check --format json` prints).
fn json_str<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(e) => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(level_kn: f64, n: f64) -> ExceedancePoint {
        ExceedancePoint {
            level_n: level_kn * 1000.0,
            cycles_per_1000_km: n,
            cycles_design_life: n * 1000.0,
            basis: "counted".into(),
            level_lower_n: None,
            level_upper_n: None,
        }
    }

    #[test]
    fn exceedance_interpolates_log_linearly() {
        let t = [pt(20.0, 1000.0), pt(10.0, 1e5), pt(30.0, 0.0)];
        let p = Per::Per1000Km;
        assert_eq!(exceedance(&t, 10.0, p), Ok(1e5));
        assert!((exceedance(&t, 15.0, p).unwrap() - 1e4).abs() < 1e-6);
        assert!((exceedance(&t, 15.0, Per::DesignLife).unwrap() - 1e7).abs() < 1e-3);
        // Linear towards a zero count.
        assert!((exceedance(&t, 25.0, p).unwrap() - 500.0).abs() < 1e-9);
        // Above the table: the top count bounds a `max` rule; a `min` rule cannot be decided.
        assert_eq!(exceedance_for(Comparator::Max, &t, 31.0, p), Ok(0.0));
        assert_eq!(
            exceedance_for(Comparator::Max, &t[..2], 31.0, p),
            Ok(1000.0)
        );
        assert!(exceedance_for(Comparator::Min, &t, 31.0, p).is_err());
        let e = exceedance(&t, 31.0, p).unwrap_err();
        assert!(e.contains("10 – 30 kN"), "{e}");
        assert!(exceedance(&[], 1.0, p).is_err());
    }
}
