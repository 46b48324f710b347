//! Readable forms of an uncertainty study: `uncertainty.md` and `uncertainty.html` (inline SVG
//! by `plotters`: the distribution of every bearing's L10 with the design life, a tornado chart
//! of the rank correlations, the 5th percentile's convergence with the number of samples), and
//! `uncertainty.json`.

use super::{stats, Study};
use crate::render::{num, Align, Span, Table};
use crate::report::html::esc;
use crate::report::plot::{self, Axis, Line, Mark, Ref, Stroke};
use std::fmt::Write as _;
use std::path::Path;

fn cell(s: impl Into<String>) -> Vec<Span> {
    vec![Span::plain(s)]
}

fn headline(s: &Study, design_km: f64) -> String {
    let worst = s
        .bearings
        .iter()
        .min_by(|a, b| a.l10_km.p5.total_cmp(&b.l10_km.p5));
    match worst {
        Some(b) => format!(
            "{} samples ({} design over {} inputs, seed {}{}): the lowest 5th-percentile L10 \
             is {} km ({}; 95 % bootstrap interval {}–{} km), median {} km; design life {} km.{}",
            s.samples,
            s.method,
            s.inputs.len(),
            s.seed,
            match s.seeds_per_condition {
                Some(1) => ", 1 irregularity seed per condition".to_string(),
                Some(k) => format!(", {k} irregularity seeds per condition"),
                None => String::new(),
            },
            num(b.l10_km.p5),
            b.id,
            num(b.l10_p5_ci95_km[0]),
            num(b.l10_p5_ci95_km[1]),
            num(b.l10_km.p50),
            num(design_km),
            seed_share(s, b)
        ),
        None => "no samples".into(),
    }
}

/// The irregularity sampling's share of the worst bearing's spread, where the samples have
/// seed intervals.
fn seed_share(s: &Study, b: &super::BearingSpread) -> String {
    match b.max_seed_half_width_pct {
        None if s.seeds_per_condition != Some(1) => String::new(),
        Some(w) => format!(
            " Its widest seed-to-seed interval over the samples is ±{w:.2} % of L10, against \
             a p5–p95 spread of {}–{} km.",
            num(b.l10_km.p5),
            num(b.l10_km.p95)
        ),
        None => " One seed per condition: the samples show no seed-to-seed interval (compare \
                  the route's own, from `axlelife run`, with the spread)."
            .into(),
    }
}

fn bearing_table(s: &Study) -> Table {
    let r = Align::Right;
    let mut t = Table::new(&[
        ("bearing", Align::Left),
        ("L10 p5 km", r),
        ("p5 95 % interval", r),
        ("L10 p50 km", r),
        ("L10 p95 km", r),
        ("ISO 281 p5", r),
        ("ISO 281 p50", r),
        ("rainflow p5", r),
        ("rainflow p50", r),
        ("L_nm p5", r),
    ]);
    for b in &s.bearings {
        t.row(vec![
            cell(b.id.as_str()),
            cell(num(b.l10_km.p5)),
            cell(format!(
                "{}–{}",
                num(b.l10_p5_ci95_km[0]),
                num(b.l10_p5_ci95_km[1])
            )),
            cell(num(b.l10_km.p50)),
            cell(num(b.l10_km.p95)),
            cell(num(b.l10_iso281_km.p5)),
            cell(num(b.l10_iso281_km.p50)),
            cell(num(b.l10_rainflow_km.p5)),
            cell(num(b.l10_rainflow_km.p50)),
            cell(num(b.lnm_km.p5)),
        ]);
    }
    t
}

fn sensitivity_table(s: &Study) -> Table {
    let r = Align::Right;
    let sobol = s.sensitivity.iter().any(|x| x.sobol.is_some());
    let mut columns = vec![
        ("input", Align::Left),
        ("distribution", Align::Left),
        ("ρ with worst L10", r),
        ("ρ with worst ISO 281", r),
        ("ρ with worst rainflow", r),
        ("ρ with worst L_nm", r),
    ];
    if sobol {
        columns.extend([
            ("S / S_T of ln L10", r),
            ("S / S_T of ln ISO 281", r),
            ("S / S_T of ln rainflow", r),
            ("S / S_T of ln L_nm", r),
        ]);
    }
    let mut t = Table::new(&columns);
    let pair = |p: Option<super::IndexPair>| {
        p.map_or_else(
            || "–".to_string(),
            |p| format!("{:.2} / {:.2}", p.first_order, p.total),
        )
    };
    for (x, u) in s.sensitivity.iter().zip(&s.inputs) {
        let mut row = vec![
            cell(x.input.as_str()),
            cell(u.distribution.name()),
            cell(format!("{:+.2}", x.rank_correlation_l10)),
            cell(format!("{:+.2}", x.rank_correlation_l10_iso281)),
            cell(format!("{:+.2}", x.rank_correlation_l10_rainflow)),
            cell(format!("{:+.2}", x.rank_correlation_lnm)),
        ];
        if let Some(i) = x.sobol {
            row.extend([i.l10, i.l10_iso281, i.l10_rainflow, i.lnm].map(|p| cell(pair(p))));
        }
        t.row(row);
    }
    t
}

