//! `cosim inspect URDF|SCENARIO`: the robot's derived parameters and the engine's view of them
//! ([`crate::inspect`]).

use std::path::PathBuf;

use super::{Outcome, PackagePaths};
use crate::error::Error;
use crate::inspect::Inspected;
use crate::model::JointNames;
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct InspectCommand {
    /// A `.urdf` or a scenario `.toml`.
    file: PathBuf,
    /// Overrides and search paths for a bare URDF.
    #[command(flatten)]
    urdf: UrdfArgs,
}

/// What `inspect` takes besides the file, for a bare URDF (a scenario names these in `[robot]`).
#[derive(Debug, Clone, Default, clap::Args)]
pub(super) struct UrdfArgs {
    /// The left wheel's continuous joint (default: detected).
    #[arg(long)]
    pub left_wheel_joint: Option<String>,
    /// The right wheel's continuous joint (default: detected).
    #[arg(long)]
    pub right_wheel_joint: Option<String>,
    /// A caster joint, repeatable for up to four casters (default: detected).
    #[arg(long)]
    pub caster_joint: Vec<String>,
    #[command(flatten)]
    pub package_paths: PackagePaths,
}

impl UrdfArgs {
    fn names(&self) -> JointNames {
        JointNames {
            left_wheel: self.left_wheel_joint.clone(),
            right_wheel: self.right_wheel_joint.clone(),
            casters: self.caster_joint.clone(),
        }
    }

    fn is_empty(&self) -> bool {
        self.left_wheel_joint.is_none()
            && self.right_wheel_joint.is_none()
            && self.caster_joint.is_empty()
    }
}

impl InspectCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        let (file, args) = (&self.file, &self.urdf);
        let is_toml = file.extension().is_some_and(|e| e == "toml");
        if is_toml && !args.is_empty() {
            return Err(Error::invalid(
                file,
                "robot",
                "joint names of a scenario go in its [robot] section (left_wheel_joint, right_wheel_joint, caster_joints), not on the command line",
            ));
        }
        let inspected = if is_toml {
            Inspected::of_scenario(&Scenario::load_with_sources(
                file,
                &args.package_paths.sources(),
            )?)
        } else {
            Inspected::of_urdf(file, &args.names(), &args.package_paths.sources())?
        };
        // The model's numbers first: the engine's need a settling run.
        crate::text::out!("{}", inspected.model_text());
        let (text, problem) = inspected.engine_report()?;
        crate::text::out!("{text}");
        match problem {
            None => Ok(Outcome::Ok),
            Some(message) => Err(Error::EngineHealth {
                message,
                time_s: inspected.settings.settle_s,
            }),
        }
    }
}
