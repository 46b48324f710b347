//! `axlelife uncertainty` end to end on a small route (0.2 s windows, one segment): a
//! Latin-hypercube study over a bearing, a vehicle and a route input, its determinism, the
//! direction of the rank correlations where the physics fixes it, the cache (a life-only input
//! simulates nothing new), and located errors before any simulation.

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use serde_json::Value;

fn route(inputs: &str) -> String {
    let r = SmallRoute {
        name: "small-uq",
        seed: 4,
        segments: vec![("line", 10.0, 250.0, 1.0)],
        ..SmallRoute::default()
    }
    .yaml();
    format!("{r}uncertainty:\n  inputs:\n{inputs}")
}

const INPUTS: &str = "    - {path: bearing.radial_clearance_um, distribution: uniform, low: 0, high: 60}\n    \
    - {path: vehicle.axle_box.mass_kg, distribution: triangular, low: 60, mode: 93, high: 120}\n    \
    - {path: wheels.polygon_scale, distribution: lognormal, median: 1.0, sigma: 0.3}\n";

fn study(dir: &std::path::Path, out: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "uncertainty",
        "route.yaml",
        "--out",
        out,
        "--cache-dir",
        "cache",
        "--quiet",
    ];
    if !extra.contains(&"--samples") {
        args.extend(["--samples", "6"]);
    }
    args.extend_from_slice(extra);
    let r = axlelife_in(dir, &args);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let text = std::fs::read_to_string(dir.join(out).join("uncertainty.json")).unwrap();
    serde_json::from_str::<axlelife::uncertainty::Study>(&text).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn without_timing(v: &Value) -> Value {
    let mut v = v.clone();
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn a_study_samples_every_stratum_ranks_the_inputs_and_is_reproducible() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route(INPUTS));
    let a = study(dir, "a", &[]);
    assert_eq!(a["samples"], 6);
    assert_eq!(a["method"], "lhs");
    let table = a["sample_table"].as_array().unwrap();
    // Latin hypercube: each sixth of the clearance's range holds one sample.
    let mut strata: Vec<usize> = table
        .iter()
        .map(|s| (s["values"][0].as_f64().unwrap() / 10.0) as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, vec![0, 1, 2, 3, 4, 5]);
    // Quantiles ordered, for every bearing and figure.
    for b in a["bearings"].as_array().unwrap() {
        for f in ["l10_km", "l10_iso281_km", "l10_rainflow_km", "lnm_km"] {
            let q = &b[f];
            let (p5, p50, p95) = (
                q["p5"].as_f64().unwrap(),
                q["p50"].as_f64().unwrap(),
                q["p95"].as_f64().unwrap(),
            );
            assert!(p5 <= p50 && p50 <= p95, "{f}: {q}");
        }
        let ci = b["l10_p5_ci95_km"].as_array().unwrap();
        assert!(ci[0].as_f64().unwrap() <= ci[1].as_f64().unwrap());
    }
    // More clearance concentrates the load on fewer rollers: the raceway life falls with it
    // (the one-at-a-time study: 0.32 × from 0 to 60 µm), so its rank correlation is
    // negative.
    let s = &a["sensitivity"][0];
    assert_eq!(s["input"], "bearing.radial_clearance_um");
    assert!(s["rank_correlation_l10"].as_f64().unwrap() < 0.0, "{s}");
    // Same inputs and seed: the same bytes apart from timing; every condition from the cache.
    let b = study(dir, "b", &[]);
    assert_eq!(without_timing(&a), without_timing(&b));
    assert_eq!(b["timing"]["conditions_simulated"], 0);
    // Another seed: another design.
    let c = study(dir, "c", &["--seed", "99"]);
    assert_ne!(a["sample_table"], c["sample_table"]);
    for f in ["uncertainty.md", "uncertainty.html"] {
        assert!(dir.join("a").join(f).is_file());
    }
}

