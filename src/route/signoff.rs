//! The sign-off sections of a report that need the route inputs: the inputs the life was
//! computed from, the provenance and the validity / convergence notes. Deterministic (no paths
//! of the invocation, no clock); rendered by `report::signoff`.

use super::expand::Expansion;
use super::RouteInputs;
use crate::config::Source;
use crate::life::Ratings;
use crate::report::signoff::{contact_loss_summary, life_methods_text, CONVERGENCE_LIMIT_PCT};
use crate::report::*;

fn source_name(s: &Source) -> (String, bool) {
    match s {
        Source::Builtin { name, .. } => (name.clone(), true),
        Source::File { path } => (
            path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into(),
            ),
            false,
        ),
    }
}

/// The inputs of a route as the model used them.
pub fn inputs(inputs: &RouteInputs, exp: &Expansion, ratings: &Ratings) -> Inputs {
    let r = &inputs.route.value;
    let b = &inputs.bearing.value;
    let v = &inputs.vehicle.value;
    let src = |x: crate::life::RatingSource| {
        serde_json::to_value(x)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_else(|| format!("{x:?}"))
    };
    Inputs {
        segments: r
            .segments
            .iter()
            .map(|s| {
                let irr = &s.irregularity;
                let irregularity = match (&irr.measured_file, &irr.spectrum) {
                    (Some(f), _) => format!("measured file {f}"),
                    (None, Some(sp)) if irr.scale != 1.0 => format!("{sp} × {}", irr.scale),
                    (None, Some(sp)) => sp.clone(),
                    (None, None) => "none".into(),
                };
                SegmentInput {
                    name: s.name.clone(),
                    length_km: s.length_km,
                    speed_kmh: s.speed_kmh,
                    curve_radius_m: s.curve_radius_m,
                    cant_mm: s.cant_mm,
                    irregularity,
                    dipped_joints_per_km: s
                        .defects
                        .as_ref()
                        .map_or(0.0, |d| d.dipped_joints_per_km),
                }
            })
            .collect(),
        load_states: r
            .load_states
            .iter()
            .map(|l| LoadStateInput {
                name: l.name.clone(),
                payload_kg: l.payload_kg,
                share: l.share,
            })
            .collect(),
        polygon_states: exp
            .nodes
            .iter()
            .map(|n| PolygonStateInput {
                mileage_km: n.mileage_km,
                weight: n.weight,
                max_amplitude_mm: n.amplitude_mm(),
            })
            .collect(),
        polygon_growth: serde_json::to_value(&r.wheels.polygon).unwrap_or_default(),
        bearing: BearingInput {
            name: b.name.clone(),
            c_n: ratings.c_n,
            c_source: src(ratings.c_source),
            c0_n: ratings.c0_n,
            c0_source: src(ratings.c0_source),
            rollers_per_row: b.rollers_per_row,
            pitch_diameter_mm: b.pitch_diameter_mm,
            roller_mean_diameter_mm: b.roller_mean_diameter_mm,
            roller_effective_length_mm: b.roller_effective_length_mm,
            contact_angle_outer_deg: b.contact_angle_outer_deg,
            radial_clearance_um: b.operating_clearance_um(),
            clearance_from_mounting: b.clearance_from_mounting().map(|c| ClearanceDerivation {
                unmounted_um: c.unmounted_um,
                journal_fit_um: c.journal_fit_um,
                housing_fit_um: c.housing_fit_um,
                thermal_um: c.thermal_um,
                operating_um: c.operating_um,
            }),
        },
        vehicle: VehicleInput {
            name: v.name.clone(),
            car_body_mass_kg: v.car_body.mass_kg,
            bogie_frame_mass_kg: v.bogie_frame.mass_kg,
            wheelset_mass_kg: v.wheelset.mass_kg,
            wheel_diameter_m: v.wheelset.wheel_diameter_m,
        },
        track: r.track.clone(),
        lubrication: r.lubrication.as_ref().map(r_lubrication),
        simulation: SimulationInput {
            window_s: r.simulation.window_s,
            settle_s: r.simulation.settle_s,
            output_rate_hz: r.simulation.output_rate_hz,
            seeds_per_condition: r.simulation.seeds_per_condition,
        },
    }
}

