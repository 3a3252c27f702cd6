//! `cosim run SCENARIO [--out DIR] [--force] [--allow-slip] [--package-path DIR]...`.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::{Outcome, PackagePaths, gate_columns};
use crate::output::{Mode, OutDir};
use crate::pipeline::RunResult;
use crate::report::run_and_write;
use crate::scenario::Scenario;

/// The default output folder of a scenario: `out/<name>`.
fn default_out(s: &Scenario) -> PathBuf {
    PathBuf::from("out").join(&s.name)
}

/// Runs one scenario with a progress bar on stderr (hidden when stderr is not a terminal).
fn run_with_progress(
    s: &Scenario,
    dir: &OutDir,
    recheck: impl FnOnce() -> crate::Result<()>,
    confirm: impl FnOnce(&RunResult) -> crate::Result<Option<crate::compare::confirm::Confirmation>>,
) -> crate::Result<RunResult> {
    let clock = std::time::Instant::now();
    let analytic = crate::pipeline::analytic(s)?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} steps ({per_sec}, eta {eta})",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    bar.set_prefix(crate::text::terminal(&s.name).into_owned());
    let res = run_and_write(s, analytic, clock, dir, recheck, confirm, |k, total| {
        bar.set_length(total as u64);
        bar.set_position(k as u64);
    });
    bar.finish_and_clear();
    res
}

/// Checks that the outputs of `s` may go to `dir` (see [`OutDir::check`]).
fn check_out(s: &Scenario, dir: &Path, force: bool) -> crate::Result<OutDir> {
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    OutDir::check(dir, Mode::Replace, force, &inputs)
}

#[derive(Debug, Clone, clap::Args)]
pub(super) struct RunCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// Output folder (default `out/<name>`). Replaced as a whole, but only when cosim wrote
    /// it (it holds a `.cosim-output` file) or it is empty.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace `--out` even when cosim did not write it (never `/`, the working folder, its
    /// ancestors, or a folder holding an input file).
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    allow: super::AllowSlip,
    #[command(flatten)]
    package_paths: PackagePaths,
    #[command(flatten)]
    confirm: super::confirm::ConfirmFlag,
}

impl RunCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(
            &self.scenario,
            self.out.clone(),
            self.force,
            self.allow.allow_slip,
            &self.package_paths.sources(),
            self.confirm.confirm,
        )
    }
}

fn run(
    file: &Path,
    out: Option<PathBuf>,
    force: bool,
    allow_slip: bool,
    sources: &crate::model::Sources,
    confirm: bool,
) -> crate::Result<Outcome> {
    if confirm {
        super::confirm::check_available(file)?;
    }
    let mut s = Scenario::load_with_sources(file, sources)?;
    s.expect.slip_allowed = allow_slip;
    let dir = out.unwrap_or_else(|| default_out(&s));
    // Before the computation (a refused output path costs nothing), and again before the
    // outputs move into place: the folder may have changed during the run. The finiteness
    // check runs beside the writers; nothing is moved into place unless it holds. The other
    // engine's run (`--confirm`) comes before the writers, so its verdict is written with
    // the rest.
    let out_dir = check_out(&s, &dir, force)?;
    let recheck = || check_out(&s, &dir, force).map(drop);
    let confirm_with = |res: &RunResult| {
        if !confirm {
            return Ok(None);
        }
        super::confirm::confirm_run(&s, &res.analytic, &res.engine, &res.comparison).map(Some)
    };
    let res = run_with_progress(&s, &out_dir, recheck, confirm_with)?;
    let confirmation = &res.confirmation;
    print_verdict(&res);
    if let Some(c) = confirmation {
        super::confirm::print(&res.scenario.name, c);
    }
    crate::text::outln!("outputs in {}", dir.display());
    if !crate::record::ENABLED {
        crate::text::outln!(
            "  no recording.rrd: this cosim was built without the `record` feature (cargo install --path . with the default features writes one)"
        );
    }
    let engines_agree = confirmation.as_ref().is_none_or(|c| c.agree);
    Ok(if res.comparison.pass && engines_agree {
        Outcome::Ok
    } else {
        Outcome::Diverged
    })
}

/// The short verdict table at the end of a run ([`crate::report::verdict_lines`]), then the
/// gates.
fn print_verdict(res: &RunResult) {
    for line in crate::report::verdict_lines(res) {
        crate::text::outln!("{line}");
    }
    for g in &res.comparison.gates {
        crate::text::outln!("  {}", gate_columns(g, 28));
    }
}
