//! The only module that knows `urdf-rs`: a URDF file in, a [`Robot`] out.
//!
//! What a real URDF may contain and how cosim reads it:
//! - any tree with one root (a massless `base_footprint` is fine); links without `<inertial>` or
//!   with zero mass add nothing; every link not below a wheel joint is part of the chassis;
//! - wheels: the two continuous joints that mirror each other across the root's x–z plane with a
//!   cylinder or sphere collision (named joints override); rotated joint frames
//!   (`rpy="-1.57 0 0"`, `axis="0 0 1"`) are resolved to the root frame;
//! - casters: one to four, of any collision shape (sphere, box, cylinder, capsule, STL/OBJ mesh);
//!   the contact point is the geometry's lowest point at rest. A caster with a swivel (a
//!   continuous joint) and a wheel below it is one free caster; its joints are held fixed;
//! - every other movable joint is held at its zero position (stated as a substitution);
//! - mesh URIs (`package://`, `file://`, relative) resolve against the package roots and the
//!   URDF's folder; a visual mesh that does not resolve is drawn as its link's collision
//!   primitive, with one warning;
//! - a `.xacro` file is refused with the advice to run xacro first.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

use super::mass::{RigidPart, check_inertia};
use super::mesh;
use super::robot::{Body, Caster, JointNames, Robot, Shape, VisualShape, Wheel};
use super::support::MAX_CASTERS;
use crate::error::{Error, Result, read_text};

/// A caster or a wheel must rest on the wheels' ground plane within this, m.
const GROUND_TOLERANCE_M: f64 = 1e-3;
/// Points of a geometry within this of its lowest point count as its lowest points (a face that
/// is flat to within this is a face), m.
const FLAT_TOLERANCE_M: f64 = 1e-4;
/// Two wheel joints mirror each other when their centres agree to this, m.
const MIRROR_TOLERANCE_M: f64 = 1e-3;
/// The ball that stands in for a caster whose shape has no radius of its own (a mesh), m.
const MESH_CASTER_BALL_M: f64 = 0.01;

/// Reads and checks the URDF at `path`; `names` say which joints are the wheels and the casters
/// (anything unnamed is detected). Mesh URIs resolve against `ROS_PACKAGE_PATH`.
///
/// Fails with [`Error::Invalid`] naming the element when a wheel joint is missing or not
/// continuous, the wheels differ in radius, a mass is not positive, an inertia is not
/// positive-definite, a caster does not touch the wheels' ground plane, detection finds no
/// unique answer, or some support would carry no load.
pub fn load_robot(path: &Path, names: &JointNames) -> Result<Robot> {
    load_robot_with(path, names, &[])
}

/// [`load_robot`], with `package_paths` searched for `package://` URIs before
/// `ROS_PACKAGE_PATH`.
pub fn load_robot_with(
    path: &Path,
    names: &JointNames,
    package_paths: &[PathBuf],
) -> Result<Robot> {
    let text = read_text(path)?;
    if is_xacro(path, &text) {
        return Err(Error::invalid(
            path,
            "robot",
            "this is a xacro file, not a URDF: expand it first (ROS 2: `ros2 run xacro xacro FILE.urdf.xacro > FILE.urdf`, ROS 1: `rosrun xacro xacro ...`) and give cosim the .urdf",
        ));
    }
    let urdf = urdf_rs::read_from_string(&text)
        .map_err(|e| Error::invalid(path, "robot", format!("malformed URDF: {e}")))?;
    let converter = Converter {
        path,
        urdf: &urdf,
        roots: mesh::package_roots(package_paths),
    };
    super::limits::check_urdf(path, &urdf)?;
    let robot = converter.robot(names)?;
    for w in &robot.warnings {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(robot)
}

/// `'a', 'b'`: the joints of caster units, quoted, for a message.
fn joint_list<T>(units: &[(&urdf_rs::Joint, T)]) -> String {
    units
        .iter()
        .map(|(j, _)| format!("'{}'", j.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn is_xacro(path: &Path, text: &str) -> bool {
    path.extension().is_some_and(|e| e == "xacro")
        || text.contains("xmlns:xacro")
        || text.contains("<xacro:")
}

struct Converter<'a> {
    path: &'a Path,
    urdf: &'a urdf_rs::Robot,
    roots: Vec<PathBuf>,
}

fn iso(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yw),
    )
}

fn finite_pose(pose: &urdf_rs::Pose) -> bool {
    pose.xyz
        .0
        .iter()
        .chain(pose.rpy.0.iter())
        .all(|v| v.is_finite())
}

/// The kinematic tree at the zero joint positions.
struct Tree<'a> {
    root: &'a str,
    /// Pose of every link in the root frame.
    root_from_link: BTreeMap<&'a str, Isometry3<f64>>,
    /// The joint whose child each link is.
    joint_of_child: BTreeMap<&'a str, &'a urdf_rs::Joint>,
    links: BTreeMap<&'a str, &'a urdf_rs::Link>,
}

