//! A wheel whose collision is a mesh (Fetch's wheels collide as STL meshes): its cylinder from
//! the mesh's extent about the wheel joint's axis, stated as a substitution.
//!
//! Rule: radius = the largest distance of a vertex from the joint axis (through the wheel's
//! centre), width = the vertices' extent along the axis. A tyre mesh's outermost vertices are on
//! its tread, so the radius is the tread's (a faceted tread is inscribed in a slightly smaller
//! circle between its vertices: 0.1 % for 72 segments).

use nalgebra::{Point3, Vector3};

use super::converter::Converter;
use super::tree::{Tree, iso};
use crate::error::Result;
use crate::model::mesh;

/// The cylinder a wheel's collision mesh gives.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MeshCylinder {
    /// Largest distance of a vertex from the axis, m.
    pub(super) radius_m: f64,
    /// The substitution, in words.
    pub(super) words: String,
}

impl Converter<'_> {
    /// The cylinder of the first mesh collision of the wheel link `link` about the unit axis
    /// `axis` (root frame) through the link's origin, or `None` when it has no mesh collision. A mesh that
    /// does not resolve, cannot be read, or has a scale that is not finite and non-zero, is an
    /// error naming the element, the file and what is wrong.
    pub(super) fn mesh_wheel_cylinder(
        &self,
        link: &str,
        tree: &Tree<'_>,
        axis: Vector3<f64>,
    ) -> Result<Option<MeshCylinder>> {
        let l = tree.links[link];
        let Some((k, c, filename, scale)) =
            l.collision
                .iter()
                .enumerate()
                .find_map(|(k, c)| match &c.geometry {
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        Some((k, c, filename, scale.map_or([1.0; 3], |s| s.0)))
                    }
                    _ => None,
                })
        else {
            return Ok(None);
        };
        let field = format!("link '{link}'.collision[{k}].geometry.mesh");
        let scale = check_scale(scale).map_err(|e| self.err(format!("{field}.scale"), e))?;
        let Some(file) = mesh::resolve(filename, self.urdf_dir(), &self.roots) else {
            if let Some(why) = mesh::refused_why(filename, &self.roots) {
                return Err(self.err(format!("{field}.filename"), why));
            }
            return Err(self.err(
                format!("{field}.filename"),
                format!(
                    "'{filename}' not found: the wheel's rolling radius comes from this mesh (give --package-path DIR, [robot] package_path, or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH)"
                ),
            ));
        };
        let vertices = mesh::vertices(&file).map_err(|e| self.err(field.clone(), e))?;
        let pose = tree.root_from_link[link] * iso(&c.origin);
        let center_m = tree.root_from_link[link].translation.vector;
        let (mut radius_m, mut lo, mut hi) = (0.0_f64, f64::INFINITY, f64::NEG_INFINITY);
        for v in vertices {
            let p = (pose * Point3::from(v.component_mul(&scale))).coords - center_m;
            let along = p.dot(&axis);
            radius_m = radius_m.max((p - axis * along).norm());
            lo = lo.min(along);
            hi = hi.max(along);
        }
        let width_m = hi - lo;
        let words = format!(
            "wheel '{link}': its collision mesh {} is taken as a cylinder r = {radius_m:.4} m (the largest distance of a vertex from the joint axis), width {width_m:.4} m (its extent along the axis)",
            file.display()
        );
        Ok(Some(MeshCylinder { radius_m, words }))
    }
}

/// A mesh scale checked finite and non-zero along every axis (a negative one mirrors).
pub(super) fn check_scale(scale: [f64; 3]) -> std::result::Result<Vector3<f64>, String> {
    if scale.iter().all(|v| v.is_finite() && *v != 0.0) {
        Ok(Vector3::from(scale))
    } else {
        Err(format!(
            "must be three finite non-zero numbers, got {} {} {}",
            scale[0], scale[1], scale[2]
        ))
    }
}
