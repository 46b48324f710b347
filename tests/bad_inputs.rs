//! The bad-input suite: every input kind the binary reads, broken in every way a
//! hand-edited file gets broken. Each case must exit 2 with a message that names the file, the
//! line where one is known, the field and what is allowed — never a panic (the common helper
//! fails any run whose stderr contains "panicked") and never a silent default.
//!
//! Cases are mutations of the shipped built-in files, so the suite follows the files' schema.

mod common;
use common::{axlelife_in, write_file};
use std::path::Path;

/// One bad input: a file (name, text), the command that reads it, the fragments stderr must
/// contain. `{f}` in the arguments is replaced by the file's path.
struct Case {
    name: &'static str,
    file: &'static str,
    text: String,
    args: &'static [&'static str],
    expect: Vec<String>,
}

fn builtin(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

/// `text` with the first line starting (after indentation) with `key:` replaced by `new_line`
/// (same indentation); panics if the key is missing, so a schema change shows up here.
fn set_line(text: &str, key: &str, new_line: &str) -> String {
    let mut done = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            let t = l.trim_start();
            if !done && t.starts_with(&format!("{key}:")) {
                done = true;
                let indent = &l[..l.len() - t.len()];
                format!("{indent}{new_line}")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(done, "no `{key}:` line");
    out.join("\n") + "\n"
}

/// 1-based line of the first line starting with `key:`.
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(&format!("{key}:")))
        .expect("key present")
        + 1
}

/// A YAML field set to `value`: the expected message names file:line, the field and the value.
fn yaml_field(
    name: &'static str,
    file: &'static str,
    base: &str,
    key: &str,
    value: &str,
    args: &'static [&'static str],
    extra: &[&str],
) -> Case {
    let text = set_line(base, key, &format!("{key}: {value}"));
    let line = line_of(&text, key);
    let mut expect = vec![format!("{file}:{line}:"), key.to_string()];
    expect.extend(extra.iter().map(|s| s.to_string()));
    Case {
        name,
        file,
        text,
        args,
        expect,
    }
}

fn raw(
    name: &'static str,
    file: &'static str,
    text: &str,
    args: &'static [&'static str],
    expect: &[&str],
) -> Case {
    Case {
        name,
        file,
        text: text.to_string(),
        args,
        expect: expect.iter().map(|s| s.to_string()).collect(),
    }
}

const BEARING: &[&str] = &["bearing", "--bearing", "{f}", "--radial-kn", "40"];
const TRACK: &[&str] = &["track-receptance", "--track", "{f}", "--json"];
const CASE: &[&str] = &["simulate", "{f}", "--out", "out"];
const RAINFLOW: &[&str] = &["rainflow", "{f}", "--column", "load_n", "--json"];
const PSD: &[&str] = &["psd", "{f}", "--column", "vertical_mm", "--out", "psd.csv"];
const SPECTRUM: &[&str] = &[
    "irregularity",
    "--spectrum",
    "{f}",
    "--length-m",
    "100",
    "--dx-m",
    "0.25",
    "--seed",
    "1",
    "--out",
    "irr.csv",
];
const MEASURED: &[&str] = &[
    "irregularity",
    "--measured",
    "{f}",
    "--dx-m",
    "0.25",
    "--out",
    "irr.csv",
];
const LIFE_SPECTRUM: &[&str] = &["life", "--spectrum", "{f}", "--json"];

