//! The casters: the named caster joints, or the links other than the wheels whose collision
//! touches the wheels' ground plane at rest; each caster's contact point and stand-in ball.
//!
//! **Supports off the plane.** A support whose lowest point is within [`GROUND_TOLERANCE_M`]
//! above or [`GROUND_SNAP_M`] below the wheels' ground plane is taken on the plane (stated): a
//! tyre, a suspension or the floor takes up that much (iRobot Create 3's caster is 2.25 mm below
//! its wheels with the wheel drops at zero). Further below, the robot would rest on it and the
//! wheels would not touch: refused. A link up to [`NEAR_ABOVE_M`] above the plane (Kobuki's back
//! caster, 2 mm up) carries no load at rest: it is left out, named with its height.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Vector3;

use super::converter::Converter;
use super::tree::{Tree, is_fixed};
use crate::error::{Error, FieldError, Result};
use crate::model::parts::{Body, Caster, JointNames};
use crate::model::support::MAX_CASTERS;

/// A support up to this above the wheels' ground plane touches it, m.
pub(super) const GROUND_TOLERANCE_M: f64 = 1e-3;

/// A support up to this below the wheels' ground plane is brought to it, m.
pub(super) const GROUND_SNAP_M: f64 = 3e-3;

/// A link up to this above the wheels' ground plane is named as left out, m.
const NEAR_ABOVE_M: f64 = 5e-3;

/// A link near the ground but above it: its caster unit's joint, the link, its height above the
/// plane (m) and its geometry in words.
type Above<'t> = (&'t str, &'t str, f64, String);

/// `'a', 'b'`: the joints of caster units, quoted, for a message.
fn joint_list<T>(units: &[(&urdf_rs::Joint, T)]) -> String {
    units
        .iter()
        .map(|(j, _)| format!("'{}'", j.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A link above the plane, in words.
fn above_words((joint, link, height_m, words): &Above<'_>) -> String {
    format!(
        "link '{link}' (joint '{joint}'): its lowest point ({words}) is {:.2} mm above the wheels' ground plane",
        1e3 * height_m
    )
}

impl Converter<'_> {
    /// Caster units found by detection: (joint, links) for every link other than the wheels
    /// and the root whose collision touches the ground plane; below a movable joint, the unit is
    /// that joint's whole subtree (a swivel caster with its wheel).
    #[allow(clippy::too_many_arguments)]
    fn detect_casters<'t>(
        &'t self,
        tree: &Tree<'t>,
        body_of: &BTreeMap<&str, Body>,
        origin_z: f64,
        ground_z: f64,
        warnings: &mut Vec<String>,
        above: &mut Vec<Above<'t>>,
    ) -> Result<Vec<(&'t urdf_rs::Joint, Vec<&'t str>)>> {
        let mut units: Vec<(&urdf_rs::Joint, Vec<&str>)> = Vec::new();
        let mut seen = BTreeSet::new();
        let mut below = Vec::new();
        for j in &self.urdf.joints {
            let link = j.child.link.as_str();
            if body_of[link] != Body::Chassis {
                continue;
            }
            let Some(low) = self.detectable_lowest(link, tree, warnings)? else {
                continue;
            };
            if let Some(note) = &low.note
                && !warnings.contains(note)
            {
                warnings.push(note.clone());
            }
            let z = low.z_m - origin_z;
            if z < ground_z - GROUND_SNAP_M {
                // Every such link in one message.
                below.push(FieldError::new(
                    format!("link '{link}'.collision"),
                    format!(
                        "reaches {:.2} mm below the wheels' ground plane, more than the {} mm cosim takes up: the robot would rest on it and not on its wheels; lower the wheels or raise it (its lowest point: {})",
                        1e3 * (ground_z - z),
                        1e3 * GROUND_SNAP_M,
                        low.words
                    ),
                ));
                continue;
            }
            let path = tree.path_to(link);
            let unit_joint = path.iter().find(|p| !is_fixed(p)).copied().unwrap_or(j);
            if z > ground_z + GROUND_TOLERANCE_M {
                if z <= ground_z + NEAR_ABOVE_M {
                    above.push((unit_joint.name.as_str(), link, z - ground_z, low.words));
                }
                continue;
            }
            if seen.insert(unit_joint.name.as_str()) {
                units.push((
                    unit_joint,
                    tree.subtree(unit_joint.child.link.as_str(), &self.urdf.joints),
                ));
            }
        }
        if !below.is_empty() {
            return Err(Error::problems(self.path, below));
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
    ) -> Result<(Vec<Caster>, Vec<String>)> {
        let hint = "name them with [robot] caster_joints = [...] in the scenario, or --caster-joint (repeatable)";
        let mut above = Vec::new();
        let units: Vec<(&urdf_rs::Joint, Vec<&str>)> = if names.casters.is_empty() {
            let units =
                self.detect_casters(tree, body_of, origin.z, ground_z, warnings, &mut above)?;
            if units.is_empty() {
                let skipped: Vec<String> = warnings
                    .iter()
                    .cloned()
                    .chain(above.iter().map(above_words))
                    .collect();
                let skipped = if skipped.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", skipped.join("; "))
                };
                return Err(self.err(
                    "robot (caster joints)",
                    format!(
                        "no caster: no link other than the wheels has a collision geometry touching the wheels' ground plane z = {ground_z:.4} m (from 1 mm above to {} mm below) at rest; {hint}{skipped}",
                        1e3 * GROUND_SNAP_M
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
        let casters = units
            .iter()
            .map(|(j, links)| self.caster(j, links, tree, origin, ground_z))
            .collect::<Result<Vec<Caster>>>()?;
        let taken: Vec<&str> = units.iter().map(|(j, _)| j.name.as_str()).collect();
        let left_out = above
            .iter()
            .filter(|a| !taken.contains(&a.0))
            .map(|a| {
                format!(
                    "{}: left out of the supports (it carries no load at rest)",
                    above_words(a)
                )
            })
            .collect();
        Ok((casters, left_out))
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
        if !(-GROUND_SNAP_M..=GROUND_TOLERANCE_M).contains(&offset) {
            return Err(self.err(
                format!("joint '{name}'.origin"),
                format!(
                    "the caster's lowest point ({}) is at z = {:.4} m but the wheels touch z = {ground_z:.4} m: it must rest on the same ground plane (from 1 mm above to {} mm below)",
                    low.words, contact.z, 1e3 * GROUND_SNAP_M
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
