//! `axlelife uncertainty ROUTE [--samples N] [--method lhs] [--seed S] [--rules R] [--out DIR]`:
//! the route assessed at every sample of a seeded Latin hypercube over its `uncertainty:`
//! inputs. Checks everything first (exit 2 before any simulation), simulates the distinct
//! conditions of all samples once (through the cache: inputs that change only the life
//! calculation simulate nothing new), aggregates each sample's report as `run` does, and writes
//! uncertainty.json, uncertainty.md and uncertainty.html. Exit 0, 2 on errors.

use super::run::threads_or_cores;
use crate::error::InputError;
use crate::route::{self, uncertain};
use crate::uncertainty::{self, stats, StudyInputs};
use clap::Args;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct UncertaintyArgs {
    /// Route profile with an `uncertainty:` block (built-in name or path).
    pub route: String,
    /// Number of samples (1–1024).
    #[arg(long, default_value_t = 32)]
    pub samples: usize,
    /// Design: `lhs` (Latin hypercube). `sobol` is not implemented yet and is refused.
    #[arg(long, default_value = "lhs")]
    pub method: String,
    /// Seed of the design (default: the route's seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Acceptance rules (path or built-in name): each rule's pass probability over the samples.
    #[arg(long)]
    pub rules: Option<String>,
    /// Output folder (a directory, created if missing; default
    /// `reports/<route-name>-uncertainty`): uncertainty.json, uncertainty.md, uncertainty.html.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub exec: super::run::ExecArgs,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

fn check_args(samples: usize, method: &str) -> crate::Result<()> {
    let mut errors = Vec::new();
    if samples == 0 || samples > uncertainty::MAX_SAMPLES {
        errors.push(
            InputError::new(format!("must be 1–{}", uncertainty::MAX_SAMPLES))
                .field("--samples")
                .value(samples),
        );
    }
    if method != "lhs" {
        errors.push(
            InputError::new(if method == "sobol" {
                "the Sobol design is not implemented yet; use lhs (the Latin hypercube)"
            } else {
                "allowed: lhs"
            })
            .field("--method")
            .value(method),
        );
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(crate::Error::Input(errors))
    }
}

/// The inputs' values at every point of a seeded Latin hypercube, `values[sample][input]`.
fn design_values(
    inputs: &[crate::config::uncertainty::UncertainInput],
    n: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    stats::latin_hypercube(n, inputs.len(), seed)
        .iter()
        .map(|u| {
            inputs
                .iter()
                .zip(u)
                .map(|(x, &p)| stats::value_at(x, p))
                .collect()
        })
        .collect()
}

type Samples = Vec<(route::RouteInputs, route::expand::Expansion)>;

/// Every sample's route inputs and expansion, and the union of their conditions by id; a
/// sample whose values together are not a valid route is a located error at the route's
/// `uncertainty.inputs`.
fn build_samples(
    base: &route::RouteInputs,
    inputs: &[crate::config::uncertainty::UncertainInput],
    values: &[Vec<f64>],
) -> crate::Result<(Samples, BTreeMap<String, route::condition::Condition>)> {
    let mut samples = Vec::with_capacity(values.len());
    let mut all = BTreeMap::new();
    for v in values {
        let sample = uncertain::with_values(base, inputs, v).map_err(|e| {
            crate::config::field_error(
                &base.route,
                "uncertainty.inputs",
                format!("sample {}", samples.len() + 1),
                format!("the inputs' values together are not a valid route: {e}"),
            )
        })?;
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
    pub seed: u64,
    /// `values[sample][input]`.
    pub values: Vec<Vec<f64>>,
    samples: Samples,
    conditions: BTreeMap<String, route::condition::Condition>,
}

/// Everything `uncertainty` checks before simulating (in this order: the options, threads,
/// rules, the route from `load_route` and its `uncertainty:` block), and the design built:
/// `samples` points of a Latin hypercube (`method` `lhs`) seeded by `seed` or the route's seed.
pub fn design(
    samples: usize,
    method: &str,
    seed: Option<u64>,
    rules: Option<&str>,
    threads: Option<usize>,
    load_route: impl FnOnce() -> crate::Result<route::RouteInputs>,
) -> crate::Result<Design> {
    check_args(samples, method)?;
    let threads = threads_or_cores(threads)?;
    let rules = rules.map(crate::rules::load).transpose()?;
    let base = load_route()?;
    let spec = base.route.value.uncertainty.clone().ok_or_else(|| {
        crate::config::field_error(
            &base.route,
            "uncertainty",
            "absent",
            "the route has no uncertainty: block (inputs with their distributions)",
        )
    })?;
    uncertain::check(&base)?;
    let seed = seed.unwrap_or(base.route.value.seed);
    let values = design_values(&spec.inputs, samples, seed);
    let (samples, conditions) = build_samples(&base, &spec.inputs, &values)?;
    Ok(Design {
        threads,
        rules,
        base,
        inputs: spec.inputs,
        seed,
        values,
        samples,
        conditions,
    })
}

impl Design {
    /// The route's design life, km (the study's tables are read against it).
    pub fn design_km(&self) -> f64 {
        self.base.route.value.service.design_km()
    }

    /// `uncertainty`'s computation without its output (the Python package calls it too): the
    /// distinct conditions of all samples simulated once (through `cache`), each sample's
    /// report aggregated as `run` does, and the study summarised (wall time from `start`).
    pub fn simulate(
        &self,
        cache: Option<&route::cache::Cache>,
        progress: &dyn route::execute::Progress,
        start: Instant,
        command_line: Vec<String>,
    ) -> crate::Result<uncertainty::Study> {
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
                route::aggregate::aggregate(inputs, exp, &res, &stats, threads, 0.0)
            })
            .collect::<crate::Result<Vec<_>>>()?;
        uncertainty::summarise(
            StudyInputs {
                route: &self.base.route.value.name,
                input_digest: &self.base.input_digest,
                seed: self.seed,
                inputs: &self.inputs,
                values: &self.values,
                rules: self.rules.as_ref(),
                conditions: ids.len(),
                timing: stats.timing(start.elapsed().as_secs_f64(), threads, command_line),
            },
            &reports,
        )
    }
}

pub fn run(a: UncertaintyArgs) -> crate::Result<u8> {
    let start = Instant::now();
    let d = design(
        a.samples,
        &a.method,
        a.seed,
        a.rules.as_deref(),
        a.exec.threads,
        || route::load(&a.route),
    )?;
    let name = d.base.route.value.name.clone();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(format!("{name}-uncertainty")));
    crate::report_io::check_output_dir(&out, "--out")?;
    let cache = a.exec.cache()?;
    let bar =
        super::progress::Reporter::new(super::progress::Mode::detect(a.exec.quiet), "condition");
    let study = d.simulate(cache.as_ref(), &bar, start, std::env::args().collect())?;
    bar.finish();
    let design_km = d.design_km();
    uncertainty::render::write_all(&study, design_km, &out)?;
    super::output_format::emit(
        a.output.get(),
        &format!("Uncertainty study of {name}"),
        &study,
        || {
            println!("{}", uncertainty::render::markdown(&study, design_km));
            println!(
                "wrote {}/uncertainty.json, uncertainty.md, uncertainty.html",
                out.display()
            );
        },
    )?;
    Ok(super::EXIT_OK)
}