fn cases() -> Vec<Case> {
    let b = builtin("profiles/bearings/tbu-130x240x160.yaml");
    let bm = builtin("profiles/bearings/tbu-130x240x160-mounted.yaml");
    let t = builtin("profiles/tracks/crts2-slab.yaml");
    let v = builtin("profiles/vehicles/crh-paper.yaml");
    let c = builtin("profiles/cases/wheelset-smooth.yaml");
    let pc = builtin("profiles/cases/paper-polygon.yaml");
    let mut k = vec![
        // --- bearing file ---
        raw("bearing: empty file", "b.yaml", "", BEARING, &["b.yaml", "empty"]),
        raw(
            "bearing: invalid YAML syntax",
            "b.yaml",
            "name: x\nbore_mm: [130\n",
            BEARING,
            &["b.yaml:"],
        ),
        yaml_field(
            "bearing: wrong type",
            "b.yaml",
            &b,
            "bore_mm",
            "one-thirty",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: NaN",
            "b.yaml",
            &b,
            "pitch_diameter_mm",
            ".nan",
            BEARING,
            &["NaN"],
        ),
        yaml_field(
            "bearing: infinity",
            "b.yaml",
            &b,
            "width_mm",
            ".inf",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: negative length",
            "b.yaml",
            &b,
            "roller_effective_length_mm",
            "-48",
            BEARING,
            &["-48"],
        ),
        yaml_field(
            "bearing: zero rollers",
            "b.yaml",
            &b,
            "rollers_per_row",
            "0",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: contact angle out of range",
            "b.yaml",
            &b,
            "contact_angle_outer_deg",
            "50",
            BEARING,
            &["50"],
        ),
        yaml_field(
            "bearing: huge clearance",
            "b.yaml",
            &b,
            "radial_clearance_um",
            "1e9",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: mounting that preloads the unit",
            "b.yaml",
            &bm,
            "unmounted_axial_play_um",
            "100",
            BEARING,
            &["preload", "-50.2 µm"],
        ),
        yaml_field(
            "bearing: hollow journal wider than the bore",
            "b.yaml",
            &bm,
            "journal_bore_mm",
            "140",
            BEARING,
            &["bore_mm = 130"],
        ),
        yaml_field(
            "bearing: mounting with the raceways outside the rings",
            "b.yaml",
            &bm,
            "pitch_diameter_mm",
            "150",
            BEARING,
            &["positive wall"],
        ),
        raw(
            "bearing: clearance and mounting both given",
            "b.yaml",
            &format!("{bm}radial_clearance_um: 20\n"),
            BEARING,
            &["mounting", "not both"],
        ),
        yaml_field(
            "bearing: roller mass zero",
            "b.yaml",
            &b,
            "roller_mass_kg",
            "0",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: Poisson ratio ≥ 0.5",
            "b.yaml",
            &b,
            "poisson_ratio",
            "0.7",
            BEARING,
            &[],
        ),
        yaml_field(
            "bearing: unit hint (metres for mm)",
            "b.yaml",
            &b,
            "bore_mm",
            "0.13",
            BEARING,
            &[],
        ),
        raw(
            "bearing: unknown field",
            "b.yaml",
            &(b.clone() + "bore_diameter_mm: 130\n"),
            BEARING,
            &["b.yaml:", "bore_diameter_mm"],
        ),
        raw(
            "bearing: missing required field",
            "b.yaml",
            &b.lines()
                .filter(|l| !l.starts_with("pitch_diameter_mm:"))
                .collect::<Vec<_>>()
                .join("\n"),
            BEARING,
            &["b.yaml", "pitch_diameter_mm"],
        ),
        raw(
            "bearing: a list instead of a mapping",
            "b.yaml",
            "- 130\n- 240\n",
            BEARING,
            &["b.yaml"],
        ),
        // --- track file ---
        raw("track: empty file", "t.yaml", "", TRACK, &["t.yaml", "empty"]),
        raw(
            "track: invalid YAML syntax",
            "t.yaml",
            "name: x\nrail: {section: CHN60\n",
            TRACK,
            &["t.yaml:"],
        ),
        yaml_field(
            "track: zero fastener spacing",
            "t.yaml",
            &t,
            "spacing_m",
            "0",
            TRACK,
            &[],
        ),
        yaml_field(
            "track: negative rail mass",
            "t.yaml",
            &t,
            "mass_per_m_kg",
            "-60",
            TRACK,
            &[],
        ),
        yaml_field(
            "track: NaN Young's modulus",
            "t.yaml",
            &t,
            "youngs_modulus_pa",
            ".nan",
            TRACK,
            &[],
        ),
        yaml_field(
            "track: wrong type gauge",
            "t.yaml",
            &t,
            "gauge_m",
            "standard",
            TRACK,
            &[],
        ),
        yaml_field(
            "track: unit hint (mm gauge)",
            "t.yaml",
            &t,
            "gauge_m",
            "1435",
            TRACK,
            &[],
        ),
        yaml_field(
            "track: unknown foundation type",
            "t.yaml",
            &t,
            "type",
            "floating",
            TRACK,
            &["floating"],
        ),
        raw(
            "track: unknown field",
            "t.yaml",
            &(t.clone() + "sleeper_spacing_m: 0.6\n"),
            TRACK,
            &["t.yaml:", "sleeper_spacing_m"],
        ),
        // --- vehicle file (through a case that names it) ---
        yaml_field(
            "vehicle: negative car-body mass",
            "v.yaml",
            &v,
            "mass_kg",
            "-33786",
            &["simulate", "vcase.yaml", "--out", "out"],
            &[],
        ),
        yaml_field(
            "vehicle: wheel diameter zero",
            "v.yaml",
            &v,
            "wheel_diameter_m",
            "0",
            &["simulate", "vcase.yaml", "--out", "out"],
            &[],
        ),
        yaml_field(
            "vehicle: infinite conicity",
            "v.yaml",
            &v,
            "equivalent_conicity",
            ".inf",
            &["simulate", "vcase.yaml", "--out", "out"],
            &[],
        ),
        raw(
            "vehicle: unknown field",
            "v.yaml",
            &(v.clone() + "pantograph: true\n"),
            &["simulate", "vcase.yaml", "--out", "out"],
            &["v.yaml:", "pantograph"],
        ),
        raw(
            "vehicle: empty file",
            "v.yaml",
            "",
            &["simulate", "vcase.yaml", "--out", "out"],
            &["v.yaml", "empty"],
        ),
        // --- case file ---
        raw("case: empty file", "c.yaml", "", CASE, &["c.yaml", "empty"]),
        raw(
            "case: invalid YAML syntax",
            "c.yaml",
            "name: x\nmodel: [wheelset\n",
            CASE,
            &["c.yaml:"],
        ),
        yaml_field(
            "case: unknown model",
            "c.yaml",
            &c,
            "model",
            "bogie",
            CASE,
            &["bogie"],
        ),
        yaml_field(
            "case: negative speed",
            "c.yaml",
            &c,
            "speed_kmh",
            "-250",
            CASE,
            &["-250"],
        ),
        yaml_field(
            "case: huge speed",
            "c.yaml",
            &c,
            "speed_kmh",
            "2500",
            CASE,
            &["2500"],
        ),
        yaml_field(
            "case: zero duration",
            "c.yaml",
            &c,
            "duration_s",
            "0",
            CASE,
            &[],
        ),
        yaml_field(
            "case: NaN duration",
            "c.yaml",
            &c,
            "duration_s",
            ".nan",
            CASE,
            &[],
        ),
        yaml_field(
            "case: unknown vehicle",
            "c.yaml",
            &c,
            "vehicle",
            "crh380-unknown",
            CASE,
            &["crh380-unknown", "crh-paper"],
        ),
        yaml_field(
            "case: missing vehicle file",
            "c.yaml",
            &c,
            "vehicle",
            "no-such-vehicle.yaml",
            CASE,
            &["no-such-vehicle.yaml"],
        ),
        yaml_field(
            "case: output rate zero",
            "c.yaml",
            &c,
            "rate_hz",
            "0",
            CASE,
            &[],
        ),
        raw(
            "case: unknown field",
            "c.yaml",
            &(c.clone() + "speed_mph: 150\n"),
            CASE,
            &["c.yaml:", "speed_mph"],
        ),
        raw(
            "case: vehicle model without bearing",
            "c.yaml",
            &pc.lines()
                .filter(|l| !l.starts_with("bearing:"))
                .collect::<Vec<_>>()
                .join("\n"),
            CASE,
            &["c.yaml", "bearing"],
        ),
        yaml_field(
            "case: curve radius too small",
            "c.yaml",
            &(pc.clone() + "curve: {radius_m: 50, cant_mm: 0}\n"),
            "curve",
            "{radius_m: 50, cant_mm: 0}",
            CASE,
            &["radius_m", "50"],
        ),
        yaml_field(
            "case: negative cant",
            "c.yaml",
            &(pc.clone() + "curve: {radius_m: 7000, cant_mm: -10}\n"),
            "curve",
            "{radius_m: 7000, cant_mm: -10}",
            CASE,
            &["cant_mm"],
        ),
        raw(
            "case: polygon amplitude negative",
            "c.yaml",
            &pc.replace("amplitude_mm: 0.01", "amplitude_mm: -0.01"),
            CASE,
            &["c.yaml:", "amplitude_mm"],
        ),
        raw(
            "case: polygon order zero",
            "c.yaml",
            &pc.replace("order: 20", "order: 0"),
            CASE,
            &["c.yaml:", "order"],
        ),
        raw(
            "case: polygon on wheelset 5",
            "c.yaml",
            &pc.replace("  wheel_polygon:", "  polygon_wheelsets: [5]\n  wheel_polygon:"),
            CASE,
            &["c.yaml:", "polygon_wheelsets", "1–4"],
        ),
        raw(
            "case: unknown irregularity spectrum",
            "c.yaml",
            &pc.replace(
                "  wheel_polygon:",
                "  track_irregularity: {spectrum: cn-hsr-ballasted}\n  wheel_polygon:",
            ),
            CASE,
            &["c.yaml:", "cn-hsr-ballasted", "cn-hsr-ballastless"],
        ),
        raw(
            "case: unknown output channel",
            "c.yaml",
            &pc.replace(
                "    - axlebox1_left_radial_force_n",
                "    - axlebox9_left_radial_force_n",
            ),
            CASE,
            &["c.yaml:", "axlebox9_left_radial_force_n", "unknown channel"],
        ),
        // --- CSV inputs ---
        raw("load series: empty file", "s.csv", "", RAINFLOW, &["s.csv"]),
        raw(
            "load series: missing column",
            "s.csv",
            "time_s,force_n\n0,1\n1,2\n",
            RAINFLOW,
            &["s.csv", "load_n"],
        ),
        raw(
            "load series: non-numeric cell",
            "s.csv",
            "time_s,load_n\n0,1\n1,abc\n2,3\n",
            RAINFLOW,
            &["s.csv", "abc"],
        ),
        raw(
            "load series: NaN cell",
            "s.csv",
            "time_s,load_n\n0,1\n1,NaN\n2,3\n",
            RAINFLOW,
            &["s.csv", "NaN"],
        ),
        raw(
            "load series: ragged row",
            "s.csv",
            "time_s,load_n\n0,1\n1\n2,3\n",
            RAINFLOW,
            &["s.csv"],
        ),
        raw(
            "profile: no distance column",
            "p.csv",
            "x_m,vertical_mm\n0,0.1\n0.25,0.2\n",
            PSD,
            &["p.csv", "distance_m"],
        ),
        raw(
            "profile: infinite value",
            "p.csv",
            "distance_m,vertical_mm\n0,0.1\n0.25,inf\n0.5,0.2\n",
            PSD,
            &["p.csv"],
        ),
        raw(
            "measured profile: distance not increasing",
            "m.csv",
            "distance_m,vertical_mm\n0,0.1\n0.5,0.2\n0.25,0.3\n",
            MEASURED,
            &["m.csv", "distance_m"],
        ),
        raw(
            "measured profile: header only",
            "m.csv",
            "distance_m,vertical_mm\n",
            MEASURED,
            &["m.csv"],
        ),
        raw(
            "user spectrum: negative PSD",
            "u.csv",
            "component,wavenumber_1_per_m,psd_mm2_per_1_per_m\nvertical,0.01,1.0\nvertical,0.1,-0.5\n",
            SPECTRUM,
            &["u.csv"],
        ),
        raw(
            "user spectrum: PSD overflows in its unit",
            "u.csv",
            "spatial_frequency_per_m,vertical_m2_per_inv_m\n0.01,1e305\n0.1,1e300\n",
            SPECTRUM,
            &["u.csv:2:", "vertical_m2_per_inv_m", "1e305", "overflows"],
        ),
        raw(
            "user spectrum: wrong columns",
            "u.csv",
            "f,s\n0.01,1\n0.1,0.5\n",
            SPECTRUM,
            &["u.csv"],
        ),
        raw(
            "life load spectrum: negative time share",
            "l.csv",
            "radial_kn,axial_kn,time_share\n40,5,1.2\n60,8,-0.2\n",
            LIFE_SPECTRUM,
            &["l.csv"],
        ),
        raw(
            "life load spectrum: empty file",
            "l.csv",
            "",
            LIFE_SPECTRUM,
            &["l.csv"],
        ),
    ];
    k.extend(route_cases());
    k.extend(rules_cases());
    k.extend(report_cases());
    // The vehicle cases need a case file that points at the broken vehicle.
    for case in k.iter_mut() {
        if case.file == "v.yaml" {
            case.expect.push("v.yaml".into());
        }
    }
    k
}

