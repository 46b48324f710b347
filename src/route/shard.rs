//! Sharded runs on a batch scheduler: `axlelife conditions` writes a conditions file
//! (every condition some routes need, with its id, seed and cost estimate), every task of a Slurm
//! job array or Kubernetes Indexed Job runs `axlelife run-conditions` on its shard into a shared
//! store (the same content-addressed [`super::cache::Cache`] a single-machine `run` uses), and
//! `axlelife merge` checks the store is complete and writes the usual reports.
//!
//! # The conditions file (`"kind": "axlelife-conditions"`, `schema_version` 1)
//!
//! JSON with `kind`, `schema_version`, `tool_version`, `model_revision`, `cwd` (the directory `conditions` ran in:
//! relative paths in the routes and in the conditions' measured profiles are relative to it;
//! `run-conditions` and `merge` change into it when it exists), `cost_unit`, `total_cost_s`,
//! `rules` (optional rule file for `merge`), `routes` (per route: `name`, `route` as given, its
//! `input_digest` and `content_digest`, `reprofiling_interval_km`, the swept `intervals_km` or null, the sorted
//! `condition_ids` it needs and their `cost_s`) and `conditions` (sorted by id, each once across
//! all routes: `id`, `seed`, `steps`, `cost_s` and the full `condition`, so a task needs neither
//! the route files nor an expansion). A reader checks `kind` first, so the maintenance plan of
//! `axlelife plan` (also often called `plan.json`) is rejected with a clear message, and checks
//! the tool version and every condition's id against its content.
//!
//! # Cost and shards
//!
//! The cost of a condition is its estimated CPU time on one core, s: integration steps
//! ((settle + window) / time step, the nominal automatic step [`NOMINAL_TIME_STEP_S`] when the
//! route gives none) over [`STEPS_PER_CPU_S`], the measured rate of the coupled model. Shards
//! are assigned by the longest-processing-time rule ([`assign`]): conditions by cost descending
//! then id ascending, each to the least-loaded shard (ties: the lowest index). Every task
//! computes the same assignment from the same file.

use super::condition::Condition;
use super::RouteInputs;
use crate::error::{Error, InputError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// `kind` of a conditions file.
pub const KIND: &str = "axlelife-conditions";
/// Version of the conditions-file layout.
pub const SCHEMA_VERSION: u32 = 1;
/// Time step assumed for the cost when a route leaves it automatic, s (the coupled model's
/// automatic step for the paper vehicle on slab track; README benchmarks).
pub const NOMINAL_TIME_STEP_S: f64 = 3.94e-5;
/// Measured integration rate of the coupled model on one core, steps per CPU-second (README
/// benchmarks, release build).
pub const STEPS_PER_CPU_S: f64 = 28_100.0;
/// Largest shard count accepted.
pub const MAX_SHARDS: usize = 100_000;

/// One route of a conditions file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedRoute {
    pub name: String,
    /// The route argument as given to `conditions` (built-in name or path relative to `cwd`).
    pub route: String,
    /// [`RouteInputs::input_digest`] (file bytes) when `conditions` ran.
    pub input_digest: String,
    /// [`RouteInputs::content_digest`] (parsed content) when `conditions` ran: `merge` refuses a
    /// route whose content changed. Absent in files from before it existed: then `merge`
    /// compares `input_digest`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub content_digest: Option<String>,
    /// The route file's own reprofiling interval (the interval of its report), km.
    pub reprofiling_interval_km: f64,
    /// Intervals of a sweep (`--intervals-km`), or null.
    pub intervals_km: Option<Vec<f64>>,
    /// An uncertainty study of the route (`conditions --uncertainty`): the conditions are its
    /// samples', and `merge` writes the study instead of the route's report.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<PlannedStudy>,
    /// Every condition the route (and its sweep, or its study) needs, sorted.
    pub condition_ids: Vec<String>,
    /// Sum of the cost of those conditions, estimated CPU-s.
    pub cost_s: f64,
}

/// The design of a study, as `axlelife uncertainty` takes it: `merge` rebuilds the same
/// samples from the route and these.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedStudy {
    /// `--samples`: the points (LHS) or base points (Sobol) of the design.
    pub samples: usize,
    /// `lhs` or `sobol`.
    pub method: String,
    pub seed: u64,
    /// `--seeds-per-condition`, when given (absent: the route's own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds_per_condition: Option<u32>,
}

