//! The rapier world of one robot on flat ground.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::*;
use serde::Serialize;

use super::convert::{from_mat, mat, to_na, vec};
use super::settings::{DriveMode, EngineSettings};
use crate::error::{Error, Result};
use crate::model::{GRAVITY_MPS2, Robot};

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
    /// One per command.
    pub steps: Vec<EngineStep>,
    /// The engine's robot, read after settling.
    pub consistency: Consistency,
    /// Wall time of the stepping loop, s.
    pub wall_s: f64,
    /// Time at which the run was stopped because the robot left the path by more than
    /// `engine.abort_divergence_m`, s (`None`: it ran to the end).
    pub stopped_at_s: Option<f64>,
}

struct Handles {
    chassis: RigidBodyHandle,
    wheels: [RigidBodyHandle; 2],
    joints: [ImpulseJointHandle; 2],
    wheel_colliders: [ColliderHandle; 2],
    casters: Vec<RigidBodyHandle>,
    caster_colliders: Vec<ColliderHandle>,
    ground: ColliderHandle,
}

/// Half extent of the ground in x and y, m (grown to fit a longer path).
const GROUND_HALF_EXTENT_M: f64 = 1.0e3;

struct Sim {
    world: PhysicsWorld,
    h: Handles,
    /// One substitution statement per caster.
    caster_words: Vec<String>,
    mu: f64,
    wheel_radius_m: f64,
    dt_s: f64,
    relaxation_length_m: f64,
}

fn yaw_rotation(theta: f64) -> Rotation {
    Rotation::from_rotation_z(theta)
}

impl Sim {
    fn new(
        robot: &Robot,
        mu: f64,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
    ) -> Sim {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY_MPS2);
        let ip = &mut world.integration_parameters;
        ip.dt = dt_s;
        ip.num_solver_iterations = settings.solver_iterations;
        ip.friction_model = FrictionModel::Coulomb;
        ip.static_contact_softness.natural_frequency = settings.contact_frequency_hz;
        // Body–body contacts (none on this robot: only wheels and casters touch, and only the
        // ground) at half the frequency, rapier's own ratio of the two defaults.
        ip.contact_softness.natural_frequency = 0.5 * settings.contact_frequency_hz;

