//! The bad-input suite for resources and consistency, by class: bounded reading, allocation
//! budgets, limits on work, physically impossible curving, non-finite results, incomplete or
//! edited reports, checks before simulating, and located messages. Every case must exit 2 (or 0
//! where the input is valid) quickly, with a message naming the input, never a panic (the
//! common helper fails on "panicked").

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use std::path::Path;
use std::time::{Duration, Instant};

/// Run in `dir`, asserting the answer comes within `limit`.
fn timed(dir: &Path, args: &[&str], limit: Duration) -> common::Run {
    let t = Instant::now();
    let r = axlelife_in(dir, args);
    let took = t.elapsed();
    assert!(
        took < limit,
        "{args:?} took {took:?} (limit {limit:?}); stderr {}",
        r.stderr
    );
    r
}

fn quick(dir: &Path, args: &[&str]) -> common::Run {
    timed(dir, args, Duration::from_secs(20))
}

fn builtin(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

fn sealed_report_json() -> String {
    let mut r = axlelife::report::fixture::sample_report();
    axlelife::report::verify::seal(&mut r);
    serde_json::to_string_pretty(&r).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Bounded reading: devices, FIFOs, directories, files beyond the size limit.

#[cfg(unix)]
fn fifo(dir: &Path, name: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    let ok = std::process::Command::new("mkfifo")
        .arg(&p)
        .status()
        .expect("mkfifo")
        .success();
    assert!(ok, "mkfifo failed");
    p
}

#[cfg(unix)]
#[test]
fn devices_and_fifos_are_refused_without_reading() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let report = write_file(dir, "report.json", &sealed_report_json());
    let report = report.to_str().unwrap();
    let f = fifo(dir, "pipe");
    let f = f.to_str().unwrap();
    for src in ["/dev/zero", "/dev/urandom", f] {
        let cases: Vec<Vec<&str>> = vec![
            vec!["bearing", "--bearing", src, "--radial-kn", "40"],
            vec!["track-receptance", "--track", src, "--json"],
            vec!["check", "--rules", src, report],
            vec!["check", "--rules", "multiple-unit-guideline", src],
            vec!["rainflow", src, "--json"],
            vec!["psd", src, "--column", "vertical_mm", "--out", "p.csv"],
            vec!["life", "--spectrum", src],
            vec!["run", src, "--dry-run"],
        ];
        for args in cases {
            let r = timed(dir, &args, Duration::from_secs(10));
            r.bad_input(&[src, "expected a regular file"]);
        }
    }
    // A directory too.
    let r = quick(dir, &["rainflow", dir.to_str().unwrap()]);
    r.bad_input(&["is a directory"]);
}

#[test]
fn files_beyond_the_size_limit_are_refused_with_the_figures() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let mut big = builtin("profiles/bearings/tbu-130x240x160.yaml");
    big.push_str(&format!("# {}\n", "x".repeat(17 * 1024 * 1024)));
    let p = write_file(dir, "big.yaml", &big);
    let r = quick(
        dir,
        &[
            "bearing",
            "--bearing",
            p.to_str().unwrap(),
            "--radial-kn",
            "40",
        ],
    );
    r.bad_input(&["big.yaml", "17.0 MiB", "limit of 16.0 MiB"]);
}

#[cfg(unix)]
#[test]
fn a_cache_entry_that_is_not_a_regular_file_is_skipped_and_reported() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let route = SmallRoute {
        polygon: SmallRoute::worn_polygon(),
        window_s: 0.05,
        settle_s: 0.05,
        ..Default::default()
    };
    let f = write_file(dir, "small.yaml", &route.yaml());
    let f = f.to_str().unwrap();
    let dry = quick(dir, &["run", f, "--dry-run"]);
    assert_eq!(dry.code, 0, "{}", dry.stderr);
    let id = dry.stdout.split_whitespace().next().unwrap().to_string();
    let cache = dir.join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    fifo(&cache, &format!("{id}.json"));
    let r = timed(
        dir,
        &[
            "run",
            f,
            "--cache-dir",
            "cache",
            "--out",
            "out",
            "--threads",
            "1",
        ],
        Duration::from_secs(600),
    );
    assert_eq!(r.code, 0, "stderr {}", r.stderr);
    let rep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/report.json")).unwrap())
            .unwrap();
    let corrupt = rep["timing"]["corrupt_cache_entries"].to_string();
    assert!(corrupt.contains(&id), "{corrupt}");
    assert!(
        r.stderr.contains(&id) && r.stderr.contains("FIFO") && r.stderr.contains("regular file"),
        "{}",
        r.stderr
    );
    // The FIFO is not ours to replace: it is left as it was, and the result is not cached.
    use std::os::unix::fs::FileTypeExt;
    let entry = cache.join(format!("{id}.json"));
    assert!(std::fs::symlink_metadata(&entry)
        .unwrap()
        .file_type()
        .is_fifo());
}

