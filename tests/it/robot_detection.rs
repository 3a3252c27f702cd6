//! How cosim reads a published robot: the structures of real differential-drive descriptions,
//! each on a gallery robot written for the tests with the same structure, through the binary
//! (the URDFs it refuses are in `urdf_refusals.rs`).
//!
//! - wheels behind passive joints (`wheel_drop`, `suspension`): found, the passive joints held
//!   where the wheels and the chassis's supports rest on one plane, every continuous joint
//!   listed with why it was taken or left;
//! - supports off the plane (`back_caster_above`): a caster above it named with its height in
//!   `inspect`, `summary.json` and `report.md`; one a few mm below brought to it;
//! - not a differential drive (`four_wheels`): refused, unless the others are named casters;
//! - already-expanded files with the xacro namespace (`expanded_caster`) load; urdf-rs's parse
//!   errors name the element and line;
//! - a light link with a bad inertia repaired;
//! - real ROS-style trees (the gallery in `urdf/gallery`): wheels and casters detected whatever
//!   their names, overrides and package URIs through `inspect`, the gallery
//!   scenarios run and hold their gates.

use std::path::PathBuf;
use std::process::Output;

use crate::common::*;
use cosim::model::{JointNames, Shape, load_robot, load_robot_with};
use cosim::pipeline::run_scenario;
use cosim::scenario::Scenario;

pub fn inspect(file: &std::path::Path, extra: &[&str]) -> Output {
    let mut args = vec!["inspect", file.to_str().unwrap()];
    args.extend(extra);
    cosim(&args, &root())
}

#[track_caller]
fn assert_ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}\n{}\n{}",
        o.status.code(),
        stdout(o),
        stderr(o)
    );
    stdout(o)
}

#[track_caller]
pub fn assert_refused(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
    err
}

/// A copy of gallery robot `name` in `dir` with each `(from, to)` replaced once (each must be
/// found).
fn variant(dir: &std::path::Path, name: &str, file: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(gallery(name)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name} has no {from:?}");
        text = text.replacen(from, to, 1);
    }
    let f = dir.join(file);
    std::fs::write(&f, text).unwrap();
    f
}

/// The one line of `text` that contains `needle`.
#[track_caller]
fn line_with<'a>(text: &'a str, needle: &str) -> &'a str {
    text.lines()
        .find(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line with {needle:?} in:\n{text}"))
}

