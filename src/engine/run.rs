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

/// The rapier world of `robot` standing at `start` on the floor, wheels and floor gripping with
/// the Coulomb coefficient of `law` (the backend `rapier`).
pub(crate) fn rapier_world(
    robot: &Robot,
    law: FrictionLaw,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
) -> Box<dyn Physics> {
    Box::new(Sim::new(robot, law, settings, dt_s, start))
}

/// An engine run one command at a time: the world built, settled and launched, then stepped by
/// [`Session::drive`] as the caller's commands come (a run's commands and read-back need not be
/// held in memory), and closed by [`Session::finish`].
pub(crate) struct Session {
    sim: Box<dyn Physics>,
    stepper: Stepper,
    consistency: Consistency,
    abort_divergence_m: Option<f64>,
    /// The backend's [`Physics::resolved_wheel_spin_radps`], rad/s.
    resolved_spin_radps: f64,
    step_count: usize,
    stop: Option<EngineStop>,
    /// Time spent in [`Session::drive`], s.
    wall_s: f64,
    /// The physics engine's steps before the first command (the settle's).
    physics_steps_at_start: u64,
}

impl Session {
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

    /// The run loop: one step per item of `items` (`total` of them, for `progress`), driven by
    /// the item's `command` and given to `on_step` with its index, until the items end or the
    /// run stops (see [`Session::step`]): the items after the stop are left in `items`.
    /// `progress(step, total)` is called every 1000 steps. The loop is timed as a whole (the
    /// engine's wall time, with what `on_step` does), not step by step.
    pub(crate) fn drive<T>(
        &mut self,
        items: &mut impl Iterator<Item = T>,
        total: usize,
        command: impl Fn(&T) -> DriveCommand,
        mut on_step: impl FnMut(usize, T, EngineStep) -> Result<()>,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<()> {
        let clock = std::time::Instant::now();
        for (k, item) in items.enumerate() {
            let cmd = command(&item);
            let step = self.step(&cmd)?;
            on_step(k, item, step)?;
            if k % 1000 == 0 {
                progress(k, total);
            }
            if self.stop.is_some() {
                break;
            }
        }
        self.wall_s += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// One step driven by `cmd`, read back. Once the robot has left the path by more than
    /// `engine.abort_divergence_m`, or a wheel spins faster than the engine resolves,
    /// the run's [`EngineStop`] says why and when: the loop stops there (the step is the last
    /// one).
    fn step(&mut self, cmd: &DriveCommand) -> Result<EngineStep> {
        let step = self.stepper.step(self.sim.as_mut(), cmd)?;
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

    /// The run, with the steps the caller kept.
    pub(crate) fn finish(self, kept_steps: Vec<EngineStep>) -> EngineRun {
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
        // The absolute spins before the step, for the velocity mode's torque read-back only.
        let spins_before =
            matches!(actuation, Actuation::MotorSpeed { .. }).then(|| sim.wheel_spins());
        sim.actuate(&actuation);
        sim.step();
        sim.health(cmd.t_s, self.max_speed_mps)?;
        let mut step = sim.read(cmd.t_s, self.theta_prev_rad);
        (step.tau_applied_nm, step.tau_pi_nm) = match actuation {
            Actuation::Torque { tau_nm, tau_pi_nm } => (tau_nm, tau_pi_nm),
            Actuation::MotorSpeed { .. } => {
                let spins = sim.wheel_spins();
                let before = spins_before.expect("read before a velocity-mode step");
                let spin_change = [spins[0] - before[0], spins[1] - before[1]];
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
