//! Robots as published, the refusals that were cosim's own (issue 35, items 2 and 5), through
//! the binary on gallery robots written for the tests:
//!
//! - `covered_base`: light covers fixed to a heavy base with invalid inertias of their own, judged
//!   after folding (the body's combined mass, CoM and inertia);
//! - `zero_size_collisions`: `<box size="0 0 0"/>` collisions, left out with a warning;
//! - every support reaching below the wheels' plane in one message;
//! - joints: NaN and inverted limits, a NaN wheel velocity limit, a mimic of a missing joint and
//!   a mimic coupling a drive wheel, refused naming the element; the SDF message.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;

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

/// Each `static load ... model ... (+x %)` line of `inspect` with its percentage.
fn static_load_errors_pct(out: &str) -> Vec<(String, f64)> {
    out.lines()
        .filter(|l| l.trim_start().starts_with("static load ") && l.contains(" model "))
        .map(|l| {
            let pct = l.rsplit_once('(').unwrap().1.trim_end_matches(" %)");
            (l.trim().to_string(), pct.parse::<f64>().unwrap())
        })
        .collect()
}

#[test]
fn four_supports_in_a_line_with_light_wheels_load_split_by_the_engines_stiffnesses() {
    // The ros2_control diffbot's structure: a front and a rear caster on the centreline, 0.3 kg
    // wheels and base_link. The 0.5 kg chassis (its casters folded in, and said) gives each
    // caster stand-in 0.306 of a wheel's mass: both sides split the load by those stiffnesses.
    let out = ok(&inspect(&gallery("four_in_line.urdf")));
    let sub = out
        .lines()
        .find(|l| l.contains("substitution: caster stand-ins:"))
        .unwrap_or_else(|| panic!("no stand-in substitution: {out}"));
    for needle in [
        "0.306 of a wheel's 0.3000 kg",
        "the most the 0.5000 kg chassis (base_link 0.3000 kg, caster_front 0.1000 kg, caster_rear 0.1000 kg)",
        "both sides split the load by these stiffnesses",
        "a chassis of at least 0.8000 kg would give every caster a wheel's mass",
    ] {
        assert!(sub.contains(needle), "{needle:?} not in {sub}");
    }
    // The model's split (equal stiffness would give each support 2.70 N) and the engine's.
    assert!(
        out.contains("static loads            left 4.132 N, right 4.132 N, caster 2.527 N"),
        "{out}"
    );
    let errors = static_load_errors_pct(&out);
    assert_eq!(errors.len(), 5, "{out}");
    for (line, pct) in errors {
        assert!(pct.abs() <= 3.0, "{line}");
    }
    // A run along an S-bend holds and agrees.
    let dir = scratch("sources_four_in_line");
    let f = write(
        &dir,
        "four.toml",
        &format!(
            "name = \"four\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.5, 0.1], [1.0, 0.0], [1.5, -0.1], [2.0, 0.0]]\ncruise_speed_mps = 0.15\naccel_limit_mps2 = 0.3\n",
            s(&gallery("four_in_line.urdf"))
        ),
    );
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &root());
    assert_eq!(o.status.code(), Some(0), "{}\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("four: PASS"), "{}", stdout(&o));
}