// ---------------------------------------------------------------------------------------------
// Allocations sized up front against the memory budget.

fn load_series(dir: &Path) -> String {
    let mut s = String::from("t,load_n\n");
    for i in 0..200 {
        let x = ((i as f64) * 0.7).sin() * 1e4 + (i % 7) as f64 * 300.0;
        s.push_str(&format!("{i},{x}\n"));
    }
    write_file(dir, "load.csv", &s)
        .to_string_lossy()
        .into_owned()
}

#[test]
fn histogram_sizes_beyond_the_budget_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let f = load_series(dir);
    for (flag, value, expect) in [
        ("--bin-width", "1e-3", "memory budget"),
        ("--bin-width", "1e-12", "memory budget"),
        ("--bin-width", "1e-300", "overflows"),
        ("--bins", "100000", "memory budget"),
    ] {
        let r = quick(
            dir,
            &["rainflow", &f, "--column", "load_n", flag, value, "--json"],
        );
        r.bad_input(&[flag, expect]);
        if expect == "memory budget" {
            r.bad_input(&["GiB", "1.0 GiB"]);
        }
    }
    // Within the budget it works, and says 0 cells outside.
    let r = quick(
        dir,
        &[
            "rainflow",
            &f,
            "--column",
            "load_n",
            "--bin-width",
            "10",
            "--json",
        ],
    );
    let v = r.json();
    assert_eq!(v["binning"]["outside"], 0.0);
    assert!(v["total_count"].as_f64().unwrap() > 0.0);
}

// ---------------------------------------------------------------------------------------------
// Limits on work: nesting, segments, conditions, threads, channels.

#[test]
fn deeply_nested_yaml_is_refused_at_once() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    for (name, text) in [
        ("flow.yaml", format!("name: {}", "[".repeat(100_000))),
        (
            "block.yaml",
            (0..3_000)
                .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
                .collect::<String>(),
        ),
    ] {
        let p = write_file(dir, name, &text);
        let r = timed(
            dir,
            &[
                "bearing",
                "--bearing",
                p.to_str().unwrap(),
                "--radial-kn",
                "1",
            ],
            Duration::from_secs(5),
        );
        r.bad_input(&[name, "nesting deeper than 64 levels"]);
    }
}

fn route_with_segments(n: usize, load_states: usize) -> String {
    let mut s = String::from(
        "name: many\nvehicle: crh-paper\nbearing: tbu-130x240x160\ntrack: crts2-slab\n\
         service: {annual_km: 400000, design_life_km: 2000000}\nload_states:\n",
    );
    for i in 0..load_states {
        s.push_str(&format!("  - {{name: l{i}, payload_kg: {i}, share: 1}}\n"));
    }
    s.push_str("wheels: {reprofiling_interval_km: 100000}\nsegments:\n");
    for i in 0..n {
        s.push_str(&format!(
            "  - {{name: s{i}, length_km: 1, speed_kmh: {}, irregularity: {{spectrum: cn-hsr-ballastless}}}}\n",
            100 + i % 300
        ));
    }
    s
}

