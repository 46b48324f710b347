//! Command-line interface: clap commands, output formatting and exit codes. Domain logic lives in
//! the library modules; each command here only parses, calls and prints.

mod bearing;
pub mod check;
mod components;
mod conditions;
mod diff;
mod exceedance;
mod irregularity;
pub(crate) mod life;
mod man;
mod merge;
pub mod output_format;
pub mod plan;
pub(crate) mod progress;
mod psd;
pub(crate) mod rainflow;
pub mod run;
mod run_conditions;
mod schema;
pub mod simulate;
mod simulate_vehicle;
mod spectra;
mod track_receptance;
pub mod uncertainty;
pub mod wheel;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "axlelife",
    version = version_text(),
    about = "Axle-box bearing life of high-speed trains from vehicle–track–bearing coupled dynamics",
    long_about = None
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Quasi-static load distribution of a double-row tapered roller bearing: every roller's
    /// inner and outer raceway load.
    Bearing(bearing::BearingArgs),
    /// Check a route report against acceptance rules (exit 1 when an error-severity rule fails).
    Check(check::CheckArgs),
    /// List the built-in components (bearings, vehicles, tracks).
    Components(components::ComponentsArgs),
    /// Write JSON Schemas of every input file kind.
    Schema(schema::SchemaArgs),
    /// Run a simulation case (e.g. a wheelset over a dipped joint) and write summary.json and
    /// histories.parquet.
    Simulate(simulate::SimulateArgs),
    /// Point receptance of the rail (10 Hz – 3 kHz) with its static value, pinned-pinned and
    /// rail-on-pad frequencies.
    TrackReceptance(track_receptance::TrackReceptanceArgs),
    /// Rainflow-count a load series from a CSV file (ASTM E1049 or four-point rule).
    Rainflow(rainflow::RainflowArgs),
    /// Cumulative exceedance spectrum of rainflow ranges, per km and extrapolated.
    Exceedance(exceedance::ExceedanceArgs),
    /// ISO 281 and raceway-method bearing life for a constant load or a load spectrum.
    Life(life::LifeArgs),
    /// Synthesise a seeded track irregularity sample (both rails) from a spectrum.
    Irregularity(irregularity::IrregularityArgs),
    /// Welch PSD of one column of a profile CSV, optionally compared with a spectrum.
    Psd(psd::PsdArgs),
    /// List the built-in track irregularity spectra with their bands.
    Spectra(spectra::SpectraArgs),
    /// Route assessment: run a route profile through the coupled dynamics and write the life
    /// report (report.json, report.md, report.html, tables) of all eight axle-box bearings.
    Run(run::RunArgs),
    /// Maintenance planning: sweep the wheel reprofiling interval, check every interval against
    /// the rules and recommend the longest one that passes (plan.json, plan.md, plan.html).
    Plan(plan::PlanArgs),
    /// Uncertainty study: the route at every sample of a seeded Latin hypercube over its
    /// `uncertainty:` inputs; quantiles of every bearing's lives, rank correlations, rule pass
    /// probabilities (uncertainty.json, uncertainty.md, uncertainty.html).
    Uncertainty(uncertainty::UncertaintyArgs),
    /// Sharded runs: enumerate every condition of some routes (and an interval sweep) with id,
    /// seed and cost estimate into a conditions file, for `run-conditions` and `merge`.
    Conditions(conditions::ConditionsArgs),
    /// Simulate one shard of a conditions file into a shared store (Slurm job array or
    /// Kubernetes Indexed Job task); skips what the store already holds.
    RunConditions(run_conditions::RunConditionsArgs),
    /// Check that a store holds every condition of a conditions file (exit 2 naming the missing
    /// ones) and write each route's report as `run` does.
    Merge(merge::MergeArgs),
    /// Order spectrum (dB re 1 µm per order) of measured wheel out-of-roundness, per wheel and
    /// measuring track, with an SVG plot (`--plot`).
    Wheel(wheel::WheelArgs),
    /// Compare two route reports per bearing and row (exit 1 when an L10 drops by more than
    /// `--max-l10-drop-pct`, 2 when they are not comparable).
    Diff(diff::DiffArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) to stdout.
    Completions(CompletionsArgs),
    /// Print the man page (roff) to stdout, e.g. `axlelife man > axlelife.1`; `man wheel` the
    /// page of one command, `man --out DIR` every page (`axlelife.1`, `axlelife-<command>.1`).
    Man(man::ManArgs),
}

#[derive(Debug, clap::Args)]
pub struct CompletionsArgs {
    /// The shell.
    pub shell: clap_complete::Shell,
}

/// What to run for rules with `quantile` or `min_pass_probability` instead of a command that
/// judges one report.
pub(crate) const STUDY_REMEDY: &str = "use `axlelife uncertainty ROUTE --rules …`, or \
    `axlelife check --rules … STUDY/uncertainty.json`";

