//! The run: build the robot's world, settle it, launch it, then step once per command with the
//! controller driving the wheels, reading back every step and checking its health.

use super::build::Sim;
use super::control::{Actuation, Controller, motor_torque_nm};
use super::physics::Physics;
use super::settings::EngineSettings;
use super::types::{Consistency, DriveCommand, EngineRun, EngineStep, EngineStop, StartState};
use crate::error::{Error, Result};
use crate::friction::FrictionLaw;
use crate::model::Robot;

/// Builds the world, lets the robot settle for `settings.settle_s`, and reports the engine's
/// robot against what the model says.
pub fn settle_report(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
) -> Consistency {
    let mut sim = Sim::new(robot, law.into(), settings, dt_s, &StartState::default());
    sim.settle(settings.settle_s);
    sim.consistency()
}

/// Settles the robot at `start`, gives it the start twist, then steps once per command;
/// `progress(step, total)` is called every 1000 steps. Every step is kept.
///
/// Fails with [`Error::EngineHealth`] on a NaN, a runaway velocity, or a wheel out of contact
/// for longer than `settings.max_airborne_s`.
pub fn run(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    commands: &[DriveCommand],
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let session = Session::rapier(robot, law, settings, dt_s, start, reach_m(start, commands));
    run_session(session, commands, progress)
}

/// The run loop of [`run`] on a session already started (any backend's world): one step per
/// command, every step kept.
pub fn run_session(
    mut session: Session,
    commands: &[DriveCommand],
    mut progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let mut steps = Vec::with_capacity(commands.len());
    for (k, cmd) in commands.iter().enumerate() {
        steps.push(session.step(cmd)?);
        if k % 1000 == 0 {
            progress(k, commands.len());
        }
        if session.stopped_at_s().is_some() {
            break;
        }
    }
    Ok(session.finish(steps))
}

/// An engine run one command at a time: the world built, settled and launched, then stepped by
/// [`Session::step`] as the caller's commands come (a run's commands and read-back need not be
/// held in memory), and closed by [`Session::finish`].
pub struct Session {
    sim: Box<dyn Physics>,
    stepper: Stepper,
    consistency: Consistency,
    abort_divergence_m: Option<f64>,
    /// The backend's [`Physics::resolved_wheel_spin_radps`], rad/s.
    resolved_spin_radps: f64,
    step_count: usize,
    stop: Option<EngineStop>,
    /// Time spent in the steps, s.
    wall_s: f64,
    /// The physics engine's steps before the first command (the settle's).
    physics_steps_at_start: u64,
}

impl Session {
    /// The rapier world of `robot` standing at `start` (see [`Session::new`]).
    pub fn rapier(
        robot: &Robot,
        law: impl Into<FrictionLaw>,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
        reach_m: f64,
    ) -> Session {
        let sim = Sim::new(robot, law.into(), settings, dt_s, start);
        Session::new(Box::new(sim), robot, settings, dt_s, start, reach_m)
    }

    /// Grows the floor of `sim` (the robot standing at `start`, built from `robot` with
    /// `settings`) past `reach_m` (the farthest |x| or |y| the run goes), settles it, reads the
    /// consistency report and gives the robot the start twist.
    pub(crate) fn new(
        mut sim: Box<dyn Physics>,
        robot: &Robot,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
        reach_m: f64,
    ) -> Session {
        sim.fit_ground(reach_m + 100.0);
        sim.settle(settings.settle_s);
        let consistency = sim.consistency();
        if start.v_mps != 0.0 || start.omega_radps != 0.0 {
            sim.set_twist(start.v_mps, start.omega_radps);
        }
        Session {
            resolved_spin_radps: sim.resolved_wheel_spin_radps(),
            physics_steps_at_start: sim.physics_steps(),
            sim,
            stepper: Stepper::new(robot, settings, dt_s, start),
            consistency,
            abort_divergence_m: settings.abort_divergence_m,
            step_count: 0,
            stop: None,
            wall_s: 0.0,
        }
    }

    /// One step driven by `cmd`, read back. Once the robot has left the path by more than
    /// `engine.abort_divergence_m`, or a wheel spins faster than the engine resolves,
    /// [`Session::stopped_at_s`] says when: the caller stops there (the step is the last one).
    pub fn step(&mut self, cmd: &DriveCommand) -> Result<EngineStep> {
        let clock = std::time::Instant::now();
        let step = self.stepper.step(self.sim.as_mut(), cmd)?;
        self.wall_s += clock.elapsed().as_secs_f64();
        self.step_count += 1;
        let off_path_m = (step.position_m[0] - cmd.reference_position_m[0])
            .hypot(step.position_m[1] - cmd.reference_position_m[1]);
        let spin_radps = step.wheel_speed_radps[0]
            .abs()
            .max(step.wheel_speed_radps[1].abs());
        if let Some(limit_m) = self.abort_divergence_m.filter(|l| off_path_m > *l) {
            self.stop = Some(EngineStop::LeftPath {
                t_s: cmd.t_s,
                limit_m,
            });
        } else if let Some(tilt_rad) = Some(
            step.roll_pitch_rad[0]
                .abs()
                .max(step.roll_pitch_rad[1].abs()),
        )
        .filter(|t| *t > super::types::OVERTURN_RAD)
        {
            self.stop = Some(EngineStop::Overturned {
                t_s: cmd.t_s,
                tilt_rad,
            });
        } else if spin_radps > self.resolved_spin_radps {
            self.stop = Some(EngineStop::UnresolvedSpin {
                t_s: cmd.t_s,
                wheel_spin_radps: spin_radps,
                bound_radps: self.resolved_spin_radps,
            });
        }
        Ok(step)
    }

