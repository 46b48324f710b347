//! Aggregation of condition results into the life report ([`crate::report::Report`]).
//!
//! # Damage and life
//! For each condition c and bearing, the raceway method (ISO/TS 16281 style, `life::raceway`)
//! gives the life L_c in 10⁶ inner-ring revolutions for that condition's roller loads, so the
//! damage per km is d_c = 1 / (L_c · km per 10⁶ rev). With f_c the condition's fraction of the
//! design mileage (`route::expand`), the route damage per km is D = Σ f_c d_c (Palmgren–Miner over
//! conditions) and **L10 = 1/D km** — the primary `l10_km`. Rows likewise from the row lives.
//! The sum runs over the conditions in id order, so it does not depend on thread scheduling.
//!
//! Second figure, `l10_rainflow_km`: rainflow cycles of every roller's outer-raceway load with
//! Miner's rule, exponent 4 (line contact, the raceway life exponent), S–N curve N(S) =
//! N_ref (Q_ce / S)⁴ with Q_ce the outer-contact rating for 10⁶ inner-ring revolutions and
//! N_ref = 10⁶ · Z · ω_c/ω_i the roller passes over one outer-raceway point in those revolutions;
//! both rows' damages add.
//!
//! Third figure, `l10_iso281_km`: ISO 281 with P_eq = (Σ f_c ⟨P^(10/3)⟩_c)^(3/10) from the F_r,
//! F_a history (equal revolutions per km in every condition), L10 = (C/P_eq)^(10/3).
//!
//! L_nm = a1(reliability) · a_ISO · L10 with a_ISO from the route's lubrication (κ, e_C) and P_eq,
//! 1 without lubrication data.
//!
//! # Exceedance
//! Rainflow cycle peaks of the rollers' outer loads of a row, as cycles per km summed over the
//! conditions with their fractions; counted levels up to the largest simulated peak; and a
//! generalised Pareto tail fitted (weighted ML, `fatigue::pot`) to the peaks above the level
//! exceeded by 10 % of the cycles, tabulated from that threshold to the level exceeded once in
//! the design mileage (or to the largest counted peak when the fitted tail is bounded below it,
//! ξ < 0 — roller-load peaks pile up under the load-zone maximum).

use super::condition::ConditionResult;
use super::execute::ExecutionStats;
use super::expand::Expansion;
use super::RouteInputs;
use crate::bearing::{BearingGeometry, Raceway};
use crate::fatigue::fit_gpd;
use crate::life::{self, RacewayRatings, RatingConstants};
use crate::report::*;

/// Text of the report's `method` field.
pub const METHOD: &str = "raceway method (ISO/TS 16281 style, whole rollers): per condition the \
life for its roller loads gives a damage per km, summed over the route, load states and the \
reprofiling cycle with their mileage fractions (Palmgren-Miner); L10 = 1 / damage per km. \
Side by side: rainflow/Miner of each roller's outer load (exponent 4) and ISO 281 P_eq.";

/// Per-condition damages of one bearing.
#[derive(Debug, Clone, Copy, Default)]
struct CondDamage {
    d: f64,
    d_rows: [f64; 2],
    d_halves: [f64; 2],
    d_rf: f64,
    mean_p: f64,
}

fn nice_step(max: f64, n: f64) -> f64 {
    let raw = (max / n).max(1.0);
    let mag = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 2.5, 5.0, 10.0] {
        if m * mag >= raw {
            return m * mag;
        }
    }
    10.0 * mag
}

