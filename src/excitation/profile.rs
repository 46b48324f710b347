//! Irregularity profiles on a uniform grid, and [`RailIrregularity`], the per-step lookup the
//! dynamics core calls.
//!
//! # Rails from components (docs/references.md §6)
//! `left_z = vertical − cross_level/2`, `right_z = vertical + cross_level/2`,
//! `left_y = alignment − gauge/2`, `right_y = alignment + gauge/2`; inversely
//! `vertical = (left_z + right_z)/2`, `cross_level = right_z − left_z`, etc.
//! Cross-level is a height difference (mm) over the rail spacing, gauge a lateral difference.
//!
//! Sign convention: the components carry the sign of the source (spectra are symmetric, so a
//! synthesised sample has none); local defects ([`super::defects`]) use *positive = rail surface
//! lower / wheel radius smaller*, i.e. the direction that opens the wheel–rail gap, as Zhai's
//! z-down coordinates do. Lateral: positive towards the right rail.

use super::spectra::Component;
use std::fmt::Write as _;

/// A profile of the four components, mm, sampled at `s0_m + j·dx_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct GridProfile {
    pub s0_m: f64,
    pub dx_m: f64,
    /// vertical, alignment, cross_level, gauge (index = [`Component::index`]), mm.
    pub components: [Vec<f64>; 4],
    /// Which components came from data (false: zero-filled).
    pub present: [bool; 4],
    /// Whether the profile repeats with period `len()·dx_m` (true for FFT synthesis, so the
    /// lookup wraps seamlessly; false for measured data, where lookups clamp at the ends).
    pub periodic: bool,
}

/// Left/right rail vertical (z) and lateral (y) irregularity, mm, from the four components.
#[inline]
pub fn rails_from_components(v: f64, a: f64, c: f64, g: f64) -> [f64; 4] {
    [v - 0.5 * c, v + 0.5 * c, a - 0.5 * g, a + 0.5 * g]
}

/// The four components (vertical, alignment, cross_level, gauge) from left_z, right_z, left_y,
/// right_y.
#[inline]
pub fn components_from_rails(lz: f64, rz: f64, ly: f64, ry: f64) -> [f64; 4] {
    [0.5 * (lz + rz), 0.5 * (ly + ry), rz - lz, ry - ly]
}

/// CSV header of an irregularity file (the `irregularity` command's output, readable by
/// [`super::measured`]).
pub const CSV_COLUMNS: [&str; 9] = [
    "distance_m",
    "vertical_mm",
    "alignment_mm",
    "cross_level_mm",
    "gauge_mm",
    "left_z_mm",
    "right_z_mm",
    "left_y_mm",
    "right_y_mm",
];

/// Fixed-point formatting with `-0.000000` normalised to `0.000000` (output bytes do not depend
/// on the sign of a rounded zero).
pub fn fmt_fixed(out: &mut String, x: f64, decimals: usize) {
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].starts_with('-') && out[start + 1..].bytes().all(|b| b == b'0' || b == b'.') {
        out.remove(start);
    }
}

impl GridProfile {
    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.components[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn component(&self, c: Component) -> &[f64] {
        &self.components[c.index()]
    }

    /// Distance of grid point `j`, m.
    pub fn distance(&self, j: usize) -> f64 {
        self.s0_m + j as f64 * self.dx_m
    }

    /// The first `rows` points as CSV with [`CSV_COLUMNS`]; values in mm with 6 decimals (1 nm),
    /// distances with 6 decimals. Rounding to 1 nm also keeps the bytes identical across
    /// machines whose libm differ in the last bit of a twiddle factor.
    pub fn to_csv(&self, rows: usize) -> String {
        let rows = rows.min(self.len());
        let mut out = String::with_capacity(rows * 110 + 120);
        out.push_str(&CSV_COLUMNS.join(","));
        out.push('\n');
        for j in 0..rows {
            let v = [
                self.components[0][j],
                self.components[1][j],
                self.components[2][j],
                self.components[3][j],
            ];
            let r = rails_from_components(v[0], v[1], v[2], v[3]);
            fmt_fixed(&mut out, self.distance(j), 6);
            for x in v.iter().chain(r.iter()) {
                out.push(',');
                fmt_fixed(&mut out, *x, 6);
            }
            out.push('\n');
        }
        out
    }

    /// The lookup structure for the dynamics core (converts mm → m once).
    pub fn to_rail_irregularity(&self) -> RailIrregularity {
        let n = self.len();
        let mut data = Vec::with_capacity(n + 1);
        for j in 0..n {
            let r = rails_from_components(
                self.components[0][j],
                self.components[1][j],
                self.components[2][j],
                self.components[3][j],
            );
            data.push(r.map(|x| x * 1e-3));
        }
        // One guard point so that interpolation never needs a bounds branch on j+1: the first
        // point again for a periodic profile, the last one repeated otherwise.
        let guard = if self.periodic { data[0] } else { data[n - 1] };
        data.push(guard);
        RailIrregularity {
            s0_m: self.s0_m,
            dx_m: self.dx_m,
            inv_dx: 1.0 / self.dx_m,
            n,
            periodic: self.periodic,
            data,
        }
    }
}

/// Left/right rail irregularity at one distance, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailPoint {
    pub left_z_m: f64,
    pub right_z_m: f64,
    pub left_y_m: f64,
    pub right_y_m: f64,
}

