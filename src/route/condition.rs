//! One simulation condition: a self-contained, serialisable value with a stable content-hash id,
//! and [`simulate_condition`], a pure function of it (and of the tool version) that builds the
//! coupled vehicle–track–bearing model, runs it, and reduces every roller's load history by
//! streaming observers into a [`ConditionResult`] (memory independent of the window length).
//!
//! What the observer keeps per bearing (all O(1) in the window length):
//! - raceway-method sums (ISO/TS 16281 style) over the whole window and over each half (for the
//!   convergence estimate), weighted by inner-ring revolutions per sample;
//! - per roller a streaming rainflow count (ASTM, half-cycle residue, 10 N hysteresis) of its
//!   outer-raceway load into a Miner sum Σ n·S⁴ (exponent 4, line contact, the raceway life
//!   exponent) and a histogram of cycle peaks (50 N bins) for the exceedance spectra;
//! - Σ P^(10/3) of the ISO 281 dynamic equivalent load of (F_r, F_a), the largest static
//!   equivalent load P0, the largest roller loads (outer and inner, per row) and the largest load
//!   at each outer-raceway position (paper Fig. 20).

use crate::config::case::RailRoughnessSpec;
use crate::config::route::{FlatOnWheelSpec, JointSpec};
use crate::config::{BearingSpec, TrackSpec, VehicleSpec};
use crate::dynamics::observers::Observer;
use crate::error::Error;
use crate::excitation::defects::{RailDipSpec, RailSide, WheelFlat, WheelFlatSpec};
use crate::excitation::polygon::{Harmonic, HarmonicSpec, WheelPolygon};
use crate::fatigue::{CycleSink, Method, Rainflow, ResiduePolicy};
use crate::life::{LaminaModel, LoadFactorConstants, LoadFactors, RacewayAccumulator, RowSample};
use serde::{Deserialize, Serialize};

/// Width of the cycle-peak histogram bins, N.
pub const PEAK_BIN_N: f64 = 50.0;
/// Rainflow hysteresis on roller loads, N (ignores numerical ripple).
pub const RAINFLOW_HYSTERESIS_N: f64 = 10.0;
/// Miner exponent of the roller-load rainflow life (line contact).
pub const MINER_EXPONENT: f64 = 4.0;

/// Track irregularity of a condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum IrregularityInput {
    /// Built-in spectrum, synthesised with the condition's seed.
    Spectrum { name: String, scale: f64 },
    /// Spectrum CSV (path and content digest).
    SpectrumFile {
        path: String,
        sha256: String,
        scale: f64,
    },
    /// Measured profile (path and content digest); the window starts at its first distance.
    Measured { path: String, sha256: String },
}

/// Dipped joints in the simulated window: every `spacing_m` metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointInput {
    pub joint: JointSpec,
    pub spacing_m: f64,
}

/// Everything one simulation depends on. Serialised canonically (serde field order) for its id.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    pub vehicle: VehicleSpec,
    pub track: TrackSpec,
    pub bearing: BearingSpec,
    pub speed_kmh: f64,
    /// Signed curve radius, m: + left-hand, − right-hand (`dynamics::coupled::Curve`).
    pub curve_radius_m: Option<f64>,
    pub cant_mm: f64,
    pub payload_kg: f64,
    pub irregularity: IrregularityInput,
    /// Short-wave rail roughness on top of the irregularity (absent: none; then it is left out
    /// of the canonical JSON, so ids of conditions without it are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_roughness: Option<RailRoughnessSpec>,
    pub joints: Option<JointInput>,
    /// Polygon harmonics (same on every wheel).
    pub polygon: Vec<HarmonicSpec>,
    /// Measured wheels: each wheel's own harmonics, on top of `polygon` (absent: none; then it
    /// is left out of the canonical JSON, so ids of conditions without it are unchanged).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_harmonics: Vec<crate::excitation::measured_wheel::WheelHarmonics>,
    pub flats: Vec<FlatOnWheelSpec>,
    pub window_s: f64,
    pub settle_s: f64,
    pub output_rate_hz: f64,
    pub time_step_s: Option<f64>,
    pub seed: u64,
}

