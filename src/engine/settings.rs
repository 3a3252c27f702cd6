//! The `[engine]` section of a scenario.

use crate::error::FieldError;
use serde::{Deserialize, Serialize};

/// The largest `contact_frequency_hz * dt_s` at which the contact holds still: measured here,
/// 300 Hz at 1 ms (0.3) chattered and read 56 N of a 102 N weight.
pub(crate) const MAX_CONTACT_FREQUENCY_TIMES_DT: f64 = 0.2;

/// rapier resolves a ball wheel's contact up to this many radians of wheel turn per step. The
/// contact is built once per step and recycled through the solver's substeps with its anchor fixed
/// on the spinning ball; past a spin of about 0.08 rad per step the anchor has turned off the
/// floor before the step ends, and the rim slides at a friction use (η 0.86) at which the closed
/// form and MuJoCo hold it. Measured (`straight_paper_drag`, 200 Hz): the rim's slip speed jumps
/// from 0.15 % to 1 % of the speed at 0.074–0.084 rad per step, at dt = 0.25, 0.5 and 1 ms alike.
pub(crate) const RESOLVED_SPIN_PER_STEP_RAD: f64 = 0.06;

/// The share of the contact's arc that a wheel may turn in one rapier step, by default. A ball
/// of radius r sunk δ into the ground touches it over the arc ±√(2δ/r); the contact's anchor,
/// fixed on the ball for the step, leaves the floor once the ball turns more than that. Measured:
/// the bundled robot's rim slides from 0.074–0.084 rad per step, its √(2δ/r) is 0.063 rad; a
/// Kobuki-like robot at 200 Hz (δ smaller on its 35 mm wheels) from below 0.05 rad per step.
pub(crate) const SPIN_TURN_SHARE_OF_CONTACT_ARC: f64 = 0.5;

/// The largest turn of a wheel in one rapier step by default at a split that costs no solver
/// substep more (at most `engine.solver_iterations` rapier steps sharing the substeps), rad.
/// rapier recycles a contact between narrow-phase updates with its lever arms frozen, and a
/// wheel that turns in the meantime picks up a heading drift in proportion to its turn per step:
/// measured on the bundled robot (feed-forward and PI, 200 m straight, 1 ms): heading off by
/// 4e-5, 7e-5 and 1.5e-4 rad at 0.3, 0.5 and 1 m/s taken whole (0.006–0.021 rad per step), 15 mm
/// off sideways at 1 m/s and 0.35 m after 1 km; split to at most 0.01 rad, 5e-6 rad and 0.4 mm,
/// 25 mm after 1 km.
pub(crate) const DRIFT_TURN_PER_STEP_RAD: f64 = 0.01;

/// The largest turn of a wheel in one rapier step that its contact resolves, when
/// `engine.spin_turn_per_step_rad` is not set: [`SPIN_TURN_SHARE_OF_CONTACT_ARC`] of the
/// contact's arc √(2δ/r) for the settled sinkage `sinkage_m` of a wheel of radius `radius_m`,
/// at most [`RESOLVED_SPIN_PER_STEP_RAD`], rad.
pub(crate) fn default_turn_per_step_rad(sinkage_m: f64, radius_m: f64) -> f64 {
    let arc = (2.0 * sinkage_m.max(0.0) / radius_m).sqrt();
    if arc.is_finite() && arc > 0.0 {
        (SPIN_TURN_SHARE_OF_CONTACT_ARC * arc).min(RESOLVED_SPIN_PER_STEP_RAD)
    } else {
        RESOLVED_SPIN_PER_STEP_RAD
    }
}

/// When a step is split: at a wheel turn of `resolve_rad` per rapier step at most (the contact's
/// resolution), and, when `drift` is `(rad, substeps)`, also at `rad` per rapier step up to
/// `substeps` rapier steps (the split that shares the substeps out and costs none more).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SplitRule {
    pub(crate) resolve_rad: f64,
    pub(crate) drift: Option<(f64, usize)>,
}

