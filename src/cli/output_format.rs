//! One output-format convention for every command that prints a result:
//! `--format text|json|markdown` (flatten [`FormatArgs`] into the command's arguments), with
//! `--json` as the alias of `--format json` — on the commands that accept it, it is a
//! contract with users' scripts.
//!
//! - **text** (the default): for people; each command keeps its own layout.
//! - **json**: one JSON document on stdout, every number in full precision (shortest
//!   round-trip), for scripts.
//! - **markdown**: the same content as the JSON, as headings and tables
//!   ([`markdown`]), numbers to 6 significant digits ([`human`]): for a CI job summary
//!   (`$GITHUB_STEP_SUMMARY`) or a merge-request note.
//!
//! Progress, notes and warnings go to stderr in every format, so stdout holds only the result.

use crate::render::{esc_md_cell, Align, Span, Table};
use serde::Serialize;
use serde_json::Value;
use std::fmt::Write as _;

/// The format of a command's result on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum OutputFormat {
    /// Readable text (the default).
    #[default]
    Text,
    /// One JSON document, full precision.
    Json,
    /// Headings and tables (a CI job summary).
    Markdown,
}

impl From<OutputFormat> for crate::rules::Format {
    fn from(f: OutputFormat) -> Self {
        match f {
            OutputFormat::Text => crate::rules::Format::Text,
            OutputFormat::Json => crate::rules::Format::Json,
            OutputFormat::Markdown => crate::rules::Format::Markdown,
        }
    }
}

/// `--format` and its alias `--json`; `#[command(flatten)]` it into a command's arguments.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct FormatArgs {
    /// Format of the result on stdout: text (default), json (for scripts, full precision) or
    /// markdown (a CI job summary).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<OutputFormat>,
    /// Same as `--format json`.
    #[arg(long, conflicts_with = "format")]
    pub json: bool,
}

impl FormatArgs {
    /// The chosen format (text when neither flag is given).
    pub fn get(&self) -> OutputFormat {
        if self.json {
            OutputFormat::Json
        } else {
            self.format.unwrap_or_default()
        }
    }

    /// Whether `--format` or `--json` was given at all.
    pub fn given(&self) -> bool {
        self.json || self.format.is_some()
    }
}

/// Print a command's result in `format`: JSON of `value`, Markdown of the same value under
/// `title`, or the command's own text layout (`text` prints it).
pub fn emit<T: Serialize>(
    format: OutputFormat,
    title: &str,
    value: &T,
    text: impl FnOnce(),
) -> crate::Result<()> {
    match format {
        OutputFormat::Text => text(),
        OutputFormat::Json => println!("{}", to_json(value)?),
        OutputFormat::Markdown => print!("{}", markdown(title, &to_value(value)?)),
    }
    Ok(())
}

fn to_json<T: Serialize>(v: &T) -> crate::Result<String> {
    serde_json::to_string_pretty(v).map_err(|e| crate::Error::Other(e.to_string()))
}

fn to_value<T: Serialize>(v: &T) -> crate::Result<Value> {
    serde_json::to_value(v).map_err(|e| crate::Error::Other(e.to_string()))
}

