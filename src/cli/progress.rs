//! Progress of the commands that simulate (`run`, `plan`, `run-conditions`, `simulate`) on stderr:
//! an `indicatif` bar on a terminal (steady tick, as wide as the terminal), plain timestamped
//! log lines when stderr is not a terminal (a CI log: one line per finished condition, at most
//! every 5 s, and a heartbeat every 60 s while none finishes), nothing with `--quiet`.
//!
//! The ETA is steady: the predicted total time elapsed / fraction done (by simulated time) is
//! smoothed exponentially, and no ETA is shown before 2 % of the work or 5 s.

use crate::route::execute::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Terminal,
    Log,
    Quiet,
}

impl Mode {
    /// Terminal when stderr is one, plain log lines otherwise; `quiet` silences both.
    pub fn detect(quiet: bool) -> Mode {
        if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Terminal
        } else {
            Mode::Log
        }
    }
}

/// Smoothing of the predicted total time (weight of a new estimate).
const ALPHA: f64 = 0.2;

/// Steady ETA from (elapsed, fraction done) samples.
#[derive(Debug, Clone, Default)]
pub struct Eta {
    total_s: Option<f64>,
}

impl Eta {
    /// Feed a sample; returns the remaining seconds once there is enough evidence.
    pub fn update(&mut self, elapsed_s: f64, fraction: f64) -> Option<f64> {
        if fraction >= 1.0 {
            return Some(0.0);
        }
        if fraction < 0.02 || elapsed_s < 5.0 {
            return None;
        }
        let predicted = elapsed_s / fraction;
        let t = match self.total_s {
            None => predicted,
            Some(t) => t + ALPHA * (predicted - t),
        };
        self.total_s = Some(t);
        Some((t - elapsed_s).max(0.0))
    }
}

