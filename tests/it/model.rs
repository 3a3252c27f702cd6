//! The robot from its URDF, and friction identification.

use cosim::friction::LoadCellData;
use cosim::model::{JointNames, load_robot};

use crate::common::*;

#[test]
fn urdf_parameters_are_derived_not_copied() {
    let robot = load_robot(&urdf(), &JointNames::default()).unwrap();
    let p = robot.params();
    assert_close(p.mass_kg, 10.4, 1e-12, "total mass");
    assert_close(p.wheel_radius_m, 0.0475, 1e-15, "wheel radius");
    assert_close(p.half_track_m, 0.15, 1e-15, "half track");
    assert_close(p.wheel_axial_inertia_kgm2, 0.299e-3, 1e-15, "Iw");
    assert_close(p.wheel_diametral_inertia_kgm2, 0.153e-3, 1e-15, "Im");
    // Parallel axis by hand: frame Izz + m_f d_f^2 + 2 (Im + mw l^2).
    let yaw = 0.131 + 9.870 * 0.05f64.powi(2) + 2.0 * (0.153e-3 + 0.2650 * 0.15f64.powi(2));
    assert_close(
        p.yaw_inertia_about_axle_kgm2,
        yaw,
        1e-12,
        "yaw inertia about the axle midpoint",
    );
    assert_close(p.com_m[0], 9.870 * 0.05 / 10.4, 1e-12, "CoM x");
    assert_close(
        p.com_height_m,
        9.870 * 0.03 / 10.4 + 0.0475,
        1e-12,
        "CoM height",
    );
    robot.check_support().unwrap();
}

#[test]
fn inspect_prints_parameters_and_loads_that_sum_to_weight() {
    let o = cosim(&["inspect", urdf().to_str().unwrap()], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in [
        "10.40 kg",
        "0.0475 m",
        "0.150 m",
        "2.9900e-4",
        "1.5300e-4",
        "yaw inertia about axle",
        "sum 102.024 N = m g 102.024 N",
    ] {
        assert!(
            out.contains(needle),
            "inspect output lacks {needle:?}:\n{out}"
        );
    }
}

#[test]
fn friction_identification_reproduces_table_1() {
    let est = LoadCellData::load(&root().join("data/load_cell_table1.toml"))
        .unwrap()
        .estimate();
    let mus: Vec<f64> = est.cases.iter().map(|c| c.mu).collect();
    assert_close(mus[0], 3.557 / 10.4, 1e-12, "mu case 1");
    assert_close(mus[1], 4.080 / 11.4, 1e-12, "mu case 2");
    assert_close(mus[2], 4.525 / 12.4, 1e-12, "mu case 3");
    assert_close(est.mu_c, 0.355, 5e-4, "mu_c");
    let o = cosim(&["friction", "data/load_cell_table1.toml"], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in ["0.342", "0.358", "0.365", "mu_c = 0.355"] {
        assert!(
            out.contains(needle),
            "friction output lacks {needle}:\n{out}"
        );
    }
    let o = cosim(
        &["friction", "--json", "data/load_cell_table1.toml"],
        &root(),
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_close(v["mu_c"].as_f64().unwrap(), est.mu_c, 0.0, "json mu_c");
}

#[test]
fn inspect_of_a_scenario_includes_its_payload_and_the_engine_view() {
    let o = cosim(&["inspect", "scenarios/paper_payload_2kg.toml"], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in [
        "12.40 kg",
        "static load caster",
        "substitution: wheel collision: a ball",
        "contact mu",
    ] {
        assert!(
            out.contains(needle),
            "inspect output lacks {needle:?}:\n{out}"
        );
    }
}
