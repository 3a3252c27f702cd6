//! The scenario file: TOML, strict (`deny_unknown_fields`), paths relative to the file.
//!
//! ```toml
//! name = "paper"
//! [robot]       # urdf; optional joint names (else detected), package_path, xacro_args
//! [payload]     # mass_kg, position_m
//! [friction]    # mu = 0.355, or load_cell_data = "../data/load_cell_table1.toml"
//! [trajectory]  # points_m (or file = "plan.csv" | "run.mcap" with topic, or spin_angle_rad),
//!               # degree, cruise_speed_mps, accel_limit_mps2, profile (trapezoidal,
//!               # paper_constant, friction_limited with eta_margin, max_speed_mps,
//!               # profile_scale), omega, dt_s, fit_knot_spacing_m/_s
//! [model]       # friction_reading, rolling_resistance, lateral_split
//! [drive]       # the wheels' motors: stall_torque_nm, no_load_speed_radps, gear_ratio,
//!               # rotor_inertia_kgm2, continuous_torque_nm (else the URDF's <limit>)
//! [engine]      # solver_iterations, drive, PI gains, contact stiffness, health limits
//! [slip]        # engine slip thresholds
//! [tolerances]  # the gates of `cosim check` (unset: the defaults of `compare`)
//! [expect]      # declared slip (an undeclared one fails the path's gate)
//! ```
//!
//! The files below it, by section: `file` (the file as read, one struct per section, and the
//! checks that need no robot), `robot_section`, `friction_section`, `payload`, `drive`,
//! `ros_controller` (a `[drive] controller` file and the limits it sets), `input` (the files a
//! scenario names, the plan among them), `bounds`; this file assembles the loaded [`Scenario`],
//! which holds the plan beside the `[trajectory]` section, not inside it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;

use crate::compare::{Expectations, SlipThresholds, Tolerances};
use crate::dynamics::ModelOptions;
use crate::engine::EngineSettings;
use crate::error::{Error, FieldError, Result};
use crate::friction::{FrictionEstimate, FrictionLaw};
use crate::model::{DdmrParams, Robot, Sources, check_com_height};
use crate::trajectory::{Plan, Reference, TrajectorySpec, build_reference_from};
use file::ScenarioFile;
use input::{read_controller, read_plan, section};

mod bounds;
mod drive;
mod file;
mod friction_section;
mod input;
mod payload;
mod robot_section;
mod ros_controller;

pub(crate) use bounds::{MAX_PAYLOAD_KG, check_name};
pub use drive::DriveSection;
pub use payload::Payload;
pub use ros_controller::DiffDriveParams;

/// A loaded, checked scenario: everything both sides need.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name (from the file, else its stem).
    pub name: String,
    /// The scenario file.
    pub path: PathBuf,
    /// What it tests.
    pub description: String,
    /// The robot as both sides model it (payload attached, engine substitutions applied).
    pub robot: Robot,
    /// The robot as the URDF has it, before payload and substitutions.
    pub urdf_robot: Robot,
    /// The payload.
    pub payload: Payload,
    /// Wheel–ground friction coefficient.
    pub mu: f64,
    /// Where μ came from, in words.
    pub mu_source: String,
    /// The engine's wheel–ground μ: [`Scenario::mu`] unless `friction.engine_mu` deliberately
    /// sets another (a floor that differs from the identified one, or a test of the gates).
    pub engine_mu: f64,
    /// The load-cell identification, when μ came from data.
    pub friction: Option<FrictionEstimate>,
    /// Reference motion.
    pub trajectory: TrajectorySpec,
    /// The plan read from `[trajectory] file`, if any (the path is fitted to its poses).
    pub plan: Option<Arc<Plan>>,
    /// Analytic-model options.
    pub model: ModelOptions,
    /// The wheels' motors (`[drive]`), applied to [`Scenario::robot`].
    pub drive: DriveSection,
    /// The `[drive] controller` file's parameters, when there is one.
    pub controller: Option<DiffDriveParams>,
    /// What the controller file bounded and where it disagrees with the URDF, in words.
    pub drive_notes: Vec<String>,
    /// Engine settings.
    pub engine: EngineSettings,
    /// Engine slip thresholds.
    pub slip: SlipThresholds,
    /// Check gates.
    pub tolerances: Tolerances,
    /// Declared slip.
    pub expect: Expectations,
    /// The load-cell data file, when μ came from one.
    pub load_cell_path: Option<PathBuf>,
}

impl Scenario {
    /// How the model calls slip for this scenario's engine drive: the `[slip]` thresholds on
    /// the predicted slide ([`crate::dynamics::SlipRule`]).
    pub fn slip_rule(&self) -> crate::dynamics::SlipRule {
        use crate::engine::DriveMode;
        let gain = match self.engine.drive {
            DriveMode::OpenLoop => None,
            // Each wheel's own gain: the mean of the two modes' (`PiGains`).
            DriveMode::FeedforwardPi => {
                let g =
                    crate::engine::PiGains::of(&self.engine, &self.params(), self.trajectory.dt_s);
                Some(0.5 * (g.kp_nm_per_radps[0] + g.kp_nm_per_radps[1]))
            }
            DriveMode::Velocity => Some(self.engine.motor_damping_nms_per_rad),
        };
        self.slip.rule(gain)
    }

    /// Reads and checks a scenario file (and the URDF and data files it names): parse, joint
    /// names, name, robot, friction, the other sections, then the robot with its payload.
    pub fn load(path: &Path) -> Result<Scenario> {
        Self::load_with_sources(path, &Sources::default())
    }

