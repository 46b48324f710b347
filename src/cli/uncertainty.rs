//! `axlelife uncertainty ROUTE [--samples N] [--method lhs|sobol] [--seed S] [--rules R] [--out
//! DIR]`: the route assessed at every sample of a seeded Latin hypercube or Saltelli design over
//! its `uncertainty:` inputs. Checks everything first (exit 2 before any simulation), simulates the distinct
//! conditions of all samples once (through the cache: inputs that change only the life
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
    /// Acceptance rules (path or built-in name), judged over the samples (plain rules at the
    /// worst sample, `quantile:` and `min_pass_probability:` rules at their statistic): exit 1
    /// when an error-severity rule fails.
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

/// The design's method, with `--samples` checked against the runs it makes for `inputs`
/// inputs.
fn check_args(a: &UncertaintyArgs, inputs: usize) -> crate::Result<uncertainty::Method> {
    let Some(method) = uncertainty::Method::parse(&a.method) else {
        return Err(InputError::new("allowed: lhs, sobol")
            .field("--method")
            .value(&a.method)
            .into());
    };
    let runs = method.runs(a.samples, inputs);
    if a.samples == 0 || runs > uncertainty::MAX_SAMPLES {
        let msg = match method {
            uncertainty::Method::Lhs => format!("must be 1–{}", uncertainty::MAX_SAMPLES),
            uncertainty::Method::Sobol => format!(
                "must be 1–{}: `sobol` runs N(d + 2) = {runs} route assessments for N = {} and \
                 d = {inputs} inputs, at most {}",
                uncertainty::MAX_SAMPLES / (inputs + 2),
                a.samples,
                uncertainty::MAX_SAMPLES
            ),
        };
        return Err(InputError::new(msg)
            .field("--samples")
            .value(a.samples)
            .into());
    }
    Ok(method)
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

pub fn run(a: UncertaintyArgs) -> crate::Result<u8> {
    let start = Instant::now();
    let threads = threads_or_cores(a.exec.threads)?;
    let rules = a.rules.as_deref().map(crate::rules::load).transpose()?;
    let base = route::load(&a.route)?;
    let spec = base.route.value.uncertainty.clone().ok_or_else(|| {
        crate::config::field_error(
            &base.route,
            "uncertainty",
            "absent",
            "the route has no uncertainty: block (inputs with their distributions)",
        )
    })?;
    let method = check_args(&a, spec.inputs.len())?;
    uncertain::check(&base)?;
    let seed = a.seed.unwrap_or(base.route.value.seed);
    let values = uncertainty::design(method, &spec.inputs, a.samples, seed);
    let (samples, all) = build_samples(&base, &spec.inputs, &values)?;
    let name = base.route.value.name.clone();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(format!("{name}-uncertainty")));
    crate::report_io::check_output_dir(&out, "--out")?;
    let (ids, conditions): (Vec<String>, Vec<_>) = all.into_iter().unzip();
    let cache = a.exec.cache()?;
    let bar =
        super::progress::Reporter::new(super::progress::Mode::detect(a.exec.quiet), "condition");
    let (results, stats) =
        route::execute::execute(&conditions, &ids, cache.as_ref(), threads, &bar)?;
    bar.finish();
    let by_id: BTreeMap<&str, &route::condition::ConditionResult> =
        ids.iter().map(String::as_str).zip(results.iter()).collect();
    let reports = samples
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
    let design_km = base.route.value.service.design_km();
    let study = uncertainty::summarise(
        StudyInputs {
            route: &name,
            input_digest: &base.input_digest,
            method,
            points: a.samples,
            seed,
            inputs: &spec.inputs,
            values: &values,
            rules: rules.as_ref(),
            conditions: ids.len(),
            timing: stats.timing(
                start.elapsed().as_secs_f64(),
                threads,
                std::env::args().collect(),
            ),
        },
        &reports,
    )?;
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
