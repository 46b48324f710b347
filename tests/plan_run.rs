//! `axlelife plan` end to end on a small route (0.2 s windows, one segment, one load state) with
//! the real coupled dynamics: the recommendation logic, the monotone life, the reuse of the cache
//! across interval ranges (counted simulations), agreement with `run` at one interval, and the
//! exit codes.

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use serde_json::Value;
use std::path::Path;

/// Polygon growth 5 → 80 µm over 200 000 km on a 50 000 km grid, one 10 km segment at 300 km/h.
fn route() -> String {
    SmallRoute {
        name: "small-plan",
        seed: 11,
        polygon_grid_km: 50_000.0,
        polygon: Some((vec![0.0, 100_000.0, 200_000.0], vec![0.005, 0.04, 0.08])),
        segments: vec![("line", 10.0, 300.0, 1.0)],
        ..SmallRoute::default()
    }
    .yaml()
}

fn rules(l10_min_km: f64) -> String {
    format!(
        "version: 1\nname: plan-test\nrules:\n  - id: l10-floor\n    description: L10 floor\n    \
         metric: l10_km\n    scope: each_bearing\n    min: {l10_min_km}\n    source: test\n  \
         - id: lnm95\n    description: replacement point\n    metric: lnm_km\n    \
         reliability_pct: 95\n    scope: worst_bearing\n    min: 1000\n    severity: warning\n    \
         source: test\n"
    )
}

struct Plan {
    code: i32,
    stdout: String,
    json: Value,
}

fn plan(dir: &Path, rules_file: &str, intervals: &str, out: &str) -> Plan {
    let r = axlelife_in(
        dir,
        &[
            "plan",
            "route.yaml",
            "--rules",
            rules_file,
            "--intervals-km",
            intervals,
            "--out",
            out,
            "--cache-dir",
            "cache",
            "--interval-reports",
        ],
    );
    assert!(r.code == 0 || r.code == 1, "{}\n{}", r.stdout, r.stderr);
    let text = std::fs::read_to_string(dir.join(out).join("plan.json")).unwrap();
    // The file is exactly the library's contract type (unknown or missing fields fail).
    serde_json::from_str::<axlelife::plan::Plan>(&text).unwrap();
    Plan {
        code: r.code,
        stdout: r.stdout,
        json: serde_json::from_str(&text).unwrap(),
    }
}

