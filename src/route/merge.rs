//! Merging a sharded run: the routes of a conditions file are checked against their files as
//! they are now, the store is checked for every condition, and each route's report is
//! aggregated from the stored results exactly as a single `run` would.

use super::cache::{Cache, Lookup};
use super::condition::ConditionResult;
use super::execute::ExecutionStats;
use super::shard::{ConditionsFile, PlannedRoute};
use super::RouteInputs;
use crate::error::{Error, InputError};
use crate::report::Report;
use std::collections::BTreeMap;

/// The routes of a conditions file, loaded again from their files.
pub struct CurrentRoutes {
    /// Per route of the conditions file, in its order.
    pub inputs: Vec<RouteInputs>,
    /// Routes whose files' text changed but whose content did not (comments, layout).
    pub text_only_changes: Vec<String>,
}

/// Load every route of `plan` and refuse any whose content changed since `conditions`: what
/// the inputs mean decides (content digest); a text-only edit is returned as a note.
pub fn load_current_routes(plan: &ConditionsFile) -> Result<CurrentRoutes, Error> {
    let mut inputs = Vec::with_capacity(plan.routes.len());
    let mut stale = Vec::new();
    let mut text_only_changes = Vec::new();
    for r in &plan.routes {
        let i = super::load(&r.route)?;
        // The name becomes the output folder: it must be the route's own (which the content
        // digest covers), not only what the conditions file says.
        if i.route.value.name != r.name {
            stale.push(InputError::new(format!(
                "route {} ({}) is named {:?} in its file; the conditions file was edited or \
                 the route renamed: run `axlelife conditions` again",
                r.name, r.route, i.route.value.name
            )));
            continue;
        }
        let (then, now) = match &r.content_digest {
            Some(c) => (c.as_str(), i.content_digest.as_str()),
            None => (r.input_digest.as_str(), i.input_digest.as_str()),
        };
        if then != now {
            stale.push(InputError::new(format!(
                "route {} ({}) changed since `axlelife conditions` (content digest {} then, {} \
                 now); its stored results may be stale: run `axlelife conditions` and the shards \
                 again",
                r.name,
                r.route,
                &then[..16.min(then.len())],
                &now[..16.min(now.len())]
            )));
        } else if i.input_digest != r.input_digest {
            text_only_changes.push(format!(
                "route {} ({}): its files' text changed since `axlelife conditions` (comments \
                 or layout), their content did not; the report records the new input digest",
                r.name, r.route
            ));
        }
        inputs.push(i);
    }
    if !stale.is_empty() {
        return Err(Error::Input(stale));
    }
    Ok(CurrentRoutes {
        inputs,
        text_only_changes,
    })
}

/// What the store holds of a conditions file's conditions.
pub enum StoreContents {
    /// Every condition decoded, by id.
    Complete(BTreeMap<String, ConditionResult>),
    /// `"<id> missing"` or `"<id> corrupt (why)"` per condition that did not decode.
    Incomplete(Vec<String>),
}

/// Decode every condition of `plan` from `cache`.
pub fn read_store(cache: &Cache, plan: &ConditionsFile) -> StoreContents {
    let mut results = BTreeMap::new();
    let mut missing = Vec::new();
    for c in &plan.conditions {
        match cache.get(&c.id) {
            Lookup::Hit(r) => {
                results.insert(c.id.clone(), *r);
            }
            Lookup::Miss => missing.push(format!("{} missing", c.id)),
            Lookup::Corrupt(why) => missing.push(format!("{} corrupt ({why})", c.id)),
        }
    }
    if missing.is_empty() {
        StoreContents::Complete(results)
    } else {
        StoreContents::Incomplete(missing)
    }
}

/// A route's report from stored results, with the number of conditions it sums.
pub struct MergedRoute {
    pub report: Report,
    pub conditions: usize,
}

/// Expand `inputs` as they are now and aggregate the report from `results`; an error when the
/// route now needs a condition that `planned` did not list.
pub fn merge_route(
    planned: &PlannedRoute,
    inputs: &RouteInputs,
    results: &BTreeMap<String, ConditionResult>,
    threads: usize,
    wall_time_s: f64,
) -> Result<MergedRoute, Error> {
    let exp = super::expand::expand(inputs)?;
    let mut res = Vec::with_capacity(exp.ids.len());
    for id in &exp.ids {
        match results.get(id) {
            Some(x) if planned.condition_ids.binary_search(id).is_ok() => res.push(x.clone()),
            _ => {
                return Err(Error::Other(format!(
                    "route {} now needs condition {id}, which the conditions file does not \
                     list; run `axlelife conditions` again",
                    planned.name
                )))
            }
        }
    }
    let stats = ExecutionStats {
        from_cache: res.len(),
        ..Default::default()
    };
    let report = super::aggregate::aggregate(inputs, &exp, &res, &stats, threads, wall_time_s)?;
    Ok(MergedRoute {
        report,
        conditions: exp.conditions.len(),
    })
}
