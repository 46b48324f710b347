//! `axlelife diff` and `check --baseline` end to end through the real binary, on the shipped
//! reference report (`reports/reference-hsr/report.json`) and modified, re-sealed copies of it.

mod common;
use axlelife::report::Report;
use common::{axlelife, write_file};
use serde_json::Value;
use std::path::{Path, PathBuf};

const REFERENCE: &str = "reports/reference-hsr/report.json";

fn reference() -> Report {
    axlelife::rules::read_report(Path::new(REFERENCE)).unwrap()
}

/// Write `r` sealed (coverage and digest recomputed, as `run` writes it).
fn write_report(dir: &Path, name: &str, r: &Report) -> PathBuf {
    let mut r = r.clone();
    axlelife::report::verify::seal(&mut r);
    write_file(dir, name, &serde_json::to_string_pretty(&r).unwrap())
}

/// The reference with every life of one bearing (and its rows) scaled by `f`.
fn with_lives_scaled(id: &str, f: f64) -> Report {
    let mut r = reference();
    for b in r.bearings.iter_mut().filter(|b| b.id == id) {
        b.l10_km *= f;
        b.l10_years *= f;
        b.lnm_km *= f;
        for row in &mut b.rows {
            row.l10_km *= f;
        }
    }
    // Keep `worst_bearing` consistent (the consistency check of every reader).
    r.worst_bearing = r
        .bearings
        .iter()
        .min_by(|a, b| a.l10_km.total_cmp(&b.l10_km))
        .unwrap()
        .id
        .clone();
    r
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_report_against_itself_changes_nothing() {
    let r = axlelife(&[
        "diff",
        REFERENCE,
        REFERENCE,
        "--max-l10-drop-pct",
        "0",
        "--format",
        "json",
    ]);
    let v = r.json();
    assert_eq!(v["kind"], "axlelife-report-diff");
    assert_eq!(v["comparable"], true);
    assert_eq!(v["exit_code"], 0);
    let bearings = v["bearings"].as_array().unwrap();
    assert_eq!(bearings.len(), 8);
    for b in bearings {
        // 11 bearing figures, 3 per row, every change 0.
        assert_eq!(b["figures"].as_array().unwrap().len(), 11);
        assert_eq!(b["rows"].as_array().unwrap().len(), 2);
        for f in b["figures"].as_array().unwrap().iter().chain(
            b["rows"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|r| r["figures"].as_array().unwrap()),
        ) {
            assert_eq!(f["change"], 0.0, "{f}");
        }
    }
    assert_eq!(v["largest_l10_drop_pct"], 0.0);
    assert!(v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n == "same inputs (input_digest)"));
    // Text and Markdown.
    let t = axlelife(&["diff", REFERENCE, REFERENCE]);
    assert_eq!(t.code, 0, "{}", t.stderr);
    assert!(t.stdout.contains("axlebox2_right.row1"), "{}", t.stdout);
    assert!(t.stdout.contains("no threshold given"), "{}", t.stdout);
    let m = axlelife(&["diff", REFERENCE, REFERENCE, "--format", "markdown"]);
    assert!(
        m.stdout
            .contains("| target | figure | base | new | change |"),
        "{}",
        m.stdout
    );
    // Deterministic.
    assert_eq!(t.stdout, axlelife(&["diff", REFERENCE, REFERENCE]).stdout);
}

