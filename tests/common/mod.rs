//! Helpers for tests that run the real binary.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `axlelife` with `args` in the current directory.
pub fn axlelife(args: &[&str]) -> Run {
    axlelife_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Run `axlelife` with `args` in `dir`.
pub fn axlelife_in(dir: &Path, args: &[&str]) -> Run {
    let out: Output = Command::new(env!("CARGO_BIN_EXE_axlelife"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run axlelife");
    let run = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "axlelife panicked on {args:?}:\n{}",
        run.stderr
    );
    run
}

impl Run {
    /// Parse stdout as JSON, asserting exit 0.
    pub fn json(&self) -> serde_json::Value {
        assert_eq!(self.code, 0, "stderr: {}", self.stderr);
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| panic!("{e}: {}", self.stdout))
    }
    /// Assert exit 2 (bad input) and that stderr mentions every fragment.
    pub fn bad_input(&self, fragments: &[&str]) {
        assert_eq!(
            self.code, 2,
            "expected exit 2; stdout {} stderr {}",
            self.stdout, self.stderr
        );
        for f in fragments {
            assert!(
                self.stderr.contains(f),
                "stderr lacks {f:?}:\n{}",
                self.stderr
            );
        }
    }
}

/// Run `axlelife` and return the raw process output (asserting it did not panic).
pub fn output(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_axlelife"))
        .args(args)
        .output()
        .expect("run axlelife");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains("panicked"),
        "axlelife panicked on {args:?}:\n{err}"
    );
    out
}

/// Write `text` to `dir/name` and return the path.
pub fn write_file(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// stderr of a finished process as text.
pub fn stderr_of(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout as JSON, asserting exit 0.
pub fn json_of(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr_of(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// A small test route for the end-to-end tests with the real dynamics (one load state, a
/// 20th-order polygon, tiny windows): `yaml()` writes it. The defaults are `route_run`'s; the
/// other test binaries change what they need.
#[derive(Clone)]
pub struct SmallRoute {
    pub name: &'static str,
    pub seed: u64,
    pub annual_km: f64,
    pub polygon_grid_km: f64,
    /// Growth table (km, amplitude mm) of the 20th-order polygon; `None`: no polygon.
    pub polygon: Option<(Vec<f64>, Vec<f64>)>,
    pub window_s: f64,
    pub settle_s: f64,
    /// `simulation.seeds_per_condition`: 1 by default here (the tool's default is 2), so that
    /// a test's condition count is its polygon states × segments.
    pub seeds: u32,
    /// name, length_km, speed_kmh, spectrum scale
    pub segments: Vec<(&'static str, f64, f64, f64)>,
    /// Rail roughness at this offset from the ISO 3095 limit, dB (absent: none).
    pub roughness_db: Option<f64>,
    /// Curve (radius m, hand) on every segment, no cant.
    pub curve: Option<(f64, &'static str)>,
}

impl Default for SmallRoute {
    fn default() -> Self {
        SmallRoute {
            name: "small",
            seed: 7,
            annual_km: 400_000.0,
            polygon_grid_km: 100_000.0,
            polygon: Some((vec![0.0, 100_000.0], vec![0.005, 0.08])),
            window_s: 0.2,
            settle_s: 0.15,
            seeds: 1,
            segments: vec![("line", 10.0, 250.0, 1.0)],
            roughness_db: None,
            curve: None,
        }
    }
}

impl SmallRoute {
    /// The constant 80 µm polygon of a worn wheel (one polygon state).
    pub fn worn_polygon() -> Option<(Vec<f64>, Vec<f64>)> {
        Some((vec![0.0], vec![0.08]))
    }

    pub fn yaml(&self) -> String {
        let list = |v: &[f64]| {
            let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            format!("[{}]", items.join(", "))
        };
        let mut s = format!(
            "name: {}\nvehicle: crh-paper\nbearing: tbu-130x240x160\ntrack: crts2-slab\nseed: {}\n\
             service: {{annual_km: {}, design_life_km: 2000000}}\n\
             load_states:\n  - {{name: full, payload_kg: 6000, share: 1}}\n\
             wheels:\n  reprofiling_interval_km: 100000\n  polygon_grid_km: {}\n",
            self.name, self.seed, self.annual_km, self.polygon_grid_km
        );
        if let Some((km, mm)) = &self.polygon {
            s.push_str(&format!(
                "  polygon:\n    - {{order: 20, km: {}, amplitude_mm: {}}}\n",
                list(km),
                list(mm)
            ));
        }
        s.push_str(&format!(
            "simulation: {{window_s: {}, settle_s: {}, output_rate_hz: 4000, \
             seeds_per_condition: {}}}\nsegments:\n",
            self.window_s, self.settle_s, self.seeds
        ));
        for (n, l, v, k) in &self.segments {
            s.push_str(&format!(
                "  - name: {n}\n    length_km: {l}\n    speed_kmh: {v}\n{}    irregularity: {{spectrum: cn-hsr-ballastless, scale: {k}{}}}\n",
                self.curve
                    .map(|(r, hand)| format!("    curve_radius_m: {r}\n    curve_hand: {hand}\n"))
                    .unwrap_or_default(),
                self.roughness_db
                    .map(|db| format!(", rail_roughness: {{offset_db: {db}}}"))
                    .unwrap_or_default()
            ));
        }
        s
    }
}
