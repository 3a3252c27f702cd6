//! Actuation and stepping: the start twist, the wheel torques and motor targets, and the step
//! with its warm start relaxed over the distance the wheels roll.

use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

use super::build::{GROUND_HALF_EXTENT_M, GROUND_HALF_THICKNESS_M, JointHandle, Sim};
use super::control::Actuation;
use super::physics::{Drive, ReadBack};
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

impl Drive for Sim {
    /// Grows the ground to cover ±`half_extent_m` in x and y: a path reaching past the default
    /// ±1 km drove off its edge (a wheel "off the ground" at the end of a 1 km path).
    fn fit_ground(&mut self, half_extent_m: f64) {
        if half_extent_m > GROUND_HALF_EXTENT_M {
            self.world.colliders[self.handles.ground].set_shape(SharedShape::cuboid(
                half_extent_m,
                half_extent_m,
                GROUND_HALF_THICKNESS_M,
            ));
        }
    }

    /// Stands the robot on the ground for `settle_s` with no torque (see [`settle_steps`]).
    fn settle(&mut self, settle_s: f64) {
        self.apply_torques([0.0; 2]);
        for _ in 0..settle_steps(settle_s, self.dt_s) {
            self.step();
        }
    }

    /// One step of `dt_s`, with the warm start relaxed over the distance the wheels roll in it.
    ///
    /// rapier builds a wheel's contact once per rapier step, its anchor fixed on the ball; a wheel
    /// that turns more than about 0.08 rad in one step has turned the anchor off the floor before
    /// the step ends, and its rim slides where the closed form holds it
    /// (docs/engine-formulation.md, "The wheel spin rapier resolves"). So a step in which the
    /// faster wheel would turn more than the split rule allows ([`SplitRule`](super::settings::SplitRule):
    /// half its contact's arc, and 0.01 rad while the split costs no substep more) is taken as
    /// `k` rapier steps of
    /// `dt_s / k`, each rebuilding the contacts, with the same torques or motor targets; the
    /// step's contact forces are then the average over them ([`Sim::split_contacts`]). A
    /// wheel rolling slowly costs nothing more.
    ///
    /// The wheels' spins are projected on the axle once for the step's first rapier step (the
    /// split's decision and its warm start read the same state).
    fn step(&mut self) {
        let spins_radps = self.wheel_spins();
        let spin_radps = spins_radps.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        let k = super::settings::split_with_hysteresis(
            spin_radps,
            self.dt_s,
            &self.split_rule,
            self.split,
        );
        self.split = k;
        let (k, substeps) = super::settings::split_plan(k, self.solver_iterations);
        self.world.integration_parameters.num_solver_iterations = substeps;
        let h_s = self.dt_s / k as f64;
        if k == 1 {
            self.split_contacts = None;
            self.rapier_step(h_s, spins_radps);
            return;
        }
        self.world.integration_parameters.dt = h_s;
        let mut sums = vec![(0.0, Vector::ZERO, f64::NAN); self.support_colliders().count()];
        for split_step in 0..k {
            let spins_radps = if split_step == 0 {
                spins_radps
            } else {
                self.wheel_spins()
            };
            self.rapier_step(h_s, spins_radps);
            for (sum, c) in sums.iter_mut().zip(self.support_colliders()) {
                let (n, f, mu) = self.contact_over(c, h_s);
                *sum = (sum.0 + n / k as f64, sum.1 + f / k as f64, mu);
            }
        }
        self.world.integration_parameters.dt = self.dt_s;
        self.world.integration_parameters.num_solver_iterations = self.solver_iterations;
        self.split_contacts = Some(sums);
    }

    /// Gives the whole robot the forward speed `v` (m/s) along its heading and the yaw rate
    /// `omega` (rad/s), each wheel rolling without slip.
    fn set_twist(&mut self, v: f64, omega: f64) {
        let chassis = &self.world.bodies[self.handles.chassis];
        let rot = *chassis.rotation();
        let robot_m = chassis.translation();
        let heading = rot * Vector::X;
        let axle = rot * Vector::Y;
        let ang = Vector::new(0.0, 0.0, omega);
        self.world.bodies[self.handles.chassis].set_linvel(heading * v, true);
        self.world.bodies[self.handles.chassis].set_angvel(ang, true);
        for h in &self.handles.casters {
            let b = &mut self.world.bodies[*h];
            let c = b.translation();
            b.set_linvel(heading * v + ang.cross(c - robot_m), true);
            b.set_angvel(ang, true);
        }
        for h in self.handles.wheels {
            let b = &mut self.world.bodies[h];
            let c = b.translation();
            let vel = heading * v + ang.cross(c - robot_m);
            let spin = vel.dot(heading) / self.wheel_radius_m;
            b.set_linvel(vel, true);
            b.set_angvel(ang + axle * spin, true);
        }
    }

