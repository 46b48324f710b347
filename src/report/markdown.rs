//! `report.md`: the report for readers (a summary, the per-bearing table, damage breakdowns and
//! the conditions). Deterministic apart from the timing line.

use super::Report;
use std::fmt::Write as _;

fn km(x: f64) -> String {
    if !x.is_finite() {
        return "∞".into();
    }
    format!("{:.3e}", x)
}

pub fn render(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Axle-box bearing life: {}\n", r.route.name);
    if !r.route.description.is_empty() {
        let _ = writeln!(s, "{}\n", r.route.description);
    }
    let _ = writeln!(
        s,
        "Route {:.1} km, {:.0} km/year, design life {:.0} km ({:.1} years), wheel reprofiling every \
         {:.0} km. Vehicle `{}`, bearing `{}`, track `{}`. {} conditions; reliability {} %.\n",
        r.route.length_km,
        r.route.annual_km,
        r.route.design_life_km,
        r.route.design_life_years,
        r.route.reprofiling_interval_km,
        r.vehicle,
        r.bearing,
        r.track,
        r.conditions.len(),
        r.reliability_pct
    );
    let worst = r.bearings.iter().find(|b| b.id == r.worst_bearing);
    if let Some(w) = worst {
        let _ = writeln!(
            s,
            "**Worst bearing: {}** — L10 = {} km ({:.1} years), L_nm = {} km.\n",
            w.id,
            km(w.l10_km),
            w.l10_years,
            km(w.lnm_km)
        );
    }
    let _ = writeln!(s, "Method: {}\n", r.method);
    let _ = writeln!(s, "## Life per axle-box bearing\n");
    let _ = writeln!(
        s,
        "| bearing | L10 km | L10 years | L_nm km | row 1 L10 km | row 2 L10 km | rainflow L10 km | ISO 281 L10 km | P_eq kN | peak outer load kN | peak stress MPa | S0 | half-window spread % | damage with a wheel off the rail % |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for b in &r.bearings {
        let _ = writeln!(
            s,
            "| {} | {} | {:.1} | {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.0} | {:.2} | {:.2} | {} |",
            b.id,
            km(b.l10_km),
            b.l10_years,
            km(b.lnm_km),
            km(b.rows[0].l10_km),
            km(b.rows[1].l10_km),
            km(b.l10_rainflow_km),
            km(b.l10_iso281_km),
            b.p_eq_n / 1e3,
            b.peak_outer_contact_load_n / 1e3,
            b.peak_contact_stress_mpa,
            b.static_safety_s0,
            b.convergence.half_window_spread_pct,
            b.contact_loss_damage_share_pct
                .map_or("–".into(), |x| format!("{x:.1}"))
        );
    }
    if let Some(w) = worst {
        let _ = writeln!(s, "\n## Damage of {} by segment\n", w.id);
        let _ = writeln!(s, "| segment | share % |\n|---|---|");
        for d in &w.damage_by_segment {
            let _ = writeln!(s, "| {} | {:.2} |", d.name, 100.0 * d.share);
        }
        let _ = writeln!(
            s,
            "\n## Damage of {} by polygon state (km since reprofiling)\n",
            w.id
        );
        let _ = writeln!(s, "| polygon state | share % |\n|---|---|");
        for d in &w.damage_by_polygon_state {
            let _ = writeln!(s, "| {} | {:.2} |", d.name, 100.0 * d.share);
        }
    }
    if let Some(w) = worst {
        s.push_str(&tail_section(w));
    }
    if let Some(text) = r.wheel_rail_summary() {
        let _ = writeln!(s, "\n## Wheel–rail contact\n\n{text}");
    }
    if let Some(text) = r.numerical_health_summary() {
        let _ = writeln!(s, "\n## Numerical health\n\n{text}");
    }
    s.push_str(&super::signoff::markdown(r));
    let _ = writeln!(s, "\n## Conditions\n");
    let _ = writeln!(
        s,
        "| id | segment | load | polygon km | amplitude mm | speed km/h | weight km | max damage per km | min wheel load kN | contact loss % | validity flags |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for c in &r.conditions {
        let _ = writeln!(
            s,
            "| `{}` | {}{} | {} | {:.0} | {:.4} | {:.0} | {:.1} | {:.3e} | {} | {} | {} |",
            c.id,
            c.segment,
            if c.dipped_joint_spacing_m.is_some() {
                " (joints)"
            } else {
                ""
            },
            c.load_state,
            c.polygon_mileage_km,
            c.polygon_amplitude_mm,
            c.speed_kmh,
            c.weight_km,
            c.max_damage_per_km,
            c.wheel_rail.as_ref().map_or("–".into(), |w| format!(
                "{:.1}",
                w.min_normal_force_n / 1e3
            )),
            c.wheel_rail
                .as_ref()
                .map_or("–".into(), |w| format!("{:.2}", w.max_contact_loss_pct)),
            if c.validity_flags.is_empty() {
                "–".to_string()
            } else {
                c.validity_flags.join(", ")
            },
        );
    }
    let _ = writeln!(
        s,
        "\nInput digest `{}`, axlelife {}. Timing (varies between runs): {:.1} s wall, {} conditions simulated, {} from the cache.",
        r.input_digest,
        r.tool.version,
        r.timing.wall_time_s,
        r.timing.conditions_simulated,
        r.timing.conditions_from_cache
    );
    s
}

