//! The module graph stays layered: every `crate::` path from one top-level module of `src/`
//! into another must be an edge of [`ALLOWED`], and the allowed edges form a DAG. An edge that
//! the code no longer uses fails too, so the table says exactly what depends on what. Adding an
//! edge is a design decision: change the table in the same commit and say why there.
//!
//! What counts: `crate::m` and `$crate::m` paths (also inside `use crate::{m, …}` groups) in
//! code and in `#[cfg(test)]` modules, with comments stripped (doc links are not dependencies),
//! and `super::` paths that climb out of a top-level module to the crate root.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Top-level module → the top-level modules it may use, bottom layers first.
const ALLOWED: &[(&str, &[&str])] = &[
    ("render", &[]),
    ("provenance", &[]),
    ("cpu", &[]),
    ("signal", &[]),
    ("memo", &[]),
    ("error", &["render"]),
    ("input", &["error"]),
    ("table", &["error", "input", "render"]),
    ("report_io", &["input"]),
    ("fatigue", &["error", "input", "render"]),
    ("config", &["error", "input", "render"]),
    // bearing → memo and route → memo: the crown's tabulated law and the rail samples are
    // built once per process through the one bounded memo.
    ("bearing", &["config", "cpu", "error", "memo"]),
    (
        "excitation",
        &["config", "error", "input", "provenance", "render", "table"],
    ),
    // life → cpu: the lamina accumulation of every output sample runs its loops 4-wide
    // through the run-time AVX dispatch, as the dynamics' kernels do.
    (
        "life",
        &["bearing", "config", "cpu", "error", "render", "table"],
    ),
    (
        "dynamics",
        &["bearing", "config", "cpu", "error", "excitation", "signal"],
    ),
    (
        "report",
        &["dynamics", "error", "provenance", "render", "report_io"],
    ),
    (
        "route",
        &[
            "bearing",
            "config",
            "dynamics",
            "error",
            "excitation",
            "fatigue",
            "input",
            "life",
            "memo",
            "provenance",
            "render",
            "report",
            "report_io",
        ],
    ),
    (
        "rules",
        &[
            "config",
            "error",
            "input",
            "life",
            "render",
            "report",
            "report_io",
        ],
    ),
    // uncertainty: the study over a route's samples, above route (the samples' reports) and
    // rules (the rules judged over the samples); uncertainty → input, error: `check` reads a
    // study and its samples' reports as it reads a report.
    (
        "uncertainty",
        &[
            "config",
            "error",
            "input",
            "provenance",
            "render",
            "report",
            "report_io",
            "rules",
        ],
    ),
    // plan → config: the maintenance costs (`config::MaintenanceSpec`) are the plan's own input
    // file, parsed and validated like every input file. plan → uncertainty: `plan
    // --uncertainty` judges every interval's rules over the samples as a study does.
    (
        "plan",
        &[
            "config",
            "error",
            "life",
            "render",
            "report",
            "report_io",
            "route",
            "rules",
            "uncertainty",
        ],
    ),
    (
        "cli",
        &[
            "bearing",
            "config",
            "dynamics",
            "error",
            "excitation",
            "fatigue",
            "input",
            "life",
            "plan",
            "provenance",
            "render",
            "report",
            "report_io",
            "route",
            "rules",
            "table",
            "uncertainty",
        ],
    ),
    // The fuzz targets' harness drives the library's readers and checks; it sits at the top but
    // uses no `cli` code (the command line's checks of file inputs live in the library).
    (
        "fuzzing",
        &[
            "bearing",
            "config",
            "excitation",
            "fatigue",
            "life",
            "report",
            "route",
            "rules",
            "table",
        ],
    ),
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The top-level modules: `src/x.rs` and `src/x/` (lib.rs and main.rs are the roots).
fn top_level_modules() -> BTreeSet<String> {
    let mut mods = BTreeSet::new();
    for e in std::fs::read_dir(src()).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        if p.is_dir()
            || (p.extension().is_some_and(|x| x == "rs") && stem != "lib" && stem != "main")
        {
            mods.insert(stem);
        }
    }
    mods
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The text with `//` comments (doc comments included), `/* */` comments and the contents of
/// string and character literals removed, so that only code remains.
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let mut depth = 0;
                while i < b.len() {
                    if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                        depth += 1;
                        i += 2;
                    } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
            b'r' if matches!(b.get(i + 1), Some(b'"') | Some(b'#'))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                // Raw string r"…" / r#"…"#.
                let mut j = i + 1;
                let mut hashes = 0;
                while b.get(j) == Some(&b'#') {
                    hashes += 1;
                    j += 1;
                }
                if b.get(j) != Some(&b'"') {
                    out.push('r');
                    i += 1;
                    continue;
                }
                j += 1;
                loop {
                    if j >= b.len() {
                        break;
                    }
                    if b[j] == b'"' && b[j + 1..].iter().take(hashes).all(|&c| c == b'#') {
                        j += 1 + hashes;
                        break;
                    }
                    j += 1;
                }
                out.push_str("\"\"");
                i = j;
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
                out.push_str("\"\"");
            }
            b'\'' => {
                // A char literal ('x', '\n', '\u{..}') is blanked; a lifetime ('a) is kept.
                let rest = &text[i + 1..];
                let close = match rest.chars().next() {
                    Some('\\') => rest.get(2..).and_then(|r| r.find('\'')).map(|k| k + 2),
                    Some(c) => rest[c.len_utf8()..]
                        .starts_with('\'')
                        .then_some(c.len_utf8()),
                    None => None,
                };
                match close {
                    Some(k) => {
                        out.push_str("' '");
                        i += k + 2;
                    }
                    None => {
                        out.push('\'');
                        i += 1;
                    }
                }
            }
            _ => {
                let ch = text[i..].chars().next().unwrap();
                out.push(ch);
                i += ch.len_utf8();
            }
        }
    }
    out
}

