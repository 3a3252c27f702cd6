//! The drawable shapes: each link's `<visual>` elements placed on their body, coloured by
//! their material; a mesh that does not resolve is drawn as its link's collision primitives.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3, Vector3};

use super::Converter;
use super::tree::{Tree, iso};
use crate::model::mesh;
use crate::model::robot::{Body, Shape, VisualShape};

impl Converter<'_> {
    /// The drawable shapes of every link, posed in their body's frame (the chassis's origin is
    /// `origin`, a wheel's its centre, all in the root frame), and the warning about meshes
    /// drawn as collision primitives instead.
    pub(super) fn visuals(
        &self,
        tree: &Tree<'_>,
        body_of: &BTreeMap<&str, Body>,
        origin: Vector3<f64>,
        wheel_centers: [Vector3<f64>; 2],
    ) -> (Vec<VisualShape>, Vec<String>) {
        let mut visuals = Vec::new();
        let mut unresolved = Vec::new();
        for (name, link) in &tree.links {
            let root_from = tree.root_from_link[name];
            let body = body_of[name];
            let body_origin = match body {
                Body::Chassis => origin,
                Body::LeftWheel => wheel_centers[0],
                Body::RightWheel => wheel_centers[1],
            };
            let posed = |pose: &urdf_rs::Pose| {
                let root_from_shape = root_from * iso(pose);
                Isometry3::from_parts(
                    Translation3::from(root_from_shape.translation.vector - body_origin),
                    root_from_shape.rotation,
                )
            };
            let mut fallback_drawn = false;
            for v in &link.visual {
                let rgba = v
                    .material
                    .as_ref()
                    .and_then(|m| m.color.as_ref().or_else(|| self.named_color(&m.name)))
                    .map(|c| c.rgba.0.map(|x| x as f32))
                    .unwrap_or([0.7, 0.7, 0.7, 1.0]);
                let mut push = |shape: Shape, pose: &urdf_rs::Pose| {
                    visuals.push(VisualShape {
                        link: name.to_string(),
                        body,
                        body_from_shape: posed(pose),
                        shape,
                        rgba,
                    })
                };
                match self.shape_of(&v.geometry) {
                    Ok(shape) => push(shape, &v.origin),
                    Err(uri) => {
                        unresolved.push(format!("'{uri}' (link '{name}')"));
                        if !fallback_drawn {
                            fallback_drawn = true;
                            for c in &link.collision {
                                if let Ok(shape) = self.shape_of(&c.geometry) {
                                    push(shape, &c.origin);
                                }
                            }
                        }
                    }
                }
            }
        }
        let mut warnings = Vec::new();
        if !unresolved.is_empty() {
            let roots = self
                .roots
                .iter()
                .map(|r| r.display().to_string())
                .collect::<Vec<_>>()
                .join(", ");
            warnings.push(format!(
                "{} mesh visual(s) not found or not drawable (STL, OBJ, glTF, GLB), drawn as their links' collision primitives instead: {} (package roots searched: [{roots}] from --package-path, [robot] package_path and ROS_PACKAGE_PATH)",
                unresolved.len(),
                unresolved.join(", ")
            ));
        }
        (visuals, warnings)
    }

    /// The colour of a material defined at the top level of the URDF and used by name.
    fn named_color(&self, name: &str) -> Option<&urdf_rs::Color> {
        self.urdf
            .materials
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.color.as_ref())
    }

    /// A drawable shape, or the URI of a mesh that did not resolve to a drawable file.
    fn shape_of(&self, g: &urdf_rs::Geometry) -> std::result::Result<Shape, String> {
        Ok(match g {
            urdf_rs::Geometry::Box { size } => Shape::Box {
                half_extents_m: Vector3::from(size.0) * 0.5,
            },
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius_m: *radius,
                length_m: *length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
                radius_m: *radius,
                length_m: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius_m: *radius },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                match mesh::resolve(filename, self.urdf_dir(), &self.roots) {
                    Some(path) if mesh::drawable(&path) => Shape::Mesh {
                        path,
                        scale: scale.map_or([1.0; 3], |s| s.0),
                    },
                    _ => return Err(filename.clone()),
                }
            }
        })
    }
}
