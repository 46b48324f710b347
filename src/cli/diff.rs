//! `axlelife diff BASE/report.json NEW/report.json [--max-l10-drop-pct P] [--format
//! text|json|markdown] [--junit F]`: per bearing and row, the change of every life and load
//! figure between two route reports. Exit 0, 1 when an `l10_km` figure drops by more than P %,
//! 2 when a report is invalid or the two are not comparable (different bearings, life method or
//! model revision: the message says which).

use crate::report::diff;
use crate::rules::Format;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The baseline report (`report.json`).
    pub base: PathBuf,
    /// The report to compare with it.
    pub new: PathBuf,
    /// Fail (exit 1) when any bearing's or row's `l10_km` is more than this many per cent below
    /// the baseline's.
    #[arg(long)]
    pub max_l10_drop_pct: Option<f64>,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
    /// Also write JUnit XML (one test case per bearing and row `l10_km`) to this file.
    #[arg(long)]
    pub junit: Option<PathBuf>,
}

pub fn run(a: DiffArgs) -> crate::Result<u8> {
    if let Some(p) = &a.junit {
        crate::report_io::check_output_file(p, "--junit")?;
        crate::report_io::check_not_an_input(p, "--junit", &[&a.base, &a.new])?;
    }
    diff::check_max_l10_drop_pct(a.max_l10_drop_pct)?;
    let base = crate::rules::read_report(&a.base)?;
    let new = crate::rules::read_report(&a.new)?;
    for (r, p) in [(&base, &a.base), (&new, &a.new)] {
        if !crate::report::verify::is_sealed(r) {
            eprintln!(
                "note: {} has no content digest: its consistency was checked, but an edit cannot \
                 be detected",
                p.display()
            );
        }
    }
    let d = diff::diff(&base, &a.base, &new, &a.new, a.max_l10_drop_pct)?;
    if let Some(j) = &a.junit {
        crate::report_io::write_atomic(j, diff::junit(&d).as_bytes())?;
    }
    print!(
        "{}",
        match Format::from(a.output.get()) {
            Format::Text => diff::text(&d),
            Format::Json => diff::json(&d),
            Format::Markdown => diff::markdown(&d),
        }
    );
    Ok(d.exit_code)
}
