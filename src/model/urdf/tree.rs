//! The link tree of a URDF with its movable joints at given positions (zero unless held
//! elsewhere): link poses in the root frame, the joint above each link, and joint lookup by name.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::converter::Converter;
use super::problems::finite_pose;
use crate::error::Result;

pub(super) fn iso(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yw),
    )
}

/// The motion of joint `j` at position `q` (m for a prismatic joint, rad for a rotating one), in
/// the joint's frame.
pub(super) fn motion(j: &urdf_rs::Joint, q: f64) -> Isometry3<f64> {
    let axis = Vector3::from(j.axis.xyz.0);
    if q == 0.0 || axis.norm() == 0.0 {
        return Isometry3::identity();
    }
    match j.joint_type {
        urdf_rs::JointType::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.normalize() * q),
            UnitQuaternion::identity(),
        ),
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), q),
        ),
        _ => Isometry3::identity(),
    }
}

/// Positions of the joints held away from zero, by joint name (m or rad).
pub(super) type Positions = BTreeMap<String, f64>;

/// The kinematic tree with the joints at their [`Positions`].
pub(super) struct Tree<'a> {
    pub(super) root: &'a str,
    /// Pose of every link in the root frame.
    pub(super) root_from_link: BTreeMap<&'a str, Isometry3<f64>>,
    /// The joint whose child each link is.
    pub(super) joint_of_child: BTreeMap<&'a str, &'a urdf_rs::Joint>,
    pub(super) links: BTreeMap<&'a str, &'a urdf_rs::Link>,
}

impl<'a> Tree<'a> {
    /// `link` and every link below it.
    pub(super) fn subtree(&self, link: &'a str, joints: &'a [urdf_rs::Joint]) -> Vec<&'a str> {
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
    pub(super) fn path_to(&self, link: &str) -> Vec<&'a urdf_rs::Joint> {
        let mut out = Vec::new();
        let mut at = link;
        while let Some(j) = self.joint_of_child.get(at) {
            out.push(*j);
            at = j.parent.link.as_str();
        }
        out.reverse();
        out
    }

    /// Rotation of a joint's frame in the root frame.
    pub(super) fn joint_rotation(&self, j: &urdf_rs::Joint) -> UnitQuaternion<f64> {
        self.root_from_link[j.parent.link.as_str()].rotation * iso(&j.origin).rotation
    }
}

pub(super) fn is_fixed(j: &urdf_rs::Joint) -> bool {
    matches!(j.joint_type, urdf_rs::JointType::Fixed)
}

impl Converter<'_> {
    /// The tree with every joint at zero.
    pub(super) fn tree(&self) -> Result<Tree<'_>> {
        self.tree_at(&Positions::new())
    }

    /// The tree with the joints of `positions` there and the others at zero.
    pub(super) fn tree_at(&self, positions: &Positions) -> Result<Tree<'_>> {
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
                let q = positions.get(&j.name).copied().unwrap_or(0.0);
                root_from_link.insert(
                    child,
                    root_from_link[parent] * iso(&j.origin) * motion(j, q),
                );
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

    pub(super) fn joint_named(&self, name: &str, field: &str) -> Result<&urdf_rs::Joint> {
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
}
