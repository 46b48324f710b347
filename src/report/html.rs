//! `report.html`: self-contained (no scripts, no external files), with inline SVG plots drawn by
//! hand: exceedance curves, the maximum load by outer-raceway position (paper Fig. 20), the
//! roller-load spectrum, L10 per axle box and the damage by segment.

use super::Report;
use std::fmt::Write as _;

const W: f64 = 640.0;
const H: f64 = 300.0;
const ML: f64 = 70.0;
const MR: f64 = 20.0;
const MT: f64 = 30.0;
const MB: f64 = 50.0;
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A data series of a line plot.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
}

fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if hi.is_nan() || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step {
        out.push(t);
        t += step;
    }
    out
}

fn fmt_tick(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-2 {
        format!("{x:.0e}")
    } else if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x}")
    }
}

/// Line plot; `log_x` plots log10 of x (positive x only).
pub fn line_plot(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    log_x: bool,
) -> String {
    let tx = |x: f64| if log_x { x.max(1e-300).log10() } else { x };
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite() && (!log_x || p.0 > 0.0))
        .collect();
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="11"><text x="{}" y="18" text-anchor="middle" font-size="13">{}</text>"#,
        W / 2.0,
        esc(title)
    );
    if pts.is_empty() {
        svg.push_str(r#"<text x="320" y="150" text-anchor="middle">no data</text></svg>"#);
        return svg;
    }
    let (mut x0, mut x1) = (f64::MAX, f64::MIN);
    let (mut y0, mut y1) = (0.0f64, f64::MIN);
    for &(x, y) in &pts {
        x0 = x0.min(tx(x));
        x1 = x1.max(tx(x));
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if log_x {
        x0 = x0.floor();
        x1 = x1.ceil().max(x0 + 1.0);
    } else if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    y1 *= 1.05;
    let px = |x: f64| ML + (tx(x) - x0) / (x1 - x0) * (W - ML - MR);
    let py = |y: f64| H - MB - (y - y0) / (y1 - y0) * (H - MT - MB);
    let _ = write!(
        svg,
        r##"<rect x="{ML}" y="{MT}" width="{}" height="{}" fill="none" stroke="#888"/>"##,
        W - ML - MR,
        H - MT - MB
    );
    let xt: Vec<f64> = if log_x {
        (x0 as i64..=x1 as i64)
            .map(|e| 10f64.powi(e as i32))
            .collect()
    } else {
        ticks(x0, x1, 8)
    };
    for t in xt {
        let x = px(t);
        let label = if log_x {
            format!("1e{}", t.log10().round())
        } else {
            fmt_tick(t)
        };
        let _ = write!(
            svg,
            r##"<line x1="{x:.1}" y1="{}" x2="{x:.1}" y2="{}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle">{label}</text>"##,
            MT,
            H - MB,
            H - MB + 14.0
        );
    }
    for t in ticks(y0, y1, 6) {
        let y = py(t);
        let _ = write!(
            svg,
            r##"<line x1="{ML}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            W - MR,
            ML - 4.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let _ = write!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text><text x="14" y="{}" text-anchor="middle" transform="rotate(-90 14 {})">{}</text>"#,
        (ML + W - MR) / 2.0,
        H - 12.0,
        esc(xlabel),
        (MT + H - MB) / 2.0,
        (MT + H - MB) / 2.0,
        esc(ylabel)
    );
    for (i, s) in series.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let path: Vec<String> = s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite() && (!log_x || p.0 > 0.0))
            .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect();
        if path.is_empty() {
            continue;
        }
        let dash = if s.dashed {
            r#" stroke-dasharray="5,3""#
        } else {
            ""
        };
        let _ = write!(
            svg,
            r#"<polyline fill="none" stroke="{c}" stroke-width="1.8"{dash} points="{}"/>"#,
            path.join(" ")
        );
        let _ = write!(
            svg,
            r#"<text x="{}" y="{}" fill="{c}">{}</text>"#,
            ML + 8.0,
            MT + 14.0 + 13.0 * i as f64,
            esc(&s.name)
        );
    }
    svg.push_str("</svg>");
    svg
}

