//! URDFs refused or repaired, naming the element, through the binary (most on gallery robots
//! written for the tests):
//!
//! - bad URDFs and every problem of a file in one message; a light wheel, an axis along the
//!   robot, deep nesting and a cylinder wheel that does not turn about its joint refused by name;
//!   a robot balancing on its wheels refused naming the support;
//! - `covered_base`: light covers fixed to a heavy base with invalid inertias of their own, judged
//!   after folding (the body's combined mass, CoM and inertia);
//! - `zero_size_collisions`: `<box size="0 0 0"/>` collisions, left out with a warning;
//! - every support reaching below the wheels' plane in one message;
//! - joints: NaN and inverted limits, a NaN wheel velocity limit, a mimic of a missing joint and
//!   a mimic coupling a drive wheel, refused naming the element; the SDF message.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;
use crate::inputs::{expect_input_error, write_named};
use crate::robot_detection::{assert_refused, inspect as inspect_with};

pub fn inspect(file: &Path) -> Output {
    cosim(&["inspect", s(file)], &root())
}

#[track_caller]
pub fn ok(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        stdout(o),
        stderr(o)
    );
    stdout(o)
}

/// `name` from the gallery with `edits` (each `from` must be there), written as `dir/file`.
pub fn variant(dir: &Path, name: &str, file: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(gallery(name)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name} has no {from:?}");
        text = text.replacen(from, to, 1);
    }
    write(dir, file, &text)
}

/// The covers' placeholder inertia in `covered_base`.
const PLACEHOLDER: &str =
    "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"5e-3\"/>";

#[test]
fn a_link_fixed_to_another_is_judged_after_folding() {
    // Two 0.25 kg covers whose own inertias violate the triangle inequality, fixed to a 25 kg
    // base: the chassis they fold into is valid, so the robot loads, each cover stated.
    let out = ok(&inspect(&gallery("covered_base.urdf")));
    for cover in ["front_cover_link", "rear_cover_link"] {
        let line = out
            .lines()
            .find(|l| l.contains(&format!("substitution: link '{cover}'.inertial.inertia")))
            .unwrap_or_else(|| panic!("no substitution for {cover}: {out}"));
        assert!(
            line.contains("violate the triangle inequality on its own"),
            "{line}"
        );
        assert!(
            line.contains(
                "judged folded into the chassis (25.7 kg, CoM (-0.0515, 0.0000, 0.0992) m"
            ),
            "{line}"
        );
        assert!(line.contains("which is valid"), "{line}");
    }
    assert!(
        out.contains("total mass m                 28.70 kg"),
        "{out}"
    );
    // Heavy enough to break the folded body: refused, both covers in one message, with the
    // body's figures.
    let dir = scratch("sources_folded");
    let heavy = "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"5\"/>";
    let placeholder =
        "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"5e-3\"/>";
    let f = variant(
        &dir,
        "covered_base.urdf",
        "heavy_covers.urdf",
        &[(placeholder, heavy), (placeholder, heavy)],
    );
    refused(
        &inspect(&f),
        &[
            "heavy_covers.urdf",
            "2 problems",
            "link 'front_cover_link'.inertial.inertia",
            "link 'rear_cover_link'.inertial.inertia",
            "folded into the chassis (25.7 kg",
            "the body is still invalid",
        ],
    );
}

#[test]
fn zero_size_collisions_are_left_out_with_a_warning() {
    let o = inspect(&gallery("zero_size_collisions.urdf"));
    let out = ok(&o);
    for link in ["top_plate", "front_sonar", "swivel"] {
        let note = format!(
            "link '{link}'.collision[0].geometry: zero size (box.size [0, 0, 0]): a zero-size collision collides with nothing; left out"
        );
        assert!(
            stderr(&o).contains(&format!(
                "warning: {}",
                s(&gallery("zero_size_collisions.urdf"))
            )) && stderr(&o).contains(&note),
            "{link}: {}",
            stderr(&o)
        );
        assert!(
            out.contains(&format!("substitution: {note}")),
            "{link}: {out}"
        );
    }
    // The swivel's caster (its wheel below) still carries the rear.
    assert!(
        out.contains("caster joints           'swivel_joint'"),
        "{out}"
    );
    assert!(
        out.contains("total mass m                  4.70 kg"),
        "{out}"
    );
    // A negative size is still an error.
    let dir = scratch("sources_zero_size");
    let f = variant(
        &dir,
        "zero_size_collisions.urdf",
        "negative.urdf",
        &[(
            "<collision><geometry><box size=\"0 0 0\"/>",
            "<collision><geometry><box size=\"0 -0.1 0\"/>",
        )],
    );
    refused(
        &inspect(&f),
        &[
            "negative.urdf",
            "link 'top_plate'.collision[0].geometry.box.size: must be > 0 m",
        ],
    );
}

