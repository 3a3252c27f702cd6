//! Actuation and stepping: the start twist, the wheel torques and motor targets, and the step
//! with its warm start relaxed over the distance the wheels roll.

use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

use super::build::{JointHandle, Sim};
use super::control::Actuation;
use super::settings::{DriveMode, EngineSettings};
use super::types::StartState;
use crate::friction::PAPER_MU_C;
use crate::model::{GRAVITY_MPS2, Robot};
use crate::trajectory::DEFAULT_DT_S;

/// How many steps of `dt_s` a settle of `settle_s` takes: at least one, so that the contacts
/// exist to be read.
pub(super) fn settle_steps(settle_s: f64, dt_s: f64) -> usize {
    (settle_s.max(dt_s) / dt_s).round() as usize
}

impl Sim {
    /// Stands the robot on the ground for `settle_s` with no torque (see [`settle_steps`]).
    pub(super) fn settle(&mut self, settle_s: f64) {
        self.apply_torques([0.0; 2]);
        for _ in 0..settle_steps(settle_s, self.dt_s) {
            self.step();
        }
    }

    /// One step, with the warm start relaxed over the distance the wheels roll in it.
    pub(super) fn step(&mut self) {
        let c = super::relax::warmstart_coefficient(
            self.rolling_speed_mps(),
            self.dt_s,
            self.world.integration_parameters.num_solver_iterations,
            self.relaxation_length_m,
        );
        self.world.integration_parameters.warmstart_coefficient = c;
        self.world.step();
    }

    /// Gives the whole robot the forward speed `v` (m/s) along its heading and the yaw rate
    /// `omega` (rad/s), each wheel rolling without slip.
    pub(super) fn set_twist(&mut self, v: f64, omega: f64) {
        let chassis = &self.world.bodies[self.h.chassis];
        let rot = *chassis.rotation();
        let p = chassis.translation();
        let heading = rot * Vector::X;
        let axle = rot * Vector::Y;
        let ang = Vector::new(0.0, 0.0, omega);
        self.world.bodies[self.h.chassis].set_linvel(heading * v, true);
        self.world.bodies[self.h.chassis].set_angvel(ang, true);
        for h in &self.h.casters {
            let b = &mut self.world.bodies[*h];
            let c = b.translation();
            b.set_linvel(heading * v + ang.cross(c - p), true);
            b.set_angvel(ang, true);
        }
        for h in self.h.wheels {
            let b = &mut self.world.bodies[h];
            let c = b.translation();
            let vel = heading * v + ang.cross(c - p);
            let spin = vel.dot(heading) / self.wheel_radius_m;
            b.set_linvel(vel, true);
            b.set_angvel(ang + axle * spin, true);
        }
    }

    /// Gives the wheels what the controller asks for the next step.
    pub(super) fn actuate(&mut self, actuation: &Actuation) {
        match *actuation {
            Actuation::Torque { tau_nm, .. } => self.apply_torques(tau_nm),
            Actuation::MotorSpeed {
                speed_radps,
                damping_nms_per_rad,
                max_torque_nm,
            } => {
                // No torque: none was ever applied in this mode, and rapier keeps a body's
                // torques until they are reset.
                self.set_motor_targets(speed_radps, damping_nms_per_rad);
                self.set_motor_max_torques(max_torque_nm);
            }
        }
    }

    /// Applies `tau` (left, right), N m, to the wheels about the axle and its reaction to the
    /// chassis, in place of any torque applied before.
    pub(super) fn apply_torques(&mut self, tau: [f64; 2]) {
        let axle = *self.world.bodies[self.h.chassis].rotation() * Vector::Y;
        self.world.bodies[self.h.chassis].reset_torques(true);
        let mut reaction = Vector::ZERO;
        for (i, h) in self.h.wheels.iter().enumerate() {
            let b = &mut self.world.bodies[*h];
            b.reset_torques(true);
            b.add_torque(axle * tau[i], true);
            reaction -= axle * tau[i];
        }
        self.world.bodies[self.h.chassis].add_torque(reaction, true);
    }

    /// Bounds each wheel joint's motor torque by `max_torque_nm` (N m; an infinite bound leaves
    /// the motor as it is).
    fn set_motor_max_torques(&mut self, max_torque_nm: [f64; 2]) {
        for (h, max) in self.h.joints.iter().zip(max_torque_nm) {
            if max.is_infinite() {
                continue;
            }
            let joint = match *h {
                JointHandle::Impulse(h) => self
                    .world
                    .impulse_joints
                    .get_mut(h, true)
                    .map(|j| &mut j.data),
                JointHandle::Multibody(h) => self
                    .world
                    .multibody_joints
                    .get_mut(h)
                    .and_then(|(mb, link)| mb.link_mut(link))
                    .map(|l| &mut l.joint.data),
            };
            if let Some(j) = joint {
                j.set_motor_max_force(JointAxis::AngX, max);
            }
        }
    }