#[test]
fn too_many_segments_or_conditions_are_refused_quickly() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let p = write_file(dir, "segs.yaml", &route_with_segments(60_000, 1));
    let r = timed(
        dir,
        &["run", p.to_str().unwrap(), "--dry-run"],
        Duration::from_secs(10),
    );
    r.bad_input(&["segs.yaml", "segments", "at most 10000 segments"]);
    // 5000 segments × 100 load states × 5 polygon states: 2.5 million conditions.
    let p = write_file(dir, "conds.yaml", &route_with_segments(5000, 100));
    let r = timed(
        dir,
        &["run", p.to_str().unwrap(), "--dry-run"],
        Duration::from_secs(10),
    );
    r.bad_input(&["conds.yaml", "simulated conditions", "limit of 100000"]);
    // Below the limits, a dry run of many conditions is linear (no quadratic pass).
    let p = write_file(dir, "ok.yaml", &route_with_segments(2000, 4));
    let r = timed(
        dir,
        &["run", p.to_str().unwrap(), "--dry-run"],
        Duration::from_secs(20),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("conditions"), "{}", r.stdout);
}

#[test]
fn thread_counts_beyond_a_multiple_of_the_cores_are_refused() {
    let d = tempfile::tempdir().unwrap();
    for n in ["0", "100000"] {
        let r = quick(
            d.path(),
            &["run", "reference-hsr", "--threads", n, "--out", "o"],
        );
        r.bad_input(&["--threads", n, "4 per core"]);
    }
}

fn case_with_channels(channels: &[&str]) -> String {
    let base = builtin("profiles/cases/wheelset-smooth.yaml");
    let mut out = String::new();
    let mut in_output = false;
    for l in base.lines() {
        if l.starts_with("output:") {
            in_output = true;
            out.push_str(l);
            out.push('\n');
            continue;
        }
        if in_output && l.trim_start().starts_with("channels:") {
            out.push_str("  channels:\n");
            for c in channels {
                out.push_str(&format!("    - {c}\n"));
            }
            continue;
        }
        if in_output && l.starts_with("    - ") {
            continue;
        }
        if !l.starts_with(' ') {
            in_output = false;
        }
        out.push_str(l);
        out.push('\n');
    }
    out
}

#[test]
fn duplicate_channels_are_found_at_their_line_before_simulating() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let text = case_with_channels(&["wheel_rail_force", "wheel_rail_force"]);
    let line = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.trim() == "- wheel_rail_force")
        .nth(1)
        .map(|(i, _)| i + 1)
        .unwrap();
    let p = write_file(dir, "case.yaml", &text);
    let r = quick(dir, &["simulate", p.to_str().unwrap(), "--out", "o"]);
    r.bad_input(&[
        &format!("case.yaml:{line}:"),
        "output.channels[1]",
        "duplicate channel",
    ]);
    let many = vec!["wheel_rail_force"; 100_000];
    let p = write_file(dir, "many.yaml", &case_with_channels(&many));
    let r = timed(
        dir,
        &["simulate", p.to_str().unwrap(), "--out", "o"],
        Duration::from_secs(10),
    );
    r.bad_input(&["many.yaml", "output.channels", "at most 1000 channels"]);
}

// ---------------------------------------------------------------------------------------------
// Physically impossible curving: refused from the inputs, in well under a second.

