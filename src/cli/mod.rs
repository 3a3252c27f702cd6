//! The command line: one file per subcommand over the library.

mod bench;
mod check;
mod friction;
mod inspect;
mod path;
mod run;
mod sweep;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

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
        /// Overrides and search paths for a bare URDF.
        #[command(flatten)]
        urdf: inspect::UrdfArgs,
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
    /// Run the analytic model and the engine on a scenario and compare them; exit 0 when every
    /// gate holds, 1 when one diverged, 2 on bad input or an engine-health error.
    Run {
        /// A scenario `.toml`.
        scenario: PathBuf,
        /// Output folder (default `out/<name>`). Replaced as a whole, but only when cosim wrote
        /// it (it holds a `.cosim-output` file) or it is empty.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace `--out` even when cosim did not write it (never `/`, the working folder, its
        /// ancestors, or a folder holding an input file).
        #[arg(long)]
        force: bool,
    },
    /// Run a parameter grid in parallel (and the engine's critical speed by bisection).
    Sweep {
        /// A scenario `.toml`.
        scenario: PathBuf,
        /// `speed=A:B:STEP`, `mu=A:B:STEP`, `payload=A:B:STEP` (or comma lists); repeatable.
        #[arg(long)]
        vary: Vec<String>,
        /// Run one slice `I/N` of the grid (for batch schedulers); merge with `sweep-merge`.
        #[arg(long)]
        shard: Option<String>,
        /// Output folder (default `out/<name>_sweep`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Skip the engine critical-speed bisection.
        #[arg(long)]
        no_engine_critical: bool,
    },
    /// Measure speed (medians): reference sampling, analytic samples/s, engine steps/s, a whole
    /// run with its outputs, a 20-point sweep and `check` over the scenario's folder.
    Bench {
        /// A scenario `.toml` (default `scenarios/paper.toml`).
        #[arg(default_value = "scenarios/paper.toml")]
        scenario: PathBuf,
        /// Output folder for `bench.json`.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Regenerate docs/findings.md: the paper's claims next to what cosim measures.
    Findings {
        /// Folder of the scenarios it runs.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
        /// Output Markdown file.
        #[arg(long, default_value = "docs/findings.md")]
        out: PathBuf,
    },
    /// Merge the CSVs of sharded sweeps.
    SweepMerge {
        /// Output folder.
        out: PathBuf,
        /// The shard CSVs (every shard of one sweep, each once).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The parameter to plot against.
        #[arg(long, default_value = "speed")]
        by: String,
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
            Command::Inspect { file, urdf } => inspect::run(&file, &urdf),
            Command::Friction { file, json } => friction::run(&file, json),
            Command::Path { scenario, out } => path::run(&scenario, out),
            Command::Run {
                scenario,
                out,
                force,
            } => run::run(&scenario, out, force),
            Command::Check { scenarios, out } => check::run(scenarios, out),
            Command::Sweep {
                scenario,
                vary,
                shard,
                out,
                no_engine_critical,
            } => sweep::run(&scenario, vary, shard, out, !no_engine_critical),
            Command::SweepMerge { out, shards, by } => sweep::merge(&out, &shards, &by),
            Command::Bench { scenario, out } => bench::run_bench(&scenario, out),
            Command::Findings { scenarios, out } => {
                crate::report::check_out_file_against(
                    &out,
                    &crate::findings::input_files(&scenarios)?,
                )?;
                let doc = crate::findings::generate(&scenarios)?;
                crate::report::write_atomic(&out, doc.as_bytes())?;
                println!("findings -> {}", out.display());
                Ok(Outcome::Ok)
            }
        }
    }
}