impl Condition {
    /// Canonical JSON (struct field order, shortest round-trip floats).
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("a condition serialises")
    }

    /// Stable content-hash id: the first 16 hex digits of SHA-256 over the tool version, the
    /// model revision ([`super::MODEL_REVISION`]) and the canonical JSON.
    pub fn id(&self) -> String {
        let text = format!(
            "axlelife {} model {}\n{}",
            super::TOOL_VERSION,
            super::MODEL_REVISION,
            self.canonical_json()
        );
        super::sha256_hex(text.as_bytes())[..16].to_string()
    }

    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Distance run in the evaluated window, m.
    pub fn window_m(&self) -> f64 {
        self.speed_m_s() * self.window_s
    }
}

/// Histogram of cycle peaks: `counts[k]` cycles with peak in [k w, (k+1) w).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PeakHistogram {
    pub bin_n: f64,
    pub counts: Vec<f64>,
}

impl PeakHistogram {
    pub fn new(bin_n: f64) -> Self {
        PeakHistogram {
            bin_n,
            counts: Vec::new(),
        }
    }
    pub fn add(&mut self, peak: f64, count: f64) {
        if peak.is_finite() && peak >= 0.0 {
            let k = (peak / self.bin_n) as usize;
            if k >= self.counts.len() {
                self.counts.resize(k + 1, 0.0);
            }
            self.counts[k] += count;
        }
    }
    pub fn merge(&mut self, o: &PeakHistogram) {
        if o.counts.len() > self.counts.len() {
            self.counts.resize(o.counts.len(), 0.0);
        }
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a += b;
        }
    }
    pub fn total(&self) -> f64 {
        self.counts.iter().sum()
    }
}

/// Sink of one roller's rainflow: Miner sum and peak histogram.
#[derive(Debug, Clone)]
struct RollerSink {
    damage_sum: f64,
    cycles: f64,
    peaks: PeakHistogram,
}

impl CycleSink for RollerSink {
    #[inline]
    fn cycle(&mut self, from: f64, to: f64, count: f64) {
        let r = (to - from).abs();
        self.damage_sum += count * r.powi(4);
        self.cycles += count;
        self.peaks.add(from.max(to), count);
    }
}

/// What a condition produced for one bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingResult {
    pub id: String,
    pub raceway: RacewayAccumulator,
    /// First and second half of the window.
    pub raceway_halves: [RacewayAccumulator; 2],
    /// Per row: Σ n S⁴ of the rainflow cycles of every roller's outer load, N⁴.
    pub rainflow_damage_sum: [f64; 2],
    pub rainflow_cycles: [f64; 2],
    /// Per row: histogram of rainflow cycle peaks of the rollers' outer loads.
    pub peaks: [PeakHistogram; 2],
    /// Σ P^(10/3) over the samples (P: ISO 281 dynamic equivalent load of F_r, F_a), and samples.
    pub p_pow_sum: f64,
    pub samples: u64,
    /// Largest static equivalent load F_r + Y0 |F_a|, N.
    pub p0_max_n: f64,
    pub fr_max_n: f64,
    /// Per row: largest roller–outer and roller–inner raceway load, N.
    pub peak_outer_n: [f64; 2],
    pub peak_inner_n: [f64; 2],
    /// Per row: largest load at each outer-raceway position (order of `positions`), N.
    pub max_outer_by_position: [Vec<f64>; 2],
}

/// Result of one condition (cached on disk).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionResult {
    pub id: String,
    pub tool_version: String,
    /// [`super::MODEL_REVISION`] of the build that computed it (absent in entries written before
    /// the revision existed: read as 0, which no build has, so they are never hits).
    #[serde(default)]
    pub model_revision: u32,
    /// Evaluated window, s, and the distance run in it, km.
    pub window_s: f64,
    pub window_km: f64,
    /// Inner-ring revolutions in the window.
    pub inner_revolutions: f64,
    /// Cage angular speed / inner-ring angular speed.
    pub cage_to_inner_ratio: f64,
    pub time_step_s: f64,
    pub steps: u64,
    pub output_rate_hz: f64,
    /// Whether the inner-raceway loads came from the model (false: outer loads used for both).
    pub inner_loads_from_model: bool,
    /// Outer-raceway positions, −Z/2..Z/2.
    pub positions: Vec<i64>,
    /// The eight bearings, `axlebox1_left` … `axlebox8_right`.
    pub bearings: Vec<BearingResult>,
    /// The eight wheels' normal (vertical) wheel–rail forces over the window, `wheel1_left` …
    /// `wheel4_right`.
    pub wheels: Vec<WheelResult>,
    /// High-frequency check of the internal force channels at every step of the window
    /// (see [`crate::dynamics::health`]).
    pub numerical_health: crate::dynamics::health::NumericalHealth,
    /// Wall time of the simulation, s (timing: not part of the report's byte identity).
    pub wall_time_s: f64,
}

