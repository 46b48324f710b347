//! Command-line conventions (issue 20): completions, man page, version with the model revision,
//! clear messages for a plan given to `check` and a file given as `--out`, readable `--dry-run`.

mod common;
use common::axlelife;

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
    assert!(r.stdout.contains("108 conditions"));
    for tok in r
        .stdout
        .split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']')
    {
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
