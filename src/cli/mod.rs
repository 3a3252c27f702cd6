//! The command line: one file per subcommand, each a `clap` argument struct and its `run`, over
//! the library; `args` holds the flags several commands share.

mod args;
mod bench;
mod check;
mod confirm;
mod findings;
mod friction;
mod inspect;
mod path;
mod profile;
mod run;
mod sweep;
mod sweep_merge;

use clap::{Parser, Subcommand};

use args::{AllowSlip, Force, PackagePaths};

/// Sets up the process for the commands; call first thing in `main`, before any thread
/// starts: the default SIGPIPE action (so `cosim … | head` ends quietly instead of panicking
/// on the next print), and the signal thread that removes every temporary output on
/// SIGINT/SIGTERM/SIGHUP.
pub fn prepare_process() {
    #[cfg(unix)]
    crate::os::restore_default_sigpipe();
    crate::output::install_signal_cleanup();
}

/// `cosim --version`: the version and the enabled cargo features.
const VERSION: &str = match (crate::record::ENABLED, cfg!(feature = "mujoco")) {
    (true, false) => concat!(env!("CARGO_PKG_VERSION"), " (features: record)"),
    (true, true) => concat!(env!("CARGO_PKG_VERSION"), " (features: record, mujoco)"),
    (false, true) => concat!(
        env!("CARGO_PKG_VERSION"),
        " (features: mujoco; no recording: build with the default features for one)"
    ),
    (false, false) => concat!(
        env!("CARGO_PKG_VERSION"),
        " (features: none; no recording: build with the default features for one)"
    ),
};

/// What a command ended with.
pub enum Outcome {
    /// Everything held.
    Ok,
    /// A check diverged (exit code 1).
    Diverged,
    /// A scenario of a check could not run: an engine-health error or a non-finite result
    /// (exit code 2, like an input error); the reports are still written.
    Errored,
}

/// cosim: analytic DDMR dynamics with wheel–road friction, checked against a rapier3d contact model.
#[derive(Debug, Parser)]
#[command(name = "cosim", version = VERSION, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the parameters derived from a URDF or a scenario (with the engine's view of them).
    Inspect(inspect::InspectCommand),
    /// Identify μ from load-cell pulls (the paper's Eq. 7).
    Friction(friction::FrictionCommand),
    /// Write the sampled reference path and its marked points as CSV.
    Path(path::PathCommand),
    /// The friction-limited speed profile of a scenario's path, checked by the engine.
    Profile(profile::ProfileCommand),
    /// Run the analytic model and the engine on a scenario and compare them; exit 0 when every
    /// gate holds, 1 when one diverged (an undeclared slip included), 2 on bad input or an
    /// engine-health error.
    Run(run::RunCommand),
    /// Run a parameter grid in parallel (and the engine's critical speed by bisection).
    Sweep(sweep::SweepCommand),
    /// Measure speed (medians): reference sampling, analytic samples/s, engine steps/s, a whole
    /// run with its outputs, a 20-point sweep and `check` over the scenario's folder.
    Bench(bench::BenchCommand),
    /// Regenerate docs/findings.md: the paper's claims next to what cosim measures.
    Findings(findings::FindingsCommand),
    /// Merge the CSVs of sharded sweeps.
    SweepMerge(sweep_merge::SweepMergeCommand),
    /// Run scenarios and apply their tolerances; exit 1 when any diverges.
    Check(check::CheckCommand),
}

impl Cli {
    /// Runs the command.
    pub fn run(self) -> crate::Result<Outcome> {
        match &self.command {
            Command::Inspect(c) => c.run(),
            Command::Friction(c) => c.run(),
            Command::Path(c) => c.run(),
            Command::Profile(c) => c.run(),
            Command::Run(c) => c.run(),
            Command::Sweep(c) => c.run(),
            Command::Bench(c) => c.run(),
            Command::Findings(c) => c.run(),
            Command::SweepMerge(c) => c.run(),
            Command::Check(c) => c.run(),
        }
    }
}

/// One gate's columns, as `run` and `check` print them: `ok`/`FAIL`, the metric (padded to
/// `metric_width`), the value and the limit.
fn gate_columns(g: &crate::compare::Gate, metric_width: usize) -> String {
    format!(
        "{:<6} {:<metric_width$} {:>12.6}  {}",
        if g.pass { "ok" } else { "FAIL" },
        g.metric,
        g.value,
        g.limit
    )
}
