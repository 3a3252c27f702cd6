//! The Rerun recording (the only user of the rerun SDK): a 3D view of the ground, the reference
//! path, the engine's track, the robot from the URDF geometry at its engine pose with a ghost at
//! the reference pose, contact-force arrows coloured by η and slip markers; time series of both
//! sides; and a default blueprint that lays them out.

mod paths;

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rerun::blueprint::{Blueprint, Horizontal, Spatial3DView, TimeSeriesView, Vertical};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};

pub use paths::EntityPaths;
use paths::{PLOTS, SeriesSpec};

use crate::error::{Error, Result};
use crate::model::{Body, Shape};
use crate::pipeline::RunResult;

/// The recording's timeline.
pub const TIMELINE: &str = "sim_time";
/// Period of the 3D frames, s.
const FRAME_PERIOD_S: f64 = 1.0 / 30.0;
/// Period of the time-series rows, s.
const SERIES_PERIOD_S: f64 = 0.005;

fn err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::write(path, format!("rerun: {e}"))
}

fn blueprint() -> Blueprint {
    let series = |name: &str, origin: &str| {
        TimeSeriesView::new(name)
            .with_origin(origin.to_string())
            .into()
    };
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("robot and path")
            .with_origin("world")
            .into(),
        Vertical::new([
            series("V (m/s)", "plots/speed"),
            series("Omega (rad/s)", "plots/yaw_rate"),
            series("Omega dot (rad/s^2)", "plots/yaw_accel"),
            series("wheel torque (N m)", "plots/torque"),
        ])
        .into(),
        Vertical::new([
            series("normal load (N)", "plots/normal_load"),
            series("friction utilisation eta", "plots/eta"),
            series("slip speed (m/s)", "plots/slip_speed"),
        ])
        .into(),
    ]))
}

fn rgba(c: [f32; 4]) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
        (c[3] * 255.0) as u8,
    )
}

/// Green (η = 0) through yellow to red (η ≥ 1).
fn eta_color(eta: f64) -> rerun::Color {
    let e = eta.clamp(0.0, 1.0) as f32;
    let (r, g) = if e < 0.5 {
        (2.0 * e, 1.0)
    } else {
        (1.0, 2.0 - 2.0 * e)
    };
    rerun::Color::from_rgb((r * 255.0) as u8, (g * 200.0) as u8, 40)
}

fn transform(iso: &Isometry3<f64>) -> rerun::Transform3D {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    rerun::Transform3D::from_translation_rotation(
        [t.x as f32, t.y as f32, t.z as f32],
        rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
    )
}

fn log_shapes(
    rec: &RecordingStream,
    res: &RunResult,
    root: &str,
    ghost: bool,
) -> std::result::Result<(), rerun::RecordingStreamError> {
    for (k, v) in res.scenario.robot.visuals.iter().enumerate() {
        let body = match v.body {
            Body::Chassis => "chassis",
            Body::LeftWheel => "left_wheel",
            Body::RightWheel => "right_wheel",
        };
        if ghost && v.body != Body::Chassis {
            continue;
        }
        let path = format!("{root}/{body}/{}_{k}", v.link);
        let mut color = v.rgba;
        if ghost {
            color = [0.3, 0.6, 1.0, 0.35];
        }
        rec.log_static(path.clone(), &transform(&v.body_from_shape))?;
        match v.shape {
            Shape::Box { half_extents_m: h } => rec.log_static(
                path,
                &rerun::Boxes3D::from_half_sizes([[h.x as f32, h.y as f32, h.z as f32]])
                    .with_colors([rgba(color)]),
            )?,
            Shape::Cylinder { radius_m, length_m } => rec.log_static(
                path,
                &rerun::Cylinders3D::from_lengths_and_radii([length_m as f32], [radius_m as f32])
                    .with_colors([rgba(color)]),
            )?,
            Shape::Sphere { radius_m } => rec.log_static(
                path,
                &rerun::Ellipsoids3D::from_radii([radius_m as f32]).with_colors([rgba(color)]),
            )?,
            Shape::Capsule { radius_m, length_m } => rec.log_static(
                path,
                &rerun::Capsules3D::from_lengths_and_radii([length_m as f32], [radius_m as f32])
                    .with_translations([[0.0, 0.0, -0.5 * length_m as f32]])
                    .with_colors([rgba(color)]),
            )?,
            Shape::Mesh {
                path: ref file,
                scale,
            } => log_mesh(rec, &path, file, scale, color)?,
        }
    }
    Ok(())
}

