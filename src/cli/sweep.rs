//! `cosim sweep SCENARIO --vary NAME=A:B:STEP ...`: a parameter grid run in parallel, and the
//! critical speed predicted vs found by the engine (bisection on engine runs), both by
//! [`crate::sweep::Sweep`]; this checks `--vary` (parsed by [`crate::sweep::parse_axes`]) and
//! `--shard` (the scheduler's environment in [`shard`]; every error names `<command line>`),
//! holds the shard to its work bound, prints the progress and the results.

mod shard;

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::{Force, Outcome};
use crate::error::{Error, Result};
use crate::output::{Mode, OutDir};
use crate::scenario::Scenario;
use crate::sweep::{Grid, MAX_SHARD_ENGINE_STEPS, Sweep, parse_axes};
use crate::units::fmt_num;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct SweepCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// `speed=A:B:STEP`, `mu=A:B:STEP`, `payload=A:B:STEP` (or comma lists); repeatable.
    #[arg(long)]
    vary: Vec<String>,
    /// Run one slice of the grid, merged afterwards with `sweep-merge`: `I/N` (every N-th
    /// point from I), `slurm` (the task of a Slurm job array: `SLURM_ARRAY_TASK_ID` − `_MIN`
    /// of `SLURM_ARRAY_TASK_COUNT`, a contiguous array) or `k8s` (the pod of a Kubernetes
    /// Indexed Job: `JOB_COMPLETION_INDEX` of `--shard-count`); templates in `docs/schedulers/`.
    #[arg(long, allow_hyphen_values = true)]
    shard: Option<String>,
    /// With `--shard k8s`: how many shards, the Indexed Job's `completions`.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    shard_count: Option<String>,
    /// Output folder (default `out/<name>_sweep`): the CSV, plots and `critical.json` are
    /// added to it, if cosim wrote it (it holds a `.cosim-output` file) or it is new or empty.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    force: Force,
    /// Skip the engine critical-speed bisection.
    #[arg(long)]
    no_engine_critical: bool,
}

/// An error of `--vary`/`--shard`, blamed on the command line.
fn flag_error(message: String) -> Error {
    Error::invalid(Path::new("<command line>"), "--vary/--shard", message)
}

impl SweepCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let base = Scenario::load(&self.scenario)?;
        let axes = parse_axes(&self.vary).map_err(flag_error)?;
        let x = axes[0].param;
        let shard = shard::resolve(self.shard.as_deref(), self.shard_count.as_deref(), |k| {
            std::env::var_os(k).map(|v| v.to_string_lossy().into_owned())
        })
        .map_err(flag_error)?;
        let grid = Grid::new(axes).map_err(flag_error)?;
        let sweep = Sweep::new(&base, grid, x, shard)?;
        let steps = sweep.estimated_steps()?;
        if steps > MAX_SHARD_ENGINE_STEPS {
            return Err(flag_error(format!(
                "this {} runs {} grid points of about {} engine steps in all, above the limit of \
                 {} (about three hours of one core): cut it with --shard I/N or use fewer points",
                if sweep.is_whole() { "sweep" } else { "shard" },
                sweep.len(),
                fmt_num(steps.round()),
                fmt_num(MAX_SHARD_ENGINE_STEPS)
            )));
        }
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{}_sweep", base.name)));
        let inputs = base.input_files();
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        let out = OutDir::check(&out, Mode::Add, self.force.force, &inputs)?;
        let bar = ProgressBar::new(sweep.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} ({eta})")
                .expect("static template")
                .progress_chars("=> "),
        );
        let swept = sweep.run(&out, || bar.inc(1));
        bar.finish_and_clear();
        let swept = swept?;
        crate::text::outln!(
            "{} grid points in {:.1} s -> {}",
            swept.rows.len(),
            swept.grid_s,
            swept.csv_path.display()
        );
        sweep.refuse_all_failed(&swept)?;
        if !self.no_engine_critical && sweep.finds_critical() {
            let c = sweep.critical(&out)?;
            let mps = |v: Option<f64>| v.map_or("none".into(), |v| format!("{v:.3} m/s"));
            crate::text::outln!(
                "critical speed: predicted {}, engine {}, ratio {}",
                mps(c.predicted_mps),
                mps(c.engine_mps),
                c.engine_over_predicted()
                    .map_or("-".into(), |r| format!("{r:.3}"))
            );
        }
        Ok(Outcome::Ok)
    }
}
