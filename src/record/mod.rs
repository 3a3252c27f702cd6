//! The Rerun recording (the only user of the rerun SDK), written with a blueprint that opens on
//! the story of a run:
//! - a 3D view framing the run: the robot (drawn from the URDF geometry at its engine pose,
//!   with a yellow marker of fixed screen size above it, with a ghost at the reference pose and
//!   contact-force arrows coloured by η) over a ground sized to the run, labels only at
//!   inflexions and curvature extrema;
//! - a top-down map: reference path, engine track coloured by η, slip points, marked points,
//!   the robot's footprint now;
//! - time series grouped as the story (torques, η with η = 1, slip speed with the threshold,
//!   normal loads; the kinematics on a second tab), legends in an empty corner;
//! - the per-point table (ρ, predicted and engine η, slip speed) as a Markdown document.
//!
//! Slip markers use the comparison's engine slip intervals (threshold and
//! `slip.min_duration_s`), the same intervals the verdict counts.
//!
//! Everything here but the per-point table (which `report.md` shares) is behind the `record`
//! cargo feature (on by default): a build without it has no rerun SDK and writes no recording.

#[cfg(feature = "record")]
mod blueprint;
#[cfg(feature = "record")]
mod geometry;
#[cfg(feature = "record")]
mod layout;
#[cfg(feature = "record")]
mod map;
#[cfg(feature = "record")]
mod paths;
#[cfg(feature = "record")]
mod plots;
#[cfg(all(test, feature = "record"))]
mod read;
#[cfg(feature = "record")]
mod scene;
mod table;
#[cfg(all(test, feature = "record"))]
mod tests;

#[cfg(feature = "record")]
use std::path::Path;

#[cfg(feature = "record")]
use rerun::{RecordingStream, RecordingStreamBuilder, RecordingStreamResult};

#[cfg(feature = "record")]
use geometry::in_intervals;
#[cfg(feature = "record")]
use paths::EntityPaths;
pub(crate) use table::{STORY_KINDS, points_table};

#[cfg(feature = "record")]
use crate::error::{Error, Result};
#[cfg(feature = "record")]
use crate::pipeline::RunResult;

/// Whether this build writes recordings (the `record` cargo feature).
pub const ENABLED: bool = cfg!(feature = "record");

/// The recording's timeline.
pub const TIMELINE: &str = "sim_time";
/// Period of the 3D frames, s.
#[cfg(feature = "record")]
const FRAME_PERIOD_S: f64 = 1.0 / 30.0;

#[cfg(feature = "record")]
fn err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::write(path, format!("rerun: {e}"))
}

/// Writes the recording of a run to `path` (an `.rrd`).
#[cfg(feature = "record")]
pub fn write_recording(res: &RunResult, path: &Path) -> Result<()> {
    let rec = RecordingStreamBuilder::new("cosim")
        .recording_name(res.scenario.name.clone())
        .save(path)
        .map_err(|e| err(path, e))?;
    log_all(&rec, res).map_err(|e| err(path, e))?;
    rec.flush_blocking().map_err(|e| err(path, e))?;
    drop(rec);
    Ok(())
}

/// Per engine step and wheel, whether the comparison counts the wheel as slipping then.
#[cfg(feature = "record")]
pub(crate) fn slip_mask(res: &RunResult) -> Vec<[bool; 2]> {
    let times: Vec<f64> = res.engine.steps.iter().map(|s| s.t_s).collect();
    let [l, r] = [0, 1].map(|w| in_intervals(&times, &res.comparison.slip[w].engine));
    l.into_iter().zip(r).map(|(a, b)| [a, b]).collect()
}

#[cfg(feature = "record")]
fn log_all(rec: &RecordingStream, res: &RunResult) -> RecordingStreamResult<()> {
    let p = EntityPaths::default();
    let extent = geometry::run_extent(res);
    let slipping = slip_mask(res);
    rec.log_static(paths::WORLD, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    scene::log_ground(rec, &p, &extent)?;
    scene::log_paths(rec, res, &p)?;
    scene::log_shapes(rec, res, p.robot, false)?;
    scene::log_shapes(rec, res, p.ghost, true)?;
    map::log_map(rec, res, &p, &slipping)?;
    log_table(rec, res, &p)?;
    scene::log_slip(rec, res, &p, &slipping)?;
    log_frames(rec, res, &p)?;
    let groups = plots::log_series(rec, res)?;
    let inputs = layout::LayoutInputs {
        extent,
        duration_s: res.engine.steps.last().map_or(0.0, |s| s.t_s),
        groups: &groups,
    };
    layout::send_blueprint(rec, &inputs)
}

/// The 3D frames and the robot on the map, every [`FRAME_PERIOD_S`].
#[cfg(feature = "record")]
fn log_frames(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
) -> RecordingStreamResult<()> {
    let n = res
        .engine
        .steps
        .len()
        .min(res.analytic.reference.samples.len())
        .min(res.analytic.prediction.samples.len());
    let dt = res.scenario.trajectory.dt_s;
    let frame_every = crate::series::samples_per_period(FRAME_PERIOD_S, dt);
    let mut wheel_angle_rad = [0.0f64; 2];
    for k in 0..n {
        let s = &res.engine.steps[k];
        for (angle, speed) in wheel_angle_rad.iter_mut().zip(s.wheel_speed_radps) {
            *angle += speed * dt;
        }
        if k % frame_every != 0 && k + 1 != n {
            continue;
        }
        rec.set_duration_secs(TIMELINE, s.t_s);
        scene::log_frame(rec, res, p, k, wheel_angle_rad)?;
        map::log_robot(rec, res, p, k)?;
    }
    Ok(())
}

/// The per-point table as a Markdown document ([`verdicts_markdown`]).
#[cfg(feature = "record")]
fn log_table(rec: &RecordingStream, res: &RunResult, p: &EntityPaths) -> RecordingStreamResult<()> {
    let md = verdicts_markdown(res);
    rec.log_static(p.points_table, &rerun::TextDocument::from_markdown(md))
}

/// The recording's text view: the path's verdict (its title), the agreement's, then the engine
/// slip intervals and the per-point table.
#[cfg(feature = "record")]
fn verdicts_markdown(res: &RunResult) -> String {
    let c = &res.comparison;
    let mut md = format!(
        "# {}: path {}\n\n{}\n\n{}\n\n## Marked points\n\nPredicted slip: **{}**, engine slip: **{}** (threshold and \
         min. duration {:.3} s). η = 1 is the friction limit.\n\n",
        res.scenario.name,
        c.path.outcome.word(),
        c.path.headline(Some(&res.critical.speed_words())),
        c.agreement_words(),
        if c.predicted_slip { "yes" } else { "no" },
        if c.engine_slip { "yes" } else { "no" },
        res.scenario.slip.min_duration_s
    );
    for sc in &c.slip {
        let spans: Vec<String> = sc
            .engine
            .iter()
            .map(|i| format!("{:.3}–{:.3} s", i.start_s, i.end_s))
            .collect();
        if !spans.is_empty() {
            md += &format!("- engine slip, {} wheel: {}\n", sc.wheel, spans.join(", "));
        }
    }
    md += "\n";
    md += &points_table(&c.features, STORY_KINDS)
        .unwrap_or_else(|| "No inflexions, knots or curvature extrema on this path.\n".into());
    md
}