#[test]
fn a_curve_beyond_what_the_contact_carries_is_refused_before_simulating() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let route = SmallRoute {
        segments: vec![("tight", 1.0, 450.0, 1.0)],
        curve: Some((150.0, "left")),
        ..Default::default()
    };
    let p = write_file(dir, "tight.yaml", &route.yaml());
    let text = route.yaml();
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("speed_kmh:"))
        .unwrap()
        + 1;
    let r = timed(
        dir,
        &["run", p.to_str().unwrap(), "--no-cache", "--out", "o"],
        Duration::from_secs(5),
    );
    r.bad_input(&[
        &format!("tight.yaml:{line}:"),
        "segments[0].speed_kmh",
        "uncompensated lateral acceleration 104.",
        "m/s²",
        "km/h in this curve",
    ]);
    // The same curve at a speed it can carry passes the check (dry run).
    let ok = SmallRoute {
        segments: vec![("tight", 1.0, 80.0, 1.0)],
        curve: Some((150.0, "left")),
        ..Default::default()
    };
    let p = write_file(dir, "ok.yaml", &ok.yaml());
    let r = quick(dir, &["run", p.to_str().unwrap(), "--dry-run"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// Non-finite results: exit 2 naming the input, never inf/NaN in an output.

#[test]
fn overflowing_results_fail_naming_the_input() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let f = write_file(dir, "huge.csv", "load_n\n-1e308\n1e308\n-1e308\n1e308\n");
    let f = f.to_str().unwrap();
    let r = quick(dir, &["rainflow", f, "--json"]);
    r.bad_input(&["huge.csv", "column load_n", "-1e308", "overflow"]);
    let r = quick(dir, &["exceedance", f, "--out", "e.csv"]);
    r.bad_input(&["huge.csv", "overflow"]);

    let f = load_series(dir);
    let r = quick(
        dir,
        &[
            "exceedance",
            &f,
            "--column",
            "load_n",
            "--per-km",
            "1e-300",
            "--extrapolate-km",
            "1e300",
            "--out",
            "e.csv",
        ],
    );
    r.bad_input(&["--extrapolate-km / --per-km", "1e300 / 1e-300"]);
    assert!(!dir.join("e.csv").exists());

    let s = write_file(
        dir,
        "spec.csv",
        "radial_n,axial_n,revolutions\n50000,5000,1e308\n60000,5000,1e308\n",
    );
    let r = quick(dir, &["life", "--spectrum", s.to_str().unwrap()]);
    r.bad_input(&["spec.csv", "column revolutions", "float range"]);
}

#[test]
fn totals_print_no_negative_zero() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let f = write_file(dir, "flat.csv", "load_n\n5\n5\n5\n");
    let r = quick(dir, &["rainflow", f.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("total count 0)"), "{}", r.stdout);
    assert!(!r.stdout.contains("-0"), "{}", r.stdout);
}

// ---------------------------------------------------------------------------------------------
// Reports: complete, consistent, unedited; otherwise exit 2 (not a rule failure).

fn check(dir: &Path, json: &str) -> common::Run {
    let p = write_file(dir, "report.json", json);
    quick(
        dir,
        &[
            "check",
            "--rules",
            "multiple-unit-guideline",
            p.to_str().unwrap(),
        ],
    )
}

#[test]
fn incomplete_inconsistent_or_edited_reports_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let good = sealed_report_json();
    let r = check(dir, &good);
    assert_ne!(r.code, 2, "{}", r.stderr);
    assert!(!r.stderr.contains("note:"), "{}", r.stderr);

    let base: serde_json::Value = serde_json::from_str(&good).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = base.clone();
        f(&mut v);
        serde_json::to_string_pretty(&v).unwrap()
    };
    // Five of the eight bearings removed (with and without the seal).
    let cut = |v: &mut serde_json::Value| {
        v["bearings"].as_array_mut().unwrap().truncate(3);
        v["worst_bearing"] = "axlebox2_left".into();
    };
    check(dir, &edit(&cut)).bad_input(&["report.json", "incomplete", "axlebox4_right"]);
    check(
        dir,
        &edit(&|v| {
            cut(v);
            let o = v.as_object_mut().unwrap();
            o.remove("coverage");
            o.remove("content_digest");
        }),
    )
    .bad_input(&["incomplete"]);
    // Duplicate ids.
    check(
        dir,
        &edit(&|v| {
            let b0 = v["bearings"][0].clone();
            v["bearings"][1] = b0;
        }),
    )
    .bad_input(&["bearings[1].id", "repeated bearing id"]);
    // worst_bearing naming no bearing.
    check(dir, &edit(&|v| v["worst_bearing"] = "axlebox9_left".into()))
        .bad_input(&["worst_bearing", "names no bearing"]);
    // Negative and zero lives: invalid (2), not a rule failure (1).
    for x in [-5.0, 0.0] {
        let mut r = axlelife::report::fixture::sample_report();
        r.bearings[3].l10_km = x;
        let r = check(dir, &serde_json::to_string_pretty(&r).unwrap());
        r.bad_input(&["bearings[3].l10_km", "finite number > 0"]);
    }
    // An edited value with the seal intact.
    check(dir, &edit(&|v| v["bearings"][0]["l10_km"] = 9.9e9.into()))
        .bad_input(&["content_digest", "edited"]);
    // Timing may differ (it is excluded from the digest).
    let r = check(dir, &edit(&|v| v["timing"]["wall_time_s"] = 123.0.into()));
    assert_ne!(r.code, 2, "{}", r.stderr);
    // A current report whose seal (digest and coverage) was removed is refused.
    check(
        dir,
        &edit(&|v| {
            v["tool"]["model_revision"] = axlelife::provenance::MODEL_REVISION.into();
            let m = v.as_object_mut().unwrap();
            m.remove("content_digest");
            m.remove("coverage");
        }),
    )
    .bad_input(&["content_digest", "both were removed"]);
    // An unsealed (older) report is read with a note.
    let old = serde_json::to_string_pretty(&axlelife::report::fixture::sample_report()).unwrap();
    let r = check(dir, &old);
    assert_ne!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("no content digest"), "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// Checks before simulating; report folder names.