/// One condition of a conditions file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedCondition {
    pub id: String,
    pub seed: u64,
    /// Estimated integration steps (settle + window).
    pub steps: u64,
    /// Estimated CPU time, s ([`STEPS_PER_CPU_S`]).
    pub cost_s: f64,
    pub condition: Condition,
}

/// The conditions file (`axlelife conditions --out plan.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionsFile {
    pub kind: String,
    pub schema_version: u32,
    pub tool_version: String,
    /// [`super::MODEL_REVISION`] of the build that wrote it (0 when absent: files from before
    /// the revision existed, whose ids no current build reproduces).
    #[serde(default)]
    pub model_revision: u32,
    /// Directory `conditions` ran in (absolute).
    pub cwd: String,
    pub cost_unit: String,
    pub total_cost_s: f64,
    /// Rule file (as given, relative to `cwd`) that `merge` checks every report against.
    pub rules: Option<String>,
    pub routes: Vec<PlannedRoute>,
    pub conditions: Vec<PlannedCondition>,
}

/// Estimated integration steps of a condition.
pub fn estimate_steps(c: &Condition) -> u64 {
    let dt = c.time_step_s.unwrap_or(NOMINAL_TIME_STEP_S);
    ((c.settle_s + c.window_s) / dt).ceil().max(1.0) as u64
}

/// Estimated CPU-seconds of a condition.
pub fn estimate_cost_s(c: &Condition) -> f64 {
    estimate_steps(c) as f64 / STEPS_PER_CPU_S
}

/// A route to plan: the argument as given, its loaded inputs and, for a study, its design and
/// the distinct conditions of all its samples (which replace the route's own).
pub struct RouteToPlan<'a> {
    pub arg: String,
    pub inputs: &'a RouteInputs,
    pub study: Option<(PlannedStudy, &'a BTreeMap<String, Condition>)>,
}

