//! `cosim sweep SCENARIO --vary NAME=A:B:STEP ...`: a parameter grid run in parallel, and the
//! critical speed predicted vs found by the engine (bisection on engine runs), both by
//! [`crate::sweep::Sweep`]; this parses and checks `--vary` and `--shard` (the scheduler's
//! environment in [`shard`]; every error names `<command line>`), holds the shard to its work
//! bound, prints the progress and the results.

mod shard;

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::{Force, Outcome};
use crate::error::{Error, Result};
use crate::output::{Mode, OutDir};
use crate::scenario::Scenario;
use crate::sweep::{Axis, Grid, MAX_GRID_POINTS, MAX_SHARD_ENGINE_STEPS, Param, Sweep};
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

/// Parses `speed=0.2:2.0:0.1` (start:stop:step, stop included, each value rounded to 1e-9) or
/// `mu=0.3,0.35,0.4`.
fn parse_axis(text: &str) -> std::result::Result<Axis, String> {
    let (name, spec) = text
        .split_once('=')
        .ok_or_else(|| format!("--vary {text}: expected NAME=A:B:STEP"))?;
    let param = Param::from_name(name.trim()).ok_or_else(|| {
        format!(
            "--vary {text}: unknown parameter '{}' (speed, mu, payload)",
            name.trim()
        )
    })?;
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("--vary {text}: '{s}' is not a number"))
            .and_then(|v| {
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(format!("--vary {text}: '{s}' is not finite"))
                }
            })
    };
    let values = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        let [a, b, step] = parts.as_slice() else {
            return Err(format!("--vary {text}: expected A:B:STEP"));
        };
        let (a, b, step) = (num(a)?, num(b)?, num(step)?);
        if step <= 0.0 || b < a {
            return Err(format!("--vary {text}: need A <= B and STEP > 0"));
        }
        // Counted in floating point first: a tiny STEP must not overflow the count.
        let n_f = ((b - a) / step + 1e-9).floor();
        if !(n_f.is_finite() && n_f < MAX_GRID_POINTS as f64) {
            return Err(format!(
                "--vary {text}: {} points on one axis, above the grid limit of {MAX_GRID_POINTS}",
                fmt_num(n_f + 1.0)
            ));
        }
        let n = n_f as usize;
        (0..=n)
            .map(|k| ((a + step * k as f64) * 1e9).round() / 1e9)
            .collect()
    } else {
        spec.split(',')
            .map(num)
            .collect::<std::result::Result<Vec<f64>, String>>()?
    };
    if values.is_empty() {
        return Err(format!("--vary {text}: no values"));
    }
    Ok(Axis { param, values })
}

/// Parses every `--vary`; at least one is needed.
fn parse_axes(vary: &[String]) -> std::result::Result<Vec<Axis>, String> {
    let axes: Vec<Axis> = vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<std::result::Result<_, _>>()?;
    if axes.is_empty() {
        return Err("give at least one --vary NAME=A:B:STEP".into());
    }
    Ok(axes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(text: &str) -> Axis {
        parse_axis(text).unwrap()
    }

    #[test]
    fn a_range_includes_its_stop_and_rounds_its_values() {
        let a = axis("speed=0.2:0.6:0.2");
        assert_eq!(a.param, Param::Speed);
        assert_eq!(a.values, vec![0.2, 0.4, 0.6]);
        // 0.1 * 3 is 0.30000000000000004 in floating point; the value is rounded to 1e-9.
        assert_eq!(axis("mu=0:0.3:0.1").values, vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(axis("payload=1:1:0.5").values, vec![1.0]);
    }

    #[test]
    fn a_list_keeps_its_order_and_repeats() {
        let a = axis(" mu =0.4, 0.3,0.4");
        assert_eq!(a.param, Param::Mu);
        assert_eq!(a.values, vec![0.4, 0.3, 0.4]);
    }

    #[test]
    fn a_range_and_the_list_of_its_values_make_one_grid() {
        let range = Grid::new(vec![axis("speed=0.3:0.5:0.1")]).unwrap();
        let list = Grid::new(vec![axis("speed=0.3,0.4,0.5")]).unwrap();
        assert_eq!(range.id(), list.id());
    }

    #[test]
    fn bad_axes_are_refused_with_the_reason() {
        for (text, needle) in [
            ("speed", "expected NAME=A:B:STEP"),
            ("temperature=1", "unknown parameter 'temperature'"),
            ("speed=a", "'a' is not a number"),
            ("speed=inf", "not finite"),
            ("speed=1:2", "expected A:B:STEP"),
            ("speed=1:0:0.1", "need A <= B and STEP > 0"),
            ("speed=0:1:0", "need A <= B and STEP > 0"),
            ("speed=0.1:1:1e-300", "above the grid limit"),
            ("mu=", "'' is not a number"),
        ] {
            let e = parse_axis(text).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
        assert!(parse_axes(&[]).unwrap_err().contains("at least one --vary"));
    }
}
