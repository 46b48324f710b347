//! A maintenance plan from simulated results: per interval of a sweep, the route report
//! aggregated as `run` aggregates it, the rules evaluated on it, and the recommendation.

use super::{cost, Plan, PLAN_KIND, PLAN_SCHEMA_VERSION};
use crate::config::MaintenanceSpec;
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

/// The maintenance costs of a plan and where they came from.
#[derive(Debug, Clone)]
pub struct CostSource {
    pub spec: MaintenanceSpec,
    /// `route maintenance block`, or the `--costs` file as given.
    pub source: String,
}

impl CostSource {
    /// The route's own `maintenance:` block, if it has one.
    pub fn of_route(inputs: &route::RouteInputs) -> Option<CostSource> {
        inputs
            .route
            .value
            .maintenance
            .clone()
            .map(|spec| CostSource {
                spec,
                source: "route maintenance block".into(),
            })
    }
}

/// The cost model in words (plan.json `costs.model`).
const COST_MODEL: &str = "per car-km: reprofiling = (4 wheelsets × reprofiling.cost + \
    downtime_h × downtime_cost_per_h) × reprofilings per wheelset life / wheelset life; wheel = \
    4 × wheel.renewal_cost / wheelset life; bearing = 8 × bearing.renewal_cost / replacement_km; \
    risk = contact_loss_cost_per_pct × the distance-weighted share of running with a wheel off \
    the rail (%). Cut per reprofiling = base_cut_mm + cut_per_polygon_depth × the worst wheel's \
    peak-to-peak radial polygon depth at reprofiling; the wheelset is reprofiled while a cut \
    keeps it at or above limit_diameter_mm, runs one more cycle if its wear allows, and is \
    renewed (whole cycles: the costs step where the count of reprofilings changes)";

/// Cost and consumption of every interval into `rows` (same order as the sweep's points).
fn add_costs(
    costs: &CostSource,
    sw: &sweep::Sweep,
    rows: &mut [super::IntervalResult],
) -> crate::Result<f64> {
    let mut cheapest = (f64::INFINITY, 0.0);
    for (p, row) in sw.points.iter().zip(rows.iter_mut()) {
        let depth = route::expand::polygon_depth_mm_at(&p.inputs, p.interval_km);
        let facts = cost::IntervalFacts {
            interval_km: p.interval_km,
            polygon_depth_mm: depth,
            replacement_km: row.replacement_km,
            contact_loss_pct: row.mean_wheel_contact_loss_pct.unwrap_or(0.0),
        };
        let (c, m) = cost::interval_cost(&costs.spec, &facts);
        if !c.total.is_finite() {
            return Err(crate::Error::Other(format!(
                "the cost per km at {} km is not finite (replacement point {} km)",
                p.interval_km,
                crate::render::num_exact(row.replacement_km)
            )));
        }
        if c.total < cheapest.0 {
            cheapest = (c.total, p.interval_km);
        }
        row.cost_per_km = Some(c);
        row.maintenance = Some(m);
    }
    Ok(cheapest.1)
}

/// Per interval of the sweep, the route report aggregated from the simulated results (`by_id`,
/// every id of the sweep) exactly as `run` aggregates it.
pub fn interval_reports(
    sw: &sweep::Sweep,
    by_id: &HashMap<&str, &ConditionResult>,
    stats: &ExecutionStats,
    threads: usize,
    start: Instant,
) -> crate::Result<Vec<crate::report::Report>> {
    sw.points
        .iter()
        .map(|p| {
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
            route::aggregate::aggregate(
                &p.inputs,
                &p.expansion,
                &res,
                stats,
                threads,
                start.elapsed().as_secs_f64(),
            )
        })
        .collect()
}

/// Per interval, aggregate the route report ([`interval_reports`]), evaluate the rules, and
/// assemble the plan. With `interval_reports`, each interval's full report is also written to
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
    costs: Option<&CostSource>,
) -> crate::Result<Plan> {
    let reports = self::interval_reports(sw, by_id, stats, threads, start)?;
    if let Some(dir) = interval_reports {
        for (p, report) in sw.points.iter().zip(&reports) {
            crate::report::write_all(
                report,
                &dir.join("intervals").join(format!("{:.0}", p.interval_km)),
            )?;
        }
    }
    plan_from_reports(
        inputs, sw, intervals, rules, &reports, stats, threads, start, costs,
    )
}

/// The plan from every interval's report (order of the sweep's points).
#[allow(clippy::too_many_arguments)]
pub fn plan_from_reports(
    inputs: &route::RouteInputs,
    sw: &sweep::Sweep,
    intervals: &[f64],
    rules: &crate::rules::RuleSet,
    reports: &[crate::report::Report],
    stats: &ExecutionStats,
    threads: usize,
    start: Instant,
    costs: Option<&CostSource>,
) -> crate::Result<Plan> {
    let name = inputs.route.value.name.clone();
    let (rel_pct, rel_source) =
        super::replacement_reliability(rules, inputs.route.value.reliability_pct);
    let mut rows = Vec::with_capacity(sw.points.len());
    let mut seeds = BTreeSet::new();
    for (p, report) in sw.points.iter().zip(reports) {
        seeds.extend(report.seeds.iter().copied());
        let outcome = crate::rules::evaluate(rules, report)?;
        rows.push(super::interval_result(
            report,
            rules,
            &outcome,
            &p.expansion.nodes,
            rel_pct,
        )?);
    }
    let plan_costs = match costs {
        Some(c) => {
            let cheapest = add_costs(c, sw, &mut rows)?;
            Some(super::PlanCosts {
                source: c.source.clone(),
                currency: c.spec.currency.clone(),
                wheelsets: cost::WHEELSETS_PER_CAR,
                bearings: cost::BEARINGS_PER_CAR,
                inputs: c.spec.clone(),
                model: COST_MODEL.into(),
                cheapest_interval_km: cheapest,
            })
        }
        None => None,
    };
    let rec = super::recommend(&rows, plan_costs.as_ref().map(|c| c.currency.as_str()));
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
        recommended_interval_km: rec.interval_km,
        recommendation: rec.text,
        recommendation_reason: rec.reason.into(),
        limiting_rules: rec.limiting_rules,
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
        costs: plan_costs,
        uncertainty: None,
        timing: stats.timing(
            start.elapsed().as_secs_f64(),
            threads,
            std::env::args().collect(),
        ),
    })
}
