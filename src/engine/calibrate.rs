//! Calibration worlds (built for the unit tests only): experiments on the robot's contact model
//! (the same physics, ground and friction as the robot's world, see [`super::build`]) with a
//! closed-form answer; and, with [`super::drive`]'s spin probe, the slide of a spinning wheel
//! against its closed form and the onset table of docs/engine-formulation.md.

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
    use super::super::drive::spin_probe;
    use super::*;
    use crate::friction::PAPER_MU_C as MU;
    use crate::model::GRAVITY_MPS2;
    use crate::model::{JointNames, Robot, load_robot};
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

    /// A robot of the repository's `urdf/` (`ddmr.urdf`, `gallery/…`), its wheels isotropic.
    fn urdf_robot(file: &str) -> Robot {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("urdf")
            .join(file);
        load_robot(&path, &JointNames::default())
            .unwrap()
            .with_isotropic_wheels()
    }

    /// The robots of the spin tables: three wheel radii (47.5, 35 and 97.5 mm).
    fn spin_robots() -> Vec<(&'static str, Robot)> {
        vec![
            ("bundled (r 47.5 mm)", urdf_robot("ddmr.urdf")),
            (
                "kobuki-like (r 35 mm)",
                urdf_robot("gallery/verdict_kobuki_like.urdf"),
            ),
            (
                "pioneer-like (r 97.5 mm)",
                urdf_robot("gallery/verdict_pioneer_like.urdf"),
            ),
        ]
    }

    /// The onset table of docs/engine-formulation.md ("The wheel spin rapier resolves"): rolling
    /// slip and sliding friction use against the wheel spin, with the step taken whole and split.
    #[test]
    #[ignore = "a measurement: cargo test --lib spin_onset_table -- --ignored --nocapture"]
    fn spin_onset_table() {
        let spins = [50.0, 100.0, 200.0, 300.0, 500.0, 700.0, 1000.0];
        for (name, robot) in spin_robots() {
            for (how, turn, hz) in [
                ("whole, 200 Hz", Some(1e9), 200.0),
                ("split at ½√(2δ/r) (default), 200 Hz", None, 200.0),
                ("split 0.02 rad, 200 Hz", Some(0.02), 200.0),
                ("whole, 100 Hz", Some(1e9), 100.0),
                ("split at ½√(2δ/r), 100 Hz", None, 100.0),
            ] {
                let s = EngineSettings {
                    spin_turn_per_step_rad: turn,
                    contact_frequency_hz: hz,
                    ..EngineSettings::default()
                };
                let row: Vec<String> = spins
                    .iter()
                    .map(|w| {
                        let p = spin_probe(&robot, &s, DT, *w);
                        format!(
                            "{:.4} / {:.3} / {:.3} ({:.0})",
                            p.rolling_slip_fraction,
                            p.sliding_eta,
                            p.sliding_normal_ratio,
                            p.rapier_steps_per_step
                        )
                    })
                    .collect();
                let p = spin_probe(&robot, &s, DT, 0.0);
                crate::text::outln!(
                    "| {name}, δ {:.4} mm | {how}, {:.4} rad | {} |",
                    1e3 * p.sinkage_m,
                    p.turn_per_step_rad,
                    row.join(" | ")
                );
            }
        }
    }

    /// Tolerance of a sliding wheel's normal load against its closed form, relative.
    const SLIDING_LOAD_TOL: f64 = 0.02;

    /// Wheels spun up under a robot at rest, then left to the floor (no torque), slide: friction
    /// μN on each, forward. Closed form (one caster at x_k ahead of the axle, the CoM at x_g ahead
    /// of it and z above it; moments about the ground under the axle, with the wheels' spin-down
    /// I_w φ̈ = −r F/2 each): m a (z) = m g x_g − x_k N_c and m a = μ (m g − N_c), so
    /// N_c = m g (x_g − μ z) / (x_k − μ z), each wheel (m g − N_c) / 2, a = μ (m g − N_c) / m. At
    /// 200 and 1000 rad/s on three wheel radii, the engine (its steps split to turn a wheel less
    /// than half its contact's arc) holds the slide at μN and the load and acceleration to 2 %.
    #[test]
    fn a_sliding_wheel_is_held_at_mu_n_with_its_closed_form_load_at_any_spin() {
        let mut radii = Vec::new();
        for (name, robot) in spin_robots() {
            // The closed form is that of three supports.
            if robot.casters.len() != 1 {
                continue;
            }
            let p = robot.params();
            radii.push(p.wheel_radius_m);
            let caster = robot.casters[0].contact_m();
            let (m, g) = (p.mass_kg, p.gravity_mps2);
            let (x_g, z) = (p.com_m[0], p.com_m[2]);
            let n_c = m * g * (x_g - MU * z) / (caster.x - MU * z);
            let wheel_n = 0.5 * (m * g - n_c);
            let a = MU * (m * g - n_c) / m;
            for spin in [200.0, 1000.0] {
                let probe = spin_probe(&robot, &EngineSettings::default(), DT, spin);
                crate::text::errln!(
                    "{name} at {spin} rad/s: eta {:.4}, wheel load {:.3} N (closed form {wheel_n:.3}), a {:.4} m/s² ({a:.4})",
                    probe.sliding_eta,
                    probe.sliding_wheel_normal_n,
                    probe.sliding_accel_mps2
                );
                assert!(
                    probe.sliding_eta > 0.999,
                    "{name} at {spin}: η {}",
                    probe.sliding_eta
                );
                for (what, got, want) in [
                    ("wheel load", probe.sliding_wheel_normal_n, wheel_n),
                    ("acceleration", probe.sliding_accel_mps2, a),
                ] {
                    assert!(
                        (got / want - 1.0).abs() <= SLIDING_LOAD_TOL,
                        "{name} at {spin} rad/s: {what} {got} against the closed form {want}"
                    );
                }
                assert!(
                    probe.rolling_slip_fraction < 1e-3,
                    "{name}: rolling slip {}",
                    probe.rolling_slip_fraction
                );
            }
        }
        assert!(radii.len() >= 2, "two wheel radii at least: {radii:?}");
    }
}