#[test]
fn bad_output_folders_and_route_names_are_refused_before_simulating() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let route = SmallRoute::default();
    let p = write_file(dir, "small.yaml", &route.yaml());
    let p = p.to_str().unwrap();
    write_file(dir, "afile", "x");
    let r = quick(dir, &["run", p, "--no-cache", "--out", "afile"]);
    r.bad_input(&["--out", "afile", "not a directory"]);
    let r = quick(dir, &["run", p, "--no-cache", "--out", "afile/sub"]);
    r.bad_input(&["--out", "afile/sub", "cannot create"]);
    for name in ["..", ".", ".hidden", "a/b", "../up"] {
        let text = route
            .yaml()
            .replace("name: small", &format!("name: {name:?}"));
        let f = write_file(dir, "named.yaml", &text);
        let r = quick(dir, &["run", f.to_str().unwrap(), "--dry-run"]);
        r.bad_input(&["named.yaml:1:", "`name`", "report folder"]);
    }
}

// ---------------------------------------------------------------------------------------------
// Located messages.

#[test]
fn yaml_problems_are_located() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let base = builtin("profiles/bearings/tbu-130x240x160.yaml");
    let bearing = |name: &str, text: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        quick(
            dir,
            &[
                "bearing",
                "--bearing",
                p.to_str().unwrap(),
                "--radial-kn",
                "40",
            ],
        )
    };
    let lines = base.lines().count();
    // A duplicate key at its own line.
    let dup = format!("{base}rollers_per_row: 17\n");
    bearing("dup.yaml", dup.as_bytes()).bad_input(&[
        &format!("dup.yaml:{}:", lines + 1),
        "duplicate key `rollers_per_row`",
    ]);
    // A NUL byte and a non-UTF-8 byte at their line.
    let mut nul = base.clone().into_bytes();
    nul.extend_from_slice(b"# a\0b\n");
    bearing("nul.yaml", &nul).bad_input(&[&format!("nul.yaml:{}:4", lines + 1), "NUL byte"]);
    let mut bad = base.clone().into_bytes();
    bad.extend_from_slice(b"# caf\xe9\n");
    bearing("latin1.yaml", &bad)
        .bad_input(&[&format!("latin1.yaml:{}:6", lines + 1), "not valid UTF-8"]);
    // A byte-order mark is accepted.
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend_from_slice(base.as_bytes());
    let r = bearing("bom.yaml", &bom);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // An unknown tag is refused.
    let tagged = base.replacen("rollers_per_row: 17", "rollers_per_row: !custom 17", 1);
    bearing("tag.yaml", tagged.as_bytes()).bad_input(&["tag.yaml:", "unknown YAML tag `!custom`"]);
    // A missing component file is reported at the route field that named it.
    let route = SmallRoute::default()
        .yaml()
        .replace("vehicle: crh-paper", "vehicle: ./no-such-vehicle.yaml");
    let p = write_file(dir, "route.yaml", &route);
    quick(dir, &["run", p.to_str().unwrap(), "--dry-run"]).bad_input(&[
        "route.yaml:2:",
        "`vehicle`",
        "no-such-vehicle.yaml",
    ]);
}

