//! The `cosim` binary: parse, run, map the outcome to an exit code (0 ok, 1 a check diverged,
//! 2 an error).

use std::process::ExitCode;

use clap::Parser;
use cosim::cli::{Cli, Outcome};

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, which turns `cosim inspect … | head` into a panic on the next
    // print; restore the default so a closed pipe ends the process quietly, like other tools.
    #[cfg(unix)]
    // SAFETY: setting a signal disposition to its default at start-up, before any threads.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Before any thread starts: SIGINT/SIGTERM remove every temporary output, then exit 130/143.
    cosim::report::install_signal_cleanup();
    let cli = Cli::parse();
    match cli.run() {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::Diverged) => ExitCode::from(1),
        Ok(Outcome::Errored) => ExitCode::from(2),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