#[test]
fn every_support_below_the_ground_plane_is_in_one_message() {
    let dir = scratch("sources_below");
    let f = variant(
        &dir,
        "covered_base.urdf",
        "low_casters.urdf",
        &[
            (
                "<origin xyz=\"-0.24 0.12 -0.051\"/>",
                "<origin xyz=\"-0.24 0.12 -0.071\"/>",
            ),
            (
                "<origin xyz=\"-0.24 -0.12 -0.051\"/>",
                "<origin xyz=\"-0.24 -0.12 -0.081\"/>",
            ),
        ],
    );
    refused(
        &inspect(&f),
        &[
            "low_casters.urdf",
            "2 problems",
            "link 'caster_left_link'.collision: reaches 20.00 mm below the wheels' ground plane",
            "link 'caster_right_link'.collision: reaches 30.00 mm below the wheels' ground plane",
            "its lowest point: sphere r = 0.025 m",
        ],
    );
}

#[test]
fn nan_and_inverted_limits_and_mimics_of_missing_joints_are_refused_by_element() {
    let dir = scratch("sources_joints");
    // The front cover on a movable joint below: its own inertia made valid (a movable joint's
    // child is not folded).
    let valid = "<inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/>";
    let wheel = "<joint name=\"left_wheel_joint\" type=\"continuous\">";
    let f = variant(
        &dir,
        "covered_base.urdf",
        "joints.urdf",
        &[
            // A NaN wheel velocity limit and a NaN effort.
            (
                wheel,
                "<joint name=\"left_wheel_joint\" type=\"continuous\">\n    <limit effort=\"nan\" velocity=\"NaN\"/>",
            ),
            (PLACEHOLDER, valid),
            // An inverted range on a revolute joint, and a mimic of a joint that is not there.
            (
                "<joint name=\"front_cover_joint\" type=\"fixed\">",
                "<joint name=\"front_cover_joint\" type=\"revolute\">\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"0.5\" upper=\"-0.5\" effort=\"1\" velocity=\"1\"/>\n    <mimic joint=\"no_such_joint\"/>",
            ),
        ],
    );
    refused(
        &inspect(&f),
        &[
            "joints.urdf",
            "4 problems",
            "joint 'left_wheel_joint'.limit.effort: is NaN",
            "joint 'left_wheel_joint'.limit.velocity: is NaN",
            "joint 'front_cover_joint'.limit: lower = 0.5 > upper = -0.5: the range is inverted",
            "joint 'front_cover_joint'.mimic.joint: mimics joint 'no_such_joint', which does not exist",
        ],
    );
}

#[test]
fn a_mimic_that_couples_a_drive_wheel_is_refused_with_the_reason() {
    let dir = scratch("sources_mimic");
    let right = "<joint name=\"right_wheel_joint\" type=\"continuous\">";
    let f = variant(
        &dir,
        "covered_base.urdf",
        "mimic_wheels.urdf",
        &[(
            right,
            "<joint name=\"right_wheel_joint\" type=\"continuous\">\n    <mimic joint=\"left_wheel_joint\" multiplier=\"1\"/>",
        )],
    );
    refused(
        &inspect(&f),
        &[
            "mimic_wheels.urdf",
            "joint 'right_wheel_joint'.mimic: mimics 'left_wheel_joint'",
            "ties the two drive wheels together",
            "remove the <mimic>",
        ],
    );
    // A joint that follows a wheel (a geared visual part).
    let f = variant(
        &dir,
        "covered_base.urdf",
        "mimic_follower.urdf",
        &[
            (
                PLACEHOLDER,
                "<inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/>",
            ),
            (
                "<joint name=\"front_cover_joint\" type=\"fixed\">",
                "<joint name=\"front_cover_joint\" type=\"continuous\">\n    <axis xyz=\"0 1 0\"/>\n    <mimic joint=\"left_wheel_joint\" multiplier=\"2\"/>",
            ),
        ],
    );
    refused(
        &inspect(&f),
        &[
            "mimic_follower.urdf",
            "joint 'front_cover_joint'.mimic: mimics 'left_wheel_joint'",
            "makes a joint follow a drive wheel",
        ],
    );
}

