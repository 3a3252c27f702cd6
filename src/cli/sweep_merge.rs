//! `cosim sweep-merge OUT SHARD.csv...`: the shards of one sweep ([`crate::sweep::merge_shards`])
//! as one CSV, sorted by grid index, and its plots.

use std::path::{Path, PathBuf};

use super::Outcome;
use crate::error::{Error, Result};
use crate::report::{check_out_folder, write_atomic};
use crate::sweep::{Param, csv, merge_shards, plot};

#[derive(Debug, Clone, clap::Args)]
pub(super) struct SweepMergeCommand {
    /// Output folder.
    out: PathBuf,
    /// The shard CSVs (every shard of one sweep, each once).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// The parameter to plot against.
    #[arg(long, default_value = "speed")]
    by: String,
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
        check_out_folder(&self.out)?;
        let rows = merge_shards(&self.shards)?;
        let csv_path = self.out.join("sweep.csv");
        write_atomic(&csv_path, csv(&rows).as_bytes())?;
        plot(&rows, by, &self.out)?;
        println!(
            "{} rows from {} shards -> {}",
            rows.len(),
            self.shards.len(),
            csv_path.display()
        );
        Ok(Outcome::Ok)
    }
}