#[test]
fn wheels_behind_wheel_drops_are_found_and_held_where_they_meet_the_caster_plane() {
    let out = assert_ok(&inspect(&gallery("wheel_drop.urdf"), &[]));
    assert!(
        out.contains("wheel joints            left 'left_wheel_joint', right 'right_wheel_joint'"),
        "{out}"
    );
    // Every continuous joint considered, and why.
    line_with(
        &out,
        "considered: continuous joint 'left_wheel_joint': taken: the left wheel",
    );
    line_with(
        &out,
        "considered: continuous joint 'right_wheel_joint': taken: the right wheel",
    );
    // The wheel drops are held at +2.25 mm (0 is retracted, the caster 2.25 mm below there).
    for side in ["left", "right"] {
        let l = line_with(
            &out,
            &format!("joint 'wheel_drop_{side}_joint' (Prismatic)"),
        );
        assert!(
            l.contains("held at +2.25 mm (limits [+0.00 mm, +30.00 mm])"),
            "{l}"
        );
        assert!(l.contains("link 'front_caster_link', 2.25 mm below"), "{l}");
    }
    // The caster then rests on the plane: no offset to take up.
    assert!(!out.contains("off the wheels' ground plane"), "{out}");
    line_with(
        &out,
        "caster 'front_caster_joint'  contact (0.1250, 0.0000) m",
    );
    let dir = scratch("published_wheel_drop");
    // Without limits in the file: the range is one wheel radius either way.
    let limit = "<limit lower=\"0\" upper=\"0.03\" effort=\"0\" velocity=\"0\"/>";
    let no_limits = variant(
        &dir,
        "wheel_drop.urdf",
        "no_limits.urdf",
        &[(limit, ""), (limit, "")],
    );
    let out = assert_ok(&inspect(&no_limits, &[]));
    let l = line_with(&out, "joint 'wheel_drop_left_joint' (Prismatic)");
    assert!(
        l.contains("held at +2.25 mm (no limits in the file: taken as [-36.00 mm, +36.00 mm])"),
        "{l}"
    );
    // A revolute rocker 50 mm ahead of each wheel, about an axis across the robot: it turns
    // until the wheel comes down 2.25 mm.
    let mut edits: Vec<(String, String)> = Vec::new();
    for (side, y) in [("left", "0.1165"), ("right", "-0.1165")] {
        let head = format!(
            "<joint name=\"wheel_drop_{side}_joint\" type=\"prismatic\">\n    <parent link=\"base_link\"/>\n    <child link=\"wheel_drop_{side}\"/>\n    <origin xyz=\"0 {y} 0.03825\" rpy=\"-1.5707963267948966 0 0\"/>\n    <axis xyz=\"0 1 0\"/>"
        );
        let pivot = head
            .replace("prismatic", "revolute")
            .replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 1\"/>")
            .replace("<origin xyz=\"0 ", "<origin xyz=\"0.05 ");
        let arm = format!("<child link=\"{side}_wheel\"/>\n    <origin xyz=\"0 0 0\"");
        let arm_to = arm.replace("xyz=\"0 0 0\"", "xyz=\"-0.05 0 0\"");
        edits.extend([(head, pivot), (arm, arm_to)]);
        edits.push((
            limit.to_string(),
            "<limit lower=\"-0.1\" upper=\"0.1\" effort=\"0\" velocity=\"0\"/>".into(),
        ));
    }
    let edits: Vec<(&str, &str)> = edits
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let rockers = variant(&dir, "wheel_drop.urdf", "rockers.urdf", &edits);
    let out = assert_ok(&inspect(&rockers, &[]));
    let l = line_with(&out, "joint 'wheel_drop_left_joint' (Revolute)");
    assert!(l.contains("where the wheel comes down"), "{l}");
    assert!(
        l.contains("held at -2.58 deg (limits [-5.73 deg, +5.73 deg])"),
        "{l}"
    );
    assert!(!out.contains("off the wheels' ground plane"), "{out}");
}

#[test]
fn wheels_on_a_suspension_and_caster_wheels_on_swivels_are_told_apart() {
    let out = assert_ok(&inspect(&gallery("suspension.urdf"), &[]));
    line_with(
        &out,
        "considered: continuous joint 'wheel_left_joint': taken: the left wheel",
    );
    for c in ["front_right", "front_left", "back_right", "back_left"] {
        let l = line_with(
            &out,
            &format!("considered: continuous joint 'caster_{c}_2_joint'"),
        );
        assert!(
            l.contains(&format!("below the continuous joint 'caster_{c}_1_joint'")),
            "{l}"
        );
        line_with(&out, &format!("caster 'caster_{c}_1_joint'"));
    }
    let l = line_with(&out, "joint 'suspension_left_joint' (Prismatic)");
    assert!(
        l.contains("held at zero (limits [-30.00 mm, +30.00 mm])"),
        "{l}"
    );
    // The 1e-6 kg antenna with a bad inertia is repaired, with a warning, not refused.
    let err = stderr(&inspect(&gallery("suspension.urdf"), &[]));
    let w = line_with(&err, "warning:");
    assert!(w.contains("link 'antenna_link'.inertial.inertia"), "{w}");
    assert!(w.contains("taken as a point mass at its CoM"), "{w}");
    line_with(&out, "substitution: link 'antenna_link'.inertial.inertia");
}

#[test]
fn a_caster_above_the_plane_is_named_with_its_height_in_inspect_and_the_outputs() {
    let urdf = gallery("back_caster_above.urdf");
    let out = assert_ok(&inspect(&urdf, &[]));
    let left_out = "link 'caster_back_link' (joint 'caster_back_joint'): its lowest point (cylinder r = 0.017 m, length 0.0176 m) is 2.20 mm above the wheels' ground plane: left out of the supports";
    line_with(&out, left_out);
    // The front one, 0.2 mm above, is on the plane (stated).
    line_with(
        &out,
        "caster 'caster_front_joint': its lowest point is +0.20 mm off",
    );
    // The outputs of a run carry it too.
    let dir = scratch("published_back_caster");
    let scenario = dir.join("back.toml");
    std::fs::write(
        &scenario,
        format!(
            "name = \"back\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.3, 0.0], [0.6, 0.0], [0.9, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\n",
            urdf.to_str().unwrap()
        ),
    )
    .unwrap();
    let run_dir = dir.join("out");
    let o = cosim(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--out",
            run_dir.to_str().unwrap(),
        ],
        &root(),
    );
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "{}",
        stderr(&o)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("summary.json")).unwrap())
            .unwrap();
    let subs = summary["robot"]["substitutions"].as_array().unwrap();
    assert!(
        subs.iter()
            .any(|s| s.as_str().unwrap().starts_with(left_out)),
        "{subs:?}"
    );
    let report = std::fs::read_to_string(run_dir.join("report.md")).unwrap();
    assert!(report.contains(left_out), "{report}");
}