#[test]
fn a_cylinder_wheel_that_does_not_turn_about_its_joint_is_refused() {
    let dir = scratch("rel_puck");
    let text = std::fs::read_to_string(urdf()).unwrap();
    // The left wheel's collision without the rotation that turns its axis onto the joint axis.
    let i = text
        .find("<collision>\n      <!-- [paper] r = 0.0475 m")
        .unwrap();
    let j = i + text[i..].find("</collision>").unwrap();
    let puck = text[i..j].replace("rpy=\"1.5707963267948966 0 0\"", "rpy=\"0 0 0\"");
    assert_ne!(puck, text[i..j], "the wheel's collision has its rotation");
    let u = write(
        &dir,
        "puck.urdf",
        &format!("{}{}{}", &text[..i], puck, &text[j..]),
    );
    refused(
        &cosim(&["inspect", s(&u)], &dir),
        &["link 'left_wheel'.collision[0].origin.rpy", "flat puck"],
    );
}

#[test]
fn every_problem_of_a_file_is_in_one_message() {
    let dir = scratch("published_problems");
    // Five boxes of a negative size: one run names all five (a zero-size box is left out
    // instead: `xacro_robots::zero_size_collisions_are_left_out_with_a_warning`).
    let boxes = variant(
        &dir,
        "expanded_caster.urdf",
        "boxes.urdf",
        &[
            (
                "<box size=\"0.42 0.3 0.18\"/></geometry>\n    </collision>",
                "<box size=\"-1 0 0\"/></geometry>\n    </collision>",
            ),
            (
                "<box size=\"0.45 0.38 0.01\"/></geometry>\n    </collision>",
                "<box size=\"-1 0 0\"/></geometry>\n    </collision>",
            ),
            (
                "<box size=\"0.04 0.26 0.05\"/></geometry>\n    </collision>",
                "<box size=\"-1 0 0\"/></geometry>\n    </collision>",
            ),
            (
                "<box size=\"0.04 0.26 0.05\"/></geometry>\n    </collision>",
                "<box size=\"-1 0 0\"/></geometry>\n    </collision>",
            ),
            (
                "<box size=\"0.03 0.02 0.02\"/></geometry>\n    </collision>",
                "<box size=\"-1 0 0\"/></geometry>\n    </collision>",
            ),
        ],
    );
    let err = assert_refused(&inspect_with(&boxes, &[]), &["5 problems", "boxes.urdf"]);
    for link in [
        "chassis",
        "top_plate",
        "front_sonar",
        "rear_sonar",
        "swivel",
    ] {
        assert!(
            err.contains(&format!(
                "link '{link}'.collision[0].geometry.box.size: must be > 0 m, got [-1, 0, 0]"
            )),
            "{link}: {err}"
        );
    }
    // Two heavy links fixed to the chassis with an inertia that is not positive-definite: each
    // judged after folding; folded, the chassis is still invalid (a large negative moment).
    let inertias = variant(
        &dir,
        "expanded_caster.urdf",
        "inertias.urdf",
        &[
            (
                "ixx=\"0.0012\" ixy=\"0\" ixz=\"0\" iyy=\"0.0012\"",
                "ixx=\"-12\" ixy=\"0\" ixz=\"0\" iyy=\"0.0012\"",
            ),
            (
                "ixx=\"0.0012\" ixy=\"0\" ixz=\"0\" iyy=\"0.0012\"",
                "ixx=\"-12\" ixy=\"0\" ixz=\"0\" iyy=\"0.0012\"",
            ),
        ],
    );
    assert_refused(
        &inspect_with(&inertias, &[]),
        &[
            "2 problems",
            "link 'front_sonar'.inertial.inertia: inertia is not positive-definite",
            "link 'rear_sonar'.inertial.inertia: inertia is not positive-definite",
            "folded into the chassis",
            "the body is still invalid",
        ],
    );
}

