use crate::config::{self, track::TrackSpec};
use crate::dynamics::receptance::RailPosition;
use crate::dynamics::track::{TrackOptions, VerticalTrack};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Position {
    MidSpan,
    OverSupport,
}

#[derive(Debug, Args)]
pub struct TrackReceptanceArgs {
    /// Built-in track name or path to a track YAML file.
    #[arg(long, default_value = "crts2-slab")]
    pub track: String,
    /// Where on the rail the force is applied and the displacement measured.
    #[arg(long, value_enum, default_value = "mid-span")]
    pub position: Position,
    /// Output file (CSV) for the curve (frequency_hz, receptance_m_per_n, phase_deg), 10 Hz to
    /// 3 kHz. With --format or --json the characteristic values are printed.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub output: super::output_format::FormatArgs,
}

#[derive(Serialize)]
struct Output {
    track: String,
    position: &'static str,
    static_receptance_m_per_n: f64,
    pinned_pinned_hz: f64,
    pinned_pinned_theory_hz: f64,
    rail_on_pad_resonance_hz: f64,
    rail_on_pad_theory_hz: f64,
    pad_damping_ratio: f64,
    modes: usize,
    window_m: f64,
}

/// Window for receptances: 60 spans, modes to 6 kHz (twice the curve's top frequency, so that
/// modal truncation does not distort it).
const SUPPORTS: usize = 60;
const F_MAX_MODES_HZ: f64 = 6000.0;

pub fn run(a: TrackReceptanceArgs) -> crate::Result<u8> {
    if a.out.is_none() && !a.output.given() {
        return Err(crate::InputError::new(
            "nothing to do: give --out FILE.csv and/or --format text|json|markdown (or --json)",
        )
        .field("--out")
        .into());
    }
    if let Some(out) = &a.out {
        crate::report_io::check_output_file(out, "--out")?;
    }
    let spec = config::load::<TrackSpec>("track", &a.track)?.value;
    let t = VerticalTrack::new(
        &spec,
        &TrackOptions {
            supports: SUPPORTS,
            f_max_hz: F_MAX_MODES_HZ,
        },
    );
    let pos = match a.position {
        Position::MidSpan => RailPosition::MidSpan,
        Position::OverSupport => RailPosition::OverSupport,
    };
    if let Some(out) = &a.out {
        // 400 log-spaced points from 10 Hz to 3 kHz.
        let n = 400;
        let freqs: Vec<f64> = (0..n)
            .map(|i| 10.0 * 300f64.powf(i as f64 / (n - 1) as f64))
            .collect();
        let curve = t.receptance_curve(t.central_position(pos), &freqs);
        let mut csv = String::from("frequency_hz,receptance_m_per_n,phase_deg\n");
        for p in curve {
            let _ = writeln!(csv, "{},{:e},{}", p.frequency_hz, p.magnitude, p.phase_deg);
        }
        crate::report_io::write_atomic(out, csv.as_bytes())?;
    }
    if a.output.given() {
        let c = t.characteristics();
        let o = Output {
            track: spec.name.clone(),
            position: match a.position {
                Position::MidSpan => "mid-span",
                Position::OverSupport => "over-support",
            },
            static_receptance_m_per_n: c.static_receptance_m_per_n,
            pinned_pinned_hz: c.pinned_pinned_hz,
            pinned_pinned_theory_hz: c.pinned_pinned_theory_hz,
            rail_on_pad_resonance_hz: c.rail_on_pad_resonance_hz,
            rail_on_pad_theory_hz: c.rail_on_pad_theory_hz,
            pad_damping_ratio: c.pad_damping_ratio,
            modes: t.modes(),
            window_m: t.length(),
        };
        super::output_format::emit(a.output.get(), "Track receptance", &o, || {
            use super::output_format::human;
            println!(
                "track {} ({}): static receptance {} m/N; pinned-pinned {} Hz (theory {} Hz); \
                 rail on pad {} Hz (theory {} Hz), pad damping ratio {}; {} modes on {} m",
                o.track,
                o.position,
                human(o.static_receptance_m_per_n),
                human(o.pinned_pinned_hz),
                human(o.pinned_pinned_theory_hz),
                human(o.rail_on_pad_resonance_hz),
                human(o.rail_on_pad_theory_hz),
                human(o.pad_damping_ratio),
                o.modes,
                human(o.window_m)
            );
        })?;
    }
    if let Some(out) = &a.out {
        if !a.output.given() {
            println!("wrote {}", out.display());
        }
    }
    Ok(super::EXIT_OK)
}