    /// Gives the wheels what the controller asks for the next step.
    fn actuate(&mut self, actuation: &Actuation) {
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

    fn resolved_wheel_spin_radps(&self) -> f64 {
        self.resolved_spin_radps
    }

    fn physics_steps(&self) -> u64 {
        self.rapier_steps
    }
}

impl Sim {
    /// One rapier step of `h_s` (the world's `dt` already set to it) from the wheels' spins
    /// `spins_radps` (their state before it).
    fn rapier_step(&mut self, h_s: f64, spins_radps: [f64; 2]) {
        let c = super::relax::warmstart_coefficient(
            self.rolling_speed_mps(spins_radps),
            h_s,
            self.world.integration_parameters.num_solver_iterations,
            self.relaxation_length_m,
        );
        self.world.integration_parameters.warmstart_coefficient = c;
        self.world.step();
        self.rapier_steps += 1;
    }
    /// Applies `tau` (left, right), N m, to the wheels about the axle and its reaction to the
    /// chassis, in place of any torque applied before.
    pub(super) fn apply_torques(&mut self, tau: [f64; 2]) {
        let axle = *self.world.bodies[self.handles.chassis].rotation() * Vector::Y;
        self.world.bodies[self.handles.chassis].reset_torques(true);
        let mut reaction = Vector::ZERO;
        for (i, h) in self.handles.wheels.iter().enumerate() {
            let b = &mut self.world.bodies[*h];
            b.reset_torques(true);
            b.add_torque(axle * tau[i], true);
            reaction -= axle * tau[i];
        }
        self.world.bodies[self.handles.chassis].add_torque(reaction, true);
    }

    /// The joint data of the wheel joint `h`, in either formulation.
    fn joint_data_mut(&mut self, h: JointHandle) -> Option<&mut GenericJoint> {
        match h {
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
        }
    }

    /// Bounds each wheel joint's motor torque by `max_torque_nm` (N m; an infinite bound leaves
    /// the motor as it is).
    fn set_motor_max_torques(&mut self, max_torque_nm: [f64; 2]) {
        let joints = self.handles.joints;
        for (h, max) in joints.into_iter().zip(max_torque_nm) {
            if max.is_infinite() {
                continue;
            }
            let joint = self.joint_data_mut(h);
            if let Some(j) = joint {
                j.set_motor_max_force(JointAxis::AngX, max);
            }
        }
    }

