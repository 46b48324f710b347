//! `axlelife uncertainty ROUTE [--samples N] [--method lhs|sobol] [--seed S] [--rules R] [--out
//! DIR]`: the route assessed at every sample of a seeded Latin hypercube or Saltelli design over
//! its `uncertainty:` inputs. Checks everything first (exit 2 before any simulation), simulates
//! the distinct conditions of all samples once (through the cache: inputs that change only the life
//! calculation simulate nothing new), aggregates each sample's report as `run` does, and writes
//! uncertainty.json, uncertainty.md, uncertainty.html and every sample's report
//! (`samples/NNNN.json`). Exit 0; 1 when a rule given with `--rules` fails over the samples; 2
//! on errors.

use super::run::threads_or_cores;
use crate::error::InputError;
use crate::route::{self, uncertain};
use crate::uncertainty::{self, StudyInputs};
use clap::Args;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct UncertaintyArgs {
    /// Route profile with an `uncertainty:` block (built-in name or path).
    pub route: String,
    /// Points of the design: the samples of `lhs`; the base points N of `sobol`, which runs
    /// N(d + 2) route assessments for d inputs. At most 1024 runs.
    #[arg(long, default_value_t = 32)]
    pub samples: usize,
    /// Design: `lhs` (Latin hypercube), or `sobol` (Saltelli's scheme on a scrambled Sobol'
    /// sequence, which adds first- and total-order Sobol' indices to the sensitivity).
    #[arg(long, default_value = "lhs")]
    pub method: String,
    /// Seed of the design (default: the route's seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Irregularity seeds per condition in every sample, 1–16 (default: the route's
    /// `simulation.seeds_per_condition`). One halves a dynamics study's cost; the study then
    /// shows no seed-to-seed interval, so compare the route's own (`run`) with the spread.
    #[arg(long)]
    pub seeds_per_condition: Option<u32>,
    /// Acceptance rules (path or built-in name), judged over the samples (plain rules at the
    /// worst sample, `quantile:` and `min_pass_probability:` rules at their statistic): exit 1
    /// when an error-severity rule fails.
    #[arg(long)]
    pub rules: Option<String>,
    /// Output folder (a directory, created if missing; default
    /// `reports/<route-name>-uncertainty`): uncertainty.json, uncertainty.md, uncertainty.html
    /// and samples/ (every sample's report).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub exec: super::run::ExecArgs,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

/// The design a study is asked for: `--samples`, `--method`, `--seed`,
/// `--seeds-per-condition` (as `uncertainty` and `conditions --uncertainty` take them).
#[derive(Debug, Clone)]
pub struct StudyOptions {
    pub samples: usize,
    pub method: String,
    pub seed: Option<u64>,
    pub seeds_per_condition: Option<u32>,
}

/// `--method`, parsed.
fn parse_method(method: &str) -> crate::Result<uncertainty::Method> {
    uncertainty::Method::parse(method).ok_or_else(|| {
        InputError::new("allowed: lhs, sobol")
            .field("--method")
            .value(method)
            .into()
    })
}

/// `--samples` checked against the runs `method` makes for `inputs` inputs.
pub(crate) fn check_samples(
    samples: usize,
    method: uncertainty::Method,
    inputs: usize,
) -> crate::Result<()> {
    let runs = method.runs(samples, inputs);
    if samples == 0 || runs > uncertainty::MAX_SAMPLES {
        let msg = match method {
            uncertainty::Method::Lhs => format!("must be 1–{}", uncertainty::MAX_SAMPLES),
            uncertainty::Method::Sobol => format!(
                "must be 1–{}: `sobol` runs N(d + 2) = {runs} route assessments for N = {} and \
                 d = {inputs} inputs, at most {}",
                uncertainty::MAX_SAMPLES / (inputs + 2),
                samples,
                uncertainty::MAX_SAMPLES
            ),
        };
        return Err(InputError::new(msg)
            .field("--samples")
            .value(samples)
            .into());
    }
    Ok(())
}

type Samples = Vec<(route::RouteInputs, route::expand::Expansion)>;

/// Every sample's route inputs and expansion, and the union of their conditions by id.
fn build_samples(
    base: &route::RouteInputs,
    inputs: &[crate::config::uncertainty::UncertainInput],
    values: &[Vec<f64>],
) -> crate::Result<(Samples, BTreeMap<String, route::condition::Condition>)> {
    let mut samples = Vec::with_capacity(values.len());
    let mut all = BTreeMap::new();
    for sample in uncertain::samples(base, inputs, values)? {
        let exp = route::expand::expand(&sample)?;
        for (id, c) in exp.ids.iter().zip(&exp.conditions) {
            all.entry(id.clone()).or_insert_with(|| c.clone());
        }
        samples.push((sample, exp));
    }
    Ok((samples, all))
}

/// A study loaded and checked, before anything is simulated: the design's values and every
/// sample's route.
pub struct Design {
    pub threads: usize,
    pub rules: Option<crate::rules::RuleSet>,
    pub base: route::RouteInputs,
    pub inputs: Vec<crate::config::uncertainty::UncertainInput>,
    pub method: uncertainty::Method,
    /// `--samples`: the points (LHS) or base points (Sobol) of the design.
    pub points: usize,
    pub seed: u64,
    /// Irregularity seeds per condition of every sample (the route's unless overridden).
    pub seeds_per_condition: u32,
    /// `values[run][input]`.
    pub values: Vec<Vec<f64>>,
    samples: Samples,
    conditions: BTreeMap<String, route::condition::Condition>,
}

/// `--seeds-per-condition`, checked as the route's field is.
fn check_seeds(seeds: Option<u32>) -> crate::Result<()> {
    match seeds {
        Some(n) if !crate::config::route::SEEDS_PER_CONDITION.contains(&n) => {
            Err(InputError::new(format!(
                "{} (as the route's simulation.seeds_per_condition)",
                crate::config::route::seeds_per_condition_allowed()
            ))
            .field("--seeds-per-condition")
            .value(n)
            .into())
        }
        _ => Ok(()),
    }
}

/// Everything `uncertainty` checks before simulating (in this order: the method, the seeds
/// per condition, threads, rules, the route from `load_route`, its `uncertainty:` block and
/// `samples` against the design's runs), and the design built: `samples` points of a Latin
/// hypercube (`lhs`) or base points of Saltelli's design (`sobol`), seeded by `seed` or the
/// route's seed, every sample with `seeds_per_condition` or the route's seeds.
pub fn design(
    opts: &StudyOptions,
    rules: Option<&str>,
    threads: Option<usize>,
    load_route: impl FnOnce() -> crate::Result<route::RouteInputs>,
) -> crate::Result<Design> {
    let (samples, seed) = (opts.samples, opts.seed);
    let method = parse_method(&opts.method)?;
    check_seeds(opts.seeds_per_condition)?;
    let threads = threads_or_cores(threads)?;
    let rules = rules.map(crate::rules::load).transpose()?;
    let mut base = load_route()?;
    if let Some(n) = opts.seeds_per_condition {
        base.route.value.simulation.seeds_per_condition = n;
    }
    let seeds_per_condition = base.route.value.simulation.seeds_per_condition;
    let spec = base.route.value.uncertainty.clone().ok_or_else(|| {
        crate::config::field_error(
            &base.route,
            "uncertainty",
            "absent",
            "the route has no uncertainty: block (inputs with their distributions)",
        )
    })?;
    check_samples(samples, method, spec.inputs.len())?;
    uncertain::check(&base)?;
    let seed = seed.unwrap_or(base.route.value.seed);
    let values = uncertainty::design(method, &spec.inputs, samples, seed);
    let (sample_routes, conditions) = build_samples(&base, &spec.inputs, &values)?;
    Ok(Design {
        threads,
        rules,
        base,
        inputs: spec.inputs,
        method,
        points: samples,
        seed,
        seeds_per_condition,
        values,
        samples: sample_routes,
        conditions,
    })
}

impl Design {
    /// The distinct conditions of all samples, by id.
    pub fn conditions(&self) -> &BTreeMap<String, route::condition::Condition> {
        &self.conditions
    }

    /// The route's design life, km (the study's tables are read against it).
    pub fn design_km(&self) -> f64 {
        self.base.route.value.service.design_km()
    }

    /// `uncertainty`'s computation without its output (the Python package calls it too): the
    /// distinct conditions of all samples simulated once (through `cache`), each sample's
    /// report aggregated as `run` does and sealed, and the study summarised (wall time from
    /// `start`). Returns the study and the samples' reports, which are written beside it.
    pub fn simulate(
        &self,
        cache: Option<&route::cache::Cache>,
        progress: &dyn route::execute::Progress,
        start: Instant,
        command_line: Vec<String>,
    ) -> crate::Result<(uncertainty::Study, Vec<crate::report::Report>)> {
        let threads = self.threads;
        let (ids, conditions): (Vec<String>, Vec<_>) = self
            .conditions
            .iter()
            .map(|(id, c)| (id.clone(), c.clone()))
            .unzip();
        let (results, stats) =
            route::execute::execute(&conditions, &ids, cache, threads, progress)?;
        let by_id: BTreeMap<&str, &route::condition::ConditionResult> =
            ids.iter().map(String::as_str).zip(results.iter()).collect();
        let reports = self
            .samples
            .iter()
            .map(|(inputs, exp)| {
                let res: Vec<_> = exp
                    .ids
                    .iter()
                    .map(|id| by_id[id.as_str()].clone())
                    .collect();
                let mut r = route::aggregate::aggregate(inputs, exp, &res, &stats, threads, 0.0)?;
                crate::report::verify::seal(&mut r);
                Ok(r)
            })
            .collect::<crate::Result<Vec<_>>>()?;
        let study = uncertainty::summarise(
            StudyInputs {
                route: &self.base.route.value.name,
                input_digest: &self.base.input_digest,
                method: self.method,
                points: self.points,
                seed: self.seed,
                seeds_per_condition: self.seeds_per_condition,
                inputs: &self.inputs,
                values: &self.values,
                rules: self.rules.as_ref(),
                conditions: ids.len(),
                timing: stats.timing(start.elapsed().as_secs_f64(), threads, command_line),
            },
            &reports,
        )?;
        Ok((study, reports))
    }
}

pub fn run(a: UncertaintyArgs) -> crate::Result<u8> {
    let start = Instant::now();
    let opts = StudyOptions {
        samples: a.samples,
        method: a.method.clone(),
        seed: a.seed,
        seeds_per_condition: a.seeds_per_condition,
    };
    let d = design(&opts, a.rules.as_deref(), a.exec.threads, || {
        route::load(&a.route)
    })?;
    let name = d.base.route.value.name.clone();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(format!("{name}-uncertainty")));
    crate::report_io::check_output_dir(&out, "--out")?;
    let cache = a.exec.cache()?;
    let bar =
        super::progress::Reporter::new(super::progress::Mode::detect(a.exec.quiet), "condition");
    let (study, reports) = d.simulate(cache.as_ref(), &bar, start, std::env::args().collect())?;
    bar.finish();
    let design_km = d.design_km();
    uncertainty::render::write_all(&study, &reports, design_km, &out)?;
    super::output_format::emit(
        a.output.get(),
        &format!("Uncertainty study of {name}"),
        &study,
        || {
            println!("{}", uncertainty::render::markdown(&study, design_km));
            println!(
                "wrote {}/uncertainty.json, uncertainty.md, uncertainty.html and samples/ (one \
                 report per sample)",
                out.display()
            );
        },
    )?;
    Ok(study
        .verdicts
        .as_ref()
        .map_or(super::EXIT_OK, |v| v.exit_code))
}
