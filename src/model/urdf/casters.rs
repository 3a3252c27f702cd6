//! The casters: the named caster joints, or the links other than the wheels whose collision
//! touches the wheels' ground plane at rest; each caster's contact point and stand-in ball.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Vector3;

use super::Converter;
use super::tree::{Tree, is_fixed};
use crate::error::Result;
use crate::model::robot::{Body, Caster, JointNames};
use crate::model::support::MAX_CASTERS;

/// A caster or a wheel must rest on the wheels' ground plane within this, m.
const GROUND_TOLERANCE_M: f64 = 1e-3;

/// `'a', 'b'`: the joints of caster units, quoted, for a message.
fn joint_list<T>(units: &[(&urdf_rs::Joint, T)]) -> String {
    units
        .iter()
        .map(|(j, _)| format!("'{}'", j.name))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Converter<'_> {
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
    pub(super) fn pick_casters(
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
