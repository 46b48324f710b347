//! Integrity of `report.json`: what a report covers, its content digest, and the consistency
//! checks `axlelife check` makes before evaluating any rule.
//!
//! ## Content digest
//! [`content_digest`] is the SHA-256 (lower-case hex) of the report's *canonical JSON*: the
//! report serialised with serde_json with object keys in sorted order and no whitespace
//! (`serde_json::Value`'s own order and compact form), **without** the `content_digest` field
//! and **without** the run-dependent `timing` block. Numbers are written as serde_json writes
//! them (shortest form that reads back to the same f64), so reading a report and serialising it
//! again gives the same bytes. [`seal`] fills [`Coverage`] and the digest; every report written
//! by [`super::write_all`] is sealed as its last step, so any field added to the report later
//! is covered. To recompute it outside the tool: parse the JSON, delete `content_digest` and
//! `timing`, dump it with sorted keys and no spaces (`json.dumps(v, sort_keys=True,
//! separators=(",", ":"), ensure_ascii=False)` in Python, for the numbers this tool writes), and
//! take the SHA-256 of the UTF-8 bytes.
//!
//! ## What `check` refuses (exit 2, all problems at once)
//! A digest that does not match (the report was edited); a `coverage` block without a digest
//! (the digest was removed); bearings or conditions that differ from the coverage; a bearing
//! set that is not the eight axle boxes `axlebox1_left` … `axlebox4_right` (missing or repeated
//! ids); a `worst_bearing` that names no bearing or not the one with the smallest `l10_km`; a
//! life that is not a finite positive number; a share outside [0, 1]; no conditions, or a
//! repeated condition id. A report written before sealing existed (no `coverage`, no
//! `content_digest`) is still read: the consistency checks apply, and a note says that edits
//! cannot be detected.

use super::model::{Coverage, Report};
use crate::error::{Error, InputError};
use std::collections::HashSet;
use std::path::Path;

/// The eight bearing ids of a route report, in report order.
pub fn bearing_ids() -> Vec<String> {
    let mut v = Vec::with_capacity(8);
    for ws in 1..=4 {
        for side in ["left", "right"] {
            v.push(format!("axlebox{ws}_{side}"));
        }
    }
    v
}

/// SHA-256 of the canonical JSON of `r` without `content_digest` and `timing` (see the module
/// documentation).
pub fn content_digest(r: &Report) -> String {
    let mut v = serde_json::to_value(r).expect("a report serialises");
    if let Some(o) = v.as_object_mut() {
        o.remove("content_digest");
        o.remove("timing");
    }
    let text = serde_json::to_string(&v).expect("a JSON value serialises");
    crate::provenance::sha256_hex(text.as_bytes())
}

/// The coverage of `r` as its bearings and conditions are.
pub fn coverage_of(r: &Report) -> Coverage {
    Coverage {
        bearings: r.bearings.iter().map(|b| b.id.clone()).collect(),
        conditions: r.conditions.iter().map(|c| c.id.clone()).collect(),
    }
}

/// Fill the coverage block and the content digest (the last step before writing).
pub fn seal(r: &mut Report) {
    r.coverage = Some(coverage_of(r));
    r.content_digest = None;
    r.content_digest = Some(content_digest(r));
}

/// Whether `r` was sealed (carries a digest).
pub fn is_sealed(r: &Report) -> bool {
    r.content_digest.is_some()
}

/// Check a report read from `origin` (see the module documentation); every problem is listed.
pub fn verify(r: &Report, origin: &Path) -> Result<(), Error> {
    let mut errs: Vec<InputError> = Vec::new();
    let mut fail = |field: String, value: String, msg: String| {
        errs.push(
            InputError::new(msg)
                .in_file(origin)
                .field(field)
                .value(value),
        );
    };
    check_digest(r, &mut fail);
    check_coverage(r, &mut fail);
    check_bearing_ids(r, &mut fail);
    check_bearing_values(r, &mut fail);
    check_worst_bearing(r, &mut fail);
    check_conditions(r, &mut fail);
    if errs.is_empty() {
        Ok(())
    } else {
        Err(Error::Input(errs))
    }
}

/// Records one problem: field path, value, message.
type Fail<'a> = dyn FnMut(String, String, String) + 'a;

