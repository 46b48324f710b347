//! Readable forms of a maintenance plan: `plan.md`, `plan.html` (inline SVG drawn by `plotters`:
//! lives and rule margins against the interval, the recommended interval marked) and the
//! `plan.csv` / `plan.parquet` table. All deterministic apart from the timing line.

use super::Plan;
use crate::render::{Align, Span, Table as RenderTable};
use crate::report::html::esc;
use crate::report::plot::{self, Axis, Line, Mark, Ref, Scale, Stroke};
use crate::report::tables::Table;
use crate::report_io::write_atomic;
use std::fmt::Write as _;
use std::path::Path;

fn e3(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "∞".into()
    }
}

fn margin(m: Option<f64>) -> String {
    m.map_or("–".into(), |m| format!("{m:+.1} %"))
}

/// The headline sentence.
fn headline(p: &Plan) -> String {
    let h = match p.recommended_interval_km {
        Some(_) => format!("Recommended reprofiling interval: **{}**", p.recommendation),
        None => format!("**No interval passes.** {}", p.recommendation),
    };
    match &p.from_measured {
        None => h,
        Some(m) => format!(
            "{h}\n\nFrom the measured wheels `{}` ({} km after their last reprofiling): {} {}",
            m.file,
            m.km_since_reprofiling,
            m.meaning,
            match p.recommended_interval_km {
                Some(km) => format!(
                    "Reprofiling is due in **{} km**.",
                    crate::render::number::fixed(km, 0)
                ),
                None => "Even the shortest interval of the sweep fails: reprofile now.".into(),
            }
        ),
    }
}

pub fn markdown(p: &Plan) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Maintenance plan: {}\n", p.route);
    let _ = writeln!(s, "{}\n", headline(p));
    let _ = writeln!(
        s,
        "Rules `{}` ({}). Replacement / inspection point = smallest L_nm of the eight bearings at \
         {} % reliability ({}). {} distinct conditions for {} intervals; polygon grid {} km.\n",
        p.rules_name,
        p.rules_file,
        p.replacement_reliability_pct,
        p.replacement_reliability_source,
        p.conditions,
        p.intervals.len(),
        p.polygon_grid_km
    );
    s.push_str(&interval_table(p).markdown());
    if let Some(c) = &p.costs {
        let _ = writeln!(
            s,
            "\n## Life-cycle cost per car-km ({})\n\nCosts from {}; the cheapest interval of the \
             sweep, rules aside: {:.0} km. Model: {}.\n",
            c.currency, c.source, c.cheapest_interval_km, c.model
        );
        s.push_str(&cost_table(p).markdown());
    }
    if let Some(u) = &p.uncertainty {
        let _ = writeln!(
            s,
            "\n## Over the uncertainty design\n\n{}\n",
            study_summary(u)
        );
        s.push_str(&study_table(u).markdown());
    }
    let _ = writeln!(s, "\n## Rule margins (smallest over each rule's scopes)\n");
    s.push_str(&margin_table(p).markdown());
    let _ = writeln!(s, "\n## Polygon states over the cycle\n");
    for r in &p.intervals {
        let states: Vec<String> = r
            .polygon_states
            .iter()
            .map(|st| {
                let a = st.amplitudes_mm.iter().cloned().fold(0.0, f64::max);
                format!(
                    "{} km ({} µm, w {:.4})",
                    crate::render::number::fixed(st.mileage_km, 0),
                    crate::render::number::fixed(a * 1e3, 0),
                    st.weight
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "- {} km: {}",
            crate::render::number::fixed(r.interval_km, 0),
            states.join("; ")
        );
    }
    let _ = writeln!(s, "\nQuadrature: {}\n", p.quadrature);
    let _ = writeln!(
        s,
        "_Timing (not part of the byte-identity guarantee): {:.1} s wall, {} conditions simulated, {} from the cache._",
        p.timing.wall_time_s, p.timing.conditions_simulated, p.timing.conditions_from_cache
    );
    s
}

pub fn html(p: &Plan) -> String {
    let mut body = String::new();
    let _ = write!(body, "<h1>Maintenance plan: {}</h1>", esc(&p.route));
    let head = headline(p).replace("**", "");
    let _ = write!(body, "<p><b>{}</b></p>", esc(&head));
    let _ = write!(
        body,
        "<p>Rules <code>{}</code>; replacement point at {} % reliability ({}).</p>",
        esc(&p.rules_name),
        p.replacement_reliability_pct,
        esc(&p.replacement_reliability_source)
    );
    let pts = |f: &dyn Fn(&super::IntervalResult) -> f64| -> Vec<(f64, f64)> {
        p.intervals
            .iter()
            .map(|r| (r.interval_km / 1e3, f(r)))
            .collect()
    };
    let marker = || -> Vec<Ref> {
        p.recommended_interval_km
            .map(|km| Ref::X(km / 1e3, format!("recommended interval {km:.0} km")))
            .into_iter()
            .collect()
    };
    let lives = vec![
        Line::new(
            "worst L10 (raceway method)",
            pts(&|r| r.worst_l10_km / 1e6),
            0,
        )
        .mark(Mark::Circle),
        Line::new(
            format!(
                "replacement point L_nm ({} %)",
                p.replacement_reliability_pct
            ),
            pts(&|r| r.replacement_km / 1e6),
            1,
        )
        .mark(Mark::Cross),
        Line::new(
            "worst ISO 281 L10 (P_eq)",
            pts(&|r| r.worst_l10_iso281_km / 1e6),
            2,
        )
        .stroke(Stroke::Dashed)
        .mark(Mark::Circle),
    ];
    let scale = Scale::auto(lives.iter().flat_map(|l| l.points.iter().map(|q| q.1)), 1.0);
    let _ = write!(
        body,
        "<h2>Bearing life against the reprofiling interval</h2>{}",
        plot::line_plot(
            "Worst-bearing life against the reprofiling interval",
            &Axis::linear("reprofiling interval, 1000 km"),
            &Axis::linear("life, million km").with_scale(scale),
            &lives,
            &marker(),
        )
        .html("plot-life")
    );
    if p.costs.is_some() {
        body.push_str(&cost_plot(p, &marker()));
        body.push_str(&diameter_plot(p));
    }
    body.push_str(&utilisation_plot(p, &marker()));
    if let Some(u) = &p.uncertainty {
        let _ = write!(
            body,
            "<h2>Over the uncertainty design</h2><p>{}</p>{}{}",
            esc(&study_summary(u)),
            study_plot(u, &marker()),
            study_table(u).html()
        );
    }
    let _ = write!(body, "<h2>Intervals</h2>{}", interval_table(p).html());
    if p.costs.is_some() {
        let _ = write!(body, "<h2>Cost per car-km</h2>{}", cost_table(p).html());
    }
    let _ = write!(body, "<p>Quadrature: {}</p>", esc(&p.quadrature));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>axlelife plan: {}</title><style>{}</style></head><body>{}</body></html>\n",
        esc(&p.route),
        crate::report::html::STYLE,
        body
    )
}

