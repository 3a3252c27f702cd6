//! The command line: one file per subcommand, each a `clap` argument struct and its `run`, over
//! the library.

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

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// `--package-path DIR` and `--xacro-arg NAME:=VALUE`, for the commands that load a robot
/// (`inspect`, `run`, `profile`).
#[derive(Debug, Clone, Default, clap::Args)]
struct PackagePaths {
    /// A folder searched for packages, `package://` mesh URIs and xacro's `$(find PKG)`
    /// (repeatable): before a scenario's `[robot] package_path`, then `ROS_PACKAGE_PATH`, then
    /// `AMENT_PREFIX_PATH`.
    #[arg(long)]
    package_path: Vec<PathBuf>,
    /// An argument for a robot file that needs xacro, `NAME:=VALUE` (repeatable): after a
    /// scenario's `[robot] xacro_args`, the last of a name wins.
    #[arg(long, value_name = "NAME:=VALUE", value_parser = xacro_arg)]
    xacro_arg: Vec<(String, String)>,
}

impl PackagePaths {
    /// The folders and xacro arguments as the robot loader takes them.
    fn sources(&self) -> crate::model::Sources {
        crate::model::Sources {
            package_paths: self.package_path.clone(),
            xacro_args: self.xacro_arg.clone(),
        }
    }
}

/// `NAME:=VALUE` (xacro's own form) as a pair; a plain name is required.
fn xacro_arg(s: &str) -> Result<(String, String), String> {
    let (name, value) = s
        .split_once(":=")
        .ok_or_else(|| format!("'{s}' is not NAME:=VALUE (xacro's form, e.g. use_sim:=false)"))?;
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !plain {
        return Err(format!(
            "'{name}' is not an argument name (letters, digits, '_' or '-')"
        ));
    }
    Ok((name.to_string(), value.to_string()))
}

/// `--allow-slip`, for the commands that gate a run (`run`, `check`).
#[derive(Debug, Clone, Default, clap::Args)]
struct AllowSlip {
    /// Report the path's verdict (slip, tipping) without failing on it: the undeclared-slip
    /// gate and the default off-path and creep gates are left out; the agreement's gates and
    /// the scenario's own `[tolerances]` and `[expect]` still apply.
    #[arg(long)]
    allow_slip: bool,
}

/// `--force`, for the commands that write (each also has `--out`).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
struct Force {
    /// Write to `--out` even when cosim did not write it before (a folder without a
    /// `.cosim-output` file, or a file it did not write); never `/`, a mount point, the working
    /// or home folder, their ancestors, or one of the command's inputs.
    #[arg(long)]
    force: bool,
}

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
