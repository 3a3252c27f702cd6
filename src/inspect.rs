//! What `cosim inspect` reports: a robot's derived parameters, its joints and supports, and the
//! engine's view of the same robot after settling, as text.

use std::fmt::Write as _;
use std::path::Path;

use crate::backend::settle_report;
use crate::dynamics::{OpenLoopYaw, normal_loads};
use crate::engine::{Backend, Consistency, EngineSettings};
use crate::error::Result;
use crate::model::{DdmrParams, JointNames, Robot, Sources, load_robot_from};
use crate::scenario::Scenario;

/// A robot as both sides see it, with the engine settings and μ it settles under.
#[derive(Debug, Clone)]
pub(crate) struct Inspected {
    /// The model's parameters.
    params: DdmrParams,
    /// The robot the engine builds.
    robot: Robot,
    /// The engine's μ.
    mu: f64,
    /// The engine's settings.
    pub(crate) settings: EngineSettings,
    /// The engine's step, s.
    dt_s: f64,
}

impl Inspected {
    /// The robot both sides of a scenario use (payload and engine substitutions applied).
    pub(crate) fn of_scenario(s: &Scenario) -> Inspected {
        Inspected {
            params: s.params(),
            robot: s.robot.clone(),
            mu: s.engine_mu,
            settings: s.engine,
            dt_s: s.trajectory.dt_s,
        }
    }

    /// A bare URDF's own numbers, settled in the engine with the default settings (and
    /// [`bare_urdf_iterations`]) on the paper's μ at the default step.
    pub(crate) fn of_urdf(file: &Path, names: &JointNames, sources: &Sources) -> Result<Inspected> {
        let robot = load_robot_from(file, names, sources)?;
        let settings = EngineSettings {
            solver_iterations: bare_urdf_iterations(robot.casters.len()),
            ..EngineSettings::default()
        };
        Ok(Inspected {
            params: robot.params(),
            robot: robot.with_isotropic_wheels(),
            mu: crate::friction::PAPER_MU_C,
            settings,
            dt_s: crate::trajectory::DEFAULT_DT_S,
        })
    }

    /// The model's side of the report: lumped parameters, joints, supports and static loads.
    pub(crate) fn model_text(&self) -> String {
        model_text(&self.params, &self.robot)
    }

    /// The engine's side of the report: it settles the robot in the scenario's engine
    /// (`engine.backend`, through [`crate::backend`]: a short run) and sets the engine's numbers
    /// against the model's.
    /// Also what is wrong with the settled robot if the engine did not hold it up
    /// ([`settled_problem`]).
    pub(crate) fn engine_report(&self) -> Result<(String, Option<String>)> {
        let c = settle_report(&self.robot, self.mu, &self.settings, self.dt_s)?;
        Ok((engine_text(self, &c), settled_problem(self, &c)))
    }
}

/// Most a settled wheel may sink into the ground, as a fraction of its radius, before the
/// engine is taken not to hold the robot up: a tenth (a stiff contact sinks well under 1 %;
/// a tenth shrinks the rolling radius by as much).
const MAX_SETTLED_SINK_FRACTION: f64 = 0.1;

/// Most the settled static loads may differ from the weight, as a fraction of it: 5 %.
const MAX_SETTLED_LOAD_ERROR: f64 = 0.05;

/// What is wrong with the engine's settled robot `c`, if anything: a non-finite number, wheels
/// sunk by more than [`MAX_SETTLED_SINK_FRACTION`] of their radius, or static loads off the
/// weight by more than [`MAX_SETTLED_LOAD_ERROR`].
fn settled_problem(i: &Inspected, c: &Consistency) -> Option<String> {
    let p = i.robot.params();
    let numbers = [
        c.mass_kg,
        c.yaw_inertia_about_axle_kgm2,
        c.axle_height_m,
        c.caster_contact_mu,
    ]
    .into_iter()
    .chain(c.static_normal_n)
    .chain(c.contact_mu)
    .chain(c.com_m)
    .chain(c.caster_static_normal_n.iter().copied());
    if numbers.into_iter().any(|v| !v.is_finite()) {
        return Some("the settled robot holds a non-finite number (a load, μ or the pose): the engine did not hold it up".into());
    }
    let sink_m = c.wheel_radius_m - c.axle_height_m;
    if sink_m > MAX_SETTLED_SINK_FRACTION * p.wheel_radius_m {
        return Some(format!(
            "the wheels sank {:.1} mm into the ground while settling (wheel radius {:.1} mm; at most {} of it): the engine did not hold the robot up",
            1e3 * sink_m,
            1e3 * p.wheel_radius_m,
            MAX_SETTLED_SINK_FRACTION
        ));
    }
    let weight_n = p.mass_kg * crate::model::GRAVITY_MPS2;
    let sum_n: f64 = c.static_normal_n.iter().sum();
    if ((sum_n - weight_n) / weight_n).abs() > MAX_SETTLED_LOAD_ERROR {
        return Some(format!(
            "the settled static loads sum to {sum_n:.2} N against the weight {weight_n:.2} N (more than {} % apart): the engine did not hold the robot up",
            100.0 * MAX_SETTLED_LOAD_ERROR
        ));
    }
    None
}