    /// Sets the wheel joints' motors to track `speeds` (rad/s, relative to the chassis) with
    /// `damping` (N m per rad/s).
    pub(super) fn set_motor_targets(&mut self, speeds: [f64; 2], damping: f64) {
        for (h, v) in self.h.joints.iter().zip(speeds) {
            let joint = match *h {
                JointHandle::Impulse(h) => self
                    .world
                    .impulse_joints
                    .get_mut(h, true)
                    .map(|j| &mut j.data),
                JointHandle::Multibody(h) => self
                    .world
                    .multibody_joints
                    .get_mut(h)
                    .and_then(|(mb, link)| mb.link_mut(link))
                    .map(|l| &mut l.joint.data),
            };
            if let Some(j) = joint {
                j.set_motor_velocity(JointAxis::AngX, v, damping);
            }
        }
    }
}

/// `robot` standing at the origin with the paper's μ and step.
fn at_rest(robot: &Robot, settings: &EngineSettings) -> Sim {
    Sim::new(
        robot,
        PAPER_MU_C.into(),
        settings,
        DEFAULT_DT_S,
        &StartState::default(),
    )
}

/// How far the chassis moves in 5 s on a slope of `slope_deg` whose downhill direction is along
/// the axle (the robot parked across the slope), wheels held by their motors at zero speed
/// (`settings` in velocity mode), after 0.5 s of settling; m. A calibration of stiction (the
/// unit tests and the formulation table).
#[doc(hidden)]
pub fn slope_creep_m(robot: &Robot, settings: &EngineSettings, slope_deg: f64) -> f64 {
    let settings = EngineSettings {
        drive: DriveMode::Velocity,
        ..*settings
    };
    let mut sim = at_rest(robot, &settings);
    let a = slope_deg.to_radians();
    sim.world.gravity = Vector::new(0.0, -a.sin(), -a.cos()) * GRAVITY_MPS2;
    let mut start = Vector::ZERO;
    for k in 0..5500 {
        if k == 500 {
            start = sim.world.bodies[sim.h.chassis].translation();
        }
        sim.set_motor_targets([0.0; 2], settings.motor_damping_nms_per_rad);
        sim.apply_torques([0.0; 2]);
        sim.step();
    }
    (sim.world.bodies[sim.h.chassis].translation() - start).length()
}

#[cfg(test)]
mod tests {
    use super::super::settings::EngineSettings;
    use super::*;
    use crate::model::{JointNames, load_robot};

    fn creep_across_slope_m(slope_deg: f64, relaxation_length_m: f64) -> f64 {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        let robot = load_robot(&urdf, &JointNames::default())
            .unwrap()
            .with_isotropic_wheels();
        let settings = EngineSettings {
            friction_relaxation_length_m: relaxation_length_m,
            ..EngineSettings::default()
        };
        slope_creep_m(&robot, &settings, slope_deg)
    }

    #[test]
    fn a_robot_parked_across_a_10_degree_slope_holds_and_slides_above_atan_mu() {
        // Only the wheels grip (the caster is frictionless and carries 24 % of the weight), so
        // the robot holds while tan(slope) < μ (N1 + N2) / (m g) = 0.27, up to 15 deg: 10 deg
        // must hold (stiction), 25 deg must slide.
        for length in [
            EngineSettings::default().friction_relaxation_length_m,
            f64::INFINITY,
        ] {
            let held = creep_across_slope_m(10.0, length);
            assert!(
                held < 1e-3,
                "L = {length} m: crept {held} m in 5 s at 10 deg"
            );
            let slid = creep_across_slope_m(25.0, length);
            eprintln!("L = {length} m: creep at 10 deg {held:.3e} m, travel at 25 deg {slid:.3} m");
            // Sliding, it accelerates at more than 1 m/s²: ask for a metre.
            assert!(
                slid > 1.0,
                "L = {length} m: moved only {slid} m in 5 s at 25 deg"
            );
        }
    }

    #[test]
    fn the_settle_takes_the_nearest_whole_number_of_steps_and_at_least_one() {
        assert_eq!(settle_steps(0.5, 0.001), 500);
        assert_eq!(settle_steps(0.2, 0.001), 200);
        assert_eq!(settle_steps(0.0, 0.001), 1);
        assert_eq!(settle_steps(0.00149, 0.001), 1);
    }

    #[test]
    fn a_twist_spins_each_wheel_to_roll_without_slip() {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        let robot = load_robot(&urdf, &JointNames::default()).unwrap();
        let settings = EngineSettings::default();
        let mut sim = at_rest(&robot, &settings);
        sim.set_twist(0.5, 0.3);
        // Each wheel's lowest point is at rest while its centre moves.
        for h in sim.h.wheels {
            let w = &sim.world.bodies[h];
            let contact = w.translation() - Vector::Z * sim.wheel_radius_m;
            let slip = w.velocity_at_point(contact).length();
            assert!(w.linvel().length() > 0.4, "{}", w.linvel().length());
            assert!(slip < 1e-3, "contact point moves at {slip} m/s");
        }
    }
}
