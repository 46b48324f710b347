//! Aggregation of condition results into the life report ([`crate::report::Report`]).
//!
//! # Damage and life
//! For each condition c and bearing, the raceway method of ISO/TS 16281 on laminae
//! (`life::laminae`) gives the life L_c in 10⁶ inner-ring revolutions for that condition's
//! roller loads and ring tilts, so the
//! damage per km is d_c = 1 / (L_c · km per 10⁶ rev). With f_c the condition's fraction of the
//! design mileage (`route::expand`), the route damage per km is D = Σ f_c d_c (Palmgren–Miner over
//! conditions) and **L10 = 1/D km** — the primary `l10_km`. Rows likewise from the row lives.
//! The sum runs over the conditions in id order, so it does not depend on thread scheduling.
//!
//! Second figure, `l10_rainflow_km`: rainflow cycles of every roller's outer-raceway load with
//! Miner's rule, exponent 4 (line contact, the raceway life exponent), S–N curve N(S) =
//! N_ref (λν Q_ce / S)⁴ with λν Q_ce the whole roller's outer-contact rating for 10⁶ inner-ring
//! revolutions (whole rollers keep ISO 281's allowance λν for edge stresses) and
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
//! generalised Pareto tail fitted (weighted ML, `fatigue::pot`) to the peaks above a threshold
//! chosen from the data by parameter stability (`fatigue::pot::select_threshold`, candidates
//! from the level exceeded by 10 % of the cycles — the upper edge of the bulk — upwards),
//! tabulated above the largest counted peak up to the level exceeded once in the design mileage
//! and never above the physical bound [`static_capacity_roller_load_n`] (the roller load of the
//! static rating's 4000 MPa at its most loaded lamina). Tail rows carry a 95 % band of the level (delta method).

use super::condition::ConditionResult;
use super::execute::ExecutionStats;
use super::expand::Expansion;
use super::signoff;
use super::RouteInputs;
use crate::bearing::{BearingGeometry, Raceway};
use crate::config::RouteSpec;
use crate::fatigue::{fit_gpd, gpd_covariance, select_threshold};
use crate::life::{self, LaminaModel, RacewayRatings, RatingConstants, Ratings};
use crate::report::*;

/// Text of the report's `method` field.
pub fn method_text(profile: &crate::config::RollerProfileSpec) -> String {
    format!(
        "{}: per condition the life for its roller loads and ring tilts gives a damage per km, \
         summed over the route, load states and the reprofiling cycle with their mileage \
         fractions (Palmgren-Miner); L10 = 1 / damage per km. Side by side: rainflow/Miner of \
         each roller's outer load (exponent 4, whole rollers with λν) and ISO 281 P_eq.",
        life::raceway_method_name(profile)
    )
}

/// Per-condition damages of one bearing.
#[derive(Debug, Clone, Copy, Default)]
struct CondDamage {
    d: f64,
    d_rows: [f64; 2],
    d_halves: [f64; 2],
    d_rf: f64,
    mean_p: f64,
}

/// Two-sided confidence of the seed-to-seed interval of L10, %.
const SEED_CONFIDENCE_PCT: f64 = 95.0;

/// The groups of two or more conditions that are equal up to the seed, as condition indices in
/// order of their first member.
fn seed_groups(conditions: &[super::condition::Condition]) -> Vec<Vec<usize>> {
    let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, c) in conditions.iter().enumerate() {
        let mut c = c.clone();
        c.seed = 0;
        let g = *index.entry(c.canonical_json()).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups.retain(|g| g.len() >= 2);
    groups
}

/// The interval of L10 = 1/D for a route damage `total` = D = Σ f d over `groups` of
/// (mileage fraction f, damage per km d) that differ only in their seed: each group's Σ f d has
/// the variance Σ f² s² with s² its members' sample variance, Var(D) is their sum, and the
/// half-width is Student's t at `confidence_pct` with the Welch–Satterthwaite degrees of freedom
/// ν = Var(D)² / Σ (Σ f² s²)² / (k − 1). None without a group.
fn damage_interval(
    groups: impl Iterator<Item = Vec<(f64, f64)>>,
    total: f64,
    confidence_pct: f64,
) -> Option<SeedInterval> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let (mut var, mut dof_den, mut dof_pooled, mut any) = (0.0, 0.0, 0.0, false);
    for g in groups {
        let k = g.len() as f64;
        let mean = g.iter().map(|p| p.1).sum::<f64>() / k;
        let s2 = g.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / (k - 1.0);
        let a = g.iter().map(|p| p.0 * p.0).sum::<f64>() * s2;
        var += a;
        dof_den += a * a / (k - 1.0);
        dof_pooled += k - 1.0;
        any = true;
    }
    if !any {
        return None;
    }
    // All seeds equal (e.g. a smooth track): no spread, the pooled count stands for ν.
    let dof = if dof_den > 0.0 {
        var * var / dof_den
    } else {
        dof_pooled
    };
    let p = 0.5 + confidence_pct / 200.0;
    let t = StudentsT::new(0.0, 1.0, dof).ok()?.inverse_cdf(p);
    let h = t * var.sqrt();
    Some(SeedInterval {
        confidence_pct,
        l10_low_km: 1.0 / (total + h),
        l10_high_km: (total > h).then(|| 1.0 / (total - h)),
        half_width_pct: 100.0 * h / total,
        degrees_of_freedom: dof,
    })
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