/// Tool, model revision, the command (route by name) and every input file's digest.
pub fn provenance(inputs: &RouteInputs) -> Provenance {
    let (route, _) = source_name(&inputs.route.source);
    let sha = |t: &str| crate::provenance::sha256_hex(t.as_bytes());
    let mut input_files = Vec::new();
    for (kind, l) in [
        ("route", &inputs.route.source),
        ("vehicle", &inputs.vehicle.source),
        ("bearing", &inputs.bearing.source),
        ("track", &inputs.track.source),
    ] {
        let (name, builtin) = source_name(l);
        let text = match kind {
            "route" => &inputs.route.text,
            "vehicle" => &inputs.vehicle.text,
            "bearing" => &inputs.bearing.text,
            _ => &inputs.track.text,
        };
        input_files.push(InputFile {
            kind: kind.into(),
            name,
            builtin,
            sha256: sha(text),
        });
    }
    for (s, f) in inputs
        .route
        .value
        .segments
        .iter()
        .zip(&inputs.segment_files)
    {
        if let Some(f) = f {
            input_files.push(InputFile {
                kind: format!("segment {}", s.name),
                name: f.path.file_name().map_or_else(
                    || f.path.display().to_string(),
                    |n| n.to_string_lossy().into(),
                ),
                builtin: false,
                sha256: f.sha256.clone(),
            });
        }
    }
    if let Some(m) = &inputs.measured_wheels {
        input_files.push(InputFile {
            kind: "measured wheels".into(),
            name: m.path.file_name().map_or_else(
                || m.path.display().to_string(),
                |n| n.to_string_lossy().into(),
            ),
            builtin: false,
            sha256: m.sha256.clone(),
        });
    }
    Provenance {
        tool: "axlelife".into(),
        version: crate::provenance::TOOL_VERSION.into(),
        model_revision: crate::provenance::MODEL_REVISION,
        command: format!("axlelife run {route}"),
        input_files,
    }
}

/// The route's lubrication as the report records it.
fn r_lubrication(l: &crate::config::route::LubricationSpec) -> LubricationInput {
    LubricationInput {
        kappa: l.kappa,
        ec: l.ec,
        nu40_mm2_s: l.nu40_mm2_s,
        nu100_mm2_s: l.nu100_mm2_s,
        temperature_c: l.temperature_c,
        contamination: l.contamination.map(|c| c.name().to_string()),
    }
}

