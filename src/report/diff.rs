//! Comparison of two route reports (`axlelife diff BASE NEW`, and `check --baseline`): whether
//! they are comparable, and per bearing and row the change of every life and load figure.
//!
//! Two reports are **comparable** when they describe the same bearings with the same life
//! method and the same simulation-model revision: the same bearing ids, the same bearing
//! component (`bearing`, and `inputs.bearing` — C, C0, geometry — when both carry it), the same
//! `method` and `tool.model_revision`. Anything else (route, speeds, polygon, rules, tool
//! version) may differ: that is what a comparison is for; differences of route and tool version
//! are listed as notes.
//!
//! Change: `change = new − base`, `change_pct = (new − base)/|base| · 100` (absent when base is
//! 0). For a life a negative change is a loss; `drop_pct = −change_pct` of an `l10_km` figure is
//! what `--max-l10-drop-pct` limits (every bearing's and every row's `l10_km`).

use super::model::{BearingReport, Report};
use crate::error::{Error, InputError};
use crate::render::junit::{CaseResult, TestCase, TestSuite, TestSuites};
use serde::Serialize;
use std::path::Path;

/// Why two reports cannot be compared: one line per difference.
pub fn incomparable(base: &Report, new: &Report) -> Vec<String> {
    let mut why = Vec::new();
    let ids = |r: &Report| r.bearings.iter().map(|b| b.id.clone()).collect::<Vec<_>>();
    if ids(base) != ids(new) {
        why.push(format!(
            "different bearings: base has {}, new has {}",
            ids(base).join(", "),
            ids(new).join(", ")
        ));
    }
    if base.bearing != new.bearing {
        why.push(format!(
            "different bearings: base bearing `{}`, new bearing `{}`",
            base.bearing, new.bearing
        ));
    } else if let (Some(a), Some(b)) = (&base.inputs, &new.inputs) {
        if a.bearing != b.bearing {
            why.push(format!(
                "different bearings: `{}` has other ratings or geometry in the two reports (C {} \
                 vs {} N, C0 {} vs {} N)",
                base.bearing, a.bearing.c_n, b.bearing.c_n, a.bearing.c0_n, b.bearing.c0_n
            ));
        }
    }
    if base.method != new.method {
        why.push(format!(
            "different life method: base `{}`, new `{}`",
            base.method, new.method
        ));
    }
    if base.tool.model_revision != new.tool.model_revision {
        why.push(format!(
            "different simulation-model revision: base {}, new {} (re-run the baseline with the \
             same axlelife, or compare reports of one revision)",
            base.tool.model_revision, new.tool.model_revision
        ));
    }
    why
}

/// Exit-2 error naming both files and every reason they are not comparable.
pub fn check_comparable(
    base: &Report,
    base_path: &Path,
    new: &Report,
    new_path: &Path,
) -> Result<(), Error> {
    let why = incomparable(base, new);
    if why.is_empty() {
        return Ok(());
    }
    Err(Error::Input(
        why.into_iter()
            .map(|w| {
                InputError::new(format!(
                    "the reports are not comparable: {w} (base {})",
                    base_path.display()
                ))
                .in_file(new_path)
            })
            .collect(),
    ))
}

/// One figure of a bearing or row in both reports.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FigureChange {
    /// Report field name (`l10_km`, `peak_outer_contact_load_n`, …).
    pub figure: &'static str,
    pub unit: &'static str,
    pub base: f64,
    pub new: f64,
    pub change: f64,
    /// Absent when base is 0.
    pub change_pct: Option<f64>,
}