#[test]
fn a_support_a_few_mm_below_the_plane_is_brought_to_it_and_further_is_refused() {
    let dir = scratch("published_below");
    // The back caster 2 mm below the wheels' plane: taken, on the plane, stated.
    let low = variant(
        &dir,
        "back_caster_above.urdf",
        "low.urdf",
        &[(
            "<origin xyz=\"-0.135 0 0.009\"",
            "<origin xyz=\"-0.135 0 0.0048\"",
        )],
    );
    let out = assert_ok(&inspect(&low, &[]));
    let l = line_with(
        &out,
        "caster 'caster_back_joint': its lowest point is -2.00 mm off",
    );
    assert!(l.contains("its contact is taken on the plane"), "{l}");
    line_with(&out, "caster 'caster_back_joint'  contact (-0.1350");
    // 5 mm below: the robot would stand on it.
    let lower = variant(
        &dir,
        "back_caster_above.urdf",
        "lower.urdf",
        &[(
            "<origin xyz=\"-0.135 0 0.009\"",
            "<origin xyz=\"-0.135 0 0.0018\"",
        )],
    );
    assert_refused(
        &inspect(&lower, &[]),
        &[
            "lower.urdf",
            "link 'caster_back_link'.collision",
            "5.00 mm below the wheels' ground plane, more than the 3 mm",
        ],
    );
}

#[test]
fn four_driven_wheels_are_not_a_differential_drive_unless_two_are_named_casters() {
    let urdf = gallery("four_wheels.urdf");
    let not_ddmr = "not a differential drive (4 driven wheels: 'front_left_wheel_joint', 'front_right_wheel_joint', 'rear_left_wheel_joint', 'rear_right_wheel_joint')";
    assert_refused(&inspect(&urdf, &[]), &["four_wheels.urdf", not_ddmr]);
    // Naming one pair does not make the other frictionless casters.
    let pair = [
        "--left-wheel-joint",
        "front_left_wheel_joint",
        "--right-wheel-joint",
        "front_right_wheel_joint",
    ];
    assert_refused(&inspect(&urdf, &pair), &[not_ddmr, "--caster-joint"]);
    // Named as casters on purpose, they are.
    let mut named = pair.to_vec();
    named.extend([
        "--caster-joint",
        "rear_left_wheel_joint",
        "--caster-joint",
        "rear_right_wheel_joint",
    ]);
    let out = assert_ok(&inspect(&urdf, &named));
    line_with(
        &out,
        "caster joints           'rear_left_wheel_joint', 'rear_right_wheel_joint'",
    );
    // One centre idler wheel on a continuous joint has no mirror partner: it is a caster.
    let dir = scratch("published_idler");
    let idler = variant(
        &dir,
        "back_caster_above.urdf",
        "idler.urdf",
        &[(
            "<joint name=\"caster_front_joint\" type=\"fixed\">",
            "<joint name=\"caster_front_joint\" type=\"continuous\"><axis xyz=\"0 0 1\"/>",
        )],
    );
    let out = assert_ok(&inspect(&idler, &[]));
    line_with(
        &out,
        "considered: continuous joint 'caster_front_joint': left out: a candidate, but not in the mirrored pair",
    );
    line_with(&out, "caster joints           'caster_front_joint'");
}