/// Normal wheel–rail force of one wheel over the evaluated window (at the observer rate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelResult {
    pub id: String,
    pub min_normal_n: f64,
    pub max_normal_n: f64,
    /// Σ normal force over the samples (mean = sum / samples).
    pub normal_sum_n: f64,
    /// Samples with no contact (normal force ≤ 0).
    pub contact_loss_samples: u64,
    pub samples: u64,
}

impl WheelResult {
    fn new(id: String) -> Self {
        WheelResult {
            id,
            min_normal_n: f64::INFINITY,
            max_normal_n: f64::NEG_INFINITY,
            normal_sum_n: 0.0,
            contact_loss_samples: 0,
            samples: 0,
        }
    }

    #[inline]
    fn add(&mut self, n: f64) {
        self.min_normal_n = self.min_normal_n.min(n);
        self.max_normal_n = self.max_normal_n.max(n);
        self.normal_sum_n += n;
        self.contact_loss_samples += u64::from(n <= 0.0);
        self.samples += 1;
    }

    /// Mean normal force, N (the static wheel load on straight track).
    pub fn mean_normal_n(&self) -> f64 {
        self.normal_sum_n / self.samples.max(1) as f64
    }
}

/// Channel indices of one bearing.
struct BearingChannels {
    radial: usize,
    axial: usize,
    /// [row][position index]
    pos: [Vec<usize>; 2],
    /// [row][roller]
    roller_outer: [Vec<usize>; 2],
    roller_inner: Option<[Vec<usize>; 2]>,
    /// Ring tilt [vertical, horizontal] and the cage angle (roller 0 of row 1).
    tilt: [usize; 2],
    cage_angle: usize,
}

/// The streaming observer of a condition.
pub struct ConditionObserver {
    settle_s: f64,
    half_t: f64,
    rev_per_sample: f64,
    factors: LoadFactors,
    channels: Vec<BearingChannels>,
    results: Vec<BearingResult>,
    rainflow: Vec<[Vec<Rainflow<RollerSink>>; 2]>,
    scratch_in: [Vec<f64>; 2],
    scratch_out: [Vec<f64>; 2],
    /// The misalignment along each roller (inner) and at each position (outer), rad.
    slope_in: [Vec<f64>; 2],
    slope_out: [Vec<f64>; 2],
    laminae: std::sync::Arc<LaminaModel>,
    /// (sin, cos) of the angular pitch 2π/Z, row 2's phase (rad), the positions' angles (cos,
    /// sin).
    pitch_sin_cos: (f64, f64),
    row_phase: f64,
    position_cos_sin: Vec<(f64, f64)>,
    /// Normal-force channel of each wheel, and its accumulator.
    wheel_channels: Vec<usize>,
    wheels: Vec<WheelResult>,
}

fn find(names: &[String], n: &str) -> Result<usize, Error> {
    names
        .iter()
        .position(|c| c == n)
        .ok_or_else(|| Error::Other(format!("the coupled model has no channel `{n}`")))
}

