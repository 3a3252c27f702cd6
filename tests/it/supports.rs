//! Wheels and casters as supports, through the binary on gallery robots written for the tests:
//! heavy wheels on a light chassis (the caster stand-ins' share), one to four casters of any
//! shape (where they touch, static loads and acceleration against closed forms), the
//! equal-stiffness rule of four supports (in line or not, in motion, as the substep shrinks).

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;
use crate::urdf_refusals::{inspect, ok};
use cosim::backend::{run, settle_report};
use cosim::dynamics::normal_loads;
use cosim::engine::{DriveCommand, EngineSettings, StartState};
use cosim::model::Robot;
use cosim::pipeline::run_scenario;
use cosim::scenario::Scenario;

/// `cosim` run from the repository root without `ROS_PACKAGE_PATH`.
pub fn cosim_clean(args: &[&str]) -> Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"));
    cmd.args(args)
        .current_dir(root())
        .env_remove("ROS_PACKAGE_PATH");
    cmd.output().expect("the cosim binary runs")
}

/// `cosim inspect FILE`, which must succeed; returns stdout and stderr.
#[track_caller]
pub fn inspect_ok(file: &Path) -> (String, String) {
    let o = cosim_clean(&["inspect", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}: {}", file.display(), stderr(&o));
    (stdout(&o), stderr(&o))
}

#[track_caller]
pub fn assert_input_error(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "does not say {n:?}: {err}");
    }
    err
}

/// The engine-vs-model relative errors of every static load `inspect` prints, %.
pub fn static_load_errors_pct(out: &str) -> Vec<(String, f64)> {
    out.lines()
        .filter(|l| l.trim_start().starts_with("static load ") && l.contains(" model "))
        .map(|l| {
            let pct = l.rsplit_once('(').unwrap().1.trim_end_matches(" %)");
            (l.trim().to_string(), pct.parse::<f64>().unwrap())
        })
        .collect()
}

/// A scenario file in `dir` that drives `urdf` along a gentle S-bend (the wheel-speed PI on).
pub fn scenario(dir: &Path, name: &str, urdf: &Path, dt_s: f64) -> PathBuf {
    let f = dir.join(format!("{name}.toml"));
    std::fs::write(
        &f,
        format!(
            "name = {name:?}\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.4, 0.1], [0.8, 0.0], [1.2, -0.1], [1.6, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\ndt_s = {dt_s}\n[engine]\ndrive = \"feedforward_pi\"\npi_kp_nm_per_radps = 0.005\npi_ki_nm_per_rad = 0.05\n[tolerances]\nmax_static_load_error_rel = 0.005\nmax_path_divergence_m = 0.02\n",
            urdf.to_str().unwrap()
        ),
    )
    .unwrap();
    f
}

/// `cosim run SCENARIO --out DIR`, which must succeed; returns stderr.
#[track_caller]
pub fn run_ok(scenario: &Path, out: &Path) -> String {
    let o = cosim_clean(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "{}: {}\n{}",
        scenario.display(),
        stdout(&o),
        stderr(&o)
    );
    stderr(&o)
}

pub fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

// ---- item 3: heavy wheels -------------------------------------------------------------------

