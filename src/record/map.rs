//! The top-down map (a 2D view, like the paper's Fig. 4): the reference path, the engine's
//! track coloured by its η (green → red), every slip point of the run, the marked points and
//! the robot's footprint at the current time.
//!
//! 2D views draw y downwards; the map is logged with y negated so that it reads like the
//! ground seen from above (x right, y up).

use rerun::{RecordingStream, RecordingStreamResult};

use super::geometry::{Rect, eta_rgb, footprint, footprint_outline, labels};
use super::paths::{EntityPaths, MARKED_POINTS, REFERENCE_PATH_RGB, SLIP_RGB, rgb};
use crate::pipeline::RunResult;
use crate::series::{MAX_DRAWN_POINTS, stride};

/// Map coordinates of a ground point (x, y), m.
pub(super) fn to_map(x_m: f64, y_m: f64) -> [f32; 2] {
    [x_m as f32, -y_m as f32]
}

/// The map's visible range for the run's `extent`: (x range, y range) in map coordinates.
pub(super) fn map_bounds(extent: &Rect) -> ([f64; 2], [f64; 2]) {
    (
        [extent.x_min_m, extent.x_max_m],
        [-extent.y_max_m, -extent.y_min_m],
    )
}

/// Most segments drawn for the engine's track.
const TRACK_SEGMENTS: usize = 3000;

/// Everything static on the map: paths, slip points, marked points.
pub(super) fn log_map(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
    slipping: &[[bool; 2]],
) -> RecordingStreamResult<()> {
    let reference = &res.analytic.reference.samples;
    let every = stride(reference.len(), MAX_DRAWN_POINTS);
    let path: Vec<[f32; 2]> = reference
        .iter()
        .step_by(every)
        .map(|s| to_map(s.x_m, s.y_m))
        .collect();
    rec.log_static(
        p.map_reference_path,
        &rerun::LineStrips2D::new([path])
            .with_colors([rgb(REFERENCE_PATH_RGB)])
            .with_radii([rerun::Radius::new_ui_points(1.5)])
            .with_draw_order(1.0),
    )?;
    log_track(rec, res, p)?;
    let slip_points: Vec<[f32; 2]> = res
        .engine
        .steps
        .iter()
        .zip(slipping)
        .filter(|(_, s)| s[0] || s[1])
        .map(|(s, _)| to_map(s.position_m[0], s.position_m[1]))
        .collect();
    if !slip_points.is_empty() {
        rec.log_static(
            p.map_slip_markers,
            &rerun::Points2D::new(thin(&slip_points, TRACK_SEGMENTS))
                .with_colors([rgb(SLIP_RGB)])
                .with_radii([rerun::Radius::new_ui_points(5.0)])
                .with_draw_order(3.0),
        )?;
    }
    log_features(rec, res, p)
}

fn thin<T: Copy>(v: &[T], most: usize) -> Vec<T> {
    let every = stride(v.len(), most);
    v.iter().step_by(every).copied().collect()
}

/// The engine's track as short segments, each coloured by the larger η of the two wheels.
fn log_track(rec: &RecordingStream, res: &RunResult, p: &EntityPaths) -> RecordingStreamResult<()> {
    let steps = &res.engine.steps;
    if steps.len() < 2 {
        return Ok(());
    }
    let every = stride(steps.len(), TRACK_SEGMENTS);
    let picked: Vec<usize> = (0..steps.len())
        .step_by(every)
        .chain([steps.len() - 1])
        .collect();
    let mut strips = Vec::new();
    let mut colors = Vec::new();
    for w in picked.windows(2) {
        let (a, b) = (&steps[w[0]], &steps[w[1]]);
        strips.push(vec![
            to_map(a.position_m[0], a.position_m[1]),
            to_map(b.position_m[0], b.position_m[1]),
        ]);
        let eta = steps[w[0]..=w[1]]
            .iter()
            .map(|s| s.eta[0].max(s.eta[1]))
            .fold(0.0, f64::max);
        let [r, g, bl] = eta_rgb(eta);
        colors.push(rerun::Color::from_rgb(r, g, bl));
    }
    rec.log_static(
        p.map_engine_track,
        &rerun::LineStrips2D::new(strips)
            .with_colors(colors)
            .with_radii([rerun::Radius::new_ui_points(3.0)])
            .with_draw_order(2.0),
    )
}

fn log_features(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
) -> RecordingStreamResult<()> {
    let feats = &res.analytic.features;
    if feats.is_empty() {
        return Ok(());
    }
    rec.log_static(
        p.map_features,
        &rerun::Points2D::new(feats.iter().map(|f| to_map(f.x_m, f.y_m)))
            .with_colors([rgb(MARKED_POINTS.dot_rgb)])
            .with_radii([rerun::Radius::new_ui_points(3.0)])
            .with_draw_order(4.0),
    )?;
    let labels = labels(feats);
    if labels.is_empty() {
        return Ok(());
    }
    rec.log_static(
        p.map_feature_labels,
        &rerun::Points2D::new(labels.iter().map(|l| to_map(l.xy_m[0], l.xy_m[1])))
            .with_labels(labels.iter().map(|l| l.text.clone()))
            .with_colors([rgb(MARKED_POINTS.label_rgb)])
            .with_radii([rerun::Radius::new_ui_points(4.0)])
            .with_draw_order(5.0),
    )
}

/// The robot on the map at step `k`: its footprint and a marker of fixed screen size.
pub(super) fn log_robot(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
    k: usize,
) -> RecordingStreamResult<()> {
    let s = &res.engine.steps[k];
    let fp = footprint(&res.scenario.robot);
    let outline: Vec<Vec<[f32; 2]>> =
        footprint_outline(&fp, s.position_m[0], s.position_m[1], s.theta_rad)
            .into_iter()
            .map(|strip| strip.into_iter().map(|[x, y]| to_map(x, y)).collect())
            .collect();
    rec.log(
        p.map_robot_footprint,
        &rerun::LineStrips2D::new(outline)
            .with_colors([rerun::Color::from_rgb(255, 255, 255)])
            .with_radii([rerun::Radius::new_ui_points(1.5)])
            .with_draw_order(6.0),
    )?;
    rec.log(
        p.map_robot_marker,
        &rerun::Points2D::new([to_map(s.position_m[0], s.position_m[1])])
            .with_colors([rerun::Color::from_unmultiplied_rgba(255, 215, 0, 200)])
            .with_radii([rerun::Radius::new_ui_points(7.0)])
            .with_draw_order(0.5),
    )
}