impl ConditionObserver {
    /// Observer for a model with `names` channels; `positions` the outer-raceway positions.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        names: &[String],
        positions: &[i64],
        geometry: &crate::bearing::BearingGeometry,
        laminae: std::sync::Arc<LaminaModel>,
        settle_s: f64,
        window_s: f64,
        rev_per_sample: f64,
        factors: LoadFactors,
    ) -> Result<Self, Error> {
        let z = geometry.z;
        let ids = crate::dynamics::coupled::bearing_names();
        let mut channels = Vec::new();
        let mut results = Vec::new();
        let mut rainflow = Vec::new();
        let new_rf = || {
            (0..z)
                .map(|_| {
                    Rainflow::with_hysteresis(
                        Method::Astm,
                        RAINFLOW_HYSTERESIS_N,
                        RollerSink {
                            damage_sum: 0.0,
                            cycles: 0.0,
                            peaks: PeakHistogram::new(PEAK_BIN_N),
                        },
                    )
                })
                .collect::<Vec<_>>()
        };
        for b in &ids {
            let mut pos: [Vec<usize>; 2] = Default::default();
            let mut ro: [Vec<usize>; 2] = Default::default();
            let mut ri: [Vec<usize>; 2] = Default::default();
            let mut have_inner = true;
            for row in 0..2 {
                for p in positions {
                    pos[row].push(find(
                        names,
                        &format!("{b}_row{}_pos{p}_outer_load_n", row + 1),
                    )?);
                }
                for j in 0..z {
                    ro[row].push(find(
                        names,
                        &format!("{b}_row{}_roller{j}_outer_load_n", row + 1),
                    )?);
                    match find(names, &format!("{b}_row{}_roller{j}_inner_load_n", row + 1)) {
                        Ok(i) => ri[row].push(i),
                        Err(_) => have_inner = false,
                    }
                }
            }
            channels.push(BearingChannels {
                radial: find(names, &format!("{b}_radial_force_n"))?,
                axial: find(names, &format!("{b}_axial_force_n"))?,
                pos,
                roller_outer: ro,
                roller_inner: have_inner.then_some(ri),
                tilt: [
                    find(names, &format!("{b}_tilt_vertical_rad"))?,
                    find(names, &format!("{b}_tilt_horizontal_rad"))?,
                ],
                cage_angle: find(names, &format!("{b}_cage_angle_rad"))?,
            });
            let acc = RacewayAccumulator::new(2, z, laminae.n());
            results.push(BearingResult {
                id: b.clone(),
                raceway: acc.clone(),
                raceway_halves: [acc.clone(), acc],
                rainflow_damage_sum: [0.0; 2],
                rainflow_cycles: [0.0; 2],
                peaks: [
                    PeakHistogram::new(PEAK_BIN_N),
                    PeakHistogram::new(PEAK_BIN_N),
                ],
                p_pow_sum: 0.0,
                samples: 0,
                p0_max_n: 0.0,
                fr_max_n: 0.0,
                peak_outer_n: [0.0; 2],
                peak_inner_n: [0.0; 2],
                max_outer_by_position: [vec![0.0; positions.len()], vec![0.0; positions.len()]],
            });
            rainflow.push([new_rf(), new_rf()]);
        }
        let mut wheel_channels = Vec::new();
        let mut wheels = Vec::new();
        for n in 1..=4 {
            for side in ["left", "right"] {
                let id = format!("wheel{n}_{side}");
                wheel_channels.push(find(names, &format!("{id}_normal_force_n"))?);
                wheels.push(WheelResult::new(id));
            }
        }
        Ok(ConditionObserver {
            wheel_channels,
            wheels,
            settle_s,
            half_t: settle_s + 0.5 * window_s,
            rev_per_sample,
            factors,
            channels,
            results,
            rainflow,
            scratch_in: [vec![0.0; z], vec![0.0; z]],
            scratch_out: [vec![0.0; positions.len()], vec![0.0; positions.len()]],
            slope_in: [vec![0.0; z], vec![0.0; z]],
            slope_out: [vec![0.0; positions.len()], vec![0.0; positions.len()]],
            laminae,
            pitch_sin_cos: (std::f64::consts::TAU / z as f64).sin_cos(),
            row_phase: geometry.row_phase,
            position_cos_sin: positions
                .iter()
                .map(|&p| {
                    let a = std::f64::consts::TAU * p as f64 / z as f64;
                    (a.cos(), a.sin())
                })
                .collect(),
        })
    }

    /// Whether the model provides inner-raceway roller loads.
    pub fn inner_from_model(&self) -> bool {
        self.channels.iter().all(|c| c.roller_inner.is_some())
    }

    /// Close the rainflow counts and return the per-bearing and per-wheel results.
    pub fn finish(self) -> (Vec<BearingResult>, Vec<WheelResult>) {
        let mut results = self.results;
        for res in &mut results {
            // The whole window's sums from its halves: one lamina accumulation per sample.
            res.raceway = res.raceway_halves[0].merged(&res.raceway_halves[1]);
        }
        for (res, rfs) in results.iter_mut().zip(self.rainflow) {
            for (row, rf_row) in rfs.into_iter().enumerate() {
                for rf in rf_row {
                    let c = rf.finish(ResiduePolicy::Half);
                    res.rainflow_damage_sum[row] += c.sink.damage_sum;
                    res.rainflow_cycles[row] += c.sink.cycles;
                    res.peaks[row].merge(&c.sink.peaks);
                }
            }
        }
        let mut wheels = self.wheels;
        for w in wheels.iter_mut().filter(|w| w.samples == 0) {
            // No sample (an empty window): finite values, so the entry serialises.
            (w.min_normal_n, w.max_normal_n) = (0.0, 0.0);
        }
        (results, wheels)
    }
}

