//! Command-line conventions: completions, man page, version with the model revision,
//! clear messages for a plan given to `check` and a file given as `--out`, readable `--dry-run`.

mod common;
use common::{axlelife, axlelife_in};

#[test]
fn completions_and_man_page() {
    for shell in ["bash", "zsh", "fish"] {
        let r = axlelife(&["completions", shell]);
        assert_eq!(r.code, 0, "{shell}: {}", r.stderr);
        assert!(
            r.stdout.contains("axlelife") && r.stdout.contains("run-conditions"),
            "{shell}"
        );
    }
    let r = axlelife(&["completions", "tcsh"]);
    assert_eq!(r.code, 2);
    let r = axlelife(&["man"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.starts_with(".ie") || r.stdout.contains(".TH axlelife"),
        "{}",
        &r.stdout[..200]
    );
    assert!(r.stdout.contains("completions"));
}

#[test]
fn version_names_the_model_revision() {
    let r = axlelife(&["--version"]);
    assert_eq!(r.code, 0);
    assert_eq!(
        r.stdout.trim(),
        format!(
            "axlelife {} (simulation-model revision {})",
            env!("CARGO_PKG_VERSION"),
            axlelife::route::MODEL_REVISION
        )
    );
}

#[test]
fn check_on_a_plan_says_it_is_a_plan() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let r = axlelife(&[
        "check",
        "--rules",
        "multiple-unit-guideline",
        "reports/reference-hsr-plan/plan.json",
    ]);
    assert_eq!(r.code, 2, "{}", r.stdout);
    assert!(r.stderr.contains("maintenance plan"), "{}", r.stderr);
    assert!(!r.stderr.contains("missing field"), "{}", r.stderr);
}

#[test]
fn out_naming_a_file_is_a_clear_input_error() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("afile");
    std::fs::write(&f, "x").unwrap();
    for cmd in ["run", "plan"] {
        let mut args = vec![
            cmd,
            "profiles/routes/reference-hsr.yaml",
            "--out",
            f.to_str().unwrap(),
        ];
        if cmd == "plan" {
            args.extend(["--rules", "reprofiling-planning"]);
        }
        let r = axlelife(&args);
        assert_eq!(r.code, 2, "{cmd}: {}{}", r.stdout, r.stderr);
        assert!(r.stderr.contains("not a directory"), "{cmd}: {}", r.stderr);
        assert!(!r.stderr.contains("os error"), "{cmd}: {}", r.stderr);
    }
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "x");
}

#[test]
fn dry_run_prints_readable_numbers() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let r = axlelife(&["run", "profiles/routes/reference-hsr.yaml", "--dry-run"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("216 conditions"));
    // Each line starts with the condition id, 16 hex digits, which may read as a float
    // ("5554818744862e85"): only the numbers after it are checked.
    let numbers = r.stdout.lines().flat_map(|l| {
        l.split_once(' ')
            .map_or("", |(_, rest)| rest)
            .split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']')
    });
    for tok in numbers {
        if let Ok(v) = tok.parse::<f64>() {
            let digits = tok.trim_start_matches('-').replace('.', "");
            let digits = digits.split('e').next().unwrap().trim_start_matches('0');
            assert!(
                digits.len() <= 6 || tok.parse::<u64>().is_ok(),
                "{tok} ({v})"
            );
        }
    }
}

#[test]
fn every_command_that_prints_a_result_takes_format_and_json_and_says_what_out_is() {
    use clap::CommandFactory;
    let cli = axlelife::cli::Cli::command();
    for sub in cli.get_subcommands() {
        let name = sub.get_name();
        if matches!(name, "completions" | "man" | "help") {
            continue;
        }
        let arg = |id: &str| sub.get_arguments().find(|a| a.get_id() == id);
        let format = arg("format").unwrap_or_else(|| panic!("{name}: no --format"));
        let values: Vec<String> = format
            .get_possible_values()
            .iter()
            .map(|v| v.get_name().to_string())
            .collect();
        assert_eq!(values, ["text", "json", "markdown"], "{name}");
        assert!(arg("json").is_some(), "{name}: no --json alias");
        if let Some(out) = arg("out") {
            let help = out.get_help().map(|h| h.to_string()).unwrap_or_default();
            let says = help.contains("file") || help.contains("director");
            assert!(
                says,
                "{name}: --out help does not say file or directory: {help}"
            );
        }
    }
}

#[test]
fn json_and_format_json_print_the_same_and_markdown_is_tables() {
    for args in [
        &["bearing", "--radial-kn", "46.5"][..],
        &["life", "--radial-kn", "60", "--axial-kn", "5"][..],
        &["components"][..],
        &["spectra"][..],
    ] {
        let a = axlelife(&[args, &["--json"]].concat());
        let b = axlelife(&[args, &["--format", "json"]].concat());
        assert_eq!(a.code, 0, "{args:?}: {}", a.stderr);
        assert_eq!(a.stdout, b.stdout, "{args:?}");
        serde_json::from_str::<serde_json::Value>(&a.stdout).unwrap();
        let m = axlelife(&[args, &["--format", "markdown"]].concat());
        assert_eq!(m.code, 0);
        assert!(
            m.stdout.starts_with("## ") && m.stdout.contains("|---|"),
            "{}",
            m.stdout
        );
        let both = axlelife(&[args, &["--json", "--format", "text"]].concat());
        assert_eq!(both.code, 2, "{args:?}: --json and --format conflict");
    }
}

