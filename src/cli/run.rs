//! `axlelife run ROUTE`: route assessment. Loads and checks everything first (exit 2
//! before any simulation), expands the route into conditions, simulates the ones not in the
//! cache in parallel, aggregates and writes the report folder.

use super::output_format::OutputFormat;
use super::progress::{Mode, Reporter};
use crate::route::cache::Cache;
use crate::route::execute::execute;
use crate::{route, Error};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Route profile (built-in route name or path).
    pub route: String,
    /// Output folder (a directory, created if missing; default `reports/<route-name>`): report.json,
    /// report.md, report.html and the tables.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub exec: ExecArgs,
    /// Print the conditions and stop (no simulation).
    #[arg(long)]
    pub dry_run: bool,
    /// Check the report against these acceptance rules (path or built-in name); exit 1 when an
    /// error-severity rule fails, as `axlelife check`.
    #[arg(long)]
    pub rules: Option<String>,
    /// With --rules: also write JUnit XML (one test case per rule × scope).
    #[arg(long, requires = "rules")]
    pub junit: Option<PathBuf>,
    /// Result on stdout as `--format text|json|markdown` (`--json` = json): without --rules a
    /// summary of the run; with --rules the rule table, in JSON exactly as `axlelife check
    /// --format json` prints it (the summary then goes to stderr).
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

/// `run --dry-run`: the conditions the route expands into.
#[derive(Debug, serde::Serialize)]
struct DryRun<'a> {
    route: &'a str,
    conditions: usize,
    list: Vec<DryRunCondition<'a>>,
}

#[derive(Debug, serde::Serialize)]
struct DryRunCondition<'a> {
    id: &'a str,
    speed_kmh: f64,
    payload_kg: f64,
    polygon_mm: Vec<f64>,
    /// Wheels with measured out-of-roundness (0: the growth law's polygon).
    #[serde(skip_serializing_if = "is_zero")]
    measured_wheels: usize,
    /// Largest measured order's amplitude, mm.
    #[serde(skip_serializing_if = "is_zero_f")]
    measured_largest_mm: f64,
    seed: u64,
    /// The seed as text (above 2^53 a JSON number loses digits in many tools).
    seed_text: String,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn is_zero_f(x: &f64) -> bool {
    *x == 0.0
}

/// What `run` prints with `--format json|markdown` (without --rules).
#[derive(Debug, serde::Serialize)]
struct RunSummary<'a> {
    route: &'a str,
    conditions: usize,
    simulated: usize,
    from_cache: usize,
    wall_time_s: f64,
    worst_bearing: &'a str,
    l10_km: f64,
    l10_years: f64,
    numerically_healthy: bool,
    out: String,
}

/// How the commands that simulate run: cache, threads (`run` and `plan`).
#[derive(Debug, Args)]
pub struct ExecArgs {
    /// Cache directory of simulated conditions (one file per condition id); `--store` is the
    /// same (a store populated by `run-conditions` is reused).
    #[arg(long, visible_alias = "store", default_value = ".axlelife-cache")]
    pub cache_dir: PathBuf,
    /// Simulate every condition again (the cache is neither read nor written).
    #[arg(long)]
    pub no_cache: bool,
    /// Worker threads (default: available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress on stderr (otherwise a bar on a terminal, timestamped lines in a log).
    #[arg(long, short)]
    pub quiet: bool,
}

impl ExecArgs {
    /// The cache directory, opened (and created), or none with `--no-cache`.
    pub(crate) fn cache(&self) -> crate::Result<Option<Cache>> {
        Ok(if self.no_cache {
            None
        } else {
            Some(Cache::open(&self.cache_dir)?)
        })
    }
}

/// `--threads` or the available cores.
/// `--threads` checked (at least 1; exit 2 otherwise), or the available cores when absent.
/// Shared by every command that simulates or aggregates.
pub fn threads_or_cores(threads: Option<usize>) -> crate::Result<usize> {
    if let Some(t) = threads {
        crate::input::check_threads(t)?;
    }
    Ok(threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    }))
}

/// A route assessment loaded and checked, before anything is simulated.
pub struct Prepared {
    pub threads: usize,
    pub rules: Option<crate::rules::RuleSet>,
    pub inputs: route::RouteInputs,
    pub exp: route::expand::Expansion,
}