/// A mesh file (STL, OBJ, glTF, GLB) drawn as it is, scaled; a file that cannot be read now (it
/// resolved when the URDF was loaded) is left out.
fn log_mesh(
    rec: &RecordingStream,
    path: &str,
    file: &Path,
    scale: [f64; 3],
    color: [f32; 4],
) -> std::result::Result<(), rerun::RecordingStreamError> {
    let Ok(asset) = rerun::Asset3D::from_file_path(file) else {
        return Ok(());
    };
    let child = format!("{path}/mesh");
    rec.log_static(
        child.clone(),
        &rerun::Transform3D::from_scale(scale.map(|v| v as f32)),
    )?;
    rec.log_static(child, &asset.with_albedo_factor(rgba(color).0))
}

/// Writes the recording of a run to `path` (an `.rrd`).
pub fn write_recording(res: &RunResult, path: &Path) -> Result<()> {
    let rec = RecordingStreamBuilder::new("cosim")
        .recording_name(res.scenario.name.clone())
        .with_blueprint(blueprint())
        .save(path)
        .map_err(|e| err(path, e))?;
    log_all(&rec, res).map_err(|e| err(path, e))?;
    rec.flush_blocking().map_err(|e| err(path, e))?;
    drop(rec);
    Ok(())
}

fn log_all(
    rec: &RecordingStream,
    res: &RunResult,
) -> std::result::Result<(), rerun::RecordingStreamError> {
    let p = EntityPaths::default();
    let reference = &res.analytic.reference.samples;
    let steps = &res.engine.steps;
    let dyns = &res.analytic.prediction.samples;
    let n = steps.len().min(reference.len()).min(dyns.len());
    rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    // Ground: a grid around the path.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for s in reference {
        lo = [lo[0].min(s.x_m), lo[1].min(s.y_m)];
        hi = [hi[0].max(s.x_m), hi[1].max(s.y_m)];
    }
    let (x0, y0, x1, y1) = (
        (lo[0] - 0.5).floor(),
        (lo[1] - 0.5).floor(),
        (hi[0] + 0.5).ceil(),
        (hi[1] + 0.5).ceil(),
    );
    let mut grid = Vec::new();
    let mut x = x0;
    while x <= x1 {
        grid.push(vec![[x as f32, y0 as f32, 0.0], [x as f32, y1 as f32, 0.0]]);
        x += 0.5;
    }
    let mut y = y0;
    while y <= y1 {
        grid.push(vec![[x0 as f32, y as f32, 0.0], [x1 as f32, y as f32, 0.0]]);
        y += 0.5;
    }
    rec.log_static(
        p.ground,
        &rerun::LineStrips3D::new(grid).with_colors([rerun::Color::from_rgb(90, 90, 90)]),
    )?;
    let path_pts: Vec<[f32; 3]> = reference
        .iter()
        .step_by(10)
        .map(|s| [s.x_m as f32, s.y_m as f32, 0.001])
        .collect();
    rec.log_static(
        p.reference_path,
        &rerun::LineStrips3D::new([path_pts]).with_colors([rerun::Color::from_rgb(80, 140, 255)]),
    )?;
    let track: Vec<[f32; 3]> = steps
        .iter()
        .step_by(10)
        .map(|s| [s.position_m[0] as f32, s.position_m[1] as f32, 0.002])
        .collect();
    rec.log_static(
        p.engine_track,
        &rerun::LineStrips3D::new([track]).with_colors([rerun::Color::from_rgb(255, 140, 40)]),
    )?;
    let feats = &res.analytic.features;
    if !feats.is_empty() {
        rec.log_static(
            p.features,
            &rerun::Points3D::new(feats.iter().map(|f| [f.x_m as f32, f.y_m as f32, 0.01]))
                .with_labels(feats.iter().map(|f| match f.radius_m {
                    Some(r) => format!("{} rho={r:.3} m", f.label),
                    None => format!("{} (straight)", f.label),
                }))
                .with_radii([0.02]),
        )?;
    }
    log_shapes(rec, res, p.robot, false)?;
    log_shapes(rec, res, p.ghost, true)?;

    let robot = &res.scenario.robot;
    let r = robot.left.radius_m;
    let frame_every = ((FRAME_PERIOD_S / res.scenario.trajectory.dt_s).round() as usize).max(1);
    let mut wheel_angle = [0.0f64; 2];
    let dt = res.scenario.trajectory.dt_s;
    let mut slip_points: Vec<[f32; 3]> = Vec::new();
    for k in 0..n {
        let s = &steps[k];
        for (angle, speed) in wheel_angle.iter_mut().zip(s.wheel_speed_radps) {
            *angle += speed * dt;
        }
        if k % frame_every != 0 && k + 1 != n {
            continue;
        }
        rec.set_duration_secs(TIMELINE, s.t_s);
        let world_from_robot = Isometry3::from_parts(
            Translation3::new(s.position_m[0], s.position_m[1], s.axle_height_m),
            UnitQuaternion::from_euler_angles(
                s.roll_pitch_rad[0],
                s.roll_pitch_rad[1],
                s.theta_rad,
            ),
        );
        rec.log(
            format!("{}/chassis", p.robot),
            &transform(&world_from_robot),
        )?;
        for (i, (name, w)) in [("left_wheel", &robot.left), ("right_wheel", &robot.right)]
            .into_iter()
            .enumerate()
        {
            let iso = world_from_robot
                * Isometry3::from_parts(
                    Translation3::from(w.center_m),
                    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), wheel_angle[i]),
                );
            rec.log(format!("{}/{name}", p.robot), &transform(&iso))?;
        }
        let rf = &reference[k];
        let ghost = Isometry3::from_parts(
            Translation3::new(rf.x_m, rf.y_m, r),
            UnitQuaternion::from_euler_angles(0.0, 0.0, rf.theta_rad),
        );
        rec.log(format!("{}/chassis", p.ghost), &transform(&ghost))?;
        let (c, sn) = (s.theta_rad.cos(), s.theta_rad.sin());
        let mut origins = Vec::new();
        let mut vectors = Vec::new();
        let mut colors = Vec::new();
        for (i, w) in [&robot.left, &robot.right].into_iter().enumerate() {
            let at = world_from_robot * nalgebra::Point3::from(w.center_m);
            let contact = [at.x as f32, at.y as f32, 0.0];
            let (fl, ft) = (s.friction_longitudinal_n[i], s.friction_lateral_n[i]);
            let scale = 0.02;
            origins.push(contact);
            vectors.push([
                ((fl * c - ft * sn) * scale) as f32,
                ((fl * sn + ft * c) * scale) as f32,
                (s.normal_n[i] * 0.002) as f32,
            ]);
            colors.push(eta_color(s.eta[i]));
            let threshold = res.scenario.slip.threshold_mps(rf.v_mps);
            if s.slip_speed_mps[i] > threshold {
                slip_points.push(contact);
            }
        }
        rec.log(
            p.contact_forces,
            &rerun::Arrows3D::from_vectors(vectors)
                .with_origins(origins)
                .with_colors(colors),
        )?;
        if !slip_points.is_empty() {
            rec.log(
                p.slip_markers,
                &rerun::Points3D::new(slip_points.iter().copied())
                    .with_colors([rerun::Color::from_rgb(230, 30, 30)])
                    .with_radii([0.015]),
            )?;
        }
    }

    // Time series, columnar.
    let every = ((SERIES_PERIOD_S / dt).round() as usize).max(1);
    let idx: Vec<usize> = (0..n).step_by(every).collect();
    let times: Vec<f64> = idx.iter().map(|&k| steps[k].t_s).collect();
    for spec in PLOTS {
        let values: Vec<f64> = idx
            .iter()
            .map(|&k| (spec.value)(&reference[k], &dyns[k], &steps[k]))
            .collect();
        send_series(rec, spec, &times, values)?;
    }
    Ok(())
}

