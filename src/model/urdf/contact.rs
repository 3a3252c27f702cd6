//! The lowest point of a link's collision geometry at rest (sphere, box, cylinder, capsule,
//! mesh), in the root frame: where a caster touches the ground.

use nalgebra::{Isometry3, Point3, Vector3};

use super::converter::Converter;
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
    /// What was decided in reading it (a COLLADA file's up axis), in words, if anything.
    pub(super) note: Option<String>,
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
            note: None,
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
                note: a.note.or(b.note),
            },
            Some(a) if a.z_m < b.z_m => Lowest {
                note: a.note.clone().or(b.note),
                ..a
            },
            Some(a) => Lowest {
                note: b.note.clone().or(a.note),
                ..b
            },
        }
    }
}

/// The axis-aligned bounding box (min, max) of `points`.
fn bounds(points: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let lo = points
        .iter()
        .fold(Vector3::repeat(f64::INFINITY), |a, p| a.inf(p));
    let hi = points
        .iter()
        .fold(Vector3::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
    (lo, hi)
}

/// The largest difference between the corners of two bounding boxes, m.
fn bounds_distance(a: &(Vector3<f64>, Vector3<f64>), b: &(Vector3<f64>, Vector3<f64>)) -> f64 {
    (a.0 - b.0).amax().max((a.1 - b.1).amax())
}

/// A point given in the collision frame, in the root frame.
fn at(pose: &Isometry3<f64>, p: Vector3<f64>) -> Vector3<f64> {
    (pose * Point3::from(p)).coords
}

/// The lowest point of a sphere of radius `r` at `pose`.
fn sphere_lowest(pose: &Isometry3<f64>, r: f64) -> Option<Lowest> {
    let center = pose.translation.vector;
    Lowest::of_points(
        &[center - Vector3::z() * r],
        r,
        format!("sphere r = {} m", um(r)),
    )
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
    Lowest::of_points(
        &corners,
        h.min(),
        format!("box {} x {} x {} m", um(a), um(b), um(d)),
    )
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
    Lowest::of_points(
        &lows,
        r,
        format!("cylinder r = {} m, length {} m", um(r), um(len)),
    )
}

/// The lowest point(s) of a capsule of radius `r` and length `len` (along its z) at `pose`.
fn capsule_lowest(pose: &Isometry3<f64>, r: f64, len: f64) -> Option<Lowest> {
    let center = pose.translation.vector;
    let axis = pose.rotation * Vector3::z();
    let ends: Vec<Vector3<f64>> = [-0.5, 0.5]
        .iter()
        .map(|s| center + axis * (s * len) - Vector3::z() * r)
        .collect();
    Lowest::of_points(
        &ends,
        r,
        format!("capsule r = {} m, length {} m", um(r), um(len)),
    )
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
                self.mesh_lowest(&pose, &field, filename, scale, (link, root_from_link))?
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
        (link, root_from_link): (&str, &Isometry3<f64>),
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
        let place = |vs: Vec<Vector3<f64>>| -> Vec<Vector3<f64>> {
            vs.into_iter()
                .map(|v| at(pose, v.component_mul(&scale)))
                .collect()
        };
        let points =
            place(mesh::vertices(&file).map_err(|e| self.err(format!("{field}.mesh"), e))?);
        let written =
            mesh::dae_as_written(&file).map_err(|e| self.err(format!("{field}.mesh"), e))?;
        let Some((up, written)) = written else {
            return Ok(Lowest::of_points(
                &points,
                MESH_CASTER_BALL_M,
                format!("mesh {}", file.display()),
            ));
        };
        let written = place(written);
        let (points, note) =
            self.pick_dae_reading(link, root_from_link, &file, up, points, written);
        Ok(Lowest::of_points(
            &points,
            MESH_CASTER_BALL_M,
            format!("mesh {}", file.display()),
        )
        .map(|l| Lowest { note, ..l }))
    }

    /// The reading of a COLLADA collision mesh `file` that declares the up axis `up` (not Z):
    /// `declared` (turned as assimp and RViz do) or `written` (its vertices as they are), both in
    /// the root frame. The rule: where the link has another mesh (a visual or a collision) and
    /// the vertices as written match its bounding box while the declared reading does not, the
    /// declared axis contradicts the file's own vertices and is dropped (read as written);
    /// otherwise the declared axis holds. A contradiction is reported with both readings.
    fn pick_dae_reading(
        &self,
        link: &str,
        root_from_link: &Isometry3<f64>,
        file: &std::path::Path,
        up: char,
        declared: Vec<Vector3<f64>>,
        written: Vec<Vector3<f64>>,
    ) -> (Vec<Vector3<f64>>, Option<String>) {
        let Some(l) = self.urdf.links.iter().find(|l| l.name == link) else {
            return (declared, None);
        };
        let others = l
            .visual
            .iter()
            .map(|v| (&v.geometry, &v.origin))
            .chain(l.collision.iter().map(|c| (&c.geometry, &c.origin)));
        for (g, origin) in others {
            let urdf_rs::Geometry::Mesh { filename, scale } = g else {
                continue;
            };
            let Some(other) = mesh::resolve(filename, self.urdf_dir(), &self.roots) else {
                continue;
            };
            if other == file {
                continue;
            }
            let Ok(vs) = mesh::vertices(&other) else {
                continue;
            };
            let s = Vector3::from(scale.map_or([1.0; 3], |s| s.0));
            let pose = root_from_link * iso(origin);
            let other_pts: Vec<Vector3<f64>> = vs
                .into_iter()
                .map(|v| at(&pose, v.component_mul(&s)))
                .collect();
            let target = bounds(&other_pts);
            let (d_declared, d_written) = (
                bounds_distance(&bounds(&declared), &target),
                bounds_distance(&bounds(&written), &target),
            );
            let extent = (target.1 - target.0).amax();
            let tol = (0.02 * extent).max(1e-3);
            if d_written <= tol && d_declared > tol {
                let low = |p: &[Vector3<f64>]| p.iter().map(|v| v.z).fold(f64::INFINITY, f64::min);
                let note = format!(
                    "link '{link}': collision mesh {} declares {up}_UP, but its vertices as written match the link's other mesh {} (bounding boxes {:.2} mm apart; turned by the declared axis, {:.2} mm apart): read as written, lowest point z = {:.4} m in the root frame (declared reading: {:.4} m). Rule: a COLLADA file whose declared up axis turns it away from its link's other mesh while its vertices as written match that mesh is read as written",
                    file.display(),
                    other.display(),
                    1e3 * d_written,
                    1e3 * d_declared,
                    low(&written),
                    low(&declared)
                );
                return (written, Some(note));
            }
        }
        (declared, None)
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

/// A length in metres for a message, rounded to the micrometre (a URDF's 0.06 read through a
/// scale prints as 0.06, not 0.060000000000000026).
fn um(x_m: f64) -> f64 {
    (x_m * 1e6).round() / 1e6
}
