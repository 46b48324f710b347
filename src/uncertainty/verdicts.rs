//! Acceptance rules judged over the samples of a study (rules/README.md, "Uncertainty
//! studies"):
//!
//! - a plain rule must hold in every sample: it is judged at its worst sample (the smallest
//!   value for `min`, the largest for `max`);
//! - `quantile: q` judges the metric's q-th percentile over the samples (type 7, as the
//!   study's spreads) against the limit;
//! - `min_pass_probability: p` judges the share of samples in which the rule passes against p.
//!
//! Every scope is kept: `each_bearing` gives one check per bearing, each over that bearing's
//! values in all samples; a `worst_*` scope takes each sample's worst target first, so its
//! statistic is that of the worst bearing whichever bearing it is.

use super::stats;
use crate::report::Report;
use crate::rules::{self, Check, Comparator, Outcome, Rule, RuleSet, StudyStatistic};

/// One sample's values of every rule (rule order): each rule's (target, value) pairs
/// ([`rules::scoped_values`]), or why the rule cannot be evaluated on the sample's report.
/// All a study keeps of a sample's report to judge the rules.
pub type SampleValues = Vec<Result<Vec<(String, f64)>, String>>;

/// Every rule's values in `report`.
pub fn sample_values(set: &RuleSet, report: &Report) -> SampleValues {
    set.rules
        .iter()
        .map(|rule| {
            if rule.baseline.is_some() {
                Err(
                    "a change against a baseline is checked on one report (`check \
                     --baseline`), not over an uncertainty study"
                        .into(),
                )
            } else {
                rules::scoped_values(rule, report)
            }
        })
        .collect()
}

/// Every rule of `set` over the samples' reports (at least one), in rule order then target
/// order. Rules that cannot be evaluated are input errors located at the rule, all at once.
pub fn evaluate(set: &RuleSet, reports: &[Report]) -> crate::Result<Outcome> {
    let values: Vec<SampleValues> = reports.iter().map(|r| sample_values(set, r)).collect();
    let route = reports
        .first()
        .map_or_else(String::new, |r| r.route.name.clone());
    evaluate_values(set, &values, &route)
}

/// [`evaluate`] from every sample's [`SampleValues`].
pub fn evaluate_values(
    set: &RuleSet,
    samples: &[SampleValues],
    route: &str,
) -> crate::Result<Outcome> {
    let mut checks = Vec::new();
    let mut errors = Vec::new();
    for (k, rule) in set.rules.iter().enumerate() {
        match rule_values(samples, k).and_then(|v| rule_checks(rule, &v)) {
            Ok(mut c) => checks.append(&mut c),
            Err(msg) => errors.push(rules::rule_error(set, rule, &msg)),
        }
    }
    if !errors.is_empty() {
        return Err(crate::Error::Input(errors));
    }
    Ok(Outcome {
        rules_name: set.name.clone(),
        rules_file: set.origin.display().to_string(),
        route: route.to_string(),
        checks,
    })
}

/// Each rule's share of samples in which every target of its scope meets the limit.
pub fn pass_probabilities(
    set: &RuleSet,
    samples: &[SampleValues],
) -> crate::Result<Vec<super::RuleProbability>> {
    set.rules
        .iter()
        .enumerate()
        .map(|(k, rule)| {
            let values = rule_values(samples, k)
                .map_err(|e| crate::Error::Input(vec![rules::rule_error(set, rule, &e)]))?;
            let passes = values
                .iter()
                .filter(|v| {
                    v.iter()
                        .all(|(_, x)| !rule.comparator.is_worse(*x, rule.limit))
                })
                .count();
            Ok(super::RuleProbability {
                rule_id: rule.id.clone(),
                pass_probability: passes as f64 / values.len() as f64,
            })
        })
        .collect()
}

/// Rule `k`'s values in every sample, or the first sample's reason it cannot be evaluated.
fn rule_values(samples: &[SampleValues], k: usize) -> Result<Vec<&[(String, f64)]>, String> {
    if samples.is_empty() {
        return Err("the study has no samples".into());
    }
    samples
        .iter()
        .enumerate()
        .map(|(s, v)| {
            v[k].as_deref()
                .map_err(|e| format!("sample {}: {e}", s + 1))
        })
        .collect()
}

