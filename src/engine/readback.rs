//! Read-back: what the contacts did in the last step, the robot's state, the consistency report
//! after settling, and the health checks.

use nalgebra::Vector3;
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;
use rapier3d_f64::utils::OrthonormalBasis;

use super::build::Sim;
use super::convert::{from_mat, to_na};
use super::physics::ReadBack;
use super::types::{ChassisReading, Consistency, EngineStep, WheelReading};
use crate::error::{Error, Result};

impl ReadBack for Sim {
    /// The engine's robot as built and settled: mass, CoM, yaw inertia, contact radius, static
    /// loads, contact μ, axle height, and what it substitutes for the URDF.
    fn consistency(&self) -> Consistency {
        let ch = &self.world.bodies[self.handles.chassis];
        let world_from_robot = *ch.position();
        let robot_from_world = world_from_robot.inverse();
        let bodies: Vec<RigidBodyHandle> = [
            self.handles.chassis,
            self.handles.wheels[0],
            self.handles.wheels[1],
        ]
        .into_iter()
        .chain(self.handles.casters.iter().copied())
        .collect();
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut yaw_about_p = 0.0;
        for h in bodies {
            let b = &self.world.bodies[h];
            let m = b.mass();
            let com = to_na(robot_from_world.transform_point(b.mass_properties().world_com));
            let local = &b.mass_properties().local_mprops;
            let r_local = from_mat(&local.reconstruct_inertia_matrix());
            let rel = robot_from_world * *b.position();
            let r = from_mat(&rapier3d_f64::math::Matrix::from_quat(rel.rotation));
            let i_about_com = r * r_local * r.transpose();
            yaw_about_p += i_about_com[(2, 2)] + m * (com.x * com.x + com.y * com.y);
            mass += m;
            moment += com * m;
        }
        let com = moment / mass;
        let (nl, _, mu_l) = self.contact(self.handles.wheel_colliders[0]);
        let (nr, _, mu_r) = self.contact(self.handles.wheel_colliders[1]);
        let caster_loads = self.caster_loads();
        let nc: f64 = caster_loads.iter().sum();
        let mu_c = self
            .handles
            .caster_colliders
            .iter()
            .map(|h| self.contact(*h).2)
            .fold(f64::NAN, f64::max);
        Consistency {
            mass_kg: mass,
            com_m: [com.x, com.y, com.z],
            yaw_inertia_about_axle_kgm2: yaw_about_p,
            wheel_radius_m: self.world.colliders[self.handles.wheel_colliders[0]]
                .shape()
                .as_ball()
                .map_or(f64::NAN, |b| b.radius),
            static_normal_n: [nl, nr, nc],
            caster_static_normal_n: caster_loads,
            contact_mu: [mu_l, mu_r],
            caster_contact_mu: mu_c,
            axle_height_m: ch.translation().z,
            substitutions: vec![
                {
                    let ball_m = self.world.colliders[self.handles.wheel_colliders[0]]
                        .shape()
                        .as_ball()
                        .map_or(f64::NAN, |b| b.radius);
                    let grown_m = ball_m - self.wheel_radius_m;
                    if grown_m > 0.0 {
                        format!(
                            "wheel collision: a ball (one contact point, like the analytic point contact) instead of the URDF's cylinder, of radius {ball_m:.6} m: the URDF's {:.4} m plus {:.4} mm, half the sinkage of its settled contact, so that it rolls on the URDF's radius (engine.settled_rolling_radius)",
                            self.wheel_radius_m,
                            1e3 * grown_m
                        )
                    } else {
                        format!(
                            "wheel collision: a ball of radius {:.4} m (one contact point, like the analytic point contact) instead of the URDF's cylinder",
                            self.wheel_radius_m
                        )
                    }
                },
                "chassis: no collider (only the wheels and the casters touch the ground)".into(),
                format!(
                    "contact memory: the solver's warm-start impulses decay as exp(-s / {} m) with the distance s the wheels roll (rapier keeps them in full, which locks an antisymmetric lateral pair between the wheels after a bend)",
                    self.relaxation_length_m
                ),
            ]
            .into_iter()
            .chain(self.caster_words.iter().cloned())
            .collect(),
        }
    }

    /// Angular velocity of each wheel about the axle relative to the chassis, rad/s.
    fn wheel_speeds(&self) -> [f64; 2] {
        let ch = &self.world.bodies[self.handles.chassis];
        let axle = *ch.rotation() * Vector::Y;
        self.handles
            .wheels
            .map(|h| (self.world.bodies[h].angvel() - ch.angvel()).dot(axle))
    }

    /// Absolute angular velocity of each wheel about the axle, rad/s.
    fn wheel_spins(&self) -> [f64; 2] {
        let axle = *self.world.bodies[self.handles.chassis].rotation() * Vector::Y;
        self.handles
            .wheels
            .map(|h| self.world.bodies[h].angvel().dot(axle))
    }

