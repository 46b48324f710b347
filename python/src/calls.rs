//! The functions of the native module: the CLI commands' computations (`axlelife::cli::*`
//! library functions, in the CLI's order of checks), without printing.

use crate::errors::to_py;
use crate::results::{Diff, Plan, Report, Simulation, Uncertainty, Verdict, WheelSpectrum};
use crate::runner::{interruptible, OnStop};
use axlelife::cli;
use axlelife::config::{self, Loaded, Source, Validate};
use axlelife::route::{self, cache::Cache};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A route or case from Python: a built-in name or a path, or (with `origin`) YAML text, which
/// messages name by `origin` (`<string>`, `<dict>`); its relative references are taken relative
/// to the current directory.
struct Input {
    source: String,
    origin: Option<String>,
}

impl Input {
    fn load<T: serde::de::DeserializeOwned + Validate>(
        &self,
        kind: &str,
    ) -> axlelife::Result<Loaded<T>> {
        let Some(origin) = &self.origin else {
            return config::load::<T>(kind, &self.source);
        };
        let path = PathBuf::from(origin);
        let limit = axlelife::input::MAX_YAML_BYTES;
        if self.source.len() as u64 > limit {
            return Err(axlelife::InputError::new(format!(
                "the text is larger than {}",
                axlelife::input::bytes_text(limit)
            ))
            .in_file(&path)
            .into());
        }
        let text = axlelife::input::clean_text(&self.source, &path)?;
        Ok(Loaded {
            value: config::parse::<T>(text, &path)?,
            source: Source::File { path },
            text: text.to_string(),
        })
    }

    fn route(&self) -> axlelife::Result<route::RouteInputs> {
        route::load_loaded(self.load("route")?)
    }

    /// What `timing.command_line` records for a call from Python.
    fn command_line(&self, function: &str) -> Vec<String> {
        let shown = self.origin.as_deref().unwrap_or(&self.source);
        vec![format!("axlelife.{function}({shown})")]
    }
}

/// The cache `cache_dir` (default `.axlelife-cache`, as the CLI), or none with `no_cache`.
fn cache(cache_dir: Option<PathBuf>, no_cache: bool) -> axlelife::Result<Option<Cache>> {
    if no_cache {
        return Ok(None);
    }
    let dir = cache_dir.unwrap_or_else(|| PathBuf::from(".axlelife-cache"));
    Cache::open(&dir).map(Some)
}

fn out_ok(out: Option<&Path>) -> axlelife::Result<()> {
    out.map_or(Ok(()), |o| axlelife::report_io::check_output_dir(o, "out"))
}

/// A library result in Python.
fn py_ok<T>(py: Python<'_>, r: axlelife::Result<T>) -> PyResult<T> {
    r.map_err(|e| to_py(py, e))
}

#[pyfunction]
#[pyo3(signature = (route, origin=None, *, rules=None, cache_dir=None, no_cache=false, threads=None, out=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    route: String,
    origin: Option<String>,
    rules: Option<String>,
    cache_dir: Option<PathBuf>,
    no_cache: bool,
    threads: Option<usize>,
    out: Option<PathBuf>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Report> {
    let start = Instant::now();
    let input = Input {
        source: route,
        origin,
    };
    let prepared = py_ok(
        py,
        cli::run::prepare(threads, rules.as_deref(), || input.route()),
    )?;
    let warnings = route::warnings(&prepared.inputs);
    py_ok(py, out_ok(out.as_deref()))?;
    let cache = py_ok(py, cache(cache_dir, no_cache))?;
    let command_line = input.command_line("run");
    let a = interruptible(py, progress.as_ref(), OnStop::Wait, move |sink| {
        cli::run::assess(&prepared, cache.as_ref(), sink, start, command_line)
    })?;
    let report = Report::new(a.report, a.outcome, a.stats, warnings);
    if let Some(o) = &out {
        report.write_to(py, o)?;
    }
    Ok(report)
}