fn rule_checks(rule: &Rule, values: &[&[(String, f64)]]) -> Result<Vec<Check>, String> {
    let n_targets = values[0].len();
    if let Some(s) = values.iter().position(|v| v.len() != n_targets) {
        return Err(format!(
            "sample {} has {} targets for the rule's scope, sample 1 has {n_targets}",
            s + 1,
            values[s].len()
        ));
    }
    Ok((0..n_targets)
        .map(|t| {
            let column: Vec<(&str, f64)> =
                values.iter().map(|v| (v[t].0.as_str(), v[t].1)).collect();
            target_check(rule, &column)
        })
        .collect())
}

/// The check of one target from its (label, value) in every sample.
fn target_check(rule: &Rule, column: &[(&str, f64)]) -> Check {
    let n = column.len();
    let samples = if n == 1 { "sample" } else { "samples" };
    match rule.study {
        None => {
            let mut worst = column[0];
            for &c in &column[1..] {
                if rule.comparator.is_worse(c.1, worst.1) {
                    worst = c;
                }
            }
            let mut c =
                rules::judge_against(rule, worst.0.into(), worst.1, rule.comparator, rule.limit);
            c.metric = format!("{} (worst of {n} {samples})", c.metric);
            c
        }
        Some(StudyStatistic::Quantile(q)) => {
            let x: Vec<f64> = column.iter().map(|c| c.1).collect();
            let value = stats::quantile(&stats::sorted(&x), q / 100.0);
            let label = nearest_label(column, value);
            let mut c =
                rules::judge_against(rule, label.into(), value, rule.comparator, rule.limit);
            c.metric = format!("{} (p{} of {n} {samples})", c.metric, crate::render::num(q));
            c
        }
        Some(StudyStatistic::PassProbability(p)) => {
            let passed = column
                .iter()
                .filter(|c| !rule.comparator.is_worse(c.1, rule.limit))
                .count();
            let label = if column.iter().all(|c| c.0 == column[0].0) {
                column[0].0
            } else {
                rule_scope_label(rule)
            };
            let share = passed as f64 / n as f64;
            let mut c = rules::judge_against(rule, label.into(), share, Comparator::Min, p);
            c.metric = format!(
                "P({} {} {}) over {n} {samples}",
                c.metric,
                rule.comparator.symbol(),
                crate::render::num(rule.limit)
            );
            c.unit = "";
            c
        }
    }
}

/// The target of the sample whose value is nearest `value` (the first of equals): which
/// bearing a `worst_*` quantile speaks of.
fn nearest_label<'a>(column: &[(&'a str, f64)], value: f64) -> &'a str {
    let mut best = column[0];
    for &c in &column[1..] {
        if (c.1 - value).abs() < (best.1 - value).abs() {
            best = c;
        }
    }
    best.0
}