impl SplitRule {
    /// The rapier steps a step of `dt_s` needs with the faster wheel spinning at `spin_radps`.
    pub(crate) fn needed(&self, spin_radps: f64, dt_s: f64) -> usize {
        let k = split_steps(spin_radps, dt_s, self.resolve_rad);
        match self.drift {
            Some((rad, cap)) => k.max(split_steps(spin_radps, dt_s, rad).min(cap)),
            None => k,
        }
    }
}

/// The most rapier steps one step is split into.
pub(crate) const MAX_SPLIT_STEPS: usize = 128;

/// How many rapier steps of `dt_s / k` a step of `dt_s` takes when the faster wheel spins at
/// `spin_radps`, so that it turns at most `turn_per_step_rad` in each: 1 up to
/// `turn_per_step_rad / dt_s`, at most [`MAX_SPLIT_STEPS`].
pub(crate) fn split_steps(spin_radps: f64, dt_s: f64, turn_per_step_rad: f64) -> usize {
    let k = (spin_radps.abs() * dt_s / turn_per_step_rad).ceil();
    if k.is_finite() && k > 1.0 {
        (k as usize).min(MAX_SPLIT_STEPS)
    } else {
        1
    }
}

/// The share of `turn_per_step_rad` a wheel must turn less than, per rapier step of the next
/// coarser split, before a split step goes back to it: a step's length changing between rapier
/// steps costs the contact a transient (rapier's warm start carries the last step's impulses,
/// which scale with its length), so the split does not chatter about its threshold.
const SPLIT_HYSTERESIS: f64 = 0.8;

/// [`SplitRule::needed`] of the step after one split `current` times: more at once, fewer only
/// once the wheel turns less than [`SPLIT_HYSTERESIS`] of the bound in each of the fewer.
pub(crate) fn split_with_hysteresis(
    spin_radps: f64,
    dt_s: f64,
    rule: &SplitRule,
    current: usize,
) -> usize {
    let needed = rule.needed(spin_radps, dt_s);
    if needed >= current {
        needed
    } else {
        rule.needed(spin_radps / SPLIT_HYSTERESIS, dt_s)
            .min(current)
    }
}

/// How a step split `k` times is taken with `substeps` solver substeps to a whole step: (rapier
/// steps, substeps in each). Up to `substeps` rapier steps keep the substep's length (the
/// substeps are shared out, `k` rounded up to a divisor of `substeps`), so that rapier's warm
/// start, which carries the last substep's impulses, sees the same length; beyond, one substep
/// each.
pub(crate) fn split_plan(k: usize, substeps: usize) -> (usize, usize) {
    if k <= 1 {
        (1, substeps)
    } else if k < substeps {
        let steps = (k..=substeps)
            .find(|d| substeps.is_multiple_of(*d))
            .unwrap_or(substeps);
        (steps, substeps / steps)
    } else {
        (k, 1)
    }
}

/// The fastest wheel spin, relative to the chassis, that rapier's contact resolves at the step
/// `dt_s` with steps split to turn a wheel at most `turn_per_step_rad`, rad/s: the finest split
/// ([`MAX_SPLIT_STEPS`]). Measured (docs/engine-formulation.md, "The wheel spin rapier
/// resolves"): split at half the contact's arc, a sliding wheel is held at μN with its load to
/// 1000 rad/s on three wheel radii at 100 and 200 Hz. A run stops past it (a health guard far
/// beyond any spin a run reaches: 4000 rad/s on the bundled robot at 1 ms).
pub(crate) fn resolved_wheel_spin_radps(dt_s: f64, turn_per_step_rad: f64) -> f64 {
    turn_per_step_rad * MAX_SPLIT_STEPS as f64 / dt_s
}

/// Largest bandwidth of the wheel-speed PI's derived gains, Hz.
const MAX_PI_BANDWIDTH_HZ: f64 = 50.0;

/// Longest settling time, s.
const MAX_SETTLE_S: f64 = 60.0;

/// Softest contact accepted, Hz: below it the wheels sink into the ground under the robot's
/// weight.
const MIN_CONTACT_FREQUENCY_HZ: f64 = 10.0;