/// Threads checked, rules loaded (first: a bad rule file stops before the route is read), the
/// route loaded by `load_route` and expanded into its conditions: every error that can be found
/// without simulating.
pub fn prepare(
    threads: Option<usize>,
    rules: Option<&str>,
    load_route: impl FnOnce() -> crate::Result<route::RouteInputs>,
) -> crate::Result<Prepared> {
    let threads = threads_or_cores(threads)?;
    let rules = rules.map(crate::rules::load).transpose()?;
    if let Some(r) = &rules {
        r.refuse_study_rules("run", super::STUDY_REMEDY)?;
    }
    let inputs = load_route()?;
    let exp = route::expand::expand(&inputs)?;
    Ok(Prepared {
        threads,
        rules,
        inputs,
        exp,
    })
}

/// What a route assessment gives: the report (with the rules' verdicts when there are rules),
/// the rules' outcome and how the conditions' results were obtained.
pub struct Assessment {
    pub report: crate::report::Report,
    pub outcome: Option<crate::rules::Outcome>,
    pub stats: crate::route::execute::ExecutionStats,
}

/// `run`'s computation without its output: the conditions simulated (those not in `cache`),
/// the report aggregated (wall time from `start`) and checked against the rules. The CLI and
/// the Python package both call it, so both write the same report.
pub fn assess(
    p: &Prepared,
    cache: Option<&Cache>,
    progress: &dyn crate::route::execute::Progress,
    start: Instant,
    command_line: Vec<String>,
) -> crate::Result<Assessment> {
    let (inputs, exp) = (&p.inputs, &p.exp);
    let (results, stats) = execute(&exp.conditions, &exp.ids, cache, p.threads, progress)
        .map_err(|e| with_segments(e, inputs, exp))?;
    let mut report = route::aggregate::aggregate(
        inputs,
        exp,
        &results,
        &stats,
        p.threads,
        start.elapsed().as_secs_f64(),
    )?;
    report.timing.command_line = command_line;
    // The verdicts go into the report (evaluated on it before they are added: no rule reads them).
    let outcome = match &p.rules {
        Some(set) => {
            let o = crate::rules::evaluate(set, &report)?;
            report.verdicts = Some(crate::rules::evaluate::verdicts(&o));
            if let Some(p) = &mut report.provenance {
                p.command = format!("{} --rules {}", p.command, o.rules_name);
            }
            Some(o)
        }
        None => None,
    };
    Ok(Assessment {
        report,
        outcome,
        stats,
    })
}

pub fn run(a: RunArgs) -> crate::Result<u8> {
    if let Some(p) = &a.junit {
        crate::report_io::check_output_file(p, "--junit")?;
    }
    let start = Instant::now();
    let prepared = prepare(a.exec.threads, a.rules.as_deref(), || route::load(&a.route))?;
    let (inputs, exp) = (&prepared.inputs, &prepared.exp);
    route::print_warnings(inputs);
    let name = inputs.route.value.name.clone();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join(&name));
    if let Some(j) = &a.junit {
        let inputs = [std::path::Path::new(&a.route)];
        crate::report_io::check_not_an_input(j, "--junit", &inputs)?;
        // The report folder is written as a unit: the JUnit file must not be one of its files.
        if let (Ok(j_abs), Ok(out_abs)) = (std::path::absolute(j), std::path::absolute(&out)) {
            if j_abs.starts_with(&out_abs) {
                return Err(crate::InputError::new(format!(
                    "is inside the report folder {} (--out), whose files the run writes; put \
                     the JUnit file beside it",
                    out.display()
                ))
                .field("--junit")
                .value(j.display())
                .into());
            }
        }
    }
    if a.dry_run {
        return print_dry_run(&a, &name, exp);
    }
    // The output folder must be usable before hours of simulation.
    crate::report_io::check_output_dir(&out, "--out")?;
    let cache = a.exec.cache()?;
    let bar = Reporter::new(Mode::detect(a.exec.quiet), "condition");
    let Assessment {
        report,
        outcome,
        stats,
    } = assess(
        &prepared,
        cache.as_ref(),
        &bar,
        start,
        std::env::args().collect(),
    )?;
    bar.finish();
    crate::report::write_all(&report, &out)?;
    let worst = report.worst()?;
    let wall = start.elapsed().as_secs_f64();
    let lines = format!(
        "{name}: {} conditions ({} simulated, {} from the cache) in {wall:.1} s; worst bearing {}: L10 = {:.3e} km ({} years)\nwrote {}/report.json, report.md, report.html and tables\n",
        exp.conditions.len(),
        stats.simulated,
        stats.from_cache,
        worst.id,
        worst.l10_km,
        crate::render::number::fixed(worst.l10_years, 1),
        out.display()
    );
    let healthy = report.numerical_health.as_ref().is_none_or(|h| h.healthy);
    if !healthy {
        if let Some(text) = report.numerical_health_summary() {
            eprintln!("warning: {text}");
        }
    }
    let format = a.output.get();
    match (&outcome, format) {
        (Some(_), OutputFormat::Json) => eprint!("{lines}"),
        (_, OutputFormat::Text) => print!("{lines}"),
        (Some(_), OutputFormat::Markdown) => println!("{}", lines.replace('\n', "\n\n").trim_end()),
        (None, f) => super::output_format::emit(
            f,
            &format!("Route assessment: {name}"),
            &RunSummary {
                route: &name,
                conditions: exp.conditions.len(),
                simulated: stats.simulated,
                from_cache: stats.from_cache,
                wall_time_s: wall,
                worst_bearing: &worst.id,
                l10_km: worst.l10_km,
                l10_years: worst.l10_years,
                numerically_healthy: healthy,
                out: out.display().to_string(),
            },
            || {},
        )?,
    }
    match &outcome {
        Some(o) => super::check::print_outcome(o, format.into(), a.junit.as_deref()),
        None => Ok(super::EXIT_OK),
    }
}