    /// An error at `t_s` if the chassis or a wheel has a non-finite pose or velocity, or moves
    /// faster than `max_speed` (m/s).
    fn health(&self, t_s: f64, max_speed: f64) -> Result<()> {
        for h in [
            self.handles.chassis,
            self.handles.wheels[0],
            self.handles.wheels[1],
        ] {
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

    /// The state after the last step at time `t_s`, its heading unwrapped near `theta_prev_rad`;
    /// the torques are left at zero for the caller, who knows what drove the wheels.
    fn read(&self, t_s: f64, theta_prev_rad: f64) -> EngineStep {
        let ch = &self.world.bodies[self.handles.chassis];
        let rot = *ch.rotation();
        let robot_m = ch.translation();
        let (yaw, pitch, roll) = rot.to_euler(rapier3d_f64::glamx::EulerRot::ZYX);
        let theta = crate::series::unwrap_near(theta_prev_rad, yaw);
        let heading = Vector::new(yaw.cos(), yaw.sin(), 0.0);
        let lateral = Vector::new(-yaw.sin(), yaw.cos(), 0.0);
        let robot_velocity_mps = ch.velocity_at_point(robot_m);
        let wheel_speed = self.wheel_speeds();
        let wheels = [0, 1].map(|i| {
            let (n, f, _) = self.contact(self.handles.wheel_colliders[i]);
            let w = &self.world.bodies[self.handles.wheels[i]];
            let contact = w.translation() - Vector::Z * self.wheel_radius_m;
            let vc = w.velocity_at_point(contact);
            WheelReading {
                normal_n: n,
                friction_n: [f.dot(heading), f.dot(lateral)],
                contact_velocity_mps: [vc.dot(heading), vc.dot(lateral)],
                center_forward_mps: w.linvel().dot(heading),
                wheel_speed_radps: wheel_speed[i],
            }
        });
        let chassis = ChassisReading {
            t_s,
            position_m: [robot_m.x, robot_m.y],
            axle_height_m: robot_m.z,
            theta_rad: theta,
            roll_pitch_rad: [roll, pitch],
            v_mps: robot_velocity_mps.dot(heading),
            v_lateral_mps: robot_velocity_mps.dot(lateral),
            omega_radps: ch.angvel().z,
        };
        EngineStep::from_readings(
            chassis,
            wheels,
            self.caster_load_sum_n(),
            &self.law,
            self.wheel_radius_m,
        )
    }

    fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }
}

impl Sim {
    /// The faster wheel's rolling speed: its centre's speed or its rim speed about the axle
    /// (`spins_radps`, the wheels' [`ReadBack::wheel_spins`]), m/s.
    pub(super) fn rolling_speed_mps(&self, spins_radps: [f64; 2]) -> f64 {
        self.handles
            .wheels
            .iter()
            .zip(spins_radps)
            .map(|(h, w)| {
                let v = self.world.bodies[*h].linvel().length();
                v.max((w * self.wheel_radius_m).abs())
            })
            .fold(0.0, f64::max)
    }

    /// (normal force, friction force vector on the collider `a`'s body, effective μ), averaged
    /// over the last step.
    ///
    /// rapier keeps, per contact point, the step's total impulses (`impulse`, `tangent_impulse`,
    /// summed over the solver's substeps). The tangent part is in the constraint's basis, which
    /// rapier derives from the manifold normal alone (`tangent_basis`), so the world friction
    /// vector is rebuilt from it exactly. The last substep's world vector
    /// (`warmstart_tangent_world`) is not a substitute: on a fast-spinning wheel the contact's
    /// body-fixed anchor turns off the floor within the step, the last substeps carry no impulse,
    /// and a direction read from them reads zero friction while the friction still acts
    /// (docs/engine-formulation.md, "The friction read-back").
    ///
    /// A step split into several rapier steps ([`Sim::step`]) reads the average over them.
    fn contact(&self, a: ColliderHandle) -> (f64, Vector, f64) {
        if let Some(split) = &self.split_contacts {
            let at = self.support_colliders().position(|c| c == a);
            if let Some(reading) = at.and_then(|i| split.get(i)) {
                return *reading;
            }
        }
        self.contact_over(a, self.dt_s)
    }

    /// The last rapier step's contact forces on the collider `a` (see [`Sim::contact`]), that
    /// step being `h_s` long.
    pub(super) fn contact_over(&self, a: ColliderHandle, h_s: f64) -> (f64, Vector, f64) {
        match self.world.contact_pair(a, self.handles.ground) {
            Some(pair) => pair_forces(pair, a, h_s),
            None => (0.0, Vector::ZERO, f64::NAN),
        }
    }

