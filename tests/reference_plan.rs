//! The acceptance check of `axlelife plan` on the full reference route (216 conditions, about
//! 4 minutes on 2 cores in release). Not part of the default suite because of its cost; run it
//! with `cargo test --release --test reference_plan -- --ignored`.

mod common;
use serde_json::Value;

#[test]
#[ignore = "full reference route, minutes: cargo test --release --test reference_plan -- --ignored"]
fn reference_route_plan_recommends_the_longest_passing_interval() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan");
    let cache = std::env::var("AXLELIFE_REFERENCE_CACHE")
        .unwrap_or_else(|_| dir.path().join("cache").to_string_lossy().into_owned());
    let r = common::axlelife(&[
        "plan",
        "profiles/routes/reference-hsr.yaml",
        "--rules",
        "reprofiling-planning",
        "--out",
        out.to_str().unwrap(),
        "--cache-dir",
        &cache,
    ]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    let iv = plan["intervals"].as_array().unwrap();
    assert_eq!(iv.len(), 11);
    // The worst L10 never rises as the interval grows.
    let l10: Vec<f64> = iv
        .iter()
        .map(|r| r["worst_l10_km"].as_f64().unwrap())
        .collect();
    assert!(l10.windows(2).all(|w| w[1] <= w[0]), "{l10:?}");
    // The recommendation passes every error rule and the next longer interval fails one.
    let rec = plan["recommended_interval_km"].as_f64().unwrap();
    let i = iv
        .iter()
        .position(|r| r["interval_km"].as_f64() == Some(rec))
        .unwrap();
    assert_eq!(iv[i]["passes"], true);
    assert!(iv[i + 1..].iter().all(|r| r["passes"] == false));
    assert!(!iv[i + 1]["failed_rules"].as_array().unwrap().is_empty());
    assert!(iv[..i].iter().all(|r| r["passes"] == true));
}