/// `--dry-run`: the conditions the route expands to, nothing simulated.
fn print_dry_run(a: &RunArgs, name: &str, exp: &route::expand::Expansion) -> crate::Result<u8> {
    let rows: Vec<DryRunCondition> = exp
        .conditions
        .iter()
        .zip(&exp.ids)
        .map(|(c, id)| DryRunCondition {
            id,
            speed_kmh: significant(c.speed_kmh, 6),
            payload_kg: significant(c.payload_kg, 6),
            polygon_mm: c
                .polygon
                .iter()
                .map(|h| significant(h.amplitude_mm, 6))
                .collect(),
            measured_wheels: c.wheel_harmonics.len(),
            measured_largest_mm: c
                .wheel_harmonics
                .iter()
                .flat_map(|w| w.harmonics.iter())
                .map(|h| significant(h.amplitude_mm, 6))
                .fold(0.0, f64::max),
            seed: c.seed,
            seed_text: c.seed.to_string(),
        })
        .collect();
    let list = DryRun {
        route: name,
        conditions: rows.len(),
        list: rows,
    };
    super::output_format::emit(
        a.output.get(),
        &format!("Conditions of {name}"),
        &list,
        || {
            let tick = super::output_format::human;
            for c in &list.list {
                let polygon: Vec<String> = c.polygon_mm.iter().map(|&x| tick(x)).collect();
                let measured = if c.measured_wheels == 0 {
                    String::new()
                } else {
                    format!(
                        " measured wheels ({} wheels, largest order {} mm)",
                        c.measured_wheels,
                        tick(c.measured_largest_mm)
                    )
                };
                println!(
                    "{} {} km/h payload {} kg polygon [{}] mm{measured} seed {}",
                    c.id,
                    tick(c.speed_kmh),
                    tick(c.payload_kg),
                    polygon.join(", "),
                    c.seed
                );
            }
            println!("{} conditions", list.conditions);
        },
    )?;
    Ok(super::EXIT_OK)
}

/// A numerical failure names its condition by id: add where on the route that condition is run
/// (segments, load states, polygon mileage), so that the message says where, not only what.
pub(crate) fn with_segments(
    e: Error,
    inputs: &route::RouteInputs,
    exp: &route::expand::Expansion,
) -> Error {
    let Error::Numerical { what, detail } = e else {
        return e;
    };
    let Some(ci) = exp
        .ids
        .iter()
        .position(|id| detail.contains(&format!("condition {id}")))
    else {
        return Error::Numerical { what, detail };
    };
    let r = &inputs.route.value;
    let mut used: Vec<String> = Vec::new();
    for k in exp.contributions.iter().filter(|k| k.condition == ci) {
        let s = &r.segments[k.segment];
        let u = format!(
            "segment `{}` ({} km/h), load state `{}`, polygon at {} km",
            s.name, s.speed_kmh, r.load_states[k.load_state].name, exp.nodes[k.node].mileage_km
        );
        if !used.contains(&u) {
            used.push(u);
        }
    }
    let shown = used.len().min(3);
    let more = if used.len() > shown {
        format!(" and {} more", used.len() - shown)
    } else {
        String::new()
    };
    Error::Numerical {
        what,
        detail: format!("{detail}; run for {}{more}", used[..shown].join("; ")),
    }
}

/// `x` rounded to `digits` significant digits (0.019999999999999997 → 0.02).
pub(crate) fn significant(x: f64, digits: usize) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.*e}", digits.saturating_sub(1))
        .parse()
        .unwrap_or(x)
}
