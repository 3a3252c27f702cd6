//! `[robot]`: the URDF, the joints it would otherwise detect, where its packages are found,
//! and its xacro arguments; the robot loaded from it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::input::check_input_file;
use crate::error::{Error, Result};
use crate::model::{JointNames, MAX_CASTERS, Robot, Sources, load_robot_from};

/// `[robot]`: the URDF and, optionally, the joints it would otherwise detect.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RobotSection {
    urdf: PathBuf,
    /// Default: detected (the mirrored pair of continuous wheel joints).
    left_wheel_joint: Option<String>,
    right_wheel_joint: Option<String>,
    /// One caster joint (kept for older scenarios); or `caster_joints` for one to four.
    caster_joint: Option<String>,
    caster_joints: Option<Vec<String>>,
    /// Folders searched for `package://` mesh URIs (relative to the scenario), before
    /// `ROS_PACKAGE_PATH`.
    #[serde(default)]
    package_path: Vec<PathBuf>,
    /// xacro's arguments for a robot file that needs xacro (`{ name = "value" }`); the command
    /// line's `--xacro-arg` come after them (the last of a name wins).
    #[serde(default)]
    xacro_args: BTreeMap<String, String>,
}

impl RobotSection {
    pub(super) fn names(&self, path: &Path) -> Result<JointNames> {
        let casters = match (&self.caster_joint, &self.caster_joints) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    path,
                    "robot.caster_joints",
                    "give `caster_joint` or `caster_joints`, not both",
                ));
            }
            (Some(one), None) => vec![one.clone()],
            (None, Some(list)) if list.is_empty() || list.len() > MAX_CASTERS => {
                return Err(Error::invalid(
                    path,
                    "robot.caster_joints",
                    format!("one to {MAX_CASTERS} joint names, got {}", list.len()),
                ));
            }
            (None, Some(list)) => list.clone(),
            (None, None) => Vec::new(),
        };
        let caster_field = |k: usize| {
            if self.caster_joints.is_some() {
                format!("robot.caster_joints[{k}]")
            } else {
                "robot.caster_joint".to_string()
            }
        };
        let wheels = [
            ("robot.left_wheel_joint", &self.left_wheel_joint),
            ("robot.right_wheel_joint", &self.right_wheel_joint),
        ];
        let named = wheels
            .iter()
            .filter_map(|(f, n)| n.as_ref().map(|n| (f.to_string(), n)))
            .chain(
                casters
                    .iter()
                    .enumerate()
                    .map(|(k, c)| (caster_field(k), c)),
            );
        for (field, name) in named {
            if name.trim().is_empty() {
                return Err(Error::invalid(
                    path,
                    field,
                    "a joint name must not be empty",
                ));
            }
            if name.trim() != name {
                return Err(Error::invalid(
                    path,
                    field,
                    format!("joint name {name:?} has spaces at its start or end"),
                ));
            }
        }
        if let (Some(l), Some(r)) = (&self.left_wheel_joint, &self.right_wheel_joint)
            && l == r
        {
            return Err(Error::invalid(
                path,
                "robot.right_wheel_joint",
                format!(
                    "joint '{r}' is named twice: it is robot.left_wheel_joint too (each wheel has its own joint)"
                ),
            ));
        }
        for (k, c) in casters.iter().enumerate() {
            if wheels.iter().any(|(_, w)| w.as_ref() == Some(c)) {
                return Err(Error::invalid(
                    path,
                    caster_field(k),
                    format!("joint '{c}' is named as a wheel too"),
                ));
            }
            if casters[..k].contains(c) {
                return Err(Error::invalid(
                    path,
                    caster_field(k),
                    format!("joint '{c}' is named twice"),
                ));
            }
        }
        Ok(JointNames {
            left_wheel: self.left_wheel_joint.clone(),
            right_wheel: self.right_wheel_joint.clone(),
            casters,
        })
    }
}

impl RobotSection {
    /// The robot of the URDF (relative to `dir`, the scenario's folder), with the joints
    /// `names`; packages are looked up in `first`'s folders, then in the folders of
    /// `package_path`; xacro gets `xacro_args`, then `first`'s.
    pub(super) fn load(
        &self,
        path: &Path,
        dir: &Path,
        names: &JointNames,
        first: &Sources,
    ) -> Result<Robot> {
        let package_paths: Vec<PathBuf> = first
            .package_paths
            .iter()
            .cloned()
            .chain(self.package_path.iter().map(|p| dir.join(p)))
            .collect();
        let xacro_args = self
            .xacro_args
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .chain(first.xacro_args.iter().cloned())
            .collect();
        let sources = Sources {
            package_paths,
            xacro_args,
        };
        let urdf_path = dir.join(&self.urdf);
        check_input_file(&urdf_path).map_err(|m| Error::invalid(path, "robot.urdf", m))?;
        load_robot_from(&urdf_path, names, &sources).map_err(|e| match e {
            // A joint this scenario named is the scenario's field, checked against the URDF.
            Error::Invalid {
                field,
                message,
                path: urdf,
            } if field.starts_with("robot.") => Error::invalid(
                path,
                self.scenario_field(&field),
                format!("{message} (in {})", urdf.display()),
            ),
            other => other,
        })
    }

    /// The scenario's own name for a joint field the robot loader blames: it says
    /// `robot.caster_joint` for a single caster, whichever key named it.
    pub(super) fn scenario_field(&self, field: &str) -> String {
        match field {
            "robot.caster_joint" if self.caster_joints.is_some() => "robot.caster_joints[0]".into(),
            other => other.to_string(),
        }
    }
}
