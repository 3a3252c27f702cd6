//! The `cosim` binary: parse, run, map the outcome to an exit code (0 ok, 1 a check diverged,
//! 2 an error).

use std::process::ExitCode;

use clap::Parser;
use cosim::cli::{Cli, Outcome};

fn main() -> ExitCode {
    // Before any thread starts: a closed pipe ends the process quietly, and SIGINT/SIGTERM/
    // SIGHUP remove every temporary output, then exit 128 + the signal.
    cosim::cli::prepare_process();
    let cli = Cli::parse();
    match cli.run() {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::Diverged) => ExitCode::from(1),
        Ok(Outcome::Errored) => ExitCode::from(2),
        Err(e) => {
            cosim::text::print_err(&format!("error: {e:#}"));
            ExitCode::from(2)
        }
    }
}
