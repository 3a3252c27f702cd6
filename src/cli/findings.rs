//! `cosim findings`: regenerate docs/findings.md ([`crate::findings`]).

use std::path::PathBuf;

use super::{Force, Outcome};

#[derive(Debug, Clone, clap::Args)]
pub(super) struct FindingsCommand {
    /// Folder of the scenarios it runs.
    #[arg(long, default_value = "scenarios")]
    scenarios: PathBuf,
    /// Output Markdown file: replaced only if `findings` wrote it (it begins with the
    /// document's title) or it does not exist.
    #[arg(long, default_value = "docs/findings.md")]
    out: PathBuf,
    #[command(flatten)]
    force: Force,
}

impl FindingsCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        crate::findings::write(&self.scenarios, &self.out, self.force.force)?;
        crate::text::outln!("findings -> {}", self.out.display());
        Ok(Outcome::Ok)
    }
}
