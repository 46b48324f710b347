//! Rules over an uncertainty study end to end: `quantile:` and `min_pass_probability:` rules
//! judged by `uncertainty --rules` (exit 1 on a failure), the same verdicts from `check` of the
//! written uncertainty.json, an edited sample refused, commands that judge one report refusing
//! such rules before any simulation, and `plan --uncertainty`'s recommendation over the samples.

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use serde_json::Value;

const SAMPLES: &str = "4";

fn route() -> String {
    let r = SmallRoute {
        name: "small-uq-rules",
        seed: 11,
        polygon_grid_km: 50_000.0,
        segments: vec![("line", 10.0, 250.0, 1.0)],
        ..SmallRoute::default()
    }
    .yaml();
    format!(
        "{r}uncertainty:\n  inputs:\n    \
         - {{path: bearing.radial_clearance_um, distribution: uniform, low: 0, high: 60}}\n"
    )
}

/// A rule file: `l10-p25` (quantile 25 of the worst bearing's L10 ≥ `p25_min` km),
/// `l10-share` (each bearing's L10 ≥ 2e6 km in at least 75 % of the samples) and
/// `stress-all` (the plain peak stress ≤ `stress_max` MPa in every sample).
fn rules(p25_min: f64, stress_max: f64) -> String {
    format!(
        "version: 1\nrules:\n  \
         - {{id: l10-p25, description: d, source: s, metric: l10_km, scope: worst_bearing, \
         min: {p25_min}, quantile: 25}}\n  \
         - {{id: l10-share, description: d, source: s, metric: l10_km, scope: each_bearing, \
         min: 2000000, min_pass_probability: 0.75}}\n  \
         - {{id: stress-all, description: d, source: s, metric: peak_contact_stress_mpa, \
         scope: worst_row, max: {stress_max}}}\n"
    )
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap()
}

fn study_json(dir: &std::path::Path) -> Value {
    json(&std::fs::read_to_string(dir.join("st/uncertainty.json")).unwrap())
}

/// The type-7 quantile of `v` at p (0–1), as numpy computes it.
fn quantile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * p;
    let i = h.floor() as usize;
    let t = h - h.floor();
    if i + 1 < v.len() {
        v[i] + t * (v[i + 1] - v[i])
    } else {
        v[i]
    }
}

#[test]
fn study_rules_are_judged_over_the_samples_and_check_agrees() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    write_file(dir, "lenient.yaml", &rules(1.0, 1.0e4));
    let common = ["--samples", SAMPLES, "--cache-dir", "cache", "--quiet"];
    let mut args = vec![
        "uncertainty",
        "route.yaml",
        "--out",
        "st",
        "--rules",
        "lenient.yaml",
    ];
    args.extend_from_slice(&common);
    let r = axlelife_in(dir, &args);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let s = study_json(dir);
    let checks = s["verdicts"]["checks"].as_array().unwrap();
    // The quantile rule's value is the type-7 p25 of the samples' worst L10, recomputed here
    // from the sample table.
    let mut worst: Vec<f64> = s["sample_table"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["worst_l10_km"].as_f64().unwrap())
        .collect();
    let p25 = quantile(&mut worst, 0.25);
    let q = &checks[0];
    assert_eq!(q["rule_id"], "l10-p25");
    assert!(
        (q["value"].as_f64().unwrap() / p25 - 1.0).abs() < 1e-12,
        "{q} {p25}"
    );
    // One pass-probability check per bearing, each a share of the 4 samples.
    let shares: Vec<&Value> = checks
        .iter()
        .filter(|c| c["rule_id"] == "l10-share")
        .collect();
    assert_eq!(shares.len(), 8);
    for c in &shares {
        let v = c["value"].as_f64().unwrap();
        assert!((v * 4.0).fract() == 0.0 && c["limit"] == 0.75, "{c}");
    }
    // The plain rule is judged at the worst sample: the largest peak stress of all samples.
    let stress = checks
        .iter()
        .find(|c| c["rule_id"] == "stress-all")
        .unwrap();
    let peak = (1..=4)
        .map(|i| {
            let t = std::fs::read_to_string(dir.join(format!("st/samples/{i:04}.json"))).unwrap();
            peak_stress(&json(&t))
        })
        .fold(0.0, f64::max);
    assert_eq!(stress["value"].as_f64().unwrap(), peak);
    // A limit just below the quantile's value fails it: exit 1, from the study and from check.
    let strict = rules(p25 * 1.001, 1.0e4);
    write_file(dir, "strict.yaml", &strict);
    let c = axlelife_in(
        dir,
        &[
            "check",
            "--rules",
            "strict.yaml",
            "st/uncertainty.json",
            "--json",
        ],
    );
    assert_eq!(c.code, 1, "{}\n{}", c.stdout, c.stderr);
    let o = json(&c.stdout);
    assert_eq!(o["checks"][0]["verdict"], "fail");
    assert_eq!(o["checks"][0]["value"], q["value"]);
    let mut args = vec![
        "uncertainty",
        "route.yaml",
        "--out",
        "st-strict",
        "--rules",
        "strict.yaml",
    ];
    args.extend_from_slice(&common);
    assert_eq!(axlelife_in(dir, &args).code, 1);
    // check of the study with the lenient rules gives the study's own verdicts.
    let c = axlelife_in(
        dir,
        &[
            "check",
            "--rules",
            "lenient.yaml",
            "st/uncertainty.json",
            "--json",
        ],
    );
    assert_eq!(c.code, 0, "{}", c.stderr);
    let o = json(&c.stdout);
    for (a, b) in o["checks"].as_array().unwrap().iter().zip(checks) {
        assert_eq!(a["value"], b["value"]);
        assert_eq!(a["target"], b["target"]);
    }
    // An edited sample report is refused.
    let p = dir.join("st/samples/0002.json");
    let mut r = json(&std::fs::read_to_string(&p).unwrap());
    r["bearings"][0]["l10_km"] = Value::from(1.0);
    std::fs::write(&p, serde_json::to_string_pretty(&r).unwrap()).unwrap();
    axlelife_in(
        dir,
        &["check", "--rules", "lenient.yaml", "st/uncertainty.json"],
    )
    .bad_input(&["0002.json", "content_digest"]);
}

