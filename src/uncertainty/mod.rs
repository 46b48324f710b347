//! Uncertainty studies (`axlelife uncertainty`): the route assessed at every sample of a seeded
//! Latin-hypercube design over its `uncertainty:` inputs, each sample a full route report
//! aggregated as `run` does it, summarised into quantiles of every bearing's lives, rank
//! correlations of the worst bearing's lives with every input, and each rule's pass
//! probability.
//!
//! `uncertainty.json` ([`Study`]) is a contract with users' scripts: fields are added, not
//! renamed. Run-dependent fields live under `timing`.

pub mod render;
pub mod sobol;
pub mod stats;
pub mod verdicts;

use crate::report::Report;
use crate::rules::RuleSet;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use crate::report::STUDY_KIND;
pub const STUDY_SCHEMA_VERSION: u32 = 1;
/// Most samples of one study.
pub const MAX_SAMPLES: usize = 1024;

/// `uncertainty.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Study {
    pub schema_version: u32,
    pub kind: String,
    pub tool: crate::report::ToolInfo,
    pub route: String,
    pub input_digest: String,
    /// `lhs`: a Latin hypercube; `sobol`: Saltelli's scheme on a scrambled Sobol' sequence
    /// ([`sobol`]).
    pub method: String,
    /// Runs of the design (every one a full route assessment): N for `lhs`, N(d + 2) for
    /// `sobol`.
    pub samples: usize,
    /// `sobol`: the N base points of each of the design's two sets (`--samples`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_samples: Option<usize>,
    /// Seed of the design (the conditions keep their own irregularity seeds).
    pub seed: u64,
    /// Irregularity seeds per condition in every sample (`--seeds-per-condition`, default the
    /// route's). Absent in studies written before it was recorded (`check` still reads them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds_per_condition: Option<u32>,
    pub inputs: Vec<crate::config::uncertainty::UncertainInput>,
    pub bearings: Vec<BearingSpread>,
    pub sensitivity: Vec<Sensitivity>,
    /// Each rule's pass probability over the samples (with `--rules`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rules: Vec<RuleProbability>,
    /// The rules judged over the samples ([`verdicts`]: plain rules at the worst sample,
    /// `quantile` and `min_pass_probability` rules at their statistic); with `--rules`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verdicts: Option<crate::report::Verdicts>,
    /// Every sample's sealed report, written beside uncertainty.json, so that `check` judges
    /// any rule file over the study later.
    pub sample_reports: Vec<SampleReport>,
    /// Every sample: its input values (order of `inputs`) and headline figures.
    pub sample_table: Vec<Sample>,
    /// Distinct conditions simulated or read for the whole study.
    pub conditions: usize,
    pub timing: crate::report::Timing,
}

/// Quantiles of one figure over the samples, km.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
    pub mean: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BearingSpread {
    pub id: String,
    pub l10_km: Spread,
    pub l10_iso281_km: Spread,
    pub l10_rainflow_km: Spread,
    pub lnm_km: Spread,
    /// 95 % bootstrap interval of `l10_km.p5`: whether the samples were enough.
    pub l10_p5_ci95_km: [f64; 2],
    /// The widest seed-to-seed interval of the bearing's L10 over the samples, half-width
    /// over the L10, % (each sample's `bearings[].convergence.l10_seed_interval`): the
    /// irregularity sampling's share, to read against the spread. Absent with one seed per
    /// condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seed_half_width_pct: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sensitivity {
    /// The input's path.
    pub input: String,
    /// Spearman's rank correlation of the input with the worst bearing's raceway L10 (the
    /// smallest of the eight in each sample), and with its ISO 281 and rainflow lives.
    pub rank_correlation_l10: f64,
    pub rank_correlation_l10_iso281: f64,
    pub rank_correlation_l10_rainflow: f64,
    /// The same with the worst bearing's modified life L_nm (what life-only inputs such as
    /// the reliability or the lubrication move).
    pub rank_correlation_lnm: f64,
    /// `sobol` design: first-order and total-effect Sobol' indices of the logarithm of the
    /// worst bearing's raceway L10, ISO 281 L10, rainflow L10 and L_nm ([`sobol::indices`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sobol: Option<SobolIndices>,
}