/// Stiffest contact accepted, Hz.
const MAX_CONTACT_FREQUENCY_HZ: f64 = 1.0e4;

/// Largest PI gain, N m per rad/s (`pi_kp_nm_per_radps`) and N m per rad (`pi_ki_nm_per_rad`):
/// 500 times the derived gains of the 111 kg gallery robot; a larger one drives a wheel off
/// the ground in one step.
const MAX_PI_GAIN: f64 = 1.0e3;

/// Largest velocity-motor damping, N m per rad/s: 200 times the default.
const MAX_MOTOR_DAMPING_NMS_PER_RAD: f64 = 1.0e4;

/// Longest friction relaxation length, m: a kilometre, farther than any path cosim's
/// trajectory bounds allow to be rolled between two bends.
const MAX_FRICTION_RELAXATION_LENGTH_M: f64 = 1.0e3;

/// Longest time off the ground before the path tips (a wheel) or the run stops (the robot), s.
const MAX_AIRBORNE_S: f64 = 10.0;

/// Largest body speed before the engine-health stop, m/s (the trajectory's speed bound is
/// 50 m/s, the default).
const MAX_HEALTH_SPEED_MPS: f64 = 1.0e3;

/// Largest distance off the reference before the run is stopped, m (the bound on a path's
/// coordinates).
const MAX_ABORT_DIVERGENCE_M: f64 = 1.0e4;

/// Which physics engine steps the robot's world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    /// rapier3d (f64), this module (the default).
    #[default]
    Rapier,
    /// MuJoCo (`src/mujoco`, behind the `mujoco` cargo feature; a build without it refuses the
    /// scenario).
    Mujoco,
}

impl Backend {
    /// Refuses a backend this build lacks (MuJoCo without the `mujoco` feature): the one
    /// refusal, which the scenario's validation and [`crate::backend`] both give.
    pub fn built(self) -> Result<(), FieldError> {
        if self == Backend::Mujoco && !cfg!(feature = "mujoco") {
            return Err(FieldError::new(
                "backend",
                "\"mujoco\" needs a cosim built with the MuJoCo backend: build with `--features mujoco` (after `eval \"$(scripts/install-mujoco.sh)\"`), or set backend = \"rapier\"",
            ));
        }
        Ok(())
    }
}

/// How the analytic torques drive the engine's wheels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DriveMode {
    /// The feed-forward torques alone; the path divergence is a result.
    #[default]
    OpenLoop,
    /// Feed-forward torques plus a wheel-speed PI toward the kinematic wheel speeds; the PI's
    /// share of the torque is the model residual.
    FeedforwardPi,
    /// rapier's joint motors track the kinematic wheel speeds (force-based, damping
    /// `motor_damping_nms_per_rad`); cosim reads back the torque each motor applied (from the
    /// wheel's balance about its axle: Iw dω/dt + r F_x, with the engine's contact force), for a
    /// direct torque-against-torque comparison with the feed-forward torques.
    Velocity,
}

/// How the wheels' revolute joints and the casters' fixed joints are formulated in rapier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum JointFormulation {
    /// Impulse joints: constraints between free bodies, rebuilt and solved at every substep
    /// (the default).
    #[default]
    Impulse,
    /// Reduced-coordinate multibody joints (`MultibodyJointSet`): the chassis is the root of one
    /// articulation, the joints are never violated and nothing is solved for them (their
    /// default 0.1 N m s angular damping is zeroed). Measured 2.4 times slower here, and
    /// rapier's multibody contacts miss the lateral split by 8 times (docs/engine-formulation.md).
    Multibody,
}

/// rapier's friction model of the contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrictionFormulation {
    /// One Coulomb cone per contact point (two tangent rows).
    #[default]
    Coulomb,
    /// rapier's default: one friction constraint per manifold plus a twist constraint. It writes
    /// no per-point tangent impulse, so the engine's friction forces read back as zero.
    Simplified,
}

