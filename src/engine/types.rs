//! The engine's boundary: what goes in (commands, the start state) and what comes out (the
//! per-step read-back, the consistency report, the whole run). Plain data, no rapier types.

use serde::Serialize;

/// What drives the wheels at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveCommand {
    /// Time, s.
    pub t_s: f64,
    /// Feed-forward wheel torques (left, right) about +y of the robot, N m.
    pub tau_ff_nm: [f64; 2],
    /// Kinematic wheel speeds (left, right), rad/s, for the PI.
    pub wheel_speed_ref_radps: [f64; 2],
    /// Reference position of the axle midpoint, m (for `abort_divergence_m`).
    pub reference_position_m: [f64; 2],
}

/// Initial pose and twist of the robot (axle midpoint on the ground plane).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StartState {
    /// Position of the axle midpoint, m.
    pub x_m: f64,
    /// Position of the axle midpoint, m.
    pub y_m: f64,
    /// Heading, rad.
    pub theta_rad: f64,
    /// Forward speed, m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
}

/// Everything read back at one step (after it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineStep {
    /// Time, s.
    pub t_s: f64,
    /// Axle midpoint position (x, y), m.
    pub position_m: [f64; 2],
    /// Axle midpoint height above the ground, m.
    pub axle_height_m: f64,
    /// Heading (unwrapped), rad.
    pub theta_rad: f64,
    /// Roll and pitch, rad.
    pub roll_pitch_rad: [f64; 2],
    /// Forward speed of the axle midpoint, m/s.
    pub v_mps: f64,
    /// Lateral speed of the axle midpoint, m/s.
    pub v_lateral_mps: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
    /// Wheel speeds relative to the chassis, rad/s.
    pub wheel_speed_radps: [f64; 2],
    /// Torque applied to each wheel, N m.
    pub tau_applied_nm: [f64; 2],
    /// The PI's part of it (in velocity mode: the motor torque minus the feed-forward), N m.
    pub tau_pi_nm: [f64; 2],
    /// Normal contact forces: left, right, caster, N.
    pub normal_n: [f64; 3],
    /// Friction force on each wheel along the heading, N.
    pub friction_longitudinal_n: [f64; 2],
    /// Friction force on each wheel along the axle (+y of the robot), N.
    pub friction_lateral_n: [f64; 2],
    /// Contact-point velocity along the heading, m/s.
    pub slip_longitudinal_mps: [f64; 2],
    /// Contact-point velocity along the axle, m/s.
    pub slip_lateral_mps: [f64; 2],
    /// |contact-point velocity|, m/s.
    pub slip_speed_mps: [f64; 2],
    /// Slip ratio (r φ̇ − v_x) / max(|r φ̇|, |v_x|, 1 mm/s).
    pub slip_ratio: [f64; 2],
    /// Friction utilisation |F| / (μ N) of each wheel's contact.
    pub eta: [f64; 2],
}

/// What a backend reads of one wheel after a step, along the robot's heading and axle: the
/// contact's normal force and friction force on the wheel, N, the contact point's velocity, m/s,
/// the wheel centre's forward speed, m/s, and the wheel's speed relative to the chassis, rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WheelReading {
    pub(crate) normal_n: f64,
    pub(crate) friction_n: [f64; 2],
    pub(crate) contact_velocity_mps: [f64; 2],
    pub(crate) center_forward_mps: f64,
    pub(crate) wheel_speed_radps: f64,
}

/// What a backend reads of the chassis after a step (see the fields of [`EngineStep`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ChassisReading {
    pub(crate) t_s: f64,
    pub(crate) position_m: [f64; 2],
    pub(crate) axle_height_m: f64,
    pub(crate) theta_rad: f64,
    pub(crate) roll_pitch_rad: [f64; 2],
    pub(crate) v_mps: f64,
    pub(crate) v_lateral_mps: f64,
    pub(crate) omega_radps: f64,
}

impl EngineStep {
    /// The step every backend reads back, from its chassis and wheel readings and the casters'
    /// summed load `caster_load_n`: the slip speed, the slip ratio
    /// (r φ̇ − v_x) / max(|r φ̇|, |v_x|, 1 mm/s) and the utilisation under `law` computed once
    /// for all backends. The torques are left at zero for the run loop.
    pub(crate) fn from_readings(
        c: ChassisReading,
        wheels: [WheelReading; 2],
        caster_load_n: f64,
        law: &crate::friction::FrictionLaw,
        wheel_radius_m: f64,
    ) -> EngineStep {
        let each = |f: &dyn Fn(&WheelReading) -> f64| [f(&wheels[0]), f(&wheels[1])];
        EngineStep {
            t_s: c.t_s,
            position_m: c.position_m,
            axle_height_m: c.axle_height_m,
            theta_rad: c.theta_rad,
            roll_pitch_rad: c.roll_pitch_rad,
            v_mps: c.v_mps,
            v_lateral_mps: c.v_lateral_mps,
            omega_radps: c.omega_radps,
            wheel_speed_radps: each(&|w| w.wheel_speed_radps),
            tau_applied_nm: [0.0; 2],
            tau_pi_nm: [0.0; 2],
            normal_n: [wheels[0].normal_n, wheels[1].normal_n, caster_load_n],
            friction_longitudinal_n: each(&|w| w.friction_n[0]),
            friction_lateral_n: each(&|w| w.friction_n[1]),
            slip_longitudinal_mps: each(&|w| w.contact_velocity_mps[0]),
            slip_lateral_mps: each(&|w| w.contact_velocity_mps[1]),
            slip_speed_mps: each(&|w| w.contact_velocity_mps[0].hypot(w.contact_velocity_mps[1])),
            slip_ratio: each(&|w| {
                let (rw, vx) = (wheel_radius_m * w.wheel_speed_radps, w.center_forward_mps);
                (rw - vx) / rw.abs().max(vx.abs()).max(1e-3)
            }),
            eta: each(&|w| law.measured_utilisation(w.friction_n[0], w.friction_n[1], w.normal_n)),
        }
    }
}

