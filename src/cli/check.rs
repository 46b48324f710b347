//! `axlelife check --rules FILE.yaml REPORT.json`: acceptance rules against a route report, or
//! over the samples of an uncertainty study (`STUDY/uncertainty.json`).
//! Exit 0 when no error-severity rule fails (warnings are shown), 1 when one fails, 2 for an
//! invalid rule file or report.

use crate::report::Report;
use crate::rules::{self, Format, RuleSet};
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Rule file (path, or built-in name: multiple-unit-guideline, reprofiling-planning, strict-example).
    #[arg(long)]
    pub rules: String,
    /// Route report (`report.json`, schema_version 1), or an uncertainty study
    /// (`uncertainty.json`, judged over its samples' reports in its `samples/` folder).
    pub report: PathBuf,
    /// Also write JUnit XML (one test case per rule × scope) to this file.
    #[arg(long)]
    pub junit: Option<PathBuf>,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
    /// Baseline report for rules that limit the change against it (`max_drop_pct_vs_baseline`,
    /// `max_rise_pct_vs_baseline`); it must be comparable (same bearings, life method and model
    /// revision, else exit 2).
    #[arg(long)]
    pub baseline: Option<PathBuf>,
}

pub fn run(a: CheckArgs) -> crate::Result<u8> {
    if let Some(p) = &a.junit {
        crate::report_io::check_output_file(p, "--junit")?;
        let mut inputs = vec![a.report.as_path(), std::path::Path::new(&a.rules)];
        inputs.extend(a.baseline.as_deref());
        crate::report_io::check_not_an_input(p, "--junit", &inputs)?;
    }
    let set = rules::load(&a.rules)?;
    if is_study(&a.report) {
        return check_study(&a, &set);
    }
    let report = rules::read_report(&a.report)?;
    if !crate::report::verify::is_sealed(&report) {
        eprintln!(
            "note: {} has no content digest (written before reports were sealed): its \
             consistency was checked, but an edit cannot be detected; regenerate it with \
             `axlelife run` to make it verifiable",
            a.report.display()
        );
    }
    let format = a.output.get().into();
    if let Some(bp) = &a.baseline {
        let base = rules::read_report(bp)?;
        crate::report::diff::check_comparable(&base, bp, &report, &a.report)?;
        let outcome = rules::evaluate_with_baseline(&set, &report, Some(&base))?;
        return print_outcome(&outcome, format, a.junit.as_deref());
    }
    check_and_print(&set, &report, format, a.junit.as_deref())
}

/// Whether `path` holds an uncertainty study (its `kind`), read cheaply; anything else is
/// read as a report, with the report's own errors.
pub fn is_study(path: &Path) -> bool {
    #[derive(serde::Deserialize)]
    struct KindOnly {
        kind: Option<String>,
    }
    crate::input::read_text(path, crate::input::MAX_JSON_BYTES)
        .ok()
        .and_then(|t| serde_json::from_str::<KindOnly>(&t).ok())
        .is_some_and(|k| k.kind.as_deref() == Some(crate::uncertainty::STUDY_KIND))
}

/// The rules judged over a study's samples (`crate::uncertainty::verdicts`).
fn check_study(a: &CheckArgs, set: &RuleSet) -> crate::Result<u8> {
    if a.baseline.is_some() {
        return Err(crate::error::InputError::new(
            "a study has no baseline: `--baseline` compares one report with another",
        )
        .field("--baseline")
        .into());
    }
    let outcome = study_outcome(set, &a.report)?;
    print_outcome(&outcome, a.output.get().into(), a.junit.as_deref())
}

/// The rules judged over the samples of the study whose uncertainty.json is at `path` (the
/// Python package's `check` calls it too).
pub fn study_outcome(set: &RuleSet, path: &Path) -> crate::Result<rules::Outcome> {
    let (_, reports) = crate::uncertainty::read_study(path)?;
    crate::uncertainty::verdicts::evaluate(set, &reports)
}

/// Evaluate, write the JUnit file if asked, print the table; returns the exit code. `run
/// --rules` calls this too, so both commands behave the same.
pub(crate) fn check_and_print(
    set: &RuleSet,
    report: &Report,
    format: Format,
    junit: Option<&Path>,
) -> crate::Result<u8> {
    let outcome = rules::evaluate(set, report)?;
    print_outcome(&outcome, format, junit)
}

/// Write the JUnit file if asked and print an evaluated outcome; returns the exit code.
pub(crate) fn print_outcome(
    outcome: &rules::Outcome,
    format: Format,
    junit: Option<&Path>,
) -> crate::Result<u8> {
    let outcome = outcome.clone();
    if let Some(p) = junit {
        rules::write_junit(&outcome, p)?;
    }
    print!("{}", rules::render(&outcome, format));
    Ok(outcome.exit_code())
}
