//! `plan --uncertainty`: the interval sweep at every sample of the route's uncertainty design.
//!
//! The recommendation is taken over the samples: at each interval the rules are judged as
//! `axlelife uncertainty` judges them (a plain rule at its worst sample, a `quantile` rule at
//! its percentile, a `min_pass_probability` rule by the share of passing samples), and the
//! usual recommendation (the longest passing interval, or the cheapest with costs) is made from
//! those verdicts. Each sample's own recommendation, with the study statistics read as plain
//! rules in that one sample, shows how the choice moves across the samples.

use super::{build, IntervalResult, Plan};
use crate::route::condition::ConditionResult;
use crate::route::execute::ExecutionStats;
use crate::route::{self, sweep};
use crate::rules::{RuleSet, Verdict};
use crate::uncertainty::{verdicts, RuleProbability};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::time::Instant;

/// plan.json `uncertainty`: the study behind the recommendation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanUncertainty {
    /// `lhs`: a Latin hypercube.
    pub method: String,
    pub samples: usize,
    pub seed: u64,
    pub inputs: Vec<crate::config::uncertainty::UncertainInput>,
    /// The recommendation of the route's own values (the plan's rows), study statistics read
    /// as plain rules; absent when no interval passes there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nominal_recommended_interval_km: Option<f64>,
    /// Per interval (order of `intervals_km`): the rules judged over the samples.
    pub intervals: Vec<StudyInterval>,
    /// Each sample's own recommendation (order of the design); null where none of its
    /// intervals passes.
    pub sample_recommended_km: Vec<Option<f64>>,
    /// How many samples recommend each interval (order of `intervals_km`).
    pub sample_recommendation_counts: Vec<usize>,
    /// Samples in which no interval passes.
    pub samples_with_none_feasible: usize,
    /// Every sample: its input values (order of `inputs`).
    pub sample_values: Vec<Vec<f64>>,
}

/// One interval judged over the samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyInterval {
    pub interval_km: f64,
    /// Every error-severity rule passes over the samples.
    pub passes: bool,
    pub failed_rules: Vec<String>,
    pub warning_rules: Vec<String>,
    /// Each rule's share of samples in which all its targets pass.
    pub rules: Vec<RuleProbability>,
}

/// The samples of a study with their sweeps.
pub struct StudySweeps<'a> {
    pub inputs: &'a [crate::config::uncertainty::UncertainInput],
    pub seed: u64,
    /// `values[sample][input]`.
    pub values: &'a [Vec<f64>],
    /// Every sample's route and sweep (order of `values`).
    pub sweeps: &'a [(route::RouteInputs, sweep::Sweep)],
}

/// What every sample's aggregation needs from the run.
pub struct Execution<'a> {
    pub by_id: &'a HashMap<&'a str, &'a ConditionResult>,
    pub stats: &'a ExecutionStats,
    pub threads: usize,
    pub start: Instant,
}

/// Judge `plan` (made from the route's own values with [`plain_rules`]) over the samples and
/// replace its recommendation with the study's; the study goes into `plan.uncertainty`.
pub fn apply(
    plan: &mut Plan,
    rules: &RuleSet,
    study: &StudySweeps,
    run: &Execution,
    costs: Option<&build::CostSource>,
) -> crate::Result<()> {
    let plain = plain_rules(rules);
    let n_intervals = plan.intervals_km.len();
    let mut per_interval: Vec<Vec<verdicts::SampleValues>> = vec![Vec::new(); n_intervals];
    let mut sample_recommended_km = Vec::with_capacity(study.sweeps.len());
    for (inputs, sw) in study.sweeps {
        let reports = build::interval_reports(sw, run.by_id, run.stats, run.threads, run.start)?;
        let own = build::plan_from_reports(
            inputs,
            sw,
            &plan.intervals_km,
            &plain,
            &reports,
            run.stats,
            run.threads,
            run.start,
            costs,
        )?;
        sample_recommended_km.push(own.recommended_interval_km);
        for (k, r) in reports.iter().enumerate() {
            per_interval[k].push(verdicts::sample_values(rules, r));
        }
    }
    let intervals = per_interval
        .iter()
        .zip(&plan.intervals_km)
        .map(|(values, &km)| study_interval(rules, values, km, &plan.route))
        .collect::<crate::Result<Vec<_>>>()?;
    let rows = study_rows(&plan.intervals, &intervals);
    let rec = super::recommend(&rows, plan.costs.as_ref().map(|c| c.currency.as_str()));
    let nominal = plan.recommended_interval_km;
    plan.recommended_interval_km = rec.interval_km;
    plan.recommendation = format!(
        "over the {} samples of the uncertainty design: {}",
        study.values.len(),
        rec.text
    );
    plan.recommendation_reason = rec.reason.into();
    plan.limiting_rules = rec.limiting_rules;
    let counts = plan
        .intervals_km
        .iter()
        .map(|km| {
            sample_recommended_km
                .iter()
                .filter(|r| **r == Some(*km))
                .count()
        })
        .collect();
    plan.uncertainty = Some(PlanUncertainty {
        method: "lhs".into(),
        samples: study.values.len(),
        seed: study.seed,
        inputs: study.inputs.to_vec(),
        nominal_recommended_interval_km: nominal,
        intervals,
        samples_with_none_feasible: sample_recommended_km.iter().filter(|r| r.is_none()).count(),
        sample_recommended_km,
        sample_recommendation_counts: counts,
        sample_values: study.values.to_vec(),
    });
    Ok(())
}

/// The rules with their study statistics dropped: what one report (the nominal plan, one
/// sample's own plan) can judge.
pub fn plain_rules(rules: &RuleSet) -> RuleSet {
    let mut plain = rules.clone();
    for r in &mut plain.rules {
        r.study = None;
    }
    plain
}

fn study_interval(
    rules: &RuleSet,
    values: &[verdicts::SampleValues],
    interval_km: f64,
    route: &str,
) -> crate::Result<StudyInterval> {
    let outcome = verdicts::evaluate_values(rules, values, route)?;
    let results = super::rule_results(rules, &outcome);
    let failed_rules = super::rule_ids(&results, Verdict::Fail);
    Ok(StudyInterval {
        interval_km,
        passes: failed_rules.is_empty(),
        failed_rules,
        warning_rules: super::rule_ids(&results, Verdict::Warn),
        rules: verdicts::pass_probabilities(rules, values)?,
    })
}

/// The nominal rows with the study's verdicts, for the recommendation (costs and lives stay the
/// nominal ones).
fn study_rows(nominal: &[IntervalResult], study: &[StudyInterval]) -> Vec<IntervalResult> {
    nominal
        .iter()
        .zip(study)
        .map(|(r, s)| IntervalResult {
            passes: s.passes,
            failed_rules: s.failed_rules.clone(),
            warning_rules: s.warning_rules.clone(),
            ..r.clone()
        })
        .collect()
}
