//! The run's files: `summary.json`, `timeseries.csv`, `report.md`, PNG plots and the recording.
//!
//! Everything is written into a temporary sibling folder that is renamed into place at the end
//! ([`OutDir::replace`]), so a failed run never leaves half a result (and never clobbers the
//! previous one). Which existing paths a run may replace is [`OutDir::check`]'s rule.

mod chart;
mod console;
mod csv;
mod junit;
mod markdown;
mod plots;
mod summary;

use rayon::prelude::*;

pub(crate) use chart::xy_chart;
pub(crate) use console::verdict_lines;
pub(crate) use csv::{features_csv, profile_csv, reference_csv};
pub(crate) use summary::headline;
use summary::{summary_text, timings_json};

use crate::finite::first_non_finite;
pub(crate) use junit::{JunitCase, junit};

use crate::error::{Error, Result};
use crate::output::{OutDir, Staging};
use crate::pipeline::{Analytic, Critical, RunResult, Verdict};
use crate::scenario::Scenario;

/// Refuses a result that holds a non-finite number anywhere in what [`write_outputs`] writes:
/// JSON cannot carry one (it would read as `null`, "not available"), and it means the inputs
/// lie outside what the models cover.
pub fn check_finite(res: &RunResult) -> Result<()> {
    refuse_non_finite(
        &res.scenario,
        first_non_finite_in(&res.verdict, Some(&res.critical)),
    )
}

/// [`check_finite`] for a verdict (no critical searches).
pub(crate) fn check_finite_verdict(s: &Scenario, v: &Verdict) -> Result<()> {
    refuse_non_finite(s, first_non_finite_in(v, None))
}

/// The one finiteness check of a run: its verdict and, when searched, its critical parameters.
fn first_non_finite_in(v: &Verdict, critical: Option<&Critical>) -> Option<(String, f64)> {
    let a = &v.analytic;
    let e = &v.engine;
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
        .or_else(|| first_non_finite("comparison", &v.comparison))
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

/// Writes the files of `res` into the temporary folder `t`, one writer per task on all cores
/// (the summary, the time series, the report, the plots, the recording); the first error in
/// that order is the one reported.
fn write_files(res: &RunResult, t: &Staging, timeseries_written: bool) -> Result<()> {
    let file = |name: &str, body: &[u8]| t.write(name, body);
    let summary = || {
        file("summary.json", summary_text(res).as_bytes())?;
        if let Some(urdf) = &res.scenario.urdf_robot.expanded_urdf {
            file(crate::model::EXPANDED_URDF, urdf.as_bytes())?;
        }
        if let Some(f) = res.fastest() {
            file("profile.csv", csv::profile_csv(f).as_bytes())?;
        }
        let json = serde_json::to_string_pretty(&timings_json(res)).expect("plain data serialises");
        file("timings.json", (json + "\n").as_bytes())
    };
    let timeseries = || {
        if timeseries_written {
            return Ok(());
        }
        csv::write_timeseries(res, &t.join("timeseries.csv"))
    };
    let report = || file("report.md", markdown::report(res).as_bytes());
    let plots = || plots::write_plots(res, t.path());
    #[cfg(feature = "record")]
    let recording = || crate::record::write_recording(res, &t.join("recording.rrd"));
    #[cfg(not(feature = "record"))]
    let recording = || Ok(());
    let writers: [&(dyn Fn() -> Result<()> + Sync); 5] =
        [&summary, &timeseries, &report, &plots, &recording];
    let done: Vec<Result<()>> = writers.par_iter().map(|w| w()).collect();
    done.into_iter().collect()
}

/// Writes every output of `res` into `dir` atomically (temporary folder, then rename), with the
/// marker file that lets a later run replace it.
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
    dir.replace(|t| {
        let (held, written) = rayon::join(check, || write_files(res, t, false));
        held?;
        written
    })
}

/// Runs the scenario `s` from its analytic side `analytic` (timed from `clock`) and writes
/// every output into `dir` atomically: the time series is streamed to its file as the engine
/// runs (so no run holds it in memory), the rest is written from the result, and nothing is
/// moved into place unless the run succeeds, [`check_finite`] holds and `recheck` (the output
/// folder's rule, again) holds. `confirm` runs after the run and before the writers: the other
/// engine's confirmation it gives is written with the rest (`summary.json` → `confirm`).
/// `progress` gets (engine step, total steps).
pub fn run_and_write(
    s: &Scenario,
    analytic: Analytic,
    clock: std::time::Instant,
    dir: &OutDir,
    recheck: impl FnOnce() -> Result<()>,
    confirm: impl FnOnce(&RunResult) -> Result<Option<crate::compare::confirm::Confirmation>>,
    progress: impl FnMut(usize, usize) + Send,
) -> Result<RunResult> {
    let mut out = None;
    dir.replace(|t| {
        let mut res = csv::stream_timeseries(&t.join("timeseries.csv"), |observe| {
            crate::pipeline::run_analysed(s, analytic, clock, progress, observe)
        })?;
        res.confirmation = confirm(&res)?;
        let (held, written) = rayon::join(|| check_finite(&res), || write_files(&res, t, true));
        held?;
        written?;
        recheck()?;
        out = Some(res);
        Ok(())
    })?;
    Ok(out.expect("a replace that succeeded ran its fill"))
}
