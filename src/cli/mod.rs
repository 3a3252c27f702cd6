//! The command line: one file per subcommand over the library.

mod check;
mod friction;
mod inspect;
mod path;
mod run;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// What a command ended with.
pub enum Outcome {
    /// Everything held.
    Ok,
    /// A check diverged (exit code 1).
    Diverged,
}

/// cosim: analytic DDMR dynamics with wheel–road friction, checked against a rapier3d contact model.
#[derive(Debug, Parser)]
#[command(name = "cosim", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the parameters derived from a URDF or a scenario (with the engine's view of them).
    Inspect {
        /// A `.urdf` or a scenario `.toml`.
        file: PathBuf,
    },
    /// Identify μ from load-cell pulls (the paper's Eq. 7).
    Friction {
        /// A load-cell data TOML file.
        file: PathBuf,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Write the sampled reference path and its marked points as CSV.
    Path {
        /// A scenario `.toml`.
        scenario: PathBuf,
        /// Output CSV (default `out/<name>_path.csv`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the analytic model and the engine on a scenario and compare them.
    Run {
        /// A scenario `.toml`.
        scenario: PathBuf,
        /// Output folder (default `out/<name>`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run scenarios and apply their tolerances; exit 1 when any diverges.
    Check {
        /// Scenario files (default: every `scenarios/*.toml`).
        scenarios: Vec<PathBuf>,
        /// Folder for `check.json` and `junit.xml`.
        #[arg(long, default_value = "out/check")]
        out: PathBuf,
    },
}

impl Cli {
    /// Runs the command.
    pub fn run(self) -> crate::Result<Outcome> {
        match self.command {
            Command::Inspect { file } => inspect::run(&file),
            Command::Friction { file, json } => friction::run(&file, json),
            Command::Path { scenario, out } => path::run(&scenario, out),
            Command::Run { scenario, out } => run::run(&scenario, out),
            Command::Check { scenarios, out } => check::run(scenarios, out),
        }
    }
}
