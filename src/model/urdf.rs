//! The only module that knows `urdf-rs`: a URDF file in, a [`Robot`] out.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use super::mass::{RigidPart, check_inertia};
use super::robot::{Body, Caster, JointNames, Robot, Shape, VisualShape, Wheel};
use crate::error::{Error, Result, read_text};

/// Reads and checks the URDF at `path`; `names` tell which joints are the wheels and the caster.
///
/// Fails with [`Error::Invalid`] naming the element when a wheel joint is missing or not
/// continuous, the wheels differ in radius, a mass is not positive, an inertia is not
/// positive-definite, the caster is not a sphere touching the wheels' ground plane, or the CoM is
/// outside the support triangle.
pub fn load_robot(path: &Path, names: &JointNames) -> Result<Robot> {
    let text = read_text(path)?;
    let urdf = urdf_rs::read_from_string(&text)
        .map_err(|e| Error::invalid(path, "robot", format!("malformed URDF: {e}")))?;
    super::limits::check_urdf(path, &urdf)?;
    let robot = Converter { path, urdf: &urdf }.robot(names)?;
    super::limits::check_robot(path, &robot)?;
    Ok(robot)
}

struct Converter<'a> {
    path: &'a Path,
    urdf: &'a urdf_rs::Robot,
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

impl Converter<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::invalid(self.path, field, message)
    }

    fn robot(&self, names: &JointNames) -> Result<Robot> {
        let links: BTreeMap<&str, &urdf_rs::Link> = self
            .urdf
            .links
            .iter()
            .map(|l| (l.name.as_str(), l))
            .collect();
        let joint_of_child: BTreeMap<&str, &urdf_rs::Joint> = self
            .urdf
            .joints
            .iter()
            .map(|j| (j.child.link.as_str(), j))
            .collect();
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
        let left_joint = self.wheel_joint(&names.left_wheel, "robot.left_wheel_joint")?;
        let right_joint = self.wheel_joint(&names.right_wheel, "robot.right_wheel_joint")?;
        // Pose of every link in the root frame, and the body it rides on.
        let mut root_from_link: BTreeMap<&str, Isometry3<f64>> = BTreeMap::new();
        let mut body_of: BTreeMap<&str, Body> = BTreeMap::new();
        root_from_link.insert(root, Isometry3::identity());
        body_of.insert(root, Body::Chassis);
        let mut frontier = vec![root];
        while let Some(parent) = frontier.pop() {
            for j in self.urdf.joints.iter().filter(|j| j.parent.link == parent) {
                let child = j.child.link.as_str();
                if root_from_link.contains_key(child) {
                    return Err(self.err(format!("joint '{}'", j.name), "the links form a loop"));
                }
                root_from_link.insert(child, root_from_link[parent] * iso(&j.origin));
                let body = if j.name == names.left_wheel {
                    Body::LeftWheel
                } else if j.name == names.right_wheel {
                    Body::RightWheel
                } else {
                    if !matches!(j.joint_type, urdf_rs::JointType::Fixed) {
                        return Err(self.err(
                            format!("joint '{}'", j.name),
                            "only the two wheel joints may move; every other joint must be fixed",
                        ));
                    }
                    body_of[parent]
                };
                body_of.insert(child, body);
                frontier.push(child);
            }
        }

        let left_center = root_from_link[left_joint.child.link.as_str()]
            .translation
            .vector;
        let right_center = root_from_link[right_joint.child.link.as_str()]
            .translation
            .vector;
        // The robot frame P: origin at the axle midpoint, axes of the root link.
        let origin = 0.5 * (left_center + right_center);
        let axle = left_center - right_center;
        if axle.norm() <= 0.0 || (axle.normalize().y) < 1.0 - 1e-6 {
            return Err(self.err(
                format!("joint '{}'.origin", names.left_wheel),
                format!(
                    "the left wheel must sit on the +y side of the right wheel along the root link's y axis (REP-103: x forward, y left); the axle runs along ({:.3}, {:.3}, {:.3})",
                    axle.x, axle.y, axle.z
                ),
            ));
        }

        // Mass properties per body, in P.
        let mut parts: BTreeMap<Body, Vec<RigidPart>> = BTreeMap::new();
        let mut visuals = Vec::new();
        for (name, link) in &links {
            let Some(root_from) = root_from_link.get(name) else {
                continue;
            };
            let body = body_of[name];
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
            parts.entry(body).or_default().push(RigidPart {
                mass_kg: m,
                com_m: frame.translation.vector - origin,
                inertia_kgm2: rot.matrix() * tensor * rot.matrix().transpose(),
            });
            for v in &link.visual {
                if let Some(shape) = shape_of(&v.geometry) {
                    let body_origin = match body {
                        Body::Chassis => origin,
                        Body::LeftWheel => left_center,
                        Body::RightWheel => right_center,
                    };
                    let root_from_shape = root_from * iso(&v.origin);
                    let body_from_shape = Isometry3::from_parts(
                        Translation3::from(root_from_shape.translation.vector - body_origin),
                        root_from_shape.rotation,
                    );
                    let rgba = v
                        .material
                        .as_ref()
                        .and_then(|m| m.color.as_ref())
                        .map(|c| c.rgba.0.map(|x| x as f32))
                        .unwrap_or([0.7, 0.7, 0.7, 1.0]);
                    visuals.push(VisualShape {
                        link: name.to_string(),
                        body,
                        body_from_shape,
                        shape,
                        rgba,
                    });
                }
            }
        }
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

        let left = self.wheel(left_joint, left_center - origin, part(Body::LeftWheel))?;
        let right = self.wheel(right_joint, right_center - origin, part(Body::RightWheel))?;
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
        let caster = self.caster(&names.caster, &root_from_link, origin, ground_z)?;

        let robot = Robot {
            name: self.urdf.name.clone(),
            source: self.path.to_path_buf(),
            chassis,
            left,
            right,
            caster,
            visuals,
            substitutions: Vec::new(),
        };
        robot
            .check_support()
            .map_err(|e| self.err(format!("link '{root}'.inertial.origin (CoM)"), e))?;
        Ok(robot)
    }

    fn joint_named(&self, name: &str, field: &str) -> Result<&urdf_rs::Joint> {
        self.urdf.joints.iter().find(|j| j.name == name).ok_or_else(|| {
            self.err(
                field,
                format!("no joint named '{name}' in the URDF (set [robot] joint names in the scenario)"),
            )
        })
    }

    fn link_named(&self, name: &str) -> &urdf_rs::Link {
        self.urdf
            .links
            .iter()
            .find(|l| l.name == name)
            .expect("joint links were checked to exist")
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

    fn wheel(
        &self,
        joint: &urdf_rs::Joint,
        center_m: Vector3<f64>,
        part: RigidPart,
    ) -> Result<Wheel> {
        let link = joint.child.link.as_str();
        let axis = Vector3::from(joint.axis.xyz.0);
        let axis = iso(&joint.origin).rotation * axis;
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
        let l = self.link_named(link);
        let radius_m = l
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

    fn caster(
        &self,
        name: &str,
        root_from_link: &BTreeMap<&str, Isometry3<f64>>,
        origin: Vector3<f64>,
        ground_z: f64,
    ) -> Result<Caster> {
        let joint = self.joint_named(name, "robot.caster_joint")?;
        let link = joint.child.link.as_str();
        let l = self.link_named(link);
        let (radius_m, local) = l
            .collision
            .iter()
            .find_map(|c| match c.geometry {
                urdf_rs::Geometry::Sphere { radius } => Some((radius, iso(&c.origin))),
                _ => None,
            })
            .ok_or_else(|| {
                self.err(
                    format!("link '{link}'.collision"),
                    "the caster needs a sphere collision geometry",
                )
            })?;
        let center_m = (root_from_link[link] * local).translation.vector - origin;
        let contact_z = center_m.z - radius_m;
        if (contact_z - ground_z).abs() > 1e-3 {
            return Err(self.err(
                format!("joint '{name}'.origin"),
                format!(
                    "the caster ball touches z = {contact_z:.4} m but the wheels touch z = {ground_z:.4} m: it must rest on the same ground plane (within 1 mm)"
                ),
            ));
        }
        Ok(Caster {
            joint: name.to_string(),
            link: link.to_string(),
            center_m,
            radius_m,
        })
    }
}

fn shape_of(g: &urdf_rs::Geometry) -> Option<Shape> {
    match *g {
        urdf_rs::Geometry::Box { ref size } => Some(Shape::Box {
            half_extents_m: Vector3::from(size.0) * 0.5,
        }),
        urdf_rs::Geometry::Cylinder { radius, length } => Some(Shape::Cylinder {
            radius_m: radius,
            length_m: length,
        }),
        urdf_rs::Geometry::Sphere { radius } => Some(Shape::Sphere { radius_m: radius }),
        _ => None,
    }
}
