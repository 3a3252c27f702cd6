//! Calibration worlds: experiments on the contact model with a closed-form answer.

use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

use super::settings::EngineSettings;
use crate::model::GRAVITY_MPS2;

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