#[test]
fn csv_problems_are_located_without_library_internals() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let run = |name: &str, text: &str| {
        let p = write_file(dir, name, text);
        quick(
            dir,
            &[
                "rainflow",
                p.to_str().unwrap(),
                "--column",
                "load_n",
                "--json",
            ],
        )
    };
    // The cell's real line (comments counted) and column.
    let r = run("bad.csv", "# c\nt,load_n\n0,1\n\n1,abc\n");
    r.bad_input(&["bad.csv:5:2:", "column load_n", "abc"]);
    // A ragged row: our words, not polars'.
    let r = run("ragged.csv", "t,load_n\n0,1\n1,2,3\n");
    r.bad_input(&["ragged.csv:3:", "3 cells", "2 columns"]);
    assert!(!r.stderr.contains("truncate_ragged_lines"), "{}", r.stderr);
    // A 10 MB cell is not echoed in full.
    let long = format!("t,load_n\n0,{}\n", "9x".repeat(5_000_000));
    let r = run("long.csv", &long);
    r.bad_input(&["long.csv:2:2:", "characters"]);
    assert!(r.stderr.len() < 2000, "{} bytes of stderr", r.stderr.len());
    // Non-finite values.
    for v in ["inf", "-inf", "NaN", "1e400"] {
        let r = run("nonfinite.csv", &format!("t,load_n\n0,1\n1,{v}\n"));
        r.bad_input(&["nonfinite.csv:3:2:", "finite"]);
    }
}

#[test]
fn values_in_messages_are_compact() {
    let d = tempfile::tempdir().unwrap();
    let r = quick(d.path(), &["bearing", "--radial-kn", "1e308"]);
    r.bad_input(&["--radial-kn", "1e308"]);
    assert!(!r.stderr.contains("000000000000"), "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// Boundary values that are valid, and values that are refused with their range.

#[test]
fn boundaries_and_ranges() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    // Zero load is a valid load without gravity (every roller unloaded); with gravity a load
    // below a few times the rollers' weight is refused with the figure, not a solver failure.
    let r = quick(
        dir,
        &["bearing", "--radial-kn", "0", "--no-gravity", "--json"],
    );
    let v = r.json();
    assert_eq!(v["q_max_n"], 0.0, "{v}");
    let r = quick(dir, &["bearing", "--radial-kn", "0"]);
    r.bad_input(&["--radial-kn", "rollers' own weight", "--no-gravity"]);
    let r = quick(dir, &["bearing", "--radial-kn", "0.05", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // A sub-millimetre polygon order is refused with the limit.
    let route = SmallRoute::default()
        .yaml()
        .replace("order: 20", "order: 4000000000");
    let p = write_file(dir, "poly.yaml", &route);
    quick(dir, &["run", p.to_str().unwrap(), "--dry-run"]).bad_input(&[
        "poly.yaml:",
        "wheels.polygon[0].order",
        "[1, 1000]",
    ]);
    // A fastener stiffness of 1e300 is refused with its range.
    let track = builtin("profiles/tracks/crts2-slab.yaml").replacen(
        "vertical: {stiffness_n_per_m: 6.0e7",
        "vertical: {stiffness_n_per_m: 1e300",
        1,
    );
    let p = write_file(dir, "track.yaml", &track);
    quick(
        dir,
        &["track-receptance", "--track", p.to_str().unwrap(), "--json"],
    )
    .bad_input(&[
        "track.yaml:",
        "fastener.vertical.stiffness_n_per_m",
        "1e300",
        "(0, 1e11]",
    ]);
    // An invalid --component is refused even without --against.
    let prof = write_file(
        dir,
        "prof.csv",
        "distance_m,vertical_mm\n0,0\n1,1\n2,0\n3,1\n",
    );
    quick(
        dir,
        &[
            "psd",
            prof.to_str().unwrap(),
            "--column",
            "vertical_mm",
            "--component",
            "sideways",
            "--out",
            "p.csv",
        ],
    )
    .bad_input(&["--component", "sideways", "unknown component"]);
}
