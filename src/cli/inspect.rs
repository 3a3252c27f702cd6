//! `cosim inspect URDF|SCENARIO`.

use std::path::{Path, PathBuf};

use super::Outcome;
use crate::dynamics::normal_loads;
use crate::engine::{EngineSettings, settle_report};
use crate::error::Error;
use crate::model::{JointNames, load_robot_with};
use crate::scenario::Scenario;

/// What `inspect` takes besides the file, for a bare URDF (a scenario names these in `[robot]`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct UrdfArgs {
    /// The left wheel's continuous joint (default: detected).
    #[arg(long)]
    pub left_wheel_joint: Option<String>,
    /// The right wheel's continuous joint (default: detected).
    #[arg(long)]
    pub right_wheel_joint: Option<String>,
    /// A caster joint, repeatable for up to four casters (default: detected).
    #[arg(long)]
    pub caster_joint: Vec<String>,
    /// A folder searched for `package://` mesh URIs, before `ROS_PACKAGE_PATH`; repeatable.
    #[arg(long)]
    pub package_path: Vec<PathBuf>,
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
            && self.package_path.is_empty()
    }
}

pub fn run(file: &Path, args: &UrdfArgs) -> crate::Result<Outcome> {
    let is_toml = file.extension().is_some_and(|e| e == "toml");
    if is_toml && !args.is_empty() {
        return Err(Error::invalid(
            file,
            "robot",
            "joint names and package paths of a scenario go in its [robot] section (left_wheel_joint, right_wheel_joint, caster_joints, package_path), not on the command line",
        ));
    }
    // A scenario prints the robot both sides use (payload and engine substitutions applied); a
    // bare URDF prints its own numbers and settles the engine with the default settings.
    let (p, robot, mu, settings, dt) = if is_toml {
        let s = Scenario::load(file)?;
        (
            s.params(),
            s.robot.clone(),
            s.engine_mu,
            s.engine,
            s.trajectory.dt_s,
        )
    } else {
        let urdf_robot = load_robot_with(file, &args.names(), &args.package_path)?;
        let settings = EngineSettings {
            solver_iterations: bare_urdf_iterations(urdf_robot.casters.len()),
            ..EngineSettings::default()
        };
        (
            urdf_robot.params(),
            urdf_robot.with_isotropic_wheels(),
            crate::friction::PAPER_MU_C,
            settings,
            crate::trajectory::DEFAULT_DT_S,
        )
    };
    println!("robot '{}' from {}", robot.name, robot.source.display());
    println!("  total mass m            {:>10.2} kg", p.mass_kg);
    println!("  wheel radius r          {:>10.4} m", p.wheel_radius_m);
    println!("  half track l            {:>10.3} m", p.half_track_m);
    println!("  wheel mass mw           {:>10.4} kg", p.wheel_mass_kg);
    println!(
        "  wheel inertia Iw        {:>10.4e} kg m^2 (about the axle)",
        p.wheel_axial_inertia_kgm2
    );
    println!(
        "  wheel inertia Im        {:>10.4e} kg m^2 (about a diameter)",
        p.wheel_diametral_inertia_kgm2
    );
    println!(
        "  yaw inertia about axle  {:>10.5} kg m^2",
        p.yaw_inertia_about_axle_kgm2
    );
    println!(
        "  yaw inertia about CoM   {:>10.5} kg m^2",
        p.yaw_inertia_about_com_kgm2
    );
    println!(
        "  CoM (x, y, z)           ({:.4}, {:.4}, {:.4}) m from the axle midpoint",
        p.com_m[0], p.com_m[1], p.com_m[2]
    );
    println!(
        "  CoM height              {:>10.4} m above the ground",
        p.com_height_m
    );
    print_joints(&robot);
    let static_loads = normal_loads(&p, 0.0, 0.0, 0.0, 0.0);
    for (c, n) in robot.casters.iter().zip(static_loads.caster_n) {
        let at = c.contact_m();
        println!(
            "  caster '{}'  contact ({:.4}, {:.4}) m, {}, static load {n:.3} N",
            c.joint, at.x, at.y, c.geometry
        );
    }
    if robot.casters.len() > 1 {
        println!(
            "  load rule               {} supports are statically indeterminate: equal contact stiffness (loads linear in the contact position), in the model and the engine",
            robot.casters.len() + 2
        );
    }
    let loads = static_loads.normal_n;
    println!(
        "  static loads            left {:.3} N, right {:.3} N, caster {:.3} N; sum {:.3} N = m g {:.3} N",
        loads[0],
        loads[1],
        loads[2],
        loads.iter().sum::<f64>(),
        p.mass_kg * p.gravity_mps2
    );
    println!(
        "  open-loop yaw           {}",
        crate::dynamics::OpenLoopYaw::of(&p, 1.0).describe()
    );
    let both = robot.params();
    let c = settle_report(&robot, mu, &settings, dt);
    let engine_loads = normal_loads(&both, 0.0, 0.0, 0.0, 0.0).normal_n;
    println!(
        "engine (rapier3d, mu = {mu}, step {} ms x {} solver iterations, after {:.2} s settling) vs model",
        1e3 * dt,
        settings.solver_iterations,
        settings.settle_s
    );
    for sub in robot.substitutions.iter().chain(&c.substitutions) {
        println!("  substitution: {sub}");
    }
    let rel = |a: f64, b: f64| 100.0 * (a - b) / b;
    println!(
        "  mass                    {:>10.4} kg   model {:.4} ({:+.3} %)",
        c.mass_kg,
        both.mass_kg,
        rel(c.mass_kg, both.mass_kg)
    );
    println!(
        "  CoM                     ({:.4}, {:.4}, {:.4}) m",
        c.com_m[0], c.com_m[1], c.com_m[2]
    );
    println!(
        "  yaw inertia about axle  {:>10.5} kg m^2   model {:.5} ({:+.3} %)",
        c.yaw_inertia_about_axle_kgm2,
        both.yaw_inertia_about_axle_kgm2,
        rel(
            c.yaw_inertia_about_axle_kgm2,
            both.yaw_inertia_about_axle_kgm2
        )
    );
    println!("  wheel radius            {:>10.4} m", c.wheel_radius_m);
    println!(
        "  axle height             {:>10.5} m (sinkage {:.2} mm)",
        c.axle_height_m,
        1e3 * (both.wheel_radius_m - c.axle_height_m)
    );
    let model_casters = normal_loads(&both, 0.0, 0.0, 0.0, 0.0).caster_n;
    if robot.casters.len() > 1 {
        for (k, caster) in robot.casters.iter().enumerate() {
            println!(
                "  static load '{}'  {:>10.3} N    model {:.3} ({:+.3} %)",
                caster.joint,
                c.caster_static_normal_n[k],
                model_casters[k],
                rel(c.caster_static_normal_n[k], model_casters[k])
            );
        }
    }
    for (k, name) in ["left", "right", "caster"].iter().enumerate() {
        println!(
            "  static load {name:<7}     {:>10.3} N    model {:.3} ({:+.3} %)",
            c.static_normal_n[k],
            engine_loads[k],
            rel(c.static_normal_n[k], engine_loads[k])
        );
    }
    println!(
        "  contact mu              left {:.4}, right {:.4}, caster {:.4}",
        c.contact_mu[0], c.contact_mu[1], c.caster_contact_mu
    );
    Ok(Outcome::Ok)
}

/// Solver iterations for settling a bare URDF: the default 4, and 8 on more than three supports.
/// rapier's split of an indeterminate support converges to the equal-stiffness rule in
/// proportion to the substep (measured worst static error 0.86 % at 1 ms x 4, 0.22 % at 1 ms x 8;
/// tests/it/robots.rs).
fn bare_urdf_iterations(casters: usize) -> usize {
    if casters > 1 { 8 } else { 4 }
}

/// The joints both sides use, and which of them were detected.
fn print_joints(robot: &crate::model::Robot) {
    println!(
        "  wheel joints            left '{}', right '{}'",
        robot.left.joint, robot.right.joint
    );
    let casters: Vec<String> = robot
        .casters
        .iter()
        .map(|c| format!("'{}'", c.joint))
        .collect();
    println!("  caster joints           {}", casters.join(", "));
    for d in &robot.detected {
        println!("  detected: {d}");
    }
    for w in &robot.warnings {
        println!("  warning: {w}");
    }
}
