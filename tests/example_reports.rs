//! The example outputs committed in `reports/` (see reports/README.md) must match the current
//! model revision and route files, and still give their stated verdicts: otherwise they would
//! show users results this build does not produce.

mod common;
use axlelife::route::{self, MODEL_REVISION};
use serde_json::Value;

const ROUTE: &str = "profiles/routes/reference-hsr.yaml";
const REGENERATE: &str = "regenerate with the commands in reports/README.md and commit them";

fn read(path: &str) -> Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

#[test]
fn committed_examples_match_this_build_and_the_route_files() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let inputs = route::load(ROUTE).unwrap();
    for (path, kind) in [
        ("reports/reference-hsr/report.json", "report"),
        ("reports/reference-hsr-plan/plan.json", "plan"),
    ] {
        let v = read(path);
        assert_eq!(
            v["tool"]["model_revision"], MODEL_REVISION,
            "{path} was made by another model revision: {REGENERATE}"
        );
        assert_eq!(
            v["input_digest"].as_str(),
            Some(inputs.input_digest.as_str()),
            "{path}: the route or a component file changed since it was made: {REGENERATE}"
        );
        assert_eq!(
            v["route"].as_str().or(v["route"]["name"].as_str()),
            Some("reference-hsr")
        );
        // The typed contracts read them (unknown fields are errors there).
        let text = serde_json::to_string(&v).unwrap();
        match kind {
            "report" => {
                serde_json::from_str::<axlelife::report::Report>(&text).unwrap();
            }
            _ => {
                serde_json::from_str::<axlelife::plan::Plan>(&text).unwrap();
            }
        }
    }
}

#[test]
fn committed_examples_give_the_verdicts_reports_readme_states() {
    // run --rules multiple-unit-guideline: no failure (1 warning: the 10 kN exceedance
    // placeholder) → exit 0.
    let r = common::axlelife(&[
        "check",
        "reports/reference-hsr/report.json",
        "--rules",
        "multiple-unit-guideline",
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout
            .contains("31 checks, 30 passed, 0 failed, 1 warnings"),
        "{}",
        r.stdout
    );
    let report = read("reports/reference-hsr/report.json");
    assert_eq!(report["worst_bearing"], "axlebox4_right");
    // The plan's recommendation.
    let plan = read("reports/reference-hsr-plan/plan.json");
    // Made with the example costs: every error rule passes at every interval, and the cheapest
    // of them is recommended (no rule limits it).
    assert_eq!(plan["costs"]["source"], "profiles/costs/example-costs.yaml");
    assert_eq!(plan["recommended_interval_km"], 275000.0);
    assert_eq!(plan["recommendation_reason"], "cost_optimum");
    assert_eq!(plan["limiting_rules"], serde_json::json!([]));
    assert!(plan["intervals"]
        .as_array()
        .unwrap()
        .iter()
        .all(|r| r["passes"] == true));
    let md = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/reference-hsr/report.md"),
    )
    .unwrap();
    assert!(md.contains("axlebox2_right"));
}

#[test]
fn route_scope_rules_on_the_example_agree_with_the_plan() {
    // The run report at the route's own interval (200 000 km) and the plan's row for it come from
    // the same aggregation: the share of running with a wheel off the rail must agree.
    let dir = tempfile::tempdir().unwrap();
    let rules = common::write_file(
        dir.path(),
        "wheels.yaml",
        "version: 1\nname: wheels\nrules:\n  - id: off-rail\n    description: d\n    \
         metric: wheel_contact_loss_pct\n    scope: route\n    max: 100\n    source: test\n",
    );
    let r = common::axlelife(&[
        "check",
        "--rules",
        rules.to_str().unwrap(),
        "reports/reference-hsr/report.json",
        "--format",
        "json",
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let checks: Value = serde_json::from_str(&r.stdout).unwrap();
    let value = checks["checks"][0]["value"].as_f64().unwrap();
    let plan = read("reports/reference-hsr-plan/plan.json");
    let row = plan["intervals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["interval_km"] == 200000.0)
        .unwrap();
    let planned = row["mean_wheel_contact_loss_pct"].as_f64().unwrap();
    assert!(
        (value - planned).abs() <= 1e-9 * planned,
        "{value} vs {planned}"
    );
    assert!(value > 0.0);
}