#[test]
fn a_light_wheel_an_axis_along_the_robot_and_deep_nesting_are_refused_by_name() {
    let dir = scratch("published_reliability");
    // A 1e-12 kg wheel: the field, not an engine-health error.
    let light = variant(
        &dir,
        "back_caster_above.urdf",
        "light_wheel.urdf",
        &[(
            "<mass value=\"0.1\"/>\n      <inertia ixx=\"3.45e-5\"",
            "<mass value=\"1e-12\"/>\n      <inertia ixx=\"3.45e-5\"",
        )],
    );
    assert_refused(
        &inspect_with(&light, &[]),
        &[
            "link 'wheel_left_link'.inertial.mass",
            "a wheel must weigh at least",
        ],
    );
    // Both wheel axes along x: detection says what it saw.
    let along = variant(
        &dir,
        "expanded_caster.urdf",
        "along.urdf",
        &[
            (
                "<origin xyz=\"0 0.158 0.09\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>",
                "<origin xyz=\"0 0.158 0.09\" rpy=\"0 0 0\"/>\n    <axis xyz=\"1 0 0\"/>",
            ),
            (
                "<origin xyz=\"0 -0.158 0.09\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>",
                "<origin xyz=\"0 -0.158 0.09\" rpy=\"0 0 0\"/>\n    <axis xyz=\"1 0 0\"/>",
            ),
        ],
    );
    assert_refused(
        &inspect_with(&along, &[]),
        &[
            "continuous joint 'left_wheel_joint': left out: its axis runs along (1.000, 0.000, 0.000)",
        ],
    );
    // 20 000 nested elements: refused by the bound, not a stack overflow.
    let deep = dir.join("deep.urdf");
    std::fs::write(
        &deep,
        format!(
            "<robot name=\"d\">{}{}</robot>",
            "<a>".repeat(20_000),
            "</a>".repeat(20_000)
        ),
    )
    .unwrap();
    assert_refused(
        &inspect_with(&deep, &[]),
        &["deep.urdf", "nests deeper than 100 elements"],
    );
}

#[test]
fn bad_urdfs_are_rejected_with_the_element_named() {
    let dir = scratch("bad_urdf");
    let good = std::fs::read_to_string(urdf()).unwrap();
    // A named joint that is missing: tests/it/robot_detection.rs (joints are detected unless named).
    let cases: [(&str, &str, &str, &str); 7] = [
        (
            "fixed_wheel.urdf",
            "name=\"left_wheel_joint\" type=\"continuous\"",
            "name=\"left_wheel_joint\" type=\"fixed\"",
            "joint 'left_wheel_joint'.type",
        ),
        (
            "radius.urdf",
            "<!-- [paper] r = 0.0475 m -->\n      <origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder radius=\"0.0475\"",
            "<!-- [paper] r = 0.0475 m -->\n      <origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder radius=\"0.05\"",
            "differ in radius",
        ),
        (
            "negative_mass.urdf",
            "<mass value=\"9.870\"/>",
            "<mass value=\"-1\"/>",
            "link 'base_link'.inertial.mass",
        ),
        (
            "inertia.urdf",
            "ixx=\"0.114\"",
            "ixx=\"-0.114\"",
            "link 'base_link'.inertial.inertia",
        ),
        (
            "com_outside.urdf",
            "<origin xyz=\"0.05 0 0.03\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"-0.5 0 0.03\" rpy=\"0 0 0\"/>",
            "outside the support triangle",
        ),
        ("malformed.urdf", "</robot>", "", "malformed URDF"),
        (
            "zero_axis.urdf",
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 0 0\"/>",
            "'.axis",
        ),
    ];
    for (name, from, to, field) in cases {
        assert!(
            good.contains(from),
            "test fixture: {from:?} not in the URDF"
        );
        let f = write_named(&dir, name, &good.replacen(from, to, 1));
        expect_input_error(&["inspect", &f], name, field);
    }
}

#[test]
fn a_robot_balancing_on_its_wheels_is_refused_with_the_support_named() {
    let dir = scratch("hostile_balance");
    // The paper robot with 5 kg on the chassis: at x = -0.09 m the caster keeps 1.4 % of the
    // weight (under the 2 % bound), at x = -0.08 m 3 %.
    let at = |x: f64| format!("[payload]\nmass_kg = 5.0\nposition_m = [{x}, 0.0, 0.05]\n");
    let tipping = write(
        &dir,
        "tipping.toml",
        &tiny_scenario("tipping", "", &at(-0.09)),
    );
    refused(
        &cosim(&["run", s(&tipping)], &dir),
        &[
            "tipping.toml",
            "payload.position_m",
            "2 % of the weight",
            "caster",
        ],
    );
    let held = write(&dir, "held.toml", &tiny_scenario("held", "", &at(-0.08)));
    let o = cosim(&["inspect", s(&held)], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
}