/// The rules judged over the samples (one row per check), with each rule's share of samples
/// in which all its targets pass.
fn rules_table(s: &Study) -> Table {
    let r = Align::Right;
    let mut t = Table::new(&[
        ("rule", Align::Left),
        ("target", Align::Left),
        ("judged", Align::Left),
        ("value", r),
        ("limit", r),
        ("verdict", Align::Left),
        ("pass probability", r),
    ]);
    let Some(v) = &s.verdicts else {
        return t;
    };
    for c in &v.checks {
        let share = s
            .rules
            .iter()
            .find(|p| p.rule_id == c.rule_id)
            .map_or_else(String::new, |p| {
                format!("{:.1} %", 100.0 * p.pass_probability)
            });
        let symbol = if c.comparator == "min" { "≥" } else { "≤" };
        t.row(vec![
            cell(c.rule_id.as_str()),
            cell(c.target.as_str()),
            cell(c.metric.as_str()),
            cell(
                format!("{} {}", num(c.value), c.unit)
                    .trim_end()
                    .to_string(),
            ),
            cell(format!("{symbol} {}", num(c.limit))),
            cell(c.verdict.as_str()),
            cell(share),
        ]);
    }
    t
}

pub fn markdown(s: &Study, design_km: f64) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# Uncertainty study: {}\n\n{}\n",
        s.route,
        headline(s, design_km)
    );
    let _ = writeln!(m, "## Lives over the samples\n");
    m.push_str(&bearing_table(s).markdown());
    let _ = writeln!(
        m,
        "\n## Sensitivity (worst bearing)\n\nρ: Spearman's rank correlation of the input with the \
         life over the samples.{}\n",
        if s.method == "sobol" {
            " S / S_T: the first-order and total-effect Sobol' indices, the share of the \
             variance of ln(life) the input explains alone and with its interactions (Saltelli \
             2010 and Jansen estimators; docs/references.md §30)."
        } else {
            ""
        }
    );
    m.push_str(&sensitivity_table(s).markdown());
    if let Some(v) = &s.verdicts {
        let _ = writeln!(
            m,
            "\n## Rules over the samples\n\n{} checks: {} passed, {} failed, {} warnings. A \
             plain rule is judged at its worst sample, a `quantile` rule at that percentile, a \
             `min_pass_probability` rule by the share of samples that pass.\n",
            v.summary.checks, v.summary.passed, v.summary.failed, v.summary.warnings
        );
        m.push_str(&rules_table(s).markdown());
    }
    let _ = writeln!(
        m,
        "\n{} distinct conditions. _Timing (not part of the byte-identity guarantee): {:.1} s \
         wall, {} conditions simulated, {} from the cache._",
        s.conditions,
        s.timing.wall_time_s,
        s.timing.conditions_simulated,
        s.timing.conditions_from_cache
    );
    m
}

/// Empirical distribution of every bearing's L10 (log axis), the design life marked.
fn distribution_plot(s: &Study, design_km: f64) -> String {
    let n = s.sample_table.len();
    let ecdf = |v: Vec<f64>| -> Vec<(f64, f64)> {
        stats::sorted(&v)
            .into_iter()
            .enumerate()
            .map(|(i, x)| (x, (i as f64 + 0.5) / n as f64))
            .collect()
    };
    let lines: Vec<Line> = s
        .bearings
        .iter()
        .enumerate()
        .map(|(b, br)| {
            let v = s.sample_table.iter().map(|x| x.bearing_l10_km[b]).collect();
            let line = Line::new(br.id.clone(), ecdf(v), b);
            if b % 2 == 1 {
                line.stroke(Stroke::Dashed)
            } else {
                line
            }
        })
        .collect();
    plot::line_plot(
        "Distribution of L10 over the samples",
        &Axis::log("L10, km"),
        &Axis::linear("cumulative share of the samples"),
        &lines,
        &[Ref::X(
            design_km,
            format!("design life {} km", num(design_km)),
        )],
    )
    .html("plot-l10-distribution")
}

