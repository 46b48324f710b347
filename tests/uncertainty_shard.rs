//! A study sharded like a route: `conditions --uncertainty` enumerates every sample's
//! conditions, `run-conditions` runs the shards into a store, and `merge` writes the study that
//! `axlelife uncertainty` writes on one machine (the same uncertainty.json and sample reports
//! apart from their `timing` blocks, and the same verdicts of rules over the samples), after
//! refusing an incomplete store. Bad combinations are refused before anything is written.

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use serde_json::Value;
use std::path::Path;

fn route() -> String {
    let r = SmallRoute {
        name: "small-shard-uq",
        seed: 4,
        window_s: 0.1,
        settle_s: 0.05,
        ..SmallRoute::default()
    }
    .yaml();
    format!(
        "{r}uncertainty:\n  inputs:\n    \
         - {{path: bearing.radial_clearance_um, distribution: uniform, low: 0, high: 60}}\n    \
         - {{path: reliability_pct, distribution: uniform, low: 90, high: 99}}\n"
    )
}

/// A quantile rule and a pass-probability rule, both judged over the samples.
const RULES: &str = "version: 1\nrules:\n  \
    - {id: l10-p25, description: d, source: s, metric: l10_km, scope: worst_bearing, \
    min: 1000000, quantile: 25}\n  \
    - {id: l10-share, description: d, source: s, metric: l10_km, scope: each_bearing, \
    min: 2000000, min_pass_probability: 0.75}\n";

fn ok(dir: &Path, args: &[&str]) -> String {
    let r = axlelife_in(dir, args);
    assert_eq!(r.code, 0, "{args:?}\n{}\n{}", r.stdout, r.stderr);
    r.stdout
}

fn json_without_timing(path: &Path) -> Value {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn a_sharded_study_merges_to_the_single_machine_study() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    write_file(dir, "rules.yaml", RULES);
    let design = [
        "--samples",
        "3",
        "--seed",
        "11",
        "--seeds-per-condition",
        "2",
    ];
    let mut args = vec![
        "conditions",
        "route.yaml",
        "--uncertainty",
        "--rules",
        "rules.yaml",
    ];
    args.extend(design);
    args.extend(["--out", "c.json"]);
    let out = ok(dir, &args);
    // 3 samples × 2 polygon states × 2 seeds; the clearance moves every condition, the
    // reliability none.
    assert!(out.contains("12 distinct conditions"), "{out}");
    ok(
        dir,
        &[
            "run-conditions",
            "c.json",
            "--shard",
            "0/2",
            "--store",
            "store",
            "-q",
        ],
    );
    let merge = ["merge", "c.json", "--store", "store", "--out", "merged"];
    let r = axlelife_in(dir, &merge);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("6 of 12 conditions are missing"),
        "{}",
        r.stderr
    );
    assert!(!dir.join("merged/small-shard-uq-uncertainty").exists());
    ok(
        dir,
        &[
            "run-conditions",
            "c.json",
            "--shard",
            "1/2",
            "--store",
            "store",
            "-q",
        ],
    );
    let out = ok(dir, &merge);
    assert!(
        out.contains("uncertainty study of 3 samples (12 conditions) merged"),
        "{out}"
    );
    // The same study from one machine.
    let mut args = vec!["uncertainty", "route.yaml", "--rules", "rules.yaml"];
    args.extend(design);
    args.extend(["--out", "single", "--cache-dir", "cache", "-q"]);
    ok(dir, &args);
    let merged = dir.join("merged/small-shard-uq-uncertainty");
    let single = dir.join("single");
    let m = json_without_timing(&merged.join("uncertainty.json"));
    assert_eq!(m, json_without_timing(&single.join("uncertainty.json")));
    assert_eq!(m["samples"], 3);
    assert_eq!(m["seeds_per_condition"], 2);
    assert_eq!(m["verdicts"]["checks"].as_array().unwrap().len(), 1 + 8);
    for k in 1..=3 {
        let f = format!("samples/{k:04}.json");
        assert_eq!(
            json_without_timing(&merged.join(&f)),
            json_without_timing(&single.join(&f)),
            "{f}"
        );
    }
}

#[test]
fn a_study_refuses_an_interval_sweep_and_study_flags_need_uncertainty() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    let conditions = |extra: &[&str]| {
        let mut args = vec!["conditions", "route.yaml"];
        args.extend_from_slice(extra);
        args.extend(["--out", "c.json"]);
        axlelife_in(dir, &args)
    };
    conditions(&["--uncertainty", "--intervals-km", "50000,100000"]).bad_input(&["--intervals-km"]);
    conditions(&["--samples", "4"]).bad_input(&["--uncertainty"]);
    conditions(&["--uncertainty", "--samples", "0"]).bad_input(&["--samples"]);
    assert!(!dir.join("c.json").exists());
}
