//! `axlelife plan ROUTE --rules FILE [--intervals-km 50000..300000:25000] [--out DIR]`:
//! maintenance-interval planning. Checks everything first (exit 2 before any
//! simulation), simulates the distinct conditions of the whole sweep once (through the cache),
//! then per interval aggregates the route report exactly as `run` does and evaluates the rules.
//! Exit 0 when some interval passes every error-severity rule, 1 when none does, 2 on errors.

use super::run::threads_or_cores;
use crate::error::InputError;
use crate::plan::{self, Plan};
use crate::route::condition::ConditionResult;
use crate::route::execute::execute;
use crate::route::execute::ExecutionStats;
use crate::route::{self, sweep};
use clap::Args;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Route profile (built-in route name or path).
    pub route: String,
    /// Acceptance rules (path or built-in name); the recommendation is the longest interval at
    /// which every error-severity rule passes.
    #[arg(long)]
    pub rules: String,
    /// Reprofiling intervals, km: START..END:STEP or a comma-separated list.
    #[arg(long, default_value = "50000..300000:25000")]
    pub intervals_km: String,
    /// Output folder (a directory, created if missing; default `reports/<route-name>-plan`):
    /// plan.json, plan.md, plan.html, plan.csv, plan.parquet.
    #[arg(long)]
    pub out: Option<PathBuf>,
    // Cache (shared with `run`; a populated store works too) and threads.
    #[command(flatten)]
    pub exec: super::run::ExecArgs,
    /// Also write each interval's full route report into `<out>/intervals/<km>/`.
    #[arg(long)]
    pub interval_reports: bool,
    /// Print the sweep (intervals, distinct conditions) and stop (no simulation).
    #[arg(long)]
    pub dry_run: bool,
    /// Result on stdout as `--format text|json|markdown` (`--json` = json): text a table of the
    /// intervals, json the plan (as plan.json), markdown the plan (as plan.md).
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
    /// Start from measured wheels (CSV, docs/measured-wheels-and-baselines.md) instead of
    /// freshly reprofiled ones: the growth law is added on top of the measured amplitudes, each
    /// interval is the km from the measurement, and the recommendation says how many km until
    /// reprofiling is due.
    #[arg(long)]
    pub from_measured: Option<PathBuf>,
    /// Maintenance costs and the wheel diameter budget (YAML with the fields of a route's
    /// `maintenance:` block, or the built-in `example-costs`): each interval gets its cost per
    /// car-km and the recommendation becomes the cheapest rule-feasible interval. Replaces the
    /// route's own `maintenance:` block (with a note).
    #[arg(long)]
    pub costs: Option<String>,
    /// Judge the recommendation over the samples of the route's `uncertainty:` design (as
    /// `axlelife uncertainty` does): rules with `quantile:` or `min_pass_probability:` are
    /// judged at their statistic, plain rules at their worst sample; plan.json gets
    /// `uncertainty` with every sample's own recommendation.
    #[arg(long)]
    pub uncertainty: bool,
    /// With `--uncertainty`: number of samples (1–1024).
    #[arg(long, default_value_t = 32, requires = "uncertainty")]
    pub samples: usize,
    /// With `--uncertainty`: seed of the design (default: the route's seed).
    #[arg(long, requires = "uncertainty")]
    pub seed: Option<u64>,
}

/// The samples of `plan --uncertainty`: the design and every sample's route and sweep.
pub struct PlanStudy {
    inputs: Vec<crate::config::uncertainty::UncertainInput>,
    seed: u64,
    values: Vec<Vec<f64>>,
    sweeps: Vec<(route::RouteInputs, sweep::Sweep)>,
}