fn tornado_plot(s: &Study) -> String {
    let cats: Vec<String> = s.sensitivity.iter().map(|x| x.input.clone()).collect();
    type Rho = fn(&super::Sensitivity) -> f64;
    let series: [(&str, Rho); 4] = [
        ("raceway L10", |x| x.rank_correlation_l10),
        ("ISO 281", |x| x.rank_correlation_l10_iso281),
        ("rainflow", |x| x.rank_correlation_l10_rainflow),
        ("L_nm", |x| x.rank_correlation_lnm),
    ];
    let groups: Vec<(String, Vec<f64>)> = series
        .iter()
        .map(|(name, f)| (name.to_string(), s.sensitivity.iter().map(f).collect()))
        .collect();
    plot::bar_plot(
        "Rank correlation of each input with the worst bearing's life",
        &cats,
        &groups,
        &Axis::linear("Spearman ρ"),
        &[],
    )
    .html("plot-tornado")
}

/// The worst bearing's 5th percentile over the first k samples, k = 4 … N.
fn convergence_plot(s: &Study) -> String {
    let w: Vec<f64> = s.sample_table.iter().map(|x| x.worst_l10_km).collect();
    let pts: Vec<(f64, f64)> = (4.min(w.len())..=w.len())
        .map(|k| (k as f64, stats::quantile(&stats::sorted(&w[..k]), 0.05)))
        .collect();
    plot::line_plot(
        "5th percentile of the worst L10 against the number of samples",
        &Axis::linear("samples"),
        &Axis::linear("worst-bearing L10 p5, km"),
        &[Line::new("p5 over the first samples", pts, 0).mark(Mark::Circle)],
        &[],
    )
    .html("plot-p5-convergence")
}

pub fn html(s: &Study, design_km: f64) -> String {
    let mut b = String::new();
    let _ = write!(
        b,
        "<h1>Uncertainty study: {}</h1><p><b>{}</b></p>",
        esc(&s.route),
        esc(&headline(s, design_km))
    );
    let _ = write!(
        b,
        "<h2>Lives over the samples</h2>{}{}",
        distribution_plot(s, design_km),
        bearing_table(s).html()
    );
    let _ = write!(
        b,
        "<h2>Sensitivity</h2>{}{}",
        tornado_plot(s),
        sensitivity_table(s).html()
    );
    if s.verdicts.is_some() {
        let _ = write!(
            b,
            "<h2>Rules over the samples</h2>{}",
            rules_table(s).html()
        );
    }
    let _ = write!(b, "<h2>Convergence</h2>{}", convergence_plot(s));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axlelife \
         uncertainty: {}</title><style>{}</style></head><body>{}</body></html>\n",
        esc(&s.route),
        crate::report::html::STYLE,
        b
    )
}

/// Pretty JSON with a final newline, as every report file.
fn pretty_json<T: serde::Serialize>(v: &T) -> crate::Result<String> {
    serde_json::to_string_pretty(v)
        .map(|j| format!("{j}\n"))
        .map_err(|e| crate::Error::Other(e.to_string()))
}

/// Write uncertainty.json, .md and .html and every sample's report (`samples/NNNN.json`) into
/// `dir` as a unit ([`crate::report_io::write_folder`]).
pub fn write_all(
    s: &Study,
    reports: &[crate::report::Report],
    design_km: f64,
    dir: &Path,
) -> crate::Result<()> {
    use crate::report_io::write_atomic;
    let json = pretty_json(s)?;
    crate::report_io::write_folder(dir, |dir| {
        std::fs::create_dir_all(dir.join("samples")).map_err(|e| crate::Error::io(dir, e))?;
        for (r, f) in reports.iter().zip(&s.sample_reports) {
            write_atomic(&dir.join(&f.file), pretty_json(r)?.as_bytes())?;
        }
        write_atomic(&dir.join("uncertainty.json"), json.as_bytes())?;
        write_atomic(
            &dir.join("uncertainty.md"),
            markdown(s, design_km).as_bytes(),
        )?;
        write_atomic(&dir.join("uncertainty.html"), html(s, design_km).as_bytes())
    })
}