/// The content digest matches the content; a coverage block without a digest means it was removed.
fn check_digest(r: &Report, fail: &mut Fail) {
    match (&r.content_digest, &r.coverage) {
        (Some(d), _) => {
            let want = content_digest(r);
            if *d != want {
                fail(
                    "content_digest".into(),
                    d.clone(),
                    format!(
                        "does not match the report's content (digest {want}): the report was \
                         edited after it was written; regenerate it with `axlelife run`"
                    ),
                );
            }
        }
        (None, Some(_)) => fail(
            "content_digest".into(),
            "(absent)".into(),
            "the report has a `coverage` block but no content digest: the digest was removed"
                .into(),
        ),
        (None, None) if r.tool.model_revision >= FIRST_SEALED_REVISION => fail(
            "content_digest".into(),
            "(absent)".into(),
            format!(
                "a report of simulation-model revision {} has no content digest and no \
                 coverage: every build since revision {FIRST_SEALED_REVISION} seals its reports, \
                 so both were removed; regenerate the report with `axlelife run`",
                r.tool.model_revision
            ),
        ),
        (None, None) => {}
    }
}

/// The first simulation-model revision whose every build seals its reports (coverage and
/// content digest); an unsealed report is accepted (with a note) only from before it.
pub const FIRST_SEALED_REVISION: u32 = 3;

/// The coverage block names the bearings and conditions the report has.
fn check_coverage(r: &Report, fail: &mut Fail) {
    if let Some(c) = &r.coverage {
        let have = coverage_of(r);
        if c.bearings != have.bearings {
            fail(
                "bearings".into(),
                have.bearings.join(", "),
                format!(
                    "differ from the bearings the report covers ({})",
                    c.bearings.join(", ")
                ),
            );
        }
        if c.conditions != have.conditions {
            fail(
                "conditions".into(),
                format!("{} conditions", have.conditions.len()),
                format!(
                    "differ from the {} conditions the report covers",
                    c.conditions.len()
                ),
            );
        }
    }
}

/// The eight axle boxes, each once.
fn check_bearing_ids(r: &Report, fail: &mut Fail) {
    let want = bearing_ids();
    let mut seen = HashSet::new();
    for (i, b) in r.bearings.iter().enumerate() {
        if !seen.insert(b.id.as_str()) {
            fail(
                format!("bearings[{i}].id"),
                b.id.clone(),
                "repeated bearing id; each axle box appears once".into(),
            );
        } else if !want.contains(&b.id) {
            fail(
                format!("bearings[{i}].id"),
                b.id.clone(),
                format!("not an axle-box id; expected {}", want.join(", ")),
            );
        }
    }
    let missing: Vec<&str> = want
        .iter()
        .map(String::as_str)
        .filter(|id| !seen.contains(id))
        .collect();
    if !missing.is_empty() {
        fail(
            "bearings".into(),
            format!("{} bearings", r.bearings.len()),
            format!(
                "the report is incomplete: missing {} (a route report covers all eight axle boxes)",
                missing.join(", ")
            ),
        );
    }
}

/// Lives finite and positive, loads and factors finite and ≥ 0, shares in [0, 1].
fn check_bearing_values(r: &Report, fail: &mut Fail) {
    for (i, b) in r.bearings.iter().enumerate() {
        let mut life = |name: &str, x: f64| {
            if !(x.is_finite() && x > 0.0) {
                fail(
                    format!("bearings[{i}].{name}"),
                    crate::render::num_exact(x),
                    "must be a finite number > 0 (a life)".into(),
                );
            }
        };
        life("l10_km", b.l10_km);
        life("l10_years", b.l10_years);
        life("lnm_km", b.lnm_km);
        life("l10_iso281_km", b.l10_iso281_km);
        life("l10_rainflow_km", b.l10_rainflow_km);
        for (k, row) in b.rows.iter().enumerate() {
            life(&format!("rows[{k}].l10_km"), row.l10_km);
        }
        for (name, x) in [
            ("p_eq_n", b.p_eq_n),
            ("peak_outer_contact_load_n", b.peak_outer_contact_load_n),
            ("peak_contact_stress_mpa", b.peak_contact_stress_mpa),
            (
                "damage_per_reprofiling_cycle",
                b.damage_per_reprofiling_cycle,
            ),
            ("a_iso", b.a_iso),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                fail(
                    format!("bearings[{i}].{name}"),
                    crate::render::num_exact(x),
                    "must be a finite number ≥ 0".into(),
                );
            }
        }
        if !(b.static_safety_s0.is_finite() && b.static_safety_s0 > 0.0) {
            fail(
                format!("bearings[{i}].static_safety_s0"),
                crate::render::num_exact(b.static_safety_s0),
                "must be a finite number > 0".into(),
            );
        }
        for (list, shares) in [
            ("damage_by_segment", &b.damage_by_segment),
            ("damage_by_polygon_state", &b.damage_by_polygon_state),
        ] {
            for (k, s) in shares.iter().enumerate() {
                if !(0.0..=1.0 + 1e-9).contains(&s.share) {
                    fail(
                        format!("bearings[{i}].{list}[{k}].share"),
                        crate::render::num_exact(s.share),
                        "must be in [0, 1] (a share of the damage)".into(),
                    );
                }
            }
        }
    }
}

