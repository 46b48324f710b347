//! The sign-off sections of a report (issue 20): the verdicts of a rule set, the inputs the life
//! was computed from, the provenance and the validity / convergence notes. Built from the route
//! inputs and the aggregated report; deterministic (no paths of the invocation, no clock).

use super::model::*;
use crate::config::Source;
use crate::life::Ratings;
use crate::route::expand::Expansion;
use crate::route::RouteInputs;

/// Either spread above this means the life is not converged, %.
pub const CONVERGENCE_LIMIT_PCT: f64 = 10.0;

/// The verdicts of an evaluated rule set, field for field what `check --format json` prints.
pub fn verdicts(o: &crate::rules::Outcome) -> Verdicts {
    let s = o.summary();
    Verdicts {
        rules_name: o.rules_name.clone(),
        rules_file: o.rules_file.clone(),
        summary: VerdictSummary {
            checks: s.checks,
            passed: s.passed,
            failed: s.failed,
            warnings: s.warnings,
        },
        exit_code: o.exit_code(),
        checks: o
            .checks
            .iter()
            .map(|c| VerdictCheck {
                rule_id: c.rule_id.clone(),
                description: c.description.clone(),
                metric: c.metric.clone(),
                unit: c.unit.to_string(),
                severity: json_str(&c.severity),
                scope: c.scope.clone(),
                target: c.target.clone(),
                value: c.value,
                comparator: json_str(&c.comparator),
                limit: c.limit,
                margin_pct: c.margin_pct,
                verdict: json_str(&c.verdict),
                source: c.source.clone(),
            })
            .collect(),
    }
}

/// A unit enum as its JSON string (through serde, so exactly what `check --format json` prints).
fn json_str<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(e) => e.to_string(),
    }
}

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
            radial_clearance_um: b.radial_clearance_um,
        },
        vehicle: VehicleInput {
            name: v.name.clone(),
            car_body_mass_kg: v.car_body.mass_kg,
            bogie_frame_mass_kg: v.bogie_frame.mass_kg,
            wheelset_mass_kg: v.wheelset.mass_kg,
            wheel_diameter_m: v.wheelset.wheel_diameter_m,
        },
        track: r.track.clone(),
        lubrication: r.lubrication.as_ref().map(|l| LubricationInput {
            kappa: l.kappa,
            ec: l.ec,
        }),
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
    let sha = |t: &str| crate::route::sha256_hex(t.as_bytes());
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
        version: crate::route::TOOL_VERSION.into(),
        model_revision: crate::route::MODEL_REVISION,
        command: format!("axlelife run {route}"),
        input_files,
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
            Some(l) => format!(
                "a_ISO from the route's lubrication: κ = {}, e_C = {} with the fatigue load \
                 limit C_u and each bearing's P_eq (ISO 281 Annex).",
                l.kappa, l.ec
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
    let lim = CONVERGENCE_LIMIT_PCT;
    let status = if max_half > lim || max_seed.is_some_and(|s| s > lim) {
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
            max_seed.map_or(String::new(), |s| format!(", between seeds by up to {s:.1} %"))
        ),
        "seed_spread_not_estimated" => format!(
            "Half-window spread up to {max_half:.1} % ({half_id}) is within {lim} %, but with one \
             seed per condition the spread between irregularity samples is not estimated: \
             convergence is not shown."
        ),
        _ => format!(
            "Converged within {lim} %: half-window spread up to {max_half:.1} % ({half_id}), seed \
             spread up to {:.1} %.",
            max_seed.unwrap_or(0.0)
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
            text,
        },
    }
}

