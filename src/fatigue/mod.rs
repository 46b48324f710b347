//! Load-spectrum counting: reversals, rainflow (ASTM three-point and four-point rules, streaming,
//! explicit residue policy), binning, level crossings, exceedance spectra, peaks over threshold
//! with a generalised Pareto tail, and Miner damage. Knows nothing about bearings: every function
//! takes plain numbers.
//!
//! Typical streaming use (the route pipeline feeds simulated load samples chunk by chunk):
//!
//! ```
//! use axlelife::fatigue::{Method, Rainflow, RangeHistogram, ResiduePolicy};
//! let mut rf = Rainflow::new(Method::Astm, RangeHistogram::new(0.5));
//! rf.feed(&[-2.0, 1.0, -3.0, 5.0]);
//! rf.feed(&[-1.0, 3.0, -4.0, 4.0, -2.0]);
//! let counted = rf.finish(ResiduePolicy::Half);
//! assert_eq!(counted.sink.total(), 4.0);
//! ```

pub mod binning;
pub mod exceedance;
pub mod level_crossing;
pub mod miner;
pub mod pot;
pub mod rainflow;
pub mod reversals;

pub use binning::{Axis, FromToMatrix, Matrix, RangeHistogram, RangeMeanMatrix};
pub use exceedance::Exceedance;
pub use level_crossing::{level_crossings, LevelCrossing};
pub use miner::{damage_equivalent_level, DamageSum, PowerLaw};
pub use pot::{
    decluster_peaks, fit_gpd, fit_range_tail, gpd_covariance, select_threshold, GpdFit,
    ThresholdCandidate, ThresholdChoice,
};
pub use rainflow::{
    count_cycles, CountTotal, Counted, Cycle, CycleList, CycleSink, Method, Rainflow, ResiduePolicy,
};
pub use reversals::{reversals, ReversalDetector};
