//! The run's files: `summary.json`, `timeseries.csv`, `report.md`, PNG plots and the recording.
//!
//! Everything is written into a temporary sibling folder that is renamed into place at the end,
//! so a failed run never leaves half a result (and never clobbers the previous one). Which
//! existing paths a run may replace is [`OutDir::check`]'s rule; every temporary is removed on an
//! error and on SIGINT/SIGTERM/SIGHUP ([`install_signal_cleanup`]).

mod csv;
mod finite;
mod junit;
mod markdown;
mod outdir;
mod plots;
mod summary;
mod temps;

use std::path::Path;

use rayon::prelude::*;

pub(crate) use csv::{features_csv, reference_csv};
pub(crate) use plots::xy_chart;
pub(crate) use summary::headline;
use summary::summary_text;

pub(crate) use finite::first_non_finite;
pub(crate) use junit::{JunitCase, junit};
pub use outdir::OutDir;
pub(crate) use outdir::{MARKER, check_out_file, check_out_file_against, check_out_folder};
pub(crate) use temps::install_signal_cleanup;

use crate::compare::Comparison;
use crate::engine::EngineRun;
use crate::error::{Error, Result};
use crate::pipeline::{Analytic, Critical, RunResult, Verdict};
use crate::scenario::Scenario;
use temps::Temp;

/// Writes `body` to `path` through a temporary sibling and a rename, creating the parent
/// folder; a failure (or a signal) never leaves a half-written `path` or a temporary behind.
pub(crate) fn write_atomic(path: &Path, body: impl AsRef<[u8]>) -> Result<()> {
    let path = check_out_file(path)?;
    let parent = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
    let tmp = Temp::new_in(parent, "partial");
    std::fs::write(tmp.path(), body).map_err(|e| Error::write(&path, e))?;
    tmp.commit(|t| std::fs::rename(t, &path).map_err(|e| Error::write(&path, e)))
}

/// Refuses a result that holds a non-finite number anywhere in what [`write_outputs`] writes:
/// JSON cannot carry one (it would read as `null`, "not available"), and it means the inputs
/// lie outside what the models cover.
pub fn check_finite(res: &RunResult) -> Result<()> {
    let sides = Sides {
        analytic: &res.analytic,
        engine: &res.engine,
        comparison: &res.comparison,
    };
    refuse_non_finite(
        &res.scenario,
        first_non_finite_in(&sides, Some(&res.critical)),
    )
}

/// [`check_finite`] for a verdict (no critical searches).
pub(crate) fn check_finite_verdict(s: &Scenario, v: &Verdict) -> Result<()> {
    let sides = Sides {
        analytic: &v.analytic,
        engine: &v.engine,
        comparison: &v.comparison,
    };
    refuse_non_finite(s, first_non_finite_in(&sides, None))
}

/// The parts of a run that every result has.
struct Sides<'a> {
    analytic: &'a Analytic,
    engine: &'a EngineRun,
    comparison: &'a Comparison,
}

fn first_non_finite_in(sides: &Sides, critical: Option<&Critical>) -> Option<(String, f64)> {
    let a = sides.analytic;
    let e = sides.engine;
    first_non_finite("robot.params", &a.params)
        .or_else(|| first_non_finite("reference", &a.reference.samples))
        .or_else(|| first_non_finite("analytic.samples", &a.prediction.samples))
        .or_else(|| first_non_finite("analytic.peak_tau_nm", &a.prediction.peak_tau_nm))
        .or_else(|| first_non_finite("analytic.max_eta", &a.prediction.max_eta))
        .or_else(|| first_non_finite("analytic.static_loads_n", &a.static_loads_n))
        .or_else(|| first_non_finite("analytic.lift_intervals", &a.prediction.lift_intervals))
        .or_else(|| critical.and_then(|c| first_non_finite("critical", c)))
        .or_else(|| first_non_finite("engine.consistency", &e.consistency))
        .or_else(|| first_non_finite("engine.steps", &e.steps))
        .or_else(|| first_non_finite("comparison", sides.comparison))
        .or_else(|| {
            first_non_finite(
                "trajectory.heading_drift_rad",
                &a.reference.heading_drift_rad(),
            )
        })
        .or_else(|| {
            first_non_finite(
                "trajectory.length_m",
                &a.reference.path.as_ref().map(|p| p.length_m()),
            )
        })
}

fn refuse_non_finite(s: &Scenario, found: Option<(String, f64)>) -> Result<()> {
    match found {
        None => Ok(()),
        Some((field, v)) => Err(Error::invalid(
            &s.path,
            field,
            format!(
                "the run produced {v}: the scenario lies outside what the models cover, so nothing was written"
            ),
        )),
    }
}

/// Writes the files of `res` into the temporary folder `t` (standing for `dir` in messages), one
/// writer per task on all cores (the summary with the marker, the time series, the report, the
/// plots, the recording); the first error in that order is the one reported.
fn write_files(res: &RunResult, dir: &Path, t: &Path) -> Result<()> {
    let file = |name: &str, body: &[u8]| {
        std::fs::write(t.join(name), body).map_err(|e| Error::write(&dir.join(name), e))
    };
    let summary = || {
        file(
            MARKER,
            b"written by cosim; `cosim run --out` replaces only folders holding this file\n",
        )?;
        file("summary.json", summary_text(res).as_bytes())
    };
    let timeseries = || csv::write_timeseries(res, &t.join("timeseries.csv"));
    let report = || file("report.md", markdown::report(res).as_bytes());
    let plots = || plots::write_plots(res, t);
    let recording = || crate::record::write_recording(res, &t.join("recording.rrd"));
    let writers: [&(dyn Fn() -> Result<()> + Sync); 5] =
        [&summary, &timeseries, &report, &plots, &recording];
    let done: Vec<Result<()>> = writers.par_iter().map(|w| w()).collect();
    done.into_iter().collect()
}

/// Writes every output of `res` into `dir` atomically (temporary folder, then rename), with the
/// [`MARKER`] file that lets a later run replace it.
pub fn write_outputs(res: &RunResult, dir: &OutDir) -> Result<()> {
    write_outputs_if(res, dir, || Ok(()))
}

/// [`check_finite`] and [`write_outputs`] together: the check runs beside the writers, and the
/// outputs are moved into place only if it holds (otherwise nothing is written).
pub fn check_and_write(res: &RunResult, dir: &OutDir) -> Result<()> {
    write_outputs_if(res, dir, || check_finite(res))
}

/// [`write_outputs`], committed only if `check` (run beside the writers) holds.
fn write_outputs_if(
    res: &RunResult,
    dir: &OutDir,
    check: impl FnOnce() -> Result<()> + Send,
) -> Result<()> {
    let dir = dir.path();
    let parent = dir.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
    let tmp = Temp::new_in(parent, "partial");
    let t = tmp.path();
    std::fs::create_dir(t).map_err(|e| Error::write(t, e))?;
    let (held, written) = rayon::join(check, || write_files(res, dir, t));
    held?;
    written?;
    let old = Temp::new_in(parent, "old");
    tmp.commit(|t| {
        let replacing = std::fs::symlink_metadata(dir).is_ok();
        if replacing {
            std::fs::rename(dir, old.path()).map_err(|e| Error::write(dir, e))?;
        }
        std::fs::rename(t, dir).map_err(|e| {
            if replacing {
                // Put the previous output back.
                let _ = std::fs::rename(old.path(), dir);
            }
            Error::write(dir, e)
        })
    })
    // `old` is removed when it drops here.
}
