//! `axlelife merge plan.json --store DIR --out DIR`: check that a store holds every
//! condition of a conditions file (exit 2 naming the missing ones otherwise), that no route
//! changed since `conditions` (input digest), and write each route's report folder
//! (`OUT/<route name>/`) exactly as `axlelife run` would; only the `timing` block differs (wall
//! time, conditions simulated vs from the cache, simulated seconds, threads). When the conditions
//! file covers an interval sweep (`conditions --intervals-km`) and rules are given (here or in
//! the conditions file), it also writes each route's maintenance plan (`OUT/<route name>-plan/`)
//! exactly as `axlelife plan` would, and the exit code is 1 when no interval passes. A route
//! planned as a study (`conditions --uncertainty`) gets its study instead
//! (`OUT/<route name>-uncertainty/`, as `axlelife uncertainty` writes it).

use super::output_format::OutputFormat;
use crate::route::cache::Cache;
use crate::route::condition::ConditionResult;
use crate::route::execute::ExecutionStats;
use crate::route::merge::{MergedRoute, StoreContents};
use crate::route::shard::{ConditionsFile, PlannedRoute};
use crate::route::RouteInputs;
use crate::rules::{Outcome, RuleSet};
use crate::{route, Error};
use clap::Args;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Conditions file written by `axlelife conditions`.
    pub plan: PathBuf,
    /// Store directory the shards wrote into.
    #[arg(long)]
    pub store: PathBuf,
    /// Output directory: one report folder per route, `OUT/<route name>/`.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads of the aggregation (default: available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Check every report against these rules (default: the conditions file's `--rules`); exit 1
    /// when an error-severity rule fails.
    #[arg(long)]
    pub rules: Option<String>,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
    /// With rules (here or in the conditions file): also write JUnit XML, one test suite per
    /// route (`<rule set>.<route>`), one test case per rule × scope.
    #[arg(long)]
    pub junit: Option<PathBuf>,
}

/// The arguments resolved: absolute paths, the conditions file read, the rules loaded.
struct Setup {
    threads: usize,
    plan: ConditionsFile,
    store: PathBuf,
    out: PathBuf,
    junit: Option<PathBuf>,
    rules: Option<RuleSet>,
    format: OutputFormat,
}

impl Setup {
    fn from_args(a: &MergeArgs) -> crate::Result<Self> {
        let threads = super::run::threads_or_cores(a.threads)?;
        let plan = ConditionsFile::read(&a.plan)?;
        let rules_cli = match &a.rules {
            Some(r) => Some(crate::rules::load(r)?),
            None => None,
        };
        let store = super::run_conditions::absolute(&a.store)?;
        let out = super::run_conditions::absolute(&a.out)?;
        crate::report_io::check_output_dir(&out, "--out")?;
        let junit = a
            .junit
            .as_ref()
            .map(|p| super::run_conditions::absolute(p))
            .transpose()?;
        if let Some(p) = &junit {
            crate::report_io::check_output_file(p, "--junit")?;
            crate::report_io::check_not_an_input(p, "--junit", &[&a.plan])?;
        }
        if !store.is_dir() {
            return Err(Error::Input(vec![crate::error::InputError::new(format!(
                "--store {}: no such directory",
                store.display()
            ))]));
        }
        // Route paths in the conditions file are relative to where it was written.
        super::run_conditions::enter_plan_dir(&plan)?;
        let rules = match (rules_cli, &plan.rules) {
            (Some(r), _) => Some(r),
            (None, Some(r)) => Some(crate::rules::load(r)?),
            (None, None) => None,
        };
        let studies = plan.routes.iter().any(|r| r.uncertainty.is_some());
        if let (Some(r), false) = (&rules, studies) {
            r.refuse_study_rules("merge", super::STUDY_REMEDY)?;
        }
        if junit.is_some() && rules.is_none() {
            return Err(Error::Input(vec![crate::error::InputError::new(
                "--junit needs rules: give --rules, or write the conditions file with \
                 `axlelife conditions … --rules FILE`",
            )
            .field("--junit")]));
        }
        Ok(Setup {
            threads,
            plan,
            store,
            out,
            junit,
            rules,
            format: a.output.get(),
        })
    }

    /// `--format json`: one JSON document at the end; the progress lines go to stderr.
    fn json(&self) -> bool {
        self.format == OutputFormat::Json
    }