/// `run --dry-run` reads and checks the route, its components and referenced files, and stops.
const ROUTE: &[&str] = &[
    "run",
    "{f}",
    "--dry-run",
    "--out",
    "out",
    "--cache-dir",
    "cache",
];
/// Rules are read before the report, so the report need not exist.
const RULES: &[&str] = &["check", "--rules", "{f}", "report.json"];
const REPORT: &[&str] = &["check", "--rules", "multiple-unit-guideline", "{f}"];

/// `text` with everything from the line starting with `key:` on replaced by `tail`.
fn cut_from(text: &str, key: &str, tail: &str) -> String {
    let i = text
        .find(&format!("\n{key}:"))
        .unwrap_or_else(|| panic!("no `{key}:` line"));
    format!("{}\n{tail}", &text[..i])
}

/// `text` without its lines starting with `key:` (at any indentation).
fn drop_line(text: &str, key: &str) -> String {
    let out: Vec<&str> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with(&format!("{key}:")))
        .collect();
    assert!(out.len() < text.lines().count(), "no `{key}:` line");
    out.join("\n") + "\n"
}

fn route_cases() -> Vec<Case> {
    let r = builtin("profiles/routes/reference-hsr.yaml");
    let f = "r.yaml";
    vec![
        raw("route: empty file", f, "", ROUTE, &["r.yaml", "empty"]),
        raw(
            "route: invalid YAML syntax",
            f,
            "name: x\nsegments: [{name: a\n",
            ROUTE,
            &["r.yaml:"],
        ),
        raw(
            "route: a list instead of a mapping",
            f,
            "- reference-hsr\n",
            ROUTE,
            &["r.yaml:"],
        ),
        yaml_field(
            "route: wrong type speed",
            f,
            &r,
            "speed_kmh",
            "fast",
            ROUTE,
            &["fast"],
        ),
        yaml_field(
            "route: NaN speed",
            f,
            &r,
            "speed_kmh",
            ".nan",
            ROUTE,
            &["segments[0].speed_kmh", "NaN", "finite"],
        ),
        yaml_field(
            "route: infinite speed",
            f,
            &r,
            "speed_kmh",
            ".inf",
            ROUTE,
            &["segments[0].speed_kmh", "finite"],
        ),
        yaml_field(
            "route: huge speed",
            f,
            &r,
            "speed_kmh",
            "3500",
            ROUTE,
            &["segments[0].speed_kmh", "3500", "(0, 450] km/h"],
        ),
        yaml_field(
            "route: negative length",
            f,
            &r,
            "length_km",
            "-25",
            ROUTE,
            &["segments[0].length_km", "-25", "(0, 1e5] km"],
        ),
        yaml_field(
            "route: zero length",
            f,
            &r,
            "length_km",
            "0",
            ROUTE,
            &["segments[0].length_km", "(0, 1e5] km"],
        ),
        yaml_field(
            "route: unit hint (segment length in metres)",
            f,
            &r,
            "length_km",
            "250000",
            ROUTE,
            &["segments[0].length_km", "250000", "(0, 1e5] km", "metres"],
        ),
        yaml_field(
            "route: unit hint (curve radius in km)",
            f,
            &r,
            "curve_radius_m",
            "5.5",
            ROUTE,
            &["segments[0].curve_radius_m", "5.5", "[150, 1000000]", "km"],
        ),
        yaml_field(
            "route: unit hint (annual mileage in metres)",
            f,
            &r,
            "annual_km",
            "5.0e8",
            ROUTE,
            &["service.annual_km", "[1, 5e6] km", "metres"],
        ),
        yaml_field(
            "route: annual mileage so small that the lives in years overflow",
            f,
            &r,
            "annual_km",
            "5.0e-324",
            ROUTE,
            &["service.annual_km", "[1, 5e6] km"],
        ),
        yaml_field(
            "route: cant beyond 200 mm",
            f,
            &r,
            "cant_mm",
            "250",
            ROUTE,
            &["segments[0].cant_mm", "250", "[0, 200]"],
        ),
        yaml_field(
            "route: reliability below 90 %",
            f,
            &r,
            "reliability_pct",
            "50",
            ROUTE,
            &["reliability_pct", "50", "[90, 99.95]"],
        ),
        yaml_field(
            "route: zero window",
            f,
            &r,
            "window_s",
            "0",
            ROUTE,
            &["simulation.window_s", "[0.01, 60]"],
        ),
        raw(
            "route: huge time step",
            f,
            &r.replace(
                "  seeds_per_condition: 2",
                "  seeds_per_condition: 2\n  time_step_s: 0.5",
            ),
            ROUTE,
            &[
                "r.yaml:",
                "simulation.time_step_s",
                "0.5",
                "[0.0000001, 0.001]",
            ],
        ),
        yaml_field(
            "route: unknown spectrum",
            f,
            &r,
            "irregularity",
            "{spectrum: cn-hsr-ballast, scale: 1.0}",
            ROUTE,
            &["segments[0].irregularity.spectrum", "cn-hsr-ballastless"],
        ),
        yaml_field(
            "route: negative spectrum scale",
            f,
            &r,
            "irregularity",
            "{spectrum: cn-hsr-ballastless, scale: -1}",
            ROUTE,
            &["segments[0].irregularity.scale", "[0, 10]"],
        ),
        yaml_field(
            "route: missing spectrum CSV",
            f,
            &r,
            "irregularity",
            "{spectrum: no-such-spectrum.csv}",
            ROUTE,
            &[
                "segments[0].irregularity.spectrum",
                "no-such-spectrum.csv",
                "cannot read",
            ],
        ),
        yaml_field(
            "route: missing measured profile",
            f,
            &r,
            "irregularity",
            "{measured_file: no-such-profile.csv}",
            ROUTE,
            &["segments[0].irregularity.measured_file", "cannot read"],
        ),
        yaml_field(
            "route: unknown vehicle",
            f,
            &r,
            "vehicle",
            "crh-unknown",
            ROUTE,
            &["vehicle", "crh-unknown", "crh-paper"],
        ),
        raw(
            "route: unknown field",
            f,
            &r.replace(
                "    speed_kmh: 250\n",
                "    speed_kmh: 250\n    sped_kmh: 250\n",
            ),
            ROUTE,
            &["r.yaml:", "sped_kmh", "speed_kmh"],
        ),
        raw(
            "route: missing required field",
            f,
            &drop_line(&r, "vehicle"),
            ROUTE,
            &["r.yaml", "missing field `vehicle`"],
        ),
        raw(
            "route: segment without speed",
            f,
            &r.replacen("    speed_kmh: 250\n", "", 1),
            ROUTE,
            &["r.yaml:", "missing field `speed_kmh`"],
        ),
        raw(
            "route: no segments",
            f,
            &cut_from(&r, "segments", "segments: []\n"),
            ROUTE,
            &["r.yaml:", "`segments`", "at least one segment"],
        ),
        raw(
            "route: load-state shares sum to 0",
            f,
            &r.replace("share: 0.6", "share: 0")
                .replace("share: 0.4", "share: 0"),
            ROUTE,
            &["r.yaml:", "load_states", "sum to 0"],
        ),
        raw(
            "route: negative load-state share",
            f,
            &r.replace("share: 0.4", "share: -0.4"),
            ROUTE,
            &["r.yaml:", "load_states[1].share", "-0.4", "[0, 1000000]"],
        ),
        raw(
            "route: design life in km and in years",
            f,
            &r.replace(
                "  design_life_km: 2400000",
                "  design_life_km: 2400000\n  design_life_years: 5",
            ),
            ROUTE,
            &["r.yaml:", "design_life_km", "exactly one"],
        ),
        raw(
            "route: polygon km not increasing",
            f,
            &r.replacen("km: [0, 50000, 100000", "km: [0, 50000, 40000", 1),
            ROUTE,
            &[
                "r.yaml:",
                "wheels.polygon[0].km[2]",
                "40000",
                "increase strictly",
            ],
        ),
        raw(
            "route: polygon table lengths differ",
            f,
            &r.replacen("amplitude_mm: [0.003, 0.010, ", "amplitude_mm: [", 1),
            ROUTE,
            &["r.yaml:", "wheels.polygon[0].km", "as many as amplitude_mm"],
        ),
        raw(
            "route: polygon amplitude in µm",
            f,
            &r.replacen("0.080]", "80]", 1),
            ROUTE,
            &[
                "r.yaml:",
                "wheels.polygon[0].amplitude_mm[4]",
                "80",
                "[0, 5]",
            ],
        ),
        raw(
            "route: duplicate segment name",
            f,
            &r.replace("name: plain-south", "name: plain-north"),
            ROUTE,
            &["r.yaml:", "segments[3].name", "duplicate"],
        ),
        yaml_field(
            "route: polygon grid too fine",
            f,
            &r,
            "polygon_grid_km",
            "500",
            ROUTE,
            &["wheels.polygon_grid_km", "200 polygon states"],
        ),
    ]
}