#[test]
fn a_life_drop_beyond_the_threshold_exits_1_and_fails_in_junit() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // axlebox3_left loses 8 % of its lives.
    let new = write_report(dir, "new.json", &with_lives_scaled("axlebox3_left", 0.92));
    let junit = dir.join("diff.xml");
    let r = axlelife(&[
        "diff",
        REFERENCE,
        s(&new),
        "--max-l10-drop-pct",
        "5",
        "--junit",
        s(&junit),
        "--format",
        "json",
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["exit_code"], 1);
    let targets: Vec<&str> = v["failures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["target"].as_str().unwrap())
        .collect();
    assert_eq!(
        targets,
        ["axlebox3_left", "axlebox3_left.row1", "axlebox3_left.row2"]
    );
    let drop = v["failures"][0]["drop_pct"].as_f64().unwrap();
    assert!((drop - 8.0).abs() < 1e-9, "{drop}");
    let b = &v["bearings"][4];
    assert_eq!(b["id"], "axlebox3_left");
    assert_eq!(b["figures"][0]["figure"], "l10_km");
    assert!((b["figures"][0]["change_pct"].as_f64().unwrap() + 8.0).abs() < 1e-9);
    // P_eq unchanged.
    assert_eq!(b["figures"][6]["figure"], "p_eq_n");
    assert_eq!(b["figures"][6]["change"], 0.0);
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<testcase ").count(), 24);
    assert_eq!(xml.matches("<failure ").count(), 3);
    assert!(
        xml.contains("name=\"l10_km drop @ axlebox3_left\""),
        "{xml}"
    );
    // Within a 10 % threshold: passes; text says so.
    let ok = axlelife(&["diff", REFERENCE, s(&new), "--max-l10-drop-pct", "10"]);
    assert_eq!(ok.code, 0, "{}", ok.stdout);
    assert!(
        ok.stdout.contains("passed: no l10_km drops more than 10 %"),
        "{}",
        ok.stdout
    );
    let failed = axlelife(&["diff", REFERENCE, s(&new), "--max-l10-drop-pct", "5"]);
    assert!(
        failed.stdout.contains("FAILED: 3 l10_km figure(s)"),
        "{}",
        failed.stdout
    );
    // A rise is never a failure.
    let better = write_report(dir, "better.json", &with_lives_scaled("axlebox1_left", 1.5));
    assert_eq!(
        axlelife(&["diff", REFERENCE, s(&better), "--max-l10-drop-pct", "0"]).code,
        0
    );
    // Bad threshold.
    axlelife(&["diff", REFERENCE, REFERENCE, "--max-l10-drop-pct=-3"])
        .bad_input(&["--max-l10-drop-pct"]);
}

#[test]
fn reports_that_are_not_comparable_exit_2_saying_why() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut rev = reference();
    let base_rev = rev.tool.model_revision;
    rev.tool.model_revision += 1;
    let rev = write_report(dir, "rev.json", &rev);
    let rev_msg = format!(
        "different simulation-model revision: base {base_rev}, new {}",
        base_rev + 1
    );
    let mut method = reference();
    method.method = "something else".into();
    let method = write_report(dir, "method.json", &method);
    let mut bearing = reference();
    bearing.bearing = "my-bearing.yaml".into();
    let bearing = write_report(dir, "bearing.json", &bearing);
    for (p, want) in [
        (&rev, rev_msg.as_str()),
        (&method, "different life method"),
        (
            &bearing,
            "different bearings: base bearing `tbu-130x240x160`, new bearing `my-bearing.yaml`",
        ),
    ] {
        axlelife(&["diff", REFERENCE, s(p), "--max-l10-drop-pct", "5"])
            .bad_input(&["not comparable", want]);
    }
    // An edited report (digest no longer matches) is refused as by `check`.
    let text =
        std::fs::read_to_string(REFERENCE)
            .unwrap()
            .replacen("\"l10_km\": ", "\"l10_km\": 1", 1);
    let edited = write_file(dir, "edited.json", &text);
    axlelife(&["diff", REFERENCE, s(&edited)]).bad_input(&["content_digest"]);
}

