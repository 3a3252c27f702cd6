//! The driven wheels: the named wheel joints, or the pair detected as continuous joints with a
//! round collision that mirror each other across the root's x–z plane; each wheel's radius,
//! axis and mass.

use nalgebra::Vector3;

use super::converter::Converter;
use super::tree::Tree;
use crate::error::{Error, Result};
use crate::model::mass::RigidPart;
use crate::model::parts::{JointNames, Wheel};

/// Two wheel joints mirror each other when their centres agree to this, m.
const MIRROR_TOLERANCE_M: f64 = 1e-3;

/// A driven wheel must weigh at least this share of the robot: the engine's contact solver
/// cannot carry a lighter body between the chassis and the ground (a 1e-12 kg wheel ends in an
/// engine-health error). The gallery's lightest wheels weigh 2.8 % of their robot.
pub(super) const MIN_WHEEL_MASS_FRACTION: f64 = 1e-4;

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

/// A joint's axis in the root frame, of unit length (zero when the file's axis is zero).
fn root_axis(j: &urdf_rs::Joint, tree: &Tree<'_>) -> Vector3<f64> {
    let axis = tree.joint_rotation(j) * Vector3::from(j.axis.xyz.0);
    axis.try_normalize(0.0).unwrap_or(axis)
}

/// Whether a unit axis runs across the robot (along the root's y axis).
fn across(axis: &Vector3<f64>) -> bool {
    axis.y.abs() >= 1.0 - 1e-6
}

/// The radius of a link's first cylinder or sphere collision, m.
pub(super) fn round_radius(link: &urdf_rs::Link) -> Option<f64> {
    link.collision.iter().find_map(|c| match c.geometry {
        urdf_rs::Geometry::Cylinder { radius, .. } | urdf_rs::Geometry::Sphere { radius } => {
            Some(radius)
        }
        _ => None,
    })
}

/// Most a wheel's cylinder axis may lean from its joint axis, as 1 − |cos| (about 8°).
const MAX_CYLINDER_AXIS_LEAN: f64 = 0.01;