        let r = robot.left.radius_m;
        let rot = yaw_rotation(start.theta_rad);
        let p_world = Vector::new(start.x_m, start.y_m, r - robot.left.center_m.z);
        let world_from_p = Pose::from_parts(p_world, rot);
        let dyn_body = |pose: Pose, com: &Vector3<f64>, mass: f64, inertia: &Matrix3<f64>| {
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    vec(com),
                    mass,
                    mat(inertia),
                ))
                .can_sleep(false)
                .allow_fast_rotation(true)
        };
        let parts = robot.caster_stand_ins();
        let c = robot.chassis.without(&parts);
        let chassis =
            world.insert_body(dyn_body(world_from_p, &c.com_m, c.mass_kg, &c.inertia_kgm2));
        let mut casters = Vec::new();
        let mut caster_colliders = Vec::new();
        for (caster, part) in robot.casters.iter().zip(&parts) {
            let pose = Pose::from_parts(world_from_p.transform_point(vec(&caster.center_m)), rot);
            let body = world.insert_body(dyn_body(
                pose,
                &Vector3::zeros(),
                part.mass_kg,
                &part.inertia_kgm2,
            ));
            caster_colliders.push(
                world.insert_collider(
                    ColliderBuilder::ball(caster.radius_m)
                        .density(0.0)
                        .friction(0.0)
                        .friction_combine_rule(CoefficientCombineRule::Min),
                    Some(body),
                ),
            );
            let joint = FixedJointBuilder::new()
                .local_anchor1(vec(&caster.center_m))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            world.insert_impulse_joint(chassis, body, joint);
            casters.push(body);
        }
        let mut wheels = Vec::new();
        let mut wheel_colliders = Vec::new();
        let mut joints = Vec::new();
        for w in [&robot.left, &robot.right] {
            let pose = Pose::from_parts(world_from_p.transform_point(vec(&w.center_m)), rot);
            let local_com = w.part.com_m - w.center_m;
            let body = world.insert_body(dyn_body(
                pose,
                &local_com,
                w.part.mass_kg,
                &w.part.inertia_kgm2,
            ));
            let col = world.insert_collider(
                ColliderBuilder::ball(w.radius_m)
                    .density(0.0)
                    .friction(mu)
                    .friction_combine_rule(CoefficientCombineRule::Average),
                Some(body),
            );
            let mut joint = RevoluteJointBuilder::new(Vector::Y)
                .local_anchor1(vec(&w.center_m))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            if settings.drive == DriveMode::Velocity {
                joint = joint
                    .motor_model(MotorModel::ForceBased)
                    .motor_velocity(0.0, settings.motor_damping_nms_per_rad);
            }
            joints.push(world.insert_impulse_joint(chassis, body, joint));
            wheels.push(body);
            wheel_colliders.push(col);
        }
        let ground = world.insert_collider(
            ColliderBuilder::cuboid(GROUND_HALF_EXTENT_M, GROUND_HALF_EXTENT_M, 0.5)
                .translation(Vector::new(0.0, 0.0, -0.5))
                .friction(mu)
                .friction_combine_rule(CoefficientCombineRule::Average),
            None,
        );
        let caster_words = robot
            .casters
            .iter()
            .zip(&parts)
            .map(|(c, part)| {
                let p = c.contact_m();
                format!(
                    "caster '{}' ({}): a frictionless ball of radius {:.4} m touching the ground at its lowest point ({:.4}, {:.4}) m, on its own body of {:.4} kg (a wheel's mass, taken out of the chassis) fixed to the chassis, so that every support has the same contact stiffness (a free caster carries no lateral force)",
                    c.joint, c.geometry, c.radius_m, p.x, p.y, part.mass_kg
                )
            })
            .collect();
        Sim {
            world,
            caster_words,
            h: Handles {
                chassis,
                wheels: [wheels[0], wheels[1]],
                joints: [joints[0], joints[1]],
                wheel_colliders: [wheel_colliders[0], wheel_colliders[1]],
                casters,
                caster_colliders,
                ground,
            },
            mu,
            wheel_radius_m: r,
            dt_s,
            relaxation_length_m: settings.friction_relaxation_length_m,
        }
    }

    /// The faster wheel's rolling speed: its centre's speed or its rim speed about the axle,
    /// m/s.
    fn rolling_speed_mps(&self) -> f64 {
        let spins = self.wheel_spins();
        self.h
            .wheels
            .iter()
            .zip(spins)
            .map(|(h, w)| {
                let v = self.world.bodies[*h].linvel().length();
                v.max((w * self.wheel_radius_m).abs())
            })
            .fold(0.0, f64::max)
    }

    /// Stands the robot on the ground for `settle_s` with no torque (at least one step, so that
    /// the contacts exist to be read).
    fn settle(&mut self, settle_s: f64) {
        let n = (settle_s.max(self.dt_s) / self.dt_s).round() as usize;
        for _ in 0..n {
            self.apply_torques([0.0; 2]);
            self.step();
        }
    }

    /// One step, with the warm start relaxed over the distance the wheels roll in it.
    fn step(&mut self) {
        let c = super::relax::warmstart_coefficient(
            self.rolling_speed_mps(),
            self.dt_s,
            self.world.integration_parameters.num_solver_iterations,
            self.relaxation_length_m,
        );
        self.world.integration_parameters.warmstart_coefficient = c;
        self.world.step();
    }

    /// Grows the ground to cover ±`half_extent_m` in x and y: a path reaching past the default
    /// ±1 km drove off its edge (a wheel "off the ground" at the end of a 1 km path).
    fn fit_ground(&mut self, half_extent_m: f64) {
        if half_extent_m > GROUND_HALF_EXTENT_M {
            self.world.colliders[self.h.ground].set_shape(SharedShape::cuboid(
                half_extent_m,
                half_extent_m,
                0.5,
            ));
        }
    }

    fn set_twist(&mut self, v: f64, omega: f64) {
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

    fn apply_torques(&mut self, tau: [f64; 2]) {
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

    /// (normal force, friction force vector on the collider `a`'s body, effective μ), averaged
    /// over the last step.
    ///
    /// rapier keeps, per contact point, the step's total impulses (`impulse`, `tangent_impulse`,
    /// summed over the solver's substeps, in the constraint's tangent basis) and the last
    /// substep's friction impulse as a world vector (`warmstart_tangent_world`). The friction
    /// force is the world direction of the last substep scaled to the step's total magnitude.
    fn contact(&self, a: ColliderHandle) -> (f64, Vector, f64) {
        let Some(pair) = self.world.contact_pair(a, self.h.ground) else {
            return (0.0, Vector::ZERO, f64::NAN);
        };
        // Impulses are stored as applied to the pair's first collider.
        let sign = if pair.collider1 == a { 1.0 } else { -1.0 };
        let mut normal = 0.0;
        let mut friction = Vector::ZERO;
        let mut mu = f64::NAN;
        for m in pair.solver_manifolds() {
            mu = m.data.friction;
            for p in &m.points {
                normal += p.data.impulse;
                let last = p.data.warmstart_tangent_impulse.norm();
                if last > 0.0 {
                    friction +=
                        p.data.warmstart_tangent_world * (p.data.tangent_impulse.norm() / last);
                }
            }
        }
        (normal / self.dt_s, friction * (sign / self.dt_s), mu)
    }

    fn set_motor_targets(&mut self, speeds: [f64; 2], damping: f64) {
        for (h, v) in self.h.joints.iter().zip(speeds) {
            if let Some(j) = self.world.impulse_joints.get_mut(*h, true) {
                j.data.set_motor_velocity(JointAxis::AngX, v, damping);
            }
        }
    }

    /// Absolute angular velocity of each wheel about the axle, rad/s.
    fn wheel_spins(&self) -> [f64; 2] {
        let axle = *self.world.bodies[self.h.chassis].rotation() * Vector::Y;
        self.h
            .wheels
            .map(|h| self.world.bodies[h].angvel().dot(axle))
    }

    fn wheel_speeds(&self) -> [f64; 2] {
        let ch = &self.world.bodies[self.h.chassis];
        let axle = *ch.rotation() * Vector::Y;
        self.h
            .wheels
            .map(|h| (self.world.bodies[h].angvel() - ch.angvel()).dot(axle))
    }

    fn read(
        &self,
        t_s: f64,
        tau: [f64; 2],
        tau_pi: [f64; 2],
        theta_prev: Option<f64>,
    ) -> EngineStep {
        let ch = &self.world.bodies[self.h.chassis];
        let rot = *ch.rotation();
        let p = ch.translation();
        let (yaw, pitch, roll) = rot.to_euler(rapier3d_f64::glamx::EulerRot::ZYX);
        let theta = theta_prev.map_or(yaw, |prev| crate::series::unwrap_near(prev, yaw));
        let heading = Vector::new(yaw.cos(), yaw.sin(), 0.0);
        let lateral = Vector::new(-yaw.sin(), yaw.cos(), 0.0);
        let vp = ch.velocity_at_point(p);
        let wheel_speed = self.wheel_speeds();
        let mut normal = [0.0; 3];
        let mut f_long = [0.0; 2];
        let mut f_lat = [0.0; 2];
        let mut s_long = [0.0; 2];
        let mut s_lat = [0.0; 2];
        let mut s_speed = [0.0; 2];
        let mut s_ratio = [0.0; 2];
        let mut eta = [0.0; 2];
        for i in 0..2 {
            let (n, f, _) = self.contact(self.h.wheel_colliders[i]);
            normal[i] = n;
            f_long[i] = f.dot(heading);
            f_lat[i] = f.dot(lateral);
            eta[i] = if n > 0.0 {
                f_long[i].hypot(f_lat[i]) / (self.mu * n)
            } else {
                0.0
            };
            let w = &self.world.bodies[self.h.wheels[i]];
            let c = w.translation();
            let contact = c - Vector::Z * self.wheel_radius_m;
            let vc = w.velocity_at_point(contact);
            s_long[i] = vc.dot(heading);
            s_lat[i] = vc.dot(lateral);
            s_speed[i] = s_long[i].hypot(s_lat[i]);
            let vx = w.linvel().dot(heading);
            let rw = self.wheel_radius_m * wheel_speed[i];
            s_ratio[i] = (rw - vx) / rw.abs().max(vx.abs()).max(1e-3);
        }
        normal[2] = self.caster_load_sum_n();
        EngineStep {
            t_s,
            position_m: [p.x, p.y],
            axle_height_m: p.z,
            theta_rad: theta,
            roll_pitch_rad: [roll, pitch],
            v_mps: vp.dot(heading),
            v_lateral_mps: vp.dot(lateral),
            omega_radps: ch.angvel().z,
            wheel_speed_radps: wheel_speed,
            tau_applied_nm: tau,
            tau_pi_nm: tau_pi,
            normal_n: normal,
            friction_longitudinal_n: f_long,
            friction_lateral_n: f_lat,
            slip_longitudinal_mps: s_long,
            slip_lateral_mps: s_lat,
            slip_speed_mps: s_speed,
            slip_ratio: s_ratio,
            eta,
        }
    }

    fn consistency(&self) -> Consistency {
        let ch = &self.world.bodies[self.h.chassis];
        let world_from_p = *ch.position();
        let p_from_world = world_from_p.inverse();
        let bodies: Vec<RigidBodyHandle> = [self.h.chassis, self.h.wheels[0], self.h.wheels[1]]
            .into_iter()
            .chain(self.h.casters.iter().copied())
            .collect();
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut yaw_about_p = 0.0;
        for h in bodies {
            let b = &self.world.bodies[h];
            let m = b.mass();
            let com = to_na(p_from_world.transform_point(b.mass_properties().world_com));
            let local = &b.mass_properties().local_mprops;
            let r_local = from_mat(&local.reconstruct_inertia_matrix());
            let rel = p_from_world * *b.position();
            let r = from_mat(&rapier3d_f64::math::Matrix::from_quat(rel.rotation));
            let i_about_com = r * r_local * r.transpose();
            yaw_about_p += i_about_com[(2, 2)] + m * (com.x * com.x + com.y * com.y);
            mass += m;
            moment += com * m;
        }
        let com = moment / mass;
        let (nl, _, mu_l) = self.contact(self.h.wheel_colliders[0]);
        let (nr, _, mu_r) = self.contact(self.h.wheel_colliders[1]);
        let caster_loads = self.caster_loads();
        let nc: f64 = caster_loads.iter().sum();
        let mu_c = self
            .h
            .caster_colliders
            .iter()
            .map(|h| self.contact(*h).2)
            .fold(f64::NAN, f64::max);
        Consistency {
            mass_kg: mass,
            com_m: [com.x, com.y, com.z],
            yaw_inertia_about_axle_kgm2: yaw_about_p,
            wheel_radius_m: self.world.colliders[self.h.wheel_colliders[0]]
                .shape()
                .as_ball()
                .map_or(f64::NAN, |b| b.radius),
            static_normal_n: [nl, nr, nc],
            caster_static_normal_n: caster_loads,
            contact_mu: [mu_l, mu_r],
            caster_contact_mu: mu_c,
            axle_height_m: ch.translation().z,
            substitutions: vec![
                format!(
                    "wheel collision: a ball of radius {:.4} m (one contact point, like the analytic point contact) instead of the URDF's cylinder",
                    self.wheel_radius_m
                ),
                "chassis: no collider (only the wheels and the casters touch the ground)".into(),
                format!(
                    "contact memory: the solver's warm-start impulses decay as exp(-s / {} m) with the distance s the wheels roll (rapier keeps them in full, which locks an antisymmetric lateral pair between the wheels after a bend)",
                    self.relaxation_length_m
                ),
            ]
            .into_iter()
            .chain(self.caster_substitutions())
            .collect(),
        }
    }

    /// Normal load of each caster, N.
    fn caster_loads(&self) -> Vec<f64> {
        self.h
            .caster_colliders
            .iter()
            .map(|h| self.contact(*h).0)
            .collect()
    }

    /// Sum of the casters' normal loads, N (as `caster_loads().iter().sum()`, without the
    /// vector: this runs every step).
    fn caster_load_sum_n(&self) -> f64 {
        self.h
            .caster_colliders
            .iter()
            .map(|h| self.contact(*h).0)
            .sum()
    }

    fn caster_substitutions(&self) -> Vec<String> {
        self.caster_words.clone()
    }

    fn health(&self, t_s: f64, max_speed: f64) -> Result<()> {
        for h in [self.h.chassis, self.h.wheels[0], self.h.wheels[1]] {
            let b = &self.world.bodies[h];
            let finite =
                b.translation().is_finite() && b.linvel().is_finite() && b.angvel().is_finite();
            if !finite {
                return Err(Error::EngineHealth {
                    message: "a body's pose or velocity became NaN or infinite".into(),
                    time_s: t_s,
                });
            }
            if b.linvel().length() > max_speed {
                return Err(Error::EngineHealth {
                    message: format!(
                        "a body moves at {:.2} m/s, above engine.max_speed_mps = {max_speed}",
                        b.linvel().length()
                    ),
                    time_s: t_s,
                });
            }
        }
        Ok(())
    }
}

/// Builds the world, lets the robot settle for `settings.settle_s`, and reports the engine's
/// robot against what the model says.
pub fn settle_report(robot: &Robot, mu: f64, settings: &EngineSettings, dt_s: f64) -> Consistency {
    let mut sim = Sim::new(robot, mu, settings, dt_s, &StartState::default());
    sim.settle(settings.settle_s);
    sim.consistency()
}

/// Settles the robot at `start`, gives it the start twist, then steps once per command;
/// `progress(step, total)` is called every 1000 steps.
///
/// Fails with [`Error::EngineHealth`] on a NaN, a runaway velocity, or a wheel out of contact
/// for longer than `settings.max_airborne_s`.
pub fn run(
    robot: &Robot,
    mu: f64,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    commands: &[DriveCommand],
    mut progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let mut sim = Sim::new(robot, mu, settings, dt_s, start);
    let reach_m = commands
        .iter()
        .flat_map(|c| c.reference_position_m)
        .chain([start.x_m, start.y_m])
        .fold(0.0f64, |m, v| m.max(v.abs()));
    sim.fit_ground(reach_m + 100.0);
    sim.settle(settings.settle_s);
    let consistency = sim.consistency();
    if start.v_mps != 0.0 || start.omega_radps != 0.0 {
        sim.set_twist(start.v_mps, start.omega_radps);
    }
    let clock = std::time::Instant::now();
    let mut steps = Vec::with_capacity(commands.len());
    let mut integral = [0.0f64; 2];
    let mut airborne_s = [0.0f64; 2];
    let mut theta_prev = Some(start.theta_rad);
    let mut stopped_at_s = None;
    let wheel_iw = [
        robot.left.axial_inertia_kgm2(),
        robot.right.axial_inertia_kgm2(),
    ];
    // What the last step's readout already holds of the state the next step starts from (the
    // state does not change in between): read once, not again.
    let mut speeds_now: Option<[f64; 2]> = None;
    let mut spins_now: Option<[f64; 2]> = None;
    for (k, cmd) in commands.iter().enumerate() {
        let tau_pi = if settings.drive == DriveMode::FeedforwardPi {
            let speeds = speeds_now.unwrap_or_else(|| sim.wheel_speeds());
            pi_torque_nm(settings, cmd, speeds, &mut integral, dt_s)
        } else {
            [0.0; 2]
        };
        let tau = [cmd.tau_ff_nm[0] + tau_pi[0], cmd.tau_ff_nm[1] + tau_pi[1]];
        let velocity_mode = settings.drive == DriveMode::Velocity;
        // Only velocity mode needs the spins (for the motor torque read-back).
        let spins_before = if velocity_mode {
            spins_now.unwrap_or_else(|| sim.wheel_spins())
        } else {
            [0.0; 2]
        };
        if velocity_mode {
            sim.set_motor_targets(
                cmd.wheel_speed_ref_radps,
                settings.motor_damping_nms_per_rad,
            );
            sim.apply_torques([0.0; 2]);
        } else {
            sim.apply_torques(tau);
        }
        sim.step();
        let t = cmd.t_s;
        sim.health(t, settings.max_speed_mps)?;
        let mut step = sim.read(t, tau, tau_pi, theta_prev);
        if velocity_mode {
            let spins = sim.wheel_spins();
            let spin_change = [spins[0] - spins_before[0], spins[1] - spins_before[1]];
            motor_torque_readback(
                &mut step,
                cmd,
                wheel_iw,
                spin_change,
                sim.wheel_radius_m,
                dt_s,
            );
            spins_now = Some(spins);
        }
        speeds_now = Some(step.wheel_speed_radps);
        theta_prev = Some(step.theta_rad);
        count_airborne(&mut airborne_s, &step, dt_s, settings.max_airborne_s)?;
        let off_path = (step.position_m[0] - cmd.reference_position_m[0])
            .hypot(step.position_m[1] - cmd.reference_position_m[1]);
        steps.push(step);
        if k % 1000 == 0 {
            progress(k, commands.len());
        }
        if settings
            .abort_divergence_m
            .is_some_and(|limit| off_path > limit)
        {
            stopped_at_s = Some(t);
            break;
        }
    }
    Ok(EngineRun {
        steps,
        consistency,
        wall_s: clock.elapsed().as_secs_f64(),
        stopped_at_s,
    })
}

/// The wheel-speed PI's torques, N m, with its integral advanced by one step.
fn pi_torque_nm(
    settings: &EngineSettings,
    cmd: &DriveCommand,
    speeds_radps: [f64; 2],
    integral: &mut [f64; 2],
    dt_s: f64,
) -> [f64; 2] {
    let mut tau_pi = [0.0; 2];
    for i in 0..2 {
        let err = cmd.wheel_speed_ref_radps[i] - speeds_radps[i];
        integral[i] += err * dt_s;
        tau_pi[i] = settings.pi_kp_nm_per_radps * err + settings.pi_ki_nm_per_rad * integral[i];
    }
    tau_pi
}

/// Velocity mode: the motor torque, from the wheel's own balance about its axle (isotropic
/// wheel, so no gyroscopic term; the revolute joint carries no torque about its axis):
/// tau = Iw dw/dt + r F_longitudinal, with `spin_change_radps` the step's change of each
/// wheel's spin.
fn motor_torque_readback(
    step: &mut EngineStep,
    cmd: &DriveCommand,
    wheel_iw_kgm2: [f64; 2],
    spin_change_radps: [f64; 2],
    wheel_radius_m: f64,
    dt_s: f64,
) {
    for i in 0..2 {
        let tau = wheel_iw_kgm2[i] * spin_change_radps[i] / dt_s
            + wheel_radius_m * step.friction_longitudinal_n[i];
        step.tau_applied_nm[i] = tau;
        step.tau_pi_nm[i] = tau - cmd.tau_ff_nm[i];
    }
}

/// Advances each wheel's time off the ground; an error once one exceeds `max_airborne_s`.
fn count_airborne(
    airborne_s: &mut [f64; 2],
    step: &EngineStep,
    dt_s: f64,
    max_airborne_s: f64,
) -> Result<()> {
    for (i, (air_s, name)) in airborne_s
        .iter_mut()
        .zip(crate::model::WHEEL_NAMES)
        .enumerate()
    {
        *air_s = if step.normal_n[i] > 0.0 {
            0.0
        } else {
            *air_s + dt_s
        };
        if *air_s > max_airborne_s {
            return Err(Error::EngineHealth {
                message: format!(
                    "the {name} wheel has been off the ground for {:.3} s (engine.max_airborne_s = {max_airborne_s})",
                    *air_s,
                ),
                time_s: step.t_s,
            });
        }
    }
    Ok(())
}

/// A calibration experiment of the contact model: a box of `mass_kg` (0.2 m cube, rotation
/// locked) on the ground with friction `mu`, pushed horizontally with `force_n` for
/// `duration_s`. Returns its final speed, m/s.
pub fn push_box(
    mass_kg: f64,
    mu: f64,
    force_n: f64,
    duration_s: f64,
    settings: &EngineSettings,
    dt_s: f64,
) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -GRAVITY_MPS2);
    world.integration_parameters.dt = dt_s;
    world.integration_parameters.num_solver_iterations = settings.solver_iterations;
    world.integration_parameters.friction_model = FrictionModel::Coulomb;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.1))
            .lock_rotations()
            .can_sleep(false)
            .additional_mass(mass_kg),
    );
    world.insert_collider(
        ColliderBuilder::cuboid(0.1, 0.1, 0.1)
            .density(0.0)
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Average),
        Some(body),
    );
    world.insert_collider(
        ColliderBuilder::cuboid(10.0, 10.0, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Average),
        None,
    );
    for _ in 0..(0.2 / dt_s) as usize {
        world.step();
    }
    for _ in 0..(duration_s / dt_s).round() as usize {
        let b = &mut world.bodies[body];
        b.reset_forces(true);
        b.add_force(Vector::new(force_n, 0.0, 0.0), true);
        world.step();
    }
    world.bodies[body].linvel().x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{JointNames, load_robot};

    /// How far the chassis moves in 5 s on a slope of `slope_deg` whose downhill direction is
    /// along the axle (the robot parked across the slope), wheels held by their motors at zero
    /// speed, after 0.5 s of settling; m.
    fn creep_across_slope_m(slope_deg: f64, relaxation_length_m: f64) -> f64 {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        let robot = load_robot(&urdf, &JointNames::default())
            .unwrap()
            .with_isotropic_wheels();
        let settings = EngineSettings {
            drive: DriveMode::Velocity,
            friction_relaxation_length_m: relaxation_length_m,
            ..EngineSettings::default()
        };
        let mut sim = Sim::new(&robot, 0.355, &settings, 0.001, &StartState::default());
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
    fn the_warm_start_is_kept_at_rest_and_forgotten_over_the_relaxation_length() {
        use super::super::relax::warmstart_coefficient;
        assert_eq!(warmstart_coefficient(0.0, 0.001, 4, 0.01), 1.0);
        // Rolling L at any speed and step forgets by 1/e in total.
        let (v, dt, n) = (0.7, 0.001, 4);
        let steps = 0.01 / (v * dt);
        let left = warmstart_coefficient(v, dt, n, 0.01).powf(steps * n as f64);
        assert!((left - (-1.0f64).exp()).abs() < 1e-12, "{left}");
        assert_eq!(warmstart_coefficient(1.0, 0.001, 4, f64::INFINITY), 1.0);
    }
}
