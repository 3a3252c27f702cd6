//! The plausibility report, through the binary: placeholder inertias flagged with the number
//! that gives them away and what they move, a huge wheel inertia named on its link, a placeholder
//! wheel mass and a CoM near the floor named by the creep gate, and none on the shipped robots.

use crate::common::*;
use crate::supports::{inspect_ok, run_ok, scenario, summary};
use crate::urdf_refusals::{inspect, ok, variant};

#[test]
fn a_huge_wheel_inertia_is_named_on_the_wheel_link_and_no_longer_refuses_the_chassis() {
    let dir = scratch("robot_physics_huge_wheel_inertia");
    let f = dir.join("huge_iw.urdf");
    let text = std::fs::read_to_string(gallery("front_rear_casters.urdf")).unwrap();
    let huge = text.replace(
        "ixx=\"1.975e-4\" ixy=\"0\" ixz=\"0\" iyy=\"3.75e-4\" iyz=\"0\" izz=\"1.975e-4\"",
        "ixx=\"4.6\" ixy=\"0\" ixz=\"0\" iyy=\"9\" iyz=\"0\" izz=\"4.6\"",
    );
    assert_ne!(huge, text);
    std::fs::write(&f, huge).unwrap();
    let (out, err) = inspect_ok(&f);
    for text in [&out, &err] {
        assert!(
            text.contains("link 'left_tyre'.inertial.inertia: the wheel's inertia about its axle Iw = 9.0000e0 kg m^2"),
            "{text}"
        );
        assert!(!text.contains("link 'base_link'.inertial.mass"), "{text}");
    }
}

#[test]
fn placeholder_inertias_are_flagged_with_the_number_that_gives_them_away_and_what_they_move() {
    let (out, err) = inspect_ok(&gallery("placeholder_inertia.urdf"));
    assert!(
        out.contains("plausibility (the URDF's mass numbers against its geometry)"),
        "{out}"
    );
    assert!(out.contains("total mass 4.700 kg"), "{out}");
    // 0.030 kg m^2 on 0.51 kg: k = 0.2425 m = 2.69 r.
    let wheel = "link 'left_hub'.inertial.inertia: the wheel's inertia about its axle Iw = 3.0000e-2 kg m^2 on 0.5100 kg gives a radius of gyration of 0.2425 m = 2.69 r (r = 0.0900 m)";
    let chassis =
        "link 'base_link'.inertial.inertia (the heaviest chassis link): the chassis's Izz";
    let dummy = "link 'left_sonar_mount'.inertial.mass: 0.200 kg (4.3 % of the robot's 4.700 kg) on a link with neither a visual nor a collision";
    for text in [&out, &err] {
        for needle in [
            wheel,
            chassis,
            dummy,
            "it moves the feed-forward torques, eta and the critical speed",
        ] {
            assert!(text.contains(needle), "{needle:?} not in {text}");
        }
    }
    // The effective mass the placeholder gives: m + 2 Iw / r^2 = 4.7 + 7.407 kg.
    assert!(
        out.contains("m + 2 Iw / r^2 = 12.107 kg (7.407 kg of it from both wheels' Iw"),
        "{out}"
    );
    let dir = scratch("robot_physics_placeholder");
    let f = scenario(
        &dir,
        "placeholder",
        &gallery("placeholder_inertia.urdf"),
        0.001,
    );
    run_ok(&f, &dir.join("out"));
    let s = summary(&dir.join("out"));
    let p = &s["plausibility"];
    assert_close(
        p["wheels"][0]["gyration_over_radius"].as_f64().unwrap(),
        (0.030_f64 / 0.51).sqrt() / 0.09,
        1e-9,
        "wheel k / r",
    );
    assert!(
        p["chassis"]["gyration_over_reach"].as_f64().unwrap() > 1.0,
        "{p}"
    );
    assert_eq!(
        p["mass_without_geometry"].as_array().unwrap().len(),
        2,
        "{p}"
    );
    assert_eq!(p["warnings"].as_array().unwrap().len(), 5, "{p}");
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(
        report.contains("## Plausibility of the URDF's mass numbers"),
        "{report}"
    );
    assert!(
        report.contains("- **warning:** link 'left_hub'.inertial.inertia"),
        "{report}"
    );
}

#[test]
fn the_shipped_robots_raise_no_plausibility_warning() {
    for file in [
        "ros_box_caster.urdf",
        "two_rear_casters.urdf",
        "front_rear_casters.urdf",
        "stl_visual.urdf",
        "heavy_wheels.urdf",
        "mesh_wheels.urdf",
        "dae_visuals.urdf",
    ] {
        let (out, _) = inspect_ok(&gallery(file));
        let section = out.split("plausibility (").nth(1).unwrap();
        assert!(!section.contains("warning:"), "{file}: {section}");
    }
    let (out, _) = inspect_ok(&urdf());
    let section = out.split("plausibility (").nth(1).unwrap();
    assert!(!section.contains("warning:"), "ddmr.urdf: {section}");
}

#[test]
fn a_placeholder_wheel_mass_and_a_com_near_the_floor_are_flagged_and_named_by_the_creep_gate() {
    // 0.01 kg wheels of radius 0.036 m and width 0.024 m: 0.10 of a solid disc of their size.
    let o = inspect(&gallery("placeholder_wheels.urdf"));
    let out = ok(&o);
    for wheel in ["wheel_left_link", "wheel_right_link"] {
        let needle = format!(
            "warning: link '{wheel}'.inertial.mass: the wheel weighs 0.0100 kg, 0.10 of a solid disc of its size (r = 0.0360 m, width 0.0240 m) at 1000 kg/m^3 (0.0977 kg; rule: >= 0.15); it looks like a placeholder"
        );
        assert!(out.contains(&needle), "{needle:?} not in {out}");
    }
    assert!(!out.contains("above the floor"), "{out}");
    // A CoM 6 mm above the floor (base_link's CoM given 30 mm below its origin).
    let dir = scratch("sources_plausibility");
    let low = variant(
        &dir,
        "placeholder_wheels.urdf",
        "low_com.urdf",
        &[(
            "<origin xyz=\"0.02 0 0.025\"/>",
            "<origin xyz=\"0.02 0 -0.03\"/>",
        )],
    );
    let out = ok(&inspect(&low));
    assert!(
        out.contains("warning: link 'base_link'.inertial.origin (the heaviest chassis link): the robot's CoM is 6.3 mm above the floor, 0.18 of the wheel radius 0.0360 m (rule: >= 0.5)"),
        "{out}"
    );
    // A creep gate that fails names the placeholder wheel masses (a bound below the creep).
    let f = write(
        &dir,
        "creep.toml",
        &format!(
            "name = \"creep\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.5, 0.15], [1.0, 0.0], [1.5, -0.15], [2.0, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n[tolerances]\nmax_creep_fraction = 1e-6\n",
            s(&gallery("placeholder_wheels.urdf"))
        ),
    );
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &root());
    assert_eq!(o.status.code(), Some(1), "{}\n{}", stdout(&o), stderr(&o));
    let line = stdout(&o)
        .lines()
        .find(|l| l.contains("creep_fraction"))
        .map(str::to_string)
        .unwrap_or_default();
    assert!(line.trim_start().starts_with("FAIL"), "{line}");
    assert!(
        line.contains("the wheels' masses look like placeholders, 'wheel_left_link' 0.0100 kg, 0.10 of a solid disc of its size, 'wheel_right_link' 0.0100 kg, 0.10 of a solid disc of its size"),
        "{line}"
    );
}