/// Exceedance table of one row from per-bin rates (cycles per km, bins of `bin_n`).
fn exceedance(
    rates: &[f64],
    bin_n: f64,
    design_km: f64,
) -> (Vec<ExceedancePoint>, Option<TailFit>) {
    let mut out = Vec::new();
    let Some(top) = rates.iter().rposition(|&r| r > 0.0) else {
        return (out, None);
    };
    // Cumulative rate N(≥ lower edge of bin k).
    let mut cum = vec![0.0; top + 2];
    for k in (0..=top).rev() {
        cum[k] = cum[k + 1] + rates[k];
    }
    let at = |level: f64| -> f64 {
        let k = (level / bin_n).ceil() as usize;
        if k > top {
            0.0
        } else {
            cum[k]
        }
    };
    let max_counted = (top as f64) * bin_n;
    let step = nice_step(max_counted, 20.0);
    let mut level = 0.0;
    while level <= max_counted + 1e-9 {
        let n = at(level);
        if n > 0.0 {
            out.push(ExceedancePoint {
                level_n: level,
                cycles_per_1000_km: n * 1000.0,
                cycles_design_life: n * design_km,
                basis: "counted".into(),
            });
        }
        level += step;
    }
    // Tail: threshold where 10 % of the cycles lie above.
    let total = cum[0];
    let Some(ku) = (0..=top).find(|&k| cum[k] <= 0.1 * total) else {
        return (out, None);
    };
    let u = ku as f64 * bin_n;
    let (mut y, mut w) = (Vec::new(), Vec::new());
    for (k, &r) in rates.iter().enumerate().take(top + 1).skip(ku) {
        if r > 0.0 {
            y.push((k as f64 + 0.5) * bin_n - u);
            w.push(r);
        }
    }
    let rate_u = cum[ku];
    let mut tail = None;
    if let Ok(fit) = fit_gpd(u, &y, Some(&w)) {
        // The fitted tail from the threshold to the level exceeded once in the design life (or
        // to the largest counted peak when the fitted tail is bounded below it, ξ < 0).
        let once = fit.level_once_in(rate_u, design_km);
        let start = (top + 1) as f64 * bin_n;
        let end = if once.is_finite() {
            once.max(start)
        } else {
            start
        };
        if end > u {
            for i in 0..=8 {
                let level = u + (end - u) * i as f64 / 8.0;
                let n = fit.exceedances(level, rate_u, design_km);
                out.push(ExceedancePoint {
                    level_n: level,
                    cycles_per_1000_km: n / design_km * 1000.0,
                    cycles_design_life: n,
                    basis: "tail_fit".into(),
                });
            }
        }
        tail = once.is_finite().then_some(TailFit {
            threshold_n: u,
            sigma_n: fit.sigma,
            xi: fit.xi,
            rate_per_km: rate_u,
            level_once_in_design_life_n: once,
        });
    }
    (out, tail)
}

