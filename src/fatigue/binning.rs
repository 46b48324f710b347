//! Binning of rainflow cycles: range histograms, range–mean and from–to matrices.
//!
//! ## Bin-edge convention (the only one used in this crate)
//! Bins are half-open on the right: bin `k` of an axis with lower edge `lo` and width `w` holds
//! the values `v` with `lo + k·w ≤ v < lo + (k+1)·w`. The index is computed as `⌊(v − lo)/w⌋` in
//! binary floating point, so a value that is an edge in decimal but not exactly representable
//! (e.g. 0.3 with w = 0.1) can land in the bin below. A bounded axis of `n` bins also puts
//! `v = lo + n·w` (its upper edge) into the last bin, so that the maximum of a series binned with
//! `--bins N` is not lost. Values outside a bounded axis are not clamped into the end bins
//! (auto-ranged or clamped classes are a classic source of damage that changes when a sample is
//! added); they are counted in `outside` so that a caller can see them.
//!
//! Range histograms start at range 0 and grow as needed: bin `k` holds `k·w ≤ range < (k+1)·w`.
//! Cycles are counted first and binned afterwards (binning the signal before counting changes the
//! cycles); the bin only records where a counted cycle falls.

use super::rainflow::CycleSink;

/// A uniform axis: `n` bins of width `width` from `lo`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Axis {
    pub lo: f64,
    pub width: f64,
    pub n: usize,
}

impl Axis {
    /// `n` bins covering `[lo, hi]` (`hi` goes into the last bin). `hi > lo` and `n ≥ 1` are the
    /// caller's to check; a degenerate span gets a width of 1 so that every value is in bin 0.
    pub fn spanning(lo: f64, hi: f64, n: usize) -> Self {
        let n = n.max(1);
        let width = if hi > lo { (hi - lo) / n as f64 } else { 1.0 };
        Axis { lo, width, n }
    }

    /// Bin index of `v`, or `None` outside `[lo, lo + n·w]`.
    #[inline(always)]
    pub fn index(&self, v: f64) -> Option<usize> {
        let t = (v - self.lo) / self.width;
        if (0.0..self.n as f64).contains(&t) {
            Some(t as usize)
        } else if t == self.n as f64 {
            Some(self.n - 1)
        } else {
            None
        }
    }

    /// Lower edge of bin `k`.
    pub fn lower(&self, k: usize) -> f64 {
        self.lo + k as f64 * self.width
    }

    /// Centre of bin `k`.
    pub fn centre(&self, k: usize) -> f64 {
        self.lo + (k as f64 + 0.5) * self.width
    }
}

/// Cycle counts per range bin `[k·w, (k+1)·w)`, growing as larger ranges arrive.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeHistogram {
    pub width: f64,
    pub counts: Vec<f64>,
}

impl RangeHistogram {
    /// `width` must be > 0 and finite (checked by the caller).
    pub fn new(width: f64) -> Self {
        RangeHistogram {
            width,
            counts: Vec::with_capacity(256),
        }
    }

    /// Lower edge of bin `k`.
    pub fn lower(&self, k: usize) -> f64 {
        k as f64 * self.width
    }

    pub fn total(&self) -> f64 {
        self.counts.iter().sum()
    }
}

impl CycleSink for RangeHistogram {
    #[inline(always)]
    fn cycle(&mut self, from: f64, to: f64, count: f64) {
        let k = ((to - from).abs() / self.width) as usize;
        if k >= self.counts.len() {
            self.counts.resize(k + 1, 0.0);
        }
        self.counts[k] += count;
    }
}

/// A two-dimensional count matrix over two axes, row-major `counts[ix * y.n + iy]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    pub x: Axis,
    pub y: Axis,
    pub counts: Vec<f64>,
    /// Σ count of cycles that fell outside either axis.
    pub outside: f64,
}

impl Matrix {
    pub fn new(x: Axis, y: Axis) -> Self {
        Matrix {
            x,
            y,
            counts: vec![0.0; x.n * y.n],
            outside: 0.0,
        }
    }

    #[inline(always)]
    fn add(&mut self, vx: f64, vy: f64, count: f64) {
        match (self.x.index(vx), self.y.index(vy)) {
            (Some(i), Some(j)) => self.counts[i * self.y.n + j] += count,
            _ => self.outside += count,
        }
    }

    pub fn get(&self, ix: usize, iy: usize) -> f64 {
        self.counts[ix * self.y.n + iy]
    }

    pub fn total(&self) -> f64 {
        self.counts.iter().sum::<f64>()
    }
}

/// Range (x) × mean (y) matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeMeanMatrix(pub Matrix);

impl RangeMeanMatrix {
    pub fn new(range: Axis, mean: Axis) -> Self {
        RangeMeanMatrix(Matrix::new(range, mean))
    }
}

impl CycleSink for RangeMeanMatrix {
    #[inline(always)]
    fn cycle(&mut self, from: f64, to: f64, count: f64) {
        // Halves first: from + to overflows for finite extremes near ±f64::MAX.
        self.0.add((to - from).abs(), 0.5 * from + 0.5 * to, count);
    }
}

/// From (x) × to (y) matrix (Markov / transition matrix of the counted cycles). A full cycle is
/// entered once, at (from, to) of its first half as the counter found it.
#[derive(Debug, Clone, PartialEq)]
pub struct FromToMatrix(pub Matrix);

impl FromToMatrix {
    /// One axis for both "from" and "to" (the signal's level range).
    pub fn new(levels: Axis) -> Self {
        FromToMatrix(Matrix::new(levels, levels))
    }
}

