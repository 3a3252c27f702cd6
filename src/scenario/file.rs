//! The scenario file as read: strict TOML (`deny_unknown_fields`), one struct per section,
//! and the checks of the sections that need no robot.

use std::path::Path;

use serde::Deserialize;

use super::bounds::{self, check_name};
use super::drive::DriveSection;
use super::friction_section::FrictionSection;
use super::input::section;
use super::payload::Payload;
use super::robot_section::RobotSection;
use crate::compare::{Expectations, SlipThresholds, Tolerances};
use crate::config::parse_toml;
use crate::dynamics::ModelOptions;
use crate::engine::{EngineSettings, MAX_CONTACT_FREQUENCY_TIMES_DT};
use crate::error::{Error, Result, read_text};
use crate::trajectory::TrajectorySpec;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    /// A plain file name (it names `out/<name>`): see [`check_name`].
    pub(super) name: Option<String>,
    #[serde(default)]
    pub(super) description: String,
    pub(super) robot: RobotSection,
    #[serde(default)]
    pub(super) payload: Payload,
    pub(super) friction: FrictionSection,
    pub(super) trajectory: TrajectorySpec,
    #[serde(default)]
    pub(super) model: ModelOptions,
    #[serde(default)]
    pub(super) drive: DriveSection,
    #[serde(default)]
    pub(super) engine: EngineSettings,
    #[serde(default)]
    pub(super) slip: SlipThresholds,
    #[serde(default)]
    pub(super) tolerances: Tolerances,
    #[serde(default)]
    pub(super) expect: Expectations,
}

impl ScenarioFile {
    /// Reads and parses the scenario file (strict TOML, no checks beyond its shape).
    pub(super) fn read(path: &Path) -> Result<ScenarioFile> {
        let text = read_text(path)?;
        parse_toml(path, &text)
    }

    /// The scenario's name: `name`, else the file's stem; a plain file name (see
    /// [`check_name`]).
    pub(super) fn scenario_name(&self, path: &Path) -> Result<String> {
        let name = match &self.name {
            Some(n) => n.clone(),
            None => path
                .file_stem()
                .map_or("scenario".into(), |s| s.to_string_lossy().into_owned()),
        };
        check_name(&name).map_err(|m| match self.name {
            Some(_) => Error::invalid(path, "name", m),
            None => Error::invalid(
                path,
                "name",
                format!("not set, so the file's name is the scenario's, and {m}: set `name`"),
            ),
        })?;
        Ok(name)
    }

    /// Checks every section that needs no robot: trajectory, model, engine (and its contact
    /// frequency against the time step), slip, tolerances and expect, in that order.
    pub(super) fn validate_sections(&self, path: &Path) -> Result<()> {
        section(path, "trajectory", self.trajectory.validate())?;
        section(path, "model", self.model.validate())?;
        section(path, "drive", self.drive.validate())?;
        section(path, "engine", self.engine.validate())?;
        self.check_contact_chatter(path)?;
        section(path, "slip", self.slip.validate())?;
        section(path, "tolerances", self.tolerances.validate())?;
        section(
            path,
            "tolerances",
            self.tolerances.validate_for(self.engine.drive),
        )?;
        section(path, "expect", bounds::expect(&self.expect))
    }

    /// `engine.contact_frequency_hz * trajectory.dt_s` at most
    /// [`MAX_CONTACT_FREQUENCY_TIMES_DT`], above which the contact chatters.
    pub(super) fn check_contact_chatter(&self, path: &Path) -> Result<()> {
        let product = self.engine.contact_frequency_hz * self.trajectory.dt_s;
        if product > MAX_CONTACT_FREQUENCY_TIMES_DT + 1e-12 {
            return Err(Error::invalid(
                path,
                "engine.contact_frequency_hz",
                format!(
                    "{} Hz with trajectory.dt_s = {} s: the contact chatters above frequency * dt = {MAX_CONTACT_FREQUENCY_TIMES_DT} (got {product:.3}); lower one of them",
                    self.engine.contact_frequency_hz, self.trajectory.dt_s
                ),
            ));
        }
        Ok(())
    }
}