/// The route's running with a wheel off the rail, from the conditions' flags and the bearings'
/// damage shares (`None` for reports without wheel–rail data).
pub fn contact_loss_summary(r: &Report) -> Option<ContactLossSummary> {
    let with: Vec<&crate::report::model::ConditionInfo> = r
        .conditions
        .iter()
        .filter(|c| c.wheel_rail.is_some())
        .collect();
    if with.is_empty() {
        return None;
    }
    let total: f64 = with.iter().map(|c| c.weight_km).sum();
    let flagged: Vec<_> = with
        .iter()
        .filter(|c| {
            c.validity_flags
                .iter()
                .any(|f| f == FLAG_WHEEL_CONTACT_LOSS)
        })
        .collect();
    let km: f64 = flagged.iter().map(|c| c.weight_km).sum();
    let running: f64 = with
        .iter()
        .map(|c| {
            c.weight_km
                * c.wheel_rail
                    .as_ref()
                    .map_or(0.0, |w| w.max_contact_loss_pct)
        })
        .sum();
    let worst = r.bearings.iter().max_by(|a, b| {
        a.contact_loss_damage_share_pct
            .unwrap_or(0.0)
            .total_cmp(&b.contact_loss_damage_share_pct.unwrap_or(0.0))
    });
    let pos = |x: f64| if total > 0.0 { x / total } else { 0.0 };
    Some(ContactLossSummary {
        flagged_conditions: flagged.len(),
        conditions: with.len(),
        design_distance_share_pct: 100.0 * pos(km),
        running_share_pct: pos(running),
        max_bearing_damage_share_pct: worst
            .and_then(|b| b.contact_loss_damage_share_pct)
            .unwrap_or(0.0),
        max_bearing_damage_share_bearing: worst.map_or(String::new(), |b| b.id.clone()),
    })
}

/// Why the three life methods differ, with the worst bearing's ratios.
pub fn life_methods_text(r: &Report) -> String {
    let Ok(w) = r.worst() else {
        return String::new();
    };
    let lives = [
        ("raceway method", w.l10_km),
        ("ISO 281", w.l10_iso281_km),
        ("rainflow/Miner", w.l10_rainflow_km),
    ];
    let (lo_name, lo) = lives
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or(("raceway method", w.l10_km));
    format!(
        "Three life methods, side by side ({}): raceway method {:.3e} km, ISO 281 {:.3e} km \
         (raceway/ISO {:.2}), rainflow/Miner {:.3e} km (raceway/rainflow {:.2}). The raceway \
         method (the headline L10) rates every roller's own load per revolution, so the load zone \
         the coupled model computes enters as it is. ISO 281 rates one dynamic equivalent load \
         P_eq of the whole bearing from F_r and F_a with the standard's assumed load distribution \
         and exponent 10/3, so it does not see how the load is shared between the rollers and \
         rows. Rainflow/Miner counts every load cycle of every roller on the outer raceway with \
         exponent 4, including the small, fast cycles from the wheel polygon and rail roughness \
         that the revolution-based methods see only as a load level: it is the most sensitive to \
         dynamic content and usually the shortest. The most conservative figure here is {} \
         ({:.3e} km); use it where the dynamic loads matter.",
        w.id,
        w.l10_km,
        w.l10_iso281_km,
        w.l10_km / w.l10_iso281_km,
        w.l10_rainflow_km,
        w.l10_km / w.l10_rainflow_km,
        lo_name,
        lo
    )
}