impl CycleSink for FromToMatrix {
    #[inline(always)]
    fn cycle(&mut self, from: f64, to: f64, count: f64) {
        self.0.add(from, to, count);
    }
}

/// Range and mean axes for `--bin-width W` or `--bins N` over a series from `lo` to `hi` (a
/// finite span), sized up front: a matrix beyond the memory budget is refused with its size.
pub fn axes_for(
    lo: f64,
    hi: f64,
    bin_width: Option<f64>,
    bins: Option<i64>,
) -> Result<Option<(Axis, Axis)>, crate::error::Error> {
    let (axes, flag, value) = match (bin_width, bins) {
        (Some(w), _) => {
            let mean_lo = (lo / w).floor() * w;
            // Bin counts as floats first: a tiny width gives more bins than usize holds.
            let nr = ((hi - lo) / w).floor() + 1.0;
            let nm = ((hi - mean_lo) / w).floor() + 1.0;
            if !mean_lo.is_finite() || !(nr * nm).is_finite() {
                return Err(crate::error::InputError::new(format!(
                    "too small for the series' span {} (the bin count overflows)",
                    crate::render::num_exact(hi - lo)
                ))
                .field("--bin-width")
                .value(crate::render::num_exact(w))
                .into());
            }
            let cells = nr * nm;
            if let Err(why) = crate::input::check_budget(
                cells * 8.0,
                &format!(
                    "the {} × {} range–mean matrix",
                    crate::render::num_exact(nr),
                    crate::render::num_exact(nm)
                ),
            ) {
                return Err(crate::error::InputError::new(format!(
                    "{why}; choose a width of at least {} (series span {})",
                    crate::render::num_exact(min_width(hi - lo)),
                    crate::render::num_exact(hi - lo)
                ))
                .field("--bin-width")
                .value(crate::render::num_exact(w))
                .into());
            }
            (
                (
                    Axis {
                        lo: 0.0,
                        width: w,
                        n: nr as usize,
                    },
                    Axis {
                        lo: mean_lo,
                        width: w,
                        n: nm as usize,
                    },
                ),
                "--bin-width",
                crate::render::num_exact(w),
            )
        }
        (None, Some(n)) => {
            let nf = n as f64;
            if let Err(why) = crate::input::check_budget(
                nf * nf * 8.0,
                &format!("the {n} × {n} range–mean matrix"),
            ) {
                let max = ((crate::input::MEMORY_BUDGET_BYTES / 8) as f64)
                    .sqrt()
                    .floor();
                return Err(crate::error::InputError::new(format!(
                    "{why}; at most {max} bins fit"
                ))
                .field("--bins")
                .value(n)
                .into());
            }
            (
                (
                    Axis::spanning(0.0, hi - lo, n as usize),
                    Axis::spanning(lo, hi, n as usize),
                ),
                "--bins",
                n.to_string(),
            )
        }
        (None, None) => return Ok(None),
    };
    // The axes must be usable: positive finite widths (a width below the span's resolution
    // would put every cycle outside).
    // Subnormal widths (below f64::MIN_POSITIVE ≈ 2.2e-308) are refused too: there the
    // arithmetic that places a cycle in its bin loses its relative precision (the
    // numeric_csv_extremes fuzz target put a cycle of a 1e-320 series outside its bins).
    for ax in [&axes.0, &axes.1] {
        let top = ax.lo + ax.n as f64 * ax.width;
        if !(ax.width >= f64::MIN_POSITIVE
            && ax.width.is_finite()
            && top.is_finite()
            && top > ax.lo)
        {
            return Err(crate::error::InputError::new(
                "gives bins narrower than the resolution of the series' values",
            )
            .field(flag)
            .value(value)
            .into());
        }
    }
    Ok(Some(axes))
}

/// Smallest bin width whose range–mean matrix fits the memory budget for a series span.
fn min_width(span: f64) -> f64 {
    let cells = (crate::input::MEMORY_BUDGET_BYTES / 8) as f64;
    // (span/w + 1)² ≤ cells  ⇒  w ≥ span / (√cells − 1); rounded up to 2 significant digits.
    let w = span / (cells.sqrt() - 1.0);
    let mag = 10f64.powf(w.log10().floor() - 1.0);
    (w / mag).ceil() * mag
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_left_inclusive_and_last_edge_closed() {
        let a = Axis::spanning(0.0, 4.0, 4);
        assert_eq!(a.index(0.0), Some(0));
        assert_eq!(a.index(0.999), Some(0));
        assert_eq!(a.index(1.0), Some(1));
        assert_eq!(a.index(4.0), Some(3));
        assert_eq!(a.index(4.0001), None);
        assert_eq!(a.index(-1e-12), None);
        let mut h = RangeHistogram::new(1.0);
        h.cycle(0.0, 1.0, 1.0); // range 1 → bin 1
        h.cycle(2.0, 1.5, 0.5); // range 0.5 → bin 0
        assert_eq!(h.counts, vec![0.5, 1.0]);
    }

    #[test]
    fn matrix_counts_outside_instead_of_clamping() {
        let mut m = RangeMeanMatrix::new(Axis::spanning(0.0, 2.0, 2), Axis::spanning(-1.0, 1.0, 2));
        m.cycle(-1.0, 1.0, 1.0); // range 2 (upper edge → last bin), mean 0 → bin 1
        m.cycle(0.0, 5.0, 0.5); // range 5: outside
        assert_eq!(m.0.get(1, 1), 1.0);
        assert_eq!(m.0.total(), 1.0);
        assert_eq!(m.0.outside, 0.5);
    }
}