/// `--uncertainty`'s samples, checked before any simulation; None without the flag.
pub fn plan_study(
    a: &PlanArgs,
    inputs: &route::RouteInputs,
    intervals: &[f64],
) -> crate::Result<Option<PlanStudy>> {
    if !a.uncertainty {
        return Ok(None);
    }
    let spec = inputs.route.value.uncertainty.clone().ok_or_else(|| {
        crate::config::field_error(
            &inputs.route,
            "uncertainty",
            "absent",
            "`plan --uncertainty` needs the route's uncertainty: block (inputs with their \
             distributions)",
        )
    })?;
    let method = crate::uncertainty::Method::Lhs;
    super::uncertainty::check_samples(a.samples, method, spec.inputs.len())?;
    route::uncertain::check(inputs)?;
    let seed = a.seed.unwrap_or(inputs.route.value.seed);
    let values = crate::uncertainty::design(method, &spec.inputs, a.samples, seed);
    let sweeps = route::uncertain::samples(inputs, &spec.inputs, &values)?
        .into_iter()
        .map(|s| sweep::expand_sweep(&s, intervals).map(|sw| (s, sw)))
        .collect::<crate::Result<Vec<_>>>()?;
    Ok(Some(PlanStudy {
        inputs: spec.inputs,
        seed,
        values,
        sweeps,
    }))
}

/// The distinct conditions of the nominal sweep and every sample's, by id.
fn all_conditions(
    sw: &sweep::Sweep,
    study: Option<&PlanStudy>,
) -> (Vec<String>, Vec<route::condition::Condition>) {
    let mut all = std::collections::BTreeMap::new();
    let sweeps = std::iter::once(sw).chain(
        study
            .into_iter()
            .flat_map(|s| s.sweeps.iter().map(|x| &x.1)),
    );
    for s in sweeps {
        for (id, c) in s.ids.iter().zip(&s.conditions) {
            all.entry(id.clone()).or_insert_with(|| c.clone());
        }
    }
    all.into_iter().unzip()
}

/// `plan --dry-run` with `--format json|markdown`: the sweep.
#[derive(Debug, serde::Serialize)]
struct DrySweep<'a> {
    route: &'a str,
    intervals: Vec<DryInterval>,
    distinct_conditions: usize,
}

#[derive(Debug, serde::Serialize)]
struct DryInterval {
    interval_km: f64,
    conditions: usize,
    polygon_states_km: Vec<f64>,
}

pub fn run(a: PlanArgs) -> crate::Result<u8> {
    let start = Instant::now();
    let threads = threads_or_cores(a.exec.threads)?;
    let rules = crate::rules::load(&a.rules)?;
    if !a.uncertainty {
        rules.refuse_study_rules("plan", PLAN_STUDY_REMEDY)?;
    }
    let intervals = sweep::parse_intervals(&a.intervals_km, "--intervals-km")?;
    let mut inputs = route::load(&a.route)?;
    if let Some(p) = &a.from_measured {
        inputs = route::with_measured_wheels(&inputs, p)?;
    }
    route::print_warnings(&inputs);
    let costs = cost_source(a.costs.as_deref(), &inputs)?;
    let sw = sweep::expand_sweep(&inputs, &intervals)?;
    let study = plan_study(&a, &inputs, &intervals)?;
    let name = inputs.route.value.name.clone();
    if a.dry_run {
        let sweep = DrySweep {
            route: &name,
            intervals: sw
                .points
                .iter()
                .map(|p| DryInterval {
                    interval_km: p.interval_km,
                    conditions: p.expansion.conditions.len(),
                    polygon_states_km: p.expansion.nodes.iter().map(|n| n.mileage_km).collect(),
                })
                .collect(),
            distinct_conditions: all_conditions(&sw, study.as_ref()).0.len(),
        };
        super::output_format::emit(
            a.output.get(),
            &format!("Interval sweep of {name}"),
            &sweep,
            || {
                let km = super::output_format::human;
                for p in &sweep.intervals {
                    let states: Vec<String> = p.polygon_states_km.iter().map(|&x| km(x)).collect();
                    println!(
                        "{} km: {} conditions, polygon states at [{}] km",
                        km(p.interval_km),
                        p.conditions,
                        states.join(", ")
                    );
                }
                println!(
                    "{} intervals, {} distinct conditions",
                    sweep.intervals.len(),
                    sweep.distinct_conditions
                );
            },
        )?;
        return Ok(super::EXIT_OK);
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(format!("{name}-plan")));
    crate::report_io::check_output_dir(&out, "--out")?;
    let cache = a.exec.cache()?;
    let bar =
        super::progress::Reporter::new(super::progress::Mode::detect(a.exec.quiet), "condition");
    let sweep = SweepPlan {
        inputs: &inputs,
        sweep: &sw,
        intervals: &intervals,
        rules: &rules,
        costs: costs.as_ref(),
        threads,
        study: study.as_ref(),
    };
    let interval_reports = a.interval_reports.then_some(out.as_path());
    let (plan, stats) = sweep.simulate(cache.as_ref(), &bar, start, interval_reports)?;
    bar.finish();
    write_and_print(&plan, &stats, &out, start, a.output.get())?;
    Ok(exit_code(&plan))
}

