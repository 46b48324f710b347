//! A maintenance plan from simulated results: per interval of a sweep, the route report
//! aggregated as `run` aggregates it, the rules evaluated on it, and the recommendation.

use super::{Plan, PLAN_KIND, PLAN_SCHEMA_VERSION};
use crate::route::condition::ConditionResult;
use crate::route::execute::ExecutionStats;
use crate::route::{self, sweep};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;
use std::time::Instant;

/// How the cycle average is integrated (plan.json `quadrature`).
const QUADRATURE: &str = "cycle-averaged damage rate (1/I)∫₀ᴵ d(m) dm by the trapezoid rule on \
    the route's common polygon-mileage grid k·g (independent of the interval I, so every interval \
    reuses the same simulated states), with the last partial panel closed by linear interpolation \
    between the grid nodes around I; error −(I g²/12)·d̄'' per cycle; against a grid of g/8 on a \
    strongly convex stand-in damage rate (66× between turned and 80 µm wheels) 0.5–4.0 % \
    (route::expand tests), the simulated rates vary far less over the cycle";

/// Per interval, aggregate the route report from the simulated results (`by_id`, every id of
/// the sweep) exactly as `run` does, evaluate the rules, and assemble the plan. With
/// `interval_reports`, each interval's full report is also written to
/// `<dir>/intervals/<km>/`. Shared by `plan` and `merge`.
#[allow(clippy::too_many_arguments)]
pub fn build_plan(
    inputs: &route::RouteInputs,
    sw: &sweep::Sweep,
    intervals: &[f64],
    rules: &crate::rules::RuleSet,
    by_id: &HashMap<&str, &ConditionResult>,
    stats: &ExecutionStats,
    threads: usize,
    start: Instant,
    interval_reports: Option<&Path>,
) -> crate::Result<Plan> {
    let name = inputs.route.value.name.clone();
    let (rel_pct, rel_source) =
        super::replacement_reliability(rules, inputs.route.value.reliability_pct);
    let mut rows = Vec::with_capacity(sw.points.len());
    let mut seeds = BTreeSet::new();
    for p in &sw.points {
        let res = p
            .expansion
            .ids
            .iter()
            .map(|id| {
                by_id.get(id.as_str()).map(|r| (*r).clone()).ok_or_else(|| {
                    crate::Error::Other(format!(
                        "interval {:.0} km needs condition {id}, which has no result",
                        p.interval_km
                    ))
                })
            })
            .collect::<crate::Result<Vec<_>>>()?;
        let report = route::aggregate::aggregate(
            &p.inputs,
            &p.expansion,
            &res,
            stats,
            threads,
            start.elapsed().as_secs_f64(),
        )?;
        seeds.extend(report.seeds.iter().copied());
        let outcome = crate::rules::evaluate(rules, &report)?;
        if let Some(dir) = interval_reports {
            crate::report::write_all(
                &report,
                &dir.join("intervals").join(format!("{:.0}", p.interval_km)),
            )?;
        }
        rows.push(super::interval_result(
            &report,
            rules,
            &outcome,
            &p.expansion.nodes,
            rel_pct,
        )?);
    }
    let (recommended, recommendation, limiting) = super::recommend(&rows);
    Ok(Plan {
        schema_version: PLAN_SCHEMA_VERSION,
        kind: PLAN_KIND.into(),
        tool: crate::report::ToolInfo {
            name: "axlelife".into(),
            version: route::TOOL_VERSION.into(),
            model_revision: route::MODEL_REVISION,
        },
        route: name.clone(),
        input_digest: inputs.input_digest.clone(),
        rules_name: rules.name.clone(),
        rules_file: rules.origin.display().to_string(),
        intervals_km: intervals.to_vec(),
        polygon_grid_km: inputs.route.value.wheels.polygon_grid_km,
        quadrature: QUADRATURE.into(),
        replacement_reliability_pct: rel_pct,
        replacement_reliability_source: rel_source,
        recommended_interval_km: recommended,
        recommendation,
        limiting_rules: limiting,
        intervals: rows,
        conditions: sw.conditions.len(),
        seeds: seeds.into_iter().collect(),
        from_measured: inputs
            .measured_wheels
            .as_ref()
            .map(|m| super::FromMeasured {
                file: m.path.display().to_string(),
                sha256: m.sha256.clone(),
                km_since_reprofiling: m.km_since_reprofiling,
                meaning: "each interval is the km from the measurement until reprofiling; the \
                          polygon grows from the measured amplitudes by the route's growth law."
                    .into(),
            }),
        timing: crate::report::Timing {
            wall_time_s: start.elapsed().as_secs_f64(),
            conditions_simulated: stats.simulated,
            conditions_from_cache: stats.from_cache,
            simulated_s: stats.simulated_s,
            threads,
            corrupt_cache_entries: stats.corrupt.clone(),
            command_line: std::env::args().collect(),
        },
    })
}