#[test]
fn heavy_wheels_load_with_a_stated_stand_in_share_and_static_loads_match_the_closed_form() {
    let (out, _) = inspect_ok(&gallery("heavy_wheels.urdf"));
    // 2 x 3.34 kg of stand-ins would leave the 10 kg chassis a third of its mass and a negative
    // second moment: they get the share that keeps half of both.
    let sub = out
        .lines()
        .find(|l| l.contains("substitution: caster stand-ins:"))
        .unwrap_or_else(|| panic!("no stand-in substitution: {out}"));
    assert!(sub.contains("of a wheel's 3.3400 kg"), "{sub}");
    let share: f64 = sub
        .split(" kg each, ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(share > 0.1 && share < 1.0, "share {share}: {sub}");
    // Two casters mirrored under a CoM on the x-z plane are determinate: their softer contacts
    // leave the split at the closed form.
    let errors = static_load_errors_pct(&out);
    assert_eq!(errors.len(), 5, "{out}");
    for (line, pct) in &errors {
        assert!(pct.abs() <= 0.5, "{line}");
    }
    eprintln!("heavy_wheels: share {share}\n{errors:#?}");
    // The shipped gallery robots of four supports keep stand-ins of a full wheel's mass (equal
    // stiffness); a robot of one caster carries it as a collider of the chassis
    // (`engine.casters = "auto"`: three supports are determinate).
    for (file, stated) in [
        (
            "front_rear_casters.urdf",
            "(a wheel's mass, so that every support has the same contact stiffness",
        ),
        (
            "two_rear_casters.urdf",
            "(a wheel's mass, so that every support has the same contact stiffness",
        ),
        ("ros_box_caster.urdf", "a collider of the chassis body"),
    ] {
        let (out, _) = inspect_ok(&gallery(file));
        assert!(!out.contains("caster stand-ins:"), "{file}: {out}");
        assert!(out.contains(stated), "{file}: {out}");
    }
}

#[test]
fn heavy_wheels_on_an_indeterminate_support_are_refused_with_a_way_on() {
    // The same robot with one caster in front and one behind: four supports in a line, whose
    // split depends on the contact stiffness. Measured with stand-ins of 0.185 of a wheel's mass
    // (softer casters): the engine left the rear caster unloaded (0 N against the equal-stiffness
    // rule's 23.7 N); split by the stiffnesses the engine has, the model unloads it too, and the
    // robot is refused on that support with the reason and the ways on.
    let dir = scratch("robot_physics_heavy_front_rear");
    let f = dir.join("heavy_front_rear.urdf");
    let text = std::fs::read_to_string(gallery("heavy_wheels.urdf")).unwrap();
    let moved = text
        .replace(
            "origin xyz=\"0.30 0.13 0.075\"",
            "origin xyz=\"0.30 0 0.075\"",
        )
        .replace(
            "origin xyz=\"0.30 -0.13 0.075\"",
            "origin xyz=\"-0.22 0 0.075\"",
        );
    assert_ne!(moved, text);
    std::fs::write(&f, moved).unwrap();
    let o = cosim_clean(&["inspect", f.to_str().unwrap()]);
    assert_input_error(
        &o,
        &[
            "heavy_front_rear.urdf",
            "inertial.origin (CoM)",
            "less than 2 % of the weight",
            "each caster's contact 0.18",
            "name a determinate set of casters",
        ],
    );
    // The way on: name the front caster alone (three supports, determinate).
    let o = cosim_clean(&[
        "inspect",
        f.to_str().unwrap(),
        "--caster-joint",
        "left_caster_swivel",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (line, pct) in static_load_errors_pct(&stdout(&o)) {
        assert!(pct.abs() <= 0.5, "{line}");
    }
}

#[test]
fn heavy_wheels_run_and_hold_their_gates() {
    let dir = scratch("robot_physics_heavy_run");
    let f = scenario(&dir, "heavy_wheels", &gallery("heavy_wheels.urdf"), 0.0005);
    run_ok(&f, &dir.join("out"));
    let s = summary(&dir.join("out"));
    let subs = s["robot"]["substitutions"].as_array().unwrap();
    assert!(
        subs.iter()
            .any(|v| v.as_str().unwrap().starts_with("caster stand-ins:")),
        "{subs:?}"
    );
    assert_eq!(s["verdict"], "pass", "{}", s["comparison"]);
}

// ---- item 7: mesh wheel collisions ----------------------------------------------------------

// ---- item 8: COLLADA visuals ----------------------------------------------------------------

// ---- item 9: plausibility -------------------------------------------------------------------

#[test]
fn the_chassis_left_after_the_stand_ins_is_always_a_valid_rigid_body() {
    use cosim::model::{JointNames, RigidPart, load_robot};
    // Every gallery robot, and chassis 1x..1/8x as heavy as the heavy-wheel robot's (same
    // inertia per kg): what the chassis keeps has >= 1/4 of its mass and a positive-definite
    // inertia that satisfies the triangle inequalities, and the whole robot is unchanged.
    let text = std::fs::read_to_string(gallery("heavy_wheels.urdf")).unwrap();
    let dir = scratch("robot_physics_chassis_valid");
    let mut robots: Vec<PathBuf> = [
        "ros_box_caster.urdf",
        "two_rear_casters.urdf",
        "front_rear_casters.urdf",
        "heavy_wheels.urdf",
        "mesh_wheels.urdf",
        "dae_visuals.urdf",
        "placeholder_inertia.urdf",
    ]
    .iter()
    .map(|f| gallery(f))
    .collect();
    for k in [2.0, 4.0, 8.0] {
        let f = dir.join(format!("light_{k}.urdf"));
        let light = text.replace(
            "<mass value=\"10.0\"/>",
            &format!("<mass value=\"{}\"/>", 10.0 / k),
        );
        // The box inertia scales with the mass.
        let light = light
            .replace("ixx=\"0.12933\"", &format!("ixx=\"{:.6}\"", 0.12933 / k))
            .replace("iyy=\"0.16833\"", &format!("iyy=\"{:.6}\"", 0.16833 / k))
            .replace("izz=\"0.25500\"", &format!("izz=\"{:.6}\"", 0.255 / k));
        std::fs::write(&f, light).unwrap();
        robots.push(f);
    }
    for f in robots {
        let r = load_robot(&f, &JointNames::default())
            .unwrap_or_else(|e| panic!("{}: {e:#}", f.display()));
        let stand_ins = r.caster_stand_ins();
        let rest = r.chassis.without(&stand_ins);
        assert!(
            rest.mass_kg >= 0.25 * r.chassis.mass_kg - 1e-12,
            "{}",
            f.display()
        );
        let mut p: Vec<f64> = rest
            .inertia_kgm2
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        p.sort_by(f64::total_cmp);
        assert!(
            p[0] > 0.0 && p[0] + p[1] >= p[2],
            "{}: principal moments {p:?}",
            f.display()
        );
        let back = RigidPart::combine(std::iter::once(&rest).chain(&stand_ins));
        assert!(
            (back.inertia_kgm2 - r.chassis.inertia_kgm2).norm() < 1e-9,
            "{}",
            f.display()
        );
        eprintln!(
            "{}: stand-in share {:.3}",
            f.file_name().unwrap().to_string_lossy(),
            r.caster_stand_in_scale()
        );
    }
}

const MU: f64 = 0.355;
const DT: f64 = 0.001;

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
    let c = settle_report(&r, MU, &settings_for(robot), DT).unwrap();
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
    let ros = load_gallery("ros_box_caster.urdf");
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
    let two = load_gallery("two_rear_casters.urdf");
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
    let fr = load_gallery("front_rear_casters.urdf");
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
    let stl = load_gallery("stl_visual.urdf");
    let apex = stl.casters[0].contact_m();
    assert!(stl.casters[0].geometry.contains("caster_cone.stl"));
    assert_close(apex.x, 0.16, 1e-9, "mesh caster apex x");
    assert_close(apex.y, 0.0, 1e-9, "mesh caster apex y");
}

#[test]
fn gallery_static_loads_and_acceleration_match_closed_forms() {
    for (file, accel_mps2) in [
        ("ros_box_caster.urdf", 0.3),
        ("two_rear_casters.urdf", 0.3),
        ("front_rear_casters.urdf", 0.3),
        ("stl_visual.urdf", 0.3),
    ] {
        let r = load_gallery(file);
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
fn the_engine_split_of_four_supports_converges_to_the_rule_as_the_substep_shrinks() {
    let r = load_gallery("front_rear_casters.urdf").with_isotropic_wheels();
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
        let c = settle_report(&r, MU, &s, DT).unwrap();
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
fn the_caster_stand_ins_leave_the_whole_robot_unchanged_take_a_share_or_are_refused() {
    use cosim::model::RigidPart;
    let r = load_gallery("front_rear_casters.urdf");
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
    assert_input_error_naming(&o, "flat.urdf", "link 'base_link'.inertial.inertia");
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
    let three = split_loads(
        &[[0.0, l], [0.0, -l], [0.2, 0.0]],
        &[1.0; 3],
        w,
        w * 0.05,
        0.0,
    );
    assert_close(three[2], w * 0.05 / 0.2, 1e-12, "caster load");
    assert_close(three[0], 0.5 * (w - three[2]), 1e-12, "wheel load");
    // A diamond (front and rear caster): equilibrium, and loads affine in x (equal slopes).
    let pts = [[0.0, l], [0.0, -l], [0.185, 0.0], [-0.18, 0.0]];
    let (d, e) = (0.021, 0.01);
    let n = split_loads(&pts, &[1.0; 6], w, w * d, w * e);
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
    assert!(split_loads(&[[0.0, l], [0.0, -l], [0.0, 0.0]], &[1.0; 3], w, 0.0, 0.0)[0].is_nan());
}

/// A measurement, not a gate (`cargo test measure_rolling_drift -- --ignored --nocapture`): on four
/// supports the engine moves load from the rolling wheels to the sliding casters in proportion to
/// (v dt)², consistent with rapier following a wheel's contact point in the wheel's rotating frame
/// through the substeps of a step. Measured at 1 ms: +0.010, +0.041, +0.163, +0.651 N on the
/// casters at 0.1, 0.2, 0.4, 0.8 m/s; at 0.5 ms a quarter of that.
#[test]
#[ignore]
fn measure_rolling_drift() {
    let r = load_gallery("front_rear_casters.urdf").with_isotropic_wheels();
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
