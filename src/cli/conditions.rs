//! `axlelife conditions ROUTE… --out plan.json` (issue 10): enumerate every condition the routes
//! (and an optional interval sweep) need, with id, seed and cost, for a sharded run
//! (`run-conditions`, `merge`). Nothing is simulated.

use crate::route::shard::{self, RouteToPlan};
use crate::{route, Error};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ConditionsArgs {
    /// Route profiles (built-in route names or paths).
    #[arg(required = true)]
    pub routes: Vec<String>,
    /// Conditions file to write (JSON, `"kind": "axlelife-conditions"`).
    #[arg(long)]
    pub out: PathBuf,
    /// Also enumerate the conditions of these reprofiling intervals, km: START..END:STEP (e.g.
    /// 50000..300000:25000) or a comma-separated list (as `axlelife plan`).
    #[arg(long)]
    pub intervals_km: Option<String>,
    /// Acceptance rules (path or built-in name) that `merge` checks every report against.
    #[arg(long)]
    pub rules: Option<String>,
}

/// Shard counts whose balance is printed.
const BALANCE_AT: [usize; 3] = [3, 10, 32];

pub fn run(a: ConditionsArgs) -> crate::Result<u8> {
    let intervals = match &a.intervals_km {
        Some(t) => Some(route::sweep::parse_intervals(t, "--intervals-km")?),
        None => None,
    };
    if let Some(r) = &a.rules {
        crate::rules::load(r)?;
    }
    // Load every route first so that all bad inputs are reported before anything is written.
    let mut loaded = Vec::with_capacity(a.routes.len());
    let mut errors = Vec::new();
    for r in &a.routes {
        match route::load(r) {
            Ok(i) => loaded.push(i),
            Err(Error::Input(v)) => errors.extend(v),
            Err(e) => return Err(e),
        }
    }
    if !errors.is_empty() {
        return Err(Error::Input(errors));
    }
    let cwd = std::env::current_dir().map_err(|e| Error::io(".", e))?;
    let cwd = std::fs::canonicalize(&cwd).unwrap_or(cwd);
    let to_plan: Vec<RouteToPlan> = a
        .routes
        .iter()
        .zip(&loaded)
        .map(|(arg, inputs)| RouteToPlan {
            arg: arg.clone(),
            inputs,
        })
        .collect();
    let file = shard::build(&to_plan, intervals.as_deref(), a.rules.clone(), &cwd)?;
    crate::report_io::write_atomic(&a.out, file.to_json().as_bytes())?;
    for r in &file.routes {
        println!(
            "{}: {} conditions, {:.0} CPU-s estimated",
            r.name,
            r.condition_ids.len(),
            r.cost_s
        );
    }
    let costs: Vec<f64> = file.conditions.iter().map(|c| c.cost_s).collect();
    let ids: Vec<String> = file.conditions.iter().map(|c| c.id.clone()).collect();
    println!(
        "{} distinct conditions, {:.0} CPU-s estimated in all",
        file.conditions.len(),
        file.total_cost_s
    );
    let balance: Vec<String> = BALANCE_AT
        .iter()
        .map(|&n| {
            let loads = shard::shard_loads(&costs, &shard::assign(&costs, &ids, n), n);
            format!("{n} shards {:.3}", shard::balance(&loads))
        })
        .collect();
    println!(
        "balance (largest / mean shard cost): {}",
        balance.join(", ")
    );
    println!("wrote {}", a.out.display());
    Ok(super::EXIT_OK)
}