/// The worst bearing: one of the report's, with the smallest L10.
fn check_worst_bearing(r: &Report, fail: &mut Fail) {
    match r.bearings.iter().find(|b| b.id == r.worst_bearing) {
        None => fail(
            "worst_bearing".into(),
            r.worst_bearing.clone(),
            "names no bearing of the report".into(),
        ),
        Some(w) => {
            if let Some(min) = r
                .bearings
                .iter()
                .filter(|b| b.l10_km.is_finite())
                .min_by(|a, b| a.l10_km.total_cmp(&b.l10_km))
            {
                if min.l10_km < w.l10_km {
                    fail(
                        "worst_bearing".into(),
                        r.worst_bearing.clone(),
                        format!(
                            "is not the bearing with the smallest l10_km ({} has {} km, {} has {} km)",
                            min.id,
                            crate::render::num_exact(min.l10_km),
                            w.id,
                            crate::render::num_exact(w.l10_km)
                        ),
                    );
                }
            }
        }
    }
}

/// At least one condition, ids unique, weights finite and ≥ 0.
fn check_conditions(r: &Report, fail: &mut Fail) {
    if r.conditions.is_empty() {
        fail(
            "conditions".into(),
            "[]".into(),
            "the report lists no simulated condition".into(),
        );
    }
    let mut ids = HashSet::new();
    for (i, c) in r.conditions.iter().enumerate() {
        if !ids.insert(c.id.as_str()) {
            fail(
                format!("conditions[{i}].id"),
                c.id.clone(),
                "repeated condition id".into(),
            );
        }
        if !(c.weight_km.is_finite() && c.weight_km >= 0.0) {
            fail(
                format!("conditions[{i}].weight_km"),
                crate::render::num_exact(c.weight_km),
                "must be a finite number ≥ 0".into(),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::fixture::sample_report;

    fn errors(r: &Report) -> String {
        verify(r, Path::new("r.json"))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    }

    #[test]
    fn sealed_report_verifies_and_edits_are_found() {
        let mut r = sample_report();
        assert_eq!(errors(&r), "");
        seal(&mut r);
        assert_eq!(errors(&r), "");
        // The digest survives a JSON round trip.
        let back: Report =
            serde_json::from_str(&serde_json::to_string_pretty(&r).unwrap()).unwrap();
        assert_eq!(errors(&back), "");
        // Timing is not covered.
        let mut t = r.clone();
        t.timing.wall_time_s = 99.0;
        assert_eq!(errors(&t), "");
        // Any other edit is.
        let mut e = r.clone();
        e.bearings[3].l10_km *= 2.0;
        assert!(errors(&e).contains("edited"), "{}", errors(&e));
        let mut e = r.clone();
        e.content_digest = None;
        assert!(errors(&e).contains("digest was removed"));
        // Both removed: accepted only from a revision before every build sealed.
        let mut e = r.clone();
        e.content_digest = None;
        e.coverage = None;
        e.tool.model_revision = FIRST_SEALED_REVISION - 1;
        assert_eq!(errors(&e), "");
        e.tool.model_revision = crate::provenance::MODEL_REVISION;
        assert!(errors(&e).contains("both were removed"), "{}", errors(&e));
    }

    #[test]
    fn inconsistent_reports_are_refused() {
        let mut r = sample_report();
        r.bearings.truncate(3);
        r.worst_bearing = "axlebox2_right".into();
        let e = errors(&r);
        assert!(
            e.contains("incomplete") && e.contains("axlebox4_right"),
            "{e}"
        );
        let mut r = sample_report();
        r.bearings[1].id = r.bearings[0].id.clone();
        assert!(errors(&r).contains("repeated bearing id"));
        let mut r = sample_report();
        r.worst_bearing = "axlebox9_left".into();
        assert!(errors(&r).contains("names no bearing"));
        let mut r = sample_report();
        r.bearings[0].l10_km = -1.0;
        let e = errors(&r);
        assert!(e.contains("bearings[0].l10_km") && e.contains("> 0"), "{e}");
        let mut r = sample_report();
        r.bearings[0].l10_km = 0.0;
        assert!(errors(&r).contains("bearings[0].l10_km"));
        let mut r = sample_report();
        r.worst_bearing = "axlebox1_left".into();
        assert!(errors(&r).contains("smallest l10_km"));
    }
}