impl Converter<'_> {
    /// Refuses a wheel whose cylinder collision does not turn about the joint's axis: a URDF
    /// cylinder's axis is its frame's z, so a wheel's `<origin rpy>` must turn z onto the joint
    /// axis; without it the cylinder is a flat puck lying on the ground, not a wheel.
    fn refuse_flat_cylinder(&self, joint: &urdf_rs::Joint, link: &urdf_rs::Link) -> Result<()> {
        let along = Vector3::from(joint.axis.xyz.0);
        if along.norm() == 0.0 {
            return Ok(());
        }
        for (k, c) in link.collision.iter().enumerate() {
            if !matches!(c.geometry, urdf_rs::Geometry::Cylinder { .. }) {
                continue;
            }
            let axis = super::tree::iso(&c.origin).rotation * Vector3::z();
            let cos = axis.dot(&along.normalize()).abs();
            if 1.0 - cos > MAX_CYLINDER_AXIS_LEAN {
                return Err(self.err(
                    format!("link '{}'.collision[{k}].origin.rpy", link.name),
                    format!(
                        "the cylinder's axis runs along ({:.3}, {:.3}, {:.3}) in the link, not along joint '{}''s axis ({:.3}, {:.3}, {:.3}): a flat puck, not a wheel (a URDF cylinder's axis is its z; turn it onto the axle, e.g. rpy=\"1.5708 0 0\" for an axle along y)",
                        axis.x, axis.y, axis.z, joint.name, along.x, along.y, along.z
                    ),
                ));
            }
        }
        Ok(())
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

    /// Why a continuous joint is not a driven-wheel candidate (`None`: it is one). A candidate
    /// hangs from the chassis through fixed or passive (prismatic, revolute) joints only, turns
    /// about an axis across the robot (the root's y) and has a cylinder, sphere or mesh
    /// collision.
    fn not_a_candidate(&self, j: &urdf_rs::Joint, tree: &Tree<'_>) -> Option<String> {
        for p in tree.path_to(j.parent.link.as_str()) {
            match p.joint_type {
                urdf_rs::JointType::Continuous => {
                    return Some(format!(
                        "below the continuous joint '{}' (a caster's wheel on its swivel)",
                        p.name
                    ));
                }
                urdf_rs::JointType::Floating
                | urdf_rs::JointType::Planar
                | urdf_rs::JointType::Spherical => {
                    return Some(format!("below the {:?} joint '{}'", p.joint_type, p.name));
                }
                _ => {}
            }
        }
        let axis = root_axis(j, tree);
        if !across(&axis) {
            return Some(format!(
                "its axis runs along ({:.3}, {:.3}, {:.3}) in the root frame, not across the robot (the root's y axis)",
                axis.x, axis.y, axis.z
            ));
        }
        let child = tree.links[j.child.link.as_str()];
        let mesh = child
            .collision
            .iter()
            .any(|c| matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }));
        if round_radius(child).is_none() && !mesh {
            return Some(format!(
                "link '{}' has no cylinder, sphere or mesh collision",
                j.child.link
            ));
        }
        None
    }

    /// Every continuous joint with the reason it is not a candidate (`None` for a candidate).
    fn assess<'t>(&'t self, tree: &Tree<'_>) -> Vec<(&'t urdf_rs::Joint, Option<String>)> {
        self.urdf
            .joints
            .iter()
            .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Continuous))
            .map(|j| (j, self.not_a_candidate(j, tree)))
            .collect()
    }

    /// The two driven wheel joints: both named, or the one mirrored pair among the candidates
    /// (a named side fixes that side); a detection is noted in `detected`, and every continuous
    /// joint it considered, with why it took or left it, in `considered`.
    pub(super) fn pick_wheels<'t>(
        &'t self,
        names: &JointNames,
        tree: &Tree<'_>,
        detected: &mut Vec<String>,
        considered: &mut Vec<String>,
    ) -> Result<(&'t urdf_rs::Joint, &'t urdf_rs::Joint)> {
        let (named_left, named_right) = self.named_wheels(names)?;
        if let (Some(l), Some(r)) = (named_left, named_right) {
            return Ok((l, r));
        }
        let assessed = self.assess(tree);
        let candidates: Vec<&urdf_rs::Joint> = assessed
            .iter()
            .filter(|(_, why)| why.is_none())
            .map(|(j, _)| *j)
            .collect();
        let lefts: Vec<&urdf_rs::Joint> = named_left.map_or(candidates.clone(), |l| vec![l]);
        let rights: Vec<&urdf_rs::Joint> = named_right.map_or(candidates.clone(), |r| vec![r]);
        let pairs = mirrored_pairs(&lefts, &rights, tree);
        let words = |taken: Option<(&str, &str)>| -> Vec<String> {
            assessed
                .iter()
                .map(|(j, why)| {
                    let verdict = match (why, taken) {
                        (Some(why), _) => format!("left out: {why}"),
                        (None, Some((l, _))) if l == j.name => "taken: the left wheel".into(),
                        (None, Some((_, r))) if r == j.name => "taken: the right wheel".into(),
                        (None, Some(_)) => {
                            "left out: a candidate, but not in the mirrored pair".into()
                        }
                        (None, None) => {
                            let c = center_m(j, tree);
                            format!("a candidate at ({:.4}, {:.4}, {:.4}) m", c.x, c.y, c.z)
                        }
                    };
                    format!("continuous joint '{}': {verdict}", j.name)
                })
                .collect()
        };
        match pairs.as_slice() {
            [(l, r)] => {
                detected.push(format!(
                    "wheels: '{}' (left) and '{}' (right): the continuous joints with a round collision that mirror each other across the x-z plane",
                    l.name, r.name
                ));
                considered.extend(words(Some((l.name.as_str(), r.name.as_str()))));
                Ok((*l, *r))
            }
            [] => Err(self.no_wheel_pair(&candidates, tree, &words(None))),
            many => {
                // More than one axle on the ground is not a differential drive.
                let ground = many
                    .iter()
                    .map(|(l, _)| self.bottom_z(l, tree))
                    .fold(f64::INFINITY, f64::min);
                let on_ground: Vec<&urdf_rs::Joint> = candidates
                    .iter()
                    .copied()
                    .filter(|j| {
                        many.iter()
                            .any(|(l, r)| l.name == j.name || r.name == j.name)
                    })
                    .filter(|j| !names.casters.contains(&j.name))
                    .filter(|j| (self.bottom_z(j, tree) - ground).abs() <= MIRROR_TOLERANCE_M)
                    .collect();
                if on_ground.len() > 2 {
                    return Err(self.not_a_ddmr(&on_ground));
                }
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

    /// The lowest point of a wheel candidate's round collision in the root frame (its centre
    /// less its radius), m.
    fn bottom_z(&self, j: &urdf_rs::Joint, tree: &Tree<'_>) -> f64 {
        let radius = round_radius(tree.links[j.child.link.as_str()]).unwrap_or(0.0);
        center_m(j, tree).z - radius
    }

    /// "not a differential drive": `driven` are the continuous wheel joints on the ground.
    fn not_a_ddmr(&self, driven: &[&urdf_rs::Joint]) -> Error {
        let list = driven
            .iter()
            .map(|j| format!("'{}'", j.name))
            .collect::<Vec<_>>()
            .join(", ");
        self.err(
            "robot (wheel joints)",
            format!(
                "not a differential drive ({} driven wheels: {list}): cosim models two driven wheels on one axle and free casters, and these continuous joints all turn a round wheel across the robot on the ground. If all but two roll freely, name those as casters ([robot] caster_joints = [...] in the scenario, or --caster-joint)",
                driven.len()
            ),
        )
    }

    /// Refuses the robot when continuous joints other than the wheel pair `[left, right]` turn
    /// candidate wheels in mirrored pairs (another axle) that touch the ground plane `ground_z`
    /// (within `band_m` below and 1 mm above), unless they are named as casters. A candidate
    /// without a mirror partner (a centre idler wheel) is left to the casters.
    pub(super) fn check_two_driven(
        &self,
        names: &JointNames,
        tree: &Tree<'_>,
        [left, right]: [&urdf_rs::Joint; 2],
        ground_z: f64,
        band_m: f64,
    ) -> Result<()> {
        let others: Vec<&urdf_rs::Joint> = self
            .assess(tree)
            .into_iter()
            .filter(|(j, why)| {
                why.is_none()
                    && j.name != left.name
                    && j.name != right.name
                    && !names.casters.contains(&j.name)
            })
            .map(|(j, _)| j)
            .filter(|j| {
                let dz = self.bottom_z(j, tree) - ground_z;
                (-band_m..=MIRROR_TOLERANCE_M).contains(&dz)
            })
            .collect();
        let others: Vec<&urdf_rs::Joint> = others
            .iter()
            .copied()
            .filter(|a| {
                others
                    .iter()
                    .any(|b| mirrored(a, b, tree) || mirrored(b, a, tree))
            })
            .collect();
        if others.is_empty() {
            return Ok(());
        }
        let driven: Vec<&urdf_rs::Joint> = [left, right].into_iter().chain(others).collect();
        Err(self.not_a_ddmr(&driven))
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
    fn no_wheel_pair(
        &self,
        candidates: &[&urdf_rs::Joint],
        tree: &Tree<'_>,
        considered: &[String],
    ) -> Error {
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
        let list = if considered.is_empty() {
            "the URDF has no continuous joint".to_string()
        } else {
            considered.join("; ")
        };
        self.err(
            "robot (wheel joints)",
            format!(
                "no pair of continuous joints with a cylinder or sphere collision, across the robot, mirrors across the root link's x-z plane (within 1 mm): {list}; {WHEEL_NAMES_HINT}"
            ),
        )
    }

    pub(super) fn wheel(
        &self,
        joint: &urdf_rs::Joint,
        tree: &Tree<'_>,
        center_m: Vector3<f64>,
        part: RigidPart,
        robot_mass_kg: f64,
    ) -> Result<Wheel> {
        let link = joint.child.link.as_str();
        let axis = root_axis(joint, tree);
        if !across(&axis) {
            return Err(self.err(
                format!("joint '{}'.axis", joint.name),
                format!(
                    "a wheel axis must be along the robot's y axis; it runs along ({:.3}, {:.3}, {:.3}) in the root frame",
                    axis.x, axis.y, axis.z
                ),
            ));
        }
        let min_kg = MIN_WHEEL_MASS_FRACTION * robot_mass_kg;
        if !(part.mass_kg >= min_kg && part.mass_kg > 0.0) {
            return Err(self.err(
                format!("link '{link}'.inertial.mass"),
                format!(
                    "a wheel of {} kg on a {} kg robot: a wheel must weigh at least {} % of the robot ({} kg); the engine cannot carry a lighter one",
                    crate::units::fmt_num(part.mass_kg),
                    crate::units::fmt_num(robot_mass_kg),
                    crate::units::fmt_num(100.0 * MIN_WHEEL_MASS_FRACTION),
                    crate::units::fmt_num(min_kg)
                ),
            ));
        }
        self.refuse_flat_cylinder(joint, tree.links[link])?;
        let round = round_radius(tree.links[link]);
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
        let width_m = tree.links[link]
            .collision
            .iter()
            .find_map(|c| match c.geometry {
                urdf_rs::Geometry::Cylinder { length, radius } if radius == radius_m => {
                    Some(length)
                }
                _ => None,
            });
        Ok(Wheel {
            joint: joint.name.clone(),
            width_m,
            link: link.to_string(),
            center_m,
            radius_m,
            part,
            axis_sign: axis.y.signum(),
            mesh_cylinder,
            effort_limit_nm: positive(joint.limit.effort),
            velocity_limit_radps: positive(joint.limit.velocity),
            motor: crate::model::Motor::from_urdf_limits(
                positive(joint.limit.effort),
                positive(joint.limit.velocity),
            ),
        })
    }
}

/// A joint limit's value when it is a positive finite number (urdf-rs reads a missing limit as
/// 0).
fn positive(v: f64) -> Option<f64> {
    (v.is_finite() && v > 0.0).then_some(v)
}