    fn say(&self, line: &str) {
        if self.json() {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    }
}

pub fn run(a: MergeArgs) -> crate::Result<u8> {
    let start = Instant::now();
    let s = Setup::from_args(&a)?;
    let current = route::merge::load_current_routes(&s.plan)?;
    for note in &current.text_only_changes {
        eprintln!("note: {note}");
    }
    let cache = Cache::open(&s.store)?;
    let results = match route::merge::read_store(&cache, &s.plan) {
        StoreContents::Complete(r) => r,
        StoreContents::Incomplete(missing) => {
            print_incomplete(&s, &missing);
            return Ok(super::EXIT_ERROR);
        }
    };
    note_stale_temp_files(&s.store);
    let mut code = super::EXIT_OK;
    let mut outcomes = Vec::new();
    let mut routes_json = Vec::new();
    for (r, inputs) in s.plan.routes.iter().zip(&current.inputs) {
        if let Some(study) = &r.uncertainty {
            let (study_code, study_json) = write_study(&s, r, study, inputs, &cache, start)?;
            code = code.max(study_code);
            routes_json.push(study_json);
            continue;
        }
        let merged = route::merge::merge_route(
            r,
            inputs,
            &results,
            s.threads,
            start.elapsed().as_secs_f64(),
        )?;
        let (route_code, route_json, outcome) =
            write_route(&s, r, inputs, merged, &results, start)?;
        code = code.max(route_code);
        outcomes.extend(outcome);
        routes_json.push(route_json);
    }
    if let Some(p) = &s.junit {
        crate::report_io::write_atomic(p, crate::rules::junit_xml_routes(&outcomes).as_bytes())?;
        s.say(&format!("wrote {}", p.display()));
    }
    if s.json() {
        super::print_json(&serde_json::json!({ "routes": routes_json, "exit_code": code }))?;
    }
    Ok(code)
}

fn print_incomplete(s: &Setup, missing: &[String]) {
    eprintln!(
        "error: the store {} is incomplete: {} of {} conditions are missing or corrupt; run \
         their shards again (`axlelife run-conditions` skips what is there):",
        s.store.display(),
        missing.len(),
        s.plan.conditions.len()
    );
    for m in missing {
        eprintln!("  {m}");
    }
}

/// Temporary files of killed writes are never read; they are deleted once certainly abandoned.
fn note_stale_temp_files(store: &std::path::Path) {
    let (removed, kept) =
        crate::report_io::remove_stale_temp_files(store, crate::report_io::STALE_TEMP_AGE);
    if removed + kept > 0 {
        eprintln!(
            "note: {} temporary files of interrupted writes in {}: {removed} older than {} min \
             deleted, {kept} younger kept (a task may still be writing them; they are never read)",
            removed + kept,
            store.display(),
            crate::report_io::STALE_TEMP_AGE.as_secs() / 60
        );
    }
}

/// Write one route's report folder (and its plan, for an interval sweep), print its line and
/// verdicts; returns the route's exit code, its JSON summary and its rule outcome.
fn write_route(
    s: &Setup,
    r: &PlannedRoute,
    inputs: &RouteInputs,
    merged: MergedRoute,
    results: &BTreeMap<String, ConditionResult>,
    start: Instant,
) -> crate::Result<(u8, serde_json::Value, Option<Outcome>)> {
    let mut report = merged.report;
    report.timing.command_line = std::env::args().collect();
    let dir = s.out.join(&r.name);
    crate::report::write_all(&report, &dir)?;
    let worst = report.worst()?;
    s.say(&format!(
        "{}: {} conditions merged; worst bearing {}: L10 = {:.3e} km ({} years); wrote {}/report.json",
        r.name,
        merged.conditions,
        worst.id,
        worst.l10_km,
        crate::render::number::fixed(worst.l10_years, 1),
        dir.display()
    ));
    let mut route_json = serde_json::json!({
        "route": r.name,
        "conditions": merged.conditions,
        "worst_bearing": worst.id,
        "l10_km": worst.l10_km,
        "l10_years": worst.l10_years,
        "report": dir.display().to_string(),
    });
    let Some(set) = &s.rules else {
        if r.intervals_km.is_some() {
            eprintln!(
                "note: {}: the conditions cover an interval sweep, but a maintenance plan needs \
                 rules (`--rules`); only the report at the route's own interval was written",
                r.name
            );
        }
        return Ok((super::EXIT_OK, route_json, None));
    };
    let outcome = crate::rules::evaluate(set, &report)?;
    let rendered = crate::rules::render(&outcome, s.format.into());
    if s.json() {
        route_json["verdicts"] = serde_json::from_str(&rendered)
            .map_err(|e| Error::Other(format!("rule table JSON: {e}")))?;
    } else {
        print!("{rendered}");
    }
    let mut code = outcome.exit_code();
    if let Some(iv) = &r.intervals_km {
        let plan_code = write_sweep_plan(s, r, inputs, iv, set, results, start, &mut route_json)?;
        code = code.max(plan_code);
    }
    Ok((code, route_json, Some(outcome)))
}

/// A route's uncertainty study (`conditions --uncertainty`): the design rebuilt from the route
/// and the planned samples, method and seed, every sample's report aggregated from the store
/// (complete: checked before), and `OUT/<route name>-uncertainty/` written as `uncertainty`
/// writes it, judged over the samples with the rules; returns the exit code and a summary.
fn write_study(
    s: &Setup,
    r: &PlannedRoute,
    study: &route::shard::PlannedStudy,
    inputs: &RouteInputs,
    cache: &Cache,
    start: Instant,
) -> crate::Result<(u8, serde_json::Value)> {
    let opts = super::uncertainty::StudyOptions {
        samples: study.samples,
        method: study.method.clone(),
        seed: Some(study.seed),
        seeds_per_condition: study.seeds_per_condition,
    };
    let mut d = super::uncertainty::design(&opts, None, Some(s.threads), || Ok(inputs.clone()))?;
    d.rules = s.rules.clone();
    let quiet = super::progress::Reporter::new(super::progress::Mode::Quiet, "condition");
    let (study_out, reports) =
        d.simulate(Some(cache), &quiet, start, std::env::args().collect())?;
    let dir = s.out.join(format!("{}-uncertainty", r.name));
    crate::uncertainty::render::write_all(&study_out, &reports, d.design_km(), &dir)?;
    s.say(&format!(
        "{}: uncertainty study of {} samples ({} conditions) merged; wrote {}/uncertainty.json",
        r.name,
        reports.len(),
        study_out.conditions,
        dir.display()
    ));
    let code = study_out
        .verdicts
        .as_ref()
        .map_or(super::EXIT_OK, |v| v.exit_code);
    let json = serde_json::json!({
        "route": r.name,
        "samples": reports.len(),
        "conditions": study_out.conditions,
        "uncertainty": dir.join("uncertainty.json").display().to_string(),
        "exit_code": code,
    });
    Ok((code, json))
}

/// An interval sweep (`conditions --intervals-km`): the maintenance plan as `plan` writes it,
/// from the same stored results; returns the plan's exit code.
#[allow(clippy::too_many_arguments)]
fn write_sweep_plan(
    s: &Setup,
    r: &PlannedRoute,
    inputs: &RouteInputs,
    iv: &[f64],
    set: &RuleSet,
    results: &BTreeMap<String, ConditionResult>,
    start: Instant,
    route_json: &mut serde_json::Value,
) -> crate::Result<u8> {
    let sw = route::sweep::expand_sweep(inputs, iv)?;
    let by_id = results.iter().map(|(k, v)| (k.as_str(), v)).collect();
    let stats = ExecutionStats {
        from_cache: sw.conditions.len(),
        ..Default::default()
    };
    // A sharded plan's costs are the route file's own `maintenance:` block.
    let costs = crate::plan::build::CostSource::of_route(inputs);
    let plan = crate::plan::build::build_plan(
        inputs,
        &sw,
        iv,
        set,
        &by_id,
        &stats,
        s.threads,
        start,
        None,
        costs.as_ref(),
    )?;
    let plan_dir = s.out.join(format!("{}-plan", r.name));
    if s.json() {
        crate::plan::render::write_all(&plan, &plan_dir)?;
        route_json["plan"] = serde_json::json!({
            "recommended_interval_km": plan.recommended_interval_km,
            "recommendation": plan.recommendation,
            "limiting_rules": plan.limiting_rules,
            "plan": plan_dir.join("plan.json").display().to_string(),
        });
    } else {
        super::plan::write_and_print(&plan, &stats, &plan_dir, start, s.format)?;
    }
    Ok(super::plan::exit_code(&plan))
}
