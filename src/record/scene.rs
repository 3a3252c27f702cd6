//! The 3D scene: the ground sized to the run, the reference path, the engine's track, the
//! marked points (labels only at inflexions and curvature extrema), the robot from the URDF
//! geometry at its engine pose with a ghost at the reference pose, contact-force arrows
//! coloured by η and slip markers.

use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rerun::{RecordingStream, RecordingStreamResult};

use super::geometry::{Rect, eta_rgb, labels};
use super::paths::{self, EntityPaths, MARKED_POINTS, REFERENCE_PATH_RGB, SLIP_RGB, rgb};
use crate::model::{Body, Shape, TriMesh};
use crate::pipeline::RunResult;
use crate::series::{MAX_DRAWN_POINTS, stride};

/// Height of the path lines above the ground, m (so the ground does not hide them).
const LINE_LIFT_M: f32 = 0.003;
/// Height of the engine's track, m: clearly above the reference path, or far from the eye the
/// two coincide in depth and the path hides the track.
const TRACK_LIFT_M: f32 = 0.03;

fn rgba(c: [f32; 4]) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
        (c[3] * 255.0) as u8,
    )
}

fn transform(iso: &Isometry3<f64>) -> rerun::Transform3D {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    rerun::Transform3D::from_translation_rotation(
        [t.x as f32, t.y as f32, t.z as f32],
        rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
    )
}

/// Grid spacing of the ground for a run of extent `size_m`, m.
pub(super) fn grid_spacing_m(size_m: f64) -> f64 {
    if size_m > 8.0 {
        1.0
    } else if size_m > 3.0 {
        0.5
    } else {
        0.25
    }
}

/// The ground: a grey plate over `extent` and a grid on it.
pub(super) fn log_ground(
    rec: &RecordingStream,
    p: &EntityPaths,
    extent: &Rect,
) -> RecordingStreamResult<()> {
    let step = grid_spacing_m(extent.size_m());
    let (x0, y0) = (
        (extent.x_min_m / step).floor() * step,
        (extent.y_min_m / step).floor() * step,
    );
    let (x1, y1) = (
        (extent.x_max_m / step).ceil() * step,
        (extent.y_max_m / step).ceil() * step,
    );
    let mut grid = Vec::new();
    let nx = ((x1 - x0) / step).round() as usize;
    let ny = ((y1 - y0) / step).round() as usize;
    for i in 0..=nx {
        let x = (x0 + i as f64 * step) as f32;
        grid.push(vec![[x, y0 as f32, 0.0], [x, y1 as f32, 0.0]]);
    }
    for j in 0..=ny {
        let y = (y0 + j as f64 * step) as f32;
        grid.push(vec![[x0 as f32, y, 0.0], [x1 as f32, y, 0.0]]);
    }
    rec.log_static(
        p.ground,
        &rerun::LineStrips3D::new(grid)
            .with_colors([rerun::Color::from_rgb(120, 120, 120)])
            .with_radii([rerun::Radius::new_ui_points(0.6)]),
    )?;
    let (a, b, c, d) = (x0 as f32, y0 as f32, x1 as f32, y1 as f32);
    rec.log_static(
        p.ground_plate,
        &rerun::Mesh3D::new([
            [a, b, -0.002],
            [c, b, -0.002],
            [c, d, -0.002],
            [a, d, -0.002],
        ])
        .with_triangle_indices([[0, 1, 2], [0, 2, 3]])
        .with_vertex_colors([rerun::Color::from_rgb(52, 56, 60); 4]),
    )
}

/// The reference path, the engine's track and the marked points.
pub(super) fn log_paths(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
) -> RecordingStreamResult<()> {
    let reference = &res.analytic.reference.samples;
    let every = stride(reference.len(), MAX_DRAWN_POINTS);
    let path_pts: Vec<[f32; 3]> = reference
        .iter()
        .step_by(every)
        .map(|s| [s.x_m as f32, s.y_m as f32, LINE_LIFT_M])
        .collect();
    rec.log_static(
        p.reference_path,
        &rerun::LineStrips3D::new([path_pts])
            .with_colors([rgb(REFERENCE_PATH_RGB)])
            .with_radii([rerun::Radius::new_ui_points(2.5)]),
    )?;
    let steps = &res.engine.steps;
    let every = stride(steps.len(), MAX_DRAWN_POINTS);
    let track: Vec<[f32; 3]> = steps
        .iter()
        .step_by(every)
        .map(|s| [s.position_m[0] as f32, s.position_m[1] as f32, TRACK_LIFT_M])
        .collect();
    rec.log_static(
        p.engine_track,
        &rerun::LineStrips3D::new([track])
            .with_colors([rerun::Color::from_rgb(255, 140, 40)])
            .with_radii([rerun::Radius::new_ui_points(1.5)]),
    )?;
    let feats = &res.analytic.features;
    if feats.is_empty() {
        return Ok(());
    }
    rec.log_static(
        p.features,
        &rerun::Points3D::new(feats.iter().map(|f| [f.x_m as f32, f.y_m as f32, 0.01]))
            .with_colors([rgb(MARKED_POINTS.dot_rgb)])
            .with_radii([rerun::Radius::new_ui_points(3.0)]),
    )?;
    let labels = labels(feats);
    if labels.is_empty() {
        return Ok(());
    }
    rec.log_static(
        p.feature_labels,
        &rerun::Points3D::new(
            labels
                .iter()
                .map(|l| [l.xy_m[0] as f32, l.xy_m[1] as f32, 0.01]),
        )
        .with_labels(labels.iter().map(|l| l.text.clone()))
        .with_colors([rgb(MARKED_POINTS.label_rgb)])
        .with_radii([rerun::Radius::new_ui_points(5.0)]),
    )
}

