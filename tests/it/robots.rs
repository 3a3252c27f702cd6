//! Real differential-drive URDFs: ROS-style trees, casters of any shape, one to four of them,
//! detection, overrides and mesh files (the gallery in `urdf/gallery`).

use std::path::{Path, PathBuf};
use std::process::Output;

use cosim::dynamics::normal_loads;
use cosim::engine::{DriveCommand, EngineSettings, StartState, run, settle_report};
use cosim::model::{JointNames, Robot, Shape, load_robot, load_robot_with};
use cosim::pipeline::run_scenario;
use cosim::scenario::Scenario;

use crate::common::*;

const MU: f64 = 0.355;
const DT: f64 = 0.001;

fn gallery(name: &str) -> PathBuf {
    root().join("urdf/gallery").join(name)
}

fn load(name: &str) -> Robot {
    load_robot(&gallery(name), &JointNames::default()).unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

/// `cosim` with `ROS_PACKAGE_PATH` set to `ros_package_path` (or removed).
fn cosim_env(args: &[&str], ros_package_path: Option<&Path>) -> Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"));
    cmd.args(args).current_dir(root());
    match ros_package_path {
        Some(p) => cmd.env("ROS_PACKAGE_PATH", p),
        None => cmd.env_remove("ROS_PACKAGE_PATH"),
    };
    cmd.output().expect("the cosim binary runs")
}

#[track_caller]
fn assert_input_error(o: &Output, file: &str, element: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(err.contains(file), "does not name the file {file}: {err}");
    assert!(err.contains(element), "does not name {element:?}: {err}");
}

/// The engine settings for a robot: the defaults (1 ms, 4 solver iterations), and 8 iterations
/// (0.125 ms substeps) on more than three supports. rapier's split of an indeterminate support
/// converges to the equal-stiffness rule in proportion to the substep: measured on
/// `front_rear_casters`, worst static load error 11 / 0.86 / 0.22 / 0.05 % at 1, 4, 8, 16
/// iterations per 1 ms step.
fn settings_for(robot: &Robot) -> EngineSettings {
    EngineSettings {
        solver_iterations: if robot.casters.len() > 1 { 8 } else { 4 },
        ..EngineSettings::default()
    }
}

