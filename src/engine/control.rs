//! The wheel-drive controller: how the [`DriveMode`] turns each [`DriveCommand`] into what the
//! wheels are given (feed-forward torques, plus the wheel-speed PI, or joint-motor speed
//! targets), and in velocity mode the torque each motor applied, from the wheel's balance.
//!
//! Plain arithmetic on plain data, without the physics engine (no rapier here), so that another
//! engine backend can drive its wheels with the same law.

use super::settings::{DriveMode, EngineSettings};
use super::types::DriveCommand;
use crate::model::{DdmrParams, Motor, Robot};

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
    /// damping `damping_nms_per_rad`, each motor's torque within `max_torque_nm` (infinite:
    /// unbounded); no torque is applied directly.
    MotorSpeed {
        speed_radps: [f64; 2],
        damping_nms_per_rad: f64,
        max_torque_nm: [f64; 2],
    },
}

/// The inertia each mode of the two wheels' speeds sees, reflected to one wheel, kg m²:
/// `[common, differential]`. The common mode (both wheels at φ̇, the robot at V = r φ̇) moves
/// half the robot's mass per wheel, J_v = m r² / 2 + Iw; the differential mode (φ̇₂ = −φ̇₁ = φ̇,
/// Ω = r φ̇ / l) turns the robot's yaw inertia about the axle midpoint, J_ω = I_z r² / (2 l²) +
/// Iw (from (m + 2 Iw / r²) V̇ = (τ₁ + τ₂) / r and (I_z + 2 l² Iw / r²) Ω̇ = (l / r)(τ₂ − τ₁)).
pub(crate) fn mode_inertia_kgm2(p: &DdmrParams) -> [f64; 2] {
    let (r, l, iw) = (p.wheel_radius_m, p.half_track_m, p.wheel_axial_inertia_kgm2);
    [
        p.mass_kg * r * r / 2.0 + iw,
        p.yaw_inertia_about_axle_kgm2 * r * r / (2.0 * l * l) + iw,
    ]
}

/// The wheel-speed PI's gains in the two modes of the wheels' speeds, `[common,
/// differential]`: the user's `pi_kp_nm_per_radps` / `pi_ki_nm_per_rad` for both modes when set,
/// else from the bandwidth ω_b = 2π `pi_bandwidth_hz` and damping ratio ζ = `pi_damping_ratio`
/// scaled by each mode's inertia J ([`mode_inertia_kgm2`]): kp = 2 ζ ω_b J, ki = ω_b² J (the
/// loop J s² + kp s + ki on the inertia alone has its poles at ω_b with damping ζ). A derived
/// kp is held at Iw / dt, so that a wheel sliding free (its own inertia Iw alone) is not
/// overcorrected within one step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PiGains {
    /// Proportional gain per mode `[common, differential]`, N m per rad/s.
    pub kp_nm_per_radps: [f64; 2],
    /// Integral gain per mode `[common, differential]`, N m per rad.
    pub ki_nm_per_rad: [f64; 2],
}

impl PiGains {
    /// The gains of `settings` for the robot `p` at the step `dt_s`.
    pub fn of(settings: &EngineSettings, p: &DdmrParams, dt_s: f64) -> PiGains {
        let j = mode_inertia_kgm2(p);
        let w = 2.0 * std::f64::consts::PI * settings.pi_bandwidth_hz;
        let cap = p.wheel_axial_inertia_kgm2 / dt_s;
        PiGains {
            kp_nm_per_radps: settings.pi_kp_nm_per_radps.map_or_else(
                || j.map(|j| (2.0 * settings.pi_damping_ratio * w * j).min(cap)),
                |kp| [kp; 2],
            ),
            ki_nm_per_rad: settings
                .pi_ki_nm_per_rad
                .map_or_else(|| j.map(|j| w * w * j), |ki| [ki; 2]),
        }
    }

    /// Equal gains in both modes: a PI per wheel.
    #[cfg(test)]
    fn per_wheel(kp_nm_per_radps: f64, ki_nm_per_rad: f64) -> PiGains {
        PiGains {
            kp_nm_per_radps: [kp_nm_per_radps; 2],
            ki_nm_per_rad: [ki_nm_per_rad; 2],
        }
    }
}

/// The per-wheel matrix of mode gains `[common, differential]`: wheel i's torque is
/// `own` × its error + `other` × the other wheel's (τ₁ = τ_c − τ_d, τ₂ = τ_c + τ_d with
/// τ_c = g_c (e₁ + e₂) / 2, τ_d = g_d (e₂ − e₁) / 2); equal mode gains give other = 0 exactly.
fn wheel_matrix([common, differential]: [f64; 2]) -> (f64, f64) {
    (0.5 * (common + differential), 0.5 * (common - differential))
}

/// The drive law of one run: the mode and gains of the settings, and the PI's integral.
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    mode: DriveMode,
    gains: PiGains,
    /// Each wheel's motor (`None`: unbounded): every torque and motor target is held within
    /// its torque–speed line at the wheel's speed.
    motors: [Option<Motor>; 2],
    motor_damping_nms_per_rad: f64,
    dt_s: f64,
    /// Time integral of each wheel's speed error, rad.
    integral_rad: [f64; 2],
}