#[test]
fn an_expanded_file_with_the_xacro_namespace_loads_and_parse_errors_name_their_element() {
    let urdf = gallery("expanded_caster.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    assert!(text.contains("xmlns:xacro") && text.contains("<xacro:"));
    let out = assert_ok(&inspect(&urdf, &[]));
    line_with(&out, "caster joints           'swivel_joint'");
    line_with(
        &out,
        "considered: continuous joint 'caster_wheel_joint': left out: below the continuous joint 'swivel_joint'",
    );
    let dir = scratch("published_parse");
    let line_of = |needle: &str| 1 + text[..text.find(needle).unwrap()].matches('\n').count();
    // A typo in an attribute name: urdf-rs says "missing field `xyz`"; cosim names the element.
    let typo = variant(
        &dir,
        "expanded_caster.urdf",
        "typo.urdf",
        &[("<axis xyz=\"0 0 1\"/>", "<axis xzy=\"0 0 1\"/>")],
    );
    let line = line_of("<axis xyz=\"0 0 1\"/>");
    assert_refused(
        &inspect(&typo, &[]),
        &[
            "typo.urdf",
            &format!("joint 'swivel_joint'.axis.xyz (line {line}): missing field `xyz`"),
        ],
    );
    // An empty number.
    let empty = variant(
        &dir,
        "expanded_caster.urdf",
        "empty.urdf",
        &[("<mass value=\"5.67\"/>", "<mass value=\"\"/>")],
    );
    let line = line_of("<mass value=\"5.67\"/>");
    assert_refused(
        &inspect(&empty, &[]),
        &[&format!(
            "link 'chassis'.inertial.mass.value (line {line}): cannot parse float from empty string"
        )],
    );
    // A substitution outside comments does need xacro: expanded by it, whose message (an
    // undefined property) is the file's error.
    let needs = variant(
        &dir,
        "expanded_caster.urdf",
        "needs.urdf.xacro",
        &[(
            "<mass value=\"5.67\"/>",
            "<mass value=\"${chassis_mass}\"/>",
        )],
    );
    assert_refused(
        &inspect(&needs, &[]),
        &["needs.urdf.xacro", "xacro", "failed", "chassis_mass"],
    );
    // An SDF model is not a URDF.
    let sdf = dir.join("model.sdf");
    std::fs::write(
        &sdf,
        "<?xml version=\"1.0\"?>\n<model name=\"m\">\n<link name=\"a\"/>\n</model>\n",
    )
    .unwrap();
    assert_refused(
        &inspect(&sdf, &[]),
        &[
            "model.sdf",
            "the root element is <model>, not <robot>",
            "no converter to URDF ships with Gazebo",
            "URDF or xacro source",
        ],
    );
    assert!(!stderr(&inspect(&sdf, &[])).contains("converted with `gz sdf`"));
}

#[test]
fn a_light_link_with_a_bad_collision_is_repaired_and_stated() {
    let dir = scratch("published_light_collision");
    let f = variant(
        &dir,
        "suspension.urdf",
        "antenna_box.urdf",
        &[(
            "<link name=\"antenna_link\">",
            "<link name=\"antenna_link\">\n    <collision><geometry><box size=\"-0.01 0.01 0.01\"/></geometry></collision>",
        )],
    );
    let out = assert_ok(&inspect(&f, &[]));
    let l = line_with(
        &out,
        "substitution: link 'antenna_link'.collision[0].geometry.box.size: must be > 0 m, got [-0.01, 0.01, 0.01]",
    );
    assert!(l.contains("this collision is left out"), "{l}");
    line_with(&out, "substitution: link 'antenna_link'.inertial.inertia");
}

#[test]
fn wheels_and_casters_are_detected_whatever_their_names() {
    for (file, left, right, casters) in [
        (
            "ros_box_caster.urdf",
            "wheel_left_joint",
            "wheel_right_joint",
            vec!["caster_back_joint"],
        ),
        (
            "two_rear_casters.urdf",
            "wheel_left_joint",
            "wheel_right_joint",
            vec!["caster_back_right_joint", "caster_back_left_joint"],
        ),
        (
            "front_rear_casters.urdf",
            "left_drive",
            "right_drive",
            vec!["front_caster_swivel_joint", "rear_caster_joint"],
        ),
        (
            "stl_visual.urdf",
            "left_wheel_joint",
            "right_wheel_joint",
            vec!["caster_joint"],
        ),
    ] {
        let r = load_gallery(file);
        assert_eq!(
            (r.left.joint.as_str(), r.right.joint.as_str()),
            (left, right)
        );
        let found: Vec<&str> = r.casters.iter().map(|c| c.joint.as_str()).collect();
        assert_eq!(found, casters, "{file}");
        assert_eq!(r.detected.len(), 2, "{file}: {:?}", r.detected);
    }
    // The ROS-style tree: a massless root without <inertial>, a fixed chain (imu, scan) folded
    // into the chassis; the wheel frames are rotated by rpy = -1.57 0 0 with axis 0 0 1.
    let ros = load_gallery("ros_box_caster.urdf");
    let p = ros.params();
    assert_close(
        p.mass_kg,
        0.8257 + 2.0 * 0.0285 + 0.005 + 0.114,
        1e-12,
        "mass",
    );
    assert_close(p.wheel_radius_m, 0.033, 1e-15, "wheel radius");
    assert_close(p.half_track_m, 0.08, 1e-12, "half track");
    assert_close(
        p.wheel_axial_inertia_kgm2,
        1.552e-5,
        1e-10,
        "Iw about the rotated axle",
    );
    // Materials defined at the top level and used by name keep their colour (here on the
    // collision box the missing base mesh falls back to).
    let base = ros.visuals.iter().find(|v| v.link == "base_link").unwrap();
    assert_eq!(base.rgba, [0.4, 0.4, 0.4, 1.0]);
}

#[test]
fn inspect_detects_and_takes_overrides_through_the_binary() {
    let ros = gallery("ros_box_caster.urdf");
    let ros = ros.to_str().unwrap();
    let o = cosim_env(&["inspect", ros], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in [
        "left 'wheel_left_joint', right 'wheel_right_joint'",
        "detected: wheels",
        "detected: casters: 'caster_back_joint'",
        "box 0.03 x 0.009 x 0.02 m",
        "substitution: caster 'caster_back_joint'",
        "static load caster",
    ] {
        assert!(out.contains(needle), "inspect lacks {needle:?}:\n{out}");
    }
    // Named joints are used as given and not reported as detected.
    let o = cosim_env(
        &[
            "inspect",
            ros,
            "--left-wheel-joint",
            "wheel_left_joint",
            "--right-wheel-joint",
            "wheel_right_joint",
            "--caster-joint",
            "caster_back_joint",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("detected:"), "{}", stdout(&o));
    // A name that is not in the URDF names the field and the joint.
    let o = cosim_env(&["inspect", ros, "--caster-joint", "no_such_joint"], None);
    assert_input_error_naming(&o, "ros_box_caster.urdf", "robot.caster_joint");
    assert!(stderr(&o).contains("no_such_joint"));
    // The URDF's own wheel joint renamed: detection finds it, a stale name fails with the field.
    let dir = scratch("robots_overrides");
    let good = std::fs::read_to_string(urdf()).unwrap();
    let renamed = dir.join("missing_joint.urdf");
    std::fs::write(
        &renamed,
        good.replacen("name=\"left_wheel_joint\"", "name=\"lw\"", 1),
    )
    .unwrap();
    let renamed = renamed.to_str().unwrap();
    let o = cosim_env(&["inspect", renamed], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("left 'lw'"), "{}", stdout(&o));
    let o = cosim_env(
        &["inspect", renamed, "--left-wheel-joint", "left_wheel_joint"],
        None,
    );
    assert_input_error_naming(&o, "missing_joint.urdf", "robot.left_wheel_joint");
    // Two mirrored pairs of wheel joints on the ground (a second axle) are not a differential
    // drive, named or not, until the second pair is named as casters.
    let second_axle = good.replacen(
        "</robot>",
        r#"<link name="l2"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial><collision><geometry><sphere radius="0.0475"/></geometry></collision></link>
<link name="r2"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial><collision><geometry><sphere radius="0.0475"/></geometry></collision></link>
<joint name="l2_joint" type="continuous"><origin xyz="-0.3 0.15 0"/><parent link="base_link"/><child link="l2"/><axis xyz="0 1 0"/></joint>
<joint name="r2_joint" type="continuous"><origin xyz="-0.3 -0.15 0"/><parent link="base_link"/><child link="r2"/><axis xyz="0 1 0"/></joint>
</robot>"#,
        1,
    );
    let two_axles = dir.join("two_axles.urdf");
    std::fs::write(&two_axles, second_axle).unwrap();
    let two_axles = two_axles.to_str().unwrap();
    let o = cosim_env(&["inspect", two_axles], None);
    assert_input_error_naming(&o, "two_axles.urdf", "robot (wheel joints)");
    assert!(
        stderr(&o).contains("not a differential drive (4 driven wheels"),
        "{}",
        stderr(&o)
    );
    let named = [
        "inspect",
        two_axles,
        "--left-wheel-joint",
        "left_wheel_joint",
        "--right-wheel-joint",
        "right_wheel_joint",
        "--caster-joint",
        "caster_joint",
    ];
    let o = cosim_env(&named, None);
    assert_input_error_naming(&o, "two_axles.urdf", "not a differential drive");
    let mut with_casters = named.to_vec();
    with_casters.extend(["--caster-joint", "l2_joint", "--caster-joint", "r2_joint"]);
    let o = cosim_env(&with_casters, None);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn package_uris_resolve_from_the_option_or_ros_package_path_and_never_fail() {
    let stl = gallery("stl_visual.urdf");
    let stl = stl.to_str().unwrap();
    let urdf_dir = root().join("urdf");
    // Not found: drawn as the collision primitive, with exactly one warning naming the URI.
    let o = cosim_env(&["inspect", stl], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("warning:").count(), 1, "{err}");
    assert!(err.contains("package://gallery/meshes/deck.stl"), "{err}");
    let r = load_robot(&gallery("stl_visual.urdf"), &JointNames::default()).unwrap();
    assert!(
        r.visuals
            .iter()
            .any(|v| v.link == "base_link" && matches!(v.shape, Shape::Box { .. })),
        "the deck falls back to its collision box"
    );
    // The relative mesh of the caster resolves against the URDF's folder and is drawn as is.
    let is_mesh = |v: &cosim::model::VisualShape, file: &str| matches!(&v.shape, Shape::Mesh { path, .. } if path.ends_with(file));
    assert!(r.visuals.iter().any(|v| is_mesh(v, "caster_cone.stl")));
    // --package-path, and ROS_PACKAGE_PATH: found, no warning.
    let dir = urdf_dir.to_str().unwrap();
    for o in [
        cosim_env(&["inspect", stl, "--package-path", dir], None),
        cosim_env(&["inspect", stl], Some(&urdf_dir)),
    ] {
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    }
    let r = load_robot_with(
        &gallery("stl_visual.urdf"),
        &JointNames::default(),
        &[urdf_dir],
    )
    .unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert!(r.visuals.iter().any(|v| is_mesh(v, "deck.stl")));
}

#[test]
fn inspect_of_a_scenario_takes_package_paths_but_not_joint_names() {
    let dir = scratch("robots_inspect_scenario_package_path");
    let f = dir.join("stl.toml");
    let urdf = gallery("stl_visual.urdf");
    std::fs::write(
        &f,
        format!(
            "[robot]\nurdf = {:?}\n\n[friction]\nmu = 0.355\n\n[trajectory]\npoints_m = [[0.0, 0.0], [0.3, 0.0], [0.6, 0.0], [0.9, 0.0]]\ncruise_speed_mps = 0.1\n",
            urdf.to_str().unwrap()
        ),
    )
    .unwrap();
    let f = f.to_str().unwrap();
    let unresolved = cosim_env(&["inspect", f], None);
    assert!(unresolved.status.success(), "{}", stderr(&unresolved));
    assert!(stderr(&unresolved).contains("package://gallery/meshes/deck.stl"));
    let urdf_dir = root().join("urdf");
    let resolved = cosim_env(
        &["inspect", f, "--package-path", urdf_dir.to_str().unwrap()],
        None,
    );
    assert!(resolved.status.success(), "{}", stderr(&resolved));
    assert!(
        !stderr(&resolved).contains("warning"),
        "{}",
        stderr(&resolved)
    );
    let named = cosim_env(&["inspect", f, "--left-wheel-joint", "x"], None);
    assert_input_error_naming(&named, "stl.toml", "[robot]");
}

#[test]
fn a_scenario_names_one_caster_or_several_but_not_both_ways() {
    let dir = scratch("robots_scenario_names");
    let base = |robot_lines: &str| {
        format!(
            "name = \"t\"\n[robot]\nurdf = {:?}\n{robot_lines}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]\n",
            gallery("two_rear_casters.urdf").to_str().unwrap()
        )
    };
    let write = |name: &str, text: String| {
        let f = dir.join(name);
        std::fs::write(&f, text).unwrap();
        f
    };
    // The single `caster_joint` still works (three supports).
    let one = write(
        "one.toml",
        base("caster_joint = \"caster_back_left_joint\""),
    );
    let s = Scenario::load(&one).unwrap();
    assert_eq!(s.robot.casters.len(), 1);
    assert_eq!(s.robot.casters[0].joint, "caster_back_left_joint");
    // `caster_joints`, and nothing named (detected): both rear casters.
    let list = "caster_joints = [\"caster_back_left_joint\", \"caster_back_right_joint\"]";
    for f in [write("two.toml", base(list)), write("none.toml", base(""))] {
        assert_eq!(Scenario::load(&f).unwrap().robot.casters.len(), 2);
    }
    let both = write(
        "both.toml",
        base(&format!(
            "caster_joint = \"caster_back_left_joint\"\n{list}"
        )),
    );
    let o = cosim_env(&["inspect", both.to_str().unwrap()], None);
    assert_input_error_naming(&o, "both.toml", "robot.caster_joints");
    let five = write(
        "five.toml",
        base("caster_joints = [\"a\", \"b\", \"c\", \"d\", \"e\"]"),
    );
    let o = cosim_env(&["inspect", five.to_str().unwrap()], None);
    assert_input_error_naming(&o, "five.toml", "robot.caster_joints");
    let twice = write(
        "twice.toml",
        base("caster_joints = [\"caster_back_left_joint\", \"caster_back_left_joint\"]"),
    );
    let o = cosim_env(&["inspect", twice.to_str().unwrap()], None);
    assert_input_error_naming(&o, "twice.toml", "robot.caster_joints[1]");
}

#[test]
fn gallery_scenarios_run_and_pass_their_gates() {
    for name in ["gallery_ros_box_caster", "gallery_front_rear_casters"] {
        let s = Scenario::load(&root().join(format!("scenarios/{name}.toml"))).unwrap();
        let res = run_scenario(&s, |_, _| {}).unwrap();
        assert!(
            res.comparison.pass,
            "{name}: gates {:?}",
            res.comparison.gates
        );
        assert!(
            res.comparison.static_load_error_rel <= 0.005,
            "{name}: static load error {}",
            res.comparison.static_load_error_rel
        );
    }
}

#[test]
fn every_gallery_robot_inspects_runs_and_holds_its_gates_through_the_binary() {
    let dir = scratch("robots_gallery_check");
    for file in [
        "ros_box_caster.urdf",
        "two_rear_casters.urdf",
        "front_rear_casters.urdf",
        "stl_visual.urdf",
    ] {
        let urdf = gallery(file);
        let o = cosim_env(&["inspect", urdf.to_str().unwrap()], None);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let out = stdout(&o);
        let line = out.lines().find(|l| l.contains("static loads ")).unwrap();
        let sum = line.split("sum ").nth(1).unwrap();
        let (a, b) = sum.split_once(" N = m g ").unwrap();
        assert_eq!(
            a,
            b.trim_end_matches(" N"),
            "{file}: loads sum to m g: {line}"
        );
        // A gentle S-bend with the wheel-speed PI (two of these robots have the CoM behind the
        // axle), on the substep four supports need.
        let four = load_gallery(file).casters.len() > 1;
        let scenario = format!(
            "name = {:?}\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.4, 0.1], [0.8, 0.0], [1.2, -0.1], [1.6, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\ndt_s = {}\n[engine]\ndrive = \"feedforward_pi\"\npi_kp_nm_per_radps = 0.005\npi_ki_nm_per_rad = 0.05\n[tolerances]\nmax_static_load_error_rel = 0.005\nmax_path_divergence_m = 0.02\nmax_normal_load_rms_n = {}\n",
            file.trim_end_matches(".urdf"),
            urdf.to_str().unwrap(),
            if four { 0.0005 } else { 0.001 },
            0.003 * load_gallery(file).params().mass_kg * 9.81,
        );
        let f = dir.join(file.replace(".urdf", ".toml"));
        std::fs::write(&f, scenario).unwrap();
        let o = cosim_env(
            &[
                "check",
                f.to_str().unwrap(),
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
            Some(&root().join("urdf")),
        );
        assert!(o.status.success(), "{file}: {}\n{}", stdout(&o), stderr(&o));
        eprintln!(
            "{}",
            stdout(&o)
                .lines()
                .filter(|l| l.contains("normal_load") || l.contains("static_load"))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
}
