//! Sharded runs end to end on a small route: `conditions`, `run-conditions` in
//! separate processes (1 and 3 shards, killed and re-run, racing), `merge`, and the Slurm and
//! Kubernetes examples. Every merged report.json must equal the single `run`'s byte for byte up
//! to its `timing` block (the last field).

mod common;
use common::{axlelife_in, write_file, SmallRoute};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

const BIN: &str = env!("CARGO_BIN_EXE_axlelife");

/// Two segments × two polygon states = four conditions, 0.2 s simulated each.
fn route(seed: u64) -> String {
    SmallRoute {
        name: "small-shard",
        seed,
        window_s: 0.1,
        settle_s: 0.1,
        segments: vec![("a", 10.0, 250.0, 1.0), ("b", 5.0, 300.0, 1.2)],
        ..SmallRoute::default()
    }
    .yaml()
}

struct Fixture {
    dir: tempfile::TempDir,
    route: PathBuf,
    plan: PathBuf,
    /// report.json of the single-machine `run`.
    single: String,
    /// The single run's store.
    store: PathBuf,
    ids: Vec<String>,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let route = write_file(dir.path(), "small.yaml", &route(11));
        let store = dir.path().join("single-store");
        let out = dir.path().join("single");
        let r = axlelife_in(
            dir.path(),
            &[
                "run",
                "small.yaml",
                "--out",
                out.to_str().unwrap(),
                "--store",
                store.to_str().unwrap(),
                "--threads",
                "2",
            ],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        let single = std::fs::read_to_string(out.join("report.json")).unwrap();
        let plan = dir.path().join("plan.json");
        let r = axlelife_in(
            dir.path(),
            &["conditions", "small.yaml", "--out", "plan.json"],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert!(r.stdout.contains("balance"), "{}", r.stdout);
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
        let ids: Vec<String> = v["conditions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["id"].as_str().unwrap().to_string())
            .collect();
        assert_eq!(ids.len(), 4, "{v}");
        Fixture {
            dir,
            route,
            plan,
            single,
            store,
            ids,
        }
    })
}

fn run_in(dir: &Path, args: &[&str]) -> common::Run {
    axlelife_in(dir, args)
}

/// A new directory holding the fixture's route as `small.yaml`.
fn dir_with_route() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    write_file(d.path(), "small.yaml", &route(11));
    d
}

