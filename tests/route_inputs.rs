//! Bad route files fail before any simulation starts, with file:line:col, field and exit 2.

mod common;
use common::{axlelife_in, write_file};

const GOOD: &str = "name: t\nvehicle: crh-paper\nbearing: tbu-130x240x160\ntrack: crts2-slab\n\
service: {annual_km: 400000, design_life_years: 10}\n\
load_states:\n  - {name: full, payload_kg: 6000, share: 1}\n\
wheels: {reprofiling_interval_km: 200000}\n\
simulation: {window_s: 0.2, settle_s: 0.1}\n\
segments:\n  - name: a\n    length_km: 10\n    speed_kmh: 300\n    irregularity: {spectrum: cn-hsr-ballastless}\n";

fn run_text(text: &str) -> common::Run {
    let dir = tempfile::tempdir().unwrap();
    let f = write_file(dir.path(), "r.yaml", text);
    let cache = dir.path().join("cache");
    let r = axlelife_in(
        dir.path(),
        &[
            "run",
            f.to_str().unwrap(),
            "--out",
            dir.path().join("out").to_str().unwrap(),
            "--cache-dir",
            cache.to_str().unwrap(),
        ],
    );
    // Nothing was simulated or written.
    assert!(!dir.path().join("out").exists());
    assert!(!cache.exists() || std::fs::read_dir(&cache).unwrap().next().is_none());
    r
}

#[test]
fn unknown_spectrum() {
    let r = run_text(&GOOD.replace("cn-hsr-ballastless", "cn-hsr-ballast"));
    r.bad_input(&[
        "r.yaml:14:",
        "segments[0].irregularity.spectrum",
        "unknown spectrum",
        "cn-hsr-ballastless",
    ]);
}

#[test]
fn zero_length_segment() {
    let r = run_text(&GOOD.replace("length_km: 10", "length_km: 0"));
    r.bad_input(&["r.yaml:12:", "segments[0].length_km", "must be in (0"]);
}

#[test]
fn speed_not_positive() {
    let r = run_text(&GOOD.replace("speed_kmh: 300", "speed_kmh: -5"));
    r.bad_input(&["r.yaml:13:", "segments[0].speed_kmh", "= -5"]);
    let r = run_text(&GOOD.replace("speed_kmh: 300", "speed_kmh: 0"));
    r.bad_input(&["segments[0].speed_kmh", "= 0"]);
}

#[test]
fn missing_measured_file() {
    let r = run_text(&GOOD.replace(
        "{spectrum: cn-hsr-ballastless}",
        "{measured_file: no-such-profile.csv}",
    ));
    r.bad_input(&[
        "r.yaml:14:",
        "segments[0].irregularity.measured_file",
        "no-such-profile.csv",
        "cannot read",
    ]);
}

#[test]
fn several_problems_are_reported_at_once() {
    let t = GOOD
        .replace("length_km: 10", "length_km: 0")
        .replace("speed_kmh: 300", "speed_kmh: 0")
        .replace(
            "design_life_years: 10",
            "design_life_years: 10, design_life_km: 5",
        );
    let r = run_text(&t);
    r.bad_input(&["length_km", "speed_kmh", "exactly one of design_life_km"]);
}

#[test]
fn unknown_field_and_unknown_builtin() {
    let r = run_text(&GOOD.replace("speed_kmh: 300", "speed_kmh: 300\n    sped_kmh: 300"));
    r.bad_input(&["r.yaml:", "unknown field `sped_kmh`"]);
    let dir = tempfile::tempdir().unwrap();
    let r = axlelife_in(dir.path(), &["run", "no-such-route"]);
    r.bad_input(&["no built-in route", "reference-hsr"]);
}

