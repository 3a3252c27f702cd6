//! `cosim sweep SCENARIO --vary NAME=A:B:STEP ...`: a parameter grid run in parallel
//! ([`crate::sweep`]), and the critical speed predicted vs found by the engine (bisection on
//! engine runs).

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::Outcome;
use crate::error::{Error, Result};
use crate::pipeline::{critical_of, engine_critical};
use crate::report::{check_out_folder, write_atomic};
use crate::scenario::Scenario;
use crate::sweep::{Grid, Shard, critical_json, csv, parse_axes, plot, run_points};

/// Tolerance of the engine critical-speed bisection, m/s.
const ENGINE_CRITICAL_TOLERANCE_MPS: f64 = 0.01;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct SweepCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// `speed=A:B:STEP`, `mu=A:B:STEP`, `payload=A:B:STEP` (or comma lists); repeatable.
    #[arg(long)]
    vary: Vec<String>,
    /// Run one slice `I/N` of the grid (for batch schedulers); merge with `sweep-merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Output folder (default `out/<name>_sweep`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the engine critical-speed bisection.
    #[arg(long)]
    no_engine_critical: bool,
}

impl SweepCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let base = Scenario::load(&self.scenario)?;
        let bad = |m: String| Error::invalid(Path::new("<command line>"), "--vary/--shard", m);
        let axes = parse_axes(&self.vary).map_err(bad)?;
        // The plots are against the first parameter given.
        let first = axes[0].param;
        let shard = self
            .shard
            .as_deref()
            .map(Shard::parse)
            .transpose()
            .map_err(bad)?
            .unwrap_or(Shard::WHOLE);
        let grid = Grid::new(axes).map_err(bad)?;
        let points = grid.scenarios(&base, shard)?;
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{}_sweep", base.name)));
        check_out_folder(&out)?;
        let bar = ProgressBar::new(points.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} ({eta})")
                .expect("static template")
                .progress_chars("=> "),
        );
        let clock = std::time::Instant::now();
        let rows = run_points(&grid, &points, || bar.inc(1));
        bar.finish_and_clear();
        let grid_s = clock.elapsed().as_secs_f64();
        let csv_path = out.join(shard.csv_name());
        write_atomic(&csv_path, csv(&rows).as_bytes())?;
        if shard.is_whole() {
            plot(&rows, first, &out)?;
        }
        println!(
            "{} grid points in {grid_s:.1} s -> {}",
            rows.len(),
            csv_path.display()
        );
        if !self.no_engine_critical && shard.index == 0 {
            let predicted = critical_of(&base)?.speed_mps;
            let c = engine_critical(
                &base,
                predicted,
                base.trajectory.cruise_speed_mps,
                ENGINE_CRITICAL_TOLERANCE_MPS,
            );
            write_atomic(
                &out.join("critical.json"),
                critical_json(&base.name, &c).as_bytes(),
            )?;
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