/// Identifiers after `crate::` / `$crate::`, including every first segment of a `crate::{…}`
/// group.
fn crate_paths(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(k) = rest.find("crate::") {
        let before = rest[..k].chars().last();
        let tail = &rest[k + "crate::".len()..];
        rest = tail;
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // e.g. `axlelife_crate::`
        }
        let tail = tail.trim_start();
        if let Some(group) = tail.strip_prefix('{') {
            let mut depth = 1;
            let mut item = String::new();
            let mut at_start = true;
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => {
                        if !item.is_empty() {
                            found.push(std::mem::take(&mut item));
                        }
                        at_start = true;
                        continue;
                    }
                    _ => {}
                }
                if depth == 1 && at_start {
                    if c.is_alphanumeric() || c == '_' {
                        item.push(c);
                    } else if !item.is_empty() {
                        found.push(std::mem::take(&mut item));
                        at_start = false;
                    }
                }
            }
            if !item.is_empty() {
                found.push(item);
            }
        } else {
            let id: String = tail
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            found.push(id);
        }
    }
    found
}

/// `super::` chains at column 0 that climb above the top-level module (a file at depth d inside
/// `src/` reaches the crate root with d `super::`s when the file is `mod.rs`, d + 1 otherwise
/// counting the file's own module). Nested `mod` blocks are indented, so column 0 is the file's
/// own module level.
fn escapes_to_root(code: &str, depth_to_root: usize) -> Vec<String> {
    let mut out = Vec::new();
    for line in code.lines() {
        let Some(path) = line
            .strip_prefix("use ")
            .or_else(|| line.strip_prefix("pub use "))
        else {
            continue;
        };
        let mut p = path;
        let mut n = 0;
        while let Some(r) = p.strip_prefix("super::") {
            n += 1;
            p = r;
        }
        if n >= depth_to_root {
            let id: String = p
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.push(id);
        }
    }
    out
}

/// Every edge between top-level modules found in the source, with one file that makes it.
fn edges_in_source(mods: &BTreeSet<String>) -> BTreeMap<(String, String), PathBuf> {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    files.sort();
    let mut edges = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(src()).unwrap();
        let parts: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().to_string())
            .collect();
        let top = parts[0].trim_end_matches(".rs").to_string();
        if top == "lib" || top == "main" {
            continue;
        }
        let is_mod_rs = parts.last().is_some_and(|p| p == "mod.rs");
        // Module depth below the crate root of the file's own module.
        let depth = parts.len() - usize::from(is_mod_rs);
        let code = code_only(&std::fs::read_to_string(&f).unwrap());
        let mut targets = crate_paths(&code);
        targets.extend(escapes_to_root(&code, depth));
        for t in targets {
            if t != top && mods.contains(&t) {
                edges
                    .entry((top.clone(), t))
                    .or_insert_with(|| rel.to_path_buf());
            }
        }
    }
    edges
}

fn allowed() -> BTreeMap<String, BTreeSet<String>> {
    ALLOWED
        .iter()
        .map(|(m, deps)| (m.to_string(), deps.iter().map(|d| d.to_string()).collect()))
        .collect()
}

#[test]
fn every_top_level_module_is_in_the_table() {
    let mods = top_level_modules();
    let table: BTreeSet<String> = allowed().keys().cloned().collect();
    assert_eq!(
        mods, table,
        "src/ has modules {mods:?}; the table of tests/layering.rs lists {table:?}"
    );
}

#[test]
fn the_allowed_edges_form_a_dag_listed_bottom_up() {
    // Listed bottom-up: each module may only use modules listed before it.
    let mut seen = BTreeSet::new();
    for (m, deps) in ALLOWED {
        for d in *deps {
            assert!(
                seen.contains(*d),
                "`{m}` may use `{d}`, which is not listed before it: the table must stay \
                 bottom-up (and so acyclic)"
            );
        }
        seen.insert(*m);
    }
}

#[test]
fn the_code_uses_exactly_the_allowed_edges() {
    let mods = top_level_modules();
    let found = edges_in_source(&mods);
    let allowed = allowed();
    let mut problems = Vec::new();
    for ((from, to), file) in &found {
        if !allowed.get(from).is_some_and(|a| a.contains(to)) {
            problems.push(format!(
                "src/{} uses crate::{to}: `{from}` → `{to}` is not an allowed edge",
                file.display()
            ));
        }
    }
    for (from, deps) in &allowed {
        for to in deps {
            if !found.contains_key(&(from.clone(), to.clone())) {
                problems.push(format!(
                    "`{from}` → `{to}` is allowed but no longer used: remove it from the table"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_scanner_sees_paths_groups_and_escapes_and_skips_comments() {
    let code = code_only(
        "use crate::{a::X, b, c::{D, E}};\n// crate::zz\n/// [`crate::yy`]\nlet s = \"crate::xx\";\nfn f<'a>(c: char) { let _ = crate::d::f(); let _ = '\"'; $crate::e::g(); }\n",
    );
    let mut p = crate_paths(&code);
    p.sort();
    assert_eq!(p, ["a", "b", "c", "d", "e"]);
    assert_eq!(
        escapes_to_root("use super::super::x::Y;\n    use super::super::z;\n", 2),
        ["x"]
    );
    assert!(escapes_to_root("use super::y;\n", 2).is_empty());
}
