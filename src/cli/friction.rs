//! `cosim friction FILE`.

use std::path::PathBuf;

use super::Outcome;
use crate::friction::LoadCellData;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct FrictionCommand {
    /// A load-cell data TOML file.
    file: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl FrictionCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(&self.file, self.json)
    }
}

fn run(file: &std::path::Path, json: bool) -> crate::Result<Outcome> {
    let est = LoadCellData::load(file)?.estimate();
    if json {
        crate::text::outln!(
            "{}",
            serde_json::to_string_pretty(&est).expect("plain data serialises")
        );
        return Ok(Outcome::Ok);
    }
    crate::text::outln!("friction identification (Eq. 7) from {}", file.display());
    crate::text::outln!(
        "{:<24} {:>8} {:>6} {:>12} {:>8} {:>9}",
        "case",
        "load kg",
        "pulls",
        "mean force",
        "mu",
        "mu std"
    );
    for c in &est.cases {
        crate::text::outln!(
            "{:<24} {:>8.1} {:>6} {:>12.4} {:>8.3} {:>9.4}",
            c.name,
            c.load_mass_kg,
            c.pulls,
            c.mean_force,
            c.mu,
            c.mu_std
        );
    }
    crate::text::outln!(
        "mu_c = {:.3}  (between-case std {:.4}, range {:.3} .. {:.3})",
        est.mu_c,
        est.mu_between_case_std,
        est.mu_range[0],
        est.mu_range[1]
    );
    Ok(Outcome::Ok)
}