    /// The normal load of each caster, N, in order.
    fn caster_normals_n(&self) -> impl Iterator<Item = f64> + '_ {
        self.handles
            .caster_colliders
            .iter()
            .map(|h| self.contact(*h).0)
    }

    /// Normal load of each caster, N.
    fn caster_loads(&self) -> Vec<f64> {
        self.caster_normals_n().collect()
    }

    /// Sum of the casters' normal loads, N (without a vector: this runs every step).
    fn caster_load_sum_n(&self) -> f64 {
        self.caster_normals_n().sum()
    }
}

/// The friction basis rapier's contact solver uses for a manifold of world normal `normal`
/// (`contact_constraint::compute_tangent_contact_directions`): the force direction is `-normal`,
/// its first tangent `OrthonormalBasis::orthonormal_vector`, the second their cross product.
fn tangent_basis(normal: Vector) -> [Vector; 2] {
    let dir = -normal;
    let t1 = dir.orthonormal_vector();
    [t1, dir.cross(t1)]
}

/// [`Sim::contact`]'s reading of one contact pair: (normal force, friction force vector on the
/// collider `a`'s body, μ) averaged over a step of `dt_s`.
fn pair_forces(pair: &ContactPair, a: ColliderHandle, dt_s: f64) -> (f64, Vector, f64) {
    // Impulses are stored as applied to the pair's first collider.
    let sign = if pair.collider1 == a { 1.0 } else { -1.0 };
    let mut normal = 0.0;
    let mut friction = Vector::ZERO;
    let mut mu = f64::NAN;
    for m in pair.solver_manifolds() {
        mu = m.data.friction;
        let [t1, t2] = tangent_basis(m.data.normal);
        for p in &m.points {
            normal += p.data.impulse;
            friction += t1 * p.data.tangent_impulse.x + t2 * p.data.tangent_impulse.y;
        }
    }
    (normal / dt_s, friction * (sign / dt_s), mu)
}

#[cfg(test)]
mod tests {
    use rapier3d_f64::math::Vector;
    use rapier3d_f64::prelude::*;

    use super::{pair_forces, tangent_basis};
    use crate::engine::StartState;
    use crate::engine::build::Sim;
    use crate::engine::build::{GROUND_HALF_EXTENT_M, gripping, ground, physics_world};
    use crate::engine::control::Actuation;
    use crate::engine::physics::{Drive, ReadBack};
    use crate::engine::settings::EngineSettings;
    use crate::friction::PAPER_MU_C as MU;
    use crate::model::GRAVITY_MPS2;
    use crate::trajectory::DEFAULT_DT_S as DT;