/// Variance-based indices of one input for each of the worst bearing's lives; a life that does
/// not vary over the design has none.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SobolIndices {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l10: Option<IndexPair>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l10_iso281: Option<IndexPair>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l10_rainflow: Option<IndexPair>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lnm: Option<IndexPair>,
}

/// The share of the variance of ln(life) that an input explains alone (`first_order`) and
/// with all its interactions (`total`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IndexPair {
    pub first_order: f64,
    pub total: f64,
}

/// How the study's points were made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// A Latin hypercube of N points.
    Lhs,
    /// Saltelli's scheme with N base points: N(d + 2) runs.
    Sobol,
}

impl Method {
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "lhs" => Some(Method::Lhs),
            "sobol" => Some(Method::Sobol),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Lhs => "lhs",
            Method::Sobol => "sobol",
        }
    }

    /// Runs of a design with `n` points (LHS) or base points (Sobol) over `d` inputs.
    pub fn runs(self, n: usize, d: usize) -> usize {
        match self {
            Method::Lhs => n,
            Method::Sobol => sobol::runs(n, d),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RuleProbability {
    pub rule_id: String,
    /// Share of the samples in which every scope of the rule passes.
    pub pass_probability: f64,
}

/// Where a sample's report is and what it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SampleReport {
    /// Path relative to the folder of uncertainty.json (`samples/0001.json`).
    pub file: String,
    /// The report's `content_digest`: `check` refuses a file that is not this report.
    pub content_digest: String,
}

/// The file name of sample `i` (0-based) in the study folder.
pub fn sample_file(i: usize) -> String {
    format!("samples/{:04}.json", i + 1)
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    pub values: Vec<f64>,
    pub worst_bearing: String,
    pub worst_l10_km: f64,
    pub worst_l10_iso281_km: f64,
    pub worst_l10_rainflow_km: f64,
    /// Every bearing's raceway L10 in this sample (order of `bearings`), km.
    pub bearing_l10_km: Vec<f64>,
}

/// The inputs' values at every run of a seeded design with `n` points (LHS) or base points
/// (Sobol), `values[run][input]`.
pub fn design(
    method: Method,
    inputs: &[crate::config::uncertainty::UncertainInput],
    n: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let points = match method {
        Method::Lhs => stats::latin_hypercube(n, inputs.len(), seed),
        Method::Sobol => sobol::saltelli(n, inputs.len(), seed),
    };
    points
        .iter()
        .map(|u| {
            inputs
                .iter()
                .zip(u)
                .map(|(x, &p)| stats::value_at(x, p))
                .collect()
        })
        .collect()
}

/// Every input's [`SobolIndices`] from the worst bearing's four lives per run (raceway, ISO
/// 281, rainflow, L_nm), on their logarithms.
fn sobol_of(lives: &[&Vec<f64>; 4], n: usize, d: usize) -> Vec<Option<SobolIndices>> {
    let per_life: Vec<Vec<(f64, f64)>> = lives
        .iter()
        .map(|v| {
            let ln: Vec<f64> = v.iter().map(|x| x.ln()).collect();
            sobol::indices(&ln, n, d)
        })
        .collect();
    let pair = |k: usize, i: usize| {
        let (first_order, total) = per_life[k][i];
        (first_order.is_finite() && total.is_finite()).then_some(IndexPair { first_order, total })
    };
    (0..d)
        .map(|i| {
            Some(SobolIndices {
                l10: pair(0, i),
                l10_iso281: pair(1, i),
                l10_rainflow: pair(2, i),
                lnm: pair(3, i),
            })
        })
        .collect()
}

fn spread(v: &[f64]) -> Spread {
    let s = stats::sorted(v);
    Spread {
        p5: stats::quantile(&s, 0.05),
        p50: stats::quantile(&s, 0.5),
        p95: stats::quantile(&s, 0.95),
        mean: v.iter().sum::<f64>() / v.len() as f64,
    }
}

/// What a study needs besides the samples' reports.
pub struct StudyInputs<'a> {
    pub route: &'a str,
    pub input_digest: &'a str,
    pub method: Method,
    /// `--samples`: the points (LHS) or base points (Sobol) of the design.
    pub points: usize,
    pub seed: u64,
    pub seeds_per_condition: u32,
    pub inputs: &'a [crate::config::uncertainty::UncertainInput],
    pub values: &'a [Vec<f64>],
    pub rules: Option<&'a RuleSet>,
    pub conditions: usize,
    pub timing: crate::report::Timing,
}