fn send_series(
    rec: &RecordingStream,
    spec: &SeriesSpec,
    times: &[f64],
    values: Vec<f64>,
) -> std::result::Result<(), rerun::RecordingStreamError> {
    rec.log_static(
        spec.path,
        &rerun::SeriesLines::new().with_names([spec.name]),
    )?;
    let time = TimeColumn::new_duration_secs(TIMELINE, times.iter().copied());
    let values: Vec<f64> = values
        .into_iter()
        .map(|v| if v.is_finite() { v } else { f64::NAN })
        .collect();
    rec.send_columns(
        spec.path,
        [time],
        rerun::Scalars::new(values).columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// What a recording holds, read back with rerun's own decoder.
#[derive(Debug, Clone, Default)]
pub struct RecordingContents {
    /// Rows per entity path of the recording store (not the blueprint).
    pub rows_per_entity: std::collections::BTreeMap<String, usize>,
    /// Whether a blueprint store was found.
    pub has_blueprint: bool,
}

/// Decodes an `.rrd` file and counts the rows logged per entity path.
pub fn read_recording(path: &Path) -> Result<RecordingContents> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut out = RecordingContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| Error::invalid(path, "rrd", format!("cannot decode: {e}")))?;
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            if store.kind() == rerun::StoreKind::Blueprint {
                out.has_blueprint = true;
                continue;
            }
            let chunk = Chunk::from_arrow_msg(&arrow)
                .map_err(|e| Error::invalid(path, "rrd", format!("bad chunk: {e}")))?;
            *out.rows_per_entity
                .entry(chunk.entity_path().to_string())
                .or_default() += chunk.num_rows();
        }
    }
    Ok(out)
}
