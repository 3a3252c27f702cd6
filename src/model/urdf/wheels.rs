//! The driven wheels: the named wheel joints, or the pair detected as continuous joints with a
//! round collision that mirror each other across the root's x–z plane; each wheel's radius,
//! axis and mass.

use nalgebra::Vector3;

use super::Converter;
use super::tree::Tree;
use crate::error::{Error, Result};
use crate::model::mass::RigidPart;
use crate::model::robot::{JointNames, Wheel};

/// Two wheel joints mirror each other when their centres agree to this, m.
const MIRROR_TOLERANCE_M: f64 = 1e-3;

/// How to settle an undetected or ambiguous wheel pair, for the error.
const WHEEL_NAMES_HINT: &str = "name them with [robot] left_wheel_joint / right_wheel_joint in the scenario, or --left-wheel-joint / --right-wheel-joint";

/// The centre of a joint's child link in the root frame, m.
fn center_m(j: &urdf_rs::Joint, tree: &Tree<'_>) -> Vector3<f64> {
    tree.root_from_link[j.child.link.as_str()]
        .translation
        .vector
}

/// Whether `a` (left, y > 0) and `b` (right, y < 0) mirror each other across the root's x–z
/// plane, within [`MIRROR_TOLERANCE_M`].
fn mirrored(a: &urdf_rs::Joint, b: &urdf_rs::Joint, tree: &Tree<'_>) -> bool {
    let (ca, cb) = (center_m(a, tree), center_m(b, tree));
    ca.y > 0.0
        && cb.y < 0.0
        && (ca.x - cb.x).abs() <= MIRROR_TOLERANCE_M
        && (ca.z - cb.z).abs() <= MIRROR_TOLERANCE_M
        && (ca.y + cb.y).abs() <= MIRROR_TOLERANCE_M
}

/// The (left, right) pairs of distinct joints from `lefts` × `rights` that mirror, in that order.
fn mirrored_pairs<'t>(
    lefts: &[&'t urdf_rs::Joint],
    rights: &[&'t urdf_rs::Joint],
    tree: &Tree<'_>,
) -> Vec<(&'t urdf_rs::Joint, &'t urdf_rs::Joint)> {
    lefts
        .iter()
        .flat_map(|a| rights.iter().map(move |b| (*a, *b)))
        .filter(|(a, b)| a.name != b.name && mirrored(a, b, tree))
        .collect()
}

impl Converter<'_> {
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
                    urdf_rs::Geometry::Cylinder { .. }
                        | urdf_rs::Geometry::Sphere { .. }
                        | urdf_rs::Geometry::Mesh { .. }
                )
            })
    }

    /// The two driven wheel joints: both named, or the one mirrored pair among the candidates
    /// (a named side fixes that side); a detection is noted in `detected`.
    pub(super) fn pick_wheels<'t>(
        &'t self,
        names: &JointNames,
        tree: &Tree<'_>,
        detected: &mut Vec<String>,
    ) -> Result<(&'t urdf_rs::Joint, &'t urdf_rs::Joint)> {
        let (named_left, named_right) = self.named_wheels(names)?;
        if let (Some(l), Some(r)) = (named_left, named_right) {
            return Ok((l, r));
        }
        let candidates: Vec<&urdf_rs::Joint> = self
            .urdf
            .joints
            .iter()
            .filter(|j| self.is_wheel_candidate(j, tree))
            .collect();
        let lefts: Vec<&urdf_rs::Joint> = named_left.map_or(candidates.clone(), |l| vec![l]);
        let rights: Vec<&urdf_rs::Joint> = named_right.map_or(candidates.clone(), |r| vec![r]);
        let pairs = mirrored_pairs(&lefts, &rights, tree);
        match pairs.as_slice() {
            [(l, r)] => {
                detected.push(format!(
                    "wheels: '{}' (left) and '{}' (right): the continuous joints with a round collision that mirror each other across the x-z plane",
                    l.name, r.name
                ));
                Ok((*l, *r))
            }
            [] => Err(self.no_wheel_pair(&candidates, tree)),
            many => {
                let list = many
                    .iter()
                    .map(|(l, r)| format!("('{}', '{}')", l.name, r.name))
                    .collect::<Vec<_>>()
                    .join(", ");
                Err(self.err(
                    "robot (wheel joints)",
                    format!("{} mirrored pairs of wheel joints could be the driven wheels: {list}; {WHEEL_NAMES_HINT}", many.len()),
                ))
            }
        }
    }

    /// The left and the right wheel joint where `names` names them (each checked continuous, the
    /// left first).
    fn named_wheels(
        &self,
        names: &JointNames,
    ) -> Result<(Option<&urdf_rs::Joint>, Option<&urdf_rs::Joint>)> {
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
        Ok((named_left, named_right))
    }

    /// The error when no pair of `candidates` mirrors: a joint of another type that mirrors a
    /// candidate is most likely a wheel joint with the wrong type, and is named; otherwise the
    /// candidates are listed with their centres.
    fn no_wheel_pair(&self, candidates: &[&urdf_rs::Joint], tree: &Tree<'_>) -> Error {
        let near_miss = self.urdf.joints.iter().find(|j| {
            !matches!(j.joint_type, urdf_rs::JointType::Continuous)
                && candidates
                    .iter()
                    .any(|c| mirrored(j, c, tree) || mirrored(c, j, tree))
        });
        if let Some(j) = near_miss {
            return self.err(
                format!("joint '{}'.type", j.name),
                format!(
                    "it mirrors a wheel joint but a wheel joint must be continuous, got {:?}",
                    j.joint_type
                ),
            );
        }
        let list = candidates
            .iter()
            .map(|j| {
                let c = center_m(j, tree);
                format!("'{}' at ({:.4}, {:.4}, {:.4}) m", j.name, c.x, c.y, c.z)
            })
            .collect::<Vec<_>>()
            .join(", ");
        self.err(
            "robot (wheel joints)",
            format!(
                "no pair of continuous joints with a cylinder or sphere collision mirrors across the root link's x-z plane (within 1 mm); candidates: [{list}]; {WHEEL_NAMES_HINT}"
            ),
        )
    }

    pub(super) fn wheel(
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
        let round = tree.links[link]
            .collision
            .iter()
            .find_map(|c| match c.geometry {
                urdf_rs::Geometry::Cylinder { radius, .. }
                | urdf_rs::Geometry::Sphere { radius } => Some(radius),
                _ => None,
            });
        let mut mesh_cylinder = None;
        let radius_m = match round {
            Some(r) => r,
            None => {
                let m = self
                    .mesh_wheel_cylinder(link, tree, axis.normalize())?
                    .ok_or_else(|| {
                        self.err(
                            format!("link '{link}'.collision"),
                            "a wheel needs a cylinder, sphere or mesh collision geometry (its radius is the rolling radius)",
                        )
                    })?;
                let r = m.radius_m;
                mesh_cylinder = Some(m.words);
                r
            }
        };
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
            mesh_cylinder,
        })
    }
}