/// How a caster's ball is carried.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CasterMount {
    /// On its own body of a wheel's mass (taken out of the chassis), fixed to the chassis by a
    /// joint: every support has the same contact stiffness, so the engine follows the model's
    /// equal-stiffness load rule when four supports make the loads indeterminate.
    Body,
    /// A second collider on the chassis body (a compound body, no joint); the chassis keeps the
    /// URDF's mass. The caster contact is then as stiff as the chassis's mass makes it, which
    /// moves the loads of four supports off the equal-stiffness rule (not those of three, which
    /// are determinate).
    Compound,
    /// `compound` on a robot with one caster (three supports, determinate loads: one joint
    /// less to solve), `body` on a robot with more (the default).
    #[default]
    Auto,
}

impl CasterMount {
    /// The mount used for a robot with `casters` casters (`auto` resolved).
    pub fn for_casters(self, casters: usize) -> CasterMount {
        match self {
            CasterMount::Auto if casters <= 1 => CasterMount::Compound,
            CasterMount::Auto => CasterMount::Body,
            m => m,
        }
    }
}

/// Engine settings. The step is the reference's `trajectory.dt_s`. A field a scenario leaves
/// out takes its value from [`EngineSettings::default`], the one place the defaults are written.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EngineSettings {
    /// The physics engine: `rapier` or `mujoco` (default `rapier`; `mujoco` needs a build with
    /// `--features mujoco`, docs/mujoco.md). The rapier-only keys below are ignored by MuJoCo.
    pub backend: Backend,
    /// Solver substeps per step (rapier's `num_solver_iterations`; default 4, 1..=100; keep
    /// dt / iterations ≤ 0.25 ms: 2 substeps of 2 passes hold the closed forms but let the
    /// paper robot at 20 m/s lose a wheel, docs/engine-formulation.md).
    pub solver_iterations: usize,
    /// Iterations of the biased (position-correcting) solver pass in each substep (rapier's
    /// `num_internal_pgs_iterations`; default 1), 1..=100.
    pub pgs_iterations: usize,
    /// Unbiased stabilization passes after each substep's integration (rapier's
    /// `num_internal_stabilization_iterations`; default 1), 0..=100. At 0 the static loads
    /// read 79 % off.
    pub stabilization_iterations: usize,
    /// How the joints are formulated: `impulse` or `multibody` (default `impulse`).
    pub joints: JointFormulation,
    /// Contact friction model: `coulomb` or `simplified` (default `coulomb`).
    pub friction_model: FrictionFormulation,
    /// How each caster's ball is carried: `body`, `compound` or `auto` (default `auto`).
    pub casters: CasterMount,
    /// Continuous collision detection (true: rapier's `max_ccd_substeps` = 1; false: 0, off).
    /// Default false: balls rolling on a 0.5 m slab at a few m/s never tunnel, and CCD cost 9 %
    /// of the step.
    pub ccd: bool,
    /// Drive mode (default `open_loop`).
    pub drive: DriveMode,
    /// PI proportional gain on wheel speed, N m per rad/s, the same for both wheels and modes
    /// (default: unset, derived from `pi_bandwidth_hz` and `pi_damping_ratio` for each mode of
    /// the wheels' speeds as kp = 2 ζ ω_b J, ω_b = 2π `pi_bandwidth_hz`, with J the inertia the
    /// mode sees at one wheel: J_v = m r² / 2 + Iw forward, J_ω = I_z r² / (2 l²) + Iw in yaw,
    /// I_z about the axle midpoint; held at Iw / dt). Finite, in [0, 1000]. The bundled 10 kg robot
    /// gets kp 0.106 / 0.077 (common / differential; was 0.05), the 111 kg
    /// `urdf/gallery/heavy_rear_com.urdf` 1.92 / 1.22. `summary.json`'s `engine.pi_gains`
    /// gives the gains a run used.
    pub pi_kp_nm_per_radps: Option<f64>,
    /// PI integral gain on wheel angle, N m per rad, the same for both wheels and modes
    /// (default: unset, ki = ω_b² J per mode as for `pi_kp_nm_per_radps`; the bundled robot
    /// gets 0.47 / 0.34, was 0.5; the heavy gallery robot 8.6 / 5.5). Finite, in [0, 1000].
    pub pi_ki_nm_per_rad: Option<f64>,
    /// Bandwidth of the wheel-speed PI's derived gains, Hz (default 1; in (0, 50]).
    pub pi_bandwidth_hz: f64,
    /// Damping ratio of the wheel-speed PI's derived gains (default 0.7; in (0, 10]).
    pub pi_damping_ratio: f64,
    /// Damping of the velocity-mode joint motors, N m per rad/s (default 50): the law
    /// torque = c (target − speed), backward Euler (the speed at the step's end). MuJoCo applies
    /// it exactly (its `discrete` integrator). rapier's force-based motor reaches it only with a
    /// lag: each substep h = dt / `solver_iterations` moves the motor's impulse by about the
    /// wheel's inertia Iw times the speed error (its one solver pass sees the wheel on its joint,
    /// not the robot behind the contact), so the torque follows the law with a time constant of
    /// about h² c / Iw: 10 ms at 4 substeps of the paper robot at dt = 1 ms (first-step torque
    /// on `straight_velocity` 0.021 N m against the law's 0.10 to 0.13 N m, whatever c), 0.16 ms
    /// at 32. A velocity-mode scenario keeps h² c / Iw below dt / 4 (`solver_iterations` ≥
    /// √(4 dt c / Iw), 26 for the paper robot). In (0, 10000].
    pub motor_damping_nms_per_rad: f64,
    /// Natural frequency of the contact constraints, Hz (default 200; rapier's 60 lets the
    /// wheels sink about 0.1 mm more and reads the static loads 0.1 % off). Measured here: the
    /// contact chatters when `contact_frequency_hz * dt_s` exceeds
    /// [`MAX_CONTACT_FREQUENCY_TIMES_DT`], so a scenario must keep the product at or below it. At
    /// least 10 Hz.
    pub contact_frequency_hz: f64,
    /// Rolling distance over which a wheel contact forgets the friction impulse it carried, m
    /// (default 0.01). rapier's warm start otherwise keeps an antisymmetric lateral pair between
    /// the two wheels for ever after a bend; see `engine/relax.rs`. At rest nothing is forgotten,
    /// so stiction is unchanged. In (0, 1000] m (1 km forgets nothing on any path cosim runs).
    pub friction_relaxation_length_m: f64,
    /// Time the robot stands still on the ground before t = 0, s, at most 60 (default 0.5).
    pub settle_s: f64,
    /// Use Im := Iw for the wheels on both sides (default true; rapier's friction direction
    /// under combined slip is off by 5–14° with an anisotropic wheel).
    pub isotropic_wheel_inertia: bool,
    /// A wheel, or every caster, off the ground for at least this long has lifted: the path TIPS
    /// (a result); the whole robot off the ground (no wheel or caster touching it) for longer is
    /// a health error, s (default 0.05; in (0, 10]).
    pub max_airborne_s: f64,
    /// A body faster than this is a health error, m/s (default 50; in (0, 1000]).
    pub max_speed_mps: f64,
    /// Stop the run (a result, not an error) once the axle midpoint is farther than this from
    /// the reference, m (default: never; in (0, 10000]).
    pub abort_divergence_m: Option<f64>,
    /// The largest turn of a wheel in one rapier step, rad, in [1e-4, 0.06]: a step in which a
    /// wheel would turn more is split into up to 128 rapier steps, each rebuilding the contacts
    /// (rapier's contact anchor turns off the floor past about √(2δ/r) per step, δ the settled
    /// sinkage; docs/engine-formulation.md). Default: half of √(2δ/r) of the settled robot (0.031
    /// rad on the bundled robot), and 0.01 rad up to `solver_iterations` rapier steps, which
    /// share the substeps out and cost none more (a recycled contact drifts the heading in
    /// proportion to the turn per step). MuJoCo ignores it.
    pub spin_turn_per_step_rad: Option<f64>,
    /// Grow each wheel's ball by half the sinkage it settles to, so that it rolls on the URDF's
    /// radius (default true; false: the ball has the URDF's radius and rolls on r − δ/2, its
    /// contact point creeping δ / 2r of the distance rolled, 0.10 % on the bundled robot).
    /// MuJoCo ignores it.
    pub settled_rolling_radius: bool,
}