/// Rail irregularity on a uniform grid with O(1), allocation-free linear interpolation.
///
/// Outside the grid a periodic profile wraps (an FFT sample is exactly periodic, so the wrap is
/// seamless) and a measured one holds its end values.
#[derive(Debug, Clone, PartialEq)]
pub struct RailIrregularity {
    s0_m: f64,
    dx_m: f64,
    inv_dx: f64,
    n: usize,
    periodic: bool,
    /// left_z, right_z, left_y, right_y in m, interleaved per point (one cache line per lookup),
    /// `n + 1` entries (one guard point).
    data: Vec<[f64; 4]>,
}

impl RailIrregularity {
    /// Bytes of its samples.
    pub fn bytes(&self) -> usize {
        self.data.len() * std::mem::size_of::<[f64; 4]>()
    }

    /// A flat track (all zero) — for runs without irregularity.
    pub fn flat() -> Self {
        RailIrregularity {
            s0_m: 0.0,
            dx_m: 1.0,
            inv_dx: 1.0,
            n: 1,
            periodic: true,
            data: vec![[0.0; 4]; 2],
        }
    }

    pub fn dx_m(&self) -> f64 {
        self.dx_m
    }

    pub fn start_m(&self) -> f64 {
        self.s0_m
    }

    /// Length covered by the grid (the period for a periodic profile), m.
    pub fn length_m(&self) -> f64 {
        if self.periodic {
            self.n as f64 * self.dx_m
        } else {
            (self.n - 1) as f64 * self.dx_m
        }
    }

    /// Irregularity of both rails at distance `s_m`, linearly interpolated. O(1), no allocation.
    #[inline]
    pub fn at(&self, s_m: f64) -> RailPoint {
        let mut u = (s_m - self.s0_m) * self.inv_dx;
        let (j, t) = if self.periodic {
            let nf = self.n as f64;
            // Inside the first period already (the usual case), rem_euclid is the identity:
            // skip its libm fmod.
            if !(0.0..nf).contains(&u) {
                u = u.rem_euclid(nf);
            }
            let j = (u as usize).min(self.n - 1);
            (j, u - j as f64)
        } else if u <= 0.0 {
            (0, 0.0)
        } else if u >= (self.n - 1) as f64 {
            (self.n - 1, 0.0)
        } else {
            let j = u as usize;
            (j, u - j as f64)
        };
        let a = &self.data[j];
        let b = &self.data[j + 1];
        RailPoint {
            left_z_m: a[0] + t * (b[0] - a[0]),
            right_z_m: a[1] + t * (b[1] - a[1]),
            left_y_m: a[2] + t * (b[2] - a[2]),
            right_y_m: a[3] + t * (b[3] - a[3]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(periodic: bool) -> GridProfile {
        GridProfile {
            s0_m: 10.0,
            dx_m: 0.5,
            components: [
                vec![1.0, 2.0, 3.0, 4.0],
                vec![0.0, 0.0, 1.0, 0.0],
                vec![2.0, 0.0, 0.0, 0.0],
                vec![0.0, 4.0, 0.0, 0.0],
            ],
            present: [true; 4],
            periodic,
        }
    }

    #[test]
    fn rails_round_trip() {
        let r = rails_from_components(1.0, 2.0, 0.5, -0.25);
        assert_eq!(r, [0.75, 1.25, 2.125, 1.875]);
        assert_eq!(
            components_from_rails(r[0], r[1], r[2], r[3]),
            [1.0, 2.0, 0.5, -0.25]
        );
    }

    #[test]
    fn interpolation_clamp_and_wrap() {
        let r = profile(false).to_rail_irregularity();
        // s = 10.25 is halfway between points 0 and 1: vertical 1.5 mm, cross 1 mm, gauge 2 mm.
        let p = r.at(10.25);
        assert!((p.left_z_m - (1.5 - 0.5) * 1e-3).abs() < 1e-15);
        assert!((p.right_z_m - (1.5 + 0.5) * 1e-3).abs() < 1e-15);
        assert!((p.left_y_m + 1e-3).abs() < 1e-15 && (p.right_y_m - 1e-3).abs() < 1e-15);
        // Clamped ends.
        assert_eq!(r.at(0.0).left_z_m, 0.0);
        assert!((r.at(100.0).left_z_m - 4e-3).abs() < 1e-15);
        assert_eq!(r.length_m(), 1.5);
        // Periodic: period 4 × 0.5 = 2 m; s = 11.75 is between the last point and the first.
        let r = profile(true).to_rail_irregularity();
        let p = r.at(11.75);
        assert!(
            (p.left_z_m - 0.5 * (4.0 + 0.0) * 1e-3).abs() < 1e-15,
            "{p:?}"
        );
        let q = r.at(11.75 - 2.0 * 7.0);
        assert!((q.left_z_m - p.left_z_m).abs() < 1e-15);
        assert_eq!(RailIrregularity::flat().at(123.4), RailPoint::default());
    }

    #[test]
    fn csv_has_columns_and_no_negative_zero() {
        let mut p = profile(false);
        p.components[1][0] = -1e-9;
        let csv = p.to_csv(2);
        let mut lines = csv.lines();
        assert_eq!(lines.next().unwrap(), CSV_COLUMNS.join(","));
        assert_eq!(
            lines.next().unwrap(),
            "10.000000,1.000000,0.000000,2.000000,0.000000,0.000000,2.000000,0.000000,0.000000"
        );
        assert_eq!(lines.count(), 1);
    }
}
