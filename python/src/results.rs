//! The result objects of the native module. Each holds the library's result and gives the CLI's
//! file contents: the JSON text as the CLI writes it, tables as the Parquet bytes the CLI
//! writes, Markdown and HTML, and `write(dir)` with the CLI's writer (so the files are the same
//! by construction).

use crate::errors::to_py;
use axlelife::report::{html, markdown, tables, verify};
use axlelife::route::execute::ExecutionStats;
use axlelife::rules::{Format, Outcome};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::{Path, PathBuf};

fn pretty(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string_pretty(v).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Run a library writer with the GIL released; its error as a Python exception.
fn write_with(py: Python<'_>, write: impl FnOnce() -> axlelife::Result<()> + Send) -> PyResult<()> {
    py.allow_threads(write).map_err(|e| to_py(py, e))
}

fn parquet<'py>(py: Python<'py>, t: &tables::Table) -> PyResult<Bound<'py, PyBytes>> {
    let bytes = t.to_parquet().map_err(|e| to_py(py, e))?;
    Ok(PyBytes::new(py, &bytes))
}

/// A route report (`axlelife run`), sealed as `report.json` is written.
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Report {
    pub report: axlelife::report::Report,
    outcome: Option<Outcome>,
    stats: ExecutionStats,
    warnings: Vec<String>,
}

impl Report {
    pub fn new(
        mut report: axlelife::report::Report,
        outcome: Option<Outcome>,
        stats: ExecutionStats,
        warnings: Vec<axlelife::route::RouteWarning>,
    ) -> Report {
        if !verify::is_sealed(&report) {
            verify::seal(&mut report);
        }
        let warnings = warnings
            .into_iter()
            .map(|w| format!("{}{}", w.at, w.text))
            .collect();
        Report {
            report,
            outcome,
            stats,
            warnings,
        }
    }

    pub fn write_to(&self, py: Python<'_>, dir: &Path) -> PyResult<()> {
        write_with(py, || axlelife::report::write_all(&self.report, dir))
    }
}

#[pymethods]
impl Report {
    /// `report.json` as the CLI writes it.
    fn json_text(&self) -> PyResult<String> {
        Ok(pretty(&self.report)? + "\n")
    }

    /// One of the report's tables (`conditions`, `bearings`, `rows`, `exceedance`) as the
    /// Parquet bytes of `<name>.parquet`.
    fn table<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyBytes>> {
        let Some((_, t)) = tables::all(&self.report)
            .into_iter()
            .find(|(s, _)| *s == name)
        else {
            return Err(PyValueError::new_err(format!("no table {name:?}")));
        };
        parquet(py, &t)
    }

    fn markdown(&self) -> String {
        markdown::render(&self.report)
    }

    /// `report.html`.
    fn html(&self) -> String {
        html::render(&self.report)
    }

    /// The report's plots as inline SVG (an HTML fragment).
    fn plots_html(&self) -> String {
        html::plots(&self.report)
    }

    /// The headline: route, worst bearing with its L10, conditions simulated and cached.
    fn headline<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.report;
        let worst = r.worst().map_err(|e| to_py(py, e))?;
        let d = PyDict::new(py);
        d.set_item("route", &r.route.name)?;
        d.set_item("worst_bearing", &worst.id)?;
        d.set_item("l10_km", worst.l10_km)?;
        d.set_item("l10_years", worst.l10_years)?;
        d.set_item("conditions", r.conditions.len())?;
        d.set_item("simulated", self.stats.simulated)?;
        d.set_item("from_cache", self.stats.from_cache)?;
        let healthy = r.numerical_health.as_ref().is_none_or(|h| h.healthy);
        d.set_item("numerically_healthy", healthy)?;
        Ok(d)
    }

    /// The route inputs' warnings (`file:line:column: text`), as the CLI prints them.
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The rules' outcome when the run had rules.
    fn verdict(&self) -> Option<Verdict> {
        self.outcome.clone().map(Verdict::new)
    }

    /// Write `report.json`, `report.md`, `report.html` and the tables into `dir` (created if
    /// missing), as `axlelife run --out dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        self.write_to(py, &dir)
    }
}

