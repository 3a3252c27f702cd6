//! `cosim sweep-merge OUT SHARD.csv...`: the shards of one sweep ([`crate::sweep::merge_shards`])
//! as one CSV, sorted by grid index, and its plots.

use std::path::{Path, PathBuf};

use super::{Force, Outcome};
use crate::error::{Error, Result};
use crate::output::{Mode, OutDir};
use crate::sweep::{Param, csv, merge_shards, plot};

#[derive(Debug, Clone, clap::Args)]
pub(super) struct SweepMergeCommand {
    /// Output folder: `sweep.csv` and the plots are added to it, if cosim wrote it (it holds a
    /// `.cosim-output` file) or it is new or empty; it may hold the shards.
    out: PathBuf,
    /// The shard CSVs (every shard of one sweep, each once).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// The parameter to plot against.
    #[arg(long, default_value = "speed")]
    by: String,
    #[command(flatten)]
    force: Force,
}

impl SweepMergeCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let cli = Path::new("<command line>");
        let by = Param::from_name(&self.by).ok_or_else(|| {
            Error::invalid(
                cli,
                "--by",
                format!("unknown parameter '{}' (speed, mu, payload)", self.by),
            )
        })?;
        let inputs: Vec<&Path> = self.shards.iter().map(PathBuf::as_path).collect();
        let dir = OutDir::check(&self.out, Mode::Add, self.force.force, &inputs)?;
        let rows = merge_shards(&self.shards)?;
        dir.add(|t| {
            t.write("sweep.csv", csv(&rows))?;
            plot(&rows, by, t.path())
        })?;
        let csv_path = dir.path().join("sweep.csv");
        crate::text::outln!(
            "{} rows from {} shards -> {}",
            rows.len(),
            self.shards.len(),
            csv_path.display()
        );
        Ok(Outcome::Ok)
    }
}
