//! The lowest point of a link's collision geometry at rest (sphere, box, cylinder, capsule,
//! mesh), in the root frame: where a caster touches the ground.

use nalgebra::{Isometry3, Point3, Vector3};

use super::Converter;
use super::tree::{Tree, iso};
use crate::error::Result;
use crate::model::mesh;

/// Points of a geometry within this of its lowest point count as its lowest points (a face that
/// is flat to within this is a face), m.
const FLAT_TOLERANCE_M: f64 = 1e-4;
/// The ball that stands in for a caster whose shape has no radius of its own (a mesh), m.
const MESH_CASTER_BALL_M: f64 = 0.01;

/// The lowest point(s) of some geometry in the root frame.
#[derive(Debug, Clone)]
pub(super) struct Lowest {
    pub(super) z_m: f64,
    /// The mean of the points within [`FLAT_TOLERANCE_M`] of `z_m`.
    pub(super) point_m: Vector3<f64>,
    /// A radius for the ball that stands in for it, m.
    pub(super) ball_radius_m: f64,
    /// What the geometry is, in words.
    pub(super) words: String,
}

impl Lowest {
    pub(super) fn of_points(
        points: &[Vector3<f64>],
        ball_radius_m: f64,
        words: String,
    ) -> Option<Lowest> {
        let z_m = points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let low: Vec<&Vector3<f64>> = points
            .iter()
            .filter(|p| p.z <= z_m + FLAT_TOLERANCE_M)
            .collect();
        if low.is_empty() {
            return None;
        }
        let mean = low.iter().fold(Vector3::zeros(), |a, p| a + **p) / low.len() as f64;
        Some(Lowest {
            z_m,
            point_m: Vector3::new(mean.x, mean.y, z_m),
            ball_radius_m,
            words,
        })
    }

    /// The lower of two, or both merged when they are level.
    pub(super) fn merge(a: Option<Lowest>, b: Lowest) -> Lowest {
        match a {
            None => b,
            Some(a) if (a.z_m - b.z_m).abs() <= FLAT_TOLERANCE_M => Lowest {
                z_m: a.z_m.min(b.z_m),
                point_m: 0.5 * (a.point_m + b.point_m),
                ball_radius_m: a.ball_radius_m.min(b.ball_radius_m),
                words: format!("{} + {}", a.words, b.words),
            },
            Some(a) if a.z_m < b.z_m => a,
            Some(_) => b,
        }
    }
}

/// A point given in the collision frame, in the root frame.
fn at(pose: &Isometry3<f64>, p: Vector3<f64>) -> Vector3<f64> {
    (pose * Point3::from(p)).coords
}

/// The lowest point of a sphere of radius `r` at `pose`.
fn sphere_lowest(pose: &Isometry3<f64>, r: f64) -> Option<Lowest> {
    let center = pose.translation.vector;
    Lowest::of_points(&[center - Vector3::z() * r], r, format!("sphere r = {r} m"))
}

/// The lowest corner(s) of a box of edge lengths `size` (m) at `pose`.
fn box_lowest(pose: &Isometry3<f64>, size: [f64; 3]) -> Option<Lowest> {
    let h = Vector3::from(size) * 0.5;
    let corners: Vec<Vector3<f64>> = (0..8)
        .map(|k| {
            let s = |b: usize| if k & b == 0 { -1.0 } else { 1.0 };
            at(pose, Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z))
        })
        .collect();
    let [a, b, d] = size;
    Lowest::of_points(&corners, h.min(), format!("box {a} x {b} x {d} m"))
}

/// The lowest point(s) of a cylinder of radius `r` and length `len` (along its z) at `pose`.
fn cylinder_lowest(pose: &Isometry3<f64>, r: f64, len: f64) -> Option<Lowest> {
    let center = pose.translation.vector;
    let axis = pose.rotation * Vector3::z();
    let radial = Vector3::z() - axis * axis.z;
    let lows: Vec<Vector3<f64>> = [-1.0, 1.0]
        .iter()
        .map(|s| {
            let end = center + axis * (s * 0.5 * len);
            // A disc that is level to within the flat tolerance touches with its
            // centre; otherwise its rim touches at the point furthest down.
            let dz = r * radial.norm();
            let xy = if 2.0 * dz <= FLAT_TOLERANCE_M {
                end
            } else {
                end - radial.normalize() * r
            };
            Vector3::new(xy.x, xy.y, end.z - dz)
        })
        .collect();
    Lowest::of_points(&lows, r, format!("cylinder r = {r} m, length {len} m"))
}

