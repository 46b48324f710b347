//! Acceptance rules (`rules/*.yaml`) checked against `report.json`: the rule-file schema and its
//! validation ([`spec`]), metric lookup and verdicts ([`evaluate`](mod@evaluate)), text/JSON/Markdown tables
//! ([`render`](mod@render)) and JUnit XML ([`junit`]). See `rules/README.md` for the file format.
//!
//! ```no_run
//! # fn main() -> axlelife::Result<()> {
//! use axlelife::rules;
//! let set = rules::load("rules/multiple-unit-guideline.yaml")?;
//! let report = rules::read_report("out/report.json".as_ref())?;
//! let outcome = rules::evaluate(&set, &report)?;
//! print!("{}", rules::render(&outcome, rules::Format::Text));
//! rules::write_junit(&outcome, "results.xml".as_ref())?;
//! std::process::exit(outcome.exit_code() as i32);
//! # }
//! ```

pub mod evaluate;
pub mod junit;
pub mod render;
pub mod report_file;
pub mod spec;

pub use evaluate::{
    evaluate, evaluate_with_baseline, exceedance, judge_against, rule_error, scoped_values, Check,
    Outcome, Summary, Verdict,
};
pub use junit::{junit_xml, junit_xml_routes, write_junit};
pub use render::{render, Format};
pub use report_file::{read_report, report_from_str};
pub use spec::{
    load, parse, BaselineLimit, Comparator, Metric, MetricName, Per, Rule, RuleFile, RuleSet,
    Scope, Severity, StudyStatistic, RULES_VERSION,
};