/// Markdown of the sign-off sections: acceptance, life methods, validity and convergence,
/// inputs, provenance.
pub fn markdown(r: &Report) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let cell = |t: &str| t.replace('|', "\\|").replace('\n', " ");
    match &r.verdicts {
        Some(v) => {
            let _ = writeln!(
                s,
                "\n## Acceptance: rules `{}`\n\n**{}**: {} checks, {} passed, {} failed, {} warnings (exit code {}).\n",
                cell(&v.rules_name),
                if v.summary.failed > 0 { "FAILED" } else { "passed" },
                v.summary.checks,
                v.summary.passed,
                v.summary.failed,
                v.summary.warnings,
                v.exit_code
            );
            let _ = writeln!(
                s,
                "| rule | scope | value | limit | margin % | verdict | source |"
            );
            let _ = writeln!(s, "|---|---|--:|--:|--:|---|---|");
            for c in &v.checks {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} {} | {} {} {} | {} | {} | {} |",
                    cell(&c.rule_id),
                    cell(&c.target),
                    crate::rules::render::num(c.value),
                    c.unit,
                    if c.comparator == "min" { "≥" } else { "≤" },
                    crate::rules::render::num(c.limit),
                    c.unit,
                    c.margin_pct.map_or("—".into(), |m| format!("{m:+.1}")),
                    if c.verdict == "pass" {
                        "pass".to_string()
                    } else {
                        format!("**{}**", c.verdict)
                    },
                    cell(&c.source)
                );
            }
        }
        None => {
            let _ = writeln!(
                s,
                "\n## Acceptance\n\nNo rules were given: no verdict. Run with `--rules NAME` (or \
                 `axlelife check --rules NAME report.json`) to add one."
            );
        }
    }
    let _ = writeln!(s, "\n## Three life methods\n\n{}", life_methods_text(r));
    if let Some(v) = &r.validity {
        let _ = writeln!(s, "\n## Validity and convergence\n");
        let _ = writeln!(
            s,
            "**Convergence: {}.** {}\n",
            v.convergence.status.replace('_', " "),
            v.convergence.text
        );
        for n in v.notes.iter().filter(|n| n.topic != "life_methods") {
            let _ = writeln!(s, "- {}", n.text);
        }
    }
    if let Some(i) = &r.inputs {
        let _ = writeln!(s, "\n## Inputs\n");
        let _ = writeln!(
            s,
            "| segment | length km | speed km/h | curve radius m | cant mm | irregularity | dipped joints / km |\n|---|--:|--:|--:|--:|---|--:|"
        );
        for g in &i.segments {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                cell(&g.name),
                g.length_km,
                g.speed_kmh,
                g.curve_radius_m.map_or("–".into(), |v| v.to_string()),
                g.cant_mm.map_or("–".into(), |v| v.to_string()),
                cell(&g.irregularity),
                g.dipped_joints_per_km
            );
        }
        let _ = writeln!(s, "\n| load state | payload kg | share |\n|---|--:|--:|");
        for l in &i.load_states {
            let _ = writeln!(s, "| {} | {} | {} |", cell(&l.name), l.payload_kg, l.share);
        }
        let _ = writeln!(
            s,
            "\n| polygon state km since reprofiling | weight | largest harmonic mm |\n|--:|--:|--:|"
        );
        for p in &i.polygon_states {
            let _ = writeln!(
                s,
                "| {} | {:.4} | {:.4} |",
                p.mileage_km, p.weight, p.max_amplitude_mm
            );
        }
        let b = &i.bearing;
        let _ = writeln!(
            s,
            "\nBearing `{}`: C = {:.1} kN ({}), C0 = {:.1} kN ({}), {} rollers per row, pitch \
             diameter {} mm, roller {} × {} mm, outer contact angle {}°, radial clearance {} µm.",
            b.name,
            b.c_n / 1e3,
            b.c_source,
            b.c0_n / 1e3,
            b.c0_source,
            b.rollers_per_row,
            b.pitch_diameter_mm,
            b.roller_mean_diameter_mm,
            b.roller_effective_length_mm,
            b.contact_angle_outer_deg,
            b.radial_clearance_um
        );
        let v = &i.vehicle;
        let _ = writeln!(
            s,
            "Vehicle `{}`: car body {} kg, bogie frame {} kg, wheelset {} kg, wheel diameter {} m. \
             Track `{}`. Simulation: window {} s after {} s settling, output {} Hz, {} seed(s) per \
             condition. Lubrication: {}.",
            v.name,
            v.car_body_mass_kg,
            v.bogie_frame_mass_kg,
            v.wheelset_mass_kg,
            v.wheel_diameter_m,
            i.track,
            i.simulation.window_s,
            i.simulation.settle_s,
            i.simulation.output_rate_hz,
            i.simulation.seeds_per_condition,
            i.lubrication
                .as_ref()
                .map_or("not given (a_ISO = 1)".into(), |l| format!("κ = {}, e_C = {}", l.kappa, l.ec))
        );
    }
    if let Some(p) = &r.provenance {
        let _ = writeln!(
            s,
            "\n## Provenance\n\n{} {}, simulation-model revision {}; `{}`; input digest `{}`.\n",
            p.tool, p.version, p.model_revision, p.command, r.input_digest
        );
        let _ = writeln!(s, "| input | name | SHA-256 |\n|---|---|---|");
        for f in &p.input_files {
            let _ = writeln!(
                s,
                "| {} | {}{} | `{}` |",
                cell(&f.kind),
                cell(&f.name),
                if f.builtin { " (built-in)" } else { "" },
                f.sha256
            );
        }
    }
    s
}