/// The uncertainty design in words: samples, inputs, and where the samples' own
/// recommendations fall.
fn study_summary(u: &super::uncertain::PlanUncertainty) -> String {
    let inputs: Vec<&str> = u.inputs.iter().map(|i| i.path.as_str()).collect();
    let nominal = u.nominal_recommended_interval_km.map_or_else(
        || "no interval passes".to_string(),
        |km| format!("{} km", crate::render::number::fixed(km, 0)),
    );
    format!(
        "{} samples ({} design, seed {}) over {}. The rules are judged over the samples at every \
         interval (a plain rule at its worst sample, `quantile` at its percentile, \
         `min_pass_probability` by the share of passing samples); the rows above are the \
         route's own values, whose recommendation would be {nominal}. Each sample's own \
         recommendation (its rules read as plain rules): {} of {} samples have none feasible.",
        u.samples,
        u.method,
        u.seed,
        inputs.join(", "),
        u.samples_with_none_feasible,
        u.samples
    )
}

fn study_table(u: &super::uncertain::PlanUncertainty) -> RenderTable {
    let r = Align::Right;
    let mut t = RenderTable::new(&[
        ("interval km", r),
        ("passes over the samples", Align::Left),
        ("failed error rules", Align::Left),
        ("least likely rule (pass probability)", Align::Left),
        ("samples recommending it", r),
    ]);
    for (s, n) in u.intervals.iter().zip(&u.sample_recommendation_counts) {
        let least = s
            .rules
            .iter()
            .min_by(|a, b| a.pass_probability.total_cmp(&b.pass_probability))
            .map_or_else(String::new, |x| {
                format!("{} ({:.1} %)", x.rule_id, 100.0 * x.pass_probability)
            });
        t.row(vec![
            cell(crate::render::number::fixed(s.interval_km, 0)),
            cell(if s.passes { "yes" } else { "NO" }),
            cell(s.failed_rules.join(", ")),
            cell(least),
            cell(format!(
                "{n} ({:.1} %)",
                100.0 * *n as f64 / u.samples.max(1) as f64
            )),
        ]);
    }
    t
}