/// Solver iterations for settling a bare URDF: the engine's default (2), and twice that on more
/// than three supports.
/// rapier's split of an indeterminate support converges to the equal-stiffness rule in
/// proportion to the substep (measured worst static error 0.86 % at 1 ms x 4, 0.22 % at 1 ms x 8;
/// tests/it/supports.rs).
fn bare_urdf_iterations(casters: usize) -> usize {
    let default = EngineSettings::default().solver_iterations;
    if casters > 1 { 2 * default } else { default }
}

/// The model's side: lumped parameters, joints, casters with their static loads, the load rule
/// and the open-loop yaw.
fn model_text(p: &DdmrParams, robot: &Robot) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "robot '{}' from {}", robot.name, robot.source.display());
    let _ = writeln!(o, "  total mass m            {:>10.2} kg", p.mass_kg);
    let _ = writeln!(o, "  wheel radius r          {:>10.4} m", p.wheel_radius_m);
    let _ = writeln!(o, "  half track l            {:>10.3} m", p.half_track_m);
    let _ = writeln!(o, "  wheel mass mw           {:>10.4} kg", p.wheel_mass_kg);
    let _ = writeln!(
        o,
        "  wheel inertia Iw        {:>10.4e} kg m^2 (about the axle)",
        p.wheel_axial_inertia_kgm2
    );
    let _ = writeln!(
        o,
        "  wheel inertia Im        {:>10.4e} kg m^2 (about a diameter)",
        p.wheel_diametral_inertia_kgm2
    );
    let _ = writeln!(
        o,
        "  yaw inertia about axle  {:>10.5} kg m^2",
        p.yaw_inertia_about_axle_kgm2
    );
    let _ = writeln!(
        o,
        "  yaw inertia about CoM   {:>10.5} kg m^2",
        p.yaw_inertia_about_com_kgm2
    );
    let _ = writeln!(
        o,
        "  CoM (x, y, z)           ({:.4}, {:.4}, {:.4}) m from the axle midpoint",
        p.com_m[0], p.com_m[1], p.com_m[2]
    );
    let _ = writeln!(
        o,
        "  CoM height              {:>10.4} m above the ground",
        p.com_height_m
    );
    o.push_str(&joints_text(robot));
    let static_loads = normal_loads(p, 0.0, 0.0, 0.0, 0.0);
    for (c, n) in robot.casters.iter().zip(static_loads.caster_n) {
        let at = c.contact_m();
        let _ = writeln!(
            o,
            "  caster '{}'  contact ({:.4}, {:.4}) m, {}, static load {n:.3} N",
            c.joint, at.x, at.y, c.geometry
        );
    }
    if robot.casters.len() > 1 {
        let _ = writeln!(
            o,
            "  load rule               {} supports are statically indeterminate: equal contact stiffness (loads linear in the contact position), in the model and the engine",
            robot.casters.len() + 2
        );
    }
    let loads = static_loads.normal_n;
    let _ = writeln!(
        o,
        "  static loads            left {:.3} N, right {:.3} N, caster {:.3} N; sum {:.3} N = m g {:.3} N",
        loads[0],
        loads[1],
        loads[2],
        loads.iter().sum::<f64>(),
        p.mass_kg * p.gravity_mps2
    );
    let _ = writeln!(
        o,
        "  open-loop yaw           {}",
        OpenLoopYaw::of(p, 1.0).describe()
    );
    for (name, w) in [("left", &robot.left), ("right", &robot.right)] {
        let line = match w.motor {
            Some(m) => format!(
                "stall {} N m, no-load {} rad/s ({})",
                m.stall_torque_nm, m.no_load_speed_radps, m.source
            ),
            None => "unbounded (no <limit effort velocity>, no [drive])".to_string(),
        };
        let _ = writeln!(o, "  motor ({name:<5})           {line}");
    }
    o.push_str(&plausibility_text(robot));
    o
}

/// The plausibility report of the URDF's mass numbers (issue 19 item 9).
fn plausibility_text(robot: &Robot) -> String {
    let mut o = String::from("  plausibility (the URDF's mass numbers against its geometry)\n");
    for line in robot.plausibility.lines() {
        let _ = writeln!(o, "    {line}");
    }
    o
}

/// The joints both sides use, and which of them were detected.
fn joints_text(robot: &Robot) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "  wheel joints            left '{}', right '{}'",
        robot.left.joint, robot.right.joint
    );
    let casters: Vec<String> = robot
        .casters
        .iter()
        .map(|c| format!("'{}'", c.joint))
        .collect();
    let _ = writeln!(o, "  caster joints           {}", casters.join(", "));
    for d in &robot.detected {
        let _ = writeln!(o, "  detected: {d}");
    }
    for c in &robot.considered {
        let _ = writeln!(o, "  considered: {c}");
    }
    for w in &robot.warnings {
        let _ = writeln!(o, "  warning: {w}");
    }
    o
}