impl ConditionObserver {
    /// The raceways' misalignment along each roller and at each outer position of bearing
    /// `k` at this sample: the ring tilt's component on the roller's radial direction
    /// e_r = (sin φ, cos φ), into `slope_in` / `slope_out`.
    fn misalignments(&mut self, values: &[f64], k: usize) {
        let ch = &self.channels[k];
        let (tv, th) = (values[ch.tilt[0]], values[ch.tilt[1]]);
        let cage = values[ch.cage_angle];
        for row in 0..2 {
            let first = cage + if row == 1 { self.row_phase } else { 0.0 };
            let (s0, c0) = first.sin_cos();
            let (sp, cp) = self.pitch_sin_cos;
            let (mut c, mut s) = (c0, s0);
            for slope in self.slope_in[row].iter_mut() {
                *slope = tv * c + th * s;
                (c, s) = (c * cp - s * sp, s * cp + c * sp);
            }
            for (slope, &(c, s)) in self.slope_out[row].iter_mut().zip(&self.position_cos_sin) {
                *slope = tv * c + th * s;
            }
        }
    }
}

impl Observer for ConditionObserver {
    fn sample(&mut self, t: f64, values: &[f64]) {
        if t < self.settle_s {
            return;
        }
        let half = usize::from(t >= self.half_t);
        let w = self.rev_per_sample;
        for (acc, &i) in self.wheels.iter_mut().zip(&self.wheel_channels) {
            acc.add(values[i]);
        }
        for k in 0..self.channels.len() {
            let ch = &self.channels[k];
            let res = &mut self.results[k];
            let fr = values[ch.radial];
            let fa = values[ch.axial];
            let p = self.factors.equivalent_load(fr, fa);
            res.p_pow_sum += p.max(0.0).powf(10.0 / 3.0);
            res.samples += 1;
            res.p0_max_n = res
                .p0_max_n
                .max(self.factors.static_equivalent_load(fr, fa));
            res.fr_max_n = res.fr_max_n.max(fr);
            for row in 0..2 {
                for (j, &i) in ch.roller_outer[row].iter().enumerate() {
                    let q = values[i];
                    self.rainflow[k][row][j].feed(&[q]);
                    res.peak_outer_n[row] = res.peak_outer_n[row].max(q);
                    self.scratch_in[row][j] = q;
                }
                if let Some(ri) = &ch.roller_inner {
                    for (j, &i) in ri[row].iter().enumerate() {
                        self.scratch_in[row][j] = values[i];
                    }
                }
                for &q in &self.scratch_in[row] {
                    res.peak_inner_n[row] = res.peak_inner_n[row].max(q);
                }
                for (m, &i) in ch.pos[row].iter().enumerate() {
                    let q = values[i];
                    self.scratch_out[row][m] = q;
                    let mx = &mut res.max_outer_by_position[row][m];
                    *mx = mx.max(q);
                }
            }
            self.misalignments(values, k);
            let row = |r: usize| RowSample {
                inner: &self.scratch_in[r],
                inner_slope: &self.slope_in[r],
                outer: &self.scratch_out[r],
                outer_slope: &self.slope_out[r],
            };
            let rows = [row(0), row(1)];
            let res = &mut self.results[k];
            res.raceway_halves[half].add(&self.laminae, w, &rows);
        }
    }
}

/// Wheels of one wheelset: the polygon on both wheels, each wheel's measured harmonics, plus
/// the flats of each wheel.
struct WheelsetProfile {
    polygon: WheelPolygon,
    measured: [WheelPolygon; 2],
    flats: [Vec<WheelFlat>; 2],
}

impl crate::dynamics::excitation_input::WheelProfile for WheelsetProfile {
    #[inline]
    fn radius_deviation(&self, wheel: usize, beta: f64) -> f64 {
        self.polygon.radius_deviation(beta)
            + self.measured[wheel].radius_deviation(beta)
            + self.flats[wheel]
                .iter()
                .map(|f| f.radius_deviation(beta))
                .sum::<f64>()
    }
}