/// The engine's robot against the analytic model.
#[derive(Debug, Clone, Serialize)]
pub struct Consistency {
    /// Total mass of the engine's bodies, kg.
    pub mass_kg: f64,
    /// Whole-robot CoM in the robot frame, m.
    pub com_m: [f64; 3],
    /// Yaw inertia about the vertical through the axle midpoint, kg m².
    pub yaw_inertia_about_axle_kgm2: f64,
    /// Wheel collider radius, m.
    pub wheel_radius_m: f64,
    /// Static normal loads after settling: left, right, all casters together, N.
    pub static_normal_n: [f64; 3],
    /// Static normal load of each caster after settling, N (they sum to `static_normal_n[2]`).
    pub caster_static_normal_n: Vec<f64>,
    /// Friction coefficient read from the wheel–ground contact manifolds.
    pub contact_mu: [f64; 2],
    /// Friction coefficient of the caster–ground contacts (the largest, if several).
    pub caster_contact_mu: f64,
    /// Axle height after settling (sinkage shows as less than r), m.
    pub axle_height_m: f64,
    /// How the engine's robot differs from the URDF's, in words.
    pub substitutions: Vec<String>,
}

/// A whole engine run.
#[derive(Debug, Clone)]
pub struct EngineRun {
    /// The kept steps: one per command up to
    /// [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES), else the reference's kept ones
    /// ([`Reference::samples`](crate::trajectory::Reference)).
    pub steps: Vec<EngineStep>,
    /// How many steps the run took, kept or not.
    pub step_count: usize,
    /// How many steps the physics engine took for them (rapier splits a step in which a wheel
    /// turns fast; MuJoCo takes one a step): the cost of the spin resolution.
    pub physics_steps: u64,
    /// The engine's robot, read after settling.
    pub consistency: Consistency,
    /// Wall time of the run loop, s: the steps and what the caller did with each (the
    /// comparison, the time series), read once around the loop.
    pub wall_s: f64,
    /// Why and when the run stopped before its last command (`None`: it ran to the end).
    pub stop: Option<EngineStop>,
}

/// Why an engine run ended before its commands did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum EngineStop {
    /// The robot was farther than `limit_m` from the reference (`engine.abort_divergence_m`).
    LeftPath {
        /// When, s.
        t_s: f64,
        /// The limit, m.
        limit_m: f64,
    },
    /// A wheel spun faster than the engine's contact resolves: what the engine would read after
    /// it is its own artefact, not the robot's.
    UnresolvedSpin {
        /// When, s.
        t_s: f64,
        /// The faster wheel's spin relative to the chassis, rad/s.
        wheel_spin_radps: f64,
        /// The engine's bound, rad/s.
        bound_radps: f64,
    },
    /// The chassis rolled or pitched past [`OVERTURN_RAD`]: the robot has fallen over (its
    /// chassis has no collider, so the engine cannot follow it onto the floor).
    Overturned {
        /// When, s.
        t_s: f64,
        /// The larger of |roll| and |pitch| then, rad.
        tilt_rad: f64,
    },
}

/// A chassis tilted (rolled or pitched) further than this has fallen over, rad (45°).
pub const OVERTURN_RAD: f64 = std::f64::consts::FRAC_PI_4;

impl EngineStop {
    /// When the run stopped, s.
    pub fn t_s(&self) -> f64 {
        match *self {
            EngineStop::LeftPath { t_s, .. }
            | EngineStop::UnresolvedSpin { t_s, .. }
            | EngineStop::Overturned { t_s, .. } => t_s,
        }
    }

    /// The stop in words, for the reports.
    pub fn describe(&self) -> String {
        match *self {
            EngineStop::LeftPath { t_s, limit_m } => format!(
                "the engine run stopped at t = {t_s:.3} s: the robot is more than {limit_m} m off the path (engine.abort_divergence_m)"
            ),
            EngineStop::UnresolvedSpin {
                t_s,
                wheel_spin_radps,
                bound_radps,
            } => format!(
                "the engine run stopped at t = {t_s:.3} s: a wheel spins at {wheel_spin_radps:.2} rad/s, faster than the engine's contact resolves at this time step and contact frequency ({bound_radps:.2} rad/s; a smaller trajectory.dt_s raises it)"
            ),
            EngineStop::Overturned { t_s, tilt_rad } => format!(
                "the engine run stopped at t = {t_s:.3} s: the chassis tilted {:.1} deg, past 45 deg: the robot has fallen over (the engine's chassis has no collider, so it follows no body onto the floor)",
                tilt_rad.to_degrees()
            ),
        }
    }
}