    /// Sets the wheel joints' motors to track `speeds` (rad/s, relative to the chassis) with
    /// `damping` (N m per rad/s).
    pub(super) fn set_motor_targets(&mut self, speeds: [f64; 2], damping: f64) {
        let joints = self.handles.joints;
        for (h, v) in joints.into_iter().zip(speeds) {
            let joint = self.joint_data_mut(h);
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
/// unit tests and `cosim bench --formulations`).
pub(crate) fn slope_creep_m(robot: &Robot, settings: &EngineSettings, slope_deg: f64) -> f64 {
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
            start = sim.world.bodies[sim.handles.chassis].translation();
        }
        sim.set_motor_targets([0.0; 2], settings.motor_damping_nms_per_rad);
        sim.apply_torques([0.0; 2]);
        sim.step();
    }
    (sim.world.bodies[sim.handles.chassis].translation() - start).length()
}

/// How rapier's contact holds a wheel spinning at `spin_radps` (a calibration of
/// [`Sim::step`]'s split: the unit tests of `calibrate` and the onset table of
/// docs/engine-formulation.md).
#[cfg(test)]
#[derive(Debug, Clone, Copy)]
pub(super) struct SpinProbe {
    /// Rolling: the robot coasting (no torque) at the speed at which its wheels roll at the spin;
    /// the larger wheel's contact-point speed over the speed, averaged over 10 steps after 10.
    pub(super) rolling_slip_fraction: f64,
    /// Sliding: the wheels spun up to the spin under the robot at rest (no torque); the smaller
    /// wheel's friction use |F| / (μ N) over steps 2 to 10 (1 when the contact holds the slide).
    pub(super) sliding_eta: f64,
    /// ... and the normal loads over the same steps against the settled ones (1: no hop).
    pub(super) sliding_normal_ratio: f64,
    /// ... the two wheels' mean normal load over the same steps, N.
    pub(super) sliding_wheel_normal_n: f64,
    /// ... and the robot's forward acceleration over them, m/s².
    pub(super) sliding_accel_mps2: f64,
    /// rapier steps per step over both runs.
    pub(super) rapier_steps_per_step: f64,
    /// The smaller wheel's settled sinkage, m.
    pub(super) sinkage_m: f64,
    /// The turn per rapier step the run splits at, rad.
    pub(super) turn_per_step_rad: f64,
}

/// [`SpinProbe`] of `robot` at `spin_radps` with `settings` and the step `dt_s`.
#[cfg(test)]
pub(super) fn spin_probe(
    robot: &Robot,
    settings: &EngineSettings,
    dt_s: f64,
    spin_radps: f64,
) -> SpinProbe {
    let settled = |settings: &EngineSettings| {
        let mut sim = Sim::new(
            robot,
            PAPER_MU_C.into(),
            settings,
            dt_s,
            &StartState::default(),
        );
        sim.settle(0.2);
        let loads = sim.consistency().static_normal_n;
        (sim, loads)
    };
    let (mut sim, _) = settled(settings);
    sim.set_twist(spin_radps * sim.wheel_radius_m, 0.0);
    let before = sim.rapier_steps;
    let mut rolling = 0.0;
    for k in 0..20 {
        sim.apply_torques([0.0; 2]);
        sim.step();
        let step = sim.read(k as f64 * dt_s, 0.0);
        if k >= 10 {
            let v = step.v_mps.abs().max(1e-9);
            rolling += step.slip_speed_mps[0].max(step.slip_speed_mps[1]) / v / 10.0;
        }
    }
    let rolled = sim.rapier_steps - before;
    let (mut sim, loads) = settled(settings);
    let axle = *sim.world.bodies[sim.handles.chassis].rotation() * Vector::Y;
    for h in sim.handles.wheels {
        sim.world.bodies[h].set_angvel(axle * spin_radps, true);
    }
    let before = sim.rapier_steps;
    let (mut eta, mut normal, mut wheel_n) = (0.0, 0.0, 0.0);
    let mut v_mps = [0.0; 2];
    for k in 0..10 {
        sim.apply_torques([0.0; 2]);
        sim.step();
        let step = sim.read(k as f64 * dt_s, 0.0);
        if k == 1 {
            v_mps[0] = step.v_mps;
        }
        if k >= 2 {
            eta += step.eta[0].min(step.eta[1]) / 8.0;
            normal += (step.normal_n[0] / loads[0]).min(step.normal_n[1] / loads[1]) / 8.0;
            wheel_n += 0.5 * (step.normal_n[0] + step.normal_n[1]) / 8.0;
        }
        v_mps[1] = step.v_mps;
    }
    SpinProbe {
        rolling_slip_fraction: rolling,
        sliding_eta: eta,
        sliding_normal_ratio: normal,
        sliding_wheel_normal_n: wheel_n,
        sliding_accel_mps2: (v_mps[1] - v_mps[0]) / (8.0 * dt_s),
        rapier_steps_per_step: (rolled + sim.rapier_steps - before) as f64 / 30.0,
        sinkage_m: sim.sinkage_m[0].min(sim.sinkage_m[1]),
        turn_per_step_rad: sim.split_rule.resolve_rad,
    }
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
            crate::text::errln!(
                "L = {length} m: creep at 10 deg {held:.3e} m, travel at 25 deg {slid:.3} m"
            );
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
        for h in sim.handles.wheels {
            let w = &sim.world.bodies[h];
            let contact = w.translation() - Vector::Z * sim.wheel_radius_m;
            let slip = w.velocity_at_point(contact).length();
            assert!(w.linvel().length() > 0.4, "{}", w.linvel().length());
            assert!(slip < 1e-3, "contact point moves at {slip} m/s");
        }
    }
}