/// Stress at the centre of the most heavily loaded roller contact at the static load rating C0
/// of a roller bearing (ISO 76), Pa.
pub const STATIC_RATING_STRESS_PA: f64 = 4.0e9;

/// Share of the cycles above the candidate thresholds of the tail diagnostic, ascending
/// thresholds (the first is the upper edge of the bulk).
const TAIL_CANDIDATE_SHARES: [f64; 9] = [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4];
/// Two-sided confidence of the tail band, and its normal quantile.
const CONFIDENCE_PCT: f64 = 95.0;
const Z_CONFIDENCE: f64 = 1.959_963_984_540_054;

/// The peak Hertz pressure (Pa) of an aligned roller carrying `q` (N) on the more stressed
/// raceway: the pressure of its most loaded lamina, stress riser included.
fn aligned_roller_peak_pressure(g: &BearingGeometry, laminae: &LaminaModel, q: f64) -> f64 {
    [Raceway::Inner, Raceway::Outer]
        .into_iter()
        .map(|r| laminae.aligned_peak_pressure(g, q, r))
        .fold(0.0, f64::max)
}

/// The load of an aligned roller whose most loaded lamina reaches [`STATIC_RATING_STRESS_PA`]
/// on the more stressed raceway, N: the physical bound of the tail. The peak pressure rises
/// with the load, so bisection on the load (to 1e-9 of it) finds it.
pub fn static_capacity_roller_load_n(g: &BearingGeometry, laminae: &LaminaModel) -> f64 {
    let over = |q: f64| aligned_roller_peak_pressure(g, laminae, q) >= STATIC_RATING_STRESS_PA;
    let (mut lo, mut hi) = (0.0, 1e4);
    while !over(hi) {
        (lo, hi) = (hi, 2.0 * hi);
    }
    while hi - lo > 1e-9 * hi {
        let mid = 0.5 * (lo + hi);
        if over(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Data of one row's exceedance table.
struct RowPeaks<'a> {
    /// Route-weighted cycles per km in each peak bin.
    rates: &'a [f64],
    /// Observed (unweighted) cycles in each bin over all simulated windows.
    observed: &'a [f64],
    bin_n: f64,
    design_km: f64,
    /// Simulated distance of all windows, km.
    simulated_km: f64,
    bound_n: f64,
}

/// Exceedance table of one row: counted levels up to the largest simulated peak, then the GPD
/// tail from there to the level reached once in the design life, never above the bound.
fn exceedance(d: &RowPeaks) -> (Vec<ExceedancePoint>, Option<TailFit>) {
    let (rates, bin_n, design_km) = (d.rates, d.bin_n, d.design_km);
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
                level_lower_n: None,
                level_upper_n: None,
            });
        }
        level += step;
    }
    // Tail. Candidate thresholds: the bin edges exceeded by the given shares of the cycles.
    let total = cum[0];
    let mut cand_k: Vec<usize> = TAIL_CANDIDATE_SHARES
        .iter()
        .filter_map(|&share| (0..=top).find(|&k| cum[k] <= share * total))
        .collect();
    cand_k.dedup();
    let Some(&bulk_k) = cand_k.first() else {
        return (out, None);
    };
    let values: Vec<f64> = (0..=top).map(|k| (k as f64 + 0.5) * bin_n).collect();
    let observed: Vec<f64> = (0..=top)
        .map(|k| d.observed.get(k).copied().unwrap_or(0.0))
        .collect();
    let cands: Vec<f64> = cand_k.iter().map(|&k| k as f64 * bin_n).collect();
    let Some(choice) = select_threshold(&values, &rates[..=top], &observed, &cands) else {
        return (out, None);
    };
    let chosen = choice.candidates[choice.chosen];
    let u = chosen.threshold;
    let ku = (u / bin_n).round() as usize;
    let (mut y, mut w) = (Vec::new(), Vec::new());
    for (k, &r) in rates.iter().enumerate().take(top + 1).skip(ku) {
        if r > 0.0 {
            y.push(values[k] - u);
            w.push(r);
        }
    }
    let Ok(fit) = fit_gpd(u, &y, Some(&w)) else {
        return (out, None);
    };
    let rate_u = cum[ku];
    let cov = gpd_covariance(&fit, &y, &w, chosen.excesses);
    let once = fit.level_once_in(rate_u, design_km);
    let bound = d.bound_n;
    let end = if once.is_finite() {
        once.min(bound)
    } else {
        bound
    };
    // Tabulate above the counted range only (below it the counted rows are the data).
    let start = (top + 1) as f64 * bin_n;
    if end > start {
        for i in 0..=8 {
            let level = start + (end - start) * i as f64 / 8.0;
            let n = fit.exceedances(level, rate_u, design_km);
            let band = cov.filter(|_| n > 0.0).map(|c| {
                let sd = fit.level_sd(&c, n, rate_u, design_km);
                (
                    (level - Z_CONFIDENCE * sd).max(u),
                    (level + Z_CONFIDENCE * sd).min(bound),
                )
            });
            out.push(ExceedancePoint {
                level_n: level,
                cycles_per_1000_km: n / design_km * 1000.0,
                cycles_design_life: n,
                basis: "tail_fit".into(),
                level_lower_n: band.map(|b| b.0),
                level_upper_n: band.map(|b| b.1),
            });
        }
    }
    let tail = TailFit {
        threshold_n: u,
        sigma_n: fit.sigma,
        xi: fit.xi,
        rate_per_km: rate_u,
        level_once_in_design_life_n: once,
        threshold_method: format!(
            "parameter stability: the lowest candidate (bin edges exceeded by 10 % … 0.02 % of the \
             cycles, at least {} observed excesses) whose shape ξ lies within max(1.96 SE, {}) of \
             the ξ at every higher candidate; weighted maximum likelihood (route-weighted rates)",
            crate::fatigue::pot::MIN_EXCESSES,
            crate::fatigue::pot::XI_TOLERANCE
        ),
        threshold_stable: choice.stable,
        bulk_upper_n: bulk_k as f64 * bin_n,
        candidates: choice
            .candidates
            .iter()
            .map(|c| {
                let k = (c.threshold / bin_n).round() as usize;
                TailCandidate {
                    threshold_n: c.threshold,
                    exceeded_pct: 100.0 * cum[k.min(top + 1)] / total,
                    excesses: c.excesses,
                    mean_excess_n: c.mean_excess,
                    xi: c.xi,
                    xi_se: c.xi_se.is_finite().then_some(c.xi_se),
                    sigma_star_n: c.sigma_star,
                }
            })
            .collect(),
        excesses: chosen.excesses,
        bound_n: bound,
        bound_basis: format!(
            "load of an aligned roller whose most loaded lamina reaches a Hertz pressure of \
             {:.0} MPa on the more stressed raceway (the ISO 76 stress of the static load rating \
             C0 of a roller bearing)",
            STATIC_RATING_STRESS_PA / 1e6
        ),
        tail_end_n: end,
        cycles_above_bound_design_life: if once.is_finite() && once <= bound {
            0.0
        } else {
            fit.exceedances(bound, rate_u, design_km)
        },
        endpoint_n: fit.endpoint().is_finite().then(|| fit.endpoint()),
        extrapolation_factor: design_km / d.simulated_km.max(f64::MIN_POSITIVE),
        confidence_pct: CONFIDENCE_PCT,
    };
    (out, Some(tail))
}