/// An acceptance-rule outcome (`axlelife check`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Verdict {
    outcome: Outcome,
}

impl Verdict {
    pub fn new(outcome: Outcome) -> Verdict {
        Verdict { outcome }
    }
}

#[pymethods]
impl Verdict {
    /// What `axlelife check --format json` prints.
    fn json_text(&self) -> String {
        axlelife::rules::render(&self.outcome, Format::Json)
    }
    fn text(&self) -> String {
        axlelife::rules::render(&self.outcome, Format::Text)
    }
    fn markdown(&self) -> String {
        axlelife::rules::render(&self.outcome, Format::Markdown)
    }
    /// JUnit XML, as `--junit` writes it.
    fn junit_xml(&self) -> String {
        axlelife::rules::junit_xml(&self.outcome)
    }
    /// The CLI's exit code: 0 no error-severity rule fails, 1 one does.
    fn exit_code(&self) -> u8 {
        self.outcome.exit_code()
    }
}

/// An interval plan (`axlelife plan`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Plan {
    plan: axlelife::plan::Plan,
}

impl Plan {
    pub fn new(plan: axlelife::plan::Plan) -> Plan {
        Plan { plan }
    }
    pub fn write_to(&self, py: Python<'_>, dir: &Path) -> PyResult<()> {
        write_with(py, || axlelife::plan::render::write_all(&self.plan, dir))
    }
}

#[pymethods]
impl Plan {
    /// `plan.json` as the CLI writes it.
    fn json_text(&self) -> PyResult<String> {
        Ok(pretty(&self.plan)? + "\n")
    }
    /// `plan.parquet`.
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        parquet(py, &axlelife::plan::render::table(&self.plan))
    }
    fn markdown(&self) -> String {
        axlelife::plan::render::markdown(&self.plan)
    }
    fn html(&self) -> String {
        axlelife::plan::render::html(&self.plan)
    }
    /// 0 with a recommendation, 1 when no interval passes (the CLI's exit code).
    fn exit_code(&self) -> u8 {
        u8::from(self.plan.recommended_interval_km.is_none())
    }
    /// Write plan.json, plan.md, plan.html, plan.csv and plan.parquet into `dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        self.write_to(py, &dir)
    }
}

/// The comparison of two reports (`axlelife diff`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Diff {
    diff: axlelife::report::diff::ReportDiff,
}

impl Diff {
    pub fn new(diff: axlelife::report::diff::ReportDiff) -> Diff {
        Diff { diff }
    }
}

#[pymethods]
impl Diff {
    /// What `axlelife diff --format json` prints.
    fn json_text(&self) -> String {
        axlelife::report::diff::json(&self.diff)
    }
    fn text(&self) -> String {
        axlelife::report::diff::text(&self.diff)
    }
    fn markdown(&self) -> String {
        axlelife::report::diff::markdown(&self.diff)
    }
    fn junit_xml(&self) -> String {
        axlelife::report::diff::junit(&self.diff)
    }
    /// 0, or 1 when an `l10_km` dropped by more than `max_l10_drop_pct`.
    fn exit_code(&self) -> u8 {
        self.diff.exit_code
    }
}

/// A simulation (`axlelife simulate`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Simulation {
    sim: axlelife::cli::simulate::Simulation,
}

impl Simulation {
    pub fn new(sim: axlelife::cli::simulate::Simulation) -> Simulation {
        Simulation { sim }
    }
    pub fn write_to(&self, py: Python<'_>, dir: &Path) -> PyResult<()> {
        write_with(py, || self.sim.write(dir))
    }
}