/// What to do instead of a plan without samples for rules with study statistics.
const PLAN_STUDY_REMEDY: &str =
    "add --uncertainty to judge them over the route's uncertainty design";

/// A plan's inputs, loaded and checked: the sweep of the route over the intervals.
pub struct SweepPlan<'a> {
    pub inputs: &'a route::RouteInputs,
    pub sweep: &'a sweep::Sweep,
    pub intervals: &'a [f64],
    pub rules: &'a crate::rules::RuleSet,
    pub costs: Option<&'a plan::build::CostSource>,
    pub threads: usize,
    /// `--uncertainty`: the samples whose sweeps judge the recommendation.
    pub study: Option<&'a PlanStudy>,
}

impl SweepPlan<'_> {
    /// `plan`'s computation without its output (the Python package calls it too): the distinct
    /// conditions of the sweep simulated once (through `cache`), the plan built from them (wall
    /// time from `start`; each interval's report into `interval_reports/intervals/<km>/`).
    pub fn simulate(
        &self,
        cache: Option<&route::cache::Cache>,
        progress: &dyn route::execute::Progress,
        start: Instant,
        interval_reports: Option<&Path>,
    ) -> crate::Result<(Plan, ExecutionStats)> {
        if self.study.is_none() {
            self.rules.refuse_study_rules("plan", PLAN_STUDY_REMEDY)?;
        }
        let sw = self.sweep;
        let (ids, conditions) = all_conditions(sw, self.study);
        // The longest interval uses every polygon state of the sweep: it names a failing condition.
        let last = sw.points.last().expect("at least one interval");
        let (results, stats) = execute(&conditions, &ids, cache, self.threads, progress)
            .map_err(|e| super::run::with_segments(e, &last.inputs, &last.expansion))?;
        let by_id: HashMap<&str, &ConditionResult> =
            ids.iter().map(|s| s.as_str()).zip(results.iter()).collect();
        let nominal_rules = plan::uncertain::plain_rules(self.rules);
        let mut plan = plan::build::build_plan(
            self.inputs,
            sw,
            self.intervals,
            &nominal_rules,
            &by_id,
            &stats,
            self.threads,
            start,
            interval_reports,
            self.costs,
        )?;
        if let Some(s) = self.study {
            plan::uncertain::apply(
                &mut plan,
                self.rules,
                &plan::uncertain::StudySweeps {
                    inputs: &s.inputs,
                    seed: s.seed,
                    values: &s.values,
                    sweeps: &s.sweeps,
                },
                &plan::uncertain::Execution {
                    by_id: &by_id,
                    stats: &stats,
                    threads: self.threads,
                    start,
                },
                self.costs,
            )?;
            plan.conditions = ids.len();
            plan.timing = stats.timing(
                start.elapsed().as_secs_f64(),
                self.threads,
                std::env::args().collect(),
            );
        }
        Ok((plan, stats))
    }
}

/// The plan's costs: `costs` (the `--costs` file, path or built-in name, which replaces the
/// route's `maintenance:` block, said on stderr), else the route's block, else none.
pub fn cost_source(
    costs: Option<&str>,
    inputs: &route::RouteInputs,
) -> crate::Result<Option<plan::build::CostSource>> {
    let given = costs.is_some();
    let costs = match costs {
        Some(name) => Some(costs_file(name, inputs)?),
        None => plan::build::CostSource::of_route(inputs),
    };
    if let (Some(c), Some(m)) = (&costs, &inputs.measured_wheels) {
        // From measured wheels an interval is the km until the next reprofiling, not a cycle
        // from freshly turned wheels: the whole-cycle cost model does not apply.
        return Err(InputError::new(format!(
            "costs ({}) need the sweep from freshly reprofiled wheels; a plan from the measured \
             wheels {} gives when to reprofile them, not a cost per km",
            c.source,
            m.path.display()
        ))
        .field(if given { "--costs" } else { "maintenance" })
        .into());
    }
    Ok(costs)
}

