//! `axlelife wheel FILE [--json | --format text|json|markdown] [--plot FILE.svg]`: the order
//! spectrum of measured wheel out-of-roundness (dB re 1 µm per order), per wheel and measuring
//! track, with the harmonics in the model's polygon convention. Exit 0, or 2 on a bad file
//! (file:line:column, field, value, what is allowed).

use crate::excitation::measured_wheel::{self as mw, MeasuredWheels, OrderComponent};
use crate::report::plot;
use crate::rules::Format;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct WheelArgs {
    /// Measured wheel CSV (long layout `wheel,[track,]angle_deg|arc_mm,deviation_um|deviation_mm`
    /// or wide layout `angle_deg|arc_mm,wheel1_left_um,…`; see docs/measured-wheels-and-baselines.md).
    pub file: PathBuf,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
    /// Wheel diameter, mm, when the file has no `# @wheel_diameter_mm:` (needed for positions in
    /// mm of arc; gives the wavelengths). A different value from the file's directive is refused.
    #[arg(long)]
    pub wheel_diameter_mm: Option<f64>,
    /// Highest order of the spectrum (default and upper bound: ⌊(samples − 1)/2⌋, at most 200).
    #[arg(long)]
    pub max_order: Option<u32>,
    /// Also write the order spectrum of every wheel as an SVG plot to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `axlelife wheel --json` output.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct WheelSpectrumReport {
    pub kind: &'static str,
    pub schema_version: u32,
    pub file: String,
    pub sha256: String,
    pub layout: &'static str,
    pub position_unit: mw::PositionUnit,
    pub deviation_unit: String,
    pub wheel_diameter_mm: Option<f64>,
    pub km_since_reprofiling: Option<f64>,
    pub conventions: Conventions,
    pub wheels: Vec<WheelOut>,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Conventions {
    pub deviation: &'static str,
    pub phase: &'static str,
    pub polygon_phase: &'static str,
    pub level: &'static str,
    pub dynamics: String,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct WheelOut {
    pub wheel: String,
    pub wheelset: u32,
    pub side: mw::WheelSide,
    /// Orders of the spectrum (the mean of the tracks' coefficients).
    pub max_order: u32,
    pub dominant_order: Option<OrderOut>,
    pub tracks: Vec<TrackOut>,
    pub orders: Vec<OrderOut>,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct TrackOut {
    /// Track label (empty: the file has no `track` column).
    pub track: String,
    pub first_line: usize,
    pub samples: usize,
    pub uniform: bool,
    /// A last sample at 360° repeated the first and was dropped: its difference, µm.
    pub closure_um: Option<f64>,
    /// Mean deviation (removed before the spectrum), µm.
    pub mean_um: f64,
    pub rms_um: f64,
    pub peak_to_peak_um: f64,
    pub dominant_order: Option<OrderOut>,
    pub orders: Vec<OrderOut>,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct OrderOut {
    pub order: u32,
    /// π·D / order, mm (absent without a diameter).
    pub wavelength_mm: Option<f64>,
    pub amplitude_um: f64,
    /// φ of `deviation = A sin(order·θ + φ)`, degrees.
    pub phase_deg: f64,
    /// β0 of the model's `Δr = A sin(order·β + β0)` (Δr positive = smaller radius): φ + 180°.
    pub polygon_phase_deg: f64,
    /// 20 log10((A/√2)/1 µm); absent below −103 dB.
    pub level_db: Option<f64>,
}

fn order_out(c: &OrderComponent, diameter_mm: Option<f64>) -> OrderOut {
    let phase = c.phase_rad().to_degrees();
    OrderOut {
        order: c.order,
        wavelength_mm: diameter_mm.map(|d| std::f64::consts::PI * d / c.order as f64),
        amplitude_um: c.amplitude_mm() * 1e3,
        phase_deg: phase,
        polygon_phase_deg: mw::polygon_phase_deg(c.phase_rad()),
        level_db: c.level_db(),
    }
}

fn dominant(orders: &[OrderOut]) -> Option<OrderOut> {
    orders
        .iter()
        .filter(|o| o.amplitude_um > 0.0)
        .fold(None::<&OrderOut>, |best, o| match best {
            Some(b) if b.amplitude_um >= o.amplitude_um => Some(b),
            _ => Some(o),
        })
        .cloned()
}

/// The spectrum report of a read file; `max_order` caps every wheel's orders.
pub fn spectrum_report(m: &MeasuredWheels, max_order: Option<u32>) -> WheelSpectrumReport {
    let d = m.wheel_diameter_mm;
    let cap = max_order.unwrap_or(mw::MAX_SPECTRUM_ORDER);
    let wheels = m
        .wheels
        .iter()
        .map(|w| {
            let k = w.max_order(cap);
            // Each track's spectrum once: the wheel's is their mean.
            let spectra: Vec<(f64, Vec<OrderComponent>)> =
                w.tracks.iter().map(|t| t.spectrum(k)).collect();
            let tracks = w
                .tracks
                .iter()
                .zip(&spectra)
                .map(|(t, (mean, s))| {
                    let mean = *mean;
                    let (rms, pp) = t.rms_and_peak_to_peak_mm();
                    let orders: Vec<OrderOut> = s.iter().map(|c| order_out(c, d)).collect();
                    TrackOut {
                        track: t.label.clone(),
                        first_line: t.first_line,
                        samples: t.samples(),
                        uniform: t.uniform(),
                        closure_um: t.closure_mm.map(|c| c * 1e3),
                        mean_um: mean * 1e3,
                        rms_um: rms * 1e3,
                        peak_to_peak_um: pp * 1e3,
                        dominant_order: dominant(&orders),
                        orders,
                    }
                })
                .collect();
            let per_track: Vec<Vec<OrderComponent>> = spectra.into_iter().map(|(_, s)| s).collect();
            let orders: Vec<OrderOut> = mw::mean_spectrum(&per_track, k)
                .iter()
                .map(|c| order_out(c, d))
                .collect();
            WheelOut {
                wheel: w.position.id(),
                wheelset: w.position.wheelset,
                side: w.position.side,
                max_order: k,
                dominant_order: dominant(&orders),
                tracks,
                orders,
            }
        })
        .collect();
    WheelSpectrumReport {
        kind: "axlelife-wheel-spectrum",
        schema_version: 1,
        file: m.path.display().to_string(),
        sha256: m.sha256.clone(),
        layout: m.layout,
        position_unit: m.position_unit,
        deviation_unit: m.deviation_unit.clone(),
        wheel_diameter_mm: d,
        km_since_reprofiling: m.km_since_reprofiling,
        conventions: Conventions {
            deviation: "measured radius minus the reference radius, positive = larger radius; \
                        its mean over the revolution is removed",
            phase: "phase_deg: φ of deviation = Σ A sin(order·θ + φ), θ the position from the \
                    file's zero in the direction in which the tread meets the rail",
            polygon_phase: "polygon_phase_deg: β0 of the model's Δr = Σ A sin(order·β + β0), \
                            Δr positive = smaller radius (route `wheels.polygon` convention) = φ + 180°",
            level: "level_db = 20 log10((A/√2) / 1 µm): dB re 1 µm of the order's RMS",
            dynamics: format!(
                "a route with these wheels uses each wheel's orders 1..{} (several tracks \
                 averaged)",
                mw::DYNAMICS_MAX_ORDER
            ),
        },
        wheels,
    }
}

fn f(x: f64, digits: usize) -> String {
    format!("{x:.digits$}")
}

fn db(x: Option<f64>) -> String {
    x.map_or("—".into(), |v| crate::render::number::fixed(v, 1))
}

/// The strongest orders, by amplitude (ties: lower order first), at most `n`.
fn strongest(orders: &[OrderOut], n: usize) -> Vec<&OrderOut> {
    let mut v: Vec<&OrderOut> = orders.iter().collect();
    v.sort_by(|a, b| {
        b.amplitude_um
            .total_cmp(&a.amplitude_um)
            .then(a.order.cmp(&b.order))
    });
    v.truncate(n);
    v
}

const SHOWN: usize = 10;

pub fn text(r: &WheelSpectrumReport) -> String {
    let mut s = format!(
        "{}: {} wheel(s), {} layout, positions {}, deviations in {}{}\n",
        r.file,
        r.wheels.len(),
        r.layout,
        match r.position_unit {
            mw::PositionUnit::AngleDeg => "in degrees",
            mw::PositionUnit::ArcMm => "in mm of arc",
        },
        r.deviation_unit.replace("um", "µm"),
        r.wheel_diameter_mm
            .map(|d| format!(", wheel diameter {d} mm"))
            .unwrap_or_default()
    );
    if let Some(k) = r.km_since_reprofiling {
        s.push_str(&format!("measured {k} km after reprofiling\n"));
    }
    for w in &r.wheels {
        s.push('\n');
        for t in &w.tracks {
            s.push_str(&format!(
                "{}{}: {} samples{}, RMS {} µm, peak to peak {} µm{}\n",
                w.wheel,
                if t.track.is_empty() {
                    String::new()
                } else {
                    format!(" track {}", t.track)
                },
                t.samples,
                if t.uniform { "" } else { " (non-uniform)" },
                f(t.rms_um, 2),
                f(t.peak_to_peak_um, 2),
                t.dominant_order
                    .as_ref()
                    .map(|o| format!(
                        ", dominant order {} ({} µm, {} dB)",
                        o.order,
                        f(o.amplitude_um, 2),
                        db(o.level_db)
                    ))
                    .unwrap_or_default()
            ));
        }
        s.push_str(&format!(
            "  strongest orders of {} (of 1..{}){}:\n",
            w.wheel,
            w.max_order,
            if w.tracks.len() > 1 {
                ", tracks averaged"
            } else {
                ""
            }
        ));
        s.push_str(&format!(
            "  {:>5} {:>13} {:>13} {:>9} {:>13} {:>8}\n",
            "order", "wavelength mm", "amplitude µm", "phase °", "polygon β0 °", "dB re 1µm"
        ));
        for o in strongest(&w.orders, SHOWN) {
            s.push_str(&format!(
                "  {:>5} {:>13} {:>13} {:>9} {:>13} {:>8}\n",
                o.order,
                o.wavelength_mm.map_or("—".into(), |x| f(x, 1)),
                f(o.amplitude_um, 3),
                f(o.phase_deg, 1),
                f(o.polygon_phase_deg, 1),
                db(o.level_db)
            ));
        }
    }
    s.push_str("\n--json lists every order of every wheel and track.\n");
    s
}

pub fn markdown(r: &WheelSpectrumReport) -> String {
    let mut s = format!("## Wheel out-of-roundness: `{}`\n\n", r.file);
    s.push_str("| wheel | track | samples | RMS µm | peak to peak µm | dominant order | its amplitude µm | its level dB re 1 µm |\n");
    s.push_str("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for w in &r.wheels {
        for t in &w.tracks {
            let d = t.dominant_order.as_ref();
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                w.wheel,
                if t.track.is_empty() { "—" } else { &t.track },
                t.samples,
                f(t.rms_um, 2),
                f(t.peak_to_peak_um, 2),
                d.map_or("—".into(), |o| o.order.to_string()),
                d.map_or("—".into(), |o| f(o.amplitude_um, 2)),
                db(d.and_then(|o| o.level_db)),
            ));
        }
    }
    for w in &r.wheels {
        s.push_str(&format!(
            "\n### {} — strongest orders\n\n| order | wavelength mm | amplitude µm | phase ° | polygon β0 ° | dB re 1 µm |\n|---:|---:|---:|---:|---:|---:|\n",
            w.wheel
        ));
        for o in strongest(&w.orders, SHOWN) {
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                o.order,
                o.wavelength_mm.map_or("—".into(), |x| f(x, 1)),
                f(o.amplitude_um, 3),
                f(o.phase_deg, 1),
                f(o.polygon_phase_deg, 1),
                db(o.level_db)
            ));
        }
    }
    s
}