/// A number for people: rounded to 6 significant digits and written in its shortest form
/// (0.019999999999999997 → `0.02`, 3.0 → `3`), in exponent form outside [1e-3, 1e6)
/// (1.5e8 → `1.5e8`).
pub fn human(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let r: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    let a = r.abs();
    if (1e-3..1e6).contains(&a) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

/// Markdown of a JSON value: `## title`, then the object's scalar fields as a field/value
/// table, each array of objects as a table (one column per key), each nested object as a
/// subsection; arrays of scalars are joined with commas. Deterministic: fields sorted by
/// name (serde_json's map order).
pub fn markdown(title: &str, v: &Value) -> String {
    let mut s = String::new();
    section(&mut s, 2, title, v);
    s
}

fn section(s: &mut String, level: usize, title: &str, v: &Value) {
    let _ = writeln!(s, "{} {}\n", "#".repeat(level.min(6)), title);
    match v {
        Value::Object(m) => {
            let scalars: Vec<(&String, &Value)> = m.iter().filter(|(_, x)| is_cell(x)).collect();
            if !scalars.is_empty() {
                let mut t = Table::new(&[("field", Align::Left), ("value", Align::Left)]);
                for (k, x) in scalars {
                    t.row(vec![
                        vec![Span::plain(k.as_str())],
                        vec![Span::plain(cell(x))],
                    ]);
                }
                s.push_str(&t.markdown());
                s.push('\n');
            }
            for (k, x) in m.iter().filter(|(_, x)| !is_cell(x)) {
                section(s, level + 1, k, x);
            }
        }
        Value::Array(items) => table(s, level, items),
        other => {
            let _ = writeln!(s, "{}\n", cell(other));
        }
    }
}

/// A value shown in one table cell: scalars, arrays of scalars, empty arrays and objects.
fn is_cell(v: &Value) -> bool {
    match v {
        Value::Array(a) => a.iter().all(|x| !x.is_object() && !x.is_array()),
        Value::Object(m) => m.is_empty(),
        _ => true,
    }
}

/// Rows of objects as one table; an object's nested objects become `key.sub` columns. Rows
/// that hold tables of their own (arrays of objects) become subsections, named by their `name`
/// or `id` field.
fn table(s: &mut String, level: usize, items: &[Value]) {
    if items.iter().any(|x| !x.is_object()) {
        for x in items {
            let _ = writeln!(s, "- {}", esc_md_cell(&cell_or_json(x)));
        }
        s.push('\n');
        return;
    }
    let rows: Vec<Vec<(String, &Value)>> = items
        .iter()
        .map(|x| {
            let mut r = Vec::new();
            flatten("", x, &mut r);
            r
        })
        .collect();
    if rows.iter().any(|r| r.iter().any(|(_, x)| !is_cell(x))) {
        for (i, x) in items.iter().enumerate() {
            let name = ["name", "id", "route", "bearing", "case"]
                .iter()
                .find_map(|k| x.get(*k).and_then(Value::as_str))
                .map_or(format!("{}", i + 1), str::to_string);
            section(s, level + 1, &name, x);
        }
        return;
    }
    let mut cols: Vec<String> = Vec::new();
    for r in &rows {
        for (k, _) in r {
            if !cols.contains(k) {
                cols.push(k.clone());
            }
        }
    }
    if cols.is_empty() {
        s.push_str("(none)\n\n");
        return;
    }
    let cols_aligned: Vec<(&str, Align)> = cols.iter().map(|c| (c.as_str(), Align::Left)).collect();
    let mut t = Table::new(&cols_aligned);
    for r in &rows {
        t.row(
            cols.iter()
                .map(|c| {
                    let text = r
                        .iter()
                        .find(|(k, _)| k == c)
                        .map_or(String::new(), |(_, x)| cell_or_json(x));
                    vec![Span::plain(text)]
                })
                .collect(),
        );
    }
    s.push_str(&t.markdown());
    s.push('\n');
}

fn flatten<'a>(prefix: &str, v: &'a Value, out: &mut Vec<(String, &'a Value)>) {
    match v {
        Value::Object(m) if !m.is_empty() => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        _ => out.push((prefix.to_string(), v)),
    }
}

fn cell_or_json(v: &Value) -> String {
    if is_cell(v) {
        cell(v)
    } else {
        v.to_string()
    }
}

fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Bool(b) => String::from(if *b { "yes" } else { "no" }),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.to_string(),
            (_, Some(u), _) => u.to_string(),
            (_, _, Some(f)) => human(f),
            _ => n.to_string(),
        },
        Value::String(t) => t.clone(),
        Value::Array(a) => a.iter().map(cell).collect::<Vec<_>>().join(", "),
        Value::Object(_) => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        f: FormatArgs,
    }

    #[test]
    fn format_and_its_json_alias() {
        let p = |a: &[&str]| Cli::try_parse_from(a).map(|c| c.f.get());
        assert_eq!(p(&["x"]).unwrap(), OutputFormat::Text);
        assert_eq!(p(&["x", "--json"]).unwrap(), OutputFormat::Json);
        assert_eq!(p(&["x", "--format", "json"]).unwrap(), OutputFormat::Json);
        assert_eq!(
            p(&["x", "--format", "markdown"]).unwrap(),
            OutputFormat::Markdown
        );
        assert!(p(&["x", "--format", "yaml"]).is_err());
        assert!(p(&["x", "--json", "--format", "text"]).is_err());
        assert!(!Cli::try_parse_from(["x"]).unwrap().f.given());
    }

    #[test]
    fn human_numbers() {
        assert_eq!(human(0.019999999999999997), "0.02");
        assert_eq!(human(3.0), "3");
        assert_eq!(human(-2.5e-7), "-2.5e-7");
        assert_eq!(human(1.5e8), "1.5e8");
        assert_eq!(human(123456.7), "123457");
        assert_eq!(human(999999.7), "1e6");
        assert_eq!(human(0.0), "0");
    }

    #[test]
    fn markdown_of_objects_and_rows() {
        let v = serde_json::json!({
            "bearing": "b|1",
            "q_max_n": 1234.5678,
            "ok": true,
            "lines_hz": [10.32, 20.64],
            "rows": [{"row": 1, "load": {"radial_n": 1.0}}, {"row": 2, "extra": null}],
            "stress": {"inner_mpa": 900.0}
        });
        let md = markdown("bearing", &v);
        assert_eq!(
            md,
            "## bearing\n\n| field | value |\n|---|---|\n| bearing | b\\|1 |\n\
             | lines_hz | 10.32, 20.64 |\n| ok | yes |\n| q_max_n | 1234.57 |\n\n\
             ### rows\n\n| load.radial_n | row | extra |\n|---|---|---|\n| 1 | 1 |  |\n\
             |  | 2 |  |\n\n### stress\n\n| field | value |\n|---|---|\n| inner_mpa | 900 |\n\n"
        );
    }
}