/// Build the report. `wall_time_s` and `stats` go to the `timing` block only.
pub fn aggregate(
    inputs: &RouteInputs,
    exp: &Expansion,
    results: &[ConditionResult],
    stats: &ExecutionStats,
    threads: usize,
    wall_time_s: f64,
) -> crate::Result<Report> {
    let r = &inputs.route.value;
    let g = BearingGeometry::from_spec(&inputs.bearing.value);
    let k = RatingConstants::default();
    let ratings = life::ratings(&g, &k);
    let rr = RacewayRatings::from_rating(ratings.c_n, &g, k.lambda_nu);
    let km_mrev = life::km_per_mrev(inputs.vehicle.value.wheelset.wheel_diameter_m);
    let fractions = exp.condition_fractions();
    let design_km = exp.design_life_km;
    let annual = r.service.annual_km;
    let a1 = life::a1(r.reliability_pct, "reliability_pct")?;
    let cu = life::fatigue_load_limit(ratings.c0_n, g.pitch_diameter * 1e3);
    let n_bearings = results.first().map_or(8, |x| x.bearings.len());
    let positions = results
        .first()
        .map(|x| x.positions.clone())
        .unwrap_or_default();
    // Damage per km of every condition and bearing.
    let dmg: Vec<Vec<CondDamage>> = results
        .iter()
        .map(|res| {
            let n_ref = 1e6 * g.z as f64 * res.cage_to_inner_ratio;
            res.bearings
                .iter()
                .map(|b| {
                    let life = b.raceway.life(&rr);
                    let per_km = |mrev: f64| 1.0 / (mrev * km_mrev);
                    let h0 = b.raceway_halves[0].life(&rr).l10_mrev;
                    let h1 = b.raceway_halves[1].life(&rr).l10_mrev;
                    let rf: f64 = b
                        .rainflow_damage_sum
                        .iter()
                        .map(|s| s / (n_ref * rr.q_ce_n.powi(4)))
                        .sum();
                    CondDamage {
                        d: per_km(life.l10_mrev),
                        d_rows: [per_km(life.row_mrev[0]), per_km(life.row_mrev[1])],
                        d_halves: [per_km(h0), per_km(h1)],
                        d_rf: rf / res.window_km,
                        mean_p: b.p_pow_sum / b.samples.max(1) as f64,
                    }
                })
                .collect()
        })
        .collect();
    // Seed groups: conditions equal up to the seed.
    let group_key: Vec<String> = exp
        .conditions
        .iter()
        .map(|c| {
            let mut c = c.clone();
            c.seed = 0;
            c.canonical_json()
        })
        .collect();
    let mut bearings = Vec::with_capacity(n_bearings);
    let names = crate::dynamics::coupled::bearing_names();
    for bi in 0..n_bearings {
        let total: f64 = dmg.iter().zip(&fractions).map(|(d, f)| f * d[bi].d).sum();
        let l10_km = 1.0 / total;
        let rows_d: [f64; 2] = [0, 1].map(|row| {
            dmg.iter()
                .zip(&fractions)
                .map(|(d, f)| f * d[bi].d_rows[row])
                .sum()
        });
        let rf_total: f64 = dmg
            .iter()
            .zip(&fractions)
            .map(|(d, f)| f * d[bi].d_rf)
            .sum();
        let mean_p: f64 = dmg
            .iter()
            .zip(&fractions)
            .map(|(d, f)| f * d[bi].mean_p)
            .sum();
        let p_eq = mean_p.powf(0.3);
        let l10_iso = life::l10_mrev(ratings.c_n, p_eq) * km_mrev;
        let a_iso = match &r.lubrication {
            Some(l) => life::a_iso(l.kappa, l.ec * cu / p_eq)?,
            None => 1.0,
        };
        let p0_max = results
            .iter()
            .map(|x| x.bearings[bi].p0_max_n)
            .fold(0.0, f64::max);
        let peak_row = |row: usize, inner: bool| {
            results
                .iter()
                .map(|x| {
                    if inner {
                        x.bearings[bi].peak_inner_n[row]
                    } else {
                        x.bearings[bi].peak_outer_n[row]
                    }
                })
                .fold(0.0, f64::max)
        };
        let stress = |row: usize| {
            let o = g
                .line_contact_stress(peak_row(row, false), Raceway::Outer)
                .p0;
            let i = g
                .line_contact_stress(peak_row(row, true), Raceway::Inner)
                .p0;
            o.max(i) * 1e-6
        };
        let rows: Vec<RowReport> = (0..2)
            .map(|row| {
                let mut rates: Vec<f64> = Vec::new();
                let mut bin = super::condition::PEAK_BIN_N;
                for (res, f) in results.iter().zip(&fractions) {
                    let h = &res.bearings[bi].peaks[row];
                    bin = h.bin_n;
                    if h.counts.len() > rates.len() {
                        rates.resize(h.counts.len(), 0.0);
                    }
                    for (a, c) in rates.iter_mut().zip(&h.counts) {
                        *a += f * c / res.window_km;
                    }
                }
                let (exceedance, tail_fit) = exceedance(&rates, bin, design_km);
                RowReport {
                    row: row as u32 + 1,
                    l10_km: 1.0 / rows_d[row],
                    peak_outer_contact_load_n: peak_row(row, false),
                    peak_contact_stress_mpa: stress(row),
                    max_outer_contact_load_by_position: positions
                        .iter()
                        .enumerate()
                        .map(|(m, &p)| PositionLoad {
                            position: p,
                            value_n: results
                                .iter()
                                .map(|x| x.bearings[bi].max_outer_by_position[row][m])
                                .fold(0.0, f64::max),
                        })
                        .collect(),
                    exceedance,
                    tail_fit,
                }
            })
            .collect();
        // Damage shares by segment and polygon state.
        let mut by_seg = vec![0.0; r.segments.len()];
        let mut by_node = vec![0.0; exp.nodes.len()];
        for c in &exp.contributions {
            let d = c.fraction * dmg[c.condition][bi].d;
            by_seg[c.segment] += d;
            by_node[c.node] += d;
        }
        // Convergence: damage-weighted half-window spread; seed spread per seed group.
        let mut half = 0.0;
        for (d, f) in dmg.iter().zip(&fractions) {
            let x = &d[bi];
            if x.d > 0.0 {
                half += f * x.d * (x.d_halves[0] - x.d_halves[1]).abs() / x.d;
            }
        }
        let mut seed_spread = 0.0;
        let mut seen = vec![false; exp.conditions.len()];
        for i in 0..exp.conditions.len() {
            if seen[i] {
                continue;
            }
            let members: Vec<usize> = (i..exp.conditions.len())
                .filter(|&j| group_key[j] == group_key[i])
                .collect();
            for &j in &members {
                seen[j] = true;
            }
            if members.len() < 2 {
                continue;
            }
            let ds: Vec<f64> = members.iter().map(|&j| dmg[j][bi].d).collect();
            let fsum: f64 = members.iter().map(|&j| fractions[j]).sum();
            let mean = ds.iter().sum::<f64>() / ds.len() as f64;
            let spread = (ds.iter().copied().fold(f64::MIN, f64::max)
                - ds.iter().copied().fold(f64::MAX, f64::min))
                / mean;
            seed_spread += fsum * mean * spread;
        }
        let peak_outer = peak_row(0, false).max(peak_row(1, false));
        let id = names[bi].clone();
        bearings.push(BearingReport {
            axle_box: bi as u32 + 1,
            side: if bi % 2 == 0 { "left" } else { "right" }.into(),
            id,
            l10_km,
            l10_years: l10_km / annual,
            lnm_km: a1 * a_iso * l10_km,
            a_iso,
            l10_iso281_km: l10_iso,
            l10_rainflow_km: 1.0 / rf_total,
            p_eq_n: p_eq,
            static_safety_s0: life::static_safety(ratings.c0_n, p0_max),
            peak_outer_contact_load_n: peak_outer,
            peak_contact_stress_mpa: stress(0).max(stress(1)),
            damage_per_reprofiling_cycle: total * r.wheels.reprofiling_interval_km,
            rows,
            damage_by_segment: r
                .segments
                .iter()
                .zip(&by_seg)
                .map(|(s, d)| DamageShare {
                    name: s.name.clone(),
                    share: d / total,
                })
                .collect(),
            damage_by_polygon_state: exp
                .nodes
                .iter()
                .zip(&by_node)
                .map(|(n, d)| DamageShare {
                    name: format!("{} km", n.mileage_km),
                    share: d / total,
                })
                .collect(),
            convergence: Convergence {
                half_window_spread_pct: 100.0 * half / total,
                seed_spread_pct: 100.0 * seed_spread / total,
            },
        });
    }
    let worst_bearing = bearings
        .iter()
        .min_by(|a, b| a.l10_km.total_cmp(&b.l10_km))
        .map(|b| b.id.clone())
        .unwrap_or_default();
    // One entry per unique condition. The contributions grouped by condition once (a filter
    // per condition would be quadratic in the number of conditions).
    let mut by_condition: Vec<Vec<&crate::route::expand::Contribution>> =
        vec![Vec::new(); exp.conditions.len()];
    for x in &exp.contributions {
        by_condition[x.condition].push(x);
    }
    let conditions: Vec<ConditionInfo> = exp
        .conditions
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let contrib = &by_condition[i];
            let mut segs: Vec<usize> = contrib.iter().map(|x| x.segment).collect();
            segs.sort_unstable();
            segs.dedup();
            let mut loads: Vec<usize> = contrib.iter().map(|x| x.load_state).collect();
            loads.sort_unstable();
            loads.dedup();
            let node = contrib.iter().map(|x| x.node).min().unwrap_or(0);
            let worst = dmg[i].iter().map(|d| d.d).fold(0.0, f64::max);
            ConditionInfo {
                id: exp.ids[i].clone(),
                segment: segs
                    .iter()
                    .map(|&s| r.segments[s].name.as_str())
                    .collect::<Vec<_>>()
                    .join(" + "),
                load_state: loads
                    .iter()
                    .map(|&l| r.load_states[l].name.as_str())
                    .collect::<Vec<_>>()
                    .join(" + "),
                polygon_state: exp.nodes[node].index,
                polygon_mileage_km: exp.nodes[node].mileage_km,
                polygon_amplitude_mm: exp.nodes[node].amplitude_mm(),
                seed: c.seed,
                speed_kmh: c.speed_kmh,
                weight_km: fractions[i] * design_km,
                simulated_s: c.window_s,
                payload_kg: c.payload_kg,
                curve_radius_m: c.curve_radius_m,
                dipped_joint_spacing_m: c.joints.map(|j| j.spacing_m),
                max_damage_per_km: worst,
                wheel_rail: wheel_rail_info(&results[i].wheels),
                numerical_health: Some(results[i].numerical_health.clone()),
            }
        })
        .collect();
    let numerical_health = route_health(&conditions);
    let mut seeds: Vec<u64> = exp.conditions.iter().map(|c| c.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    Ok(Report {
        schema_version: SCHEMA_VERSION,
        tool: ToolInfo {
            name: "axlelife".into(),
            version: super::TOOL_VERSION.into(),
            model_revision: super::MODEL_REVISION,
        },
        route: RouteInfo {
            name: r.name.clone(),
            description: r.description.trim().to_string(),
            length_km: exp.route_length_km,
            annual_km: annual,
            design_life_km: design_km,
            design_life_years: design_km / annual,
            reprofiling_interval_km: r.wheels.reprofiling_interval_km,
        },
        input_digest: inputs.input_digest.clone(),
        seeds,
        reliability_pct: r.reliability_pct,
        vehicle: r.vehicle.clone(),
        bearing: r.bearing.clone(),
        track: r.track.clone(),
        method: METHOD.into(),
        conditions,
        bearings,
        worst_bearing,
        numerical_health: Some(numerical_health),
        timing: Timing {
            wall_time_s,
            conditions_simulated: stats.simulated,
            conditions_from_cache: stats.from_cache,
            simulated_s: stats.simulated_s,
            threads,
            corrupt_cache_entries: stats.corrupt.clone(),
        },
        coverage: None,
        content_digest: None,
    })
}