/// The `--costs` file (path or built-in name).
fn costs_file(name: &str, inputs: &route::RouteInputs) -> crate::Result<plan::build::CostSource> {
    let loaded = crate::config::load::<crate::config::MaintenanceSpec>("costs", name)?;
    if inputs.route.value.maintenance.is_some() {
        eprintln!(
            "note: --costs {name} replaces the maintenance: block of route {}",
            inputs.route.value.name
        );
    }
    Ok(plan::build::CostSource {
        spec: loaded.value,
        source: loaded.source.display_path().display().to_string(),
    })
}

/// Exit code of a plan: 0 with a recommendation, 1 when no interval passes.
pub(crate) fn exit_code(plan: &Plan) -> u8 {
    if plan.recommended_interval_km.is_some() {
        super::EXIT_OK
    } else {
        super::EXIT_RULE_FAILED
    }
}

/// Write the plan's files into `out` and print its table.
pub(crate) fn write_and_print(
    plan: &Plan,
    stats: &ExecutionStats,
    out: &Path,
    start: Instant,
    format: super::output_format::OutputFormat,
) -> crate::Result<()> {
    use super::output_format::OutputFormat;
    let name = &plan.route;
    plan::render::write_all(plan, out)?;
    match format {
        OutputFormat::Text => {}
        OutputFormat::Json => {
            super::print_json(plan)?;
            return Ok(());
        }
        OutputFormat::Markdown => {
            print!("{}", plan::render::markdown(plan));
            return Ok(());
        }
    }
    println!(
        "{name}: {} intervals, {} distinct conditions ({} simulated, {} from the cache) in {:.1} s",
        plan.intervals.len(),
        plan.conditions,
        stats.simulated,
        stats.from_cache,
        start.elapsed().as_secs_f64()
    );
    println!(
        "{:>12} {:>6} {:>14} {:>12} {:>16}  failed error rules",
        "interval km", "passes", "worst bearing", "L10 km", "replacement km"
    );
    for r in &plan.intervals {
        println!(
            "{:>12.0} {:>6} {:>14} {:>12.3e} {:>16.3e}  {}",
            r.interval_km,
            if r.passes { "yes" } else { "NO" },
            r.worst_bearing,
            r.worst_l10_km,
            r.replacement_km,
            r.failed_rules.join(", ")
        );
    }
    if let Some(u) = &plan.uncertainty {
        println!(
            "over the {} samples of the uncertainty design (the rows above: the route's own \
             values):",
            u.samples
        );
        println!(
            "{:>12} {:>6} {:>18}  failed error rules",
            "interval km", "passes", "samples recommend"
        );
        for (s, n) in u.intervals.iter().zip(&u.sample_recommendation_counts) {
            println!(
                "{:>12.0} {:>6} {:>18}  {}",
                s.interval_km,
                if s.passes { "yes" } else { "NO" },
                n,
                s.failed_rules.join(", ")
            );
        }
    }
    match plan.recommended_interval_km {
        Some(_) => println!("recommended interval: {}", plan.recommendation),
        None => println!("no recommendation: {}", plan.recommendation),
    }
    if let Some(m) = &plan.from_measured {
        match plan.recommended_interval_km {
            Some(km) => println!(
                "from the measured wheels {} ({} km since reprofiling): reprofiling due in {} km",
                m.file,
                m.km_since_reprofiling,
                crate::render::number::fixed(km, 0)
            ),
            None => println!(
                "from the measured wheels {}: even the shortest interval fails: reprofile now",
                m.file
            ),
        }
    }
    println!(
        "wrote {}/plan.json, plan.md, plan.html, plan.csv, plan.parquet",
        out.display()
    );
    Ok(())
}