/// Share of the samples whose own recommendation is each interval, the study's recommendation
/// marked.
fn study_plot(u: &super::uncertain::PlanUncertainty, marker: &[Ref]) -> String {
    let pts: Vec<(f64, f64)> = u
        .intervals
        .iter()
        .zip(&u.sample_recommendation_counts)
        .map(|(s, n)| {
            (
                s.interval_km / 1e3,
                100.0 * *n as f64 / u.samples.max(1) as f64,
            )
        })
        .collect();
    plot::line_plot(
        "Where the samples' own recommendations fall",
        &Axis::linear("reprofiling interval, 1000 km"),
        &Axis::linear("samples recommending the interval, %"),
        &[Line::new("share of samples", pts, 0).mark(Mark::Circle)],
        marker,
    )
    .html("plot-study")
}

/// Cost per car-km against the interval, stacked by component (each line the sum of the
/// components up to it), the recommended interval and the rule-feasible range marked.
fn cost_plot(p: &Plan, marker: &[Ref]) -> String {
    let Some(costs) = &p.costs else {
        return String::new();
    };
    type Part = fn(&super::cost::CostPerKm) -> f64;
    let parts: [(&str, Part); 4] = [
        ("reprofiling", |c| c.reprofiling),
        ("+ wheel renewal", |c| c.wheel),
        ("+ bearing renewal", |c| c.bearing),
        ("+ contact-loss risk = total", |c| c.risk),
    ];
    let mut sums = vec![0.0; p.intervals.len()];
    let lines: Vec<Line> = parts
        .iter()
        .enumerate()
        .map(|(k, (name, part))| {
            for (s, r) in sums.iter_mut().zip(&p.intervals) {
                *s += r.cost_per_km.as_ref().map_or(0.0, part);
            }
            let pts = p
                .intervals
                .iter()
                .zip(&sums)
                .map(|(r, &s)| (r.interval_km / 1e3, s))
                .collect();
            let line = Line::new(*name, pts, k);
            if k == parts.len() - 1 {
                line.mark(Mark::Circle)
            } else {
                line.stroke(Stroke::Dashed)
            }
        })
        .collect();
    let mut refs = marker.to_vec();
    let feasible: Vec<f64> = p
        .intervals
        .iter()
        .filter(|r| r.passes)
        .map(|r| r.interval_km)
        .collect();
    if let (Some(lo), Some(hi)) = (feasible.first(), feasible.last()) {
        let label = |end: &str, km: f64| format!("rule-feasible {end} {km:.0} km");
        for (km, end) in [(*lo, "from"), (*hi, "to")] {
            if Some(km) != p.recommended_interval_km {
                refs.push(Ref::X(km / 1e3, label(end, km)));
            }
        }
    }
    format!(
        "<h2>Life-cycle cost against the interval</h2><p>Cost per car-km in {}, stacked: each \
         line adds one component to the ones below it; the top line is the total. Costs from \
         {}.</p>{}",
        esc(&costs.currency),
        esc(&costs.source),
        plot::line_plot(
            "Cost per car-km against the reprofiling interval",
            &Axis::linear("reprofiling interval, 1000 km"),
            &Axis::linear(&format!("cost per car-km, {}", costs.currency)).from_zero(),
            &lines,
            &refs,
        )
        .html("plot-cost")
    )
}