/// Most steps whose slip points the 3D view shows (thinned by [`stride`], the one rule).
const MAX_SLIP_STEPS: usize = 20_000;

/// Every slip point of the run, at the slipping wheel's contact (static, so they show at any
/// time).
pub(super) fn log_slip(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
    slipping: &[[bool; 2]],
) -> RecordingStreamResult<()> {
    let robot = &res.scenario.robot;
    let mut points: Vec<[f32; 3]> = Vec::new();
    let every = stride(slipping.len(), MAX_SLIP_STEPS);
    for (k, m) in slipping.iter().enumerate().step_by(every) {
        for (w, wheel) in [&robot.left, &robot.right].into_iter().enumerate() {
            if m[w] {
                let at = world_from_robot(res, k) * Point3::from(wheel.center_m);
                points.push([at.x as f32, at.y as f32, 0.01]);
            }
        }
    }
    if points.is_empty() {
        return Ok(());
    }
    rec.log_static(
        p.slip_markers,
        &rerun::Points3D::new(points)
            .with_colors([rgb(SLIP_RGB)])
            .with_radii([rerun::Radius::new_ui_points(4.0)]),
    )
}

/// The robot's (or the ghost's) shapes, static in their bodies' frames.
pub(super) fn log_shapes(
    rec: &RecordingStream,
    res: &RunResult,
    root: &str,
    ghost: bool,
) -> RecordingStreamResult<()> {
    for (k, v) in res.scenario.robot.visuals.iter().enumerate() {
        if ghost && v.body != Body::Chassis {
            continue;
        }
        let path = paths::visual_shape(root, v.body, &v.link, k);
        let color = if ghost { [0.3, 0.6, 1.0, 0.35] } else { v.rgba };
        rec.log_static(path.clone(), &transform(&v.body_from_shape))?;
        match v.shape {
            Shape::Box { half_extents_m: h } => rec.log_static(
                path,
                &rerun::Boxes3D::from_half_sizes([[h.x as f32, h.y as f32, h.z as f32]])
                    .with_colors([rgba(color)])
                    .with_fill_mode(rerun::FillMode::Solid),
            )?,
            Shape::Cylinder { radius_m, length_m } => rec.log_static(
                path,
                &rerun::Cylinders3D::from_lengths_and_radii([length_m as f32], [radius_m as f32])
                    .with_colors([rgba(color)])
                    .with_fill_mode(rerun::FillMode::Solid),
            )?,
            Shape::Sphere { radius_m } => rec.log_static(
                path,
                &rerun::Ellipsoids3D::from_radii([radius_m as f32])
                    .with_colors([rgba(color)])
                    .with_fill_mode(rerun::FillMode::Solid),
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
            Shape::Triangles(ref mesh) => log_triangles(rec, &path, mesh, color)?,
        }
    }
    Ok(())
}

/// A mesh file (STL, OBJ, glTF, GLB) drawn as it is, scaled; a file that cannot be read or
/// parsed now (it did when the URDF was loaded) is left out.
fn log_mesh(
    rec: &RecordingStream,
    path: &str,
    file: &Path,
    scale: [f64; 3],
    color: [f32; 4],
) -> RecordingStreamResult<()> {
    // Only bytes that parse as the mesh their name says are logged (never a file's raw bytes).
    let Ok(bytes) = crate::model::drawable_bytes(file) else {
        return Ok(());
    };
    let asset = rerun::Asset3D::from_file_contents(
        bytes,
        rerun::components::MediaType::guess_from_path(file),
    );
    let child = paths::mesh(path);
    rec.log_static(
        child.clone(),
        &rerun::Transform3D::from_scale(scale.map(|v| v as f32)),
    )?;
    rec.log_static(child, &asset.with_albedo_factor(rgba(color).0))
}

/// Triangles read from a mesh file (COLLADA) drawn as a `Mesh3D`, scaled.
fn log_triangles(
    rec: &RecordingStream,
    path: &str,
    mesh: &TriMesh,
    color: [f32; 4],
) -> RecordingStreamResult<()> {
    let child = paths::mesh(path);
    rec.log_static(
        child.clone(),
        &rerun::Transform3D::from_scale(mesh.scale_xyz.map(|v| v as f32)),
    )?;
    rec.log_static(
        child,
        &rerun::Mesh3D::new(mesh.vertices.iter().copied())
            .with_triangle_indices(mesh.triangles.iter().copied())
            .with_vertex_normals(vertex_normals(mesh))
            .with_albedo_factor(rgba(color).0),
    )
}

/// Per-vertex normals, the area-weighted mean of the faces around each vertex (for shading).
fn vertex_normals(mesh: &TriMesh) -> Vec<[f32; 3]> {
    let v = |i: u32| Vector3::from(mesh.vertices[i as usize].map(f64::from));
    let mut sum = vec![Vector3::<f64>::zeros(); mesh.vertices.len()];
    for t in &mesh.triangles {
        if t.iter().any(|&i| i as usize >= mesh.vertices.len()) {
            continue;
        }
        let n = (v(t[1]) - v(t[0])).cross(&(v(t[2]) - v(t[0])));
        for &i in t {
            sum[i as usize] += n;
        }
    }
    sum.into_iter()
        .map(|n| {
            let n = n.try_normalize(1e-30).unwrap_or_else(Vector3::z);
            [n.x as f32, n.y as f32, n.z as f32]
        })
        .collect()
}

/// The robot's engine pose at step `k`, world from chassis frame.
pub(super) fn world_from_robot(res: &RunResult, k: usize) -> Isometry3<f64> {
    let s = &res.engine.steps[k];
    Isometry3::from_parts(
        Translation3::new(s.position_m[0], s.position_m[1], s.axle_height_m),
        UnitQuaternion::from_euler_angles(s.roll_pitch_rad[0], s.roll_pitch_rad[1], s.theta_rad),
    )
}

/// One 3D frame at step `k`: robot, wheels turned by `wheel_angle_rad`, ghost, contact forces.
pub(super) fn log_frame(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
    k: usize,
    wheel_angle_rad: [f64; 2],
) -> RecordingStreamResult<()> {
    let s = &res.engine.steps[k];
    let robot = &res.scenario.robot;
    let world_from_robot = world_from_robot(res, k);
    rec.log(
        paths::body(p.robot, Body::Chassis),
        &transform(&world_from_robot),
    )?;
    for (i, (body, w)) in [
        (Body::LeftWheel, &robot.left),
        (Body::RightWheel, &robot.right),
    ]
    .into_iter()
    .enumerate()
    {
        let iso = world_from_robot
            * Isometry3::from_parts(
                Translation3::from(w.center_m),
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), wheel_angle_rad[i]),
            );
        rec.log(paths::body(p.robot, body), &transform(&iso))?;
    }
    let rf = &res.analytic.reference.samples[k];
    let ghost = Isometry3::from_parts(
        Translation3::new(rf.x_m, rf.y_m, robot.left.radius_m),
        UnitQuaternion::from_euler_angles(0.0, 0.0, rf.theta_rad),
    );
    rec.log(paths::body(p.ghost, Body::Chassis), &transform(&ghost))?;
    let t = world_from_robot.translation.vector;
    rec.log(
        p.robot_marker,
        &rerun::Points3D::new([[t.x as f32, t.y as f32, (t.z + 0.25) as f32]])
            .with_colors([rerun::Color::from_unmultiplied_rgba(255, 215, 0, 220)])
            .with_radii([rerun::Radius::new_ui_points(7.0)]),
    )?;
    let (c, sn) = (s.theta_rad.cos(), s.theta_rad.sin());
    let (mut origins, mut vectors, mut colors) = (Vec::new(), Vec::new(), Vec::new());
    for (i, w) in [&robot.left, &robot.right].into_iter().enumerate() {
        let at = world_from_robot * Point3::from(w.center_m);
        let contact = [at.x as f32, at.y as f32, 0.0];
        let (fl, ft) = (s.friction_longitudinal_n[i], s.friction_lateral_n[i]);
        let scale = 0.02;
        origins.push(contact);
        vectors.push([
            ((fl * c - ft * sn) * scale) as f32,
            ((fl * sn + ft * c) * scale) as f32,
            (s.normal_n[i] * 0.002) as f32,
        ]);
        colors.push(rgb(eta_rgb(s.eta[i])));
    }
    rec.log(
        p.contact_forces,
        &rerun::Arrows3D::from_vectors(vectors)
            .with_origins(origins)
            .with_colors(colors)
            .with_radii([rerun::Radius::new_ui_points(2.0)]),
    )?;
    Ok(())
}