/// The order spectra of every wheel as an SVG line plot (level against order).
pub fn plot_svg(r: &WheelSpectrumReport) -> String {
    let lines: Vec<plot::Line> = r
        .wheels
        .iter()
        .enumerate()
        .map(|(i, w)| {
            plot::Line::new(
                w.wheel.clone(),
                w.orders
                    .iter()
                    .filter_map(|o| o.level_db.map(|l| (o.order as f64, l)))
                    .collect(),
                i,
            )
            .mark(plot::Mark::Circle)
        })
        .collect();
    plot::line_plot(
        "Wheel out-of-roundness: order spectrum",
        &plot::Axis::linear("order (waves per revolution)"),
        &plot::Axis::linear("level, dB re 1 µm"),
        &lines,
        &[],
    )
    .svg
}

/// `--wheel-diameter-mm` is for files without `@wheel_diameter_mm`: one that differs from the
/// file's directive is refused (exit 2) rather than ignored, since either the flag or the file
/// is wrong and the wavelengths (and arc positions) depend on which.
fn check_diameter_flag(m: &MeasuredWheels, flag: Option<f64>) -> crate::Result<()> {
    let (Some(d), Some(line), Some(file)) = (flag, m.diameter_directive_line, m.wheel_diameter_mm)
    else {
        return Ok(());
    };
    if d == file {
        return Ok(());
    }
    Err(crate::InputError::new(format!(
        "conflicts with the file's `@wheel_diameter_mm: {file}` ({}:{line}); the flag is for \
         files without the directive: drop it or correct the file",
        m.path.display()
    ))
    .field("--wheel-diameter-mm")
    .value(d)
    .into())
}