/// Length of irregularity synthesised for a condition, m: the distance run plus the car and both
/// track windows, at least 2 km so that the spectrum's 200 m wavelengths are represented.
fn irregularity_length_m(c: &Condition) -> f64 {
    (c.speed_m_s() * (c.settle_s + c.window_s) + 200.0).max(2000.0)
}

/// Length a measured profile needs beyond the distance run: the car (20 m between the outer
/// wheelsets) and the track windows' margins, m.
pub const MEASURED_MARGIN_M: f64 = 60.0;

/// Start positions of the car on the track sample tried in turn when the static solve fails, m.
pub const START_POSITIONS_M: [f64; 4] = [0.0, 57.0, 131.0, 263.0];

/// Spacing of the synthesised irregularity, m.
pub const IRREGULARITY_DX_M: f64 = 0.25;

fn build_rail(
    c: &Condition,
    start_m: f64,
) -> Result<crate::dynamics::excitation_input::RailInput, Error> {
    use super::rail_samples::shared;
    use crate::excitation::{synthesise, Spectrum, TrackDefects};
    let len = irregularity_length_m(c);
    let synthesised = |s: &Spectrum| {
        let key = format!(
            "geometry {s:?} {} {} {}",
            len.to_bits(),
            IRREGULARITY_DX_M.to_bits(),
            c.seed
        );
        shared(key, || {
            Ok(synthesise(s, len, IRREGULARITY_DX_M, c.seed)?.to_rail_irregularity())
        })
    };
    let mut geometry = None;
    let irregularity = match &c.irregularity {
        IrregularityInput::Spectrum { name, scale } => {
            let s = Spectrum::load(name)?.with_scale(*scale);
            let g = synthesised(&s)?;
            geometry = Some(s);
            g
        }
        IrregularityInput::SpectrumFile { path, scale, .. } => {
            let s = Spectrum::from_csv(std::path::Path::new(path))?.with_scale(*scale);
            let g = synthesised(&s)?;
            geometry = Some(s);
            g
        }
        IrregularityInput::Measured { path, .. } => {
            let m =
                crate::excitation::import_measured(std::path::Path::new(path), Default::default())?;
            let mut g = m.resample(IRREGULARITY_DX_M)?;
            // The window starts at the file's first distance: the car's rear wheelset starts
            // 20 m behind the route origin, so shift the profile to begin there.
            g.s0_m = -30.0 + start_m;
            std::sync::Arc::new(g.to_rail_irregularity())
        }
    };
    let mut dips = Vec::new();
    if let Some(j) = &c.joints {
        // Joints from the start of the window to its end (and beyond, for the trailing wheels),
        // offset by half a spacing so that none sits at a window edge for the leading wheel.
        let start = c.speed_m_s() * c.settle_s;
        let end = c.speed_m_s() * (c.settle_s + c.window_s) + 40.0;
        let mut x = -30.0 + 0.5 * j.spacing_m;
        while x < end {
            if x > start - 30.0 {
                let spec = RailDipSpec {
                    shape: j.joint.shape,
                    position_m: (x + start_m).max(0.0),
                    length_m: j.joint.length_m,
                    depth_mm: j.joint.depth_mm,
                    total_angle_mrad: j.joint.total_angle_mrad,
                    rail: j.joint.rail,
                };
                dips.push(spec.build()?);
            }
            x += j.spacing_m;
        }
    }
    let roughness = match &c.rail_roughness {
        Some(r) => {
            let half_length =
                crate::dynamics::vehicle_case::contact_half_length_m(&c.vehicle, c.payload_kg)?;
            let length = len + start_m;
            let key = format!(
                "roughness {r:?} {geometry:?} {} {} {}",
                length.to_bits(),
                c.seed,
                half_length.to_bits()
            );
            Some(shared(key, || {
                crate::dynamics::vehicle_case::rail_roughness(
                    r,
                    geometry.as_ref(),
                    length,
                    c.seed,
                    half_length,
                )
            })?)
        }
        None => None,
    };
    Ok(crate::dynamics::excitation_input::RailInput {
        irregularity: Some(irregularity),
        roughness,
        defects: TrackDefects::new(dips),
    })
}