/// The lowest point(s) of a capsule of radius `r` and length `len` (along its z) at `pose`.
fn capsule_lowest(pose: &Isometry3<f64>, r: f64, len: f64) -> Option<Lowest> {
    let center = pose.translation.vector;
    let axis = pose.rotation * Vector3::z();
    let ends: Vec<Vector3<f64>> = [-0.5, 0.5]
        .iter()
        .map(|s| center + axis * (s * len) - Vector3::z() * r)
        .collect();
    Lowest::of_points(&ends, r, format!("capsule r = {r} m, length {len} m"))
}

impl Converter<'_> {
    /// The lowest point of one collision element in the root frame; a radius, a length or an
    /// edge that is not > 0 m, and a mesh that does not resolve or read, is an error naming the
    /// element.
    fn collision_lowest(
        &self,
        link: &str,
        c: &urdf_rs::Collision,
        root_from_link: &Isometry3<f64>,
    ) -> Result<Option<Lowest>> {
        let pose = root_from_link * iso(&c.origin);
        let field = format!("link '{link}'.collision");
        let positive = |v: f64, what: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(self.err(format!("{field}.{what}"), format!("must be > 0 m, got {v}")))
            }
        };
        let lowest = match &c.geometry {
            urdf_rs::Geometry::Sphere { radius } => {
                sphere_lowest(&pose, positive(*radius, "radius")?)
            }
            urdf_rs::Geometry::Box { size } => {
                for v in size.0 {
                    positive(v, "size")?;
                }
                box_lowest(&pose, size.0)
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                let r = positive(*radius, "radius")?;
                cylinder_lowest(&pose, r, positive(*length, "length")?)
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                let r = positive(*radius, "radius")?;
                capsule_lowest(&pose, r, positive(*length, "length")?)
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = super::mesh_wheel::check_scale(scale.map_or([1.0; 3], |s| s.0))
                    .map_err(|e| self.err(format!("{field}.mesh.scale"), e))?;
                self.mesh_lowest(&pose, &field, filename, scale)?
            }
        };
        Ok(lowest)
    }

    /// The lowest vertices of the mesh `filename` scaled by `scale` at `pose`; a file that does
    /// not resolve or cannot be read is an error on `{field}.mesh`.
    fn mesh_lowest(
        &self,
        pose: &Isometry3<f64>,
        field: &str,
        filename: &str,
        scale: Vector3<f64>,
    ) -> Result<Option<Lowest>> {
        let Some(file) = mesh::resolve(filename, self.urdf_dir(), &self.roots) else {
            if let Some(why) = mesh::refused_why(filename, &self.roots) {
                return Err(self.err(format!("{field}.mesh"), why));
            }
            return Err(self.err(
                format!("{field}.mesh"),
                format!(
                    "'{filename}' not found: its lowest point is needed for the contact (give --package-path DIR, [robot] package_path, or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH)"
                ),
            ));
        };
        let points: Vec<Vector3<f64>> = mesh::vertices(&file)
            .map_err(|e| self.err(format!("{field}.mesh"), e))?
            .into_iter()
            .map(|v| at(pose, v.component_mul(&scale)))
            .collect();
        Ok(Lowest::of_points(
            &points,
            MESH_CASTER_BALL_M,
            format!("mesh {}", file.display()),
        ))
    }

    /// The lowest point of the collision geometry of `links`, in the root frame.
    pub(super) fn lowest_of(&self, links: &[&str], tree: &Tree<'_>) -> Result<Option<Lowest>> {
        let mut out: Option<Lowest> = None;
        for l in links {
            for c in &tree.links[l].collision {
                if let Some(low) = self.collision_lowest(l, c, &tree.root_from_link[l])? {
                    out = Some(Lowest::merge(out, low));
                }
            }
        }
        Ok(out)
    }

    /// The lowest point of a link's collision geometry for detection: a collision mesh that does
    /// not resolve (or cannot be read) leaves that element out, with a warning.
    pub(super) fn detectable_lowest(
        &self,
        link: &str,
        tree: &Tree<'_>,
        warnings: &mut Vec<String>,
    ) -> Result<Option<Lowest>> {
        let mut out: Option<Lowest> = None;
        for c in &tree.links[link].collision {
            match self.collision_lowest(link, c, &tree.root_from_link[link]) {
                Ok(Some(low)) => out = Some(Lowest::merge(out, low)),
                Ok(None) => {}
                Err(e) if matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }) => warnings.push(
                    format!("not considered as a caster, its collision mesh is unusable: {e}"),
                ),
                Err(e) => return Err(e),
            }
        }
        Ok(out)
    }
}
