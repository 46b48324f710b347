//! `axlelife rainflow`: count a load series from a CSV file.

use crate::config::Validator;
use crate::fatigue::{
    binning::Matrix, Axis, CycleList, Method, Rainflow, RangeMeanMatrix, ResiduePolicy,
};
use crate::table::read_numeric_csv;
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// ASTM E1049-85 §5.4.4 three-point rule.
    Astm,
    /// Four-point rule (DIN 45667, fatpack).
    FourPoint,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ResidueArg {
    /// Residue ranges count as half cycles (ASTM).
    Half,
    /// Residue joined to itself and counted as full cycles (DIN 45667, fatpack).
    Repeated,
    /// Residue not counted.
    Discard,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Astm => Method::Astm,
            MethodArg::FourPoint => Method::FourPoint,
        }
    }
}

impl From<ResidueArg> for ResiduePolicy {
    fn from(r: ResidueArg) -> Self {
        match r {
            ResidueArg::Half => ResiduePolicy::Half,
            ResidueArg::Repeated => ResiduePolicy::Repeated,
            ResidueArg::Discard => ResiduePolicy::Discard,
        }
    }
}

#[derive(Debug, Args)]
pub struct RainflowArgs {
    /// CSV file with a header row and numeric cells (lines starting with # are comments).
    pub file: PathBuf,
    /// Column to count; may be left out when the file has a single column.
    #[arg(long)]
    pub column: Option<String>,
    /// Counting rule.
    #[arg(long, value_enum, default_value = "astm")]
    pub method: MethodArg,
    /// What to do with the residue at the end of the series.
    #[arg(long, value_enum, default_value = "half")]
    pub residue: ResidueArg,
    /// Bin the cycles: range and mean bins of this width (signal units), edges at multiples of W,
    /// each bin [k·W, (k+1)·W).
    #[arg(long, conflicts_with = "bins", allow_negative_numbers = true)]
    pub bin_width: Option<f64>,
    /// Bin the cycles into N range bins over [0, max − min] and N mean bins over [min, max].
    #[arg(long, allow_negative_numbers = true)]
    pub bins: Option<i64>,
    /// Hysteresis gate of the reversal detection (signal units): excursions of at most this
    /// size are ignored.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub hysteresis: f64,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

#[derive(Serialize)]
pub(crate) struct CycleOut {
    pub range: f64,
    pub mean: f64,
    pub count: f64,
}

#[derive(Serialize)]
struct BinningOut {
    range_lower: f64,
    range_bin_width: f64,
    range_bins: usize,
    mean_lower: f64,
    mean_bin_width: f64,
    mean_bins: usize,
    /// Σ count of cycles outside the axes (0 unless something is wrong).
    outside: f64,
    convention: &'static str,
}

#[derive(Serialize)]
struct Output {
    file: String,
    column: String,
    method: Method,
    residue_policy: ResiduePolicy,
    hysteresis: f64,
    samples: usize,
    reversals: u64,
    total_count: f64,
    /// Peak-to-valley ranges (not amplitudes); count 1 = full cycle, 0.5 = half cycle.
    cycles: Vec<CycleOut>,
    residue: Vec<f64>,
    binning: Option<BinningOut>,
}

pub fn run(a: RainflowArgs) -> crate::Result<u8> {
    let mut v = Validator::for_cli();
    v.optional("--bin-width", a.bin_width, |v, f, x| {
        if v.finite(f, x) && x <= 0.0 {
            v.fail(f, x, "must be > 0");
        }
    });
    if let Some(n) = a.bins {
        if !(1..=100_000).contains(&n) {
            v.fail("--bins", n, "must be in [1, 100000]");
        }
    }
    v.non_negative("--hysteresis", a.hysteresis);
    v.finish()?;
    let table = read_numeric_csv(&a.file)?;
    let (x, column) = table.select_column(a.column.as_deref())?;
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    table.check_span(lo, hi, &column)?;
    let axes = crate::fatigue::binning::axes_for(lo, hi, a.bin_width, a.bins)?;
    let method: Method = a.method.into();
    let policy: ResiduePolicy = a.residue.into();
    // One axis pair even when not binning (unused then), so that the counter has one type.
    let (ra, ma) = axes.unwrap_or((Axis::spanning(0.0, 1.0, 1), Axis::spanning(0.0, 1.0, 1)));
    let mut rf = Rainflow::with_hysteresis(
        method,
        a.hysteresis,
        (CycleList::default(), RangeMeanMatrix::new(ra, ma)),
    );
    rf.feed(x);
    let counted = rf.finish(policy);
    let (list, matrix) = counted.sink;
    let total_count: f64 = list.0.iter().map(|c| c.count).sum();
    let (cycles, binning) = match axes {
        None => (
            list.0
                .iter()
                .map(|c| CycleOut {
                    range: c.range(),
                    mean: c.mean(),
                    count: c.count,
                })
                .collect(),
            None,
        ),
        Some(_) => {
            let m: &Matrix = &matrix.0;
            let mut cells = Vec::new();
            for i in 0..m.x.n {
                for j in 0..m.y.n {
                    let c = m.get(i, j);
                    if c > 0.0 {
                        cells.push(CycleOut {
                            range: m.x.centre(i),
                            mean: m.y.centre(j),
                            count: c,
                        });
                    }
                }
            }
            (
                cells,
                Some(BinningOut {
                    range_lower: m.x.lo,
                    range_bin_width: m.x.width,
                    range_bins: m.x.n,
                    mean_lower: m.y.lo,
                    mean_bin_width: m.y.width,
                    mean_bins: m.y.n,
                    outside: m.outside,
                    convention: "bin k holds lower + k·width ≤ v < lower + (k+1)·width (the last bin also holds its upper edge); cycles are counted on the unbinned series and then binned; range and mean of a binned cycle are its bin centres",
                }),
            )
        }
    };
    if let Some(b) = &binning {
        if b.outside > 0.0 {
            return Err(crate::Error::Other(format!(
                "{} of the {} counted cycles fall outside the bins (widths of {} are below the \
                 resolution of the values); choose a wider --bin-width or fewer --bins",
                b.outside,
                total_count,
                crate::render::num_exact(b.range_bin_width)
            )));
        }
    }
    // Σ of no cycles is -0 in IEEE arithmetic (the sum's identity); print 0.
    let total_count = total_count + 0.0;
    let out = Output {
        file: a.file.display().to_string(),
        column,
        method,
        residue_policy: policy,
        hysteresis: a.hysteresis,
        samples: x.len(),
        reversals: counted.reversals,
        total_count,
        cycles,
        residue: counted.residue,
        binning,
    };
    let f = a.output.get();
    if f != super::output_format::OutputFormat::Text {
        super::output_format::emit(f, "Rainflow count", &out, || {})?;
    } else {
        println!(
            "{} `{}`: {} samples, {} reversals, {:?} rule, {:?} residue: {} cycles (total count {})",
            out.file, out.column, out.samples, out.reversals, method, policy, out.cycles.len(), out.total_count
        );
        let mut rows: Vec<&CycleOut> = out.cycles.iter().collect();
        rows.sort_by(|a, b| b.range.total_cmp(&a.range));
        println!("{:>14} {:>14} {:>6}", "range", "mean", "count");
        for c in rows.iter().take(20) {
            println!("{:>14.6} {:>14.6} {:>6}", c.range, c.mean, c.count);
        }
        if rows.len() > 20 {
            println!(
                "… {} more (largest ranges shown; --format json lists all)",
                rows.len() - 20
            );
        }
        println!("residue: {:?}", out.residue);
    }
    Ok(super::EXIT_OK)
}
