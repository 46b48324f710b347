//! Flexible wheelsets in the coupled model (vehicle `crh-paper-flexible`) against the rigid
//! wheelsets of `crh-paper`, end to end through the binary.
//!
//! References:
//! - the quasi-static limit: without excitation the bearings carry the static load whatever the
//!   axle's bending, because the axle boxes tilt with the journals' static slope; the mean radial
//!   bearing force agrees with the rigid wheelset's within 0.1 % and the peak roller load within
//!   1 % (the static slope still shifts the rollers' approach by the tilt lever; measured 0.43 %);
//! - the polygon's 480.5 Hz line: with an elastic axle the journal's vertical motion at the
//!   polygon frequency differs from the contact's (bending modes at 353 and 560 Hz free–free), so
//!   the bearing's radial force line must differ from the rigid wheelset's box-inertia line
//!   (measured 656 N against 359 N over 3 s) — checked here as "larger by at least 20 %", the
//!   direction the modes below the excitation frequency give.
//!
//! The modal solution itself is checked against an exact Timoshenko transfer matrix in
//! `dynamics::flexible_wheelset`'s unit tests.

mod common;
use common::{axlelife, write_file};
use serde_json::Value;
use std::path::Path;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn run(dir: &Path, base: &str, vehicle: &str) -> Value {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("profiles/cases/{base}.yaml")),
    )
    .unwrap();
    let name = format!("{base}-{vehicle}");
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("vehicle:") {
                format!("vehicle: {vehicle}\n")
            } else if l.starts_with("name:") {
                format!("name: {name}\n")
            } else if l.starts_with("duration_s:") {
                "duration_s: 1.5\n".to_string()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let case = write_file(dir, &format!("{name}.yaml"), &text);
    let out = dir.join(&name);
    let r = axlelife(&[
        "simulate",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(r.code, 0, "{name}: {}", r.stderr);
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn line(s: &Value, hz: f64) -> f64 {
    s["bearing_radial_force_spectrum"]["lines"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| (f(&l["frequency_hz"]) - hz).abs() <= 2.0)
        .map(|l| f(&l["amplitude"]))
        .fold(0.0, f64::max)
}

#[test]
fn flexible_wheelsets_keep_the_static_loads_and_change_the_polygon_line() {
    let dir = tempfile::tempdir().unwrap();
    let rigid = run(dir.path(), "paper-none", "crh-paper");
    let flex = run(dir.path(), "paper-none", "crh-paper-flexible");
    // More DOFs: 8 × 2 planes × the modes below 2 kHz.
    assert!(f(&flex["dofs"]) >= f(&rigid["dofs"]) + 64.0);
    let mean = |s: &Value| f(&s["bearing_forces"][0]["radial_mean_n"]);
    let peak = |s: &Value| f(&s["peak_outer_contact_load_max_n"]);
    let (mr, mf) = (mean(&rigid), mean(&flex));
    let (pr, pf) = (peak(&rigid), peak(&flex));
    eprintln!("no excitation: mean radial {mr:.1} vs {mf:.1} N, peak roller {pr:.0} vs {pf:.0} N");
    assert!((mf - mr).abs() < 1e-3 * mr, "{mf} vs {mr}");
    assert!((pf - pr).abs() < 1e-2 * pr, "{pf} vs {pr}");
    let rigid = run(dir.path(), "paper-polygon", "crh-paper");
    let flex = run(dir.path(), "paper-polygon", "crh-paper-flexible");
    let fp = 20.0 * (250.0 / 3.6) / (2.0 * std::f64::consts::PI * 0.46);
    let (lr, lf) = (line(&rigid, fp), line(&flex, fp));
    eprintln!("polygon {fp:.1} Hz radial force line: rigid {lr:.0} N, flexible {lf:.0} N");
    assert!(lr > 100.0, "{lr}");
    assert!(lf > 1.2 * lr, "{lf} vs {lr}");
    for s in [&rigid, &flex] {
        assert!(
            s["numerical_health"]["healthy"].as_bool().unwrap(),
            "{}",
            s["numerical_health"]
        );
    }
}

#[test]
fn a_bad_flexible_wheelset_is_refused_with_the_field_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let v =
        std::fs::read_to_string(root.join("profiles/vehicles/crh-paper-flexible.yaml")).unwrap();
    let c = std::fs::read_to_string(root.join("profiles/cases/paper-none.yaml")).unwrap();
    for (from, to, want) in [
        (
            "to_m: 1.09, outer_diameter_mm: 130",
            "to_m: 0.95, outer_diameter_mm: 130",
            "`wheelset.flexible.axle_sections` = ending at 0.95 m: must reach the bearing centres",
        ),
        (
            "modal_damping_ratio: 0.01",
            "modal_damping_ratio: 5",
            "`wheelset.flexible.modal_damping_ratio` = 5: must be in [0, 0.2]",
        ),
        (
            "wheel: {mass_kg: 360,",
            "wheel: {mass_kg: 36000,",
            "`wheelset.flexible` = 72907 kg: the flexible wheelset's axle",
        ),
        (
            "    axle_sections:\n",
            &format!(
                "    axle_sections:\n{}",
                "      - {to_m: 0.001, outer_diameter_mm: 190, inner_diameter_mm: 60}\n".repeat(40)
            ),
            "`wheelset.flexible.axle_sections` = 44 sections: at most 32",
        ),
    ] {
        assert!(v.contains(from));
        let vp = write_file(dir.path(), "v.yaml", &v.replace(from, to));
        let case = c.replace(
            "vehicle: crh-paper",
            &format!("vehicle: {}", vp.to_str().unwrap()),
        );
        let cp = write_file(dir.path(), "c.yaml", &case);
        let out = dir.path().join("out");
        let r = axlelife(&[
            "simulate",
            cp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "{}", r.stderr);
        assert!(
            r.stderr.contains(want) && r.stderr.contains("v.yaml:"),
            "{}",
            r.stderr
        );
    }
}
