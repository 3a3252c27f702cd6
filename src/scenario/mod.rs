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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use crate::bag::BagMotion;
use crate::compare::{Expectations, SlipThresholds, Tolerances};
use crate::config::parse_toml;
use crate::dynamics::ModelOptions;
use crate::engine::{EngineSettings, MAX_CONTACT_FREQUENCY_TIMES_DT};
use crate::error::{Error, FieldError, Result, read_text};
use crate::friction::{FrictionEstimate, FrictionLaw, LoadCellData};
use crate::model::{
    DdmrParams, JointNames, MAX_CASTERS, Robot, Sources, check_com_height, load_robot_from,
};
use crate::trajectory::{Plan, TrajectorySpec};

mod bounds;
mod drive;
mod ros_controller;

pub(crate) use bounds::{MAX_PAYLOAD_KG, check_name};
pub use drive::DriveSection;
pub use ros_controller::DiffDriveParams;

/// Why an input file cannot be read, before it is opened: missing, a folder, a symbolic-link
/// loop, or not a regular file.
fn check_input_file(file: &Path) -> std::result::Result<(), String> {
    match std::fs::metadata(file) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) if m.is_dir() => Err(format!("{} is a folder, not a file", file.display())),
        Ok(_) => Err(format!("{} is not a regular file", file.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(file).is_ok() {
                Err(format!("{} is a link to a missing file", file.display()))
            } else {
                Err(format!("no such file: {}", file.display()))
            }
        }
        Err(e) if crate::os::is_symlink_loop(&e) => {
            Err(format!("{} is a loop of symbolic links", file.display()))
        }
        Err(e) => Err(format!("cannot read {}: {e}", file.display())),
    }
}

/// Reads the plan a `[trajectory] file` names (relative to the scenario's folder) into the
/// spec: a `.csv` of poses, or a ROS 2 bag (`.mcap`) with `topic`.
fn read_plan(path: &Path, dir: &Path, mut t: TrajectorySpec) -> Result<TrajectorySpec> {
    let Some(name) = &t.file else {
        return Ok(t);
    };
    let file = dir.join(name);
    check_input_file(&file).map_err(|m| Error::invalid(path, "trajectory.file", m))?;
    let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let plan = match (ext.to_ascii_lowercase().as_str(), t.topic.as_deref()) {
        ("csv", None) => Plan::from_csv(&file, &read_text(&file)?)?,
        ("csv", Some(_)) => {
            return Err(Error::invalid(
                path,
                "trajectory.topic",
                "a topic is for a bag (.mcap); a CSV plan has none",
            ));
        }
        ("mcap", Some(topic)) => match crate::bag::read(&file, topic)? {
            BagMotion::Poses(p) => {
                Plan::from_poses(&file, p.stamped.then_some(p.t_s), p.x_m, p.y_m, p.theta_rad)?
            }
            BagMotion::Twists(w) => Plan::from_twists(&file, &w.t_s, &w.v_mps, &w.omega_radps)?,
        },
        ("mcap", None) => {
            // The bag's own message for an unknown topic lists what the file holds.
            let listing = match crate::bag::read(&file, "") {
                Err(Error::Invalid { message, .. }) => message,
                Err(e) => return Err(e),
                Ok(_) => String::new(),
            };
            return Err(Error::invalid(
                path,
                "trajectory.topic",
                format!("a bag needs the topic to read, e.g. topic = \"/plan\": {listing}"),
            ));
        }
        _ => {
            return Err(Error::invalid(
                path,
                "trajectory.file",
                format!(
                    "{}: a plan is a .csv of poses or a ROS 2 bag (.mcap)",
                    file.display()
                ),
            ));
        }
    };
    t.plan = Some(std::sync::Arc::new(plan));
    Ok(t)
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    /// A plain file name (it names `out/<name>`): see [`check_name`].
    name: Option<String>,
    #[serde(default)]
    description: String,
    robot: RobotSection,
    #[serde(default)]
    payload: Payload,
    friction: FrictionSection,
    trajectory: TrajectorySpec,
    #[serde(default)]
    model: ModelOptions,
    #[serde(default)]
    drive: DriveSection,
    #[serde(default)]
    engine: EngineSettings,
    #[serde(default)]
    slip: SlipThresholds,
    #[serde(default)]
    tolerances: Tolerances,
    #[serde(default)]
    expect: Expectations,
}