/// Wheel diameter over one wheelset's life at the recommended interval and its neighbours in
/// the sweep, the scrapping limit marked.
fn diameter_plot(p: &Plan) -> String {
    let (Some(costs), Some(rec)) = (&p.costs, p.recommended_interval_km) else {
        return String::new();
    };
    let Some(i) = p.intervals.iter().position(|r| r.interval_km == rec) else {
        return String::new();
    };
    let lo = i.saturating_sub(1);
    let lines: Vec<Line> = (lo..(i + 2).min(p.intervals.len()))
        .filter_map(|k| {
            let r = &p.intervals[k];
            let cut = r.maintenance.as_ref()?.cut_mm;
            let pts = super::cost::diameter_history(&costs.inputs, r.interval_km, cut)?;
            let pts = pts.into_iter().map(|(km, d)| (km / 1e3, d)).collect();
            let tag = if k == i { " (recommended)" } else { "" };
            let name = format!("{:.0} km{tag}", r.interval_km);
            let line = Line::new(name, pts, k - lo);
            Some(if k == i {
                line
            } else {
                line.stroke(Stroke::Dashed)
            })
        })
        .collect();
    if lines.is_empty() {
        return String::new();
    }
    let limit = costs.inputs.wheel.limit_diameter_mm;
    format!(
        "<h2>Wheel diameter over the wheelset's life</h2><p>Wear between reprofilings, a cut at \
         each; the wheelset is renewed at the end of the line.</p>{}",
        plot::line_plot(
            "Wheel diameter over the wheelset's life",
            &Axis::linear("km since new, 1000 km"),
            &Axis::linear("diameter, mm"),
            &lines,
            &[Ref::Y(limit, format!("limit {} mm", plot::fmt_tick(limit)))],
        )
        .html("plot-diameter")
    )
}