#[test]
fn run_dry_run_in_every_format() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let j = axlelife(&["run", "reference-hsr", "--dry-run", "--format", "json"]).json();
    assert_eq!(j["conditions"], 216);
    let c = &j["list"][0];
    assert_eq!(c["seed_text"].as_str().unwrap(), c["seed"].to_string());
    let m = axlelife(&["run", "reference-hsr", "--dry-run", "--format", "markdown"]);
    assert_eq!(m.code, 0);
    assert!(m.stdout.contains("| conditions | 216 |"), "{}", m.stdout);
    let p = axlelife(&[
        "plan",
        "reference-hsr",
        "--rules",
        "reprofiling-planning",
        "--dry-run",
        "--json",
    ])
    .json();
    assert_eq!(p["distinct_conditions"], 216);
    assert_eq!(p["intervals"].as_array().unwrap().len(), 11);
}

#[test]
fn out_of_the_wrong_kind_is_a_clear_input_error_for_every_command() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("afile");
    std::fs::write(&file, "x").unwrap();
    let (f, d) = (file.to_str().unwrap(), dir.path().to_str().unwrap());
    let missing = dir.path().join("no/such/folder/x.csv");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["schema", "--out", f], "not a directory"),
        (
            vec!["simulate", "wheelset-dipped-joint", "--out", f],
            "not a directory",
        ),
        (
            vec!["conditions", "reference-hsr", "--out", d],
            "is a directory",
        ),
        (vec!["track-receptance", "--out", d], "is a directory"),
        (
            vec![
                "irregularity",
                "--spectrum",
                "cn-hsr-ballastless",
                "--length-m",
                "100",
            ],
            "is a directory",
        ),
        (
            vec![
                "conditions",
                "reference-hsr",
                "--out",
                missing.to_str().unwrap(),
            ],
            "does not exist",
        ),
    ];
    for (mut args, want) in cases {
        if args[0] == "irregularity" {
            args.extend(["--dx-m", "0.25", "--seed", "1", "--out", d]);
        }
        let r = axlelife(&args);
        assert_eq!(r.code, 2, "{args:?}: {}{}", r.stdout, r.stderr);
        assert!(r.stderr.contains(want), "{args:?}: {}", r.stderr);
        assert!(!r.stderr.contains("os error"), "{args:?}: {}", r.stderr);
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn every_man_page_the_main_page_refers_to_is_produced() {
    let r = axlelife(&["man"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The references of the main page, `axlelife\-wheel(1)` in roff.
    let refs: Vec<String> = r
        .stdout
        .split("axlelife\\-")
        .skip(1)
        .filter_map(|t| t.split_once("(1)").map(|(name, _)| name.to_string()))
        .filter(|n| {
            n.chars()
                .all(|c| c.is_ascii_lowercase() || c == '\\' || c == '-')
        })
        .map(|n| n.replace("\\-", "-"))
        .collect();
    assert!(
        refs.len() >= 20 && refs.contains(&"wheel".to_string()),
        "{refs:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("man1");
    let w = axlelife_in(dir.path(), &["man", "--out", "man1"]);
    assert_eq!(w.code, 0, "{}", w.stderr);
    assert!(
        w.stdout
            .contains(&format!("wrote {} man pages", refs.len() + 1)),
        "{}",
        w.stdout
    );
    assert!(out.join("axlelife.1").is_file());
    for name in &refs {
        let page = std::fs::read_to_string(out.join(format!("axlelife-{name}.1")))
            .unwrap_or_else(|e| panic!("axlelife-{name}.1: {e}"));
        assert!(
            page.contains(&format!(".TH axlelife-{name} 1 ")) && page.contains("axlelife 0."),
            "{name}: {}",
            &page[..200]
        );
        // The same page on stdout with `man <command>`.
        let one = axlelife(&["man", name]);
        assert_eq!(one.code, 0, "{name}: {}", one.stderr);
        assert_eq!(one.stdout, page, "{name}");
    }
    let wheel = std::fs::read_to_string(out.join("axlelife-wheel.1")).unwrap();
    assert!(wheel.contains("wheel\\-diameter\\-mm"), "{wheel}");
    axlelife(&["man", "nosuch"]).bad_input(&["`COMMAND` = nosuch", "no such command", "wheel"]);
    // --out must be a folder.
    std::fs::write(dir.path().join("file"), b"x").unwrap();
    axlelife_in(dir.path(), &["man", "--out", "file"]).bad_input(&["--out", "not a directory"]);
}
