//! The wheel-drive controller: how the [`DriveMode`] turns each [`DriveCommand`] into what the
//! wheels are given (feed-forward torques, plus the wheel-speed PI, or joint-motor speed
//! targets), and in velocity mode the torque each motor applied, from the wheel's balance.
//!
//! Plain arithmetic on plain data, without the physics engine (no rapier here), so that another
//! engine backend can drive its wheels with the same law.

use super::settings::{DriveMode, EngineSettings};
use super::types::DriveCommand;

/// What the wheels are given for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Actuation {
    /// Torques on the wheels about the axle (reacting on the chassis), N m: the feed-forward
    /// plus the PI's part `tau_pi_nm`.
    Torque {
        tau_nm: [f64; 2],
        tau_pi_nm: [f64; 2],
    },
    /// The joint motors drive the wheels toward `speed_radps` (relative to the chassis) with
    /// damping `damping_nms_per_rad`; no torque is applied directly.
    MotorSpeed {
        speed_radps: [f64; 2],
        damping_nms_per_rad: f64,
    },
}

/// The drive law of one run: the mode and gains of the settings, and the PI's integral.
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    mode: DriveMode,
    kp_nm_per_radps: f64,
    ki_nm_per_rad: f64,
    motor_damping_nms_per_rad: f64,
    dt_s: f64,
    /// Time integral of each wheel's speed error, rad.
    integral_rad: [f64; 2],
}

impl Controller {
    /// The controller of `settings.drive` with its gains, for a step of `dt_s`, integral at 0.
    pub(crate) fn new(settings: &EngineSettings, dt_s: f64) -> Self {
        Controller {
            mode: settings.drive,
            kp_nm_per_radps: settings.pi_kp_nm_per_radps,
            ki_nm_per_rad: settings.pi_ki_nm_per_rad,
            motor_damping_nms_per_rad: settings.motor_damping_nms_per_rad,
            dt_s,
            integral_rad: [0.0; 2],
        }
    }

    /// What the wheels get for `cmd`. `wheel_speeds_radps` (the wheels' speeds relative to the
    /// chassis now) is called only by the PI, which advances its integral by one step.
    pub(crate) fn actuation(
        &mut self,
        cmd: &DriveCommand,
        wheel_speeds_radps: impl FnOnce() -> [f64; 2],
    ) -> Actuation {
        let tau_pi_nm = match self.mode {
            DriveMode::Velocity => {
                return Actuation::MotorSpeed {
                    speed_radps: cmd.wheel_speed_ref_radps,
                    damping_nms_per_rad: self.motor_damping_nms_per_rad,
                };
            }
            DriveMode::OpenLoop => [0.0; 2],
            DriveMode::FeedforwardPi => {
                self.pi_torque_nm(cmd.wheel_speed_ref_radps, wheel_speeds_radps())
            }
        };
        Actuation::Torque {
            tau_nm: [
                cmd.tau_ff_nm[0] + tau_pi_nm[0],
                cmd.tau_ff_nm[1] + tau_pi_nm[1],
            ],
            tau_pi_nm,
        }
    }

    /// The wheel-speed PI's torques, N m, with its integral advanced by one step:
    /// kp e + ki ∫e dt, e = reference − speed.
    fn pi_torque_nm(&mut self, reference_radps: [f64; 2], speeds_radps: [f64; 2]) -> [f64; 2] {
        let mut tau_pi = [0.0; 2];
        for i in 0..2 {
            let err = reference_radps[i] - speeds_radps[i];
            self.integral_rad[i] += err * self.dt_s;
            tau_pi[i] = self.kp_nm_per_radps * err + self.ki_nm_per_rad * self.integral_rad[i];
        }
        tau_pi
    }
}

/// Velocity mode: the torque each motor applied, N m, from the wheel's own balance about its
/// axle (isotropic wheel, so no gyroscopic term; the revolute joint carries no torque about its
/// axis): tau = Iw dω/dt + r F_longitudinal, with `spin_change_radps` the step's change of each
/// wheel's spin and `friction_longitudinal_n` the ground's force on it along the heading.
pub(crate) fn motor_torque_nm(
    wheel_iw_kgm2: [f64; 2],
    spin_change_radps: [f64; 2],
    friction_longitudinal_n: [f64; 2],
    wheel_radius_m: f64,
    dt_s: f64,
) -> [f64; 2] {
    [0, 1].map(|i| {
        wheel_iw_kgm2[i] * spin_change_radps[i] / dt_s + wheel_radius_m * friction_longitudinal_n[i]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn command(tau_ff_nm: [f64; 2], wheel_speed_ref_radps: [f64; 2]) -> DriveCommand {
        DriveCommand {
            t_s: 0.0,
            tau_ff_nm,
            wheel_speed_ref_radps,
            reference_position_m: [0.0; 2],
        }
    }

    fn controller(drive: DriveMode, kp: f64, ki: f64, dt_s: f64) -> Controller {
        let settings = EngineSettings {
            drive,
            pi_kp_nm_per_radps: kp,
            pi_ki_nm_per_rad: ki,
            ..EngineSettings::default()
        };
        Controller::new(&settings, dt_s)
    }

    #[test]
    fn the_pi_answers_a_constant_error_with_a_step_plus_a_ramp() {
        // A constant speed error e: after n steps of dt the PI gives kp e + ki e n dt on top of
        // the feed-forward (exact in binary: every number here is a small dyadic fraction).
        let (kp, ki, dt, e) = (0.5, 2.0, 0.25, 1.5);
        let mut pi = controller(DriveMode::FeedforwardPi, kp, ki, dt);
        let cmd = command([0.125, -0.25], [3.0, -1.0]);
        for n in 1..=8 {
            let a = pi.actuation(&cmd, || [3.0 - e, -1.0 - e]);
            let expected = kp * e + ki * e * n as f64 * dt;
            assert_eq!(
                a,
                Actuation::Torque {
                    tau_nm: [0.125 + expected, -0.25 + expected],
                    tau_pi_nm: [expected; 2],
                },
                "step {n}"
            );
        }
    }

    #[test]
    fn open_loop_gives_the_feed_forward_and_velocity_mode_the_reference_without_reading_speeds() {
        let cmd = command([0.3, 0.7], [4.0, 5.0]);
        let never = || -> [f64; 2] { panic!("the wheel speeds were read") };
        let mut open = controller(DriveMode::OpenLoop, 1.0, 1.0, 0.001);
        assert_eq!(
            open.actuation(&cmd, never),
            Actuation::Torque {
                tau_nm: [0.3, 0.7],
                tau_pi_nm: [0.0; 2]
            }
        );
        let mut velocity = controller(DriveMode::Velocity, 1.0, 1.0, 0.001);
        assert_eq!(
            velocity.actuation(&cmd, never),
            Actuation::MotorSpeed {
                speed_radps: [4.0, 5.0],
                damping_nms_per_rad: EngineSettings::default().motor_damping_nms_per_rad,
            }
        );
    }

    #[test]
    fn the_motor_torque_is_the_wheels_angular_acceleration_plus_the_frictions_moment() {
        // Iw = 0.5 kg m², dω = 2 rad/s over 0.5 s: 2 N m; r F = 0.125 m × 8 N = 1 N m.
        let tau = motor_torque_nm([0.5, 0.5], [2.0, -2.0], [8.0, 0.0], 0.125, 0.5);
        assert_eq!(tau, [3.0, -2.0]);
    }
}