    /// [`Scenario::load`], with `sources`' folders searched for packages before the scenario's
    /// `[robot] package_path` (and `ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH`), and its xacro
    /// arguments after the scenario's `[robot] xacro_args`.
    pub(crate) fn load_with_sources(path: &Path, sources: &Sources) -> Result<Scenario> {
        let file = ScenarioFile::read(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let names = file.robot.names(path)?;
        let name = file.scenario_name(path)?;
        let urdf_robot = file.robot.load(path, dir, &names, sources)?;
        let friction = file.friction.resolve(path, dir)?;
        file.validate_sections(path)?;
        let plan = read_plan(path, dir, &file.trajectory)?.map(Arc::new);
        let mut trajectory = file.trajectory;
        let controller = match &file.drive.controller {
            Some(name) => Some(read_controller(path, &dir.join(name))?),
            None => None,
        };
        let mut s = Scenario {
            name,
            path: path.to_path_buf(),
            description: file.description,
            robot: urdf_robot.clone(),
            urdf_robot,
            payload: file.payload,
            mu: friction.mu,
            mu_source: friction.mu_source,
            engine_mu: friction.engine_mu,
            friction: friction.estimate,
            trajectory,
            plan,
            model: file.model,
            drive: file.drive,
            controller: None,
            drive_notes: Vec::new(),
            engine: file.engine,
            slip: file.slip,
            tolerances: file.tolerances,
            expect: file.expect,
            load_cell_path: friction.load_cell_path,
        };
        s.rebuild_robot()?;
        if let (Some(c), Some(name)) = (controller, s.drive.controller.clone()) {
            let file = dir.join(name);
            trajectory = s.trajectory.clone();
            let plan_is_timed = s.plan.as_ref().is_some_and(|p| p.t_s.is_some());
            s.drive_notes =
                ros_controller::bound_by_controller(&c, &file, &mut trajectory, plan_is_timed);
            let p = s.urdf_robot.params();
            s.drive_notes.extend(c.mismatches(
                &file,
                2.0 * p.half_track_m,
                [s.urdf_robot.left.radius_m, s.urdf_robot.right.radius_m],
            ));
            section(path, "trajectory", trajectory.validate())?;
            s.trajectory = trajectory;
            s.controller = Some(c);
        }
        Ok(s)
    }

    /// Re-derives [`Scenario::robot`] from the URDF robot, the payload and the engine settings.
    fn rebuild_robot(&mut self) -> Result<()> {
        let p = self.payload;
        let r = self.urdf_robot.params().wheel_radius_m;
        bounds::payload(&p, r).map_err(|e| e.in_file(&self.path, ""))?;
        let mut robot = self.drive.apply(
            &self
                .urdf_robot
                .with_payload(p.mass_kg, Vector3::from(p.position_m)),
        );
        if self.engine.isotropic_wheel_inertia {
            robot = robot.with_isotropic_wheels();
        }
        robot
            .check_support()
            .and_then(|()| check_com_height(&robot))
            .map_err(|e| Error::invalid(&self.path, "payload.position_m", e))?;
        self.robot = robot;
        Ok(())
    }

    /// The files the scenario reads: itself, the robot file (URDF or xacro source), the meshes
    /// it names, the load-cell data, the plan file (CSV or bag) and the `[drive] controller`
    /// file (each if any). The files a xacro source includes are not listed: their expansion is
    /// in [`Robot::expanded_urdf`].
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut v = vec![self.path.clone(), self.urdf_robot.source.clone()];
        v.extend(self.load_cell_path.clone());
        v.extend(self.plan.as_ref().map(|p| p.file.clone()));
        v.extend(self.urdf_robot.mesh_files.iter().cloned());
        let dir = self.path.parent().unwrap_or(Path::new("."));
        v.extend(self.drive.controller.as_ref().map(|c| dir.join(c)));
        v
    }

    /// The reference motion of the scenario's trajectory (fitted to its plan, if it has one).
    pub fn reference(&self) -> std::result::Result<Reference, FieldError> {
        build_reference_from(&self.trajectory, self.plan.as_deref())
    }

    /// The analytic model's wheel–ground friction law: Coulomb with [`Scenario::mu`] (the only
    /// law a scenario file can give).
    pub(crate) fn friction_law(&self) -> FrictionLaw {
        FrictionLaw::Coulomb { mu: self.mu }
    }

    /// The engine's wheel–ground friction law: Coulomb with [`Scenario::engine_mu`].
    pub(crate) fn engine_friction_law(&self) -> FrictionLaw {
        FrictionLaw::Coulomb { mu: self.engine_mu }
    }

    /// The lumped parameters both sides use.
    pub fn params(&self) -> DdmrParams {
        self.robot.params()
    }

    /// The same scenario with another cruise speed.
    pub fn with_speed(&self, v_mps: f64) -> Result<Scenario> {
        let mut s = self.clone();
        s.trajectory.cruise_speed_mps = v_mps;
        section(&s.path, "trajectory", s.trajectory.validate())?;
        Ok(s)
    }

    /// The same scenario with another μ (both sides).
    pub fn with_mu(&self, mu: f64) -> Result<Scenario> {
        section(&self.path, "", bounds::mu("friction.mu", mu))?;
        let mut s = self.clone();
        s.mu = mu;
        s.engine_mu = mu;
        s.mu_source = format!("overridden: mu = {mu}");
        Ok(s)
    }

    /// The same scenario with another payload mass.
    pub fn with_payload_kg(&self, kg: f64) -> Result<Scenario> {
        let mut s = self.clone();
        s.payload.mass_kg = kg;
        s.rebuild_robot()?;
        Ok(s)
    }
}