/// Validity notes (a_ISO, the three life methods, seeds) and the convergence verdict.
pub fn validity(r: &Report, inputs: &RouteInputs) -> Validity {
    let spec = &inputs.route.value;
    let seeds = spec.simulation.seeds_per_condition;
    let mut notes = Vec::new();
    notes.push(ValidityNote {
        topic: "a_iso".into(),
        text: match &spec.lubrication {
            None => "a_ISO = 1: the route gives no lubrication (κ, e_C), so L_nm = a1 · L10 \
                     without the ISO 281 life modification for lubrication and contamination \
                     (which can change the life by an order of magnitude either way). Add \
                     `lubrication: {kappa, ec}` to the route to apply it."
                .into(),
            Some(l) if l.oil().is_some() => format!(
                "a_ISO per condition from the route's lubrication ({}): κ = ν/ν₁ with the oil's \
                 viscosity at the operating temperature (Ubbelohde–Walther) and ISO 281's rated \
                 viscosity at the condition's speed, with the fatigue load limit C_u and each \
                 bearing's equivalent load in the condition; combined over the route by \
                 Palmgren–Miner (`conditions[].kappa`, `conditions[].a_iso`).",
                r_lubrication(l).describe()
            ),
            Some(l) => format!(
                "a_ISO from the route's lubrication: {} with the fatigue load limit C_u and each \
                 bearing's P_eq (ISO 281 Annex).",
                r_lubrication(l).describe()
            ),
        },
    });
    notes.push(ValidityNote {
        topic: "life_methods".into(),
        text: life_methods_text(r),
    });
    if let Some(m) = &inputs.measured_wheels {
        // The file name only: the path depends on where the command ran.
        let name = m.path.file_name().map_or_else(
            || m.path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        notes.push(ValidityNote {
            topic: "measured_wheels".into(),
            text: if m.grow {
                format!(
                    "The polygon states grow from the measured wheels of {} ({} km since \
                     reprofiling when measured) by the growth law in `polygon_growth`; their \
                     mileage counts from the measurement.",
                    name, m.km_since_reprofiling
                )
            } else {
                format!(
                    "The wheels are the measured state of {}, each wheel with its own orders \
                     1–{} (one polygon state): the life as if the wheels stayed as measured. \
                     The growth law in `polygon_growth` is not used here; `axlelife plan \
                     --from-measured` grows the measured state with it.",
                    name,
                    crate::excitation::measured_wheel::DYNAMICS_MAX_ORDER
                )
            },
        });
    }
    for w in super::warnings(inputs) {
        notes.push(ValidityNote {
            topic: w.topic.into(),
            text: w.text,
        });
    }
    if seeds <= 1 {
        notes.push(ValidityNote {
            topic: "single_seed".into(),
            text: "One irregularity sample (seed) per condition: how much the life varies between \
                   samples of the same track quality is not estimated (`seed_spread_pct` 0 means \
                   not measured, not converged). Set `simulation.seeds_per_condition` ≥ 2."
                .into(),
        });
    }
    let contact_loss = contact_loss_summary(r);
    if let Some(c) = &contact_loss {
        if c.flagged_conditions > 0 {
            notes.push(ValidityNote {
                topic: "wheel_contact_loss".into(),
                text: format!(
                    "A wheel leaves the rail in {} of {} conditions ({:.1} % of the design distance; some wheel is off the rail for {:.2} % of all running). Those conditions are flagged `wheel_contact_loss`: their bearing loads include the impacts of landing wheels, which the model computes with a one-sided Hertz contact, rigid wheels and the rollers' contact damping, none of them validated against measured impact loads. Up to {:.1} % of a bearing's damage ({}) comes from them; the lives are only as good as those impacts. Check the flagged conditions against measured axle-box loads, or shorten the reprofiling interval until no wheel leaves the rail.",
                    c.flagged_conditions,
                    c.conditions,
                    c.design_distance_share_pct,
                    c.running_share_pct,
                    c.max_bearing_damage_share_pct,
                    c.max_bearing_damage_share_bearing,
                ),
            });
        }
    }
    let worst_half = r.bearings.iter().max_by(|a, b| {
        a.convergence
            .half_window_spread_pct
            .total_cmp(&b.convergence.half_window_spread_pct)
    });
    let (max_half, half_id) = worst_half.map_or((0.0, String::new()), |b| {
        (b.convergence.half_window_spread_pct, b.id.clone())
    });
    let max_seed = (seeds > 1).then(|| {
        r.bearings
            .iter()
            .map(|b| b.convergence.seed_spread_pct)
            .fold(0.0, f64::max)
    });
    let max_interval = r
        .bearings
        .iter()
        .filter_map(|b| b.convergence.l10_seed_interval.as_ref())
        .map(|i| i.half_width_pct)
        .reduce(f64::max);
    let lim = CONVERGENCE_LIMIT_PCT;
    let status = if max_half > lim
        || max_seed.is_some_and(|s| s > lim)
        || max_interval.is_some_and(|s| s > lim)
    {
        "not_converged"
    } else if max_seed.is_none() {
        "seed_spread_not_estimated"
    } else {
        "converged"
    };
    let text = match status {
        "not_converged" => format!(
            "NOT CONVERGED: the damage of the two halves of the simulated windows differs by up to \
             {max_half:.1} % ({half_id}){}; the limit is {lim} %. Lengthen `simulation.window_s` \
             and add seeds before signing off on the life.",
            max_seed.map_or(String::new(), |s| format!(
                ", between seeds by up to {s:.1} %{}",
                interval_text(max_interval)
            ))
        ),
        "seed_spread_not_estimated" => format!(
            "Half-window spread up to {max_half:.1} % ({half_id}) is within {lim} %, but with one \
             seed per condition the spread between irregularity samples is not estimated: \
             convergence is not shown."
        ),
        _ => format!(
            "Converged within {lim} %: half-window spread up to {max_half:.1} % ({half_id}), seed \
             spread up to {:.1} %{}.",
            max_seed.unwrap_or(0.0),
            interval_text(max_interval)
        ),
    };
    Validity {
        notes,
        contact_loss,
        convergence: ConvergenceSummary {
            status: status.into(),
            limit_pct: lim,
            seeds_per_condition: seeds,
            max_half_window_spread_pct: max_half,
            max_half_window_spread_bearing: half_id,
            max_seed_spread_pct: max_seed,
            max_seed_interval_pct: max_interval,
            text,
        },
    }
}

/// ", the 95 % seed interval of a bearing's damage up to ±x %" when there is one.
fn interval_text(max_interval: Option<f64>) -> String {
    max_interval.map_or(String::new(), |h| {
        format!(", the 95 % seed interval of a bearing's damage up to ±{h:.1} %")
    })
}