    /// When the run was stopped, s (`None`: it goes on).
    pub fn stopped_at_s(&self) -> Option<f64> {
        self.stop.map(|s| s.t_s())
    }

    /// The run, with the steps the caller kept.
    pub fn finish(self, kept_steps: Vec<EngineStep>) -> EngineRun {
        EngineRun {
            physics_steps: match self.sim.physics_steps() - self.physics_steps_at_start {
                0 => self.step_count as u64,
                n => n,
            },
            steps: kept_steps,
            step_count: self.step_count,
            consistency: self.consistency,
            wall_s: self.wall_s,
            stop: self.stop,
        }
    }
}

/// The farthest |x| or |y| the run reaches: the start and every reference position, m.
pub(crate) fn reach_m(start: &StartState, commands: &[DriveCommand]) -> f64 {
    commands
        .iter()
        .flat_map(|c| c.reference_position_m)
        .chain([start.x_m, start.y_m])
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// What the run loop carries from one step to the next.
struct Stepper {
    controller: Controller,
    dt_s: f64,
    max_speed_mps: f64,
    max_airborne_s: f64,
    /// Axial inertia of each wheel, kg m² (for the velocity-mode torque read-back).
    wheel_iw_kgm2: [f64; 2],
    /// The robot's time off the ground so far (no support touching it), s.
    airborne_s: f64,
    /// The last step's heading, rad (the start's before the first step).
    theta_prev_rad: f64,
    /// The last step's wheel speeds, rad/s: the state the next step starts from, already read
    /// (`None` before the first step).
    wheel_speeds_radps: Option<[f64; 2]>,
}

impl Stepper {
    fn new(robot: &Robot, settings: &EngineSettings, dt_s: f64, start: &StartState) -> Self {
        Stepper {
            controller: Controller::for_robot(settings, robot, dt_s),
            dt_s,
            max_speed_mps: settings.max_speed_mps,
            max_airborne_s: settings.max_airborne_s,
            wheel_iw_kgm2: [
                robot.left.axial_inertia_kgm2(),
                robot.right.axial_inertia_kgm2(),
            ],
            airborne_s: 0.0,
            theta_prev_rad: start.theta_rad,
            wheel_speeds_radps: None,
        }
    }

    /// Drives the wheels for `cmd`, steps, checks the health and reads the step back.
    fn step(&mut self, sim: &mut dyn Physics, cmd: &DriveCommand) -> Result<EngineStep> {
        let last_speeds = self.wheel_speeds_radps;
        let actuation = self
            .controller
            .actuation(cmd, || last_speeds.unwrap_or_else(|| sim.wheel_speeds()));
        let spins_before = sim.wheel_spins();
        sim.actuate(&actuation);
        sim.step();
        sim.health(cmd.t_s, self.max_speed_mps)?;
        let mut step = sim.read(cmd.t_s, self.theta_prev_rad);
        (step.tau_applied_nm, step.tau_pi_nm) = match actuation {
            Actuation::Torque { tau_nm, tau_pi_nm } => (tau_nm, tau_pi_nm),
            Actuation::MotorSpeed { .. } => {
                let spins = sim.wheel_spins();
                let spin_change = [spins[0] - spins_before[0], spins[1] - spins_before[1]];
                let tau = motor_torque_nm(
                    self.wheel_iw_kgm2,
                    spin_change,
                    step.friction_longitudinal_n,
                    sim.wheel_radius_m(),
                    self.dt_s,
                );
                (tau, [tau[0] - cmd.tau_ff_nm[0], tau[1] - cmd.tau_ff_nm[1]])
            }
        };
        self.wheel_speeds_radps = Some(step.wheel_speed_radps);
        self.theta_prev_rad = step.theta_rad;
        count_airborne(&mut self.airborne_s, &step, self.dt_s, self.max_airborne_s)?;
        Ok(step)
    }
}

/// Advances the robot's time off the ground (every support at once: both wheels and, on a
/// robot with casters, every caster); an error once it exceeds `max_airborne_s`. One wheel, or
/// every caster, off the ground is no error: the robot tips, a result the comparison reports.
fn count_airborne(
    airborne_s: &mut f64,
    step: &EngineStep,
    dt_s: f64,
    max_airborne_s: f64,
) -> Result<()> {
    *airborne_s = if step.normal_n.iter().any(|n| *n > 0.0) {
        0.0
    } else {
        *airborne_s + dt_s
    };
    if *airborne_s > max_airborne_s {
        return Err(Error::EngineHealth {
            message: format!(
                "the robot has been off the ground (no wheel or caster touching it) for {:.3} s (engine.max_airborne_s = {max_airborne_s})",
                *airborne_s,
            ),
            time_s: step.t_s,
        });
    }
    Ok(())
}