/// The study from every sample's report (same order as `values`); the reports must be sealed
/// ([`crate::report::verify::seal`]), as they are written beside the study.
pub fn summarise(s: StudyInputs, reports: &[Report]) -> crate::Result<Study> {
    let n_bearings = reports.first().map_or(0, |r| r.bearings.len());
    let column = |b: usize, f: &dyn Fn(&crate::report::BearingReport) -> f64| -> Vec<f64> {
        reports.iter().map(|r| f(&r.bearings[b])).collect()
    };
    let bearings = (0..n_bearings)
        .map(|b| {
            let l10 = column(b, &|x| x.l10_km);
            BearingSpread {
                id: reports[0].bearings[b].id.clone(),
                l10_km: spread(&l10),
                l10_iso281_km: spread(&column(b, &|x| x.l10_iso281_km)),
                l10_rainflow_km: spread(&column(b, &|x| x.l10_rainflow_km)),
                lnm_km: spread(&column(b, &|x| x.lnm_km)),
                l10_p5_ci95_km: stats::bootstrap_p5(&l10, s.seed ^ b as u64),
                max_seed_half_width_pct: reports
                    .iter()
                    .map(|r| {
                        r.bearings[b]
                            .convergence
                            .l10_seed_interval
                            .as_ref()
                            .map(|i| i.half_width_pct)
                    })
                    .collect::<Option<Vec<f64>>>()
                    .map(|w| w.into_iter().fold(0.0, f64::max)),
            }
        })
        .collect();
    let worst = |f: &dyn Fn(&crate::report::BearingReport) -> f64| -> Vec<f64> {
        reports
            .iter()
            .map(|r| r.bearings.iter().map(f).fold(f64::INFINITY, f64::min))
            .collect()
    };
    let (w10, wiso, wrf, wnm) = (
        worst(&|x| x.l10_km),
        worst(&|x| x.l10_iso281_km),
        worst(&|x| x.l10_rainflow_km),
        worst(&|x| x.lnm_km),
    );
    let sobol_indices = match s.method {
        Method::Sobol => sobol_of(&[&w10, &wiso, &wrf, &wnm], s.points, s.inputs.len()),
        Method::Lhs => vec![None; s.inputs.len()],
    };
    let sensitivity = s
        .inputs
        .iter()
        .enumerate()
        .map(|(k, u)| {
            let x: Vec<f64> = s.values.iter().map(|v| v[k]).collect();
            Sensitivity {
                input: u.path.clone(),
                rank_correlation_l10: stats::spearman(&x, &w10),
                rank_correlation_l10_iso281: stats::spearman(&x, &wiso),
                rank_correlation_l10_rainflow: stats::spearman(&x, &wrf),
                rank_correlation_lnm: stats::spearman(&x, &wnm),
                sobol: sobol_indices[k],
            }
        })
        .collect();
    let (rules, verdicts) = match s.rules {
        Some(set) => {
            let values: Vec<verdicts::SampleValues> = reports
                .iter()
                .map(|r| verdicts::sample_values(set, r))
                .collect();
            let outcome = verdicts::evaluate_values(set, &values, s.route)?;
            (
                verdicts::pass_probabilities(set, &values)?,
                Some(crate::rules::evaluate::verdicts(&outcome)),
            )
        }
        None => (Vec::new(), None),
    };
    let sample_reports = reports
        .iter()
        .enumerate()
        .map(|(i, r)| SampleReport {
            file: sample_file(i),
            content_digest: r.content_digest.clone().unwrap_or_default(),
        })
        .collect();
    let sample_table = reports
        .iter()
        .zip(s.values)
        .zip(w10.iter().zip(&wiso).zip(&wrf))
        .map(|((r, v), ((a, b), c))| Sample {
            values: v.clone(),
            worst_bearing: r.worst_bearing.clone(),
            worst_l10_km: *a,
            worst_l10_iso281_km: *b,
            worst_l10_rainflow_km: *c,
            bearing_l10_km: r.bearings.iter().map(|b| b.l10_km).collect(),
        })
        .collect();
    Ok(Study {
        schema_version: STUDY_SCHEMA_VERSION,
        kind: STUDY_KIND.into(),
        tool: crate::report::ToolInfo {
            name: "axlelife".into(),
            version: crate::provenance::TOOL_VERSION.into(),
            model_revision: crate::provenance::MODEL_REVISION,
        },
        route: s.route.into(),
        input_digest: s.input_digest.into(),
        method: s.method.name().into(),
        samples: reports.len(),
        base_samples: (s.method == Method::Sobol).then_some(s.points),
        seed: s.seed,
        seeds_per_condition: Some(s.seeds_per_condition),
        inputs: s.inputs.to_vec(),
        bearings,
        sensitivity,
        rules,
        verdicts,
        sample_reports,
        sample_table,
        conditions: s.conditions,
        timing: s.timing,
    })
}