/// The error rule with the smallest margin at the recommended interval (the binding one).
fn binding_rule(p: &Plan) -> Option<String> {
    let rec = p.recommended_interval_km?;
    let r = p.intervals.iter().find(|r| r.interval_km == rec)?;
    r.rules
        .iter()
        .filter(|x| x.severity == crate::rules::Severity::Error)
        .filter_map(|x| x.margin_pct.map(|m| (m, x.rule_id.clone())))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// Each rule's utilisation (value/limit, limit/value for a minimum) against the interval on a
/// logarithmic axis with the limit at 1; the binding rule solid with marks.
fn utilisation_plot(p: &Plan, marker: &[Ref]) -> String {
    let binding = binding_rule(p);
    let Some(first) = p.intervals.first() else {
        return String::new();
    };
    let lines: Vec<Line> = first
        .rules
        .iter()
        .enumerate()
        .filter_map(|(k, rule)| {
            let pts: Vec<(f64, f64)> = p
                .intervals
                .iter()
                .filter_map(|r| {
                    r.rules
                        .get(k)
                        .and_then(|x| x.utilisation)
                        .map(|u| (r.interval_km / 1e3, u))
                })
                .collect();
            if pts.is_empty() {
                return None;
            }
            let is_binding = binding.as_deref() == Some(rule.rule_id.as_str());
            let name = if is_binding {
                format!("{} (binding)", rule.rule_id)
            } else {
                rule.rule_id.clone()
            };
            let line = Line::new(name, pts, k);
            Some(if is_binding {
                line.mark(Mark::Circle)
            } else if rule.severity != crate::rules::Severity::Error {
                line.stroke(Stroke::Dashed)
            } else {
                line.stroke(Stroke::Dotted)
            })
        })
        .collect();
    let mut refs = marker.to_vec();
    refs.push(Ref::Y(1.0, "limit".into()));
    format!(
        "<h2>Rule utilisation against the interval</h2><p>Each rule's value over its limit \
         (limit over value for a minimum) at its smallest margin: below 1 passes. Logarithmic, \
         so that rules far from their limits and those close to them share the plot; the \
         binding rule{} is drawn solid, warning-severity rules dashed.</p>{}",
        binding.map_or(String::new(), |b| format!(" ({})", esc(&b))),
        plot::line_plot(
            "Rule utilisation against the reprofiling interval",
            &Axis::linear("reprofiling interval, 1000 km"),
            &Axis::log("value / limit"),
            &lines,
            &refs,
        )
        .html("plot-margins")
    )
}

/// Per interval: the cost per car-km by component and what the interval consumes.
fn cost_table(p: &Plan) -> RenderTable {
    let right = Align::Right;
    let mut t = RenderTable::new(&[
        ("interval km", right),
        ("passes", Align::Left),
        ("total / car-km", right),
        ("reprofiling", right),
        ("wheel", right),
        ("bearing", right),
        ("risk", right),
        ("polygon depth mm", right),
        ("cut mm", right),
        ("reprofilings per wheelset", right),
        ("wheelset life km", right),
        ("diameter mm / 10⁶ km", right),
        ("downtime h / 10⁶ km", right),
    ]);
    let n = crate::render::num;
    for r in &p.intervals {
        let (Some(c), Some(m)) = (&r.cost_per_km, &r.maintenance) else {
            continue;
        };
        let total = if Some(r.interval_km) == p.recommended_interval_km {
            vec![Span::strong(n(c.total))]
        } else {
            cell(n(c.total))
        };
        t.row(vec![
            cell(format!("{:.0}", r.interval_km)),
            cell(if r.passes { "yes" } else { "no" }),
            total,
            cell(n(c.reprofiling)),
            cell(n(c.wheel)),
            cell(n(c.bearing)),
            cell(n(c.risk)),
            cell(format!("{:.3}", m.polygon_depth_mm)),
            cell(format!("{:.3}", m.cut_mm)),
            cell(m.reprofilings_per_wheelset_life.to_string()),
            cell(
                m.wheelset_life_km
                    .map_or("never renewed".into(), |l| format!("{l:.0}")),
            ),
            cell(format!("{:.1}", m.diameter_mm_per_million_km)),
            cell(format!("{:.1}", m.downtime_h_per_million_km)),
        ]);
    }
    t
}

fn cell(s: impl Into<String>) -> Vec<Span> {
    vec![Span::plain(s)]
}

/// One row per interval: verdict, worst bearing and its lives, the replacement point, damage,
/// wheel unloading and the rules that fail or warn.
fn interval_table(p: &Plan) -> RenderTable {
    let right = Align::Right;
    let mut t = RenderTable::new(&[
        ("interval km", right),
        ("passes", Align::Left),
        ("worst bearing", Align::Left),
        ("worst L10 km", right),
        ("L10 years", right),
        ("ISO 281 L10 km", right),
        ("replacement km", right),
        ("replacement years", right),
        ("damage / cycle", right),
        ("wheel off the rail, % (distance-weighted)", right),
        ("failed rules", Align::Left),
        ("warnings", Align::Left),
    ]);
    for r in &p.intervals {
        t.row(vec![
            cell(crate::render::number::fixed(r.interval_km, 0)),
            if r.passes {
                cell("yes")
            } else {
                vec![Span::strong("no")]
            },
            cell(r.worst_bearing.as_str()),
            cell(e3(r.worst_l10_km)),
            cell(crate::render::number::fixed(r.worst_l10_years, 1)),
            cell(e3(r.worst_l10_iso281_km)),
            cell(e3(r.replacement_km)),
            cell(crate::render::number::fixed(r.replacement_years, 1)),
            cell(format!("{:.3e}", r.worst_damage_per_reprofiling_cycle)),
            cell(
                r.mean_wheel_contact_loss_pct
                    .map_or("–".into(), |v| crate::render::number::fixed(v, 2)),
            ),
            cell(r.failed_rules.join(", ")),
            cell(r.warning_rules.join(", ")),
        ]);
    }
    t
}

/// Per interval, each rule's smallest margin over its scopes, % (with the verdict when not a
/// pass).
fn margin_table(p: &Plan) -> RenderTable {
    let ids: Vec<&str> = p
        .intervals
        .first()
        .map(|r| r.rules.iter().map(|x| x.rule_id.as_str()).collect())
        .unwrap_or_default();
    let cols: Vec<(&str, Align)> = std::iter::once("interval km")
        .chain(ids.iter().copied())
        .map(|c| (c, Align::Right))
        .collect();
    let mut t = RenderTable::new(&cols);
    for r in &p.intervals {
        let mut row = vec![cell(crate::render::number::fixed(r.interval_km, 0))];
        row.extend(r.rules.iter().map(|x| {
            let m = margin(x.margin_pct);
            cell(match x.verdict {
                crate::rules::Verdict::Pass => m,
                v => format!("{m} ({})", v.as_str()),
            })
        }));
        t.row(row);
    }
    t
}

/// One row per interval: lives, replacement point, verdict, and each rule's margin.
pub fn table(p: &Plan) -> Table {
    let col = |f: &dyn Fn(&super::IntervalResult) -> f64| -> Vec<f64> {
        p.intervals.iter().map(f).collect()
    };
    let mut t = Table::default()
        .f("interval_km", col(&|r| r.interval_km))
        .b("passes", p.intervals.iter().map(|r| r.passes).collect())
        .s(
            "worst_bearing",
            p.intervals
                .iter()
                .map(|r| r.worst_bearing.clone())
                .collect(),
        )
        .f("worst_l10_km", col(&|r| r.worst_l10_km))
        .f("worst_l10_years", col(&|r| r.worst_l10_years))
        .f("worst_l10_iso281_km", col(&|r| r.worst_l10_iso281_km))
        .f("replacement_km", col(&|r| r.replacement_km))
        .f("replacement_years", col(&|r| r.replacement_years))
        .f(
            "worst_damage_per_reprofiling_cycle",
            col(&|r| r.worst_damage_per_reprofiling_cycle),
        )
        .of(
            "max_wheel_contact_loss_pct",
            p.intervals
                .iter()
                .map(|r| r.max_wheel_contact_loss_pct)
                .collect(),
        )
        .of(
            "mean_wheel_contact_loss_pct",
            p.intervals
                .iter()
                .map(|r| r.mean_wheel_contact_loss_pct)
                .collect(),
        )
        .u(
            "failed_rules",
            p.intervals
                .iter()
                .map(|r| r.failed_rules.len() as u64)
                .collect(),
        );
    if p.costs.is_some() {
        t = cost_columns(p, t);
    }
    let ids: Vec<String> = p
        .intervals
        .first()
        .map(|r| r.rules.iter().map(|x| x.rule_id.clone()).collect())
        .unwrap_or_default();
    for (k, id) in ids.iter().enumerate() {
        t = t.of(
            &format!("margin_pct.{id}"),
            p.intervals
                .iter()
                .map(|r| r.rules.get(k).and_then(|x| x.margin_pct))
                .collect(),
        );
    }
    t.report_meta(
        &p.tool.version,
        p.tool.model_revision,
        &p.input_digest,
        &p.route,
    )
}

/// The cost and consumption columns of `plan.csv` / `plan.parquet`.
fn cost_columns(p: &Plan, t: Table) -> Table {
    type Of = fn(&super::IntervalResult) -> Option<f64>;
    let cols: [(&str, Of); 14] = [
        ("cost_per_km.reprofiling", |r| {
            r.cost_per_km.map(|c| c.reprofiling)
        }),
        ("cost_per_km.wheel", |r| r.cost_per_km.map(|c| c.wheel)),
        ("cost_per_km.bearing", |r| r.cost_per_km.map(|c| c.bearing)),
        ("cost_per_km.risk", |r| r.cost_per_km.map(|c| c.risk)),
        ("cost_per_km.total", |r| r.cost_per_km.map(|c| c.total)),
        ("polygon_depth_mm", |r| {
            r.maintenance.as_ref().map(|m| m.polygon_depth_mm)
        }),
        ("cut_mm", |r| r.maintenance.as_ref().map(|m| m.cut_mm)),
        ("reprofilings_per_million_km", |r| {
            r.maintenance
                .as_ref()
                .map(|m| m.reprofilings_per_million_km)
        }),
        ("diameter_mm_per_million_km", |r| {
            r.maintenance.as_ref().map(|m| m.diameter_mm_per_million_km)
        }),
        ("wheelset_life_km", |r| {
            r.maintenance.as_ref().and_then(|m| m.wheelset_life_km)
        }),
        ("reprofilings_per_wheelset_life", |r| {
            r.maintenance
                .as_ref()
                .map(|m| m.reprofilings_per_wheelset_life as f64)
        }),
        ("downtime_h_per_million_km", |r| {
            r.maintenance.as_ref().map(|m| m.downtime_h_per_million_km)
        }),
        ("contact_loss_pct", |r| {
            r.maintenance.as_ref().map(|m| m.contact_loss_pct)
        }),
        ("bearing_renewals_per_million_km", |r| {
            r.maintenance
                .as_ref()
                .map(|m| m.bearing_renewals_per_million_km)
        }),
    ];
    cols.iter().fold(t, |t, (name, f)| {
        t.of(name, p.intervals.iter().map(f).collect())
    })
}

/// Write plan.json, plan.md, plan.html, plan.csv and plan.parquet into `dir` as a unit
/// ([`crate::report_io::write_folder`]).
pub fn write_all(p: &Plan, dir: &Path) -> crate::Result<()> {
    let json = serde_json::to_string_pretty(p).map_err(|e| crate::Error::Other(e.to_string()))?;
    crate::report_io::write_folder(dir, |dir| {
        write_atomic(&dir.join("plan.json"), format!("{json}\n").as_bytes())?;
        write_atomic(&dir.join("plan.md"), markdown(p).as_bytes())?;
        write_atomic(&dir.join("plan.html"), html(p).as_bytes())?;
        table(p).write(dir, "plan")
    })
}
