//! `cosim findings`: regenerate docs/findings.md ([`crate::findings`]).

use std::path::PathBuf;

use super::Outcome;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct FindingsCommand {
    /// Folder of the scenarios it runs.
    #[arg(long, default_value = "scenarios")]
    scenarios: PathBuf,
    /// Output Markdown file.
    #[arg(long, default_value = "docs/findings.md")]
    out: PathBuf,
}

impl FindingsCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        crate::findings::write(&self.scenarios, &self.out)?;
        println!("findings -> {}", self.out.display());
        Ok(Outcome::Ok)
    }
}