fn column(p: &Plan, key: &str) -> Vec<f64> {
    p.json["intervals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r[key].as_f64().unwrap())
        .collect()
}

fn simulated(p: &Plan) -> (u64, u64) {
    let t = &p.json["timing"];
    (
        t["conditions_simulated"].as_u64().unwrap(),
        t["conditions_from_cache"].as_u64().unwrap(),
    )
}

fn without_timing(v: &Value) -> Value {
    let mut v = v.clone();
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn plan_sweeps_reuses_the_cache_and_recommends_the_longest_passing_interval() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    write_file(dir, "lenient.yaml", &rules(1000.0));

    // 1. Nothing fails: the recommendation is the longest interval and says so.
    let a = plan(dir, "lenient.yaml", "50000..150000:50000", "a");
    assert_eq!(a.code, 0, "{}", a.stdout);
    assert_eq!(a.json["kind"], "axlelife-maintenance-plan");
    assert_eq!(a.json["recommended_interval_km"], 150000.0);
    let why = a.json["recommendation"].as_str().unwrap();
    assert!(why.contains("longest interval of the sweep"), "{why}");
    assert_eq!(a.json["limiting_rules"].as_array().unwrap().len(), 0);
    assert_eq!(column(&a, "interval_km"), vec![50000.0, 100000.0, 150000.0]);
    // Nodes 0, 50 000, 100 000, 150 000 km: four conditions, all simulated now.
    assert_eq!(a.json["conditions"], 4);
    assert_eq!(simulated(&a), (4, 0));
    // Replacement point at the rule file's 95 %.
    assert_eq!(a.json["replacement_reliability_pct"], 95.0);
    for f in [
        "plan.json",
        "plan.md",
        "plan.html",
        "plan.csv",
        "plan.parquet",
    ] {
        assert!(dir.join("a").join(f).is_file(), "{f}");
    }
    // --interval-reports: every interval's full route report.
    for km in ["50000", "100000", "150000"] {
        assert!(dir
            .join("a/intervals")
            .join(km)
            .join("report.json")
            .is_file());
    }
    let html = std::fs::read_to_string(dir.join("a/plan.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 2);
    let csv = std::fs::read_to_string(dir.join("a/plan.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(csv.starts_with("interval_km,passes,worst_bearing,worst_l10_km"));

    // 2. Another range on the same grid: only the 200 000 km state is new.
    let b = plan(dir, "lenient.yaml", "100000..200000:50000", "b");
    assert_eq!(simulated(&b), (1, 4));
    // The life never rises as the interval grows (the polygon only grows).
    let l10 = column(&b, "worst_l10_km");
    let l10a = column(&a, "worst_l10_km");
    assert!(l10a.windows(2).all(|w| w[1] <= w[0]), "{l10a:?}");
    assert!(l10.windows(2).all(|w| w[1] <= w[0]), "{l10:?}");
    // The shared intervals agree exactly between the two sweeps.
    assert_eq!(l10a[1..], l10[..2]);
    assert!(column(&b, "replacement_km")
        .iter()
        .zip(&l10)
        .all(|(r, l)| r < l));

    // 3. The same sweep again: nothing simulated, identical plan apart from timing.
    let a2 = plan(dir, "lenient.yaml", "50000..150000:50000", "a2");
    assert_eq!(simulated(&a2), (0, 4));
    assert_eq!(without_timing(&a.json), without_timing(&a2.json));

    // 4. A floor between the lives at 100 000 and 150 000 km: 100 000 km is recommended and
    //    the next longer interval fails that rule.
    let floor = 0.5 * (l10[0] + l10[1]);
    write_file(dir, "floor.yaml", &rules(floor));
    let c = plan(dir, "floor.yaml", "50000..200000:50000", "c");
    assert_eq!(c.code, 0, "{}", c.stdout);
    assert_eq!(simulated(&c), (0, 5));
    assert_eq!(c.json["recommended_interval_km"], 100000.0);
    let iv = c.json["intervals"].as_array().unwrap();
    assert_eq!(iv[1]["passes"], true);
    assert_eq!(iv[2]["passes"], false);
    assert_eq!(iv[3]["passes"], false);
    assert_eq!(iv[2]["failed_rules"][0], "l10-floor");
    assert_eq!(c.json["limiting_rules"][0], "l10-floor");
    let rule = &iv[2]["rules"][0];
    assert_eq!(rule["verdict"], "fail");
    assert!(rule["margin_pct"].as_f64().unwrap() < 0.0);
    assert!(iv[1]["rules"][0]["margin_pct"].as_f64().unwrap() > 0.0);

    // 5. A floor above every life: no interval passes, exit 1, no recommendation.
    write_file(dir, "strict.yaml", &rules(2.0 * l10a[0]));
    let d = plan(dir, "strict.yaml", "50000..150000:50000", "d");
    assert_eq!(d.code, 1);
    assert!(d.json.get("recommended_interval_km").is_none());
    assert!(d.json["recommendation"]
        .as_str()
        .unwrap()
        .contains("no interval"));

    // 6. `run` at 100 000 km (the route file's interval) gives the plan's numbers exactly.
    let r = axlelife_in(
        dir,
        &["run", "route.yaml", "--out", "run", "--cache-dir", "cache"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/report.json")).unwrap())
            .unwrap();
    assert_eq!(report["timing"]["conditions_simulated"], 0);
    let worst = report["bearings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["l10_km"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(worst, l10a[1]);
}

#[test]
fn bad_plan_arguments_exit_2_before_any_simulation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_file(dir, "route.yaml", &route());
    write_file(dir, "ok.yaml", &rules(1000.0));
    let args = |intervals: &str, rules: &str| {
        axlelife_in(
            dir,
            &[
                "plan",
                "route.yaml",
                "--rules",
                rules,
                "--intervals-km",
                intervals,
                "--cache-dir",
                "cache",
                "--out",
                "o",
            ],
        )
    };
    for bad in [
        "200000..100000:50000",
        "0..100000:50000",
        "50000..100000:0",
        "x",
    ] {
        args(bad, "ok.yaml").bad_input(&["--intervals-km", bad]);
    }
    args("50000", "missing.yaml").bad_input(&["missing.yaml"]);
    write_file(
        dir,
        "broken.yaml",
        "version: 1\nrules:\n  - id: x\n    metric: nope\n",
    );
    args("50000", "broken.yaml").bad_input(&["broken.yaml"]);
    // Nothing was simulated or written.
    assert!(!dir.join("cache").exists());
    assert!(!dir.join("o").exists());
    // --rules is required.
    let r = axlelife_in(dir, &["plan", "route.yaml"]);
    assert_eq!(r.code, 2);
}