#[test]
fn reference_route_expands_without_simulating() {
    let dir = tempfile::tempdir().unwrap();
    let r = axlelife_in(dir.path(), &["run", "reference-hsr", "--dry-run"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("216 conditions"), "{}", r.stdout);
}

#[test]
fn bad_rail_roughness() {
    let with = |r: &str| {
        GOOD.replace(
            "irregularity: {spectrum: cn-hsr-ballastless}",
            &format!("irregularity: {{spectrum: cn-hsr-ballastless, rail_roughness: {r}}}"),
        )
    };
    run_text(&with("{offset_db: 45}")).bad_input(&[
        "r.yaml:14:",
        "segments[0].irregularity.rail_roughness.offset_db",
        "= 45",
    ]);
    run_text(&with("{min_wavelength_m: 2}")).bad_input(&[
        "segments[0].irregularity.rail_roughness.min_wavelength_m",
        "= 2",
    ]);
    run_text(&with("{offset: 3}")).bad_input(&["r.yaml:14:", "offset"]);
}

#[test]
fn bad_curve_hand() {
    let r = run_text(&GOOD.replace(
        "speed_kmh: 300\n",
        "speed_kmh: 300\n    curve_hand: right\n",
    ));
    r.bad_input(&["segments[0].curve_hand", "needs curve_radius_m"]);
    let r = run_text(&GOOD.replace(
        "speed_kmh: 300\n",
        "speed_kmh: 300\n    curve_radius_m: 7000\n    curve_hand: sideways\n",
    ));
    r.bad_input(&["r.yaml:15:", "sideways", "left"]);
}

fn mkfifo(p: &std::path::Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .expect("mkfifo")
        .success();
    assert!(ok, "mkfifo failed");
}

#[test]
fn unreadable_component_and_data_paths_name_the_route_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("adir")).unwrap();
    mkfifo(&d.join("pipe.csv"));
    // A directory as the bearing file, a FIFO as the measured wheels (never opened: a FIFO
    // would block), a directory as a segment's spectrum CSV.
    let route = GOOD
        .replace("bearing: tbu-130x240x160", "bearing: adir/")
        .replace(
            "wheels: {reprofiling_interval_km: 200000}",
            "wheels: {reprofiling_interval_km: 200000, measured_file: pipe.csv}",
        )
        .replace("spectrum: cn-hsr-ballastless", "spectrum: adir/");
    write_file(d, "r.yaml", &route);
    let line_of = |needle: &str| 1 + route.lines().position(|l| l.contains(needle)).unwrap();
    let r = axlelife_in(d, &["run", "r.yaml", "--dry-run"]);
    r.bad_input(&[
        &format!(
            "r.yaml:{}:10: `bearing` = adir/: adir/ is a directory",
            line_of("bearing:")
        ),
        &format!("r.yaml:{}:", line_of("measured_file")),
        "`wheels.measured_file` = pipe.csv",
        "is a FIFO (named pipe); expected a regular file",
        "`segments[0].irregularity.spectrum` = adir/",
    ]);
    // `--from-measured` naming a directory or a FIFO.
    write_file(d, "ok.yaml", GOOD);
    for p in ["adir", "pipe.csv"] {
        let r = axlelife_in(
            d,
            &[
                "plan",
                "ok.yaml",
                "--rules",
                "reprofiling-planning",
                "--from-measured",
                p,
                "--dry-run",
            ],
        );
        r.bad_input(&[&format!("`--from-measured` = {p}: is a")]);
    }
    // A simulation case's measured wheels file.
    let case = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/profiles/cases/paper-combined.yaml"
    ))
    .unwrap();
    let case = case.replace(
        "excitation:\n",
        "excitation:\n  measured_wheels_file: pipe.csv\n",
    );
    write_file(d, "case.yaml", &case);
    let r = axlelife_in(d, &["simulate", "case.yaml", "--out", "sim"]);
    r.bad_input(&[
        "case.yaml:",
        "`excitation.measured_wheels_file` = pipe.csv",
        "FIFO",
    ]);
}

#[test]
fn a_hexadecimal_number_says_what_was_written() {
    let r = run_text(&GOOD.replace("speed_kmh: 300", "speed_kmh: 0x12C"));
    r.bad_input(&[
        "r.yaml:13:16:",
        "`0x12C` is a hexadecimal integer literal (YAML reads it as 300); write numbers in decimal",
    ]);
    let r = run_text(&GOOD.replace("annual_km: 400000", "annual_km: 0o1415200"));
    r.bad_input(&["`0o1415200` is an octal integer literal (YAML reads it as 400000)"]);
}