/// `[robot]`: the URDF and, optionally, the joints it would otherwise detect.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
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
    fn names(&self, path: &Path) -> Result<JointNames> {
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

/// Extra mass rigidly carried by the chassis (the paper's load cases).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// Mass, kg, in [0, 100] (default 0).
    #[serde(default)]
    pub mass_kg: f64,
    /// Position of its centre in the robot frame (axle midpoint, axle height), m
    /// (default: 5 cm ahead of the axle, 8 cm above it); each coordinate within ±5 m, and above
    /// the ground (z > −wheel radius).
    #[serde(default = "d_payload_pos", deserialize_with = "crate::config::exact")]
    pub position_m: [f64; 3],
}
fn d_payload_pos() -> [f64; 3] {
    [0.05, 0.0, 0.08]
}
impl Default for Payload {
    fn default() -> Self {
        Payload {
            mass_kg: 0.0,
            position_m: d_payload_pos(),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionSection {
    /// Wheel–ground μ, in [0.01, 2] (as is one identified from `load_cell_data`).
    mu: Option<f64>,
    load_cell_data: Option<PathBuf>,
    /// The engine's μ, in [0.01, 2] (default: `mu`).
    engine_mu: Option<f64>,
}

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

fn section<T>(path: &Path, section: &str, r: std::result::Result<T, FieldError>) -> Result<T> {
    r.map_err(|e| e.in_file(path, section))
}

impl ScenarioFile {
    /// Reads and parses the scenario file (strict TOML, no checks beyond its shape).
    fn read(path: &Path) -> Result<ScenarioFile> {
        let text = read_text(path)?;
        parse_toml(path, &text)
    }

    /// The scenario's name: `name`, else the file's stem; a plain file name (see
    /// [`check_name`]).
    fn scenario_name(&self, path: &Path) -> Result<String> {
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
    fn validate_sections(&self, path: &Path) -> Result<()> {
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
    fn check_contact_chatter(&self, path: &Path) -> Result<()> {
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

impl RobotSection {
    /// The robot of the URDF (relative to `dir`, the scenario's folder), with the joints
    /// `names`; packages are looked up in `first`'s folders, then in the folders of
    /// `package_path`; xacro gets `xacro_args`, then `first`'s.
    fn load(&self, path: &Path, dir: &Path, names: &JointNames, first: &Sources) -> Result<Robot> {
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
    fn scenario_field(&self, field: &str) -> String {
        match field {
            "robot.caster_joint" if self.caster_joints.is_some() => "robot.caster_joints[0]".into(),
            other => other.to_string(),
        }
    }
}

/// The `diff_drive_controller` parameters of `file` (the `[drive] controller` of `path`).
fn read_controller(path: &Path, file: &Path) -> Result<DiffDriveParams> {
    check_input_file(file).map_err(|m| Error::invalid(path, "drive.controller", m))?;
    let text = read_text(file)?;
    DiffDriveParams::parse(&text)
        .map_err(|m| Error::invalid(path, "drive.controller", format!("{}: {m}", file.display())))
}

/// Bounds `t` by the controller's limits `c` (read from `file`); what changed, in words.
fn bound_by_controller(c: &DiffDriveParams, file: &Path, t: &mut TrajectorySpec) -> Vec<String> {
    use crate::trajectory::ProfileKind;
    let name = file.display();
    let mut notes = Vec::new();
    let mut lower = |what: &str, field: &str, value: &mut f64, limit: Option<f64>, unit: &str| {
        if let Some(l) = limit
            && *value > l
        {
            let was = if value.is_finite() {
                value.to_string()
            } else {
                "none".to_string()
            };
            notes.push(format!(
                "{name}: {what} {l} {unit} bounds trajectory.{field} ({was} -> {l})"
            ));
            *value = l;
        }
    };
    lower(
        "linear.x.max_acceleration",
        "accel_limit_mps2",
        &mut t.accel_limit_mps2,
        c.max_acceleration_mps2,
        "m/s²",
    );
    if t.profile == ProfileKind::FrictionLimited {
        let mut cap = t.max_speed_mps.unwrap_or(f64::INFINITY);
        lower(
            "linear.x.max_velocity",
            "max_speed_mps",
            &mut cap,
            c.max_velocity_mps,
            "m/s",
        );
        t.max_speed_mps = cap.is_finite().then_some(cap);
        let mut yaw = t.max_yaw_rate_radps.unwrap_or(f64::INFINITY);
        lower(
            "angular.z.max_velocity",
            "max_yaw_rate_radps",
            &mut yaw,
            c.max_yaw_rate_radps,
            "rad/s",
        );
        t.max_yaw_rate_radps = yaw.is_finite().then_some(yaw);
    } else {
        lower(
            "linear.x.max_velocity",
            "cruise_speed_mps",
            &mut t.cruise_speed_mps,
            c.max_velocity_mps,
            "m/s",
        );
        if let Some(j) = c.max_jerk_mps3 {
            let mut jerk = t.jerk_limit_mps3.unwrap_or(f64::INFINITY);
            lower(
                "linear.x.max_jerk",
                "jerk_limit_mps3",
                &mut jerk,
                Some(j),
                "m/s³",
            );
            t.jerk_limit_mps3 = jerk.is_finite().then_some(jerk);
        }
        if c.max_yaw_rate_radps.is_some() {
            notes.push(format!(
                "{name}: angular.z.max_velocity bounds only a friction_limited profile (this one is {:?})",
                t.profile
            ));
        }
    }
    if t.profile != ProfileKind::FrictionLimited && t.plan.as_ref().is_some_and(|p| p.t_s.is_some())
    {
        notes.push(format!(
            "{name}: the plan keeps its own timing, which these limits do not change (profile = \"friction_limited\" times it within them)"
        ));
    }
    if t.profile == ProfileKind::FrictionLimited && c.max_jerk_mps3.is_some() {
        notes.push(format!(
            "{name}: linear.x.max_jerk is not applied to a friction_limited profile"
        ));
    }
    if c.max_yaw_accel_radps2.is_some() {
        notes.push(format!(
            "{name}: angular.z.max_acceleration is read but not applied"
        ));
    }
    notes
}

/// `[friction]` resolved: μ on both sides, where it came from and, when identified, the
/// estimate and its data file.
struct ResolvedFriction {
    mu: f64,
    mu_source: String,
    engine_mu: f64,
    estimate: Option<FrictionEstimate>,
    load_cell_path: Option<PathBuf>,
}

impl FrictionSection {
    /// μ given or identified from the load-cell data (relative to `dir`), and the engine's μ,
    /// each checked to lie in the allowed range.
    fn resolve(&self, path: &Path, dir: &Path) -> Result<ResolvedFriction> {
        let (mu, mu_source, estimate) = match (self.mu, &self.load_cell_data) {
            (Some(mu), None) => (mu, format!("given: mu = {mu}"), None),
            (None, Some(data)) => {
                let data_path = dir.join(data);
                check_input_file(&data_path)
                    .map_err(|m| Error::invalid(path, "friction.load_cell_data", m))?;
                let est = LoadCellData::load(&data_path)?.estimate();
                (
                    est.mu_c,
                    format!("identified from {} (Eq. 7)", data_path.display()),
                    Some(est),
                )
            }
            _ => {
                return Err(Error::invalid(
                    path,
                    "friction",
                    "give exactly one of `mu` or `load_cell_data`",
                ));
            }
        };
        let mu_field = if estimate.is_some() {
            "friction.load_cell_data"
        } else {
            "friction.mu"
        };
        section(path, "", bounds::mu(mu_field, mu))?;
        let engine_mu = self.engine_mu.unwrap_or(mu);
        section(path, "", bounds::mu("friction.engine_mu", engine_mu))?;
        Ok(ResolvedFriction {
            mu,
            mu_source,
            engine_mu,
            estimate,
            load_cell_path: self.load_cell_data.as_ref().map(|d| dir.join(d)),
        })
    }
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
        let mut trajectory = read_plan(path, dir, file.trajectory)?;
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
            s.drive_notes = bound_by_controller(&c, &file, &mut trajectory);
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
        v.extend(self.trajectory.plan.as_ref().map(|p| p.file.clone()));
        v.extend(self.urdf_robot.mesh_files.iter().cloned());
        let dir = self.path.parent().unwrap_or(Path::new("."));
        v.extend(self.drive.controller.as_ref().map(|c| dir.join(c)));
        v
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