/// The same sections as HTML: Markdown tables converted by a small table writer would be an
/// extra dependency; the structure is simple enough to write directly.
pub fn html(r: &Report) -> String {
    use super::html::esc;
    use std::fmt::Write as _;
    let mut s = String::new();
    match &r.verdicts {
        Some(v) => {
            let _ = write!(
                s,
                "<h2 id=\"acceptance\">Acceptance: rules <code>{}</code></h2><p><b>{}</b>: {} checks, {} passed, {} failed, {} warnings (exit code {}).</p><table><tr><th>rule</th><th>scope</th><th>value</th><th>limit</th><th>margin %</th><th>verdict</th><th>source</th></tr>",
                esc(&v.rules_name),
                if v.summary.failed > 0 { "FAILED" } else { "passed" },
                v.summary.checks,
                v.summary.passed,
                v.summary.failed,
                v.summary.warnings,
                v.exit_code
            );
            for c in &v.checks {
                let _ = write!(
                    s,
                    "<tr><td>{}</td><td>{}</td><td>{} {}</td><td>{} {} {}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    esc(&c.rule_id),
                    esc(&c.target),
                    crate::rules::render::num(c.value),
                    esc(&c.unit),
                    if c.comparator == "min" { "≥" } else { "≤" },
                    crate::rules::render::num(c.limit),
                    esc(&c.unit),
                    c.margin_pct.map_or("—".into(), |m| format!("{m:+.1}")),
                    if c.verdict == "pass" { "pass".to_string() } else { format!("<b>{}</b>", esc(&c.verdict)) },
                    esc(&c.source)
                );
            }
            s.push_str("</table>");
        }
        None => s.push_str(
            "<h2 id=\"acceptance\">Acceptance</h2><p>No rules were given: no verdict. Run with \
             <code>--rules NAME</code> (or <code>axlelife check --rules NAME report.json</code>).</p>",
        ),
    }
    let _ = write!(
        s,
        "<h2 id=\"life-methods\">Three life methods</h2><p>{}</p>",
        esc(&life_methods_text(r))
    );
    if let Some(v) = &r.validity {
        let _ = write!(
            s,
            "<h2 id=\"validity\">Validity and convergence</h2><p><b>Convergence: {}.</b> {}</p><ul>",
            esc(&v.convergence.status.replace('_', " ")),
            esc(&v.convergence.text)
        );
        for n in v.notes.iter().filter(|n| n.topic != "life_methods") {
            let _ = write!(s, "<li>{}</li>", esc(&n.text));
        }
        s.push_str("</ul>");
    }
    if r.inputs.is_some() || r.provenance.is_some() {
        // The Markdown's inputs and provenance, as preformatted tables (same text, one source).
        let md = markdown(&Report {
            verdicts: None,
            validity: None,
            ..r.clone()
        });
        if let Some(at) = md.find("\n## Inputs") {
            for part in md[at..].split("\n## ").filter(|p| !p.trim().is_empty()) {
                let (head, body) = part.split_once('\n').unwrap_or((part, ""));
                let _ = write!(
                    s,
                    "<h2>{}</h2>{}",
                    esc(head.trim()),
                    md_tables_to_html(body)
                );
            }
        }
    }
    s
}

/// Markdown paragraphs and pipe tables as HTML (for the sections above only).
fn md_tables_to_html(md: &str) -> String {
    use super::html::esc;
    let mut out = String::new();
    let mut in_table = false;
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            let cells: Vec<&str> = t.trim_matches('|').split(" | ").map(str::trim).collect();
            if cells
                .iter()
                .all(|c| c.chars().all(|ch| matches!(ch, '-' | ':')))
            {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                out.push_str("<table>");
                in_table = true;
            }
            out.push_str("<tr>");
            for c in cells {
                out.push_str(&format!("<{tag}>{}</{tag}>", esc(&c.replace('`', ""))));
            }
            out.push_str("</tr>");
        } else {
            if in_table {
                out.push_str("</table>");
                in_table = false;
            }
            if !t.is_empty() {
                out.push_str(&format!("<p>{}</p>", esc(&t.replace('`', ""))));
            }
        }
    }
    if in_table {
        out.push_str("</table>");
    }
    out
}