#[test]
fn one_report_commands_refuse_study_rules_before_simulating() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    write_file(dir, "r.yaml", &rules(1.0, 1.0e4));
    axlelife_in(
        dir,
        &["run", "route.yaml", "--rules", "r.yaml", "--cache-dir", "c"],
    )
    .bad_input(&["r.yaml:3:", "quantile: 25", "axlelife uncertainty"]);
    axlelife_in(
        dir,
        &[
            "plan",
            "route.yaml",
            "--rules",
            "r.yaml",
            "--cache-dir",
            "c",
            "--out",
            "p",
        ],
    )
    .bad_input(&["r.yaml:4:", "min_pass_probability: 0.75", "--uncertainty"]);
    assert!(!dir.join("c").exists());
    // Rule-file checks of the new fields, located.
    write_file(
        dir,
        "bad.yaml",
        "version: 1\nrules:\n  - {id: a, description: d, source: s, metric: l10_km, \
         scope: each_bearing, min: 1, quantile: 150}\n",
    );
    axlelife_in(dir, &["check", "--rules", "bad.yaml", "x.json"]).bad_input(&[
        "bad.yaml:3:",
        "quantile",
        "[0, 100]",
    ]);
}

/// The largest row peak stress of a report.
fn peak_stress(report: &Value) -> f64 {
    report["bearings"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["rows"].as_array().unwrap().clone())
        .map(|r| r["peak_contact_stress_mpa"].as_f64().unwrap())
        .fold(0.0, f64::max)
}

#[test]
fn plan_with_uncertainty_recommends_over_the_samples() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    // The study at the route's own interval (100 000 km) gives the samples' peak stresses
    // there; the plan's samples at 100 000 km are the same conditions.
    let r = axlelife_in(
        dir,
        &[
            "uncertainty",
            "route.yaml",
            "--samples",
            SAMPLES,
            "--out",
            "st",
            "--cache-dir",
            "cache",
            "--quiet",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let worst_at_100k = (1..=4)
        .map(|i| {
            let t = std::fs::read_to_string(dir.join(format!("st/samples/{i:04}.json"))).unwrap();
            peak_stress(&json(&t))
        })
        .fold(0.0, f64::max);
    let plan = |rules: &str, out: &str| {
        let r = axlelife_in(
            dir,
            &[
                "plan",
                "route.yaml",
                "--rules",
                rules,
                "--uncertainty",
                "--samples",
                SAMPLES,
                "--intervals-km",
                "50000,100000",
                "--cache-dir",
                "cache",
                "--out",
                out,
                "--quiet",
            ],
        );
        assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
        json(&std::fs::read_to_string(dir.join(out).join("plan.json")).unwrap())
    };
    write_file(dir, "lenient.yaml", &rules(1.0, 1.0e4));
    let p = plan("lenient.yaml", "p");
    let u = &p["uncertainty"];
    assert_eq!(u["samples"], 4);
    let counts: u64 = u["sample_recommendation_counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(
        counts + u["samples_with_none_feasible"].as_u64().unwrap(),
        4
    );
    assert_eq!(p["recommended_interval_km"], 100000.0);
    assert_eq!(p["recommendation_reason"], "sweep_end");
    assert!(p["recommendation"]
        .as_str()
        .unwrap()
        .starts_with("over the 4 samples"));
    // A plain stress limit just below the worst sample's stress at 100 000 km fails that
    // interval over the samples (the route's own values may still pass it): 50 000 km.
    write_file(dir, "tight.yaml", &rules(1.0, worst_at_100k * (1.0 - 1e-9)));
    let p = plan("tight.yaml", "p2");
    let u = &p["uncertainty"];
    assert_eq!(u["intervals"][1]["passes"], false, "{u}");
    assert_eq!(u["intervals"][1]["failed_rules"][0], "stress-all");
    assert_eq!(u["intervals"][0]["passes"], true, "{u}");
    assert_eq!(p["recommended_interval_km"], 50000.0);
    assert_eq!(p["recommendation_reason"], "rule_limit");
    assert_eq!(p["limiting_rules"][0], "stress-all");
    // The sample whose stress is the worst recommends 50 000 km on its own.
    assert!(
        u["sample_recommendation_counts"][0].as_u64().unwrap() >= 1,
        "{u}"
    );
}
