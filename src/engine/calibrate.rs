//! Calibration worlds (built for the unit tests only): experiments on the robot's contact model (the same physics, ground and
//! friction as the robot's world, see [`super::build`]) with a closed-form answer.

use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

use super::build::{GROUND_HALF_EXTENT_M, gripping, ground, physics_world};
use super::drive::settle_steps;
use super::settings::EngineSettings;

/// How long the box stands on the ground before it is pushed, s.
const BOX_SETTLE_S: f64 = 0.2;

/// A calibration experiment of the contact model: a box of `mass_kg` (0.2 m cube, rotation
/// locked) on the ground with friction `mu`, in a world with the robot's physics
/// (`settings`, `dt_s`), stood for [`BOX_SETTLE_S`] and then pushed horizontally with `force_n` for
/// `duration_s`. Returns its final speed, m/s.
///
/// The robot's warm-start relaxation (`engine/relax.rs`) is a law of rolling wheels and is not
/// applied: the box keeps rapier's own warm start.
pub(super) fn push_box(
    mass_kg: f64,
    mu: f64,
    force_n: f64,
    duration_s: f64,
    settings: &EngineSettings,
    dt_s: f64,
) -> f64 {
    let mut world = physics_world(settings, dt_s);
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.1))
            .lock_rotations()
            .can_sleep(false)
            .additional_mass(mass_kg),
    );
    world.insert_collider(
        gripping(ColliderBuilder::cuboid(0.1, 0.1, 0.1).density(0.0), mu),
        Some(body),
    );
    world.insert_collider(ground(GROUND_HALF_EXTENT_M, mu), None);
    for _ in 0..settle_steps(BOX_SETTLE_S, dt_s) {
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
    use crate::friction::PAPER_MU_C as MU;
    use crate::model::GRAVITY_MPS2;
    use crate::trajectory::DEFAULT_DT_S as DT;

    #[test]
    fn a_box_sticks_below_mu_m_g_and_slides_above_with_coulomb_acceleration() {
        let s = EngineSettings::default();
        let (m, g) = (10.0, GRAVITY_MPS2);
        let stuck = push_box(m, MU, 0.99 * MU * m * g, 1.0, &s, DT);
        assert!(stuck.abs() < 1e-3, "box moved at 0.99 mu m g: {stuck} m/s");
        let f = 1.2 * MU * m * g;
        let v = push_box(m, MU, f, 1.0, &s, DT);
        let expected = (f - MU * m * g) / m * 1.0;
        crate::text::errln!(
            "box at 0.99 mu m g: {stuck:e} m/s; at 1.2 mu m g: {v} m/s (Coulomb {expected})"
        );
        assert!(
            (v / expected - 1.0).abs() < 0.02,
            "sliding box speed {v}, Coulomb {expected}"
        );
    }
}