#[test]
fn a_life_only_input_simulates_nothing_new() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(
        dir,
        "route.yaml",
        &route("    - {path: reliability_pct, distribution: uniform, low: 90, high: 99}\n"),
    );
    let a = study(dir, "a", &["--rules", "multiple-unit-guideline"]);
    // The route's own two conditions (polygon states at 0 and 100 000 km) for every sample:
    // the reliability only changes L_nm.
    assert_eq!(a["conditions"], 2);
    assert_eq!(a["timing"]["conditions_simulated"], 2);
    let l10 = &a["bearings"][0]["l10_km"];
    assert_eq!(l10["p5"], l10["p95"]);
    let lnm = &a["bearings"][0]["lnm_km"];
    assert!(lnm["p5"].as_f64().unwrap() < lnm["p95"].as_f64().unwrap());
    assert!(!a["rules"].as_array().unwrap().is_empty());
    // A higher reliability lowers L_nm (a1 falls): a rank correlation of −1.
    let s = &a["sensitivity"][0];
    assert!(
        (s["rank_correlation_lnm"].as_f64().unwrap() + 1.0).abs() < 1e-12,
        "{s}"
    );
    assert_eq!(s["rank_correlation_l10"], 0.0);
    // The route's one seed per condition: no seed interval to read against the spread.
    assert_eq!(a["seeds_per_condition"], 1);
    assert!(a["bearings"][0].get("max_seed_half_width_pct").is_none());
    // A study written before `seeds_per_condition` was recorded is still checked.
    let mut old = a.clone();
    old.as_object_mut().unwrap().remove("seeds_per_condition");
    write_file(dir, "a/uncertainty.json", &old.to_string());
    let r = axlelife_in(
        dir,
        &[
            "check",
            "--rules",
            "multiple-unit-guideline",
            "a/uncertainty.json",
        ],
    );
    assert!(r.code == 0 || r.code == 1, "{}\n{}", r.stdout, r.stderr);
    // `--seeds-per-condition 2`: each condition twice over (the first seed's from the cache),
    // and every bearing's widest seed interval over the samples.
    let b = study(dir, "b", &["--seeds-per-condition", "2"]);
    assert_eq!(b["seeds_per_condition"], 2);
    assert_eq!(b["conditions"], 4);
    assert_eq!(b["timing"]["conditions_simulated"], 2);
    for bearing in b["bearings"].as_array().unwrap() {
        let w = bearing["max_seed_half_width_pct"].as_f64().unwrap();
        assert!(w > 0.0 && w < 100.0, "{bearing}");
    }
    let md = std::fs::read_to_string(dir.join("b").join("uncertainty.md")).unwrap();
    assert!(md.contains("2 irregularity seeds per condition"), "{md}");
}

#[test]
fn bad_studies_are_refused_before_any_simulation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "uncertainty",
            "route.yaml",
            "--out",
            "o",
            "--cache-dir",
            "cache",
        ];
        args.extend_from_slice(extra);
        axlelife_in(dir, &args)
    };
    write_file(
        dir,
        "route.yaml",
        &route("    - {path: bearing.no_such_field, distribution: uniform, low: 0, high: 1}\n"),
    );
    let line = route("").lines().count() + 1;
    run(&[]).bad_input(&[
        &format!("route.yaml:{line}:"),
        "uncertainty.inputs[0].path",
        "no_such_field",
    ]);
    write_file(
        dir,
        "route.yaml",
        &route("    - {path: bearing.radial_clearance_um, distribution: uniform, low: 0, high: 9000}\n"),
    );
    run(&[]).bad_input(&["uncertainty.inputs[0].path", "radial_clearance_um"]);
    write_file(
        dir,
        "route.yaml",
        &route("    - {path: reliability_pct, distribution: uniform, low: 99, high: 90}\n"),
    );
    run(&[]).bad_input(&["uncertainty.inputs[0].high", "must be ≥ low"]);
    write_file(dir, "route.yaml", &route(INPUTS));
    run(&["--samples", "0"]).bad_input(&["--samples", "1–1024"]);
    run(&["--seeds-per-condition", "0"]).bad_input(&["--seeds-per-condition", "1–16"]);
    run(&["--seeds-per-condition", "17"]).bad_input(&["--seeds-per-condition", "1–16", "17"]);
    run(&["--method", "halton"]).bad_input(&["--method", "allowed: lhs, sobol"]);
    // Sobol: N(d + 2) runs, at most 1024: N = 205 with 3 inputs is 1025.
    run(&["--method", "sobol", "--samples", "205"]).bad_input(&["--samples", "1–204", "1025"]);
    assert!(!dir.join("cache").exists());
    assert!(!dir.join("o").exists());
}

#[test]
fn a_sobol_design_splits_an_additive_life_between_its_inputs() {
    // Two life-only inputs: the reliability (a1) and κ (a_ISO at the route's P_eq). L_nm =
    // a1(R) · a_ISO(κ) · L10, so ln L_nm is a sum of one function of each: each input's
    // first-order and total indices agree, and the first-order indices add up to 1, up to the
    // estimators' error with 128 base points (measured: |S − S_T| ≤ 0.008, ΣS = 1.033;
    // tolerances about twice that). The raceway L10, which neither input moves, has none.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let inputs = "    - {path: reliability_pct, distribution: uniform, low: 90, high: 99}\n    \
                  - {path: lubrication.kappa, distribution: uniform, low: 0.5, high: 4}\n";
    let text = route(inputs).replace(
        "uncertainty:\n",
        "lubrication: {kappa: 2.0, ec: 0.5}\nuncertainty:\n",
    );
    write_file(dir, "route.yaml", &text);
    let s = study(dir, "s", &["--method", "sobol", "--samples", "128"]);
    assert_eq!(s["method"], "sobol");
    assert_eq!(s["base_samples"], 128);
    assert_eq!(s["samples"], 128 * 4);
    assert_eq!(s["conditions"], 2);
    let mut sum = 0.0;
    for x in s["sensitivity"].as_array().unwrap() {
        let i = &x["sobol"];
        assert!(i.get("l10").is_none(), "{x}");
        let (first, total) = (
            i["lnm"]["first_order"].as_f64().unwrap(),
            i["lnm"]["total"].as_f64().unwrap(),
        );
        assert!((first - total).abs() < 0.02, "{x}");
        sum += first;
    }
    assert!((sum - 1.0).abs() < 0.07, "S1 + S2 = {sum}");
}