/// A `worst_*` scope's name, for a pass probability whose worst target moves between samples.
fn rule_scope_label(rule: &Rule) -> &'static str {
    if rule.scope.is_row() {
        "worst_row"
    } else {
        "worst_bearing"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture;

    fn set(yaml: &str) -> RuleSet {
        rules::parse(yaml, "t.yaml".as_ref()).unwrap()
    }

    /// Reports whose bearings' L10 are scaled by `f` per sample.
    fn samples(factors: &[f64]) -> Vec<Report> {
        factors
            .iter()
            .map(|f| {
                let mut r = fixture::sample_report();
                for b in &mut r.bearings {
                    b.l10_km *= f;
                }
                r
            })
            .collect()
    }

    const HEAD: &str = "version: 1\nrules:\n";

    #[test]
    fn plain_rules_hold_in_every_sample_and_quantiles_interpolate() {
        let reports = samples(&[1.0, 0.5, 2.0, 1.5, 0.8]);
        let worst = reports
            .iter()
            .map(|r| {
                r.bearings
                    .iter()
                    .map(|b| b.l10_km)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect::<Vec<_>>();
        let limit = worst[0] * 0.7;
        let rule = |extra: &str| {
            format!(
                "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
                 scope: worst_bearing, min: {limit}{extra}}}\n"
            )
        };
        // Plain: the worst sample (factor 0.5) fails a limit at 0.7 of the nominal.
        let o = evaluate(&set(&rule("")), &reports).unwrap();
        assert_eq!(o.checks.len(), 1);
        assert_eq!(o.checks[0].value, worst[1]);
        assert_eq!(o.checks[0].verdict, rules::Verdict::Fail);
        assert!(o.checks[0].metric.contains("worst of 5 samples"));
        // p25 of the factors {0.5, 0.8, 1, 1.5, 2} (type 7: h = 1) is 0.8 → passes.
        let o = evaluate(&set(&rule(", quantile: 25")), &reports).unwrap();
        assert!((o.checks[0].value / worst[0] - 0.8).abs() < 1e-12);
        assert_eq!(o.checks[0].verdict, rules::Verdict::Pass);
        // p10: h = 0.4 → 0.5 + 0.4 · 0.3 = 0.62 < 0.7 → fails.
        let o = evaluate(&set(&rule(", quantile: 10")), &reports).unwrap();
        assert!((o.checks[0].value / worst[0] - 0.62).abs() < 1e-12);
        assert_eq!(o.checks[0].verdict, rules::Verdict::Fail);
    }

    #[test]
    fn pass_probability_counts_the_passing_samples_per_target() {
        let reports = samples(&[1.0, 0.5, 2.0, 1.5]);
        let b0 = reports[0].bearings[0].l10_km;
        let yaml = |p: f64| {
            format!(
                "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
                 scope: each_bearing, min: {}, min_pass_probability: {p}}}\n",
                b0 * 0.9
            )
        };
        let o = evaluate(&set(&yaml(0.75)), &reports).unwrap();
        assert_eq!(o.checks.len(), reports[0].bearings.len());
        // Bearing 0: factors 1, 2, 1.5 pass and 0.5 fails → 0.75.
        assert_eq!(o.checks[0].value, 0.75);
        assert_eq!(o.checks[0].target, reports[0].bearings[0].id);
        assert_eq!(o.checks[0].verdict, rules::Verdict::Pass);
        let o = evaluate(&set(&yaml(0.8)), &reports).unwrap();
        assert_eq!(o.checks[0].verdict, rules::Verdict::Fail);
        assert!(o.checks[0].metric.starts_with("P(l10_km ≥"));
    }

    #[test]
    fn a_study_rule_on_one_report_and_a_baseline_rule_on_a_study_are_errors() {
        let q = set(&format!(
            "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
             scope: each_bearing, min: 1, quantile: 5}}\n"
        ));
        let e = rules::evaluate(&q, &fixture::sample_report())
            .unwrap_err()
            .to_string();
        assert!(e.contains("uncertainty study"), "{e}");
        let b = set(&format!(
            "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
             scope: each_bearing, max_drop_pct_vs_baseline: 5}}\n"
        ));
        let e = evaluate(&b, &samples(&[1.0])).unwrap_err().to_string();
        assert!(e.contains("baseline"), "{e}");
    }

    #[test]
    fn study_fields_are_validated_with_their_location() {
        for (extra, needle) in [
            ("quantile: 101", "[0, 100]"),
            ("min_pass_probability: 0", "(0, 1]"),
            ("quantile: 5, min_pass_probability: 0.9", "not both"),
        ] {
            let yaml = format!(
                "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
                 scope: each_bearing, min: 1, {extra}}}\n"
            );
            let e = rules::parse(&yaml, "t.yaml".as_ref())
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle) && e.contains("t.yaml:3"), "{extra}: {e}");
        }
        let yaml = format!(
            "{HEAD}  - {{id: a, description: d, source: s, metric: l10_km, \
             scope: each_bearing, max_drop_pct_vs_baseline: 5, quantile: 5}}\n"
        );
        let e = rules::parse(&yaml, "t.yaml".as_ref())
            .unwrap_err()
            .to_string();
        assert!(e.contains("baseline"), "{e}");
    }
}