    /// A 5 kg ball (rotation locked, so it cannot roll) stands on the ground and is pushed at
    /// half its friction limit in a direction off both axes. Statics: the friction read back is
    /// the push reversed and the normal the weight; and the tangent basis rebuilt from the
    /// manifold normal is the one the solver used (it maps each point's last-substep impulse onto
    /// rapier's own world vector of it).
    #[test]
    fn the_friction_read_back_is_the_push_reversed_in_the_solvers_own_basis() {
        let (m, dir) = (5.0, Vector::new(0.6, 0.8, 0.0));
        let push = dir * (0.5 * MU * m * GRAVITY_MPS2);
        let mut world = physics_world(&EngineSettings::default(), DT);
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, 0.05))
                .lock_rotations()
                .can_sleep(false)
                .additional_mass(m),
        );
        let ball = world.insert_collider(
            gripping(ColliderBuilder::ball(0.05).density(0.0), MU),
            Some(body),
        );
        let floor = world.insert_collider(ground(GROUND_HALF_EXTENT_M, MU), None);
        for _ in 0..400 {
            let b = &mut world.bodies[body];
            b.reset_forces(true);
            b.add_force(push, true);
            world.step();
        }
        let pair = world
            .contact_pair(ball, floor)
            .expect("the ball touches the floor");
        let (normal_n, friction_n, mu) = pair_forces(pair, ball, DT);
        assert_eq!(mu, MU);
        assert!(
            (normal_n / (m * GRAVITY_MPS2) - 1.0).abs() < 1e-3,
            "normal {normal_n} N"
        );
        let residual = (friction_n + push).length();
        assert!(
            residual < 1e-3 * push.length(),
            "friction {friction_n:?} N against push {push:?} N"
        );
        let mut checked = 0;
        for mf in pair.solver_manifolds() {
            let [t1, t2] = tangent_basis(mf.data.normal);
            for p in &mf.points {
                let w = p.data.warmstart_tangent_impulse;
                let rebuilt = t1 * w.x + t2 * w.y;
                let stored = p.data.warmstart_tangent_world;
                assert!(stored.length() > 0.0, "the last substep carried friction");
                assert!(
                    (rebuilt - stored).length() < 1e-12 * stored.length(),
                    "{rebuilt:?} vs {stored:?}"
                );
                checked += 1;
            }
        }
        assert!(checked > 0);
    }

    /// The bundled robot's world at rest after settling, and the robot's mass, kg.
    fn settled_bundled_robot() -> (Sim, f64) {
        let robot = crate::model::load_robot(
            std::path::Path::new("urdf/ddmr.urdf"),
            &crate::model::JointNames::default(),
        )
        .unwrap()
        .with_isotropic_wheels();
        let settings = EngineSettings::default();
        let mut sim = Sim::new(&robot, MU.into(), &settings, DT, &StartState::default());
        sim.settle(settings.settle_s);
        (sim, robot.params().mass_kg)
    }

    /// Newton along the path, past the wheel spin rapier resolves (where a run stops, so this
    /// drives the world itself): 0.66 N m on each wheel for 1.9 s at dt = 1 ms takes the robot to
    /// about 5 m/s, the wheels to about 100 rad/s. The wheels' friction read back, integrated
    /// over each 0.1 s, is the robot's momentum change (the casters are frictionless) to 1 %
    /// all the way, also above 4.6 m/s, where the last substep carries no impulse and the
    /// read-back built on its direction read zero.
    #[test]
    fn the_friction_read_back_is_the_momentum_change_at_any_wheel_spin() {
        let (mut sim, mass_kg) = settled_bundled_robot();
        let window = (0.1 / DT).round() as usize;
        let (mut v0, mut impulse, mut top_mps) = (0.0, 0.0, 0.0);
        for k in 1..=(1.9 / DT).round() as usize {
            sim.actuate(&Actuation::Torque {
                tau_nm: [0.66; 2],
                tau_pi_nm: [0.0; 2],
            });
            sim.step();
            let step = sim.read(k as f64 * DT, 0.0);
            impulse += (step.friction_longitudinal_n[0] + step.friction_longitudinal_n[1]) * DT;
            if k % window == 0 {
                let momentum = mass_kg * (step.v_mps - v0);
                if k > window {
                    assert!(
                        (impulse / momentum - 1.0).abs() < 0.01,
                        "at {:.2} m/s: friction impulse {impulse} N s, momentum change {momentum} N s",
                        step.v_mps
                    );
                }
                (v0, impulse, top_mps) = (step.v_mps, 0.0, step.v_mps);
            }
        }
        assert!(top_mps > 4.8, "top speed {top_mps} m/s");
    }

    /// Newton at every step, in both horizontal directions: the robot pulled into a turn by
    /// unequal torques that swap sides every 0.2 s (each swap turns the friction within a step).
    /// The robot's momentum change over a step (every body's mass times its centre's velocity)
    /// is the wheels' friction impulse read back (the casters are frictionless), to 1e-9 of the
    /// weight's impulse per step (measured: 7e-14). The old read-back (the last substep's
    /// direction) missed it by 9e-3 of the weight, at the swaps.
    #[test]
    fn the_friction_read_back_is_each_steps_momentum_change() {
        let (mut sim, mass_kg) = settled_bundled_robot();
        let weight_impulse_ns = mass_kg * GRAVITY_MPS2 * DT;
        let momentum = |sim: &Sim| {
            sim.world
                .bodies
                .iter()
                .map(|(_, b)| b.linvel() * b.mass())
                .fold(Vector::ZERO, |a, b| a + b)
        };
        let mut worst = 0.0f64;
        for k in 1..=(1.0 / DT).round() as usize {
            let swap = (k / 200) % 2 == 1;
            let tau_nm = if swap { [0.1, 0.4] } else { [0.4, 0.1] };
            let before = momentum(&sim);
            sim.actuate(&Actuation::Torque {
                tau_nm,
                tau_pi_nm: [0.0; 2],
            });
            sim.step();
            let step = sim.read(k as f64 * DT, 0.0);
            let yaw = step.theta_rad;
            let (heading, lateral) = (
                Vector::new(yaw.cos(), yaw.sin(), 0.0),
                Vector::new(-yaw.sin(), yaw.cos(), 0.0),
            );
            let impulse = (0..2)
                .map(|w| {
                    (heading * step.friction_longitudinal_n[w]
                        + lateral * step.friction_lateral_n[w])
                        * DT
                })
                .fold(Vector::ZERO, |a, b| a + b);
            let change = momentum(&sim) - before;
            let miss = ((change - impulse) * Vector::new(1.0, 1.0, 0.0)).length();
            worst = worst.max(miss / weight_impulse_ns);
        }
        crate::text::errln!("worst momentum miss per step: {worst:e} of the weight's impulse");
        assert!(
            worst < 1e-9,
            "worst momentum miss {worst:e} of the weight's impulse per step"
        );
    }
}