#[pyfunction]
#[pyo3(signature = (route, origin=None, *, rules, intervals_km=None, from_measured=None, costs=None, cache_dir=None, no_cache=false, threads=None, out=None, interval_reports=false, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    route: String,
    origin: Option<String>,
    rules: String,
    intervals_km: Option<String>,
    from_measured: Option<PathBuf>,
    costs: Option<String>,
    cache_dir: Option<PathBuf>,
    no_cache: bool,
    threads: Option<usize>,
    out: Option<PathBuf>,
    interval_reports: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Plan> {
    let start = Instant::now();
    let input = Input {
        source: route,
        origin,
    };
    let intervals = intervals_km.unwrap_or_else(|| "50000..300000:25000".into());
    // The checks of `axlelife plan`, in its order.
    let prepare = || -> axlelife::Result<_> {
        let threads = cli::run::threads_or_cores(threads)?;
        let rules = axlelife::rules::load(&rules)?;
        let intervals = route::sweep::parse_intervals(&intervals, "intervals_km")?;
        let mut inputs = input.route()?;
        if let Some(p) = &from_measured {
            inputs = route::with_measured_wheels(&inputs, p)?;
        }
        let costs = cli::plan::cost_source(costs.as_deref(), &inputs)?;
        let sweep = route::sweep::expand_sweep(&inputs, &intervals)?;
        out_ok(out.as_deref())?;
        Ok((threads, rules, intervals, inputs, costs, sweep))
    };
    let (threads, rules, intervals, inputs, costs, sweep) = py_ok(py, prepare())?;
    let cache = py_ok(py, cache(cache_dir, no_cache))?;
    let reports_dir = out.clone().filter(|_| interval_reports);
    let plan = interruptible(py, progress.as_ref(), OnStop::Wait, move |sink| {
        let p = cli::plan::SweepPlan {
            inputs: &inputs,
            sweep: &sweep,
            intervals: &intervals,
            rules: &rules,
            costs: costs.as_ref(),
            threads,
            study: None,
        };
        p.simulate(cache.as_ref(), sink, start, reports_dir.as_deref())
    })?;
    let plan = Plan::new(plan.0);
    if let Some(o) = &out {
        plan.write_to(py, o)?;
    }
    Ok(plan)
}

#[pyfunction]
#[pyo3(signature = (route, origin=None, *, samples=32, method="lhs".to_string(), seed=None, seeds_per_condition=None, rules=None, cache_dir=None, no_cache=false, threads=None, out=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn uncertainty(
    py: Python<'_>,
    route: String,
    origin: Option<String>,
    samples: usize,
    method: String,
    seed: Option<u64>,
    seeds_per_condition: Option<u32>,
    rules: Option<String>,
    cache_dir: Option<PathBuf>,
    no_cache: bool,
    threads: Option<usize>,
    out: Option<PathBuf>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Uncertainty> {
    let start = Instant::now();
    let input = Input {
        source: route,
        origin,
    };
    let design = py_ok(
        py,
        cli::uncertainty::design(
            &cli::uncertainty::StudyOptions {
                samples,
                method,
                seed,
                seeds_per_condition,
            },
            rules.as_deref(),
            threads,
            || input.route(),
        ),
    )?;
    py_ok(py, out_ok(out.as_deref()))?;
    let cache = py_ok(py, cache(cache_dir, no_cache))?;
    let command_line = input.command_line("uncertainty");
    let (study, reports, design_km) =
        interruptible(py, progress.as_ref(), OnStop::Wait, move |sink| {
            let (s, reports) = design.simulate(cache.as_ref(), sink, start, command_line)?;
            Ok((s, reports, design.design_km()))
        })?;
    let u = Uncertainty::new(study, reports, design_km);
    if let Some(o) = &out {
        u.write_to(py, o)?;
    }
    Ok(u)
}

/// A report given to `check` or `diff`: one from `run` or a `report.json` path.
#[derive(FromPyObject)]
pub enum ReportArg {
    Native(Py<Report>),
    Path(PathBuf),
}

impl ReportArg {
    /// The report and the path that messages and the diff name it by.
    fn get(&self) -> axlelife::Result<(axlelife::report::Report, PathBuf)> {
        match self {
            ReportArg::Native(r) => Ok((r.get().report.clone(), PathBuf::from("<report>"))),
            ReportArg::Path(p) => Ok((axlelife::rules::read_report(p)?, p.clone())),
        }
    }
}

