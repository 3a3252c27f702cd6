//! The drawable shapes: each link's `<visual>` elements placed on their body, coloured by
//! their material; COLLADA meshes read as triangles; a mesh that does not resolve or read is drawn
//! as its link's collision shapes, and the warning says whether anything was drawn.

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Vector3};

use super::converter::Converter;
use super::tree::{Tree, iso};
use crate::model::mesh;
use crate::model::parts::{Body, Shape, TriMesh, VisualShape};

/// A link's placement: where its shapes go and in which body's frame.
struct Placement<'a> {
    link: &'a str,
    body: Body,
    root_from_link: Isometry3<f64>,
    /// The body's origin in the root frame, m.
    body_origin_m: Vector3<f64>,
}

impl Placement<'_> {
    /// A shape at `pose` in the link's frame, in the body's frame.
    fn body_from_shape(&self, pose: &urdf_rs::Pose) -> Isometry3<f64> {
        let root_from_shape = self.root_from_link * iso(pose);
        Isometry3::from_parts(
            Translation3::from(root_from_shape.translation.vector - self.body_origin_m),
            root_from_shape.rotation,
        )
    }
}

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
            let body = body_of[name];
            let place = Placement {
                link: name,
                body,
                root_from_link: tree.root_from_link[name],
                body_origin_m: match body {
                    Body::Chassis => origin,
                    Body::LeftWheel => wheel_centers[0],
                    Body::RightWheel => wheel_centers[1],
                },
            };
            self.link_visuals(link, &place, &mut visuals, &mut unresolved);
        }
        let warnings = self.unresolved_warning(&unresolved).into_iter().collect();
        (visuals, warnings)
    }

    /// Pushes the shapes of one link's visuals onto `visuals`; a visual mesh that does not
    /// resolve or read is named in `unresolved` with the reason and what is drawn instead: the
    /// first one draws the link's drawable collision shapes (in that visual's colour).
    fn link_visuals(
        &self,
        link: &urdf_rs::Link,
        place: &Placement<'_>,
        visuals: &mut Vec<VisualShape>,
        unresolved: &mut Vec<String>,
    ) {
        // How many collision shapes stand in for the link's undrawable visuals (drawn once).
        let mut fallback: Option<usize> = None;
        for v in &link.visual {
            let rgba = self.rgba(v);
            let mut push = |shape: Shape, pose: &urdf_rs::Pose| {
                visuals.push(VisualShape {
                    link: place.link.to_string(),
                    body: place.body,
                    body_from_shape: place.body_from_shape(pose),
                    shape,
                    rgba,
                })
            };
            match self.shape_of(&v.geometry) {
                Ok(shape) => push(shape, &v.origin),
                Err(why) => {
                    let first = fallback.is_none();
                    let drawn = *fallback.get_or_insert_with(|| {
                        let mut n = 0;
                        for c in &link.collision {
                            if let Ok(shape) = self.shape_of(&c.geometry) {
                                push(shape, &c.origin);
                                n += 1;
                            }
                        }
                        n
                    });
                    let instead = match drawn {
                        0 if link.collision.is_empty() => {
                            "not drawn: the link has no collision to draw instead".to_string()
                        }
                        0 => "not drawn: its collision cannot be drawn either".to_string(),
                        n if first => format!("drawn as its {n} collision shape(s) instead"),
                        _ => "its link's collision shapes are drawn instead".to_string(),
                    };
                    unresolved.push(format!("link '{}': {why}; {instead}", place.link));
                }
            }
        }
    }

    /// A visual's colour: its material's, or the named top-level material's, else light grey.
    fn rgba(&self, v: &urdf_rs::Visual) -> [f32; 4] {
        v.material
            .as_ref()
            .and_then(|m| m.color.as_ref().or_else(|| self.named_color(&m.name)))
            .map(|c| c.rgba.0.map(|x| x as f32))
            .unwrap_or([0.7, 0.7, 0.7, 1.0])
    }

    /// The one warning naming the `unresolved` visual meshes and the package roots searched
    /// (`None` when every mesh resolved).
    fn unresolved_warning(&self, unresolved: &[String]) -> Option<String> {
        if unresolved.is_empty() {
            return None;
        }
        let roots = self
            .roots
            .iter()
            .map(|r| r.display().to_string())
            .collect::<Vec<_>>()
            .join(", ");
        Some(format!(
            "{} mesh visual(s) not found or not drawable (STL, OBJ, glTF, GLB, COLLADA): {} (package roots searched: [{roots}] from --package-path, [robot] package_path, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)",
            unresolved.len(),
            unresolved.join("; ")
        ))
    }

    /// The colour of a material defined at the top level of the URDF and used by name.
    fn named_color(&self, name: &str) -> Option<&urdf_rs::Color> {
        self.urdf
            .materials
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.color.as_ref())
    }

    /// A drawable shape, or why a mesh cannot be drawn (naming its URI or file).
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
                let scale_xyz = scale.map_or([1.0; 3], |s| s.0);
                if !scale_xyz.iter().all(|v| v.is_finite() && *v != 0.0) {
                    return Err(format!(
                        "'{filename}': its mesh.scale must be finite and non-zero, got [{}]",
                        scale_xyz.map(crate::units::fmt_num).join(", ")
                    ));
                }
                match mesh::resolve(filename, self.urdf_dir(), &self.roots) {
                    None => {
                        return Err(mesh::refused_why(filename, &self.roots)
                            .unwrap_or_else(|| format!("'{filename}' not found")));
                    }
                    Some(path) if mesh::drawable(&path) => {
                        // Read now to be named if it does not parse; the recording reads it
                        // again through the same check.
                        mesh::drawable_bytes(&path)?;
                        Shape::Mesh {
                            path,
                            scale: scale_xyz,
                        }
                    }
                    Some(path) if mesh::is_collada(&path) => {
                        let bytes = crate::error::read_bytes(&path).map_err(|e| e.to_string())?;
                        let (vertices, triangles) = mesh::collada(&path, &bytes)?;
                        Shape::Triangles(Arc::new(TriMesh {
                            path,
                            vertices,
                            triangles,
                            scale_xyz,
                        }))
                    }
                    Some(path) => {
                        return Err(format!("{}: not a format cosim draws", path.display()));
                    }
                }
            }
        })
    }
}