/// What every bearing's life needs from the route and its condition results.
struct RouteDamage<'a> {
    route: &'a RouteSpec,
    exp: &'a Expansion,
    results: &'a [ConditionResult],
    g: BearingGeometry,
    ratings: Ratings,
    km_mrev: f64,
    fractions: Vec<f64>,
    design_km: f64,
    simulated_km: f64,
    a1: f64,
    cu: f64,
    bound_n: f64,
    laminae: LaminaModel,
    /// With the oil given: per condition its viscosity ratio κ and per bearing its a_ISO.
    oil_a_iso: Option<Vec<(f64, Vec<f64>)>>,
    positions: Vec<i64>,
    /// Damage per km of every condition and bearing.
    dmg: Vec<Vec<CondDamage>>,
    /// The groups of two or more conditions equal up to the seed (condition indices).
    seed_groups: Vec<Vec<usize>>,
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
    let rd = RouteDamage::new(inputs, exp, results)?;
    let n_bearings = results.first().map_or(8, |x| x.bearings.len());
    let names = crate::dynamics::coupled::bearing_names();
    let bearings = (0..n_bearings)
        .map(|bi| rd.bearing_report(bi, names[bi].clone()))
        .collect::<crate::Result<Vec<_>>>()?;
    let worst_bearing = bearings
        .iter()
        .min_by(|a, b| a.l10_km.total_cmp(&b.l10_km))
        .map(|b| b.id.clone())
        .unwrap_or_default();
    let conditions = rd.condition_infos();
    let (design_km, annual, ratings) = (rd.design_km, r.service.annual_km, rd.ratings);
    let numerical_health = route_health(&conditions);
    let mut seeds: Vec<u64> = exp.conditions.iter().map(|c| c.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut report = Report {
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
        method: method_text(&BearingGeometry::from_spec(&inputs.bearing.value).profile),
        conditions,
        bearings,
        worst_bearing,
        numerical_health: Some(numerical_health),
        seeds_text: Vec::new(),
        verdicts: None,
        inputs: Some(signoff::inputs(inputs, exp, &ratings)),
        provenance: Some(signoff::provenance(inputs)),
        validity: None,
        timing: stats.timing(wall_time_s, threads, Vec::new()),
        coverage: None,
        content_digest: None,
    };
    report.seeds_text = report.seeds.iter().map(u64::to_string).collect();
    report.validity = Some(signoff::validity(&report, inputs));
    Ok(report)
}

