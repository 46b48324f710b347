//! `axlelife conditions ROUTE… --out plan.json`: enumerate every condition the routes
//! (and an optional interval sweep, or with `--uncertainty` each route's study) need, with id,
//! seed and cost, for a sharded run (`run-conditions`, `merge`). Nothing is simulated.

use crate::route::shard::{self, RouteToPlan};
use crate::{route, Error};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ConditionsArgs {
    /// Route profiles (built-in route names or paths).
    #[arg(required = true)]
    pub routes: Vec<String>,
    /// Output file: the conditions file to write (JSON, `"kind": "axlelife-conditions"`).
    #[arg(long)]
    pub out: PathBuf,
    /// Also enumerate the conditions of these reprofiling intervals, km: START..END:STEP (e.g.
    /// 50000..300000:25000) or a comma-separated list (as `axlelife plan`).
    #[arg(long)]
    pub intervals_km: Option<String>,
    /// Acceptance rules (path or built-in name) that `merge` checks every report against (with
    /// `--uncertainty`: judged over each study's samples, as `axlelife uncertainty --rules`).
    #[arg(long)]
    pub rules: Option<String>,
    /// Enumerate each route's uncertainty study instead (its `uncertainty:` block, the design
    /// of `axlelife uncertainty` with `--samples`, `--method` and `--seed`): `merge` then writes
    /// `OUT/<route name>-uncertainty/` as `uncertainty` does. Not with `--intervals-km`.
    #[arg(long)]
    pub uncertainty: bool,
    /// With `--uncertainty`: the design's points (LHS) or base points (Sobol).
    #[arg(long, default_value_t = 32, requires = "uncertainty")]
    pub samples: usize,
    /// With `--uncertainty`: `lhs` or `sobol`.
    #[arg(long, default_value = "lhs", requires = "uncertainty")]
    pub method: String,
    /// With `--uncertainty`: the design's seed (default: each route's seed).
    #[arg(long, requires = "uncertainty")]
    pub seed: Option<u64>,
    /// With `--uncertainty`: irregularity seeds per condition in every sample, 1–16 (default:
    /// each route's `simulation.seeds_per_condition`).
    #[arg(long, requires = "uncertainty")]
    pub seeds_per_condition: Option<u32>,
    /// Result on stdout as `--format text|json|markdown` (`--json` = json).
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

/// What `conditions` prints.
#[derive(serde::Serialize)]
struct ConditionsOut {
    routes: Vec<RouteOut>,
    distinct_conditions: usize,
    cost_s: f64,
    /// Largest / mean shard cost at a few shard counts.
    balance: Vec<BalanceOut>,
    out: String,
}

#[derive(serde::Serialize)]
struct RouteOut {
    route: String,
    conditions: usize,
    cost_s: f64,
}

#[derive(serde::Serialize)]
struct BalanceOut {
    shards: usize,
    balance: f64,
}

/// Shard counts whose balance is printed.
const BALANCE_AT: [usize; 3] = [3, 10, 32];

/// With `--uncertainty`, every route's study design (checked as `uncertainty` checks it); none
/// per route otherwise.
fn studies(
    a: &ConditionsArgs,
    loaded: &[route::RouteInputs],
) -> crate::Result<Vec<Option<super::uncertainty::Design>>> {
    let opts = super::uncertainty::StudyOptions {
        samples: a.samples,
        method: a.method.clone(),
        seed: a.seed,
        seeds_per_condition: a.seeds_per_condition,
    };
    loaded
        .iter()
        .map(|inputs| {
            a.uncertainty
                .then(|| super::uncertainty::design(&opts, None, Some(1), || Ok(inputs.clone())))
                .transpose()
        })
        .collect()
}

pub fn run(a: ConditionsArgs) -> crate::Result<u8> {
    crate::report_io::check_output_file(&a.out, "--out")?;
    let mut inputs: Vec<&std::path::Path> = a
        .routes
        .iter()
        .map(|r| std::path::Path::new(r.as_str()))
        .collect();
    inputs.extend(a.rules.as_deref().map(std::path::Path::new));
    crate::report_io::check_not_an_input(&a.out, "--out", &inputs)?;
    let intervals = match &a.intervals_km {
        Some(t) => Some(route::sweep::parse_intervals(t, "--intervals-km")?),
        None => None,
    };
    if a.uncertainty && intervals.is_some() {
        return Err(crate::error::InputError::new(
            "an uncertainty study has no interval sweep: give --uncertainty or --intervals-km \
             (use `axlelife plan --uncertainty` for the sweep over the samples)",
        )
        .field("--intervals-km")
        .into());
    }
    if let (Some(r), false) = (&a.rules, a.uncertainty) {
        crate::rules::load(r)?.refuse_study_rules("conditions", super::STUDY_REMEDY)?;
    }
    // Load every route first so that all bad inputs are reported before anything is written.
    let mut loaded = Vec::with_capacity(a.routes.len());
    let mut errors = Vec::new();
    for r in &a.routes {
        match route::load(r) {
            Ok(i) => {
                route::print_warnings(&i);
                loaded.push(i)
            }
            Err(Error::Input(v)) => errors.extend(v),
            Err(e) => return Err(e),
        }
    }
    if !errors.is_empty() {
        return Err(Error::Input(errors));
    }
    let cwd = std::env::current_dir().map_err(|e| Error::io(".", e))?;
    let cwd = std::fs::canonicalize(&cwd).unwrap_or(cwd);
    let designs = studies(&a, &loaded)?;
    let to_plan: Vec<RouteToPlan> = a
        .routes
        .iter()
        .zip(&loaded)
        .zip(&designs)
        .map(|((arg, inputs), d)| RouteToPlan {
            arg: arg.clone(),
            inputs,
            study: d.as_ref().map(|d| {
                let plan = shard::PlannedStudy {
                    samples: d.points,
                    method: d.method.name().into(),
                    seed: d.seed,
                    seeds_per_condition: a.seeds_per_condition,
                };
                (plan, d.conditions())
            }),
        })
        .collect();
    let file = shard::build(&to_plan, intervals.as_deref(), a.rules.clone(), &cwd)?;
    crate::report_io::write_atomic(&a.out, file.to_json().as_bytes())?;
    let costs: Vec<f64> = file.conditions.iter().map(|c| c.cost_s).collect();
    let ids: Vec<String> = file.conditions.iter().map(|c| c.id.clone()).collect();
    let result = ConditionsOut {
        routes: file
            .routes
            .iter()
            .map(|r| RouteOut {
                route: r.name.clone(),
                conditions: r.condition_ids.len(),
                cost_s: r.cost_s,
            })
            .collect(),
        distinct_conditions: file.conditions.len(),
        cost_s: file.total_cost_s,
        balance: BALANCE_AT
            .iter()
            .map(|&n| {
                let loads = shard::shard_loads(&costs, &shard::assign(&costs, &ids, n), n);
                BalanceOut {
                    shards: n,
                    balance: shard::balance(&loads),
                }
            })
            .collect(),
        out: a.out.display().to_string(),
    };
    super::output_format::emit(a.output.get(), "Conditions", &result, || {
        for r in &result.routes {
            println!(
                "{}: {} conditions, {:.0} CPU-s estimated",
                r.route, r.conditions, r.cost_s
            );
        }
        println!(
            "{} distinct conditions, {:.0} CPU-s estimated in all",
            result.distinct_conditions, result.cost_s
        );
        let balance: Vec<String> = result
            .balance
            .iter()
            .map(|b| format!("{} shards {:.3}", b.shards, b.balance))
            .collect();
        println!(
            "balance (largest / mean shard cost): {}",
            balance.join(", ")
        );
        println!("wrote {}", result.out);
    })?;
    Ok(super::EXIT_OK)
}
