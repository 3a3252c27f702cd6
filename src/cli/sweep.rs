//! `cosim sweep SCENARIO --vary NAME=A:B:STEP ...`: a parameter grid run in parallel, and the
//! critical speed predicted vs found by the engine (bisection on engine runs), both by
//! [`crate::sweep::Sweep`]; this prints the progress and the results.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use super::{Force, Outcome};
use crate::error::Result;
use crate::scenario::Scenario;
use crate::sweep::Sweep;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct SweepCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// `speed=A:B:STEP`, `mu=A:B:STEP`, `payload=A:B:STEP` (or comma lists); repeatable.
    #[arg(long)]
    vary: Vec<String>,
    /// Run one slice `I/N` of the grid (for batch schedulers); merge with `sweep-merge`.
    #[arg(long, allow_hyphen_values = true)]
    shard: Option<String>,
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

impl SweepCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let base = Scenario::load(&self.scenario)?;
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{}_sweep", base.name)));
        let sweep = Sweep::new(
            &base,
            &self.vary,
            self.shard.as_deref(),
            &out,
            self.force.force,
        )?;
        let bar = ProgressBar::new(sweep.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} ({eta})")
                .expect("static template")
                .progress_chars("=> "),
        );
        let swept = sweep.run(|| bar.inc(1));
        bar.finish_and_clear();
        let swept = swept?;
        println!(
            "{} grid points in {:.1} s -> {}",
            swept.rows.len(),
            swept.grid_s,
            swept.csv_path.display()
        );
        sweep.refuse_all_failed(&swept)?;
        if !self.no_engine_critical && sweep.finds_critical() {
            let c = sweep.critical(&base)?;
            let mps = |v: Option<f64>| v.map_or("none".into(), |v| format!("{v:.3} m/s"));
            println!(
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
