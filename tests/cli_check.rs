//! `axlelife check` through the real binary, on reports built here with known values.

mod common;

use axlelife::report::*;
use common::{axlelife, write_file};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn report() -> Report {
    axlelife::report::fixture::sample_report()
}

struct Fixture {
    dir: tempfile::TempDir,
    report: PathBuf,
}

impl Fixture {
    fn new() -> Self {
        Self::with_report(&serde_json::to_string_pretty(&report()).unwrap())
    }
    fn with_report(json: &str) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let report = write_file(dir.path(), "report.json", json);
        Fixture { dir, report }
    }
    fn rules(&self, yaml: &str) -> PathBuf {
        write_file(self.dir.path(), "rules.yaml", yaml)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
    /// `check --rules RULES REPORT` with extra args.
    fn check(&self, rules: &Path, extra: &[&str]) -> common::Run {
        let mut args = vec![
            "check",
            "--rules",
            rules.to_str().unwrap(),
            self.report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        axlelife(&args)
    }
    /// Checks as JSON (any exit code but 2).
    fn checks(&self, yaml: &str) -> (i32, Vec<Value>) {
        let r = self.check(&self.rules(yaml), &["--format", "json"]);
        assert_ne!(r.code, 2, "stderr: {}", r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        (r.code, v["checks"].as_array().unwrap().clone())
    }
}

/// One rule in YAML (`extra` is more `key: value` lines).
fn rule(id: &str, metric: &str, scope: &str, limit: &str, extra: &str) -> String {
    let mut s = format!(
        "  - id: {id}\n    description: test rule {id}\n    metric: {metric}\n    scope: {scope}\n    {limit}\n    source: tests\n"
    );
    for l in extra.lines().filter(|l| !l.trim().is_empty()) {
        s.push_str(&format!("    {}\n", l.trim()));
    }
    s
}

fn file(rules: &[String]) -> String {
    format!("version: 1\nname: t\nrules:\n{}", rules.concat())
}

fn find<'a>(checks: &'a [Value], id: &str) -> Vec<&'a Value> {
    checks.iter().filter(|c| c["rule_id"] == id).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

#[test]
fn every_metric_and_comparator_passes_and_fails() {
    let f = Fixture::new();
    // axlebox1_left (k = 0): expected values.
    let a1_95 = axlelife::life::iso281::a1(95.0, "r").unwrap();
    let cases: Vec<(&str, &str, f64)> = vec![
        ("l10_km", "", 5.0e6),
        ("l10_years", "", 10.0),
        ("l10_iso281_km", "", 1.1 * 5.0e6),
        ("lnm_km", "", 7.5e6),
        ("lnm_km", "reliability_pct: 95", a1_95 * 1.5 * 5.0e6),
        // Same reliability as the report: the report's value as it is.
        ("lnm_km", "reliability_pct: 90", 7.5e6),
        ("p_eq_kn", "", 50.0),
        ("peak_outer_contact_load_kn", "", 9.0),
        ("peak_contact_stress_mpa", "", 800.0),
        ("static_safety_s0", "", 9.0),
        // Both rows: 1e6·10^-2 · (1 + 0.5) at 8 kN; log-linear between 8 and 9 kN at 8.5.
        (
            "exceedance_cycles",
            "level_kn: 8\nper: 1000_km",
            1.5e6 * 10f64.powf(-2.0),
        ),
        (
            "exceedance_cycles",
            "level_kn: 8.5\nper: design_life",
            1.5e6 * 10f64.powf(-8.5 / 4.0) * 2400.0,
        ),
        ("damage_per_reprofiling_cycle", "", 0.04),
    ];
    let mut rules = Vec::new();
    for (i, (m, extra, v)) in cases.iter().enumerate() {
        for (tag, limit) in [
            ("min-pass", format!("min: {}", v * 0.9)),
            ("min-fail", format!("min: {}", v * 1.1)),
            ("max-pass", format!("max: {}", v * 1.1)),
            ("max-fail", format!("max: {}", v * 0.9)),
        ] {
            rules.push(rule(
                &format!("{m}-{i}-{tag}"),
                m,
                "axlebox1_left",
                &limit,
                extra,
            ));
        }
    }
    let (code, checks) = f.checks(&file(&rules));
    assert_eq!(code, 1);
    assert_eq!(checks.len(), cases.len() * 4);
    for (i, (m, _, v)) in cases.iter().enumerate() {
        for (tag, verdict, margin) in [
            ("min-pass", "pass", 100.0 / 9.0),
            ("min-fail", "fail", -100.0 / 11.0),
            ("max-pass", "pass", 100.0 / 11.0),
            ("max-fail", "fail", -100.0 / 9.0),
        ] {
            let id = format!("{m}-{i}-{tag}");
            let c = find(&checks, &id);
            assert_eq!(c.len(), 1, "{id}");
            let c = c[0];
            assert_eq!(c["verdict"], verdict, "{id}: {c}");
            let value = c["value"].as_f64().unwrap();
            assert!(close(value, *v), "{id}: value {value}, expected {v}");
            let got = c["margin_pct"].as_f64().unwrap();
            assert!(
                (got - margin).abs() < 1e-6,
                "{id}: margin {got} vs {margin}"
            );
            assert_eq!(c["target"], "axlebox1_left");
        }
    }
}

#[test]
fn row_metrics_at_row_scope() {
    let f = Fixture::new();
    let rules = [
        rule("l10-row", "l10_km", "axlebox1_left.row2", "min: 1.3e7", ""),
        rule(
            "peak-row",
            "peak_outer_contact_load_kn",
            "axlebox1_left.row2",
            "max: 8.4",
            "",
        ),
        rule(
            "stress-row",
            "peak_contact_stress_mpa",
            "axlebox1_left.row1",
            "max: 800",
            "",
        ),
        rule(
            "exc-row",
            "exceedance_cycles",
            "axlebox1_left.row2",
            "max: 5100",
            "level_kn: 8\nper: 1000_km",
        ),
    ];
    let (code, checks) = f.checks(&file(&rules));
    assert_eq!(code, 1);
    let get = |id: &str| find(&checks, id)[0].clone();
    assert_eq!(get("l10-row")["value"], 2.5 * 5.0e6);
    assert_eq!(get("l10-row")["verdict"], "fail");
    assert_eq!(get("peak-row")["value"], 8.5);
    assert_eq!(get("peak-row")["verdict"], "fail");
    // A value equal to the limit passes (≤ and ≥ are inclusive), margin 0.
    assert_eq!(get("stress-row")["verdict"], "pass");
    assert_eq!(get("stress-row")["margin_pct"], 0.0);
    assert!(close(
        get("exc-row")["value"].as_f64().unwrap(),
        0.5e6 * 1e-2
    ));
    assert_eq!(get("exc-row")["verdict"], "pass");
    assert_eq!(get("exc-row")["target"], "axlebox1_left.row2");
}

#[test]
fn every_scope_kind() {
    let f = Fixture::new();
    let rules = [
        rule("each", "l10_km", "each_bearing", "min: 4.1e6", ""),
        rule("worst-min", "l10_km", "worst_bearing", "min: 1e6", ""),
        rule("worst-max", "p_eq_kn", "worst_bearing", "max: 60", ""),
        rule(
            "worst-s0",
            "static_safety_s0",
            "worst_bearing",
            "min: 2",
            "",
        ),
        rule(
            "named",
            "peak_contact_stress_mpa",
            "axlebox3_right",
            "max: 1000",
            "",
        ),
        rule(
            "rows",
            "peak_outer_contact_load_kn",
            "each_row",
            "max: 11",
            "",
        ),
        rule(
            "worst-row",
            "peak_outer_contact_load_kn",
            "worst_row",
            "max: 20",
            "",
        ),
        rule("worst-row-min", "l10_km", "worst_row", "min: 1e6", ""),
        rule("one-row", "l10_km", "axlebox4_right.row1", "min: 1e6", ""),
    ];
    let (code, checks) = f.checks(&file(&rules));
    assert_eq!(code, 1);
    let targets = |id: &str| -> Vec<String> {
        find(&checks, id)
            .iter()
            .map(|c| c["target"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(targets("each"), axlelife::report::fixture::IDS.to_vec());
    let failing: Vec<String> = find(&checks, "each")
        .iter()
        .filter(|c| c["verdict"] == "fail")
        .map(|c| c["target"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        failing,
        ["axlebox2_right", "axlebox4_left", "axlebox4_right"]
    );
    assert_eq!(targets("worst-min"), ["axlebox2_right"]);
    assert_eq!(targets("worst-max"), ["axlebox4_right"]);
    assert_eq!(targets("worst-s0"), ["axlebox1_right"]);
    assert_eq!(targets("named"), ["axlebox3_right"]);
    assert_eq!(find(&checks, "named")[0]["verdict"], "fail");
    let rows = targets("rows");
    assert_eq!(rows.len(), 16);
    assert_eq!(rows[0], "axlebox1_left.row1");
    assert_eq!(rows[15], "axlebox4_right.row2");
    // Only axlebox3_right's rows exceed 11 kN (12 and 11.5 kN).
    let failing: Vec<&str> = find(&checks, "rows")
        .iter()
        .filter(|c| c["verdict"] == "fail")
        .map(|c| c["target"].as_str().unwrap())
        .collect();
    assert_eq!(failing, ["axlebox3_right.row1", "axlebox3_right.row2"]);
    assert_eq!(targets("worst-row"), ["axlebox3_right.row1"]);
    assert_eq!(targets("worst-row-min"), ["axlebox2_right.row1"]);
    assert_eq!(targets("one-row"), ["axlebox4_right.row1"]);
    // The text table labels worst scopes with the bearing they picked.
    let r = f.check(&f.path("rules.yaml"), &[]);
    assert!(
        r.stdout.contains("worst_bearing (axlebox2_right)"),
        "{}",
        r.stdout
    );
}

#[test]
fn warnings_are_shown_but_do_not_fail() {
    let f = Fixture::new();
    let warn = rule(
        "soft",
        "l10_km",
        "worst_bearing",
        "min: 4e6",
        "severity: warning",
    );
    let ok = rule("hard", "l10_km", "worst_bearing", "min: 1e6", "");
    let p = f.rules(&file(&[warn, ok]));
    let r = f.check(&p, &[]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("warning"), "{}", r.stdout);
    assert!(r.stdout.contains("1 warnings"), "{}", r.stdout);
    assert!(r.stdout.contains("source: tests"), "{}", r.stdout);
    // The same rule as an error fails; defaults.severity applies where a rule gives none.
    let hard = rule("soft", "l10_km", "worst_bearing", "min: 4e6", "");
    let r = f.check(&f.rules(&file(std::slice::from_ref(&hard))), &[]);
    assert_eq!(r.code, 1, "{}", r.stdout);
    assert!(r.stdout.contains("FAIL"), "{}", r.stdout);
    let with_default =
        file(&[hard]).replace("rules:\n", "defaults:\n  severity: warning\nrules:\n");
    let r = f.check(&f.rules(&with_default), &[]);
    assert_eq!(r.code, 0, "{}", r.stdout);
}

#[test]
fn defaults_supply_scope_reliability_and_per() {
    let f = Fixture::new();
    let text = "version: 1\ndefaults:\n  scope: axlebox1_left\n  reliability_pct: 95\n  per: 1000_km\nrules:\n  - id: a\n    description: d\n    metric: lnm_km\n    min: 1\n    source: s\n  - id: b\n    description: d\n    metric: exceedance_cycles\n    level_kn: 8\n    max: 1e9\n    source: s\n";
    let (code, checks) = f.checks(text);
    assert_eq!(code, 0);
    let a1_95 = axlelife::life::iso281::a1(95.0, "r").unwrap();
    assert!(close(
        checks[0]["value"].as_f64().unwrap(),
        a1_95 * 1.5 * 5e6
    ));
    assert!(close(checks[1]["value"].as_f64().unwrap(), 1.5e4));
    assert_eq!(checks[0]["metric"], "lnm_km(95 %)");
}

/// Write `text` as a rule file, check, and assert exit 2 with `file:line:` and every fragment.
fn assert_bad_rules(f: &Fixture, text: &str, line: usize, fragments: &[&str]) {
    let p = f.rules(text);
    let r = f.check(&p, &[]);
    let at = format!("{}:{line}:", p.display());
    let mut all = vec![at.as_str()];
    all.extend_from_slice(fragments);
    r.bad_input(&all);
}

#[test]
fn malformed_rules_exit_2_with_the_line() {
    let f = Fixture::new();
    let good =
        |limit: &str, extra: &str| file(&[rule("r1", "l10_km", "each_bearing", limit, extra)]);
    // Lines of the single rule: 4 id, 5 description, 6 metric, 7 scope, 8 limit, 9 source, 10 extra.
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("metric: l10_km", "metric: l10_miles"),
        6,
        &["unknown variant `l10_miles`", "l10_km", "exceedance_cycles"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("scope: each_bearing", "scope: every_bearing"),
        7,
        &[
            "every_bearing",
            "unknown scope",
            "each_bearing",
            "worst_row",
            ".row<1|2>",
        ],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("scope: each_bearing", "scope: axlebox3_left.row3"),
        7,
        &["unknown scope"],
    );
    // No limit: points at the rule.
    assert_bad_rules(
        &f,
        &good("severity: error", ""),
        4,
        &["needs a limit", "`min`", "`max`"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "max: 2"),
        10,
        &["either `min` or `max`, not both"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "severity: fatal"),
        10,
        &["unknown variant `fatal`", "error", "warning"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "colour: red"),
        10,
        &["unknown field `colour`"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("version: 1", "version: 2"),
        1,
        &["rule file version 2 not supported by this build (reads 1)"],
    );
    assert_bad_rules(&f, &good("min: .nan", ""), 8, &["`rules[0].min`", "finite"]);
    assert_bad_rules(&f, &good("max: .inf", ""), 8, &["`rules[0].max`", "finite"]);
    let exc = |extra: &str| file(&[rule("r1", "exceedance_cycles", "each_row", "max: 1", extra)]);
    assert_bad_rules(&f, &exc("per: 1000_km"), 4, &["needs `level_kn`"]);
    assert_bad_rules(
        &f,
        &exc("level_kn: 5"),
        4,
        &["needs `per`", "1000_km", "design_life"],
    );
    assert_bad_rules(
        &f,
        &exc("level_kn: -5\nper: 1000_km"),
        10,
        &["level_kn", "> 0"],
    );
    assert_bad_rules(
        &f,
        &exc("level_kn: 5\nper: 100_km"),
        11,
        &["unknown variant `100_km`"],
    );
    // Parameters that the metric does not take are typos, not silently ignored.
    assert_bad_rules(
        &f,
        &good("min: 1", "level_kn: 5"),
        10,
        &["only `exceedance_cycles` takes it"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "reliability_pct: 95"),
        10,
        &["only `lnm_km` takes it"],
    );
    assert_bad_rules(
        &f,
        &file(&[rule(
            "r1",
            "lnm_km",
            "each_bearing",
            "min: 1",
            "reliability_pct: 80",
        )]),
        10,
        &["reliability", "[90, 99.95]"],
    );
    // A bearing-only metric at a row scope.
    assert_bad_rules(
        &f,
        &file(&[rule("r1", "p_eq_kn", "each_row", "max: 1", "")]),
        7,
        &[
            "`p_eq_kn` has no row-level value",
            "l10_km",
            "exceedance_cycles",
        ],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("source: tests", "source: \"\""),
        9,
        &["`rules[0].source`", "guideline (not from a standard)"],
    );
    assert_bad_rules(
        &f,
        &file(&[
            rule("r1", "l10_km", "each_bearing", "min: 1", ""),
            rule("r1", "l10_km", "each_bearing", "min: 2", ""),
        ]),
        10,
        &["duplicate rule id"],
    );
    assert_bad_rules(
        &f,
        &good("min: 1", "").replace("    scope: each_bearing\n", ""),
        4,
        &["needs a scope"],
    );
    assert_bad_rules(&f, "version: 1\nrules: []\n", 2, &["at least one rule"]);
    // Several problems are reported together.
    let p = f.rules(&file(&[
        rule("r1", "l10_km", "nowhere", "min: 1", ""),
        rule("r2", "l10_km", "each_bearing", "min: .nan", ""),
    ]));
    let r = f.check(&p, &[]);
    r.bad_input(&["unknown scope", "finite"]);
    assert_eq!(r.stderr.lines().count(), 2, "{}", r.stderr);
}

#[test]
fn evaluation_problems_exit_2_naming_the_rule() {
    let f = Fixture::new();
    let p = f.rules(&file(&[
        rule("ok", "l10_km", "each_bearing", "min: 1", ""),
        rule(
            "too-high",
            "exceedance_cycles",
            "worst_bearing",
            "min: 1",
            "level_kn: 25\nper: 1000_km",
        ),
    ]));
    let r = f.check(&p, &[]);
    r.bad_input(&[
        &format!("{}:10:", p.display()),
        "rule `too-high`",
        "outside the exceedance table (1 – 20 kN)",
    ]);
    assert!(r.stdout.is_empty(), "no table on error: {}", r.stdout);
    // Axle boxes are numbered by axle (1–4) and side: axlebox6 is not a scope.
    let p = f.rules(&file(&[rule(
        "gone",
        "l10_km",
        "axlebox6_left",
        "min: 1",
        "",
    )]));
    f.check(&p, &[]).bad_input(&[
        &format!("{}:", p.display()),
        "axlebox6_left",
        "each_bearing",
    ]);
}

#[test]
fn bad_reports_exit_2() {
    let rules = file(&[rule("r1", "l10_km", "each_bearing", "min: 1", "")]);
    let mut v = serde_json::to_value(report()).unwrap();
    v["schema_version"] = 2.into();
    // A newer report may have fields this build does not know: the version is checked first.
    v["new_field"] = "x".into();
    let f = Fixture::with_report(&serde_json::to_string(&v).unwrap());
    let r = f.check(&f.rules(&rules), &[]);
    r.bad_input(&[
        "report.json",
        "schema_version 2 not supported by this build (reads 1)",
    ]);

    let f = Fixture::with_report("{\n  \"schema_version\": 1,\n  \"tool\": {,\n}\n");
    let r = f.check(&f.rules(&rules), &[]);
    r.bad_input(&["report.json:3:", "not a valid report"]);

    let mut v = serde_json::to_value(report()).unwrap();
    v["bearings"][0].as_object_mut().unwrap().remove("l10_km");
    let f = Fixture::with_report(&serde_json::to_string_pretty(&v).unwrap());
    let r = f.check(&f.rules(&rules), &[]);
    r.bad_input(&["report.json:", "missing field `l10_km`"]);

    let f = Fixture::with_report("{\"route\": {}}");
    let r = f.check(&f.rules(&rules), &[]);
    r.bad_input(&["no `schema_version`"]);

    let f = Fixture::new();
    let r = axlelife(&[
        "check",
        "--rules",
        f.rules(&rules).to_str().unwrap(),
        f.path("missing.json").to_str().unwrap(),
    ]);
    r.bad_input(&["missing.json"]);
}

/// Walk the XML with quick-xml (which checks that end tags match): well-formed, one root, and
/// (testcase name, has a failure element) in document order.
fn junit_cases(xml: &str) -> Vec<(String, bool)> {
    use quick_xml::events::{BytesStart, Event};
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut cases: Vec<(String, bool)> = Vec::new();
    let mut depth = 0i32;
    let mut roots = 0;
    let mut seen = |e: &BytesStart, depth: i32, cases: &mut Vec<(String, bool)>| {
        if depth == 0 {
            roots += 1;
        }
        match e.name().as_ref() {
            b"testcase" => {
                let name = e.try_get_attribute("name").unwrap().expect("testcase name");
                cases.push((name.unescape_value().unwrap().into_owned(), false));
            }
            b"failure" => cases.last_mut().expect("failure inside a testcase").1 = true,
            _ => {}
        }
    };
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                seen(&e, depth, &mut cases);
                depth += 1;
            }
            Event::Empty(e) => seen(&e, depth, &mut cases),
            Event::End(_) => depth -= 1,
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0, "unclosed elements");
    assert_eq!(roots, 1, "one root element");
    cases
}

#[test]
fn junit_has_one_case_per_check_and_failures_exactly_for_failing_ones() {
    let f = Fixture::new();
    let p = f.rules(&file(&[
        rule("each", "l10_km", "each_bearing", "min: 4.1e6", ""),
        rule(
            "soft",
            "p_eq_kn",
            "worst_bearing",
            "max: 55",
            "severity: warning",
        ),
        rule("named", "static_safety_s0", "axlebox1_left", "min: 2", ""),
        rule(
            "markup",
            "peak_contact_stress_mpa",
            "each_row",
            "max: 1090",
            "",
        )
        .replace("test rule markup", "stress < limit & \"quoted\""),
    ]));
    let junit = f.path("results.xml");
    let r = f.check(
        &p,
        &["--junit", junit.to_str().unwrap(), "--format", "json"],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    let out: Value = serde_json::from_str(&r.stdout).unwrap();
    let checks = out["checks"].as_array().unwrap();
    let xml = std::fs::read_to_string(&junit).unwrap();
    let cases = junit_cases(&xml);
    assert_eq!(cases.len(), checks.len());
    assert_eq!(cases.len(), 8 + 1 + 1 + 16);
    for (c, (name, failed)) in checks.iter().zip(&cases) {
        assert!(name.starts_with(c["rule_id"].as_str().unwrap()), "{name}");
        assert_eq!(*failed, c["verdict"] == "fail", "{name}");
    }
    // 3 bearings fail `each`, axlebox3_right.row1 fails `markup`; the warning is no failure.
    assert_eq!(cases.iter().filter(|c| c.1).count(), 4);
    assert!(xml.contains("failures=\"4\""), "{xml}");
    assert!(xml.contains("<system-out>warning:"), "{xml}");
    assert!(
        xml.contains("stress &lt; limit &amp; &quot;quoted&quot;"),
        "{xml}"
    );
    assert_eq!(out["summary"]["failed"], 4);
    assert_eq!(out["summary"]["warnings"], 1);
    assert_eq!(out["exit_code"], 1);
}

#[test]
fn formats_are_deterministic_and_markdown_is_a_table() {
    let f = Fixture::new();
    let p = f.rules(&file(&[
        rule("each", "l10_km", "each_bearing", "min: 4.1e6", ""),
        rule(
            "zero",
            "exceedance_cycles",
            "worst_row",
            "max: 0",
            "level_kn: 20\nper: design_life",
        ),
    ]));
    for fmt in ["text", "json", "markdown"] {
        let a = f.check(&p, &["--format", fmt]);
        let b = f.check(&p, &["--format", fmt]);
        assert_eq!(a.code, 1);
        assert_eq!(a.stdout, b.stdout, "{fmt}");
    }
    let md = f.check(&p, &["--format", "markdown"]).stdout;
    assert!(
        md.contains("| rule | scope | value | limit | margin % | verdict |"),
        "{md}"
    );
    assert!(md.contains("| `each` | axlebox2_right |"), "{md}");
    assert!(md.contains("❌"), "{md}");
    let text = f.check(&p, &[]).stdout;
    // A zero limit has no relative margin.
    assert!(text.contains("≤ 0 cycles") && text.contains("—"), "{text}");
    assert!(
        text.contains("FAILED: 9 checks, 5 passed, 4 failed, 0 warnings"),
        "{text}"
    );
    let j1 = f.path("a.xml");
    let j2 = f.path("b.xml");
    f.check(&p, &["--junit", j1.to_str().unwrap()]);
    f.check(&p, &["--junit", j2.to_str().unwrap()]);
    assert_eq!(std::fs::read(j1).unwrap(), std::fs::read(j2).unwrap());
}

#[test]
fn shipped_rules_load_and_the_strict_example_fails() {
    let f = Fixture::new();
    for name in [
        "rules/multiple-unit-guideline.yaml",
        "multiple-unit-guideline",
    ] {
        let r = axlelife(&["check", "--rules", name, f.report.to_str().unwrap()]);
        assert_eq!(r.code, 0, "{name}: {}{}", r.stdout, r.stderr);
    }
    let r = axlelife(&[
        "check",
        "--rules",
        "strict-example",
        f.report.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("FAIL"), "{}", r.stdout);
}

#[test]
fn check_time_on_a_cached_report() {
    // A report the size of a real one: 8 bearings × 2 rows × 400-level exceedance tables.
    let mut rep = report();
    for b in &mut rep.bearings {
        for r in &mut b.rows {
            r.exceedance = (1..=400)
                .map(|k| {
                    let kn = k as f64 * 0.05;
                    let per = 1e6 * 10f64.powf(-kn / 4.0);
                    ExceedancePoint {
                        level_n: kn * 1000.0,
                        cycles_per_1000_km: per,
                        cycles_design_life: per * 2400.0,
                        basis: "counted".into(),
                        level_lower_n: None,
                        level_upper_n: None,
                    }
                })
                .collect();
        }
    }
    let f = Fixture::with_report(&serde_json::to_string_pretty(&rep).unwrap());
    let junit = f.path("r.xml");
    let t = std::time::Instant::now();
    let r = axlelife(&[
        "check",
        "--rules",
        "rules/multiple-unit-guideline.yaml",
        f.report.to_str().unwrap(),
        "--junit",
        junit.to_str().unwrap(),
    ]);
    let dt = t.elapsed();
    assert_ne!(r.code, 2, "{}", r.stderr);
    let size = std::fs::metadata(&f.report).unwrap().len();
    eprintln!(
        "check of a {} kB report against rules/multiple-unit-guideline.yaml: {:.1} ms wall (process start included)",
        size / 1000,
        dt.as_secs_f64() * 1e3
    );
}

#[test]
fn a_max_exceedance_rule_above_the_table_uses_the_top_count_as_a_bound() {
    let f = Fixture::new();
    // Top of the fixture table: 20 kN, 1e6·10^-5 per 1000 km in row 1, half of it in row 2.
    let top = 1.5e6 * 10f64.powf(-20.0 / 4.0);
    let (code, checks) = f.checks(&file(&[
        rule(
            "bound-pass",
            "exceedance_cycles",
            "axlebox1_left",
            &format!("max: {}", 1.01 * top),
            "level_kn: 25\nper: 1000_km",
        ),
        rule(
            "bound-fail",
            "exceedance_cycles",
            "axlebox1_left",
            &format!("max: {}", 0.99 * top),
            "level_kn: 25\nper: 1000_km",
        ),
    ]));
    assert_eq!(code, 1);
    let pass = find(&checks, "bound-pass");
    assert!(close(pass[0]["value"].as_f64().unwrap(), top), "{pass:?}");
    assert_eq!(pass[0]["verdict"], "pass");
    assert_eq!(find(&checks, "bound-fail")[0]["verdict"], "fail");
}

#[test]
fn route_scope_checks_the_wheel_rail_metrics() {
    let f = Fixture::new();
    let (code, checks) = f.checks(&file(&[
        rule(
            "unloading",
            "wheel_unloading_ratio",
            "route",
            "max: 0.6",
            "",
        ),
        rule("off-rail", "wheel_contact_loss_pct", "route", "max: 1", ""),
        rule(
            "off-rail-worst",
            "max_wheel_contact_loss_pct",
            "route",
            "max: 5",
            "severity: warning",
        ),
    ]));
    assert_eq!(code, 1);
    assert_eq!(checks.len(), 3);
    let c = find(&checks, "unloading")[0];
    assert_eq!(c["verdict"], "fail", "{c}");
    assert!(close(c["value"].as_f64().unwrap(), 42.0 / 62.0), "{c}");
    assert_eq!(c["target"], "fixture-route");
    assert_eq!(c["scope"], "route");
    assert_eq!(find(&checks, "off-rail")[0]["verdict"], "pass");
    assert_eq!(find(&checks, "off-rail")[0]["value"], 0.0);
    assert_eq!(find(&checks, "off-rail-worst")[0]["verdict"], "pass");
    // A route metric needs `scope: route`, a bearing metric refuses it.
    let one = |f: &Fixture, id: &str, metric: &str, scope: &str, limit: &str| {
        f.check(&f.rules(&file(&[rule(id, metric, scope, limit, "")])), &[])
    };
    let r = one(&f, "a", "wheel_unloading_ratio", "each_bearing", "max: 0.6");
    r.bad_input(&["rules[0].scope", "use `scope: route`"]);
    let r = one(&f, "b", "l10_km", "route", "min: 1");
    r.bad_input(&[
        "rules[0].scope",
        "`scope: route` takes: wheel_contact_loss_pct",
    ]);
    // A report from before model revision 2 has no wheel data: a clear error, exit 2.
    let mut v = serde_json::to_value(report()).unwrap();
    v["conditions"][0]
        .as_object_mut()
        .unwrap()
        .remove("wheel_rail");
    let old = Fixture::with_report(&v.to_string());
    let r = one(&old, "c", "wheel_contact_loss_pct", "route", "max: 1");
    r.bad_input(&["rule `c`", "no wheel–rail data", "revision 2"]);
}