impl<'a> RouteDamage<'a> {
    fn new(
        inputs: &'a RouteInputs,
        exp: &'a Expansion,
        results: &'a [ConditionResult],
    ) -> crate::Result<Self> {
        let r = &inputs.route.value;
        let g = BearingGeometry::from_spec(&inputs.bearing.value);
        let k = RatingConstants::default();
        let ratings = life::ratings(&g, &k);
        let rr = RacewayRatings::from_rating(ratings.c_n, &g, k.lambda_nu);
        let km_mrev = life::km_per_mrev(inputs.vehicle.value.wheelset.wheel_diameter_m);
        let laminae = life::LaminaModel::new(&g);
        let dmg = condition_damage(results, &g, &laminae, &rr, km_mrev);
        let cu = life::fatigue_load_limit(ratings.c0_n, g.pitch_diameter * 1e3);
        let oil_a_iso = match r.lubrication.as_ref().and_then(|l| Some((l, l.oil()?))) {
            Some((l, oil)) => Some(condition_a_iso(results, &dmg, &g, l, &oil, cu)?),
            None => None,
        };
        let seed_groups = seed_groups(&exp.conditions);
        Ok(RouteDamage {
            route: r,
            exp,
            results,
            km_mrev,
            fractions: exp.condition_fractions(),
            design_km: exp.design_life_km,
            simulated_km: results.iter().map(|x| x.window_km).sum(),
            a1: life::a1(r.reliability_pct, "reliability_pct")?,
            cu,
            bound_n: static_capacity_roller_load_n(&g, &laminae),
            positions: results
                .first()
                .map(|x| x.positions.clone())
                .unwrap_or_default(),
            g,
            ratings,
            laminae,
            oil_a_iso,
            dmg,
            seed_groups,
        })
    }

    /// Σ over conditions of (weight × `f` of bearing `bi`'s damage).
    fn weighted(&self, bi: usize, f: impl Fn(&CondDamage) -> f64) -> f64 {
        self.dmg
            .iter()
            .zip(&self.fractions)
            .map(|(d, w)| w * f(&d[bi]))
            .sum()
    }

    /// The largest peak roller load of a row over every condition, on the outer or the inner
    /// raceway.
    fn peak_row(&self, bi: usize, row: usize, inner: bool) -> f64 {
        self.results
            .iter()
            .map(|x| {
                if inner {
                    x.bearings[bi].peak_inner_n[row]
                } else {
                    x.bearings[bi].peak_outer_n[row]
                }
            })
            .fold(0.0, f64::max)
    }

    /// The larger peak Hertz pressure of a row's two raceways over every condition, MPa: the
    /// pressure of the most loaded lamina (riser-weighted), tilt included.
    fn stress(&self, bi: usize, row: usize) -> f64 {
        self.results
            .iter()
            .map(|x| {
                let [i, o] = x.bearings[bi]
                    .raceway
                    .peak_pressures_pa(&self.laminae, &self.g)[row];
                i.max(o)
            })
            .fold(0.0, f64::max)
            * 1e-6
    }

    fn bearing_report(&self, bi: usize, id: String) -> crate::Result<BearingReport> {
        let (r, exp, results) = (self.route, self.exp, self.results);
        let total = self.weighted(bi, |d| d.d);
        let l10_km = 1.0 / total;
        let rows_d: [f64; 2] = [0, 1].map(|row| self.weighted(bi, |d| d.d_rows[row]));
        let rf_total = self.weighted(bi, |d| d.d_rf);
        let mean_p = self.weighted(bi, |d| d.mean_p);
        let p_eq = mean_p.powf(0.3);
        let l10_iso = life::l10_mrev(self.ratings.c_n, p_eq) * self.km_mrev;
        let a_iso = self.a_iso(bi, p_eq, total)?;
        let p0_max = results
            .iter()
            .map(|x| x.bearings[bi].p0_max_n)
            .fold(0.0, f64::max);
        let rows: Vec<RowReport> = (0..2)
            .map(|row| self.row_report(bi, row, rows_d[row]))
            .collect();
        // Damage shares by segment and polygon state.
        let mut by_seg = vec![0.0; r.segments.len()];
        let mut by_node = vec![0.0; exp.nodes.len()];
        for c in &exp.contributions {
            let d = c.fraction * self.dmg[c.condition][bi].d;
            by_seg[c.segment] += d;
            by_node[c.node] += d;
        }
        let peak_outer = self.peak_row(bi, 0, false).max(self.peak_row(bi, 1, false));
        Ok(BearingReport {
            axle_box: bi as u32 + 1,
            side: if bi.is_multiple_of(2) {
                "left"
            } else {
                "right"
            }
            .into(),
            id,
            l10_km,
            l10_years: l10_km / r.service.annual_km,
            lnm_km: self.a1 * a_iso * l10_km,
            a_iso,
            l10_iso281_km: l10_iso,
            l10_rainflow_km: 1.0 / rf_total,
            p_eq_n: p_eq,
            static_safety_s0: life::static_safety(self.ratings.c0_n, p0_max),
            peak_outer_contact_load_n: peak_outer,
            peak_contact_stress_mpa: self.stress(bi, 0).max(self.stress(bi, 1)),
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
            contact_loss_damage_share_pct: Some(100.0 * self.contact_loss_damage(bi) / total),
            convergence: Convergence {
                half_window_spread_pct: 100.0 * self.half_window_spread(bi) / total,
                seed_spread_pct: 100.0 * self.seed_spread(bi) / total,
                l10_seed_interval: self.seed_interval(bi, total),
            },
        })
    }