/// Read uncertainty.json at `path` and every sample's report it lists (relative to its
/// folder), each verified as `check` verifies a report and matched to the digest the study
/// recorded.
pub fn read_study(path: &std::path::Path) -> crate::Result<(Study, Vec<Report>)> {
    use crate::error::InputError;
    let text = crate::input::read_text(path, crate::input::MAX_JSON_BYTES)?;
    let study: Study = serde_json::from_str(&text).map_err(|e| {
        let msg = crate::config::yaml::clean_message(&e.to_string());
        let mut err =
            InputError::new(format!("not a valid uncertainty study: {msg}")).in_file(path);
        if e.line() > 0 {
            err = err.at(e.line(), e.column());
        }
        crate::Error::from(err)
    })?;
    if study.schema_version != STUDY_SCHEMA_VERSION {
        return Err(InputError::new(format!(
            "schema_version {} not supported by this build (reads {STUDY_SCHEMA_VERSION})",
            study.schema_version
        ))
        .in_file(path)
        .field("schema_version")
        .into());
    }
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    let reports = study
        .sample_reports
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let file = dir.join(&s.file);
            let r = crate::rules::read_report(&file)?;
            if r.content_digest.as_deref() != Some(s.content_digest.as_str()) {
                return Err(InputError::new(format!(
                    "{} is not the report this study recorded (content digest {} here, {} in \
                     the study): the samples folder was changed; run the study again",
                    file.display(),
                    r.content_digest.as_deref().unwrap_or("none"),
                    s.content_digest
                ))
                .in_file(path)
                .field(format!("sample_reports[{i}].content_digest"))
                .into());
            }
            Ok(r)
        })
        .collect::<crate::Result<Vec<_>>>()?;
    if reports.is_empty() {
        return Err(InputError::new("the study lists no sample reports")
            .in_file(path)
            .field("sample_reports")
            .into());
    }
    Ok((study, reports))
}