fn rules_cases() -> Vec<Case> {
    let g = builtin("rules/multiple-unit-guideline.yaml");
    let f = "rules.yaml";
    vec![
        raw("rules: empty file", f, "", RULES, &["rules.yaml", "empty"]),
        raw(
            "rules: invalid YAML syntax",
            f,
            "version: 1\nrules: [{id: a\n",
            RULES,
            &["rules.yaml:"],
        ),
        raw(
            "rules: a list instead of a mapping",
            f,
            "- id: a\n",
            RULES,
            &["rules.yaml:"],
        ),
        yaml_field(
            "rules: wrong type limit",
            f,
            &g,
            "min",
            "lots",
            RULES,
            &["lots"],
        ),
        yaml_field(
            "rules: NaN limit",
            f,
            &g,
            "min",
            ".nan",
            RULES,
            &["rules[0].min", "finite"],
        ),
        yaml_field(
            "rules: infinite limit",
            f,
            &g,
            "max",
            ".inf",
            RULES,
            &["rules[2].max", "finite"],
        ),
        yaml_field(
            "rules: reliability above 99.95 %",
            f,
            &g,
            "reliability_pct",
            "150",
            RULES,
            &["rules[1].reliability_pct", "150", "[90, 99.95]"],
        ),
        yaml_field(
            "rules: unknown metric",
            f,
            &g,
            "metric",
            "l10_miles",
            RULES,
            &["l10_miles", "l10_km"],
        ),
        yaml_field(
            "rules: unknown scope",
            f,
            &g,
            "scope",
            "all_bearings",
            RULES,
            &["rules[0].scope", "all_bearings", "each_bearing"],
        ),
        yaml_field(
            "rules: version as text",
            f,
            &g,
            "version",
            "one",
            RULES,
            &["one"],
        ),
        yaml_field(
            "rules: newer version",
            f,
            &g,
            "version",
            "7",
            RULES,
            &["version 7 not supported", "reads 1"],
        ),
        raw(
            "rules: unknown field",
            f,
            &g.replacen("    scope: each_bearing\n", "    scope: each_bearing\n    colour: red\n", 1),
            RULES,
            &["rules.yaml:", "colour"],
        ),
        raw(
            "rules: missing source",
            f,
            "version: 1\nrules:\n  - id: a\n    description: d\n    metric: l10_km\n    \
             scope: each_bearing\n    min: 1\n",
            RULES,
            &["rules.yaml:3:", "missing field `source`"],
        ),
        raw(
            "rules: missing rules",
            f,
            "version: 1\nname: x\n",
            RULES,
            &["rules.yaml", "missing field `rules`"],
        ),
        raw(
            "rules: zero exceedance level",
            f,
            "version: 1\nrules:\n  - id: a\n    description: d\n    metric: exceedance_cycles\n    \
             scope: each_row\n    level_kn: 0\n    per: 1000_km\n    max: 10\n    source: s\n",
            RULES,
            &["rules.yaml:7:", "rules[0].level_kn", "> 0"],
        ),
    ]
}