/// Enumerate the conditions of `routes` (each at its own interval, plus every interval of
/// `intervals_km` when given), each condition once, sorted by id.
pub fn build(
    routes: &[RouteToPlan<'_>],
    intervals_km: Option<&[f64]>,
    rules: Option<String>,
    cwd: &Path,
) -> Result<ConditionsFile, Error> {
    use std::collections::BTreeSet;
    let mut all: BTreeMap<String, Condition> = BTreeMap::new();
    let mut planned = Vec::with_capacity(routes.len());
    let mut names = BTreeSet::new();
    for r in routes {
        let name = r.inputs.route.value.name.clone();
        if !names.insert(name.clone()) {
            return Err(Error::Input(vec![InputError::new(format!(
                "two routes are named {name:?} ({}); merge writes one report folder per route \
                 name, so route names must be distinct",
                r.arg
            ))]));
        }
        let mut ids: BTreeSet<String> = BTreeSet::new();
        match &r.study {
            Some((_, conditions)) => {
                for (id, c) in conditions.iter() {
                    all.entry(id.clone()).or_insert_with(|| c.clone());
                    ids.insert(id.clone());
                }
            }
            None => {
                let own = super::expand::expand(r.inputs)?;
                for (c, id) in own.conditions.iter().zip(&own.ids) {
                    all.entry(id.clone()).or_insert_with(|| c.clone());
                    ids.insert(id.clone());
                }
            }
        }
        if let Some(iv) = intervals_km {
            let sweep = super::sweep::expand_sweep(r.inputs, iv)?;
            for (c, id) in sweep.conditions.iter().zip(&sweep.ids) {
                all.entry(id.clone()).or_insert_with(|| c.clone());
                ids.insert(id.clone());
            }
        }
        let cost_s = ids.iter().map(|id| estimate_cost_s(&all[id])).sum();
        planned.push(PlannedRoute {
            name,
            route: r.arg.clone(),
            input_digest: r.inputs.input_digest.clone(),
            content_digest: Some(r.inputs.content_digest.clone()),
            reprofiling_interval_km: r.inputs.route.value.wheels.reprofiling_interval_km,
            intervals_km: intervals_km.map(<[f64]>::to_vec),
            uncertainty: r.study.as_ref().map(|(p, _)| p.clone()),
            condition_ids: ids.into_iter().collect(),
            cost_s,
        });
    }
    let conditions: Vec<PlannedCondition> = all
        .into_iter()
        .map(|(id, c)| PlannedCondition {
            seed: c.seed,
            steps: estimate_steps(&c),
            cost_s: estimate_cost_s(&c),
            id,
            condition: c,
        })
        .collect();
    Ok(ConditionsFile {
        kind: KIND.into(),
        schema_version: SCHEMA_VERSION,
        tool_version: super::TOOL_VERSION.into(),
        model_revision: super::MODEL_REVISION,
        cwd: cwd.to_string_lossy().into_owned(),
        cost_unit: format!(
            "estimated CPU-seconds on one core: steps = (settle_s + window_s) / time_step_s \
             ({NOMINAL_TIME_STEP_S} s when automatic), at {STEPS_PER_CPU_S} steps per second"
        ),
        total_cost_s: conditions.iter().map(|c| c.cost_s).sum(),
        rules,
        routes: planned,
        conditions,
    })
}

impl ConditionsFile {
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a conditions file serialises");
        s.push('\n');
        s
    }

    /// Read and check a conditions file: kind, schema version, tool version, ids.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = crate::input::read_text(path, crate::input::MAX_JSON_BYTES)?;
        Self::parse(&text, path)
    }

    /// Parse and check conditions-file `text` read from `origin`.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let bad = |msg: String| Error::Input(vec![InputError::new(msg).in_file(origin)]);
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        let kind = v.get("kind").and_then(|k| k.as_str());
        if kind != Some(KIND) {
            return Err(bad(format!(
                "not a conditions file (\"kind\": {}; expected {KIND:?}); write one with \
                 `axlelife conditions ROUTE… --out FILE` (the maintenance plan of `axlelife plan` \
                 is a different file)",
                kind.map_or("missing".to_string(), |k| format!("{k:?}"))
            )));
        }
        let version = v.get("schema_version").and_then(|k| k.as_u64());
        if version != Some(SCHEMA_VERSION as u64) {
            return Err(bad(format!(
                "conditions-file schema_version {}; this axlelife reads version {SCHEMA_VERSION}",
                version.map_or("missing".to_string(), |k| k.to_string())
            )));
        }
        let f: ConditionsFile =
            serde_json::from_value(v).map_err(|e| bad(format!("malformed: {e}")))?;
        if f.tool_version != super::TOOL_VERSION {
            return Err(bad(format!(
                "written by axlelife {}; this is {} and its condition ids differ; run \
                 `axlelife conditions` again with this version",
                f.tool_version,
                super::TOOL_VERSION
            )));
        }
        if f.model_revision != super::MODEL_REVISION {
            return Err(bad(format!(
                "written by a build with simulation-model revision {}; this build has revision \
                 {} and its condition ids differ; run `axlelife conditions` again with this build",
                f.model_revision,
                super::MODEL_REVISION
            )));
        }
        let mut seen = std::collections::BTreeSet::new();
        for c in &f.conditions {
            if c.condition.id() != c.id {
                return Err(bad(format!(
                    "condition {} does not match its content (edited file?)",
                    c.id
                )));
            }
            if !(c.cost_s.is_finite() && c.cost_s >= 0.0) {
                return Err(bad(format!("condition {}: cost_s {}", c.id, c.cost_s)));
            }
            if !seen.insert(c.id.as_str()) {
                return Err(bad(format!("condition {} is listed twice", c.id)));
            }
        }
        for r in &f.routes {
            if !crate::config::route::is_route_name(&r.name) {
                return Err(bad(format!(
                    "route name {:?}: {} (edited file?)",
                    r.name,
                    crate::config::route::ROUTE_NAME_RULE
                )));
            }
            if let Some(id) = r
                .condition_ids
                .iter()
                .find(|id| !seen.contains(id.as_str()))
            {
                return Err(bad(format!(
                    "route {} needs condition {id}, which the file does not list",
                    r.name
                )));
            }
        }
        Ok(f)
    }
}

/// Shard of a run: `index` in 0..count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

fn shard_error(msg: String) -> Error {
    Error::Input(vec![InputError::new(msg)])
}

impl Shard {
    /// Check 0 ≤ index < count ≤ [`MAX_SHARDS`]; `source` names where the values came from.
    pub fn new(index: i64, count: i64, source: &str) -> Result<Shard, Error> {
        if count < 1 || count > MAX_SHARDS as i64 {
            return Err(shard_error(format!(
                "{source}: shard count {count} out of range; allowed 1..={MAX_SHARDS}"
            )));
        }
        if index < 0 || index >= count {
            return Err(shard_error(format!(
                "{source}: shard index {index} out of range for {count} shards; allowed 0..={} \
                 (0-based)",
                count - 1
            )));
        }
        Ok(Shard {
            index: index as usize,
            count: count as usize,
        })
    }