/// `0.1.0 (simulation-model revision N)`, N = [`crate::provenance::MODEL_REVISION`]: the
/// revision decides whether cached conditions and committed reports match this build.
pub fn version_text() -> &'static str {
    static V: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    V.get_or_init(|| {
        format!(
            "{} (simulation-model revision {})",
            crate::provenance::TOOL_VERSION,
            crate::provenance::MODEL_REVISION
        )
    })
}

pub use crate::error::{EXIT_ERROR, EXIT_OK, EXIT_RULE_FAILED};

/// Restore the default action of SIGPIPE, as Unix command-line tools have it: `axlelife … |
/// head` then ends quietly when the reader closes the pipe, instead of panicking in `println!`
/// (Rust ignores SIGPIPE by default, so every write to a closed pipe is an error).
#[cfg(unix)]
fn default_sigpipe() {
    const SIGPIPE: i32 = 13; // Linux and macOS
    const SIG_DFL: usize = 0;
    unsafe extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    // SAFETY: `signal` from the C library, called once at start-up before any thread exists,
    // with the default disposition.
    unsafe {
        signal(SIGPIPE, SIG_DFL);
    }
}

/// The standard library's panic message when `print!`/`eprint!` cannot write (a full disk, a
/// closed or broken stream): such a panic is an output error, reported as exit 2.
const PRINT_FAILURE: &str = "failed printing to std";

/// Entry point of the binary. A failed write to stdout or stderr (`> /dev/full`, a full disk)
/// ends with exit 2 and one line on stderr when stderr can take it, never with a panic; output
/// still buffered at the end is flushed and its failure reported the same way.
pub fn main() -> ExitCode {
    use std::io::Write;
    #[cfg(unix)]
    default_sigpipe();
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied());
        if !msg.is_some_and(|m| m.starts_with(PRINT_FAILURE)) {
            default_hook(info);
        }
    }));
    let code = match std::panic::catch_unwind(run_cli) {
        Ok(code) => code,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| payload.downcast_ref::<&str>().copied())
                .unwrap_or("");
            if !msg.starts_with(PRINT_FAILURE) {
                std::panic::resume_unwind(payload);
            }
            let _ = writeln!(std::io::stderr(), "error: {msg}");
            return ExitCode::from(EXIT_ERROR);
        }
    };
    if let Err(e) = std::io::stdout().flush() {
        let _ = writeln!(std::io::stderr(), "error: writing to stdout: {e}");
        return ExitCode::from(EXIT_ERROR);
    }
    ExitCode::from(code)
}

/// Parse the command line and run the command; the exit code.
fn run_cli() -> u8 {
    use std::io::Write;
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version to stdout with exit 0 and usage errors to stderr with 2;
            // a failed print is exit 2.
            if let Err(io) = e.print() {
                let _ = writeln!(std::io::stderr(), "error: writing the message: {io}");
                return EXIT_ERROR;
            }
            return if e.use_stderr() { EXIT_ERROR } else { EXIT_OK };
        }
    };
    let result = match cli.command {
        Command::Bearing(a) => bearing::run(a),
        Command::Check(a) => check::run(a),
        Command::Components(a) => components::run(a),
        Command::Schema(a) => schema::run(a),
        Command::TrackReceptance(a) => track_receptance::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Rainflow(a) => rainflow::run(a),
        Command::Exceedance(a) => exceedance::run(a),
        Command::Life(a) => life::run(a),
        Command::Irregularity(a) => irregularity::run(a),
        Command::Psd(a) => psd::run(a),
        Command::Spectra(a) => spectra::run(a),
        Command::Run(a) => run::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Uncertainty(a) => uncertainty::run(a),
        Command::Conditions(a) => conditions::run(a),
        Command::RunConditions(a) => run_conditions::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Wheel(a) => wheel::run(a),
        Command::Diff(a) => diff::run(a),
        Command::Completions(a) => {
            use clap::CommandFactory;
            let mut cmd = Cli::command();
            // Into memory first: clap_complete panics when its writer fails.
            let mut out = Vec::new();
            clap_complete::generate(a.shell, &mut cmd, "axlelife", &mut out);
            std::io::stdout()
                .write_all(&out)
                .map_err(|e| crate::Error::Other(format!("stdout: {e}")))
                .map(|()| EXIT_OK)
        }
        Command::Man(a) => man::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            EXIT_ERROR
        }
    }
}

/// Print a serialisable value as pretty JSON to stdout.
pub(crate) fn print_json<T: serde::Serialize>(v: &T) -> crate::Result<()> {
    let s = serde_json::to_string_pretty(v).map_err(|e| crate::Error::Other(e.to_string()))?;
    println!("{s}");
    Ok(())
}