/// `117 s`, `20 min`, `2.5 h`.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// UTC time of day and date, `2026-12-16T20:15:03Z`.
pub fn utc_timestamp(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

struct State {
    eta: Eta,
    last_line: f64,
    last_done: usize,
    remaining: Option<f64>,
}

/// Progress of one batch of conditions, or of one simulation ([`Reporter::single`]).
pub struct Reporter {
    mode: Mode,
    what: &'static str,
    /// For one simulation: what is simulated (`simulating paper-combined`).
    label: String,
    start: Instant,
    bar: Option<ProgressBar>,
    state: Mutex<State>,
}

impl Reporter {
    /// `what` names the unit in the log lines (`condition`).
    pub fn new(mode: Mode, what: &'static str) -> Reporter {
        let bar = (mode == Mode::Terminal).then(|| {
            let b = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} {elapsed:>4} [{wide_bar}] {percent:>3} % {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b.enable_steady_tick(Duration::from_millis(250));
            b.set_message("setting up");
            b
        });
        Reporter {
            mode,
            what,
            label: String::new(),
            start: Instant::now(),
            bar,
            state: Mutex::new(State {
                eta: Eta::default(),
                last_line: f64::NEG_INFINITY,
                last_done: 0,
                remaining: None,
            }),
        }
    }

    /// Progress of one simulation (`simulate`), fed with the fraction of the simulated time
    /// through [`Reporter::fraction`]; log lines every 10 s.
    pub fn single(mode: Mode, label: String) -> Reporter {
        let r = Reporter::new(mode, "simulation");
        if let Some(b) = &r.bar {
            b.set_message(label.clone());
        }
        // The first log line after 10 s: a short run stays silent.
        r.state.lock().expect("progress lock").last_line = 0.0;
        Reporter { label, ..r }
    }

    /// One simulation's fraction done (0..=1). Cheap enough to call at every progress tick of
    /// the integrator: a lock and a clock read.
    pub fn fraction(&self, fraction: f64) {
        if self.mode == Mode::Quiet {
            return;
        }
        let f = fraction.clamp(0.0, 1.0);
        let now = self.start.elapsed().as_secs_f64();
        let mut st = self.state.lock().expect("progress lock");
        let due = now - st.last_line >= if self.mode == Mode::Log { 10.0 } else { 0.5 };
        if !due && f < 1.0 {
            if let Some(b) = &self.bar {
                b.set_position((f * 1000.0).round() as u64);
            }
            return;
        }
        st.remaining = st.eta.update(now, f);
        let eta = st
            .remaining
            .map_or("ETA –".into(), |r| format!("ETA {}", duration(r)));
        match self.mode {
            Mode::Terminal => {
                if let Some(b) = &self.bar {
                    b.set_position((f * 1000.0).round() as u64);
                    b.set_message(format!("{}, {eta}", self.label));
                }
            }
            Mode::Log => {
                if f < 1.0 {
                    self.line(&format!(
                        "{}: {:.1} % of the simulated time, {}, {eta}",
                        self.label,
                        100.0 * f,
                        duration(now)
                    ));
                }
            }
            Mode::Quiet => {}
        }
        st.last_line = now;
    }

    /// End the bar (and print the closing log line).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }

    fn line(&self, text: &str) {
        eprintln!("{} {text}", utc_timestamp(SystemTime::now()));
    }
}

impl Progress for Reporter {
    fn update(&self, done: usize, total: usize, fraction: f64) {
        if self.mode == Mode::Quiet {
            return;
        }
        let now = self.start.elapsed().as_secs_f64();
        let mut st = self.state.lock().expect("progress lock");
        let finished_one = done > st.last_done;
        if finished_one || st.remaining.is_none() || now - st.last_line >= 1.0 {
            st.remaining = st.eta.update(now, fraction.clamp(0.0, 1.0));
        }
        let eta = st
            .remaining
            .map_or("ETA –".into(), |r| format!("ETA {}", duration(r)));
        match self.mode {
            Mode::Terminal => {
                if let Some(b) = &self.bar {
                    b.set_position((fraction.clamp(0.0, 1.0) * 1000.0).round() as u64);
                    b.set_message(format!("{done}/{total} {}s, {eta}", self.what));
                }
            }
            Mode::Log => {
                let due = if finished_one {
                    now - st.last_line >= 5.0 || done == total
                } else {
                    now - st.last_line >= 60.0
                };
                if total > 0 && due {
                    if finished_one {
                        self.line(&format!(
                            "{} {done}/{total} done, {}, {eta}",
                            self.what,
                            duration(now)
                        ));
                    } else {
                        self.line(&format!(
                            "{done}/{total} {}s done, {:.1} % of the simulated time, {}, {eta}",
                            self.what,
                            100.0 * fraction,
                            duration(now)
                        ));
                    }
                    st.last_line = now;
                }
            }
            Mode::Quiet => {}
        }
        st.last_done = done;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta_is_steady_under_a_noisy_rate() {
        // 1000 s of work; the fraction done wobbles ±20 % around the true one.
        let mut e = Eta::default();
        let mut last: Option<f64> = None;
        let mut worst_jump: f64 = 0.0;
        for k in 1..100 {
            let t = 10.0 * k as f64;
            let wobble = if k % 2 == 0 { 1.2 } else { 0.8 };
            let f = (t / 1000.0 * wobble).min(0.99);
            if let Some(r) = e.update(t, f) {
                if let Some(l) = last {
                    // Remaining time should fall by ≈ 10 s per step; a jump is the excess.
                    worst_jump = worst_jump.max((r - (l - 10.0)).abs());
                }
                last = Some(r);
            }
        }
        // The raw estimate t/f − t jumps by up to ≈ 50 % of the total between steps.
        assert!(worst_jump < 120.0, "{worst_jump}");
    }

    #[test]
    fn no_eta_before_evidence() {
        let mut e = Eta::default();
        assert_eq!(e.update(1.0, 0.5), None);
        assert_eq!(e.update(30.0, 0.01), None);
        assert!(e.update(30.0, 0.1).is_some());
        assert_eq!(e.update(40.0, 1.0), Some(0.0));
    }

    #[test]
    fn timestamps_and_durations() {
        let t = UNIX_EPOCH + Duration::from_secs(1_797_452_103);
        assert_eq!(utc_timestamp(t), "2026-12-16T20:15:03Z");
        assert_eq!(utc_timestamp(UNIX_EPOCH), "1970-01-01T00:00:00Z");
        assert_eq!(duration(117.0), "117 s");
        assert_eq!(duration(1200.0), "20 min");
        assert_eq!(duration(9000.0), "2.5 h");
    }
}