    /// A row's life, peaks, load by raceway position and exceedance with its tail fit.
    fn row_report(&self, bi: usize, row: usize, damage_per_km: f64) -> RowReport {
        let results = self.results;
        let mut rates: Vec<f64> = Vec::new();
        let mut observed: Vec<f64> = Vec::new();
        let mut bin = super::condition::PEAK_BIN_N;
        for (res, f) in results.iter().zip(&self.fractions) {
            let h = &res.bearings[bi].peaks[row];
            bin = h.bin_n;
            if h.counts.len() > rates.len() {
                rates.resize(h.counts.len(), 0.0);
                observed.resize(h.counts.len(), 0.0);
            }
            for ((a, o), c) in rates.iter_mut().zip(observed.iter_mut()).zip(&h.counts) {
                *a += f * c / res.window_km;
                *o += c;
            }
        }
        let (exceedance, tail_fit) = exceedance(&RowPeaks {
            rates: &rates,
            observed: &observed,
            bin_n: bin,
            design_km: self.design_km,
            simulated_km: self.simulated_km,
            bound_n: self.bound_n,
        });
        RowReport {
            row: row as u32 + 1,
            l10_km: 1.0 / damage_per_km,
            peak_outer_contact_load_n: self.peak_row(bi, row, false),
            peak_contact_stress_mpa: self.stress(bi, row),
            max_outer_contact_load_by_position: self
                .positions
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
    }

    /// Weighted damage per km of the conditions in which a wheel leaves the rail.
    fn contact_loss_damage(&self, bi: usize) -> f64 {
        self.dmg
            .iter()
            .zip(&self.fractions)
            .zip(self.results.iter())
            .filter(|(_, res)| {
                wheel_rail_info(&res.wheels).is_some_and(|w| w.max_contact_loss_pct > 0.0)
            })
            .map(|((d, f), _)| f * d[bi].d)
            .sum()
    }

    /// Damage-weighted spread between the two halves of every condition's window.
    fn half_window_spread(&self, bi: usize) -> f64 {
        let mut half = 0.0;
        for (d, f) in self.dmg.iter().zip(&self.fractions) {
            let x = &d[bi];
            if x.d > 0.0 {
                half += f * x.d * (x.d_halves[0] - x.d_halves[1]).abs() / x.d;
            }
        }
        half
    }

    /// Damage-weighted spread between the seeds of each group of conditions equal up to the
    /// seed.
    fn seed_spread(&self, bi: usize) -> f64 {
        let (dmg, fractions) = (&self.dmg, &self.fractions);
        let mut seed_spread = 0.0;
        for members in &self.seed_groups {
            let ds: Vec<f64> = members.iter().map(|&j| dmg[j][bi].d).collect();
            let fsum: f64 = members.iter().map(|&j| fractions[j]).sum();
            let mean = ds.iter().sum::<f64>() / ds.len() as f64;
            let spread = (ds.iter().copied().fold(f64::MIN, f64::max)
                - ds.iter().copied().fold(f64::MAX, f64::min))
                / mean;
            seed_spread += fsum * mean * spread;
        }
        seed_spread
    }

    /// The 95 % seed-to-seed interval of bearing `bi`'s L10 around the route damage `total`
    /// ([`SeedInterval`]); None without a condition run at two or more seeds.
    fn seed_interval(&self, bi: usize, total: f64) -> Option<SeedInterval> {
        let groups = self.seed_groups.iter().map(|members| {
            members
                .iter()
                .map(|&j| (self.fractions[j], self.dmg[j][bi].d))
                .collect()
        });
        damage_interval(groups, total, SEED_CONFIDENCE_PCT)
    }

    /// The bearing's a_ISO: 1 without lubrication; with κ given, at the route's P_eq; with the
    /// oil, the damage-weighted combination of the conditions' own values (Palmgren–Miner:
    /// L_nm = a1 / Σ f_i d_i / a_ISO,i, so a_ISO = (Σ f_i d_i) / Σ f_i d_i / a_ISO,i).
    fn a_iso(&self, bi: usize, p_eq: f64, total_damage: f64) -> crate::Result<f64> {
        let Some(l) = &self.route.lubrication else {
            return Ok(1.0);
        };
        if let Some(per) = &self.oil_a_iso {
            let modified: f64 = self
                .dmg
                .iter()
                .zip(&self.fractions)
                .zip(per)
                .map(|((d, f), (_, a))| f * d[bi].d / a[bi])
                .sum();
            return Ok(total_damage / modified);
        }
        let kappa = l.kappa.unwrap_or(f64::NAN);
        life::a_iso(kappa, contamination(l, &self.g) * self.cu / p_eq)
    }

    /// One entry per unique condition.
    fn condition_infos(&self) -> Vec<ConditionInfo> {
        let (r, exp, results, dmg) = (self.route, self.exp, self.results, &self.dmg);
        let (fractions, design_km) = (&self.fractions, self.design_km);
        // The contributions grouped by condition once (a filter per condition would be
        // quadratic in the number of conditions).
        let mut by_condition: Vec<Vec<&crate::route::expand::Contribution>> =
            vec![Vec::new(); exp.conditions.len()];
        for x in &exp.contributions {
            by_condition[x.condition].push(x);
        }
        exp.conditions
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
                    kappa: self.oil_a_iso.as_ref().map(|v| v[i].0),
                    a_iso: self.oil_a_iso.as_ref().map(|v| {
                        // The value of the bearing this condition damages most.
                        let k = (0..dmg[i].len())
                            .max_by(|&a, &b| dmg[i][a].d.total_cmp(&dmg[i][b].d))
                            .unwrap_or(0);
                        v[i].1[k]
                    }),
                    wheel_rail: wheel_rail_info(&results[i].wheels),
                    numerical_health: Some(results[i].numerical_health.clone()),
                    validity_flags: condition_flags(&results[i]),
                }
            })
            .collect()
    }
}