/// [`dir_with_route`] with the route's conditions file `plan.json` written beside it.
fn dir_with_route_and_conditions() -> tempfile::TempDir {
    let d = dir_with_route();
    let r = run_in(
        d.path(),
        &["conditions", "small.yaml", "--out", "plan.json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    d
}

/// A new store holding the single run's entries except `skip`.
fn store_without(name: &str, skip: &[&str]) -> PathBuf {
    let f = fixture();
    let s = f.dir.path().join(name);
    std::fs::create_dir_all(&s).unwrap();
    for id in &f.ids {
        if !skip.contains(&id.as_str()) {
            let file = format!("{id}.json");
            std::fs::copy(f.store.join(&file), s.join(&file)).unwrap();
        }
    }
    s
}

/// Merge `store` into the new folder `out` of the fixture directory.
fn merge_run(store: &Path, out: &str) -> common::Run {
    let f = fixture();
    let out = f.dir.path().join(out);
    let plan = f.plan.to_str().unwrap();
    let (store, out) = (store.to_str().unwrap(), out.to_str().unwrap());
    run_in(
        f.dir.path(),
        &["merge", plan, "--store", store, "--out", out],
    )
}

/// Merge `store` into a new folder and return the route's report.json.
fn merge(store: &Path, out: &str) -> String {
    let r = merge_run(store, out);
    assert_eq!(r.code, 0, "stdout {}\nstderr {}", r.stdout, r.stderr);
    let report = fixture()
        .dir
        .path()
        .join(out)
        .join("small-shard/report.json");
    std::fs::read_to_string(report).unwrap()
}

/// Byte identity up to the `timing` block (the report's last field); the timing block of a merge
/// says every condition came from the store.
fn assert_same_report(merged: &str) {
    let single = &fixture().single;
    let cut = |s: &str| s.find("\"timing\"").expect("a timing block");
    assert_eq!(
        &single[..cut(single)],
        &merged[..cut(merged)],
        "merged report differs from the single run"
    );
    let v: Value = serde_json::from_str(merged).unwrap();
    let t = &v["timing"];
    assert_eq!(t["conditions_simulated"], 0);
    assert_eq!(t["conditions_from_cache"], 4);
    let keys: BTreeSet<_> = t.as_object().unwrap().keys().cloned().collect();
    let single_v: Value = serde_json::from_str(single).unwrap();
    let single_keys: BTreeSet<_> = single_v["timing"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(keys, single_keys);
    // timing is the last field: nothing after it but its own object.
    assert!(merged.trim_end().ends_with('}'));
}

/// Final entries of a store (temporary files excluded), each decoded and checked against its name.
fn entries(store: &Path) -> Vec<String> {
    let mut ids = Vec::new();
    for e in std::fs::read_dir(store).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            assert!(name.contains(".tmp."), "unexpected file {name}");
            continue;
        }
        let id = name
            .strip_suffix(".json")
            .expect("a .json entry")
            .to_string();
        let bytes = std::fs::read(store.join(&name)).unwrap();
        let r = axlelife::route::cache::decode(&bytes)
            .unwrap_or_else(|e| panic!("entry {name} is corrupt: {e}"));
        assert_eq!(r.id, id);
        ids.push(id);
    }
    ids.sort();
    let unique: BTreeSet<_> = ids.iter().collect();
    assert_eq!(unique.len(), ids.len(), "duplicate entries");
    ids
}

fn spawn_shard(store: &Path, shard: &str) -> std::process::Child {
    let f = fixture();
    Command::new(BIN)
        .args([
            "run-conditions",
            f.plan.to_str().unwrap(),
            "--shard",
            shard,
            "--store",
            store.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .current_dir(f.dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn finish(c: std::process::Child) -> String {
    let o = c.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "run-conditions failed: {err}");
    assert!(!err.contains("panicked"), "{err}");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn three_shards_in_separate_processes_merge_to_the_single_run() {
    let f = fixture();
    let s3 = f.dir.path().join("store-3");
    let children: Vec<_> = (0..3)
        .map(|i| spawn_shard(&s3, &format!("{i}/3")))
        .collect();
    let mut total = 0;
    for (i, c) in children.into_iter().enumerate() {
        let out = finish(c);
        assert!(out.contains(&format!("shard {i}/3")), "{out}");
        let k: usize = out
            .split(": ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .unwrap()
            .parse()
            .unwrap();
        total += k;
    }
    assert_eq!(total, 4);
    assert_eq!(entries(&s3), f.ids);
    assert_same_report(&merge(&s3, "merged-3"));
    // A re-run of a finished shard simulates nothing.
    let out = finish(spawn_shard(&s3, "1/3"));
    assert!(out.contains(" 0 simulated"), "{out}");
}

/// One shard (the whole route) in a separate process, killed (SIGKILL) mid-run and re-run.
#[test]
fn one_shard_killed_mid_run_and_rerun_completes_the_store() {
    let f = fixture();
    let store = f.dir.path().join("store-1");
    let mut child = spawn_shard(&store, "0/1");
    // Kill it after its first entry (the next one is then being simulated), or when done.
    let t0 = std::time::Instant::now();
    loop {
        if (store.is_dir() && !entries(&store).is_empty())
            || child.try_wait().unwrap().is_some()
            || t0.elapsed().as_secs() > 300
        {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
    // Whatever is there decodes; nothing half-written sits under a final name.
    let after_kill = entries(&store);
    assert!(
        !after_kill.is_empty() && after_kill.len() <= 4,
        "{after_kill:?}"
    );
    let out = finish(spawn_shard(&store, "0/1"));
    assert!(out.contains("shard 0/1"), "{out}");
    assert!(
        out.contains(&format!("{} already in", after_kill.len())),
        "the re-run skips what the killed run stored: {out}"
    );
    assert_eq!(entries(&store), f.ids);
    assert_same_report(&merge(&store, "merged-1"));
}

#[test]
fn two_tasks_racing_on_one_condition_leave_one_valid_entry() {
    let f = fixture();
    let store = store_without("store-race", &[&f.ids[1]]);
    let a = spawn_shard(&store, "0/1");
    let b = spawn_shard(&store, "0/1");
    let (oa, ob) = (finish(a), finish(b));
    assert!(oa.contains("shard 0/1") && ob.contains("shard 0/1"));
    assert_eq!(entries(&store), f.ids);
    // Both renamed complete files: no temporary file is left.
    let temps = std::fs::read_dir(&store)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with('.')
        })
        .count();
    assert_eq!(temps, 0);
    assert_same_report(&merge(&store, "merged-race"));
}

#[test]
fn merge_names_missing_and_corrupt_conditions_and_exits_2() {
    let f = fixture();
    let store = store_without("store-partial", &[&f.ids[3]]);
    let bad = store.join(format!("{}.json", f.ids[0]));
    let mut bytes = std::fs::read(&bad).unwrap();
    let n = bytes.len();
    bytes.truncate(n / 2);
    std::fs::write(&bad, bytes).unwrap();
    let r = run_in(
        f.dir.path(),
        &[
            "merge",
            "plan.json",
            "--store",
            store.to_str().unwrap(),
            "--out",
            "merged-partial",
        ],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains(&format!("{} missing", f.ids[3])),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains(&format!("{} corrupt", f.ids[0])),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("2 of 4"), "{}", r.stderr);
    for id in [&f.ids[1], &f.ids[2]] {
        assert!(!r.stderr.contains(id.as_str()), "{}", r.stderr);
    }
    assert!(!f.dir.path().join("merged-partial").exists());
    // An empty or absent store.
    let r = run_in(
        f.dir.path(),
        &[
            "merge",
            "plan.json",
            "--store",
            "no-such-store",
            "--out",
            "x",
        ],
    );
    r.bad_input(&["no-such-store"]);
}

#[test]
fn merge_refuses_a_route_changed_since_conditions() {
    let f = fixture();
    let d = dir_with_route_and_conditions();
    let merge_again = || {
        let store = f.store.to_str().unwrap();
        run_in(
            d.path(),
            &["merge", "plan.json", "--store", store, "--out", "out"],
        )
    };
    write_file(d.path(), "small.yaml", &route(12));
    let r = merge_again();
    r.bad_input(&["small-shard", "changed since", "content digest"]);
    // A comment and a layout change leave the content (and the stored results) valid: merged,
    // with a note.
    let edited = format!(
        "# reviewed 2026-12-13\n{}",
        route(11).replace("seed: 11", "seed:   11")
    );
    write_file(d.path(), "small.yaml", &edited);
    let r = merge_again();
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.contains("comments or layout"), "{}", r.stderr);
    // The same results; only the recorded input digest (of the new text) differs.
    let merged: Value = serde_json::from_str(
        &std::fs::read_to_string(d.path().join("out/small-shard/report.json")).unwrap(),
    )
    .unwrap();
    let single: Value = serde_json::from_str(&f.single).unwrap();
    assert_eq!(merged["bearings"], single["bearings"]);
    assert_ne!(merged["input_digest"], single["input_digest"]);
}

#[test]
fn shards_from_flags_and_scheduler_environment() {
    let f = fixture();
    let dry = |args: &[&str], env: &[(&str, &str)]| {
        let mut c = Command::new(BIN);
        c.args(["run-conditions", "plan.json", "--store", "dry", "--dry-run"])
            .args(args)
            .current_dir(f.dir.path());
        for k in [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_STEP",
            "SLURM_ARRAY_TASK_COUNT",
            "JOB_COMPLETION_INDEX",
            "AXLELIFE_SHARDS",
        ] {
            c.env_remove(k);
        }
        c.envs(env.iter().copied());
        let o = c.output().unwrap();
        (
            o.status.code().unwrap(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    // The three shards of 3 partition the conditions.
    let mut seen = Vec::new();
    for i in 0..3 {
        let (code, out, err) = dry(&["--shard", &format!("{i}/3")], &[]);
        assert_eq!(code, 0, "{err}");
        seen.extend(
            out.lines()
                .skip(1)
                .map(|l| l.split(' ').next().unwrap().to_string()),
        );
    }
    seen.sort();
    assert_eq!(seen, f.ids);
    // Slurm --array=1-3: task 3 is shard 2/3.
    let (code, out, err) = dry(
        &[],
        &[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("shard 2/3 (SLURM_ARRAY_TASK_ID=3"), "{out}");
    // Kubernetes Indexed Job.
    let (code, out, _) = dry(
        &[],
        &[("JOB_COMPLETION_INDEX", "1"), ("AXLELIFE_SHARDS", "2")],
    );
    assert_eq!(code, 0);
    assert!(
        out.starts_with("shard 1/2 (JOB_COMPLETION_INDEX=1"),
        "{out}"
    );
    let (code, out, _) = dry(&["--shards", "4"], &[("JOB_COMPLETION_INDEX", "3")]);
    assert_eq!(code, 0);
    assert!(out.starts_with("shard 3/4"), "{out}");
    // No shard at all: every condition.
    let (code, out, _) = dry(&[], &[]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with("shard 0/1") && out.contains("4 of 4"),
        "{out}"
    );
    // Bad shards: exit 2 with the allowed range.
    for (args, env, want) in [
        (vec!["--shard", "3/3"], vec![], "0..=2"),
        (vec!["--shard", "0/0"], vec![], "1..="),
        (vec!["--shard", "x"], vec![], "I/N"),
        (
            vec![],
            vec![
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            "0..=3",
        ),
        (
            vec![],
            vec![("JOB_COMPLETION_INDEX", "0")],
            "AXLELIFE_SHARDS",
        ),
    ] {
        let (code, _, err) = dry(&args, &env);
        assert_eq!(code, 2, "{args:?} {env:?}: {err}");
        assert!(err.contains(want), "{args:?} {env:?}: {err}");
    }
}

#[test]
fn conditions_file_format_sweep_and_wrong_kinds() {
    let f = fixture();
    let text = std::fs::read_to_string(&f.plan).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["kind"], "axlelife-conditions");
    assert_eq!(v["schema_version"], 1);
    assert_eq!(v["tool_version"], env!("CARGO_PKG_VERSION"));
    let route = &v["routes"][0];
    assert_eq!(route["name"], "small-shard");
    assert_eq!(route["input_digest"].as_str().unwrap().len(), 64);
    assert!(route["intervals_km"].is_null());
    for c in v["conditions"].as_array().unwrap() {
        // (0.1 + 0.1) s at the nominal 3.94e-5 s step.
        assert_eq!(c["steps"], 5077);
        assert!((c["cost_s"].as_f64().unwrap() - 5077.0 / 28100.0).abs() < 1e-12);
        assert_eq!(c["seed"], c["condition"]["seed"]);
    }
    // Deterministic: the same bytes again.
    let r = run_in(
        f.dir.path(),
        &["conditions", "small.yaml", "--out", "again.json"],
    );
    assert_eq!(r.code, 0);
    assert_eq!(
        std::fs::read_to_string(f.dir.path().join("again.json")).unwrap(),
        text
    );
    // A sweep records its intervals and adds the conditions they need.
    let r = run_in(
        f.dir.path(),
        &[
            "conditions",
            f.route.to_str().unwrap(),
            "--intervals-km",
            "50000..150000:50000",
            "--out",
            "sweep.json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(f.dir.path().join("sweep.json")).unwrap())
            .unwrap();
    assert_eq!(
        s["routes"][0]["intervals_km"],
        serde_json::json!([50000.0, 100000.0, 150000.0])
    );
    let sweep_ids: BTreeSet<String> = s["routes"][0]["condition_ids"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect();
    assert!(f.ids.iter().all(|id| sweep_ids.contains(id)));
    // The same route twice is refused (one report folder per route name).
    run_in(
        f.dir.path(),
        &[
            "conditions",
            "small.yaml",
            "small.yaml",
            "--out",
            "twice.json",
        ],
    )
    .bad_input(&["small-shard"]);
    // Readers reject other JSON files with a clear message: a report, a maintenance plan.
    write_file(
        f.dir.path(),
        "maintenance.json",
        "{\"kind\": \"axlelife-maintenance-plan\", \"schema_version\": 1}",
    );
    for (file, frag) in [
        ("maintenance.json", "\"axlelife-maintenance-plan\""),
        ("single/report.json", "missing"),
    ] {
        run_in(
            f.dir.path(),
            &["merge", file, "--store", "single-store", "--out", "x"],
        )
        .bad_input(&["not a conditions file", frag]);
        run_in(
            f.dir.path(),
            &["run-conditions", file, "--store", "x", "--dry-run"],
        )
        .bad_input(&["not a conditions file"]);
    }
    // An edited condition no longer matches its id.
    let edited = text.replacen("\"speed_kmh\": 250.0", "\"speed_kmh\": 251.0", 1);
    assert_ne!(edited, text);
    write_file(f.dir.path(), "edited.json", &edited);
    run_in(
        f.dir.path(),
        &["run-conditions", "edited.json", "--store", "x", "--dry-run"],
    )
    .bad_input(&["does not match its content"]);
}

#[test]
fn reference_route_enumerates_216_conditions_without_simulating() {
    let d = tempfile::tempdir().unwrap();
    let route = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/routes/reference-hsr.yaml");
    let r = run_in(
        d.path(),
        &["conditions", route.to_str().unwrap(), "--out", "plan.json"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("216 distinct conditions"), "{}", r.stdout);
    assert!(r.stdout.contains("3 shards 1.000"), "{}", r.stdout);
}

#[test]
fn slurm_script_runs_with_array_variables_set_by_hand() {
    let f = fixture();
    let store = store_without("store-slurm", &[&f.ids[2]]);
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/slurm");
    let bash = |script: &str, env: &[(&str, &str)]| {
        let mut c = Command::new("bash");
        c.arg(examples.join(script))
            .current_dir(f.dir.path())
            .env("AXLELIFE", BIN)
            .env("PLAN", "plan.json")
            .env("STORE", store.to_str().unwrap())
            .env("OUT", "slurm-reports")
            .env("SLURM_CPUS_PER_TASK", "1")
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("SLURM_ARRAY_TASK_STEP");
        c.envs(env.iter().copied());
        c.output().unwrap()
    };
    // Without the array variables the script refuses to run.
    let o = bash("axlelife-array.sbatch", &[]);
    assert!(!o.status.success());
    // --array=1-3.
    let mut total = 0;
    for task in ["1", "2", "3"] {
        let o = bash(
            "axlelife-array.sbatch",
            &[
                ("SLURM_ARRAY_TASK_ID", task),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
        );
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(
            o.status.success(),
            "{out}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let shard = task.parse::<usize>().unwrap() - 1;
        assert!(out.contains(&format!("shard {shard}/3")), "{out}");
        if out.contains("1 simulated") {
            total += 1;
        }
    }
    assert_eq!(total, 1, "exactly one task simulates the missing condition");
    let o = bash("merge.sbatch", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let merged =
        std::fs::read_to_string(f.dir.path().join("slurm-reports/small-shard/report.json"))
            .unwrap();
    assert_same_report(&merged);
}

#[test]
fn kubernetes_manifest_parses_with_the_expected_kinds() {
    use serde::Deserialize;
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/kubernetes/indexed-job.yaml");
    let text = std::fs::read_to_string(p).unwrap();
    let docs: Vec<serde_yaml::Value> = serde_yaml::Deserializer::from_str(&text)
        .map(|d| serde_yaml::Value::deserialize(d).unwrap())
        .collect();
    let kinds: Vec<&str> = docs.iter().map(|d| d["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["PersistentVolumeClaim", "Job", "Job"]);
    let pvc = docs[0]["metadata"]["name"].as_str().unwrap();
    let (shards, merge) = (&docs[1]["spec"], &docs[2]["spec"]);
    assert_eq!(shards["completionMode"].as_str(), Some("Indexed"));
    let completions = shards["completions"].as_u64().unwrap();
    let pod = &shards["template"]["spec"];
    let c = &pod["containers"][0];
    let cmd: Vec<&str> = c["command"]
        .as_sequence()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(&cmd[..3], ["axlelife", "run-conditions", "plan.json"]);
    let env = c["env"].as_sequence().unwrap();
    let n = env
        .iter()
        .find(|e| e["name"].as_str() == Some("AXLELIFE_SHARDS"))
        .unwrap()["value"]
        .as_str()
        .unwrap();
    assert_eq!(n.parse::<u64>().unwrap(), completions);
    for spec in [shards, merge] {
        let vol = &spec["template"]["spec"]["volumes"][0];
        assert_eq!(
            vol["persistentVolumeClaim"]["claimName"].as_str(),
            Some(pvc)
        );
    }
    let mcmd = merge["template"]["spec"]["containers"][0]["command"]
        .as_sequence()
        .unwrap();
    assert_eq!(mcmd[1].as_str(), Some("merge"));
    assert_eq!(merge["suspend"].as_bool(), Some(true));
}

#[test]
fn merge_of_an_interval_sweep_writes_the_plan_that_plan_writes() {
    let f = fixture();
    let d = dir_with_route();
    // Rules with an L10 floor: the plan needs rules (the conditions file records them).
    let r = run_in(
        d.path(),
        &[
            "conditions",
            "small.yaml",
            "--intervals-km",
            "50000..150000:50000",
            "--rules",
            "multiple-unit-guideline",
            "--out",
            "sweep.json",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The sweep's states all lie on the route's grid (0 and 100 000 km; 200 000 km repeats the
    // last state of the growth table), so the single run's store holds every condition.
    let store = d.path().join("store");
    std::fs::create_dir_all(&store).unwrap();
    for id in &f.ids {
        let file = format!("{id}.json");
        std::fs::copy(f.store.join(&file), store.join(&file)).unwrap();
    }
    let r = run_in(
        d.path(),
        &["run-conditions", "sweep.json", "--store", "store"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The conditions file merged from the store into `out`, with further arguments.
    let merge = |out: &str, extra: &[&str]| {
        let mut args = vec!["merge", "sweep.json", "--store", "store", "--out", out];
        args.extend_from_slice(extra);
        run_in(d.path(), &args)
    };
    let r = merge("merged", &["--junit", "merged.xml"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    // JUnit: one suite per route, named <rule set>.<route>, with the rules of the conditions file.
    let xml = std::fs::read_to_string(d.path().join("merged.xml")).unwrap();
    assert!(xml.starts_with("<?xml"), "{xml}");
    assert_eq!(xml.matches("<testsuite ").count(), 1, "{xml}");
    assert!(xml.contains(".small-shard\""), "{xml}");
    assert!(xml.contains("failures=\"0\""), "{xml}");
    assert!(r.stdout.contains("recommended interval"), "{}", r.stdout);
    let merged = d.path().join("merged/small-shard-plan/plan.json");
    assert!(merged.is_file(), "{}", r.stdout);
    // `--format json`: one JSON document on stdout (the lines go to stderr), per route the
    // checks as `check --format json` prints them and the plan's recommendation.
    let j = merge("merged-json", &["--format", "json"]);
    assert_eq!(j.code, 0, "{}{}", j.stdout, j.stderr);
    let doc: serde_json::Value = serde_json::from_str(&j.stdout).unwrap();
    let route = &doc["routes"][0];
    assert_eq!(route["route"], "small-shard");
    assert!(route["verdicts"]["checks"].as_array().unwrap().len() > 1);
    assert!(route["plan"]["recommended_interval_km"].as_f64().is_some());
    assert_eq!(doc["exit_code"], 0);
    // `--format markdown`: the plan in Markdown (its table), as `plan --format markdown` prints.
    let m = merge("merged-md", &["--format", "markdown"]);
    assert_eq!(m.code, 0, "{}{}", m.stdout, m.stderr);
    assert!(
        m.stdout.contains("# Maintenance plan: small-shard")
            && m.stdout.contains("| interval km |"),
        "{}",
        m.stdout
    );
    // `plan` on the same store: nothing simulated, the same plan apart from timing.
    let r = run_in(
        d.path(),
        &[
            "plan",
            "small.yaml",
            "--rules",
            "multiple-unit-guideline",
            "--intervals-km",
            "50000..150000:50000",
            "--cache-dir",
            "store",
            "--out",
            "planned",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let read = |p: &Path| -> Value {
        let mut v: Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("timing");
        v
    };
    let planned: Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("planned/plan.json")).unwrap())
            .unwrap();
    assert_eq!(planned["timing"]["conditions_simulated"], 0);
    assert_eq!(read(&merged), read(&d.path().join("planned/plan.json")));
    // Without rules, merge writes the reports and says why there is no plan.
    run_in(
        d.path(),
        &[
            "conditions",
            "small.yaml",
            "--intervals-km",
            "50000,100000",
            "--out",
            "norules.json",
        ],
    );
    let r = run_in(
        d.path(),
        &["merge", "norules.json", "--store", "store", "--out", "bare"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.contains("needs rules"), "{}", r.stderr);
    run_in(
        d.path(),
        &[
            "merge",
            "norules.json",
            "--store",
            "store",
            "--out",
            "bare2",
            "--junit",
            "x.xml",
        ],
    )
    .bad_input(&["--junit", "needs rules"]);
    assert!(!d.path().join("bare2").exists());
    assert!(d.path().join("bare/small-shard/report.json").is_file());
    assert!(!d.path().join("bare/small-shard-plan").exists());
}

#[test]
fn merge_deletes_abandoned_temporary_files_and_keeps_young_ones() {
    let store = store_without("temp-store", &[]);
    let old = store.join(".abc.json.tmp.node7.4242.1f.0");
    let young = store.join(".def.json.tmp.node7.4243.2f.0");
    std::fs::write(&old, "half an entry").unwrap();
    std::fs::write(&young, "half an entry").unwrap();
    let two_hours_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(7200);
    std::fs::File::options()
        .write(true)
        .open(&old)
        .unwrap()
        .set_modified(two_hours_ago)
        .unwrap();
    let r = merge_run(&store, "temp-out");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("1 older than 60 min deleted, 1 younger kept"),
        "{}",
        r.stderr
    );
    assert!(!old.exists());
    assert!(young.exists());
    let report = fixture()
        .dir
        .path()
        .join("temp-out/small-shard/report.json");
    assert_same_report(&std::fs::read_to_string(report).unwrap());
}

#[test]
fn merge_writes_nowhere_but_out_for_an_edited_route_name() {
    // Conditions files travel between jobs; the route name becomes OUT/<name>/. A name that
    // is not a route name is refused when the file is read; a valid name that is not the
    // route's own is refused by merge (the route file's content digest covers its name).
    let f = fixture();
    let d = dir_with_route_and_conditions();
    let text = std::fs::read_to_string(d.path().join("plan.json")).unwrap();
    let store = f.store.to_str().unwrap();
    for (name, expect) in [
        ("../../escape", "route name"),
        ("/tmp/abs", "route name"),
        ("other-name", "is named"),
    ] {
        let mut v: Value = serde_json::from_str(&text).unwrap();
        v["routes"][0]["name"] = name.into();
        write_file(d.path(), "edited.json", &serde_json::to_string(&v).unwrap());
        let r = run_in(
            d.path(),
            &["merge", "edited.json", "--store", store, "--out", "out"],
        );
        r.bad_input(&[expect]);
        assert!(!d.path().join("escape").exists() && !Path::new("/tmp/abs").exists());
        assert!(!d.path().join("out").join(name).exists(), "{name}");
    }
}