fn report_cases() -> Vec<Case> {
    let f = "report.json";
    vec![
        raw(
            "report: empty file",
            f,
            "",
            REPORT,
            &["report.json", "empty"],
        ),
        raw(
            "report: truncated",
            f,
            "{\n  \"schema_version\": 1,\n  \"tool\": {\n    \"name\": \"axl",
            REPORT,
            &["report.json:4:", "not a valid report"],
        ),
        raw(
            "report: wrong schema_version",
            f,
            "{\n  \"schema_version\": 3,\n  \"tool\": {}\n}\n",
            REPORT,
            &["report.json:2:", "schema_version", "3", "reads 1"],
        ),
        raw(
            "report: schema_version as text",
            f,
            "{\n  \"schema_version\": \"1\",\n  \"tool\": {}\n}\n",
            REPORT,
            &["report.json:2:", "schema_version", "reads 1"],
        ),
        raw(
            "report: no schema_version",
            f,
            "{\n  \"tool\": {}\n}\n",
            REPORT,
            &["report.json", "schema_version"],
        ),
        raw(
            "report: wrong type",
            f,
            "{\n  \"schema_version\": 1,\n  \"tool\": \"axlelife\"\n}\n",
            REPORT,
            &["report.json:3:", "`tool`", "invalid type"],
        ),
        raw(
            "report: an array",
            f,
            "[1, 2, 3]\n",
            REPORT,
            &["report.json:1:", "not a report", "JSON object"],
        ),
        raw(
            "report: NaN literal",
            f,
            "{\n  \"schema_version\": 1,\n  \"route\": {\"length_km\": NaN}\n}\n",
            REPORT,
            &["report.json:3:", "not a valid report"],
        ),
    ]
}