/// The contamination factor of a lubrication: `ec`, or the guide value of its level.
fn contamination(l: &crate::config::route::LubricationSpec, g: &BearingGeometry) -> f64 {
    match (l.ec, l.contamination) {
        (Some(e), _) => e,
        (None, Some(c)) => life::lubrication::contamination_factor(c, g.pitch_diameter * 1e3),
        (None, None) => f64::NAN,
    }
}

/// Per condition, the oil's viscosity ratio at the condition's inner-ring speed and every
/// bearing's a_ISO at the condition's own equivalent load (ISO 281:2007, docs/references.md
/// §29).
fn condition_a_iso(
    results: &[ConditionResult],
    dmg: &[Vec<CondDamage>],
    g: &BearingGeometry,
    l: &crate::config::route::LubricationSpec,
    oil: &crate::config::route::Oil,
    cu: f64,
) -> crate::Result<Vec<(f64, Vec<f64>)>> {
    use life::lubrication::{rated_viscosity, viscosity_at};
    let d_pw_mm = g.pitch_diameter * 1e3;
    let nu = viscosity_at(oil.nu40_mm2_s, oil.nu100_mm2_s, oil.temperature_c);
    let ec = contamination(l, g);
    results
        .iter()
        .zip(dmg)
        .map(|(res, d)| {
            let n_rpm = 60.0 * res.inner_revolutions / res.window_s;
            let kappa = nu / rated_viscosity(n_rpm, d_pw_mm);
            let a = d
                .iter()
                .map(|b| life::a_iso(kappa, ec * cu / b.mean_p.powf(0.3)))
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|_| {
                    crate::Error::Input(vec![crate::error::InputError::new(format!(
                        "κ = {} at {:.0} r/min (ν = {} mm²/s at {} °C) is below 0.1, \
                         outside ISO 281's a_ISO range",
                        crate::render::num(kappa),
                        n_rpm,
                        crate::render::num(nu),
                        oil.temperature_c
                    ))
                    .field("lubrication.temperature_c")])
                })?;
            Ok((kappa, a))
        })
        .collect()
}