fn build_wheels(
    c: &Condition,
    radius: f64,
) -> Result<Vec<Box<dyn crate::dynamics::excitation_input::WheelProfile>>, Error> {
    let polygon = WheelPolygon::new(
        radius,
        c.polygon.iter().copied().map(Harmonic::from).collect(),
    );
    let mut out: Vec<Box<dyn crate::dynamics::excitation_input::WheelProfile>> = Vec::new();
    for ws in 1..=4u32 {
        let mut flats: [Vec<WheelFlat>; 2] = Default::default();
        for f in c.flats.iter().filter(|f| f.wheelset == ws) {
            let flat = WheelFlatSpec {
                shape: f.shape,
                length_mm: f.length_mm,
                depth_mm: f.depth_mm,
                first_contact_m: 0.0,
            }
            .build(radius)?;
            match f.side {
                RailSide::Left => flats[0].push(flat),
                RailSide::Right => flats[1].push(flat),
                RailSide::Both => {
                    flats[0].push(flat);
                    flats[1].push(flat);
                }
            }
        }
        let measured = [
            crate::excitation::measured_wheel::WheelSide::Left,
            crate::excitation::measured_wheel::WheelSide::Right,
        ]
        .map(|side| {
            WheelPolygon::new(
                radius,
                c.wheel_harmonics
                    .iter()
                    .filter(|w| w.wheelset == ws && w.side == side)
                    .flat_map(|w| w.harmonics.iter().copied().map(Harmonic::from))
                    .collect(),
            )
        });
        out.push(Box::new(WheelsetProfile {
            polygon: polygon.clone(),
            measured,
            flats,
        }));
    }
    Ok(out)
}

/// Simulate one condition. Pure: the result depends only on `c` and the tool version (the
/// wall time aside). `progress` receives the fraction done.
pub fn simulate_condition(
    c: &Condition,
    progress: impl FnMut(f64),
) -> Result<ConditionResult, Error> {
    use crate::bearing::BearingGeometry;
    let geometry = BearingGeometry::from_spec(&c.bearing);
    let radius = c.vehicle.wheelset.wheel_diameter_m / 2.0;
    let speed = c.speed_m_s();
    let f_inner = BearingGeometry::inner_ring_frequency(speed, radius);
    let omega_i = 2.0 * std::f64::consts::PI * f_inner;
    let cage_ratio = geometry.cage_angular_speed(omega_i) / omega_i;
    let factors =
        LoadFactors::double_row_tapered(geometry.alpha_outer, &LoadFactorConstants::default());
    let laminae = std::sync::Arc::new(LaminaModel::new(&geometry));
    let mut progress = progress;
    let mut attempt = 0;
    let run = loop {
        // The static solve can fail on an unlucky start on the track sample (a wheel lifting
        // off); then the car starts further along the same sample (deterministically).
        let start_m = START_POSITIONS_M[attempt];
        let rail = build_rail(c, start_m)?;
        let wheels = build_wheels(c, radius)?;
        let r = super::execute::run_dynamics(
            c,
            start_m,
            Box::new(rail),
            wheels,
            |names, positions, rate| {
                ConditionObserver::new(
                    names,
                    positions,
                    &geometry,
                    laminae.clone(),
                    c.settle_s,
                    c.window_s,
                    f_inner / rate,
                    factors,
                )
            },
            &mut progress,
        );
        match r {
            Ok(run) => break run,
            Err(Error::Numerical { what, .. })
                if what.contains("static") && attempt + 1 < START_POSITIONS_M.len() =>
            {
                attempt += 1;
            }
            Err(e) => return Err(e),
        }
    };
    let inner_from_model = run.observer.inner_from_model();
    let (bearings, wheels) = run.observer.finish();
    Ok(ConditionResult {
        id: c.id(),
        tool_version: super::TOOL_VERSION.to_string(),
        model_revision: super::MODEL_REVISION,
        window_s: c.window_s,
        window_km: speed * c.window_s / 1000.0,
        inner_revolutions: f_inner * c.window_s,
        cage_to_inner_ratio: cage_ratio,
        time_step_s: run.time_step_s,
        steps: run.steps,
        output_rate_hz: run.output_rate_hz,
        inner_loads_from_model: inner_from_model,
        positions: run.positions,
        bearings,
        wheels,
        numerical_health: run.numerical_health,
        wall_time_s: run.wall_time_s,
    })
}