#[pymethods]
impl Simulation {
    /// `summary.json` as the CLI writes it.
    fn json_text(&self) -> String {
        format!("{}\n", self.sim.summary_json)
    }
    /// `histories.parquet`.
    fn histories<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let rec = &self.sim.recorder;
        let mut cols: Vec<(&str, &[f64])> = vec![("time_s", &rec.time)];
        for (n, d) in self.sim.histories.iter().zip(&rec.data) {
            cols.push((n.as_str(), d.as_slice()));
        }
        let bytes = axlelife::report_io::parquet_bytes(&cols).map_err(PyValueError::new_err)?;
        Ok(PyBytes::new(py, &bytes))
    }
    /// The CLI's one-line result.
    fn line(&self) -> String {
        self.sim.line.clone()
    }
    /// Numerical-health and step-check warnings, as the CLI prints them.
    fn warnings(&self) -> Vec<String> {
        self.sim.warnings()
    }
    /// Write summary.json and histories.parquet into `dir`, as `axlelife simulate --out dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        self.write_to(py, &dir)
    }
}

/// The order spectrum of measured wheels (`axlelife wheel`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct WheelSpectrum {
    report: axlelife::cli::wheel::WheelSpectrumReport,
}

impl WheelSpectrum {
    pub fn new(report: axlelife::cli::wheel::WheelSpectrumReport) -> WheelSpectrum {
        WheelSpectrum { report }
    }
}

#[pymethods]
impl WheelSpectrum {
    /// What `axlelife wheel --json` prints.
    fn json_text(&self) -> PyResult<String> {
        Ok(pretty(&self.report)? + "\n")
    }
    fn text(&self) -> String {
        axlelife::cli::wheel::text(&self.report)
    }
    fn markdown(&self) -> String {
        axlelife::cli::wheel::markdown(&self.report)
    }
    /// The plot `--plot FILE.svg` writes.
    fn svg(&self) -> String {
        axlelife::cli::wheel::plot_svg(&self.report)
    }
    /// Write `wheel.json` (the `--json` output) and `wheel.svg` (the `--plot` file) into `dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        let json = self.json_text()?;
        let svg = self.svg();
        write_with(py, || {
            std::fs::create_dir_all(&dir).map_err(|e| axlelife::Error::io(&dir, e))?;
            axlelife::report_io::write_atomic(&dir.join("wheel.json"), json.as_bytes())?;
            axlelife::report_io::write_atomic(&dir.join("wheel.svg"), svg.as_bytes())
        })
    }
}

/// An uncertainty study (`axlelife uncertainty`).
#[pyclass(frozen, module = "axlelife._axlelife")]
pub struct Uncertainty {
    study: axlelife::uncertainty::Study,
    /// Every sample's sealed report (written to `samples/`).
    reports: Vec<axlelife::report::Report>,
    design_km: f64,
}

impl Uncertainty {
    pub fn new(
        study: axlelife::uncertainty::Study,
        reports: Vec<axlelife::report::Report>,
        design_km: f64,
    ) -> Uncertainty {
        Uncertainty {
            study,
            reports,
            design_km,
        }
    }
    pub fn write_to(&self, py: Python<'_>, dir: &Path) -> PyResult<()> {
        write_with(py, || {
            axlelife::uncertainty::render::write_all(
                &self.study,
                &self.reports,
                self.design_km,
                dir,
            )
        })
    }
}

#[pymethods]
impl Uncertainty {
    /// `uncertainty.json` as the CLI writes it.
    fn json_text(&self) -> PyResult<String> {
        Ok(pretty(&self.study)? + "\n")
    }
    fn markdown(&self) -> String {
        axlelife::uncertainty::render::markdown(&self.study, self.design_km)
    }
    fn html(&self) -> String {
        axlelife::uncertainty::render::html(&self.study, self.design_km)
    }
    /// Write uncertainty.json, uncertainty.md, uncertainty.html and samples/ (every sample's
    /// report) into `dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        self.write_to(py, &dir)
    }
}
