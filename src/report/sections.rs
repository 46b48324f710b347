//! The sections that `report.md` and `report.html` share, built once as render documents and
//! tables: the life per bearing, the worst bearing's damage shares and exceedance tail, and the
//! conditions. Each format renders them; only the plots and the page frame are format-specific.

use super::{BearingReport, DamageShare, Report, TailFit};
use crate::render::{Align, Doc, Span, Table};

/// A life in km: three significant digits in e-notation, ∞ for an unbounded life.
pub fn km(x: f64) -> String {
    if !x.is_finite() {
        return "∞".into();
    }
    format!("{:.3e}", x)
}

fn cell(s: impl Into<String>) -> Vec<Span> {
    vec![Span::plain(s)]
}

/// Columns: the first left-aligned (names), the others right-aligned (numbers).
fn columns(titles: &[&str]) -> Table {
    let cols: Vec<(&str, Align)> = titles
        .iter()
        .enumerate()
        .map(|(i, t)| (*t, if i == 0 { Align::Left } else { Align::Right }))
        .collect();
    Table::new(&cols)
}

/// Life per axle-box bearing: the three life methods, the row lives and the loads behind them.
pub fn bearing_table(r: &Report) -> Table {
    let mut t = columns(&[
        "bearing",
        "L10 km",
        "L10 years",
        "L_nm km",
        "row 1 L10 km",
        "row 2 L10 km",
        "rainflow L10 km",
        "ISO 281 L10 km",
        "P_eq kN",
        "peak outer load kN",
        "peak stress MPa",
        "S0",
        "half-window spread %",
        "L10 95 % seed interval km",
        "damage with a wheel off the rail %",
    ]);
    for b in &r.bearings {
        t.row(vec![
            cell(b.id.as_str()),
            cell(km(b.l10_km)),
            cell(crate::render::number::fixed(b.l10_years, 1)),
            cell(km(b.lnm_km)),
            cell(km(b.rows[0].l10_km)),
            cell(km(b.rows[1].l10_km)),
            cell(km(b.l10_rainflow_km)),
            cell(km(b.l10_iso281_km)),
            cell(crate::render::number::fixed(b.p_eq_n / 1e3, 2)),
            cell(crate::render::number::fixed(
                b.peak_outer_contact_load_n / 1e3,
                2,
            )),
            cell(crate::render::number::fixed(b.peak_contact_stress_mpa, 0)),
            cell(crate::render::number::fixed(b.static_safety_s0, 2)),
            cell(crate::render::number::fixed(
                b.convergence.half_window_spread_pct,
                2,
            )),
            cell(
                b.convergence
                    .l10_seed_interval
                    .as_ref()
                    .map_or("–".into(), |i| match i.l10_high_km {
                        Some(h) => format!("{} – {}", km(i.l10_low_km), km(h)),
                        None => format!("above {}", km(i.l10_low_km)),
                    }),
            ),
            cell(
                b.contact_loss_damage_share_pct
                    .map_or("–".into(), |x| crate::render::number::fixed(x, 1)),
            ),
        ]);
    }
    t
}

/// Shares of a bearing's damage, in %, by `what` (segment, polygon state).
pub fn damage_share_table(what: &str, shares: &[DamageShare]) -> Table {
    let mut t = columns(&[what, "share %"]);
    for d in shares {
        t.row(vec![
            cell(d.name.as_str()),
            cell(crate::render::number::fixed(100.0 * d.share, 2)),
        ]);
    }
    t
}

/// The worst bearing's damage by segment and by polygon state, as two level-2 sections.
pub fn damage_shares(w: &BearingReport) -> Doc {
    let mut d = Doc::default();
    d.heading(2, cell(format!("Damage of {} by segment", w.id)), None);
    d.table(damage_share_table("segment", &w.damage_by_segment));
    d.heading(
        2,
        cell(format!(
            "Damage of {} by polygon state (km since reprofiling)",
            w.id
        )),
        None,
    );
    d.table(damage_share_table(
        "polygon state",
        &w.damage_by_polygon_state,
    ));
    d
}

/// The rows of `w` that have a tail fit.
pub fn tail_fits(w: &BearingReport) -> Vec<(u32, &TailFit)> {
    w.rows
        .iter()
        .filter_map(|r| r.tail_fit.as_ref().map(|t| (r.row, t)))
        .collect()
}

/// The tail fits of a bearing's rows (parameters, bound, threshold diagnostics) with what they
/// mean; empty when no row has one.
pub fn tail_section(w: &BearingReport) -> Doc {
    let mut d = Doc::default();
    let fits = tail_fits(w);
    let Some(&(_, t0)) = fits.first() else {
        return d;
    };
    d.heading(
        2,
        cell(format!("Exceedance tail of {} (generalised Pareto)", w.id)),
        None,
    );
    d.table(tail_table(&fits));
    if t0.threshold_method.is_empty() {
        d.paragraph(vec![
            Span::strong("Made before the tail diagnostics existed"),
            Span::plain(
                ": this tail starts at the level exceeded by 10 % of the cycles and is not \
                 bounded; regenerate the report.",
            ),
        ]);
        return d;
    }
    d.paragraph(cell(format!(
        "Threshold: {}. Bound: {} ({:.1} kN). The tail is tabulated above the largest counted \
         peak up to the level reached once in the design life, never above the bound; its band is \
         the {} % confidence of the level from the fit's σ, ξ (sampling of the simulated record \
         only, not the model).",
        t0.threshold_method,
        t0.bound_basis,
        t0.bound_n / 1e3,
        t0.confidence_pct
    )));
    for (row, t) in &fits {
        if t.cycles_above_bound_design_life > 1.0 {
            d.paragraph(vec![
                Span::strong(format!(
                    "Row {row}: the fitted tail puts {:.3e} cycles above the bound in the design \
                     life",
                    t.cycles_above_bound_design_life
                )),
                Span::plain(
                    " — a load the bearing cannot carry statically; the tail is cut at the bound \
                     and the extrapolation is not credible there.",
                ),
            ]);
        }
        if !t.threshold_stable {
            d.paragraph(vec![
                Span::strong(format!(
                    "Row {row}: no candidate threshold passed the stability test"
                )),
                Span::plain("; the highest fitted one is used. Treat the tail as indicative."),
            ]);
        }
    }
    d
}