impl<'a> Tree<'a> {
    /// `link` and every link below it.
    fn subtree(&self, link: &'a str, joints: &'a [urdf_rs::Joint]) -> Vec<&'a str> {
        let mut out = vec![link];
        let mut k = 0;
        while k < out.len() {
            let parent = out[k];
            out.extend(
                joints
                    .iter()
                    .filter(|j| j.parent.link == parent)
                    .map(|j| j.child.link.as_str()),
            );
            k += 1;
        }
        out
    }

    /// The joints from the root down to `link`, root first.
    fn path_to(&self, link: &str) -> Vec<&'a urdf_rs::Joint> {
        let mut out = Vec::new();
        let mut at = link;
        while let Some(j) = self.joint_of_child.get(at) {
            out.push(*j);
            at = j.parent.link.as_str();
        }
        out.reverse();
        out
    }

    /// Whether `link` is fixed to the root through fixed joints only.
    fn rigid_to_root(&self, link: &str) -> bool {
        self.path_to(link).iter().all(|j| is_fixed(j))
    }

    /// Rotation of a joint's frame in the root frame.
    fn joint_rotation(&self, j: &urdf_rs::Joint) -> UnitQuaternion<f64> {
        self.root_from_link[j.parent.link.as_str()].rotation * iso(&j.origin).rotation
    }
}

fn is_fixed(j: &urdf_rs::Joint) -> bool {
    matches!(j.joint_type, urdf_rs::JointType::Fixed)
}

/// The lowest point(s) of some geometry in the root frame.
#[derive(Debug, Clone)]
struct Lowest {
    z_m: f64,
    /// The mean of the points within [`FLAT_TOLERANCE_M`] of `z_m`.
    point_m: Vector3<f64>,
    /// A radius for the ball that stands in for it, m.
    ball_radius_m: f64,
    /// What the geometry is, in words.
    words: String,
}

impl Lowest {
    fn of_points(points: &[Vector3<f64>], ball_radius_m: f64, words: String) -> Option<Lowest> {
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
    fn merge(a: Option<Lowest>, b: Lowest) -> Lowest {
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

impl Converter<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::invalid(self.path, field, message)
    }

    /// Every mesh file named by a visual or a collision that resolves.
    fn mesh_files(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = self
            .urdf
            .links
            .iter()
            .flat_map(|l| {
                let visuals = l.visual.iter().map(|v| &v.geometry);
                visuals.chain(l.collision.iter().map(|c| &c.geometry))
            })
            .filter_map(|g| match g {
                urdf_rs::Geometry::Mesh { filename, .. } => {
                    mesh::resolve(filename, self.urdf_dir(), &self.roots)
                }
                _ => None,
            })
            .collect();
        files.sort();
        files.dedup();
        files
    }

    fn urdf_dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }

    fn tree(&self) -> Result<Tree<'_>> {
        let links: BTreeMap<&str, &urdf_rs::Link> = self
            .urdf
            .links
            .iter()
            .map(|l| (l.name.as_str(), l))
            .collect();
        let mut joint_of_child: BTreeMap<&str, &urdf_rs::Joint> = BTreeMap::new();
        for j in &self.urdf.joints {
            for l in [&j.parent.link, &j.child.link] {
                if !links.contains_key(l.as_str()) {
                    return Err(self.err(
                        format!("joint '{}'", j.name),
                        format!("refers to link '{l}', which does not exist"),
                    ));
                }
            }
            if !finite_pose(&j.origin) || j.axis.xyz.0.iter().any(|v| !v.is_finite()) {
                return Err(self.err(format!("joint '{}'.origin", j.name), "non-finite number"));
            }
            if let Some(other) = joint_of_child.insert(j.child.link.as_str(), j) {
                return Err(self.err(
                    format!("joint '{}'", j.name),
                    format!(
                        "link '{}' is already the child of joint '{}'",
                        j.child.link, other.name
                    ),
                ));
            }
        }
        let roots: Vec<&str> = links
            .keys()
            .copied()
            .filter(|l| !joint_of_child.contains_key(l))
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            _ => {
                return Err(self.err(
                    "robot",
                    format!("expected one root link, found {}: {roots:?}", roots.len()),
                ));
            }
        };
        let mut root_from_link: BTreeMap<&str, Isometry3<f64>> = BTreeMap::new();
        root_from_link.insert(root, Isometry3::identity());
        let mut frontier = vec![root];
        while let Some(parent) = frontier.pop() {
            for j in self.urdf.joints.iter().filter(|j| j.parent.link == parent) {
                let child = j.child.link.as_str();
                if root_from_link.contains_key(child) {
                    return Err(self.err(format!("joint '{}'", j.name), "the links form a loop"));
                }
                root_from_link.insert(child, root_from_link[parent] * iso(&j.origin));
                frontier.push(child);
            }
        }
        if let Some(lost) = links.keys().find(|l| !root_from_link.contains_key(*l)) {
            return Err(self.err(
                format!("link '{lost}'"),
                "not connected to the root link (the joints form a loop)",
            ));
        }
        Ok(Tree {
            root,
            root_from_link,
            joint_of_child,
            links,
        })
    }

    fn robot(&self, names: &JointNames) -> Result<Robot> {
        let tree = self.tree()?;
        let mut detected = Vec::new();
        let (left_joint, right_joint) = self.pick_wheels(names, &tree, &mut detected)?;
        let joints = &self.urdf.joints;
        let mut body_of: BTreeMap<&str, Body> =
            tree.links.keys().map(|l| (*l, Body::Chassis)).collect();
        for (j, body) in [
            (left_joint, Body::LeftWheel),
            (right_joint, Body::RightWheel),
        ] {
            for l in tree.subtree(j.child.link.as_str(), joints) {
                body_of.insert(l, body);
            }
        }
        let wheel_names = [left_joint.name.as_str(), right_joint.name.as_str()];
        let held: Vec<&urdf_rs::Joint> = joints
            .iter()
            .filter(|j| !is_fixed(j) && !wheel_names.contains(&j.name.as_str()))
            .collect();

        let left_center = tree.root_from_link[left_joint.child.link.as_str()]
            .translation
            .vector;
        let right_center = tree.root_from_link[right_joint.child.link.as_str()]
            .translation
            .vector;
        // The robot frame P: origin at the axle midpoint, axes of the root link.
        let origin = 0.5 * (left_center + right_center);
        let axle = left_center - right_center;
        if axle.norm() <= 0.0 || (axle.normalize().y) < 1.0 - 1e-6 {
            return Err(self.err(
                format!("joint '{}'.origin", left_joint.name),
                format!(
                    "the left wheel must sit on the +y side of the right wheel along the root link's y axis (REP-103: x forward, y left); the axle runs along ({:.3}, {:.3}, {:.3})",
                    axle.x, axle.y, axle.z
                ),
            ));
        }

        let (parts, visuals, mut warnings) =
            self.parts_and_visuals(&tree, &body_of, origin, [left_center, right_center])?;
        let root = tree.root;
        let part = |b: Body| RigidPart::combine(parts.get(&b).into_iter().flatten());
        let chassis = part(Body::Chassis);
        if chassis.mass_kg <= 0.0 {
            return Err(self.err(
                format!("link '{root}'.inertial.mass"),
                "the chassis has no mass: the links fixed to the root weigh 0 kg",
            ));
        }
        check_inertia(&chassis.inertia_kgm2)
            .map_err(|e| self.err(format!("link '{root}'.inertial.inertia"), e))?;

        let left = self.wheel(
            left_joint,
            &tree,
            left_center - origin,
            part(Body::LeftWheel),
        )?;
        let right = self.wheel(
            right_joint,
            &tree,
            right_center - origin,
            part(Body::RightWheel),
        )?;
        if (left.radius_m - right.radius_m).abs() > 1e-9 * left.radius_m.max(right.radius_m) {
            return Err(self.err(
                format!("link '{}'.collision", right.link),
                format!(
                    "the wheels differ in radius: left {} m, right {} m",
                    left.radius_m, right.radius_m
                ),
            ));
        }
        let ground_z = left.center_m.z - left.radius_m;
        let casters = self.pick_casters(
            names,
            &tree,
            &body_of,
            origin,
            ground_z,
            &mut detected,
            &mut warnings,
        )?;
        let mut substitutions: Vec<String> = held
            .iter()
            .map(|j| {
                let caster = casters.iter().find(|c| c.folded_joints.contains(&j.name));
                match caster {
                    Some(c) => format!(
                        "joint '{}' ({:?}) of caster '{}': held fixed at zero (a free caster carries only a normal load either way)",
                        j.name, j.joint_type, c.joint
                    ),
                    None => format!(
                        "joint '{}' ({:?}): held fixed at zero; link '{}' rides with the chassis",
                        j.name, j.joint_type, j.child.link
                    ),
                }
            })
            .collect();
        if casters.len() > 1 {
            substitutions.push(format!(
                "{} supports are statically indeterminate: both sides share the load by equal contact stiffness (loads linear in the contact position, fixed by the three equilibrium equations), statically and in motion",
                casters.len() + 2
            ));
        }
        for c in casters.iter().filter(|c| c.ground_offset_m.abs() > 1e-9) {
            substitutions.push(format!(
                "caster '{}': its lowest point is {:+.2} mm off the wheels' ground plane; its contact is taken on the plane",
                c.joint,
                1e3 * c.ground_offset_m
            ));
        }

        let robot = Robot {
            name: self.urdf.name.clone(),
            source: self.path.to_path_buf(),
            chassis,
            left,
            right,
            casters,
            visuals,
            detected,
            warnings,
            substitutions,
            mesh_files: self.mesh_files(),
        };
        robot
            .check_support()
            .map_err(|e| self.err(format!("link '{root}'.inertial.origin (CoM)"), e))?;
        // The physical bounds first: a CoM far off also breaks the stand-in check below.
        super::limits::check_robot(self.path, &robot)?;
        robot
            .check_caster_stand_ins()
            .map_err(|e| self.err(format!("link '{root}'.inertial.mass"), e))?;
        Ok(robot)
    }

    /// Mass properties per body in `P`, the drawable shapes, and the warnings about them.
    #[allow(clippy::type_complexity)]
    fn parts_and_visuals(
        &self,
        tree: &Tree<'_>,
        body_of: &BTreeMap<&str, Body>,
        origin: Vector3<f64>,
        wheel_centers: [Vector3<f64>; 2],
    ) -> Result<(
        BTreeMap<Body, Vec<RigidPart>>,
        Vec<VisualShape>,
        Vec<String>,
    )> {
        let mut parts: BTreeMap<Body, Vec<RigidPart>> = BTreeMap::new();
        let mut visuals = Vec::new();
        let mut unresolved = Vec::new();
        for (name, link) in &tree.links {
            let root_from = tree.root_from_link[name];
            let body = body_of[name];
            parts
                .entry(body)
                .or_default()
                .push(self.inertial_part(name, link, &root_from, origin)?);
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
        Ok((parts, visuals, warnings))
    }

    fn inertial_part(
        &self,
        name: &str,
        link: &urdf_rs::Link,
        root_from: &Isometry3<f64>,
        origin: Vector3<f64>,
    ) -> Result<RigidPart> {
        let inertial = &link.inertial;
        let field = format!("link '{name}'.inertial");
        let m = inertial.mass.value;
        if !m.is_finite() || m < 0.0 {
            return Err(self.err(
                format!("{field}.mass"),
                format!("mass must be >= 0 kg, got {m}"),
            ));
        }
        if !finite_pose(&inertial.origin) {
            return Err(self.err(format!("{field}.origin"), "non-finite number"));
        }
        let i = &inertial.inertia;
        let tensor = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        if m > 0.0 {
            check_inertia(&tensor).map_err(|e| self.err(format!("{field}.inertia"), e))?;
        }
        let frame = root_from * iso(&inertial.origin);
        let rot = frame.rotation.to_rotation_matrix();
        Ok(RigidPart {
            mass_kg: m,
            com_m: frame.translation.vector - origin,
            inertia_kgm2: rot.matrix() * tensor * rot.matrix().transpose(),
        })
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

    fn joint_named(&self, name: &str, field: &str) -> Result<&urdf_rs::Joint> {
        self.urdf
            .joints
            .iter()
            .find(|j| j.name == name)
            .ok_or_else(|| {
                let joints = self
                    .urdf
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ");
                self.err(
                    field,
                    format!("no joint named '{name}' in the URDF (its joints: {joints})"),
                )
            })
    }

    fn wheel_joint(&self, name: &str, field: &str) -> Result<&urdf_rs::Joint> {
        let joint = self.joint_named(name, field)?;
        if !matches!(joint.joint_type, urdf_rs::JointType::Continuous) {
            return Err(self.err(
                format!("joint '{name}'.type"),
                format!(
                    "a wheel joint must be continuous, got {:?}",
                    joint.joint_type
                ),
            ));
        }
        Ok(joint)
    }

    /// Whether a joint looks like a driven wheel: continuous, on the chassis, axis along y, and a
    /// cylinder or sphere collision on its child.
    fn is_wheel_candidate(&self, j: &urdf_rs::Joint, tree: &Tree<'_>) -> bool {
        let axis = tree.joint_rotation(j) * Vector3::from(j.axis.xyz.0);
        matches!(j.joint_type, urdf_rs::JointType::Continuous)
            && tree.rigid_to_root(j.parent.link.as_str())
            && axis.norm() > 0.0
            && axis.normalize().y.abs() >= 1.0 - 1e-6
            && tree.links[j.child.link.as_str()].collision.iter().any(|c| {
                matches!(
                    c.geometry,
                    urdf_rs::Geometry::Cylinder { .. } | urdf_rs::Geometry::Sphere { .. }
                )
            })
    }

    fn pick_wheels<'t>(
        &'t self,
        names: &JointNames,
        tree: &Tree<'_>,
        detected: &mut Vec<String>,
    ) -> Result<(&'t urdf_rs::Joint, &'t urdf_rs::Joint)> {
        let named_left = names
            .left_wheel
            .as_deref()
            .map(|n| self.wheel_joint(n, "robot.left_wheel_joint"))
            .transpose()?;
        let named_right = names
            .right_wheel
            .as_deref()
            .map(|n| self.wheel_joint(n, "robot.right_wheel_joint"))
            .transpose()?;
        if let (Some(l), Some(r)) = (named_left, named_right) {
            return Ok((l, r));
        }
        let center = |j: &urdf_rs::Joint| {
            tree.root_from_link[j.child.link.as_str()]
                .translation
                .vector
        };
        let candidates: Vec<&urdf_rs::Joint> = self
            .urdf
            .joints
            .iter()
            .filter(|j| self.is_wheel_candidate(j, tree))
            .collect();
        let mirrored = |a: &urdf_rs::Joint, b: &urdf_rs::Joint| {
            let (ca, cb) = (center(a), center(b));
            ca.y > 0.0
                && cb.y < 0.0
                && (ca.x - cb.x).abs() <= MIRROR_TOLERANCE_M
                && (ca.z - cb.z).abs() <= MIRROR_TOLERANCE_M
                && (ca.y + cb.y).abs() <= MIRROR_TOLERANCE_M
        };
        let lefts: Vec<&urdf_rs::Joint> = named_left.map_or(candidates.clone(), |l| vec![l]);
        let rights: Vec<&urdf_rs::Joint> = named_right.map_or(candidates.clone(), |r| vec![r]);
        let pairs: Vec<(&urdf_rs::Joint, &urdf_rs::Joint)> = lefts
            .iter()
            .flat_map(|a| rights.iter().map(move |b| (*a, *b)))
            .filter(|(a, b)| a.name != b.name && mirrored(a, b))
            .collect();
        let hint = "name them with [robot] left_wheel_joint / right_wheel_joint in the scenario, or --left-wheel-joint / --right-wheel-joint";
        match pairs.as_slice() {
            [(l, r)] => {
                detected.push(format!(
                    "wheels: '{}' (left) and '{}' (right): the continuous joints with a round collision that mirror each other across the x-z plane",
                    l.name, r.name
                ));
                Ok((*l, *r))
            }
            [] => {
                // A joint of another type that mirrors a candidate is most likely a wheel joint
                // with the wrong type: say so, naming it.
                let near_miss = self.urdf.joints.iter().find(|j| {
                    !matches!(j.joint_type, urdf_rs::JointType::Continuous)
                        && candidates.iter().any(|c| mirrored(j, c) || mirrored(c, j))
                });
                if let Some(j) = near_miss {
                    return Err(self.err(
                        format!("joint '{}'.type", j.name),
                        format!(
                            "it mirrors a wheel joint but a wheel joint must be continuous, got {:?}",
                            j.joint_type
                        ),
                    ));
                }
                let list = candidates
                    .iter()
                    .map(|j| {
                        let c = center(j);
                        format!("'{}' at ({:.4}, {:.4}, {:.4}) m", j.name, c.x, c.y, c.z)
                    })
                    .collect::<Vec<_>>()
                    .join(", ");
                Err(self.err(
                    "robot (wheel joints)",
                    format!(
                        "no pair of continuous joints with a cylinder or sphere collision mirrors across the root link's x-z plane (within 1 mm); candidates: [{list}]; {hint}"
                    ),
                ))
            }
            many => {
                let list = many
                    .iter()
                    .map(|(l, r)| format!("('{}', '{}')", l.name, r.name))
                    .collect::<Vec<_>>()
                    .join(", ");
                Err(self.err(
                    "robot (wheel joints)",
                    format!("{} mirrored pairs of wheel joints could be the driven wheels: {list}; {hint}", many.len()),
                ))
            }
        }
    }

    fn wheel(
        &self,
        joint: &urdf_rs::Joint,
        tree: &Tree<'_>,
        center_m: Vector3<f64>,
        part: RigidPart,
    ) -> Result<Wheel> {
        let link = joint.child.link.as_str();
        let axis = tree.joint_rotation(joint) * Vector3::from(joint.axis.xyz.0);
        if axis.norm() == 0.0 || axis.normalize().y.abs() < 1.0 - 1e-6 {
            return Err(self.err(
                format!("joint '{}'.axis", joint.name),
                "a wheel axis must be along the robot's y axis",
            ));
        }
        if part.mass_kg <= 0.0 {
            return Err(self.err(
                format!("link '{link}'.inertial.mass"),
                "a wheel must have a positive mass",
            ));
        }
        let radius_m = tree.links[link]
            .collision
            .iter()
            .find_map(|c| match c.geometry {
                urdf_rs::Geometry::Cylinder { radius, .. } | urdf_rs::Geometry::Sphere { radius } => {
                    Some(radius)
                }
                _ => None,
            })
            .ok_or_else(|| {
                self.err(
                    format!("link '{link}'.collision"),
                    "a wheel needs a cylinder or sphere collision geometry (its radius is the rolling radius)",
                )
            })?;
        if !(radius_m.is_finite() && radius_m > 0.0) {
            return Err(self.err(
                format!("link '{link}'.collision.radius"),
                format!("the wheel radius must be > 0 m, got {radius_m}"),
            ));
        }
        Ok(Wheel {
            joint: joint.name.clone(),
            link: link.to_string(),
            center_m,
            radius_m,
            part,
            axis_sign: axis.y.signum(),
        })
    }

    /// The lowest point of one collision element in the root frame.
    fn collision_lowest(
        &self,
        link: &str,
        c: &urdf_rs::Collision,
        root_from_link: &Isometry3<f64>,
    ) -> Result<Option<Lowest>> {
        let pose = root_from_link * iso(&c.origin);
        let at = |p: Vector3<f64>| (pose * Point3::from(p)).coords;
        let center = pose.translation.vector;
        let axis = pose.rotation * Vector3::z();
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
                let r = positive(*radius, "radius")?;
                Lowest::of_points(&[center - Vector3::z() * r], r, format!("sphere r = {r} m"))
            }
            urdf_rs::Geometry::Box { size } => {
                for v in size.0 {
                    positive(v, "size")?;
                }
                let h = Vector3::from(size.0) * 0.5;
                let corners: Vec<Vector3<f64>> = (0..8)
                    .map(|k| {
                        let s = |b: usize| if k & b == 0 { -1.0 } else { 1.0 };
                        at(Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z))
                    })
                    .collect();
                let [a, b, d] = size.0;
                Lowest::of_points(&corners, h.min(), format!("box {a} x {b} x {d} m"))
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                let r = positive(*radius, "radius")?;
                let len = positive(*length, "length")?;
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
            urdf_rs::Geometry::Capsule { radius, length } => {
                let r = positive(*radius, "radius")?;
                let len = positive(*length, "length")?;
                let ends: Vec<Vector3<f64>> = [-0.5, 0.5]
                    .iter()
                    .map(|s| center + axis * (s * len) - Vector3::z() * r)
                    .collect();
                Lowest::of_points(&ends, r, format!("capsule r = {r} m, length {len} m"))
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let Some(file) = mesh::resolve(filename, self.urdf_dir(), &self.roots) else {
                    return Err(self.err(
                        format!("{field}.mesh"),
                        format!(
                            "'{filename}' not found: its lowest point is needed for the contact (give --package-path DIR, [robot] package_path, or set ROS_PACKAGE_PATH)"
                        ),
                    ));
                };
                let s = Vector3::from(scale.map_or([1.0; 3], |s| s.0));
                let points: Vec<Vector3<f64>> = mesh::vertices(&file)
                    .map_err(|e| self.err(format!("{field}.mesh"), e))?
                    .into_iter()
                    .map(|v| at(v.component_mul(&s)))
                    .collect();
                Lowest::of_points(
                    &points,
                    MESH_CASTER_BALL_M,
                    format!("mesh {}", file.display()),
                )
            }
        };
        Ok(lowest)
    }

    /// The lowest point of the collision geometry of `links`, in the root frame.
    fn lowest_of(&self, links: &[&str], tree: &Tree<'_>) -> Result<Option<Lowest>> {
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
    fn detectable_lowest(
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

    /// Caster units found by detection: (joint, links) for every link other than the wheels
    /// and the root whose collision touches the ground plane; below a movable joint, the unit is
    /// that joint's whole subtree (a swivel caster with its wheel).
    fn detect_casters<'t>(
        &'t self,
        tree: &Tree<'t>,
        body_of: &BTreeMap<&str, Body>,
        origin_z: f64,
        ground_z: f64,
        warnings: &mut Vec<String>,
    ) -> Result<Vec<(&'t urdf_rs::Joint, Vec<&'t str>)>> {
        let mut units: Vec<(&urdf_rs::Joint, Vec<&str>)> = Vec::new();
        let mut seen = BTreeSet::new();
        for j in &self.urdf.joints {
            let link = j.child.link.as_str();
            if body_of[link] != Body::Chassis {
                continue;
            }
            let Some(low) = self.detectable_lowest(link, tree, warnings)? else {
                continue;
            };
            let z = low.z_m - origin_z;
            if z < ground_z - GROUND_TOLERANCE_M {
                return Err(self.err(
                    format!("link '{link}'.collision"),
                    format!(
                        "reaches {:.2} mm below the wheels' ground plane: the robot would rest on it; lower the wheels or raise it",
                        1e3 * (ground_z - z)
                    ),
                ));
            }
            if z > ground_z + GROUND_TOLERANCE_M {
                continue;
            }
            let path = tree.path_to(link);
            let unit_joint = path.iter().find(|p| !is_fixed(p)).copied().unwrap_or(j);
            if seen.insert(unit_joint.name.as_str()) {
                units.push((
                    unit_joint,
                    tree.subtree(unit_joint.child.link.as_str(), &self.urdf.joints),
                ));
            }
        }
        Ok(units)
    }

    #[allow(clippy::too_many_arguments)]
    fn pick_casters(
        &self,
        names: &JointNames,
        tree: &Tree<'_>,
        body_of: &BTreeMap<&str, Body>,
        origin: Vector3<f64>,
        ground_z: f64,
        detected: &mut Vec<String>,
        warnings: &mut Vec<String>,
    ) -> Result<Vec<Caster>> {
        let hint = "name them with [robot] caster_joints = [...] in the scenario, or --caster-joint (repeatable)";
        let units: Vec<(&urdf_rs::Joint, Vec<&str>)> = if names.casters.is_empty() {
            let units = self.detect_casters(tree, body_of, origin.z, ground_z, warnings)?;
            if units.is_empty() {
                let skipped = if warnings.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", warnings.join("; "))
                };
                return Err(self.err(
                    "robot (caster joints)",
                    format!(
                        "no caster: no link other than the wheels has a collision geometry touching the wheels' ground plane z = {ground_z:.4} m (within 1 mm) at rest; {hint}{skipped}"
                    ),
                ));
            }
            detected.push(format!(
                "casters: {} (links other than the wheels whose collision touches the ground plane at rest)",
                joint_list(&units)
            ));
            units
        } else {
            let mut units = Vec::new();
            for (k, name) in names.casters.iter().enumerate() {
                let field = if names.casters.len() == 1 {
                    "robot.caster_joint".to_string()
                } else {
                    format!("robot.caster_joints[{k}]")
                };
                if names.casters[..k].contains(name) {
                    return Err(self.err(field, format!("joint '{name}' is named twice")));
                }
                let j = self.joint_named(name, &field)?;
                if body_of[j.child.link.as_str()] != Body::Chassis {
                    return Err(self.err(
                        field,
                        format!("joint '{name}' is a driven wheel or below one"),
                    ));
                }
                units.push((j, tree.subtree(j.child.link.as_str(), &self.urdf.joints)));
            }
            units
        };
        if units.len() > MAX_CASTERS {
            return Err(self.err(
                "robot (caster joints)",
                format!(
                    "{} casters ({}); cosim handles one to {MAX_CASTERS}: {hint}",
                    units.len(),
                    joint_list(&units)
                ),
            ));
        }
        units
            .iter()
            .map(|(j, links)| self.caster(j, links, tree, origin, ground_z))
            .collect()
    }

    fn caster(
        &self,
        joint: &urdf_rs::Joint,
        links: &[&str],
        tree: &Tree<'_>,
        origin: Vector3<f64>,
        ground_z: f64,
    ) -> Result<Caster> {
        let link = joint.child.link.as_str();
        let name = &joint.name;
        let low = self.lowest_of(links, tree)?.ok_or_else(|| {
            self.err(
                format!("link '{link}'.collision"),
                "a caster needs a collision geometry (its lowest point is the contact)",
            )
        })?;
        let contact = low.point_m - origin;
        let offset = contact.z - ground_z;
        if offset.abs() > GROUND_TOLERANCE_M {
            return Err(self.err(
                format!("joint '{name}'.origin"),
                format!(
                    "the caster's lowest point ({}) is at z = {:.4} m but the wheels touch z = {ground_z:.4} m: it must rest on the same ground plane (within 1 mm)",
                    low.words, contact.z
                ),
            ));
        }
        let folded_joints = links
            .iter()
            .filter_map(|l| tree.joint_of_child.get(l))
            .filter(|j| !is_fixed(j))
            .map(|j| j.name.clone())
            .collect();
        let radius_m = low.ball_radius_m;
        Ok(Caster {
            joint: name.clone(),
            link: link.to_string(),
            geometry: low.words,
            center_m: Vector3::new(contact.x, contact.y, ground_z + radius_m),
            radius_m,
            folded_joints,
            ground_offset_m: offset,
        })
    }
}
