//! `cosim path SCENARIO [--out FILE]`: the sampled reference and its marked points as CSV.

use std::path::{Path, PathBuf};

use super::Outcome;
use crate::pipeline::analytic;
use crate::report::{check_out_file_against, features_csv, reference_csv, write_atomic};
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct PathCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// Output CSV (default `out/<name>_path.csv`).
    #[arg(long)]
    out: Option<PathBuf>,
}

impl PathCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(&self.scenario, self.out.clone())
    }
}

fn run(file: &Path, out: Option<PathBuf>) -> crate::Result<Outcome> {
    let s = Scenario::load(file)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_path.csv", s.name)));
    let feat_path = out.with_extension("features.csv");
    // Before the computation: both outputs must be writable files.
    let inputs = s.input_files();
    check_out_file_against(&out, &inputs)?;
    check_out_file_against(&feat_path, &inputs)?;
    let a = analytic(&s)?;
    let text = reference_csv(&a.reference);
    let feats = features_csv(&a.features);
    write_atomic(&out, text.as_bytes())?;
    write_atomic(&feat_path, feats.as_bytes())?;
    println!(
        "{} samples ({:.3} m, {:.3} s) -> {}; {} marked points -> {}",
        a.reference.samples.len(),
        a.reference.path.as_ref().map_or(0.0, |p| p.length_m()),
        a.reference.profile.duration_s(),
        out.display(),
        a.features.len(),
        feat_path.display()
    );
    Ok(Outcome::Ok)
}