    /// Parse `--shard I/N` (I 0-based).
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let bad = || {
            shard_error(format!(
                "--shard {text:?}: expected I/N with a 0-based index I in 0..N (e.g. 0/3, 1/3, 2/3)"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: i64 = i.trim().parse().map_err(|_| bad())?;
        let n: i64 = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n, &format!("--shard {text}"))
    }

    /// The shard from `--shard`, or else from the scheduler's environment (read through `env`):
    /// Slurm job arrays (`SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN`, divided by
    /// `SLURM_ARRAY_TASK_STEP`, of `SLURM_ARRAY_TASK_COUNT` shards) or Kubernetes Indexed Jobs
    /// (`JOB_COMPLETION_INDEX`, 0-based, of `shards` or `AXLELIFE_SHARDS` shards). `shards`
    /// (`--shards N`) overrides the count from the environment. `None`: nothing given.
    pub fn resolve(
        shard: Option<&str>,
        shards: Option<usize>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<(Shard, String)>, Error> {
        if let Some(s) = shard {
            if shards.is_some() {
                return Err(shard_error(
                    "--shard I/N already gives the count; leave out --shards".into(),
                ));
            }
            return Ok(Some((Shard::parse(s)?, format!("--shard {s}"))));
        }
        let int = |name: &str| -> Result<Option<i64>, Error> {
            match env(name) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v.trim().parse::<i64>().map(Some).map_err(|_| {
                    shard_error(format!("environment {name}={v:?} is not an integer"))
                }),
            }
        };
        let flag_count = shards.map(|n| n as i64);
        if let Some(id) = int("SLURM_ARRAY_TASK_ID")? {
            let min = int("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = int("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let count = match flag_count.or(int("SLURM_ARRAY_TASK_COUNT")?) {
                Some(n) => n,
                None => {
                    return Err(shard_error(
                        "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; give \
                         --shards N"
                            .into(),
                    ))
                }
            };
            if (id - min) % step != 0 {
                return Err(shard_error(format!(
                    "SLURM_ARRAY_TASK_ID={id} is not on the array's step {step} from {min}"
                )));
            }
            let source =
                format!("SLURM_ARRAY_TASK_ID={id} (min {min}, step {step}) of {count} array tasks");
            return Ok(Some((
                Shard::new((id - min) / step, count, &source)?,
                source,
            )));
        }
        if let Some(idx) = int("JOB_COMPLETION_INDEX")? {
            let count =
                match flag_count.or(int("AXLELIFE_SHARDS")?) {
                    Some(n) => n,
                    None => return Err(shard_error(
                        "JOB_COMPLETION_INDEX is set but the shard count is not: give --shards N \
                         or set AXLELIFE_SHARDS to the Job's completions"
                            .into(),
                    )),
                };
            let source = format!("JOB_COMPLETION_INDEX={idx} of {count} completions");
            return Ok(Some((Shard::new(idx, count, &source)?, source)));
        }
        if shards.is_some() {
            return Err(shard_error(
                "--shards N needs a shard index: --shard I/N, SLURM_ARRAY_TASK_ID or \
                 JOB_COMPLETION_INDEX"
                    .into(),
            ));
        }
        Ok(None)
    }
}

/// Shard of each condition (same order as `costs`/`ids`) by the longest-processing-time rule:
/// conditions by cost descending then id ascending, each to the least-loaded shard (ties: the
/// lowest index). Deterministic for the same inputs.
pub fn assign(costs: &[f64], ids: &[String], count: usize) -> Vec<usize> {
    use std::cmp::{Ordering, Reverse};
    use std::collections::BinaryHeap;
    struct Load(f64, usize);
    impl PartialEq for Load {
        fn eq(&self, o: &Self) -> bool {
            self.cmp(o) == Ordering::Equal
        }
    }
    impl Eq for Load {}
    impl PartialOrd for Load {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Load {
        fn cmp(&self, o: &Self) -> Ordering {
            self.0.total_cmp(&o.0).then(self.1.cmp(&o.1))
        }
    }
    let count = count.max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(ids[a].cmp(&ids[b])));
    let mut heap: BinaryHeap<Reverse<Load>> = (0..count).map(|s| Reverse(Load(0.0, s))).collect();
    let mut out = vec![0; costs.len()];
    for i in order {
        let Reverse(Load(load, s)) = heap.pop().expect("at least one shard");
        out[i] = s;
        heap.push(Reverse(Load(load + costs[i], s)));
    }
    out
}

/// Per-shard cost of an assignment.
pub fn shard_loads(costs: &[f64], assignment: &[usize], count: usize) -> Vec<f64> {
    let mut loads = vec![0.0; count.max(1)];
    for (c, &s) in costs.iter().zip(assignment) {
        loads[s] += c;
    }
    loads
}

/// Balance of an assignment: largest shard cost over the mean shard cost (1 is perfect).
pub fn balance(loads: &[f64]) -> f64 {
    let total: f64 = loads.iter().sum();
    let max = loads.iter().cloned().fold(0.0, f64::max);
    if total > 0.0 {
        max / (total / loads.len() as f64)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(n: usize) -> Vec<String> {
        (0..n)
            .map(|i| format!("{:016x}", i * 7919 % 1000))
            .collect()
    }

    #[test]
    fn assignment_is_a_partition_balanced_and_deterministic() {
        let costs: Vec<f64> = (0..50).map(|i| 1.0 + (i % 7) as f64 * 0.5).collect();
        let ids = ids(50);
        for n in [1, 2, 3, 7, 50, 80] {
            let a = assign(&costs, &ids, n);
            assert_eq!(a, assign(&costs, &ids, n));
            assert!(a.iter().all(|&s| s < n));
            let loads = shard_loads(&costs, &a, n);
            let total: f64 = costs.iter().sum();
            assert!((loads.iter().sum::<f64>() - total).abs() < 1e-9);
            // LPT bound: max load ≤ mean + largest item.
            let max = loads.iter().cloned().fold(0.0, f64::max);
            assert!(max <= total / n as f64 + 4.0 + 1e-9, "{n}: {loads:?}");
        }
        // Equal costs: counts differ by at most one.
        let eq = vec![1.0; 10];
        let a = assign(&eq, &ids[..10], 3);
        let l = shard_loads(&eq, &a, 3);
        assert_eq!(l, vec![4.0, 3.0, 3.0]);
    }

    #[test]
    fn shard_flag_and_environment() {
        let none = |_: &str| None;
        assert_eq!(
            Shard::resolve(Some("2/3"), None, none).unwrap().unwrap().0,
            Shard { index: 2, count: 3 }
        );
        for bad in ["3/3", "-1/3", "0/0", "1", "a/b", "1/3/4"] {
            let e = Shard::resolve(Some(bad), None, none)
                .unwrap_err()
                .to_string();
            assert!(e.contains("--shard"), "{bad}: {e}");
        }
        let e = Shard::parse("3/3").unwrap_err().to_string();
        assert!(e.contains("0..=2"), "{e}");
        assert!(Shard::resolve(None, None, none).unwrap().is_none());
        assert!(Shard::resolve(None, Some(3), none).is_err());
        assert!(Shard::resolve(Some("0/3"), Some(3), none).is_err());
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        // --array=1-10: ids 1..10 are shards 0..9.
        let s = Shard::resolve(
            None,
            None,
            env(&[
                ("SLURM_ARRAY_TASK_ID", "10"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "10"),
            ]),
        )
        .unwrap()
        .unwrap()
        .0;
        assert_eq!(
            s,
            Shard {
                index: 9,
                count: 10
            }
        );
        // --array=0-8:2 → ids 0,2,4,6,8 of 5 tasks.
        let s = Shard::resolve(
            None,
            None,
            env(&[
                ("SLURM_ARRAY_TASK_ID", "6"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "5"),
            ]),
        )
        .unwrap()
        .unwrap()
        .0;
        assert_eq!(s, Shard { index: 3, count: 5 });
        assert!(Shard::resolve(None, None, env(&[("SLURM_ARRAY_TASK_ID", "1")])).is_err());
        let e = Shard::resolve(
            None,
            None,
            env(&[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("0..=3"), "{e}");
        let s = Shard::resolve(
            None,
            None,
            env(&[("JOB_COMPLETION_INDEX", "0"), ("AXLELIFE_SHARDS", "4")]),
        )
        .unwrap()
        .unwrap()
        .0;
        assert_eq!(s, Shard { index: 0, count: 4 });
        let s = Shard::resolve(None, Some(2), env(&[("JOB_COMPLETION_INDEX", "1")]))
            .unwrap()
            .unwrap()
            .0;
        assert_eq!(s, Shard { index: 1, count: 2 });
        assert!(Shard::resolve(None, None, env(&[("JOB_COMPLETION_INDEX", "1")])).is_err());
        assert!(Shard::resolve(None, None, env(&[("JOB_COMPLETION_INDEX", "x")])).is_err());
    }
}
