//! Reading `report.json` for a check: the version first, then the whole report.

use crate::error::{Error, InputError};
use crate::report::{Report, SCHEMA_VERSION};
use serde::Deserialize;
use std::path::Path;

/// Read and deserialise a report file. Errors (exit 2) name the file, line and column.
pub fn read_report(path: &Path) -> Result<Report, Error> {
    let text = crate::input::read_text(path, crate::input::MAX_JSON_BYTES)?;
    report_from_str(&text, path)
}

/// Deserialise report JSON read from `origin`. The `schema_version` is checked before the rest,
/// so a report of another version gets a version message, not an error about some field.
pub fn report_from_str(text: &str, origin: &Path) -> Result<Report, Error> {
    #[derive(Deserialize)]
    struct VersionOnly {
        schema_version: Option<serde_json::Value>,
    }
    if text.trim().is_empty() {
        return Err(InputError::new(format!(
            "the file is empty; expected a report (JSON, schema_version {SCHEMA_VERSION})"
        ))
        .in_file(origin)
        .into());
    }
    if let Some(e) = not_a_report(text, origin) {
        return Err(e);
    }
    if !text.trim_start().starts_with('{') {
        return Err(InputError::new(format!(
            "not a report: expected a JSON object with `schema_version` {SCHEMA_VERSION}"
        ))
        .in_file(origin)
        .at(1, 1)
        .into());
    }
    let json_err = |e: serde_json::Error, what: &str| -> Error {
        // The location goes in front, as for YAML files.
        let msg = crate::config::yaml::clean_message(&e.to_string());
        let mut err = InputError::new(format!("{what}: {msg}")).in_file(origin);
        if e.line() > 0 {
            err = err.at(e.line(), e.column());
            // A wrong type names the field it is in (serde_json only gives the position).
            if e.classify() == serde_json::error::Category::Data {
                if let Some(path) = json_path_at(text, e.line(), e.column()) {
                    err = err.field(path);
                }
            }
        }
        err.into()
    };
    let head: VersionOnly =
        serde_json::from_str(text).map_err(|e| json_err(e, "not a valid report"))?;
    let bad_version = |v: String| -> Error {
        InputError::new(format!(
            "schema_version {v} not supported by this build (reads {SCHEMA_VERSION})"
        ))
        .in_file(origin)
        .field("schema_version")
        .into()
    };
    match head.schema_version {
        None => {
            return Err(InputError::new(format!(
                "not a report: no `schema_version` (this build reads {SCHEMA_VERSION})"
            ))
            .in_file(origin)
            .into())
        }
        Some(serde_json::Value::Number(n)) if n.as_u64() == Some(SCHEMA_VERSION as u64) => {}
        Some(v) => {
            let mut e = bad_version(v.to_string());
            if let (Error::Input(errs), Some(line)) = (&mut e, line_of_key(text, "schema_version"))
            {
                errs[0].line = Some(line);
            }
            return Err(e);
        }
    }
    let report: Report =
        serde_json::from_str(text).map_err(|e| json_err(e, "not a valid report"))?;
    // A report must be complete and unedited before any rule is evaluated against it.
    crate::report::verify::verify(&report, origin)?;
    Ok(report)
}

/// 1-based line of the first `"key":` in `text`.
fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let pat = format!("\"{key}\"");
    text.lines().position(|l| l.contains(&pat)).map(|i| i + 1)
}

/// Field path (`bearings[0].l10_km`) of the JSON value being read at 1-based `line`, `column`
/// of `text` (where serde_json stopped): a scan that follows object keys and array indices.
/// `None` at the top level.
fn json_path_at(text: &str, line: usize, column: usize) -> Option<String> {
    enum Frame {
        Object { key: Option<String>, in_value: bool },
        Array { index: usize },
    }
    let mut stack: Vec<Frame> = Vec::new();
    let (mut l, mut c) = (1usize, 0usize);
    let mut chars = text.chars();
    while let Some(ch) = chars.next() {
        if ch == '\n' {
            l += 1;
            c = 0;
        } else {
            c += 1;
        }
        if l > line || (l == line && c > column) {
            break;
        }
        match ch {
            '{' => stack.push(Frame::Object {
                key: None,
                in_value: false,
            }),
            '[' => stack.push(Frame::Array { index: 0 }),
            '}' | ']' => {
                stack.pop();
            }
            ':' => {
                if let Some(Frame::Object { in_value, .. }) = stack.last_mut() {
                    *in_value = true;
                }
            }
            ',' => match stack.last_mut() {
                Some(Frame::Object { key, in_value }) => {
                    *key = None;
                    *in_value = false;
                }
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            '"' => {
                let mut s = String::new();
                let mut escaped = false;
                for ch in chars.by_ref() {
                    c += 1;
                    if escaped {
                        escaped = false;
                        s.push(ch);
                    } else if ch == '\\' {
                        escaped = true;
                    } else if ch == '"' {
                        break;
                    } else {
                        s.push(ch);
                    }
                }
                if let Some(Frame::Object {
                    key,
                    in_value: false,
                }) = stack.last_mut()
                {
                    *key = Some(s);
                }
            }
            _ => {}
        }
    }
    let mut path = String::new();
    for f in &stack {
        match f {
            Frame::Object {
                key: Some(k),
                in_value: true,
            } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object { .. } => {}
            Frame::Array { index } => path.push_str(&format!("[{index}]")),
        }
    }
    (!path.is_empty()).then_some(path)
}

/// A maintenance plan (`plan.json`) or an uncertainty study given where a report is expected:
/// say so, instead of the message about the first field a report has and they lack.
fn not_a_report(text: &str, origin: &Path) -> Option<Error> {
    #[derive(Deserialize)]
    struct KindOnly {
        kind: Option<String>,
    }
    let k: KindOnly = serde_json::from_str(text).ok()?;
    if k.kind.as_deref() == Some(crate::report::STUDY_KIND) {
        return Some(
            InputError::new(
                "this is an uncertainty study (uncertainty.json, from `axlelife uncertainty`), \
                 not a route report: `check --rules R` judges it over its samples; each \
                 sample's own report is in its samples/ folder",
            )
            .in_file(origin)
            .into(),
        );
    }
    (k.kind.as_deref() == Some(crate::report::PLAN_KIND)).then(|| {
        InputError::new(
            "this is a maintenance plan (plan.json, from `axlelife plan`), not a route report: \
             `check` reads the report.json of `axlelife run`; a plan already holds each \
             interval's verdicts (see plan.md)",
        )
        .in_file(origin)
        .into()
    })
}

#[cfg(test)]
mod tests {
    use super::json_path_at;

    #[test]
    fn path_of_a_position() {
        let t = "{\n  \"a\": {\"b\": [1, {\"c\": \"x\"}]},\n  \"d\": \"e\\\"\"\n}";
        // Inside "c"'s value on line 2, and at the end of "d"'s value on line 3.
        assert_eq!(json_path_at(t, 2, 26).as_deref(), Some("a.b[1].c"));
        assert_eq!(json_path_at(t, 3, 12).as_deref(), Some("d"));
        assert_eq!(json_path_at(t, 1, 1), None);
    }
}
