//! A complete report with known values (all eight bearings, two rows each, exceedance tables),
//! for the rule-check tests (`tests/cli_check.rs`) and the fuzz targets (the `fuzzing` module): one
//! builder, so the fixture the tests assert on and the report the fuzzers evaluate rules against
//! cannot drift apart.
//!
//! Worst bearing per metric: l10 → axlebox2_right (index 3), p_eq → axlebox4_right (7), peaks →
//! axlebox3_right (5), S0 → axlebox1_right (1). Exceedance per 1000 km is exactly
//! N(level) = 1e6 · 10^(−level_kN/4) on row 1 (half on row 2), levels 1–20 kN, so log-linear
//! interpolation between table rows is exact.

use super::model::*;

/// Exceedance of the fixture: N(level) = 1e6 · 10^(−level_kn/4) per 1000 km, levels 1–20 kN,
/// exactly log-linear so that interpolation is exact; the design life is 2400 × 1000 km.
fn exceedance_table(scale: f64) -> Vec<ExceedancePoint> {
    (1..=20)
        .map(|k| {
            let per = scale * 1e6 * 10f64.powf(-(k as f64) / 4.0);
            ExceedancePoint {
                level_n: k as f64 * 1000.0,
                cycles_per_1000_km: per,
                cycles_design_life: per * 2400.0,
                basis: if k < 15 { "counted" } else { "tail_fit" }.into(),
                level_lower_n: None,
                level_upper_n: None,
            }
        })
        .collect()
}

/// The eight bearing ids, in report order.
pub const IDS: [&str; 8] = [
    "axlebox1_left",
    "axlebox1_right",
    "axlebox2_left",
    "axlebox2_right",
    "axlebox3_left",
    "axlebox3_right",
    "axlebox4_left",
    "axlebox4_right",
];
const L10_KM: [f64; 8] = [5.0e6, 4.8e6, 4.6e6, 3.0e6, 4.4e6, 4.2e6, 4.0e6, 3.8e6];
const S0: [f64; 8] = [9.0, 6.5, 8.0, 7.5, 8.5, 7.0, 8.8, 9.2];

fn bearing(k: usize) -> BearingReport {
    let l10 = L10_KM[k];
    let peak_n = if k == 5 {
        12_000.0
    } else {
        9_000.0 + 100.0 * k as f64
    };
    let stress = if k == 5 {
        1100.0
    } else {
        800.0 + 10.0 * k as f64
    };
    // Row 1 carries a little more than row 2: its life is shorter, its peaks higher.
    let row = |n: u32| RowReport {
        row: n,
        l10_km: if n == 1 { 1.5 * l10 } else { 2.5 * l10 },
        peak_outer_contact_load_n: if n == 1 { peak_n } else { peak_n - 500.0 },
        peak_contact_stress_mpa: if n == 1 { stress } else { stress - 20.0 },
        max_outer_contact_load_by_position: (-8..=8)
            .map(|p| PositionLoad {
                position: p,
                value_n: peak_n * (1.0 - 0.05 * (p as f64).abs()),
            })
            .collect(),
        exceedance: exceedance_table(if n == 1 { 1.0 } else { 0.5 }),
        tail_fit: None,
    };
    BearingReport {
        id: IDS[k].into(),
        axle_box: (k / 2 + 1) as u32,
        side: if k.is_multiple_of(2) { "left" } else { "right" }.into(),
        l10_km: l10,
        l10_years: l10 / 500_000.0,
        lnm_km: 1.5 * l10,
        a_iso: 1.5,
        l10_iso281_km: 1.1 * l10,
        l10_rainflow_km: 0.9 * l10,
        p_eq_n: 50_000.0 + 1000.0 * k as f64,
        static_safety_s0: S0[k],
        peak_outer_contact_load_n: peak_n,
        peak_contact_stress_mpa: stress,
        damage_per_reprofiling_cycle: 200_000.0 / l10,
        rows: vec![row(1), row(2)],
        damage_by_segment: vec![DamageShare {
            name: "plain".into(),
            share: 1.0,
        }],
        damage_by_polygon_state: vec![DamageShare {
            name: "0".into(),
            share: 1.0,
        }],
        contact_loss_damage_share_pct: Some(0.0),
        convergence: Convergence {
            half_window_spread_pct: 3.0,
            seed_spread_pct: 0.0,
            l10_seed_interval: None,
        },
    }
}

/// The fixture report (see the module documentation).
pub fn sample_report() -> Report {
    Report {
        schema_version: SCHEMA_VERSION,
        tool: ToolInfo {
            name: "axlelife".into(),
            version: "test".into(),
            model_revision: 1,
        },
        route: RouteInfo {
            name: "fixture-route".into(),
            description: "axlelife::report::fixture::sample_report".into(),
            length_km: 500.0,
            annual_km: 500_000.0,
            design_life_km: 2_400_000.0,
            design_life_years: 4.8,
            reprofiling_interval_km: 200_000.0,
        },
        input_digest: "0".repeat(64),
        seeds: vec![1],
        reliability_pct: 90.0,
        vehicle: "crh-paper".into(),
        bearing: "tbu-130x240x160".into(),
        track: "crts2-slab".into(),
        method: "raceway".into(),
        conditions: vec![ConditionInfo {
            id: "c0".into(),
            segment: "plain".into(),
            load_state: "full".into(),
            polygon_state: 0,
            polygon_mileage_km: 0.0,
            polygon_amplitude_mm: 0.003,
            payload_kg: 0.0,
            curve_radius_m: None,
            dipped_joint_spacing_m: None,
            max_damage_per_km: 1e-9,
            kappa: None,
            a_iso: None,
            // ΔQ/Q = (62 − 20)/62; no contact loss.
            wheel_rail: Some(WheelRailInfo {
                min_normal_force_n: 20_000.0,
                max_normal_force_n: 150_000.0,
                mean_normal_force_n: 62_000.0,
                max_unloading_ratio: 42.0 / 62.0,
                max_dynamic_factor: 150.0 / 62.0,
                max_contact_loss_pct: 0.0,
                worst_wheel: "wheel1_left".into(),
            }),
            seed: 1,
            speed_kmh: 300.0,
            weight_km: 2_400_000.0,
            simulated_s: 1.0,
            numerical_health: None,
            validity_flags: vec![],
        }],
        bearings: (0..8).map(bearing).collect(),
        worst_bearing: "axlebox2_right".into(),
        numerical_health: None,
        seeds_text: vec!["1".into()],
        verdicts: None,
        inputs: None,
        provenance: None,
        validity: None,
        timing: Timing {
            wall_time_s: 1.0,
            simulated_s: 1.0,
            threads: 1,
            corrupt_cache_entries: Vec::new(),
            conditions_simulated: 1,
            conditions_from_cache: 0,
            command_line: Vec::new(),
        },
        coverage: None,
        content_digest: None,
    }
}
