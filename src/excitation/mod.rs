//! Excitation: track irregularity spectra and their synthesis, measured profiles, the Welch PSD
//! estimator, wheel polygons with growth, and local defects (wheel flats, dipped joints).
//!
//! Conventions (details in each file):
//! * spectra: one-sided PSD in mm²/(1/m) against spatial frequency f in 1/m ([`spectra`]);
//! * profiles and CSV files: mm along distance in m; the dynamics-facing lookups
//!   ([`RailIrregularity`], [`WheelPolygon`], [`WheelFlat`], [`TrackDefects`]) return metres;
//! * vertical inputs of defects and polygons: positive opens the wheel–rail gap (rail lower or
//!   wheel radius smaller); lateral: positive towards the right rail;
//! * every random choice is seeded (ChaCha20 from a u64) and bit-reproducible.
//!
//! This module never steps time: the dynamics core calls the lookups per step (O(1) or
//! O(harmonics), no allocation).

pub mod defects;
pub mod measured;
pub mod measured_wheel;
pub mod polygon;
pub mod profile;
pub mod roughness;
pub mod spectra;
pub mod synthesis;
pub mod welch;

pub use defects::{DipShape, FlatShape, RailDip, RailSide, TrackDefects, WheelFlat};
pub use measured::{import as import_measured, ImportOptions, MeasuredProfile};
pub use polygon::{passing_frequency_hz, Harmonic, PolygonGrowth, WheelPolygon};
pub use profile::{GridProfile, RailIrregularity, RailPoint};
pub use spectra::{Component, Spectrum, WavelengthBand, BUILTIN_SPECTRA};
pub use synthesis::synthesise;
pub use welch::{welch, Psd};