/// The engine's side after settling (`c`) against the model of the robot the engine builds:
/// mass, CoM, yaw inertia, radius, sinkage, static loads and contact μ.
fn engine_text(i: &Inspected, c: &Consistency) -> String {
    let (robot, settings) = (&i.robot, &i.settings);
    let mut o = String::new();
    let both = robot.params();
    let engine_loads = normal_loads(&both, 0.0, 0.0, 0.0, 0.0).normal_n;
    let _ = match settings.backend {
        Backend::Rapier => writeln!(
            o,
            "engine (rapier3d, mu = {}, step {} ms x {} solver iterations, after {:.2} s settling) vs model",
            i.mu,
            1e3 * i.dt_s,
            settings.solver_iterations,
            settings.settle_s
        ),
        Backend::Mujoco => writeln!(
            o,
            "engine (MuJoCo, mu = {}, step {} ms, after {:.2} s settling) vs model",
            i.mu,
            1e3 * i.dt_s,
            settings.settle_s
        ),
    };
    for sub in robot.substitutions.iter().chain(&c.substitutions) {
        let _ = writeln!(o, "  substitution: {sub}");
    }
    let rel = |a: f64, b: f64| 100.0 * (a - b) / b;
    let _ = writeln!(
        o,
        "  mass                    {:>10.4} kg   model {:.4} ({:+.3} %)",
        c.mass_kg,
        both.mass_kg,
        rel(c.mass_kg, both.mass_kg)
    );
    let _ = writeln!(
        o,
        "  CoM                     ({:.4}, {:.4}, {:.4}) m",
        c.com_m[0], c.com_m[1], c.com_m[2]
    );
    let _ = writeln!(
        o,
        "  yaw inertia about axle  {:>10.5} kg m^2   model {:.5} ({:+.3} %)",
        c.yaw_inertia_about_axle_kgm2,
        both.yaw_inertia_about_axle_kgm2,
        rel(
            c.yaw_inertia_about_axle_kgm2,
            both.yaw_inertia_about_axle_kgm2
        )
    );
    let _ = writeln!(
        o,
        "  wheel radius            {:>10.4} m",
        both.wheel_radius_m
    );
    let _ = writeln!(
        o,
        "  wheel ball radius       {:>10.6} m (grown by half its sinkage, so that it rolls on the wheel radius)",
        c.wheel_radius_m
    );
    let _ = writeln!(
        o,
        "  axle height             {:>10.5} m (sinkage {:.3} mm)",
        c.axle_height_m,
        1e3 * (c.wheel_radius_m - c.axle_height_m)
    );
    let model_casters = normal_loads(&both, 0.0, 0.0, 0.0, 0.0).caster_n;
    if robot.casters.len() > 1 {
        for (k, caster) in robot.casters.iter().enumerate() {
            let _ = writeln!(
                o,
                "  static load '{}'  {:>10.3} N    model {:.3} ({:+.3} %)",
                caster.joint,
                c.caster_static_normal_n[k],
                model_casters[k],
                rel(c.caster_static_normal_n[k], model_casters[k])
            );
        }
    }
    let supports = crate::model::WHEEL_NAMES.into_iter().chain(["caster"]);
    for (k, name) in supports.enumerate() {
        let _ = writeln!(
            o,
            "  static load {name:<7}     {:>10.3} N    model {:.3} ({:+.3} %)",
            c.static_normal_n[k],
            engine_loads[k],
            rel(c.static_normal_n[k], engine_loads[k])
        );
    }
    let _ = writeln!(
        o,
        "  contact mu              left {:.4}, right {:.4}, caster {:.4}",
        c.contact_mu[0], c.contact_mu[1], c.caster_contact_mu
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn more_than_three_supports_settle_with_more_solver_iterations() {
        let default = EngineSettings::default().solver_iterations;
        assert_eq!(bare_urdf_iterations(1), default);
        assert_eq!(bare_urdf_iterations(2), 2 * default);
    }

    #[test]
    fn the_model_text_names_the_robot_and_its_static_loads_sum_to_its_weight() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = Scenario::load(&root.join("scenarios/paper.toml")).unwrap();
        let i = Inspected::of_scenario(&s);
        let text = model_text(&i.params, &i.robot);
        assert!(
            text.starts_with(&format!("robot '{}' from ", i.robot.name)),
            "{text}"
        );
        let weight = i.params.mass_kg * i.params.gravity_mps2;
        assert!(text.contains(&format!("= m g {weight:.3} N")), "{text}");
        assert!(text.contains("  wheel joints            left '"), "{text}");
    }
}