/// `axlelife check --rules RULES REPORT [--baseline BASE]`.
#[pyfunction]
#[pyo3(signature = (report, rules, *, baseline=None))]
pub fn check(
    py: Python<'_>,
    report: ReportArg,
    rules: String,
    baseline: Option<ReportArg>,
) -> PyResult<Verdict> {
    let outcome = (|| {
        let set = axlelife::rules::load(&rules)?;
        if let ReportArg::Path(p) = &report {
            if cli::check::is_study(p) {
                if baseline.is_some() {
                    return Err(axlelife::InputError::new(
                        "a study has no baseline: `baseline` compares one report with another",
                    )
                    .field("baseline")
                    .into());
                }
                return cli::check::study_outcome(&set, p);
            }
        }
        let (report, path) = report.get()?;
        let base = match &baseline {
            Some(b) => {
                let (base, base_path) = b.get()?;
                axlelife::report::diff::check_comparable(&base, &base_path, &report, &path)?;
                Some(base)
            }
            None => None,
        };
        axlelife::rules::evaluate_with_baseline(&set, &report, base.as_ref())
    })();
    Ok(Verdict::new(py_ok(py, outcome)?))
}

/// `axlelife diff BASE NEW [--max-l10-drop-pct P]`.
#[pyfunction]
#[pyo3(signature = (base, new, max_l10_drop_pct=None))]
pub fn diff(
    py: Python<'_>,
    base: ReportArg,
    new: ReportArg,
    max_l10_drop_pct: Option<f64>,
) -> PyResult<Diff> {
    let d = (|| {
        axlelife::report::diff::check_max_l10_drop_pct(max_l10_drop_pct)?;
        let (b, bp) = base.get()?;
        let (n, np) = new.get()?;
        axlelife::report::diff::diff(&b, &bp, &n, &np, max_l10_drop_pct)
    })();
    Ok(Diff::new(py_ok(py, d)?))
}

/// `axlelife simulate CASE [--duration-s D] [--seed S] [--step-check]`.
#[pyfunction]
#[pyo3(signature = (case, origin=None, *, duration_s=None, seed=None, step_check=false, out=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    case: String,
    origin: Option<String>,
    duration_s: Option<f64>,
    seed: Option<u64>,
    step_check: bool,
    out: Option<PathBuf>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Simulation> {
    let input = Input {
        source: case,
        origin,
    };
    let loaded = py_ok(py, input.load::<config::CaseSpec>("case"))?;
    py_ok(py, out_ok(out.as_deref()))?;
    let options = cli::simulate::Options {
        duration_s,
        seed,
        step_check,
    };
    let sim = interruptible(py, progress.as_ref(), OnStop::Abandon, move |sink| {
        use axlelife::route::execute::Progress;
        let mut tell = |_: &str, f: f64| sink.update(0, 1, f);
        cli::simulate::simulate(&loaded, &options, &mut tell)
    })?;
    let sim = Simulation::new(sim);
    if let Some(o) = &out {
        sim.write_to(py, o)?;
    }
    Ok(sim)
}

/// `axlelife wheel FILE [--wheel-diameter-mm D] [--max-order K]`.
#[pyfunction]
#[pyo3(signature = (path, *, wheel_diameter_mm=None, max_order=None))]
pub fn wheel(
    py: Python<'_>,
    path: PathBuf,
    wheel_diameter_mm: Option<f64>,
    max_order: Option<u32>,
) -> PyResult<WheelSpectrum> {
    let r = cli::wheel::spectrum(&path, wheel_diameter_mm, max_order);
    Ok(WheelSpectrum::new(py_ok(py, r)?))
}

/// A `report.json` read and verified as `check` reads it.
#[pyfunction]
pub fn read_report(py: Python<'_>, path: PathBuf) -> PyResult<Report> {
    let r = py_ok(py, axlelife::rules::read_report(&path))?;
    Ok(Report::new(r, None, Default::default(), Vec::new()))
}