#[test]
fn every_bad_input_exits_2_with_file_line_field_and_allowed_values() {
    let all = cases();
    assert!(all.len() >= 60, "the suite has {} cases", all.len());
    let mut failures = Vec::new();
    for case in &all {
        let dir = tempfile::tempdir().unwrap();
        let path = write_file(dir.path(), case.file, &case.text);
        write_file(
            dir.path(),
            "vcase.yaml",
            "name: vcase\nmodel: wheelset\nvehicle: v.yaml\ntrack: crts2-slab\nspeed_kmh: 100\n\
             duration_s: 0.01\noutput: {rate_hz: 1000}\n",
        );
        let args: Vec<String> = case
            .args
            .iter()
            .map(|a| a.replace("{f}", path.to_str().unwrap()))
            .collect();
        let argv: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let r = axlelife_in(dir.path(), &argv);
        let mut problems = Vec::new();
        if r.code != 2 {
            problems.push(format!("exit {} (want 2)", r.code));
        }
        for e in &case.expect {
            if !r.stderr.contains(e.as_str()) {
                problems.push(format!("stderr lacks {e:?}"));
            }
        }
        if !r.stderr.starts_with("error") {
            problems.push("stderr does not start with `error`".into());
        }
        if !problems.is_empty() {
            failures.push(format!(
                "{}: {}\n  stderr: {}",
                case.name,
                problems.join("; "),
                r.stderr.trim()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad-input cases failed:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}