impl FigureChange {
    fn new(figure: &'static str, unit: &'static str, base: f64, new: f64) -> Self {
        FigureChange {
            figure,
            unit,
            base,
            new,
            change: new - base,
            change_pct: (base != 0.0).then(|| (new - base) / base.abs() * 100.0),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RowChange {
    pub row: u32,
    pub figures: Vec<FigureChange>,
}

#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct BearingChange {
    pub id: String,
    pub figures: Vec<FigureChange>,
    pub rows: Vec<RowChange>,
}

/// An `l10_km` figure whose drop exceeds the threshold.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ThresholdFailure {
    /// Bearing id or `bearing.rowN`.
    pub target: String,
    pub figure: &'static str,
    pub base: f64,
    pub new: f64,
    pub drop_pct: f64,
    pub max_drop_pct: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ReportRef {
    pub file: String,
    pub route: String,
    pub tool_version: String,
    pub model_revision: u32,
    pub worst_bearing: String,
    pub content_digest: Option<String>,
}

/// `axlelife diff --format json`.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ReportDiff {
    pub kind: &'static str,
    pub schema_version: u32,
    pub base: ReportRef,
    pub new: ReportRef,
    pub comparable: bool,
    /// Differences that do not prevent the comparison (route, tool version, inputs).
    pub notes: Vec<String>,
    pub max_l10_drop_pct: Option<f64>,
    /// Largest drop of any `l10_km` figure (bearing or row), % (negative: every life rose).
    pub largest_l10_drop_pct: f64,
    pub largest_l10_drop_target: String,
    pub bearings: Vec<BearingChange>,
    pub failures: Vec<ThresholdFailure>,
    /// 0 no threshold crossed, 1 crossed.
    pub exit_code: u8,
}

pub const DIFF_KIND: &str = "axlelife-report-diff";

fn bearing_figures(a: &BearingReport, b: &BearingReport) -> Vec<FigureChange> {
    vec![
        FigureChange::new("l10_km", "km", a.l10_km, b.l10_km),
        FigureChange::new("l10_years", "years", a.l10_years, b.l10_years),
        FigureChange::new("lnm_km", "km", a.lnm_km, b.lnm_km),
        FigureChange::new("l10_iso281_km", "km", a.l10_iso281_km, b.l10_iso281_km),
        FigureChange::new(
            "l10_rainflow_km",
            "km",
            a.l10_rainflow_km,
            b.l10_rainflow_km,
        ),
        FigureChange::new("a_iso", "", a.a_iso, b.a_iso),
        FigureChange::new("p_eq_n", "N", a.p_eq_n, b.p_eq_n),
        FigureChange::new(
            "static_safety_s0",
            "",
            a.static_safety_s0,
            b.static_safety_s0,
        ),
        FigureChange::new(
            "peak_outer_contact_load_n",
            "N",
            a.peak_outer_contact_load_n,
            b.peak_outer_contact_load_n,
        ),
        FigureChange::new(
            "peak_contact_stress_mpa",
            "MPa",
            a.peak_contact_stress_mpa,
            b.peak_contact_stress_mpa,
        ),
        FigureChange::new(
            "damage_per_reprofiling_cycle",
            "",
            a.damage_per_reprofiling_cycle,
            b.damage_per_reprofiling_cycle,
        ),
    ]
}

fn reference(r: &Report, path: &Path) -> ReportRef {
    ReportRef {
        file: path.display().to_string(),
        route: r.route.name.clone(),
        tool_version: r.tool.version.clone(),
        model_revision: r.tool.model_revision,
        worst_bearing: r.worst_bearing.clone(),
        content_digest: r.content_digest.clone(),
    }
}

/// `--max-l10-drop-pct` (the Python package's `max_l10_drop_pct`): a percentage in [0, 100].
pub fn check_max_l10_drop_pct(p: Option<f64>) -> Result<(), Error> {
    match p {
        Some(p) if !(p.is_finite() && (0.0..=100.0).contains(&p)) => Err(crate::InputError::new(
            "must be a percentage in [0, 100] (the largest allowed drop of l10_km against the \
             baseline)",
        )
        .field("--max-l10-drop-pct")
        .value(p)
        .into()),
        _ => Ok(()),
    }
}

/// Compare two reports (comparability is checked first: exit-2 error otherwise).
pub fn diff(
    base: &Report,
    base_path: &Path,
    new: &Report,
    new_path: &Path,
    max_l10_drop_pct: Option<f64>,
) -> Result<ReportDiff, Error> {
    check_comparable(base, base_path, new, new_path)?;
    let mut notes = Vec::new();
    if base.route.name != new.route.name {
        notes.push(format!(
            "different routes: base `{}`, new `{}`",
            base.route.name, new.route.name
        ));
    }
    if base.tool.version != new.tool.version {
        notes.push(format!(
            "different tool versions: base {}, new {}",
            base.tool.version, new.tool.version
        ));
    }
    if base.input_digest != new.input_digest {
        notes.push("the inputs differ (input_digest)".into());
    } else {
        notes.push("same inputs (input_digest)".into());
    }
    if base.vehicle != new.vehicle {
        notes.push(format!(
            "different vehicles: base `{}`, new `{}`",
            base.vehicle, new.vehicle
        ));
    }
    if base.track != new.track {
        notes.push(format!(
            "different tracks: base `{}`, new `{}`",
            base.track, new.track
        ));
    }
    if base.reliability_pct != new.reliability_pct {
        notes.push(format!(
            "lnm_km at different reliabilities: base {} %, new {} %",
            base.reliability_pct, new.reliability_pct
        ));
    }
    let mut bearings = Vec::new();
    let mut failures = Vec::new();
    let mut largest = (f64::NEG_INFINITY, String::new());
    for (a, b) in base.bearings.iter().zip(&new.bearings) {
        let figures = bearing_figures(a, b);
        let mut rows = Vec::new();
        for ra in &a.rows {
            let Some(rb) = b.rows.iter().find(|r| r.row == ra.row) else {
                notes.push(format!(
                    "{} row {} is only in the base report",
                    a.id, ra.row
                ));
                continue;
            };
            rows.push(RowChange {
                row: ra.row,
                figures: vec![
                    FigureChange::new("l10_km", "km", ra.l10_km, rb.l10_km),
                    FigureChange::new(
                        "peak_outer_contact_load_n",
                        "N",
                        ra.peak_outer_contact_load_n,
                        rb.peak_outer_contact_load_n,
                    ),
                    FigureChange::new(
                        "peak_contact_stress_mpa",
                        "MPa",
                        ra.peak_contact_stress_mpa,
                        rb.peak_contact_stress_mpa,
                    ),
                ],
            });
        }
        let mut l10s: Vec<(String, &FigureChange)> = vec![(a.id.clone(), &figures[0])];
        for r in &rows {
            l10s.push((format!("{}.row{}", a.id, r.row), &r.figures[0]));
        }
        for (target, fc) in l10s {
            // 0 − x, not −x: no "-0" for an unchanged life.
            let drop = 0.0 - fc.change_pct.unwrap_or(0.0);
            if drop > largest.0 {
                largest = (drop, target.clone());
            }
            if let Some(p) = max_l10_drop_pct {
                if drop > p {
                    failures.push(ThresholdFailure {
                        target,
                        figure: "l10_km",
                        base: fc.base,
                        new: fc.new,
                        drop_pct: drop,
                        max_drop_pct: p,
                    });
                }
            }
        }
        bearings.push(BearingChange {
            id: a.id.clone(),
            figures,
            rows,
        });
    }
    check_finite_changes(&bearings, new_path)?;
    let exit_code = if failures.is_empty() {
        crate::error::EXIT_OK
    } else {
        crate::error::EXIT_RULE_FAILED
    };
    Ok(ReportDiff {
        kind: DIFF_KIND,
        schema_version: 1,
        base: reference(base, base_path),
        new: reference(new, new_path),
        comparable: true,
        notes,
        max_l10_drop_pct,
        largest_l10_drop_pct: if largest.0.is_finite() {
            largest.0
        } else {
            0.0
        },
        largest_l10_drop_target: largest.1,
        bearings,
        failures,
        exit_code,
    })
}

fn num(x: f64) -> String {
    crate::render::num(x)
}

/// Every change written must be a finite number: two finite values far apart (a life of
/// 1e-300 km against 1.7e308 km) have a change or relative change beyond the float range, which
/// would be written as ±inf (and `null` in JSON). Such a pair is refused, naming the figures.
fn check_finite_changes(bearings: &[BearingChange], new_path: &Path) -> Result<(), Error> {
    let mut errs = Vec::new();
    let mut check = |path: String, f: &FigureChange| {
        if !f.change.is_finite() || f.change_pct.is_some_and(|p| !p.is_finite()) {
            errs.push(
                InputError::new(format!(
                    "changes from {} to {} {}: the difference is beyond the float range \
                     (±1.8e308); the two reports cannot be compared on this figure",
                    crate::render::num_exact(f.base),
                    crate::render::num_exact(f.new),
                    f.unit
                ))
                .in_file(new_path)
                .field(path),
            );
        }
    };
    for (i, b) in bearings.iter().enumerate() {
        for f in &b.figures {
            check(format!("bearings[{i}].{}", f.figure), f);
        }
        for (k, r) in b.rows.iter().enumerate() {
            for f in &r.figures {
                check(format!("bearings[{i}].rows[{k}].{}", f.figure), f);
            }
        }
    }
    if errs.is_empty() {
        Ok(())
    } else {
        Err(Error::Input(errs))
    }
}

fn pct(x: Option<f64>) -> String {
    x.map_or("—".into(), |p| {
        format!("{} %", crate::render::number::signed(p, 2))
    })
}

fn verdict_line(d: &ReportDiff) -> String {
    match (d.max_l10_drop_pct, d.failures.is_empty()) {
        (None, _) => format!(
            "no threshold given; largest L10 drop {} % ({})",
            crate::render::number::signed(d.largest_l10_drop_pct, 2),
            d.largest_l10_drop_target
        ),
        (Some(p), true) => format!(
            "passed: no l10_km drops more than {p} % (largest {} %, {})",
            crate::render::number::signed(d.largest_l10_drop_pct, 2),
            d.largest_l10_drop_target
        ),
        (Some(p), false) => format!(
            "FAILED: {} l10_km figure(s) drop more than {p} %: {}",
            d.failures.len(),
            d.failures
                .iter()
                .map(|f| format!(
                    "{} {} %",
                    f.target,
                    crate::render::number::fixed(f.drop_pct, 2)
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Rows of the table: target, figure, base, new, change %.
fn table_rows(d: &ReportDiff) -> Vec<[String; 5]> {
    let mut rows = Vec::new();
    for b in &d.bearings {
        for f in &b.figures {
            rows.push([
                b.id.clone(),
                f.figure.to_string(),
                num(f.base),
                num(f.new),
                pct(f.change_pct),
            ]);
        }
        for r in &b.rows {
            for f in &r.figures {
                rows.push([
                    format!("{}.row{}", b.id, r.row),
                    f.figure.to_string(),
                    num(f.base),
                    num(f.new),
                    pct(f.change_pct),
                ]);
            }
        }
    }
    rows
}

pub fn text(d: &ReportDiff) -> String {
    let mut s = format!(
        "base {} ({}, model revision {})\nnew  {} ({}, model revision {})\n",
        d.base.file,
        d.base.route,
        d.base.model_revision,
        d.new.file,
        d.new.route,
        d.new.model_revision
    );
    for n in &d.notes {
        s.push_str(&format!("note: {n}\n"));
    }
    let header = ["target", "figure", "base", "new", "change"];
    let rows = table_rows(d);
    let w: Vec<usize> = (0..5)
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .chain([header[i].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |c: [&str; 5]| {
        let mut l = String::new();
        for (i, x) in c.iter().enumerate() {
            let pad = " ".repeat(w[i] - x.chars().count());
            if i >= 2 {
                l.push_str(&format!("  {pad}{x}"));
            } else {
                l.push_str(&format!("{}{x}{pad}", if i > 0 { "  " } else { "" }));
            }
        }
        l.trim_end().to_string() + "\n"
    };
    s.push_str(&line(header));
    let dashes: Vec<String> = w.iter().map(|n| "-".repeat(*n)).collect();
    s.push_str(&line([
        &dashes[0], &dashes[1], &dashes[2], &dashes[3], &dashes[4],
    ]));
    for r in &rows {
        s.push_str(&line([&r[0], &r[1], &r[2], &r[3], &r[4]]));
    }
    s.push_str(&verdict_line(d));
    s.push('\n');
    s
}

pub fn markdown(d: &ReportDiff) -> String {
    let mut s = format!(
        "## Report diff: `{}` → `{}`\n\nBase `{}` ({}), new `{}` ({}), model revision {}.\n\n",
        d.base.file,
        d.new.file,
        d.base.file,
        d.base.route,
        d.new.file,
        d.new.route,
        d.new.model_revision
    );
    for n in &d.notes {
        s.push_str(&format!("- {n}\n"));
    }
    s.push_str(&format!("\n**{}**\n\n", verdict_line(d)));
    s.push_str("| target | figure | base | new | change |\n|---|---|---:|---:|---:|\n");
    for r in table_rows(d) {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            r[0], r[1], r[2], r[3], r[4]
        ));
    }
    s
}

pub fn json(d: &ReportDiff) -> String {
    let mut s = serde_json::to_string_pretty(d).expect("a diff serialises");
    s.push('\n');
    s
}

/// JUnit XML: one test case per `l10_km` figure (bearing and row), a failure when its drop
/// exceeds `--max-l10-drop-pct`.
pub fn junit(d: &ReportDiff) -> String {
    let mut cases = Vec::new();
    for b in &d.bearings {
        let mut l10 = vec![(b.id.clone(), &b.figures[0])];
        for r in &b.rows {
            l10.push((format!("{}.row{}", b.id, r.row), &r.figures[0]));
        }
        for (target, f) in l10 {
            let fail = d.failures.iter().find(|x| x.target == target);
            cases.push((target, f, fail));
        }
    }
    let classname = format!("diff.{}", d.new.route);
    let cases = cases
        .into_iter()
        .map(|(target, f, fail)| {
            let msg = format!(
                "l10_km {} km → {} km ({})",
                num(f.base),
                num(f.new),
                pct(f.change_pct)
            );
            TestCase {
                classname: classname.clone(),
                name: format!("l10_km drop @ {target}"),
                result: match fail {
                    Some(fl) => CaseResult::Failure {
                        message: msg,
                        text: format!(
                            "drop {:.2} % exceeds --max-l10-drop-pct {}",
                            fl.drop_pct, fl.max_drop_pct
                        ),
                    },
                    None => CaseResult::PassWithOutput(msg),
                },
            }
        })
        .collect();
    TestSuites {
        name: "axlelife diff".into(),
        suites: vec![TestSuite {
            name: classname,
            properties: Vec::new(),
            cases,
        }],
    }
    .to_xml()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_change_beyond_the_float_range_is_refused_with_its_field() {
        let base = crate::report::fixture::sample_report();
        let mut new = base.clone();
        let mut tiny = base.clone();
        tiny.bearings[2].l10_km = 1e-300;
        new.bearings[2].l10_km = 1.7e308;
        let e = diff(&tiny, Path::new("a.json"), &new, Path::new("b.json"), None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bearings[2].l10_km") && e.contains("beyond the float range"),
            "{e}"
        );
        // Far apart but finite changes pass.
        new.bearings[2].l10_km = 1e12;
        assert!(diff(&base, Path::new("a.json"), &new, Path::new("b.json"), None).is_ok());
    }
}
