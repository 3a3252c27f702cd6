//! `cosim path SCENARIO [--out DIR] [--force]`: the sampled reference and its marked points as
//! CSV (`reference.csv`, `features.csv` in the output folder).

use std::path::{Path, PathBuf};

use super::{Force, Outcome};
use crate::output::{Mode, OutDir};
use crate::pipeline::analytic;
use crate::report::{features_csv, reference_csv};
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct PathCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// Output folder (default `out/<name>_path`): `reference.csv` and `features.csv` are
    /// added to it, if cosim wrote it (it holds a `.cosim-output` file) or it is new or empty.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    force: Force,
}

impl PathCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(&self.scenario, self.out.clone(), self.force.force)
    }
}

fn run(file: &Path, out: Option<PathBuf>, force: bool) -> crate::Result<Outcome> {
    let s = Scenario::load(file)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_path", s.name)));
    // Before the computation: the folder must be one cosim may write into.
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let dir = OutDir::check(&out, Mode::Add, force, &inputs)?;
    let a = analytic(&s)?;
    dir.add(|t| {
        t.write("reference.csv", reference_csv(&a.reference))?;
        t.write("features.csv", features_csv(&a.features))
    })?;
    crate::text::outln!(
        "{} samples ({:.3} m, {:.3} s), {} marked points -> {}/{{reference,features}}.csv",
        a.reference.count,
        a.reference.path.as_ref().map_or(0.0, |p| p.length_m()),
        a.reference.profile.duration_s(),
        a.features.len(),
        dir.path().display()
    );
    Ok(Outcome::Ok)
}
