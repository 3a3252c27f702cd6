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
const RESOLVED_SPIN_PER_STEP_RAD: f64 = 0.06;

/// ... and up to this wheel spin per squared hertz of `contact_frequency_hz`, rad/s per Hz²: below
/// the default frequency the same slide starts at a spin that falls with the square of the
/// frequency (as the contact's sinkage grows), whatever the step: 33 rad/s at 60 Hz (dt = 0.5 and
/// 1 ms), 87–92 rad/s at 100 Hz (0.25, 0.5, 1 ms), about 0.009 rad/s per Hz².
const RESOLVED_SPIN_RADPS_PER_HZ2: f64 = 0.006;

/// The fastest wheel spin, relative to the chassis, that rapier's contact resolves at the step
/// `dt_s` and the contact frequency `contact_frequency_hz`, rad/s: both measured onsets with a
/// margin (docs/engine-formulation.md, "The wheel spin rapier resolves"). A run stops there.
pub(crate) fn resolved_wheel_spin_radps(dt_s: f64, contact_frequency_hz: f64) -> f64 {
    (RESOLVED_SPIN_PER_STEP_RAD / dt_s)
        .min(RESOLVED_SPIN_RADPS_PER_HZ2 * contact_frequency_hz * contact_frequency_hz)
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
    /// I_z about the axle midpoint; held at Iw / dt). Finite, ≥ 0. The bundled 10 kg robot
    /// gets kp 0.106 / 0.077 (common / differential; was 0.05), the 111 kg
    /// `urdf/gallery/heavy_rear_com.urdf` 1.92 / 1.22. `summary.json`'s `engine.pi_gains`
    /// gives the gains a run used.
    pub pi_kp_nm_per_radps: Option<f64>,
    /// PI integral gain on wheel angle, N m per rad, the same for both wheels and modes
    /// (default: unset, ki = ω_b² J per mode as for `pi_kp_nm_per_radps`; the bundled robot
    /// gets 0.47 / 0.34, was 0.5; the heavy gallery robot 8.6 / 5.5). Finite, ≥ 0.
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
    /// √(4 dt c / Iw), 26 for the paper robot).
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
    /// so stiction is unchanged.
    pub friction_relaxation_length_m: f64,
    /// Time the robot stands still on the ground before t = 0, s, at most 60 (default 0.5).
    pub settle_s: f64,
    /// Use Im := Iw for the wheels on both sides (default true; rapier's friction direction
    /// under combined slip is off by 5–14° with an anisotropic wheel).
    pub isotropic_wheel_inertia: bool,
    /// A wheel out of contact for longer than this is a health error, s (default 0.05).
    pub max_airborne_s: f64,
    /// A body faster than this is a health error, m/s (default 50).
    pub max_speed_mps: f64,
    /// Stop the run (a result, not an error) once the axle midpoint is farther than this from
    /// the reference, m (default: never).
    pub abort_divergence_m: Option<f64>,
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
        }
    }
}

impl EngineSettings {
    /// Checks the section against the bounds its field docs state (the one place they are
    /// checked; the time step's bound `MAX_CONTACT_FREQUENCY_TIMES_DT` needs the trajectory and
    /// is checked with it); the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        if self.backend == Backend::Mujoco && !cfg!(feature = "mujoco") {
            return Err(FieldError::new(
                "backend",
                "\"mujoco\" needs a cosim built with the MuJoCo backend: build with `--features mujoco` (after `eval \"$(scripts/install-mujoco.sh)\"`), or set backend = \"rapier\"",
            ));
        }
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
        let l = self.friction_relaxation_length_m;
        if l.is_nan() || l <= 0.0 {
            return Err(FieldError::new(
                "friction_relaxation_length_m",
                format!("must be > 0 (inf: never forget, rapier's own warm start), got {l}"),
            ));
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
    use super::resolved_wheel_spin_radps;

    #[test]
    fn the_resolved_wheel_spin_keeps_its_margin_under_both_measured_onsets() {
        // 200 Hz: per step, 0.06 rad against onsets at 0.074–0.084 rad per step.
        assert_eq!(resolved_wheel_spin_radps(1e-3, 200.0), 60.0);
        assert_eq!(resolved_wheel_spin_radps(0.5e-3, 200.0), 120.0);
        // 100 Hz: 60 rad/s against onsets at 87–94 rad/s, at every step; 60 Hz: 21.6 rad/s.
        assert!((resolved_wheel_spin_radps(0.25e-3, 100.0) - 60.0).abs() < 1e-9);
        assert!((resolved_wheel_spin_radps(1e-3, 60.0) - 21.6).abs() < 1e-9);
        // Measured onsets (dt s, Hz, rad/s) stay above the bound.
        for (dt, hz, onset) in [
            (1e-3, 200.0, 84.3),
            (0.5e-3, 200.0, 163.8),
            (0.25e-3, 200.0, 297.9),
            (1e-3, 100.0, 86.7),
            (0.5e-3, 100.0, 92.1),
            (0.25e-3, 100.0, 93.8),
            (1e-3, 60.0, 33.1),
            (0.5e-3, 60.0, 33.2),
            (1e-3, 150.0, 105.9),
            (0.5e-3, 150.0, 175.7),
        ] {
            let bound = resolved_wheel_spin_radps(dt, hz);
            assert!(
                onset > 1.2 * bound,
                "{dt} s, {hz} Hz: onset {onset} vs bound {bound}"
            );
        }
    }
}
