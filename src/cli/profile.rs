//! `cosim profile SCENARIO [--out DIR] [--force]`: the friction-limited speed profile of the
//! scenario's path (`profile.csv`, `profile.png`, `profile.json`) and the timed plan a planner
//! takes (`plan.csv`), checked by the engine at 1× and above.

use std::path::{Path, PathBuf};

use super::{Force, Outcome};
use crate::output::{Mode, OutDir};
use crate::profile::profile;
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct ProfileCommand {
    /// A scenario `.toml` (its path, robot, friction, `eta_margin`, `max_speed_mps` and
    /// `accel_limit_mps2`).
    scenario: PathBuf,
    /// Output folder (default `out/<name>_profile`): its files are added to it, if cosim wrote
    /// it (it holds a `.cosim-output` file) or it is new or empty.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    force: Force,
    #[command(flatten)]
    package_paths: super::PackagePaths,
}

impl ProfileCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(
            &self.scenario,
            self.out.clone(),
            self.force.force,
            &self.package_paths.sources(),
        )
    }
}

fn run(
    file: &Path,
    out: Option<PathBuf>,
    force: bool,
    sources: &crate::model::Sources,
) -> crate::Result<Outcome> {
    let s = Scenario::load_with_sources(file, sources)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_profile", s.name)));
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let dir = OutDir::check(&out, Mode::Add, force, &inputs)?;
    let r = profile(&s)?;
    r.write(&dir)?;
    for line in r.lines(dir.path()) {
        crate::text::outln!("{line}");
    }
    Ok(if r.confirmed() {
        Outcome::Ok
    } else {
        Outcome::Diverged
    })
}