/// Engine vs model static loads of every support, after settling; returns the worst relative
/// error. Also checks that the model's loads sum to m g.
fn static_load_error(robot: &Robot) -> f64 {
    let r = robot.with_isotropic_wheels();
    let p = r.params();
    let model = normal_loads(&p, 0.0, 0.0, 0.0, 0.0);
    let weight = p.mass_kg * p.gravity_mps2;
    let sum: f64 = model.normal_n.iter().sum();
    assert_close(sum, weight, 1e-9 * weight, "model loads sum to m g");
    let c = settle_report(&r, MU, &settings_for(robot), DT);
    let engine: Vec<f64> = c.static_normal_n[..2]
        .iter()
        .chain(&c.caster_static_normal_n)
        .copied()
        .collect();
    let model: Vec<f64> = model.normal_n[..2]
        .iter()
        .chain(&model.caster_n[..robot.casters.len()])
        .copied()
        .collect();
    assert_eq!(engine.len(), model.len());
    let worst = engine
        .iter()
        .zip(&model)
        .map(|(e, m)| (e / m - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "{}: static loads engine {engine:.4?} N, model {model:.4?} N, worst {:.3} %",
        robot.name,
        100.0 * worst
    );
    worst
}

/// Engine straight-line acceleration under equal constant torques against
/// a = (τ1 + τ2) / (r (m + 2 Iw / r²)); returns the relative error.
fn acceleration_error(robot: &Robot, accel_mps2: f64) -> f64 {
    let r = robot.with_isotropic_wheels();
    let p = r.params();
    let rw = p.wheel_radius_m;
    let inertial_mass = p.mass_kg + 2.0 * p.wheel_axial_inertia_kgm2 / (rw * rw);
    let tau = 0.5 * accel_mps2 * rw * inertial_mass;
    let commands: Vec<DriveCommand> = (1..=1000)
        .map(|k| DriveCommand {
            t_s: k as f64 * DT,
            tau_ff_nm: [tau, tau],
            wheel_speed_ref_radps: [0.0; 2],
            reference_position_m: [0.0; 2],
        })
        .collect();
    let out = run(
        &r,
        MU,
        &settings_for(robot),
        DT,
        &StartState::default(),
        &commands,
        |_, _| {},
    )
    .unwrap();
    let (a, b) = (&out.steps[499], &out.steps[999]);
    let measured = (b.v_mps - a.v_mps) / (b.t_s - a.t_s);
    let expected = 2.0 * tau / (rw * inertial_mass);
    let err = measured / expected - 1.0;
    eprintln!(
        "{}: straight-line acceleration engine {measured:.5} m/s^2, closed form {expected:.5} m/s^2 ({:+.3} %)",
        robot.name,
        100.0 * err
    );
    err
}

#[test]
fn casters_of_every_shape_touch_at_their_lowest_point() {
    // Box (rotated rpy = -1.57 0 0, 0.5 mm above the plane): the centre of its bottom face.
    let ros = load("ros_box_caster.urdf");
    assert_eq!(ros.casters.len(), 1);
    let c = &ros.casters[0];
    assert_eq!(c.joint, "caster_back_joint");
    assert!(c.geometry.starts_with("box"), "{}", c.geometry);
    let at = c.contact_m();
    assert_close(at.x, -0.081, 1e-4, "box caster contact x");
    assert_close(at.y, 0.0, 1e-4, "box caster contact y");
    assert_close(at.z, -0.033, 1e-12, "on the wheels' ground plane");
    assert_close(
        c.ground_offset_m,
        0.0005,
        5e-5,
        "box bottom above the plane",
    );
    // Capsules lying along x: the midpoint of their lowest line.
    let two = load("two_rear_casters.urdf");
    let ys: Vec<f64> = two.casters.iter().map(|c| c.contact_m().y).collect();
    assert_eq!(two.casters.len(), 2);
    for c in &two.casters {
        assert!(c.geometry.starts_with("capsule"), "{}", c.geometry);
        assert_close(c.contact_m().x, -0.177, 1e-9, "capsule caster x");
    }
    assert_close(ys[0].abs(), 0.064, 1e-9, "capsule caster |y|");
    assert_close(ys[0] + ys[1], 0.0, 1e-9, "one caster each side");
    // A swivel caster with its wheel (a cylinder): one free caster under the small wheel,
    // 15 mm trailing; and a sphere.
    let fr = load("front_rear_casters.urdf");
    let front = fr
        .casters
        .iter()
        .find(|c| c.joint == "front_caster_swivel_joint")
        .expect("the swivel is the caster's joint");
    assert_eq!(
        front.folded_joints,
        ["front_caster_swivel_joint", "front_caster_wheel_joint"]
    );
    assert!(front.geometry.starts_with("cylinder"), "{}", front.geometry);
    assert_close(front.contact_m().x, 0.185, 1e-9, "swivel caster contact x");
    let rear = fr.casters.iter().find(|c| c.joint == "rear_caster_joint");
    let rear = rear.expect("sphere caster");
    assert_close(rear.contact_m().x, -0.18, 1e-12, "sphere caster contact x");
    assert_close(rear.radius_m, 0.02, 0.0, "a sphere keeps its radius");
    assert!(
        fr.substitutions
            .iter()
            .any(|s| s.contains("front_caster_wheel_joint") && s.contains("held fixed")),
        "{:?}",
        fr.substitutions
    );
    assert!(
        fr.substitutions
            .iter()
            .any(|s| s.contains("4 supports") && s.contains("equal contact stiffness")),
        "{:?}",
        fr.substitutions
    );
    // An STL mesh (a pyramid on its apex): the apex.
    let stl = load("stl_visual.urdf");
    let apex = stl.casters[0].contact_m();
    assert!(stl.casters[0].geometry.contains("caster_cone.stl"));
    assert_close(apex.x, 0.16, 1e-9, "mesh caster apex x");
    assert_close(apex.y, 0.0, 1e-9, "mesh caster apex y");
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
        let r = load(file);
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
    let ros = load("ros_box_caster.urdf");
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
    assert_input_error(&o, "ros_box_caster.urdf", "robot.caster_joint");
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
    assert_input_error(&o, "missing_joint.urdf", "robot.left_wheel_joint");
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
    assert_input_error(&o, "two_axles.urdf", "robot (wheel joints)");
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
    assert_input_error(&o, "two_axles.urdf", "not a differential drive");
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
    assert_input_error(&named, "stl.toml", "[robot]");
}

#[test]
fn a_xacro_file_is_refused_with_the_advice_to_run_xacro() {
    let dir = scratch("robots_xacro");
    let f = dir.join("robot.urdf.xacro");
    std::fs::write(
        &f,
        "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<xacro:property name=\"r\" value=\"0.03\"/>\n<link name=\"base_link\"/>\n</robot>\n",
    )
    .unwrap();
    let o = cosim_env(&["inspect", f.to_str().unwrap()], None);
    assert_input_error(&o, "robot.urdf.xacro", "xacro");
    assert!(stderr(&o).contains("run xacro") || stderr(&o).contains("xacro xacro"));
}

#[test]
fn gallery_static_loads_and_acceleration_match_closed_forms() {
    for (file, accel_mps2) in [
        ("ros_box_caster.urdf", 0.3),
        ("two_rear_casters.urdf", 0.3),
        ("front_rear_casters.urdf", 0.3),
        ("stl_visual.urdf", 0.3),
    ] {
        let r = load(file);
        let worst = static_load_error(&r);
        assert!(worst <= 0.005, "{file}: static load error {worst}");
        let err = acceleration_error(&r, accel_mps2);
        assert!(err.abs() <= 0.005, "{file}: acceleration error {err}");
    }
}

/// RMS of engine minus model normal loads over a run, relative to the weight.
fn normal_load_rms_rel(s: &Scenario) -> [f64; 3] {
    let res = run_scenario(s, |_, _| {}).unwrap();
    let w = s.params().mass_kg * s.params().gravity_mps2;
    let rms = res.comparison.normal_load_rms_n.map(|v| v / w);
    eprintln!(
        "{} ({} casters): normal-load RMS engine vs model {:.4?} N = {:.3?} % of m g; static error {:.3} %",
        s.name,
        s.robot.casters.len(),
        res.comparison.normal_load_rms_n,
        rms.map(|v| 100.0 * v),
        100.0 * res.comparison.static_load_error_rel
    );
    rms
}

/// Tolerance of the four-support robot's normal loads in motion, RMS relative to m g. Not as
/// tight as three supports (measured 0.003 N RMS there): the engine's split drifts towards the
/// sliding casters in proportion to speed and step while the wheels roll.
pub const FOUR_SUPPORT_RMS_TOL: f64 = 0.003;

/// Tolerance of the same robot's normal loads on three supports, RMS relative to m g.
pub const THREE_SUPPORT_RMS_TOL: f64 = 0.0005;

/// Normal-load RMS (engine vs model, relative to m g) of `gallery_front_rear_casters` on its
/// four supports and on three (only the front caster named), with `engine` applied to both.
pub fn four_and_three_support_rms(engine: impl Fn(&mut EngineSettings)) -> ([f64; 3], [f64; 3]) {
    let mut s4 = Scenario::load(&root().join("scenarios/gallery_front_rear_casters.toml")).unwrap();
    assert_eq!(s4.robot.casters.len(), 2);
    // The same robot and path on three supports: only the front caster named.
    let text = std::fs::read_to_string(&s4.path).unwrap().replacen(
        "caster_joints = [\"front_caster_swivel_joint\", \"rear_caster_joint\"]",
        "caster_joints = [\"front_caster_swivel_joint\"]",
        1,
    );
    assert!(text.contains("caster_joints = [\"front_caster_swivel_joint\"]"));
    let dir = scratch("robots_three_point");
    let three = dir.join("three.toml");
    std::fs::write(
        &three,
        text.replace("../urdf/", &format!("{}/urdf/", root().display())),
    )
    .unwrap();
    let mut s3 = Scenario::load(&three).unwrap();
    assert_eq!(s3.robot.casters.len(), 1);
    engine(&mut s4.engine);
    engine(&mut s3.engine);
    (normal_load_rms_rel(&s4), normal_load_rms_rel(&s3))
}

#[test]
fn four_supports_follow_the_equal_stiffness_rule_in_motion() {
    let (rms4, rms3) = four_and_three_support_rms(|_| {});
    for k in 0..3 {
        assert!(
            rms4[k] <= FOUR_SUPPORT_RMS_TOL,
            "support {k}: 4-point RMS {:.3} % of m g (3-point {:.3} %)",
            100.0 * rms4[k],
            100.0 * rms3[k]
        );
        assert!(
            rms3[k] <= THREE_SUPPORT_RMS_TOL,
            "support {k}: 3-point RMS {:.3} % of m g",
            100.0 * rms3[k]
        );
    }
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
fn the_engine_split_of_four_supports_converges_to_the_rule_as_the_substep_shrinks() {
    let r = load("front_rear_casters.urdf").with_isotropic_wheels();
    let model = normal_loads(&r.params(), 0.0, 0.0, 0.0, 0.0);
    let model: Vec<f64> = [model.normal_n[0], model.normal_n[1]]
        .into_iter()
        .chain(model.caster_n[..2].iter().copied())
        .collect();
    let worst = |iters: usize| {
        let s = EngineSettings {
            solver_iterations: iters,
            ..EngineSettings::default()
        };
        let c = settle_report(&r, MU, &s, DT);
        let engine = [c.static_normal_n[0], c.static_normal_n[1]]
            .into_iter()
            .chain(c.caster_static_normal_n.iter().copied());
        engine
            .zip(&model)
            .map(|(e, m)| (e / m - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let errors: Vec<f64> = [1, 4, 16].map(worst).to_vec();
    eprintln!(
        "four supports, 1 ms step, 1 / 4 / 16 solver iterations: worst static load error {:.3?} %",
        errors.iter().map(|e| 100.0 * e).collect::<Vec<_>>()
    );
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    assert!(errors[2] < 0.001, "{errors:?}");
}

#[test]
fn resolved_meshes_are_drawn_in_the_recording_and_missing_ones_are_not_fatal() {
    let dir = scratch("robots_recording");
    let scenario = |package_path: &str| {
        format!(
            "name = \"stl\"\n[robot]\nurdf = {:?}\n{package_path}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.3, 0.0], [0.6, 0.0], [0.9, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\n",
            gallery("stl_visual.urdf").to_str().unwrap()
        )
    };
    let urdf_dir = root().join("urdf");
    let urdf_dir = urdf_dir.to_str().unwrap();
    let in_scenario = format!("package_path = [{urdf_dir:?}]");
    // The package root in `[robot]`, on the command line, or nowhere.
    for (name, package_path, option, deck_drawn) in [
        ("found", in_scenario.as_str(), None, true),
        ("option", "", Some(urdf_dir), true),
        ("missing", "", None, false),
    ] {
        let f = dir.join(format!("{name}.toml"));
        std::fs::write(&f, scenario(package_path)).unwrap();
        let out = dir.join(name);
        let mut args = vec!["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()];
        if let Some(p) = option {
            args.extend(["--package-path", p]);
        }
        let o = cosim_env(&args, None);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert_eq!(
            stderr(&o).matches("warning:").count(),
            usize::from(!deck_drawn),
            "{}",
            stderr(&o)
        );
        if cfg!(feature = "record") {
            let rrd = std::fs::read(out.join("recording.rrd")).unwrap();
            let has = |needle: &str| rrd.windows(needle.len()).any(|w| w == needle.as_bytes());
            // The STL bytes are in the recording (its header survives the compression).
            assert_eq!(has("solid deck"), deck_drawn, "{name}: the deck's STL");
        }
    }
    // A collision mesh that does not resolve: detection skips it with a warning (here leaving no
    // caster, an input error); named, the caster's mesh is an input error naming the element.
    let copy = dir.join("moved.urdf");
    std::fs::copy(gallery("stl_visual.urdf"), &copy).unwrap();
    let copy = copy.to_str().unwrap();
    let o = cosim_env(&["inspect", copy], None);
    assert_input_error(&o, "moved.urdf", "robot (caster joints)");
    assert!(stderr(&o).contains("caster_cone.stl"), "{}", stderr(&o));
    let o = cosim_env(&["inspect", copy, "--caster-joint", "caster_joint"], None);
    assert_input_error(&o, "moved.urdf", "link 'caster_link'.collision.mesh");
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
    assert_input_error(&o, "both.toml", "robot.caster_joints");
    let five = write(
        "five.toml",
        base("caster_joints = [\"a\", \"b\", \"c\", \"d\", \"e\"]"),
    );
    let o = cosim_env(&["inspect", five.to_str().unwrap()], None);
    assert_input_error(&o, "five.toml", "robot.caster_joints");
    let twice = write(
        "twice.toml",
        base("caster_joints = [\"caster_back_left_joint\", \"caster_back_left_joint\"]"),
    );
    let o = cosim_env(&["inspect", twice.to_str().unwrap()], None);
    assert_input_error(&o, "twice.toml", "robot.caster_joints[1]");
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
        let four = load(file).casters.len() > 1;
        let scenario = format!(
            "name = {:?}\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.4, 0.1], [0.8, 0.0], [1.2, -0.1], [1.6, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\ndt_s = {}\n[engine]\ndrive = \"feedforward_pi\"\npi_kp_nm_per_radps = 0.005\npi_ki_nm_per_rad = 0.05\n[tolerances]\nmax_static_load_error_rel = 0.005\nmax_path_divergence_m = 0.02\nmax_normal_load_rms_n = {}\n",
            file.trim_end_matches(".urdf"),
            urdf.to_str().unwrap(),
            if four { 0.0005 } else { 0.001 },
            0.003 * load(file).params().mass_kg * 9.81,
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

#[test]
fn the_caster_stand_ins_leave_the_whole_robot_unchanged_take_a_share_or_are_refused() {
    use cosim::model::RigidPart;
    let r = load("front_rear_casters.urdf");
    let stand_ins = r.caster_stand_ins();
    let rest = r.chassis.without(&stand_ins);
    let back = RigidPart::combine(std::iter::once(&rest).chain(&stand_ins));
    assert_close(back.mass_kg, r.chassis.mass_kg, 1e-12, "mass");
    assert!((back.com_m - r.chassis.com_m).norm() < 1e-12, "CoM");
    assert!(
        (back.inertia_kgm2 - r.chassis.inertia_kgm2).norm() < 1e-12,
        "inertia"
    );
    // A chassis lighter than the stand-in it would give up at a wheel's mass: the stand-in gets
    // the share that keeps a quarter of the chassis's mass (stated), the loads are determinate.
    let dir = scratch("robots_light_chassis");
    let f = dir.join("light.urdf");
    let good = std::fs::read_to_string(urdf()).unwrap();
    std::fs::write(
        &f,
        good.replacen("<mass value=\"9.870\"/>", "<mass value=\"0.2\"/>", 1),
    )
    .unwrap();
    let o = cosim_env(&["inspect", f.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(
            "substitution: caster stand-ins: 0.1500 kg each, 0.566 of a wheel's 0.2650 kg"
        ),
        "{}",
        stdout(&o)
    );
    // A flat chassis inertia (ixx + iyy = izz: no mass off its plane) cannot give up any: refused
    // on the link's inertia, with what to change.
    let f = dir.join("flat.urdf");
    let flat = good.replacen(
        "<inertia ixx=\"0.114\" ixy=\"-0.001\" ixz=\"-0.004\" iyy=\"0.126\" iyz=\"0.007\" izz=\"0.131\"/>",
        "<inertia ixx=\"0.05\" ixy=\"0\" ixz=\"0\" iyy=\"0.07\" iyz=\"0\" izz=\"0.12\"/>",
        1,
    );
    assert_ne!(flat, good);
    std::fs::write(&f, flat).unwrap();
    let o = cosim_env(&["inspect", f.to_str().unwrap()], None);
    assert_input_error(&o, "flat.urdf", "link 'base_link'.inertial.inertia");
    assert!(
        stderr(&o).contains("give the link the inertia of its geometry"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_equal_stiffness_rule_is_equilibrium_plus_loads_linear_in_position() {
    use cosim::model::split_loads;
    // Three supports: the statically determinate answer (caster at x = 0.2, CoM at d = 0.05).
    let (w, l) = (100.0, 0.15);
    let three = split_loads(&[[0.0, l], [0.0, -l], [0.2, 0.0]], w, w * 0.05, 0.0);
    assert_close(three[2], w * 0.05 / 0.2, 1e-12, "caster load");
    assert_close(three[0], 0.5 * (w - three[2]), 1e-12, "wheel load");
    // A diamond (front and rear caster): equilibrium, and loads affine in x (equal slopes).
    let pts = [[0.0, l], [0.0, -l], [0.185, 0.0], [-0.18, 0.0]];
    let (d, e) = (0.021, 0.01);
    let n = split_loads(&pts, w, w * d, w * e);
    let sum: f64 = n.iter().sum();
    let mx: f64 = pts.iter().zip(n).map(|(p, n)| p[0] * n).sum();
    let my: f64 = pts.iter().zip(n).map(|(p, n)| p[1] * n).sum();
    assert_close(sum, w, 1e-12, "vertical balance");
    assert_close(mx, w * d, 1e-12, "pitch balance");
    assert_close(my, w * e, 1e-12, "roll balance");
    let axle = 0.5 * (n[0] + n[1]);
    assert_close(
        (n[2] - axle) / 0.185,
        (n[3] - axle) / -0.18,
        1e-9,
        "one slope in x",
    );
    assert!(n[4] == 0.0 && n[5] == 0.0, "unused entries");
    // Collinear supports fix no plane.
    assert!(split_loads(&[[0.0, l], [0.0, -l], [0.0, 0.0]], w, 0.0, 0.0)[0].is_nan());
}

/// A measurement, not a gate (`cargo test measure_rolling_drift -- --ignored --nocapture`): on four
/// supports the engine moves load from the rolling wheels to the sliding casters in proportion to
/// (v dt)², consistent with rapier following a wheel's contact point in the wheel's rotating frame
/// through the substeps of a step. Measured at 1 ms: +0.010, +0.041, +0.163, +0.651 N on the
/// casters at 0.1, 0.2, 0.4, 0.8 m/s; at 0.5 ms a quarter of that.
#[test]
#[ignore]
fn measure_rolling_drift() {
    let r = load("front_rear_casters.urdf").with_isotropic_wheels();
    for dt in [0.001, 0.0005] {
        for v in [0.0, 0.1, 0.2, 0.4, 0.8] {
            let commands: Vec<DriveCommand> = (1..=(1.0 / dt) as usize)
                .map(|k| DriveCommand {
                    t_s: k as f64 * dt,
                    tau_ff_nm: [0.0, 0.0],
                    wheel_speed_ref_radps: [0.0; 2],
                    reference_position_m: [0.0; 2],
                })
                .collect();
            let s = EngineSettings::default();
            let start = StartState {
                v_mps: v,
                ..StartState::default()
            };
            let out = run(&r, MU, &s, dt, &start, &commands, |_, _| {}).unwrap();
            let n = out.steps.len();
            let tail = &out.steps[n / 2..];
            let mean =
                |k: usize| tail.iter().map(|s| s.normal_n[k]).sum::<f64>() / tail.len() as f64;
            eprintln!(
                "dt {dt} v {v}: wheels {:.4} {:.4} casters {:.4} end v {:.3}",
                mean(0),
                mean(1),
                mean(2),
                out.steps[n - 1].v_mps
            );
        }
    }
}