impl Controller {
    /// The controller of `settings.drive` with the PI's `gains`, for a step of `dt_s`, integral
    /// at 0.
    pub(crate) fn new(settings: &EngineSettings, gains: PiGains, dt_s: f64) -> Self {
        Controller {
            mode: settings.drive,
            gains,
            motors: [None; 2],
            motor_damping_nms_per_rad: settings.motor_damping_nms_per_rad,
            dt_s,
            integral_rad: [0.0; 2],
        }
    }

    /// The controller of `settings` for `robot`: its PI gains by [`PiGains::of`], its
    /// wheels' motors.
    pub(crate) fn for_robot(settings: &EngineSettings, robot: &Robot, dt_s: f64) -> Self {
        Controller::new(settings, PiGains::of(settings, &robot.params(), dt_s), dt_s)
            .with_motors([robot.left.motor, robot.right.motor])
    }

    /// The same controller with the wheels' `motors`.
    pub(crate) fn with_motors(mut self, motors: [Option<Motor>; 2]) -> Self {
        self.motors = motors;
        self
    }

    /// What the wheels get for `cmd`. `wheel_speeds_radps` (the wheels' speeds relative to the
    /// chassis now) is called only by the PI, which advances its integral by one step, and for
    /// a robot with motors, whose lines bound the torques (and in velocity mode the motors'
    /// torque) at those speeds.
    pub(crate) fn actuation(
        &mut self,
        cmd: &DriveCommand,
        wheel_speeds_radps: impl FnOnce() -> [f64; 2],
    ) -> Actuation {
        let needs_speeds =
            self.mode == DriveMode::FeedforwardPi || self.motors.iter().any(Option::is_some);
        let speeds = needs_speeds.then(wheel_speeds_radps).unwrap_or([0.0; 2]);
        let tau_pi_nm = match self.mode {
            DriveMode::Velocity => {
                let max_torque_nm = [0, 1].map(|i| {
                    self.motors[i].map_or(f64::INFINITY, |m| {
                        let [least, most] = m.torque_range_nm(speeds[i]);
                        if cmd.wheel_speed_ref_radps[i] >= speeds[i] {
                            most.max(0.0)
                        } else {
                            (-least).max(0.0)
                        }
                    })
                });
                return Actuation::MotorSpeed {
                    speed_radps: cmd.wheel_speed_ref_radps,
                    damping_nms_per_rad: self.motor_damping_nms_per_rad,
                    max_torque_nm,
                };
            }
            DriveMode::OpenLoop => [0.0; 2],
            DriveMode::FeedforwardPi => {
                let before = self.integral_rad;
                let pi = self.pi_torque_nm(cmd.wheel_speed_ref_radps, speeds);
                let wanted = [0, 1].map(|i| cmd.tau_ff_nm[i] + pi[i]);
                if (0..2).any(|i| self.clamped_nm(wanted[i], speeds[i], i) != wanted[i]) {
                    // Anti-windup: a motor at its line does not integrate the error further.
                    self.integral_rad = before;
                }
                pi
            }
        };
        Actuation::Torque {
            tau_nm: [0, 1].map(|i| self.clamped_nm(cmd.tau_ff_nm[i] + tau_pi_nm[i], speeds[i], i)),
            tau_pi_nm,
        }
    }

    /// `tau_nm` within wheel `i`'s motor line at `speed_radps` (unchanged without a motor).
    fn clamped_nm(&self, tau_nm: f64, speed_radps: f64, i: usize) -> f64 {
        self.motors[i].map_or(tau_nm, |m| m.clamp_nm(tau_nm, speed_radps))
    }

