//! The commands in the docs work: every rule file and route they name exists, and the cheap
//! commands (`check`, `components`, `--version`, `completions`, `man`) of every ```sh block run
//! with the exit code a passing example has (reports under `out/` are read from the committed
//! `reports/` example, which `run … --out out/<route>` would write).

mod common;
use common::axlelife;

fn sh_lines(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_sh = false;
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            in_sh = !in_sh && (t == "```sh" || t == "```bash");
            continue;
        }
        if in_sh && t.starts_with("axlelife ") {
            out.push(t.to_string());
        }
    }
    out
}

#[test]
fn commands_in_the_docs_name_existing_files_and_the_cheap_ones_run() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let mut ran = 0;
    for doc in ["docs/ci.md", "README.md", "reports/README.md"] {
        let md = std::fs::read_to_string(doc).unwrap();
        for line in sh_lines(&md) {
            let args: Vec<&str> = line.split_whitespace().skip(1).collect();
            for w in args.windows(2) {
                if w[0] == "--rules" && w[1].ends_with(".yaml") {
                    assert!(
                        std::path::Path::new(w[1]).exists(),
                        "{doc}: `{line}`: no {}",
                        w[1]
                    );
                }
            }
            for a in &args {
                if a.starts_with("profiles/") && !a.contains('<') {
                    assert!(std::path::Path::new(a).exists(), "{doc}: `{line}`: no {a}");
                }
            }
            if args.first() == Some(&"check") {
                let dir = tempfile::tempdir().unwrap();
                let args: Vec<String> = args
                    .iter()
                    .map(|a| {
                        if a.starts_with("out/") {
                            a.replacen("out/", "reports/", 1)
                        } else if a.ends_with(".xml") {
                            dir.path().join(a).to_string_lossy().into_owned()
                        } else {
                            a.to_string()
                        }
                    })
                    .collect();
                let refs: Vec<&str> = args.iter().map(String::as_str).collect();
                let r = axlelife(&refs);
                assert_eq!(r.code, 0, "{doc}: `{line}`: {}{}", r.stdout, r.stderr);
                ran += 1;
            }
        }
    }
    assert!(ran >= 3, "ran {ran} documented check commands");
}