/// Vertical bar chart of labelled values.
pub fn bar_plot(title: &str, ylabel: &str, bars: &[(String, f64)]) -> String {
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="11"><text x="{}" y="18" text-anchor="middle" font-size="13">{}</text>"#,
        W / 2.0,
        esc(title)
    );
    let vmax = bars
        .iter()
        .map(|b| b.1)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    if bars.is_empty() || vmax <= 0.0 {
        svg.push_str(r#"<text x="320" y="150" text-anchor="middle">no data</text></svg>"#);
        return svg;
    }
    let top = vmax * 1.1;
    let py = |y: f64| H - MB - y / top * (H - MT - MB);
    for t in ticks(0.0, top, 6) {
        let y = py(t);
        let _ = write!(
            svg,
            r##"<line x1="{ML}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            W - MR,
            ML - 4.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let slot = (W - ML - MR) / bars.len() as f64;
    for (i, (label, v)) in bars.iter().enumerate() {
        let x = ML + slot * i as f64 + 0.15 * slot;
        let v = if v.is_finite() { *v } else { 0.0 };
        let y = py(v);
        let _ = write!(
            svg,
            r##"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="#1f77b4"><title>{}: {v:.4e}</title></rect><text x="{:.1}" y="{}" text-anchor="end" transform="rotate(-35 {:.1} {})">{}</text>"##,
            0.7 * slot,
            (H - MB - y).max(0.0),
            esc(label),
            x + 0.35 * slot,
            H - MB + 12.0,
            x + 0.35 * slot,
            H - MB + 12.0,
            esc(label)
        );
    }
    let _ = write!(
        svg,
        r#"<text x="14" y="{}" text-anchor="middle" transform="rotate(-90 14 {})">{}</text></svg>"#,
        (MT + H - MB) / 2.0,
        (MT + H - MB) / 2.0,
        esc(ylabel)
    );
    svg
}

/// The whole HTML page.
pub fn render(r: &Report) -> String {
    let worst = r
        .bearings
        .iter()
        .find(|b| b.id == r.worst_bearing)
        .or(r.bearings.first());
    let mut body = String::new();
    let _ = write!(
        body,
        "<h1>Axle-box bearing life: {}</h1><p>{}</p>",
        esc(&r.route.name),
        esc(&r.route.description)
    );
    let _ = write!(
        body,
        "<p>Route {:.1} km, {:.0} km/year, design life {:.0} km ({:.1} years), reprofiling every {:.0} km; {} conditions. Worst bearing: <b>{}</b>.</p>",
        r.route.length_km,
        r.route.annual_km,
        r.route.design_life_km,
        r.route.design_life_years,
        r.route.reprofiling_interval_km,
        r.conditions.len(),
        esc(&r.worst_bearing)
    );
    if let Some(text) = r.wheel_rail_summary() {
        let _ = write!(body, "<h2>Wheel–rail contact</h2><p>{}</p>", esc(&text));
    }
    if let Some(text) = r.numerical_health_summary() {
        let _ = write!(body, "<h2>Numerical health</h2><p>{}</p>", esc(&text));
    }
    // Plots.
    let l10: Vec<(String, f64)> = r
        .bearings
        .iter()
        .map(|b| (b.id.clone(), b.l10_km))
        .collect();
    let _ = write!(
        body,
        "<h2>L10 per axle box</h2><figure id=\"plot-l10\">{}</figure>",
        bar_plot("L10 (raceway method) per axle-box bearing", "L10, km", &l10)
    );
    if let Some(w) = worst {
        let mut ex = Vec::new();
        for row in &w.rows {
            let counted: Vec<(f64, f64)> = row
                .exceedance
                .iter()
                .filter(|p| p.basis == "counted")
                .map(|p| (p.cycles_design_life, p.level_n / 1e3))
                .collect();
            let tail: Vec<(f64, f64)> = row
                .exceedance
                .iter()
                .filter(|p| p.basis == "tail_fit")
                .map(|p| (p.cycles_design_life, p.level_n / 1e3))
                .collect();
            ex.push(Series {
                name: format!("row {} counted", row.row),
                points: counted,
                dashed: false,
            });
            ex.push(Series {
                name: format!("row {} GPD tail", row.row),
                points: tail,
                dashed: true,
            });
        }
        let _ = write!(
            body,
            "<h2>Exceedance of the roller–outer-raceway load ({})</h2><figure id=\"plot-exceedance\">{}</figure>",
            esc(&w.id),
            line_plot(
                "Cycles over the design life with peak ≥ level",
                "cycles in the design life",
                "roller load, kN",
                &ex,
                true
            )
        );
        let pos: Vec<Series> = w
            .rows
            .iter()
            .map(|row| Series {
                name: format!("row {}", row.row),
                points: row
                    .max_outer_contact_load_by_position
                    .iter()
                    .map(|p| (p.position as f64, p.value_n / 1e3))
                    .collect(),
                dashed: false,
            })
            .collect();
        let _ = write!(
            body,
            "<h2>Maximum load by outer-raceway position ({})</h2><figure id=\"plot-positions\">{}</figure>",
            esc(&w.id),
            line_plot(
                "Maximum roller load at each outer-raceway position (cf. paper Fig. 20)",
                "outer-raceway position (0 = top)",
                "maximum load, kN",
                &pos,
                false
            )
        );
        // Spectrum: cycles per 1000 km in each level band (differences of the counted curve).
        let spec: Vec<Series> = w
            .rows
            .iter()
            .map(|row| {
                let c: Vec<_> = row
                    .exceedance
                    .iter()
                    .filter(|p| p.basis == "counted")
                    .collect();
                let pts = c
                    .windows(2)
                    .map(|p| {
                        (
                            0.5 * (p[0].level_n + p[1].level_n) / 1e3,
                            p[0].cycles_per_1000_km - p[1].cycles_per_1000_km,
                        )
                    })
                    .collect();
                Series {
                    name: format!("row {}", row.row),
                    points: pts,
                    dashed: false,
                }
            })
            .collect();
        let _ = write!(
            body,
            "<h2>Roller-load spectrum ({})</h2><figure id=\"plot-spectrum\">{}</figure>",
            esc(&w.id),
            line_plot(
                "Rainflow cycle peaks of the roller–outer-raceway load per 1000 km",
                "peak load band centre, kN",
                "cycles per 1000 km",
                &spec,
                false
            )
        );
        // Damage shares of the worst bearing as bar plots: (heading, figure id, title, shares).
        for (heading, id, title, shares) in [
            (
                "Damage by segment",
                "plot-segments",
                "Share of the route damage by segment",
                &w.damage_by_segment,
            ),
            (
                "Damage by polygon state",
                "plot-polygon",
                "Share of the route damage by polygon state (km since reprofiling)",
                &w.damage_by_polygon_state,
            ),
        ] {
            let bars: Vec<(String, f64)> = shares
                .iter()
                .map(|d| (d.name.clone(), 100.0 * d.share))
                .collect();
            let _ = write!(
                body,
                "<h2>{heading} ({})</h2><figure id=\"{id}\">{}</figure>",
                esc(&w.id),
                bar_plot(title, "share, %", &bars)
            );
        }
    }
    // Table.
    body.push_str("<h2>Life per bearing</h2><table><tr><th>bearing</th><th>L10 km</th><th>L10 years</th><th>L_nm km</th><th>rainflow L10 km</th><th>ISO 281 L10 km</th><th>P_eq kN</th><th>peak outer load kN</th><th>peak stress MPa</th><th>S0</th></tr>");
    for b in &r.bearings {
        let _ = write!(
            body,
            "<tr><td>{}</td><td>{:.4e}</td><td>{:.2}</td><td>{:.4e}</td><td>{:.4e}</td><td>{:.4e}</td><td>{:.2}</td><td>{:.2}</td><td>{:.0}</td><td>{:.2}</td></tr>",
            esc(&b.id),
            b.l10_km,
            b.l10_years,
            b.lnm_km,
            b.l10_rainflow_km,
            b.l10_iso281_km,
            b.p_eq_n / 1e3,
            b.peak_outer_contact_load_n / 1e3,
            b.peak_contact_stress_mpa,
            b.static_safety_s0
        );
    }
    body.push_str("</table>");
    let _ = write!(
        body,
        "<p><small>{}</small></p><p><small>Input digest {}, axlelife {}. Timing (varies between runs): {:.1} s wall, {} conditions simulated, {} from the cache.</small></p>",
        esc(&r.method),
        esc(&r.input_digest),
        esc(&r.tool.version),
        r.timing.wall_time_s,
        r.timing.conditions_simulated,
        r.timing.conditions_from_cache
    );
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axlelife: {}</title><style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;}}table{{border-collapse:collapse;font-size:12px}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}figure{{margin:0}}</style></head><body>{}</body></html>\n",
        esc(&r.route.name),
        body
    )
}