/// Damage per km of every condition and bearing.
fn condition_damage(
    results: &[ConditionResult],
    g: &BearingGeometry,
    laminae: &life::LaminaModel,
    rr: &RacewayRatings,
    km_mrev: f64,
) -> Vec<Vec<CondDamage>> {
    // The rainflow figure works with whole rollers: it keeps the λν allowance for edge
    // stresses that only the laminae may divide out.
    let q_ce_whole_roller = rr.q_ce_n * RatingConstants::default().lambda_nu;
    results
        .iter()
        .map(|res| {
            let n_ref = 1e6 * g.z as f64 * res.cage_to_inner_ratio;
            res.bearings
                .iter()
                .map(|b| {
                    let life = b.raceway.life(laminae, rr);
                    let per_km = |mrev: f64| 1.0 / (mrev * km_mrev);
                    let h0 = b.raceway_halves[0].life(laminae, rr).l10_mrev;
                    let h1 = b.raceway_halves[1].life(laminae, rr).l10_mrev;
                    let rf: f64 = b
                        .rainflow_damage_sum
                        .iter()
                        .map(|s| s / (n_ref * q_ce_whole_roller.powi(4)))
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
        .collect()
}

/// The extremes of a condition's eight wheels (None when the result has no wheel data).
/// The validity flags of one condition's result (see [`ConditionInfo::validity_flags`]).
fn condition_flags(res: &crate::route::condition::ConditionResult) -> Vec<String> {
    let mut f = Vec::new();
    if wheel_rail_info(&res.wheels).is_some_and(|w| w.max_contact_loss_pct > 0.0) {
        f.push(crate::report::model::FLAG_WHEEL_CONTACT_LOSS.to_string());
    }
    if !res.numerical_health.healthy {
        f.push(crate::report::model::FLAG_NUMERICALLY_UNHEALTHY.to_string());
    }
    f
}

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

#[cfg(test)]
mod tail_tests {
    use super::*;

    /// Peak histogram like the reference route's: a bulk of cycles below 10 kN and a heavy
    /// (ξ = 0.2) tail above, 50 N bins up to 150 kN (where one cycle in the record is expected
    /// above); observed counts from a 20 km record.
    fn peaks(xi: f64) -> (Vec<f64>, Vec<f64>) {
        let bin = 50.0;
        let (sigma, u0) = (2700.0, 10_000.0);
        let simulated_km = 20.0;
        let mut observed = Vec::new();
        for k in 0..3000 {
            let x = (k as f64 + 0.5) * bin;
            let n = if x < u0 {
                4000.0
            } else {
                // Cycles in the bin from the GPD survival above u0 (200 000 cycles above it).
                let s = |x: f64| (1.0 + xi * (x - u0) / sigma).max(0.0).powf(-1.0 / xi);
                200_000.0 * (s(x - 0.5 * bin) - s(x + 0.5 * bin))
            };
            observed.push(n);
        }
        let rates = observed.iter().map(|c| c / simulated_km).collect();
        (rates, observed)
    }

    fn run(xi: f64, bound_n: f64) -> (Vec<ExceedancePoint>, TailFit) {
        let (rates, observed) = peaks(xi);
        let (t, fit) = exceedance(&RowPeaks {
            rates: &rates,
            observed: &observed,
            bin_n: 50.0,
            design_km: 2.4e6,
            simulated_km: 20.0,
            bound_n,
        });
        (t, fit.expect("a tail"))
    }

    #[test]
    fn the_tail_never_exceeds_the_bound_and_starts_above_the_counted_range() {
        let bound = 300_000.0;
        let (table, fit) = run(0.2, bound);
        let counted_max = table
            .iter()
            .filter(|p| p.basis == "counted")
            .map(|p| p.level_n)
            .fold(0.0, f64::max);
        let tail: Vec<_> = table.iter().filter(|p| p.basis == "tail_fit").collect();
        assert!(!tail.is_empty(), "{fit:?}");
        for p in &tail {
            assert!(p.level_n <= bound && p.level_n > counted_max, "{p:?}");
            let up = p
                .level_upper_n
                .unwrap_or_else(|| panic!("no band: {p:?} {:?}", fit.candidates));
            assert!(up <= bound, "{p:?}");
            assert!(p.level_lower_n.unwrap() <= p.level_n, "{p:?}");
        }
        // A heavy tail fitted on 20 km reaches past the bound in 2.4e6 km: capped there, and the
        // cycles the fit would put above it are reported.
        assert!(fit.level_once_in_design_life_n > bound);
        assert_eq!(fit.tail_end_n, bound);
        assert!(fit.cycles_above_bound_design_life > 1.0);
        // The threshold lies above the bulk (the level exceeded by 10 % of the cycles) and is
        // the candidate the stability diagnostic chose.
        assert!(fit.threshold_n >= fit.bulk_upper_n, "{fit:?}");
        assert!(fit.threshold_n >= 10_000.0, "{fit:?}");
        assert!(fit.threshold_stable, "{:?}", fit.candidates);
        assert!((fit.xi - 0.2).abs() < 0.1, "{fit:?}");
        assert!(fit
            .candidates
            .iter()
            .any(|c| c.threshold_n == fit.threshold_n));
        assert!(fit.extrapolation_factor > 1e5);
    }

    #[test]
    fn a_bounded_tail_ends_at_its_once_in_the_design_life_level() {
        let (table, fit) = run(-0.3, 1e9);
        assert!(fit.xi < 0.0, "{fit:?}");
        assert_eq!(fit.cycles_above_bound_design_life, 0.0);
        let end = fit.endpoint_n.unwrap();
        for p in table.iter().filter(|p| p.basis == "tail_fit") {
            assert!(p.level_n <= fit.level_once_in_design_life_n + 1e-6);
            assert!(p.level_n <= end);
        }
    }

    #[test]
    fn the_static_capacity_bound_is_the_4000_mpa_roller_load() {
        let spec = crate::config::load::<crate::config::BearingSpec>("bearing", "tbu-130x240x160")
            .unwrap()
            .value;
        let mut g = BearingGeometry::from_spec(&spec);
        // A straight roller without stress risers: the even line load, whose p0 ∝ √Q gives
        // the bound in closed form (to the bisection's 1e-9).
        g.profile = crate::config::RollerProfileSpec {
            shape: crate::config::ProfileShape::Straight,
            stress_risers: false,
            ..Default::default()
        };
        let straight = static_capacity_roller_load_n(&g, &LaminaModel::new(&g));
        let q_ref = 1e4;
        let closed = [Raceway::Inner, Raceway::Outer]
            .into_iter()
            .map(|r| q_ref * (STATIC_RATING_STRESS_PA / g.line_contact_stress(q_ref, r).p0).powi(2))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (straight / closed - 1.0).abs() < 1e-8,
            "{straight} {closed}"
        );
        // The shipped crowned roller: at the bound, the most loaded lamina of the exact lamina
        // law (not the dynamics' table) is at 4000 MPa, to the table's fit error (2e-5 in
        // approach, so 1e-4 in pressure is generous).
        g.profile = spec.roller_profile.unwrap_or_default();
        let laminae = LaminaModel::new(&g);
        let q = static_capacity_roller_load_n(&g, &laminae);
        let l = &laminae.laminae;
        let mut loads = vec![0.0; l.n()];
        l.loads(l.approach_for_load(q, 0.0), 0.0, &mut loads);
        let q_k = loads
            .iter()
            .zip(&l.riser)
            .map(|(q, f)| q * f)
            .fold(0.0, f64::max);
        let p = |r| g.lamina_contact_stress(q_k, l.n(), r).p0;
        let worst = p(Raceway::Inner).max(p(Raceway::Outer));
        assert!(
            (worst / STATIC_RATING_STRESS_PA - 1.0).abs() < 1e-4,
            "{worst}"
        );
        // The crown concentrates the load: a lower bound than the even line load's, still far
        // above the largest simulated roller load of the reference route (about 20 kN).
        assert!(q < straight && q > 60e3, "{q} vs {straight}");
    }
}

#[cfg(test)]
mod seed_interval_tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn interval_of_two_groups_is_the_hand_value() {
        // Group A: d = 1 and 3 at f = 0.25 each (s² = 2, Σf² s² = 0.25); group B: d = 2 and 2
        // (s² = 0). D = 2, Var(D) = 0.25, ν = 0.25² / (0.25² / 1) = 1, t(0.975; 1) = 12.7062.
        let groups = vec![
            vec![(0.25, 1.0), (0.25, 3.0)],
            vec![(0.25, 2.0), (0.25, 2.0)],
        ];
        let i = damage_interval(groups.into_iter(), 2.0, 95.0).unwrap();
        assert!((i.degrees_of_freedom - 1.0).abs() < 1e-12);
        let h = 12.706_204_736_174_7 * 0.5;
        assert!((i.l10_low_km - 1.0 / (2.0 + h)).abs() < 1e-9, "{i:?}");
        assert_eq!(i.l10_high_km, None);
        assert!((i.half_width_pct - 100.0 * h / 2.0).abs() < 1e-7);
        // Equal seeds everywhere: no spread, ν the pooled count.
        let flat = vec![vec![(0.5, 2.0), (0.5, 2.0)]; 3];
        let i = damage_interval(flat.into_iter(), 2.0, 95.0).unwrap();
        assert_eq!((i.half_width_pct, i.degrees_of_freedom), (0.0, 3.0));
        assert_eq!(i.l10_high_km, Some(0.5));
        assert!(damage_interval(std::iter::empty(), 1.0, 95.0).is_none());
    }

    /// Coverage against the definition: 40 conditions of 2 seeds whose damages are normal
    /// about known means with standard deviations spread over a factor of 10 (as conditions
    /// with and without contact loss differ). The interval must hold the true D in about 95 %
    /// of 4000 seeded trials (binomial standard error 0.34 %). Welch–Satterthwaite's ν from
    /// one degree of freedom per condition is low, so the interval errs wide: measured
    /// 97.05 %. Accepted: 94–98.5 %; forgetting the 1/k of the members' variance would give
    /// about 99.4 %, a t of the wrong tail about 90 %.
    #[test]
    fn interval_covers_the_true_damage_95_percent_of_the_time() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
        let mut normal = || {
            let (u1, u2): (f64, f64) = (rng.random(), rng.random());
            (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        let n = 40;
        let f = 1.0 / (2 * n) as f64;
        let mean = |c: usize| 1.0 + 0.05 * c as f64;
        let sd = |c: usize| 0.02 * 10f64.powf(c as f64 / (n - 1) as f64);
        let true_d: f64 = (0..n).map(|c| 2.0 * f * mean(c)).sum();
        let trials = 4000;
        let mut covered = 0;
        for _ in 0..trials {
            let groups: Vec<Vec<(f64, f64)>> = (0..n)
                .map(|c| (0..2).map(|_| (f, mean(c) + sd(c) * normal())).collect())
                .collect();
            let total: f64 = groups.iter().flatten().map(|(f, d)| f * d).sum();
            let i = damage_interval(groups.into_iter(), total, 95.0).unwrap();
            let h = i.half_width_pct / 100.0 * total;
            covered += usize::from((total - true_d).abs() <= h);
        }
        let coverage = covered as f64 / trials as f64;
        assert!((0.94..=0.985).contains(&coverage), "coverage {coverage}");
    }
}