    /// The wheel-speed PI's torques, N m, with its integral advanced by one step:
    /// kp e + ki ∫e dt per mode, e = reference − speed.
    fn pi_torque_nm(&mut self, reference_radps: [f64; 2], speeds_radps: [f64; 2]) -> [f64; 2] {
        let err = [0, 1].map(|i| reference_radps[i] - speeds_radps[i]);
        for (integral, e) in self.integral_rad.iter_mut().zip(err) {
            *integral += e * self.dt_s;
        }
        let (kp_own, kp_other) = wheel_matrix(self.gains.kp_nm_per_radps);
        let (ki_own, ki_other) = wheel_matrix(self.gains.ki_nm_per_rad);
        let q = self.integral_rad;
        [(0, 1), (1, 0)]
            .map(|(i, o)| kp_own * err[i] + ki_own * q[i] + (kp_other * err[o] + ki_other * q[o]))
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
            ..EngineSettings::default()
        };
        Controller::new(&settings, PiGains::per_wheel(kp, ki), dt_s)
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
                max_torque_nm: [f64::INFINITY; 2],
            }
        );
    }

    fn paper_robot() -> DdmrParams {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        crate::model::load_robot(&urdf, &crate::model::JointNames::default())
            .unwrap()
            .with_isotropic_wheels()
            .params()
    }

    #[test]
    fn the_default_gains_are_the_bandwidth_times_each_modes_inertia() {
        let p = paper_robot();
        let (m, r, l, iz, iw) = (
            p.mass_kg,
            p.wheel_radius_m,
            p.half_track_m,
            p.yaw_inertia_about_axle_kgm2,
            p.wheel_axial_inertia_kgm2,
        );
        let j = mode_inertia_kgm2(&p);
        assert!((j[0] - (m * r * r / 2.0 + iw)).abs() < 1e-15);
        assert!((j[1] - (iz * r * r / (2.0 * l * l) + iw)).abs() < 1e-15);
        let s = EngineSettings::default();
        let g = PiGains::of(&s, &p, 1e-3);
        let w = 2.0 * std::f64::consts::PI;
        for (k, jk) in j.iter().enumerate() {
            assert!((g.kp_nm_per_radps[k] - 2.0 * 0.7 * w * jk).abs() < 1e-12);
            assert!((g.ki_nm_per_rad[k] - w * w * jk).abs() < 1e-12);
        }
        // The bundled robot keeps gains near the old fixed ones (kp 0.05, ki 0.5).
        crate::text::errln!("paper robot: J {j:?} kg m², gains {g:?}");
        assert!(
            g.ki_nm_per_rad[0] > 0.4 && g.ki_nm_per_rad[0] < 0.5,
            "{g:?}"
        );
        // A user's gains override both modes.
        let own = EngineSettings {
            pi_kp_nm_per_radps: Some(0.05),
            pi_ki_nm_per_rad: Some(0.5),
            ..s
        };
        assert_eq!(PiGains::of(&own, &p, 1e-3), PiGains::per_wheel(0.05, 0.5));
        // A derived kp is held at Iw / dt.
        let coarse = PiGains::of(&s, &p, 0.05);
        assert_eq!(coarse.kp_nm_per_radps, [iw / 0.05; 2]);
    }

    #[test]
    fn the_pi_answers_each_mode_with_its_own_gain() {
        let gains = PiGains {
            kp_nm_per_radps: [2.0, 0.5],
            ki_nm_per_rad: [0.0, 0.0],
        };
        let s = EngineSettings {
            drive: DriveMode::FeedforwardPi,
            ..EngineSettings::default()
        };
        let mut pi = Controller::new(&s, gains, 0.25);
        let cmd = command([0.0; 2], [1.0, 1.0]);
        // A common error of 1 rad/s on both wheels: kp_common each.
        let Actuation::Torque { tau_pi_nm, .. } = pi.actuation(&cmd, || [0.0, 0.0]) else {
            panic!()
        };
        assert_eq!(tau_pi_nm, [2.0, 2.0]);
        // A differential error (left 1 slow, right 1 fast): ∓ kp_differential.
        let mut pi = Controller::new(&s, gains, 0.25);
        let Actuation::Torque { tau_pi_nm, .. } = pi.actuation(&cmd, || [0.0, 2.0]) else {
            panic!()
        };
        assert_eq!(tau_pi_nm, [0.5, -0.5]);
    }

    #[test]
    fn a_motor_holds_every_torque_on_its_line_and_stops_the_integral() {
        let motor = Motor {
            stall_torque_nm: 1.0,
            no_load_speed_radps: 10.0,
            continuous_torque_nm: None,
            source: "test",
        };
        let cmd = command([5.0, -5.0], [8.0, -8.0]);
        let mut open =
            controller(DriveMode::OpenLoop, 0.0, 0.0, 0.001).with_motors([Some(motor); 2]);
        // At 5 rad/s the line gives at most 0.5 N m forward; at -5 rad/s at least -0.5 N m.
        let Actuation::Torque { tau_nm, .. } = open.actuation(&cmd, || [5.0, -5.0]) else {
            panic!()
        };
        assert_eq!(tau_nm, [0.5, -0.5]);
        let mut pi =
            controller(DriveMode::FeedforwardPi, 0.1, 1.0, 0.5).with_motors([Some(motor); 2]);
        for _ in 0..3 {
            pi.actuation(&cmd, || [5.0, -5.0]);
        }
        assert_eq!(pi.integral_rad, [0.0; 2], "no wind-up at the line");
        let mut velocity =
            controller(DriveMode::Velocity, 0.0, 0.0, 0.001).with_motors([Some(motor); 2]);
        let Actuation::MotorSpeed { max_torque_nm, .. } = velocity.actuation(&cmd, || [5.0, -5.0])
        else {
            panic!()
        };
        assert_eq!(max_torque_nm, [0.5, 0.5]);
    }

    #[test]
    fn the_motor_torque_is_the_wheels_angular_acceleration_plus_the_frictions_moment() {
        // Iw = 0.5 kg m², dω = 2 rad/s over 0.5 s: 2 N m; r F = 0.125 m × 8 N = 1 N m.
        let tau = motor_torque_nm([0.5, 0.5], [2.0, -2.0], [8.0, 0.0], 0.125, 0.5);
        assert_eq!(tau, [3.0, -2.0]);
    }
}