/// The tail fits of a bearing's rows (see `html::tail_section`).
fn tail_section(w: &super::BearingReport) -> String {
    let mut s = String::new();
    let fits: Vec<(u32, &super::TailFit)> = w
        .rows
        .iter()
        .filter_map(|r| r.tail_fit.as_ref().map(|t| (r.row, t)))
        .collect();
    if fits.is_empty() {
        return s;
    }
    let _ = writeln!(s, "\n## Exceedance tail of {} (generalised Pareto)\n", w.id);
    let _ = writeln!(
        s,
        "| row | threshold kN | bulk edge kN | stable | excesses | ξ | σ kN | once in the design life kN | tabulated to kN | bound kN | cycles above the bound | extrapolation × record |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (row, t) in &fits {
        let _ = writeln!(
            s,
            "| {row} | {:.2} | {:.2} | {} | {:.0} | {:.3} | {:.2} | {:.1} | {:.1} | {:.1} | {:.3e} | {:.3e} |",
            t.threshold_n / 1e3,
            t.bulk_upper_n / 1e3,
            if t.threshold_method.is_empty() {
                "–"
            } else if t.threshold_stable {
                "yes"
            } else {
                "**no**"
            },
            t.excesses,
            t.xi,
            t.sigma_n / 1e3,
            t.level_once_in_design_life_n / 1e3,
            t.tail_end_n / 1e3,
            t.bound_n / 1e3,
            t.cycles_above_bound_design_life,
            t.extrapolation_factor
        );
    }
    let t0 = fits[0].1;
    if t0.threshold_method.is_empty() {
        let _ = writeln!(
            s,
            "\n**Made before the tail diagnostics existed**: this tail starts at the level exceeded \
             by 10 % of the cycles and is not bounded; regenerate the report."
        );
        return s;
    }
    let _ = writeln!(
        s,
        "\nThreshold: {}. Bound: {} ({:.1} kN). Tabulated above the largest counted peak up to the \
         level reached once in the design life, never above the bound; the {} % band of each tail \
         row is the sampling uncertainty of the fit (not the model's).",
        t0.threshold_method,
        t0.bound_basis,
        t0.bound_n / 1e3,
        t0.confidence_pct
    );
    for (row, t) in &fits {
        if t.cycles_above_bound_design_life > 1.0 {
            let _ = writeln!(
                s,
                "\n**Row {row}: the fitted tail puts {:.3e} cycles above the bound in the design \
                 life**: cut at the bound, not credible there.",
                t.cycles_above_bound_design_life
            );
        }
        if !t.threshold_stable {
            let _ = writeln!(
                s,
                "\n**Row {row}: no candidate threshold passed the stability test**; the highest \
                 fitted one is used. Treat the tail as indicative."
            );
        }
    }
    s
}