impl Default for EngineSettings {
    fn default() -> Self {
        EngineSettings {
            backend: Backend::Rapier,
            solver_iterations: 4,
            pgs_iterations: 1,
            stabilization_iterations: 1,
            joints: JointFormulation::Impulse,
            friction_model: FrictionFormulation::Coulomb,
            casters: CasterMount::Auto,
            ccd: false,
            drive: DriveMode::default(),
            pi_kp_nm_per_radps: None,
            pi_ki_nm_per_rad: None,
            pi_bandwidth_hz: 1.0,
            pi_damping_ratio: 0.7,
            motor_damping_nms_per_rad: 50.0,
            contact_frequency_hz: 200.0,
            friction_relaxation_length_m: 0.01,
            settle_s: 0.5,
            isotropic_wheel_inertia: true,
            max_airborne_s: 0.05,
            max_speed_mps: 50.0,
            abort_divergence_m: None,
            spin_turn_per_step_rad: None,
            settled_rolling_radius: true,
        }
    }
}

impl EngineSettings {
    /// Checks the section against the bounds its field docs state (the one place they are
    /// checked; the time step's bound `MAX_CONTACT_FREQUENCY_TIMES_DT` needs the trajectory and
    /// is checked with it); the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        self.backend.built()?;
        crate::units::within("settle_s", self.settle_s, 0.0, MAX_SETTLE_S, "s")?;
        crate::units::within(
            "contact_frequency_hz",
            self.contact_frequency_hz,
            MIN_CONTACT_FREQUENCY_HZ,
            MAX_CONTACT_FREQUENCY_HZ,
            "Hz",
        )?;
        for (name, v, least) in [
            ("solver_iterations", self.solver_iterations, 1),
            ("pgs_iterations", self.pgs_iterations, 1),
            ("stabilization_iterations", self.stabilization_iterations, 0),
        ] {
            if !(least..=100).contains(&v) {
                return Err(FieldError::new(
                    name,
                    format!("must be {least}..=100, got {v}"),
                ));
            }
        }
        crate::units::within(
            "pi_bandwidth_hz",
            self.pi_bandwidth_hz,
            0.0,
            MAX_PI_BANDWIDTH_HZ,
            "Hz",
        )?;
        crate::units::within("pi_damping_ratio", self.pi_damping_ratio, 0.0, 10.0, "")?;
        let checks = [
            (
                "pi_kp_nm_per_radps",
                self.pi_kp_nm_per_radps.unwrap_or(0.0),
                true,
            ),
            (
                "pi_ki_nm_per_rad",
                self.pi_ki_nm_per_rad.unwrap_or(0.0),
                true,
            ),
            ("pi_bandwidth_hz", self.pi_bandwidth_hz, false),
            ("pi_damping_ratio", self.pi_damping_ratio, false),
            (
                "motor_damping_nms_per_rad",
                self.motor_damping_nms_per_rad,
                false,
            ),
            ("contact_frequency_hz", self.contact_frequency_hz, false),
            ("settle_s", self.settle_s, true),
            ("max_airborne_s", self.max_airborne_s, false),
            ("max_speed_mps", self.max_speed_mps, false),
        ];
        if let Some(v) = self.abort_divergence_m
            && !(v.is_finite() && v > 0.0)
        {
            return Err(FieldError::new(
                "abort_divergence_m",
                format!("must be a finite number > 0, got {v}"),
            ));
        }
        if let Some(v) = self.spin_turn_per_step_rad {
            crate::units::within(
                "spin_turn_per_step_rad",
                v,
                1e-4,
                RESOLVED_SPIN_PER_STEP_RAD,
                "rad",
            )?;
        }
        let l = self.friction_relaxation_length_m;
        if l.is_nan() || l <= 0.0 {
            return Err(FieldError::new(
                "friction_relaxation_length_m",
                format!("must be > 0, got {l}"),
            ));
        }
        // The upper bounds their docs state (the lower ones below): a number past one switches
        // its check off or drives the engine out of what it resolves.
        for (name, v, hi, unit) in [
            (
                "pi_kp_nm_per_radps",
                self.pi_kp_nm_per_radps.unwrap_or(0.0),
                MAX_PI_GAIN,
                "N m per rad/s",
            ),
            (
                "pi_ki_nm_per_rad",
                self.pi_ki_nm_per_rad.unwrap_or(0.0),
                MAX_PI_GAIN,
                "N m per rad",
            ),
            (
                "motor_damping_nms_per_rad",
                self.motor_damping_nms_per_rad,
                MAX_MOTOR_DAMPING_NMS_PER_RAD,
                "N m per rad/s",
            ),
            (
                "friction_relaxation_length_m",
                l,
                MAX_FRICTION_RELAXATION_LENGTH_M,
                "m",
            ),
            ("max_airborne_s", self.max_airborne_s, MAX_AIRBORNE_S, "s"),
            (
                "max_speed_mps",
                self.max_speed_mps,
                MAX_HEALTH_SPEED_MPS,
                "m/s",
            ),
            (
                "abort_divergence_m",
                self.abort_divergence_m.unwrap_or(0.0),
                MAX_ABORT_DIVERGENCE_M,
                "m",
            ),
        ] {
            if v > hi {
                return Err(FieldError::new(
                    name,
                    format!(
                        "must be at most {} {unit}, got {}",
                        crate::units::fmt_num(hi),
                        crate::units::fmt_num(v)
                    ),
                ));
            }
        }
        for (name, v, zero_ok) in checks {
            let ok = v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0));
            if !ok {
                let bound = if zero_ok { ">= 0" } else { "> 0" };
                return Err(FieldError::new(
                    name,
                    format!("must be a finite number {bound}, got {v}"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{MAX_SPLIT_STEPS, SplitRule, split_plan, split_steps, split_with_hysteresis};

    #[test]
    fn a_step_is_split_only_while_a_wheel_turns_more_than_the_bound_in_it() {
        assert_eq!(split_steps(0.0, 1e-3, 0.04), 1);
        assert_eq!(split_steps(40.0, 1e-3, 0.04), 1);
        assert_eq!(split_steps(40.1, 1e-3, 0.04), 2);
        assert_eq!(split_steps(-900.0, 1e-3, 0.04), 23);
        assert_eq!(split_steps(1e7, 1e-3, 0.04), MAX_SPLIT_STEPS);
        assert_eq!(split_steps(f64::NAN, 1e-3, 0.04), 1);
    }

    #[test]
    fn the_drift_split_shares_the_substeps_and_the_contact_split_goes_beyond() {
        let rule = SplitRule {
            resolve_rad: 0.03,
            drift: Some((0.01, 4)),
        };
        // 5 rad/s turns 0.005 rad a step: whole; 21 rad/s: 3 for the drift; 100 rad/s: 4 (the
        // drift's cap), then the contact's 0.03 rad: 1000 rad/s, 34.
        assert_eq!(rule.needed(5.0, 1e-3), 1);
        assert_eq!(rule.needed(21.0, 1e-3), 3);
        assert_eq!(rule.needed(100.0, 1e-3), 4);
        assert_eq!(rule.needed(1000.0, 1e-3), 34);
        // Up to the substep count the substeps are shared out (k rounded up to a divisor).
        assert_eq!(split_plan(1, 4), (1, 4));
        assert_eq!(split_plan(2, 4), (2, 2));
        assert_eq!(split_plan(3, 4), (4, 1));
        assert_eq!(split_plan(34, 4), (34, 1));
        // Hysteresis: down only once the fewer steps turn less than 0.8 of the bound.
        assert_eq!(split_with_hysteresis(9.5, 1e-3, &rule, 1), 1);
        assert_eq!(split_with_hysteresis(10.5, 1e-3, &rule, 1), 2);
        assert_eq!(split_with_hysteresis(9.5, 1e-3, &rule, 2), 2);
        assert_eq!(split_with_hysteresis(7.9, 1e-3, &rule, 2), 1);
    }
}