fn tail_table(fits: &[(u32, &TailFit)]) -> Table {
    let mut t = columns(&[
        "row",
        "threshold kN",
        "bulk edge kN",
        "threshold stable",
        "excesses",
        "ξ",
        "σ kN",
        "once in the design life kN",
        "tail tabulated to kN",
        "bound kN",
        "cycles above the bound",
        "extrapolation × record",
    ]);
    for (row, f) in fits {
        let stable = if f.threshold_method.is_empty() {
            cell("–")
        } else if f.threshold_stable {
            cell("yes")
        } else {
            vec![Span::strong("no")]
        };
        t.row(vec![
            cell(row.to_string()),
            cell(crate::render::number::fixed(f.threshold_n / 1e3, 2)),
            cell(crate::render::number::fixed(f.bulk_upper_n / 1e3, 2)),
            stable,
            cell(crate::render::number::fixed(f.excesses, 0)),
            cell(crate::render::number::fixed(f.xi, 3)),
            cell(crate::render::number::fixed(f.sigma_n / 1e3, 2)),
            cell(crate::render::number::fixed(
                f.level_once_in_design_life_n / 1e3,
                1,
            )),
            cell(crate::render::number::fixed(f.tail_end_n / 1e3, 1)),
            cell(crate::render::number::fixed(f.bound_n / 1e3, 1)),
            cell(format!("{:.3e}", f.cycles_above_bound_design_life)),
            cell(format!("{:.3e}", f.extrapolation_factor)),
        ]);
    }
    t
}

/// A row's threshold candidates: mean excess and parameter stability, the chosen one marked.
pub fn threshold_candidates_table(t: &TailFit) -> Table {
    let mut tab = columns(&[
        "threshold kN",
        "cycles above %",
        "excesses",
        "mean excess kN",
        "ξ",
        "SE ξ",
        "σ* = σ − ξu kN",
        "",
    ]);
    for c in &t.candidates {
        tab.row(vec![
            cell(crate::render::number::fixed(c.threshold_n / 1e3, 2)),
            cell(crate::render::number::fixed(c.exceeded_pct, 3)),
            cell(crate::render::number::fixed(c.excesses, 0)),
            cell(crate::render::number::fixed(c.mean_excess_n / 1e3, 3)),
            cell(crate::render::number::fixed(c.xi, 3)),
            cell(
                c.xi_se
                    .map_or("–".into(), |v| crate::render::number::fixed(v, 3)),
            ),
            cell(crate::render::number::fixed(c.sigma_star_n / 1e3, 3)),
            cell(if c.threshold_n == t.threshold_n {
                "chosen"
            } else {
                ""
            }),
        ]);
    }
    tab
}

/// Every simulated condition with its weight, damage rate, wheel–rail figures and flags.
pub fn conditions_table(r: &Report) -> Table {
    let (left, right) = (Align::Left, Align::Right);
    let mut t = Table::new(&[
        ("id", left),
        ("segment", left),
        ("load", left),
        ("polygon km", right),
        ("amplitude mm", right),
        ("speed km/h", right),
        ("weight km", right),
        ("max damage per km", right),
        ("min wheel load kN", right),
        ("contact loss %", right),
        ("validity flags", left),
    ]);
    for c in &r.conditions {
        let joints = if c.dipped_joint_spacing_m.is_some() {
            " (joints)"
        } else {
            ""
        };
        t.row(vec![
            vec![Span::code(c.id.as_str())],
            cell(format!("{}{joints}", c.segment)),
            cell(c.load_state.as_str()),
            cell(crate::render::number::fixed(c.polygon_mileage_km, 0)),
            cell(crate::render::number::fixed(c.polygon_amplitude_mm, 4)),
            cell(crate::render::number::fixed(c.speed_kmh, 0)),
            cell(crate::render::number::fixed(c.weight_km, 1)),
            cell(format!("{:.3e}", c.max_damage_per_km)),
            cell(c.wheel_rail.as_ref().map_or("–".into(), |w| {
                crate::render::number::fixed(w.min_normal_force_n / 1e3, 1)
            })),
            cell(c.wheel_rail.as_ref().map_or("–".into(), |w| {
                crate::render::number::fixed(w.max_contact_loss_pct, 2)
            })),
            cell(if c.validity_flags.is_empty() {
                "–".to_string()
            } else {
                c.validity_flags.join(", ")
            }),
        ]);
    }
    t
}