#[test]
fn check_baseline_rules() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let rules = write_file(
        dir,
        "baseline.yaml",
        "version: 1\nname: baseline\nrules:\n  - id: l10-no-regression\n    description: No bearing loses more than 5 % of its L10 against the baseline.\n    metric: l10_km\n    scope: each_bearing\n    max_drop_pct_vs_baseline: 5\n    source: \"guideline (not from a standard): CI regression gate\"\n  - id: stress-no-rise\n    description: The peak contact stress rises by at most 2 %.\n    metric: peak_contact_stress_mpa\n    scope: worst_row\n    max_rise_pct_vs_baseline: 2\n    severity: warning\n    source: test\n",
    );
    let new = write_report(dir, "new.json", &with_lives_scaled("axlebox3_left", 0.92));
    // Against itself: passes.
    let same = axlelife(&[
        "check",
        "--rules",
        s(&rules),
        REFERENCE,
        "--baseline",
        REFERENCE,
        "--format",
        "json",
    ]);
    assert_eq!(same.code, 0, "{}\n{}", same.stdout, same.stderr);
    let v: Value = serde_json::from_str(&same.stdout).unwrap();
    let checks = v["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 9);
    assert_eq!(checks[0]["metric"], "l10_km drop vs baseline");
    assert_eq!(checks[0]["unit"], "%");
    assert_eq!(checks[0]["value"], 0.0);
    // The 8 % drop fails (exit 1) on axlebox3_left only, with JUnit.
    let junit = dir.join("r.xml");
    let bad = axlelife(&[
        "check",
        "--rules",
        s(&rules),
        s(&new),
        "--baseline",
        REFERENCE,
        "--format",
        "json",
        "--junit",
        s(&junit),
    ]);
    assert_eq!(bad.code, 1, "{}", bad.stderr);
    let v: Value = serde_json::from_str(&bad.stdout).unwrap();
    let failed: Vec<&Value> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["verdict"] == "fail")
        .collect();
    assert_eq!(failed.len(), 1, "{v}");
    assert_eq!(failed[0]["target"], "axlebox3_left");
    assert!((failed[0]["value"].as_f64().unwrap() - 8.0).abs() < 1e-9);
    assert_eq!(failed[0]["limit"], 5.0);
    assert!(std::fs::read_to_string(&junit)
        .unwrap()
        .contains("<failure "));
    let text = axlelife(&[
        "check",
        "--rules",
        s(&rules),
        s(&new),
        "--baseline",
        REFERENCE,
    ]);
    assert_eq!(text.code, 1);
    assert!(
        text.stdout.contains("l10_km drop vs baseline"),
        "{}",
        text.stdout
    );
    // Without --baseline: exit 2 saying what is missing.
    axlelife(&["check", "--rules", s(&rules), REFERENCE]).bad_input(&[
        "baseline.yaml:",
        "l10-no-regression",
        "--baseline",
    ]);
    // Not comparable baseline: exit 2.
    let mut rev = reference();
    rev.tool.model_revision = 3;
    let rev = write_report(dir, "rev.json", &rev);
    axlelife(&[
        "check",
        "--rules",
        s(&rules),
        REFERENCE,
        "--baseline",
        s(&rev),
    ])
    .bad_input(&["not comparable", "model revision"]);
    // Bad rule files: two limits, or a negative percentage.
    let two = write_file(
        dir,
        "two.yaml",
        "version: 1\nrules:\n  - id: a\n    description: d\n    metric: l10_km\n    scope: each_bearing\n    min: 1\n    max_drop_pct_vs_baseline: 5\n    source: s\n",
    );
    axlelife(&[
        "check",
        "--rules",
        s(&two),
        REFERENCE,
        "--baseline",
        REFERENCE,
    ])
    .bad_input(&[
        "two.yaml:",
        "max_drop_pct_vs_baseline",
        "one limit per rule",
    ]);
    let neg = write_file(
        dir,
        "neg.yaml",
        "version: 1\nrules:\n  - id: a\n    description: d\n    metric: l10_km\n    scope: each_bearing\n    max_drop_pct_vs_baseline: -5\n    source: s\n",
    );
    axlelife(&[
        "check",
        "--rules",
        s(&neg),
        REFERENCE,
        "--baseline",
        REFERENCE,
    ])
    .bad_input(&["neg.yaml:", "max_drop_pct_vs_baseline", "[0, 1000]"]);
}