/// The extremes of a condition's eight wheels (None when the result has no wheel data).
fn wheel_rail_info(wheels: &[crate::route::condition::WheelResult]) -> Option<WheelRailInfo> {
    if wheels.is_empty() || wheels.iter().any(|w| w.samples == 0) {
        return None;
    }
    let samples: u64 = wheels.iter().map(|w| w.samples).sum();
    let unloading = |w: &crate::route::condition::WheelResult| {
        let m = w.mean_normal_n();
        if m > 0.0 {
            (m - w.min_normal_n.max(0.0)) / m
        } else {
            1.0
        }
    };
    let worst = wheels
        .iter()
        .max_by(|a, b| unloading(a).total_cmp(&unloading(b)))
        .expect("eight wheels");
    Some(WheelRailInfo {
        min_normal_force_n: wheels
            .iter()
            .map(|w| w.min_normal_n)
            .fold(f64::INFINITY, f64::min)
            .max(0.0),
        max_normal_force_n: wheels.iter().map(|w| w.max_normal_n).fold(0.0, f64::max),
        mean_normal_force_n: wheels.iter().map(|w| w.normal_sum_n).sum::<f64>() / samples as f64,
        max_unloading_ratio: unloading(worst),
        max_dynamic_factor: wheels
            .iter()
            .map(|w| w.max_normal_n / w.mean_normal_n().max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max),
        max_contact_loss_pct: wheels
            .iter()
            .map(|w| 100.0 * w.contact_loss_samples as f64 / w.samples as f64)
            .fold(0.0, f64::max),
        worst_wheel: worst.id.clone(),
    })
}

/// The worst condition's health and the list of unhealthy ones.
fn route_health(conditions: &[ConditionInfo]) -> crate::report::RouteNumericalHealth {
    let mut worst: Option<(&ConditionInfo, &crate::dynamics::health::NumericalHealth)> = None;
    let mut unhealthy = Vec::new();
    for c in conditions {
        if let Some(h) = &c.numerical_health {
            if !h.healthy {
                unhealthy.push(c.id.clone());
            }
            if worst.is_none_or(|w| h.hf_energy_share > w.1.hf_energy_share) {
                worst = Some((c, h));
            }
        }
    }
    crate::report::RouteNumericalHealth {
        conditions_checked: conditions
            .iter()
            .filter(|c| c.numerical_health.is_some())
            .count(),
        healthy: unhealthy.is_empty(),
        unhealthy_conditions: unhealthy,
        worst_condition: worst.map(|w| w.0.id.clone()).unwrap_or_default(),
        worst_channel: worst.map(|w| w.1.worst_channel.clone()).unwrap_or_default(),
        worst_hf_energy_share: worst.map_or(0.0, |w| w.1.hf_energy_share),
        threshold: crate::dynamics::health::HF_SHARE_THRESHOLD,
    }
}
