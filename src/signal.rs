//! Spectral lines of a sampled signal: amplitude spectrum by FFT (rustfft) with a Hann window,
//! and the strongest lines with their frequencies refined by parabolic interpolation of the log
//! magnitude (accurate to a small fraction of a bin for a Hann-windowed sinusoid).

use rustfft::{num_complex::Complex, FftPlanner};

/// One spectral line.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Line {
    pub frequency_hz: f64,
    /// Amplitude of the sinusoid (same unit as the signal), corrected for the window's gain.
    pub amplitude: f64,
}

/// One-sided amplitude spectrum of `x` (mean removed, Hann window), bins k·rate/n for k = 0..n/2.
pub fn amplitude_spectrum(x: &[f64], rate_hz: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n < 4 {
        return (Vec::new(), Vec::new());
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let gain: f64 = w.iter().sum::<f64>() / n as f64; // 0.5 for Hann
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&w)
        .map(|(v, wi)| Complex::new((v - mean) * wi, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let half = n / 2;
    let freqs = (0..=half).map(|k| k as f64 * rate_hz / n as f64).collect();
    let amps = (0..=half)
        .map(|k| {
            let scale = if k == 0 || (n.is_multiple_of(2) && k == half) {
                1.0
            } else {
                2.0
            };
            scale * buf[k].norm() / (n as f64 * gain)
        })
        .collect();
    (freqs, amps)
}

/// The `count` strongest local maxima of the amplitude spectrum within [lo, hi] Hz, strongest
/// first, at least `min_separation_hz` apart.
pub fn strongest_lines(
    x: &[f64],
    rate_hz: f64,
    lo: f64,
    hi: f64,
    count: usize,
    min_separation_hz: f64,
) -> Vec<Line> {
    let (f, a) = amplitude_spectrum(x, rate_hz);
    if a.len() < 3 {
        return Vec::new();
    }
    let df = f[1] - f[0];
    let mut peaks: Vec<Line> = Vec::new();
    for k in 1..a.len() - 1 {
        if f[k] < lo || f[k] > hi || !(a[k] > a[k - 1] && a[k] >= a[k + 1]) || a[k] <= 0.0 {
            continue;
        }
        // Parabola through the log magnitudes of the three bins around the peak.
        let (l, c, r) = (
            a[k - 1].max(1e-300).ln(),
            a[k].ln(),
            a[k + 1].max(1e-300).ln(),
        );
        let denom = l - 2.0 * c + r;
        let p = if denom.abs() > 0.0 {
            0.5 * (l - r) / denom
        } else {
            0.0
        };
        let amp = (c - 0.25 * (l - r) * p).exp();
        peaks.push(Line {
            frequency_hz: f[k] + p * df,
            amplitude: amp,
        });
    }
    peaks.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
    let mut out: Vec<Line> = Vec::new();
    for p in peaks {
        if out
            .iter()
            .all(|q| (q.frequency_hz - p.frequency_hz).abs() >= min_separation_hz)
        {
            out.push(p);
            if out.len() == count {
                break;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_two_sines_with_sub_bin_accuracy() {
        let rate = 10_000.0;
        let n = 3000; // 0.3 s: 3.33 Hz bins
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / rate;
                5.0 + 2.0 * (2.0 * std::f64::consts::PI * 480.0 * t).sin()
                    + 0.5 * (2.0 * std::f64::consts::PI * 106.8 * t + 0.3).sin()
            })
            .collect();
        let lines = strongest_lines(&x, rate, 10.0, 2000.0, 2, 5.0);
        assert_eq!(lines.len(), 2);
        // A Hann-windowed sinusoid's log-parabola peak is within a few % of a bin (3.3 Hz) of the
        // true frequency; 0.3 Hz bounds it; amplitudes within 2 % (scalloping after correction).
        assert!((lines[0].frequency_hz - 480.0).abs() < 0.3, "{lines:?}");
        assert!((lines[0].amplitude - 2.0).abs() < 0.04, "{lines:?}");
        assert!((lines[1].frequency_hz - 106.8).abs() < 0.3, "{lines:?}");
        assert!((lines[1].amplitude - 0.5).abs() < 0.01, "{lines:?}");
    }
}

/// RMS of the fluctuation of `x` (mean removed) in each frequency band [lo, hi) Hz, from the
/// unwindowed periodogram: by Parseval the squares of all bands from 0 to the Nyquist frequency
/// add up to the variance exactly (the Nyquist bin is counted in the last band that reaches it).
pub fn band_rms(x: &[f64], rate_hz: f64, bands: &[(f64, f64)]) -> Vec<f64> {
    let n = x.len();
    if n < 4 {
        return vec![0.0; bands.len()];
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let nn = (n as f64) * (n as f64);
    let nyquist = 0.5 * rate_hz;
    bands
        .iter()
        .map(|&(lo, hi)| {
            let mut p = 0.0;
            for (k, c) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
                let f = k as f64 * rate_hz / n as f64;
                let last = n.is_multiple_of(2) && k == n / 2;
                let inside = f >= lo && (f < hi || (last && hi >= nyquist));
                if inside {
                    // One-sided power: both ±k bins, except the unpaired Nyquist bin.
                    p += if last { 1.0 } else { 2.0 } * c.norm_sqr() / nn;
                }
            }
            p.sqrt()
        })
        .collect()
}

#[cfg(test)]
mod band_tests {
    use super::*;

    #[test]
    fn band_rms_splits_the_variance_of_two_sines() {
        // 30 Hz amplitude 2 and 900 Hz amplitude 1 at 5 kHz, whole periods: RMS √2 and 1/√2 in
        // their bands, nothing between; the bands' squares add to the variance (Parseval).
        let rate = 5000.0;
        let x: Vec<f64> = (0..5000)
            .map(|i| {
                let t = i as f64 / rate;
                7.0 + 2.0 * (2.0 * std::f64::consts::PI * 30.0 * t).sin()
                    + (2.0 * std::f64::consts::PI * 900.0 * t).cos()
            })
            .collect();
        let b = band_rms(&x, rate, &[(0.0, 100.0), (100.0, 800.0), (800.0, 2500.0)]);
        assert!((b[0] - 2f64.sqrt()).abs() < 1e-9, "{b:?}");
        assert!(b[1] < 1e-9, "{b:?}");
        assert!((b[2] - 0.5f64.sqrt()).abs() < 1e-9, "{b:?}");
    }
}