/// `wheel`'s computation without its output (the Python package calls it too): the options
/// checked (`--wheel-diameter-mm` in range and agreeing with the file, `--max-order` in range),
/// the file read and its order spectrum.
pub fn spectrum(
    file: &std::path::Path,
    wheel_diameter_mm: Option<f64>,
    max_order: Option<u32>,
) -> crate::Result<WheelSpectrumReport> {
    if let Some(d) = wheel_diameter_mm {
        let (lo, hi) = mw::DIAMETER_RANGE_MM;
        if !(d.is_finite() && (lo..=hi).contains(&d)) {
            return Err(
                crate::InputError::new(format!("must be in [{lo}, {hi}] mm"))
                    .field("--wheel-diameter-mm")
                    .value(d)
                    .into(),
            );
        }
    }
    if let Some(k) = max_order {
        if !(1..=mw::MAX_SPECTRUM_ORDER).contains(&k) {
            return Err(crate::InputError::new(format!(
                "must be in [1, {}]",
                mw::MAX_SPECTRUM_ORDER
            ))
            .field("--max-order")
            .value(k)
            .into());
        }
    }
    let m = mw::read(file, wheel_diameter_mm)?;
    check_diameter_flag(&m, wheel_diameter_mm)?;
    Ok(spectrum_report(&m, max_order))
}

pub fn run(a: WheelArgs) -> crate::Result<u8> {
    if let Some(p) = &a.plot {
        crate::report_io::check_output_file(p, "--plot")?;
        crate::report_io::check_not_an_input(p, "--plot", &[&a.file])?;
    }
    let r = spectrum(&a.file, a.wheel_diameter_mm, a.max_order)?;
    if let Some(p) = &a.plot {
        crate::report_io::write_atomic(p, plot_svg(&r).as_bytes())?;
    }
    let format = Format::from(a.output.get());
    match format {
        Format::Json => super::print_json(&r)?,
        Format::Text => print!("{}", text(&r)),
        Format::Markdown => print!("{}", markdown(&r)),
    }
    if let Some(p) = &a.plot {
        if format == Format::Text {
            println!("wrote {}", p.display());
        }
    }
    Ok(super::EXIT_OK)
}
