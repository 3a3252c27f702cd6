//! Robots as published (issue 19, items 3, 7, 8, 9), through the binary on gallery robots
//! written for the tests: heavy wheels on a light chassis (the caster stand-ins' share), wheels
//! that collide as meshes, COLLADA visuals in the recording, and the plausibility report on
//! placeholder inertias.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;

fn gallery(name: &str) -> PathBuf {
    root().join("urdf/gallery").join(name)
}

/// `cosim` run from the repository root without `ROS_PACKAGE_PATH`.
fn cosim_clean(args: &[&str]) -> Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"));
    cmd.args(args)
        .current_dir(root())
        .env_remove("ROS_PACKAGE_PATH");
    cmd.output().expect("the cosim binary runs")
}

/// `cosim inspect FILE`, which must succeed; returns stdout and stderr.
#[track_caller]
fn inspect_ok(file: &Path) -> (String, String) {
    let o = cosim_clean(&["inspect", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}: {}", file.display(), stderr(&o));
    (stdout(&o), stderr(&o))
}

#[track_caller]
fn assert_input_error(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "does not say {n:?}: {err}");
    }
    err
}

/// The engine-vs-model relative errors of every static load `inspect` prints, %.
fn static_load_errors_pct(out: &str) -> Vec<(String, f64)> {
    out.lines()
        .filter(|l| l.trim_start().starts_with("static load ") && l.contains(" model "))
        .map(|l| {
            let pct = l.rsplit_once('(').unwrap().1.trim_end_matches(" %)");
            (l.trim().to_string(), pct.parse::<f64>().unwrap())
        })
        .collect()
}

/// A scenario file in `dir` that drives `urdf` along a gentle S-bend (the wheel-speed PI on).
fn scenario(dir: &Path, name: &str, urdf: &Path, dt_s: f64) -> PathBuf {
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
fn run_ok(scenario: &Path, out: &Path) -> String {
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

fn summary(out: &Path) -> serde_json::Value {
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
    // (softer casters): the engine left the rear caster unloaded (0 N against the rule's 23.7 N).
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
            "link 'base_link'.inertial.mass",
            "can give only 0.18",
            "Name a determinate set of casters",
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

// ---- item 7: mesh wheel collisions ----------------------------------------------------------

#[test]
fn a_mesh_wheel_collision_gives_its_cylinder_from_the_mesh_extent_about_the_axle() {
    let (out, _) = inspect_ok(&gallery("mesh_wheels.urdf"));
    // tyre.stl: a 72-segment cylinder r = 0.06 m, width 0.04 m (f32 vertices).
    assert!(
        out.contains("wheel radius r              0.0600 m"),
        "{out}"
    );
    for side in ["l", "r"] {
        assert!(
            out.contains(&format!(
                "substitution: wheel '{side}_wheel_link': its collision mesh "
            )),
            "{out}"
        );
    }
    assert!(
        out.contains("is taken as a cylinder r = 0.0600 m (the largest distance of a vertex from the joint axis), width 0.0400 m"),
        "{out}"
    );
    for (line, pct) in static_load_errors_pct(&out) {
        assert!(pct.abs() <= 0.5, "{line}");
    }
    assert!(
        out.contains("wheel radius                0.0600 m"),
        "{out}"
    );
    let dir = scratch("robot_physics_mesh_wheels");
    let f = scenario(&dir, "mesh_wheels", &gallery("mesh_wheels.urdf"), 0.001);
    run_ok(&f, &dir.join("out"));
    let s = summary(&dir.join("out"));
    assert_close(
        s["robot"]["params"]["wheel_radius_m"].as_f64().unwrap(),
        0.06,
        1e-6,
        "wheel radius from the mesh",
    );
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(
        report.contains("is taken as a cylinder r = 0.0600 m"),
        "{report}"
    );
}

/// A copy of `stl_visual.urdf` with its meshes in `dir`, the caster's collision line edited by
/// `edit`, and the caster mesh replaced by `caster_stl` when given.
fn stl_visual_copy(
    dir: &Path,
    edit: impl Fn(&str) -> String,
    caster_stl: Option<&[u8]>,
) -> PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    for m in ["deck.stl", "caster_cone.stl"] {
        std::fs::copy(gallery("meshes").join(m), dir.join("meshes").join(m)).unwrap();
    }
    if let Some(bytes) = caster_stl {
        std::fs::write(dir.join("meshes/caster_cone.stl"), bytes).unwrap();
    }
    let f = dir.join("robot.urdf");
    let text = std::fs::read_to_string(gallery("stl_visual.urdf")).unwrap();
    std::fs::write(&f, edit(&text)).unwrap();
    f
}

#[test]
fn a_truncated_stl_or_a_nan_mesh_scale_says_which_file_and_what_is_wrong() {
    // A binary STL cut short: detection leaves the caster out and the refusal says why.
    let tyre = std::fs::read(gallery("meshes/tyre.stl")).unwrap();
    let dir = scratch("robot_physics_truncated_stl");
    let f = stl_visual_copy(&dir, |t| t.to_string(), Some(&tyre[..1000]));
    let o = cosim_clean(&["inspect", f.to_str().unwrap()]);
    assert_input_error(
        &o,
        &[
            "robot.urdf",
            "no caster",
            "caster_cone.stl: a binary STL whose header counts 288 triangles is 84 + 50 x 288 = 14484 bytes, this file has 1000 (truncated?)",
        ],
    );
    // Named, the same file is the caster's error.
    let o = cosim_clean(&[
        "inspect",
        f.to_str().unwrap(),
        "--caster-joint",
        "caster_joint",
    ]);
    assert_input_error(&o, &["link 'caster_link'.collision.mesh", "truncated?"]);
    // A NaN scale on the caster's collision mesh.
    let dir = scratch("robot_physics_nan_scale");
    let f = stl_visual_copy(
        &dir,
        |t| {
            let visual = "<geometry><mesh filename=\"meshes/caster_cone.stl\"/></geometry>\n    </collision>";
            assert!(t.contains(visual), "the gallery file changed");
            t.replace(
                visual,
                "<geometry><mesh filename=\"meshes/caster_cone.stl\" scale=\"NaN 1 1\"/></geometry>\n    </collision>",
            )
        },
        None,
    );
    let o = cosim_clean(&["inspect", f.to_str().unwrap()]);
    assert_input_error(
        &o,
        &[
            "no caster",
            "link 'caster_link'.collision[0].geometry.mesh.scale",
            "got [NaN, 1.0, 1.0]",
        ],
    );
}

// ---- item 8: COLLADA visuals ----------------------------------------------------------------

#[test]
fn collada_visuals_are_drawn_and_an_undrawable_one_is_said_so_truthfully() {
    let (out, err) = inspect_ok(&gallery("dae_visuals.urdf"));
    assert!(!out.contains("warning"), "{out}");
    assert!(!err.contains("warning"), "{err}");
    let dir = scratch("robot_physics_dae");
    let f = scenario(&dir, "dae_visuals", &gallery("dae_visuals.urdf"), 0.001);
    let err = run_ok(&f, &dir.join("out"));
    assert!(!err.contains("warning"), "{err}");
    assert_eq!(
        dir.join("out/recording.rrd").is_file(),
        cfg!(feature = "record")
    );
    // Broken COLLADA files: the body (a cylinder collision) is drawn as its collision; the bumper
    // (COLLADA visual and collision) is not drawn at all, and the warning says so.
    let copy = dir.join("broken");
    std::fs::create_dir_all(copy.join("meshes")).unwrap();
    std::fs::write(copy.join("meshes/body.dae"), "<COLLADA>cut").unwrap();
    std::fs::write(copy.join("meshes/bumper.dae"), "not xml").unwrap();
    let urdf = copy.join("dae_visuals.urdf");
    std::fs::copy(gallery("dae_visuals.urdf"), &urdf).unwrap();
    let (_, err) = inspect_ok(&urdf);
    let warning = err
        .lines()
        .find(|l| l.contains("mesh visual(s) not found or not drawable"))
        .unwrap_or_else(|| panic!("no warning: {err}"));
    assert!(warning.contains("2 mesh visual(s)"), "{warning}");
    assert!(
        warning.contains("link 'base_link': ")
            && warning.contains("body.dae: not a readable COLLADA file"),
        "{warning}"
    );
    assert!(
        warning.contains("drawn as its 1 collision shape(s) instead"),
        "{warning}"
    );
    assert!(
        warning.contains("link 'bumper': ")
            && warning.contains("not drawn: its collision cannot be drawn either"),
        "{warning}"
    );
}

// ---- item 9: plausibility -------------------------------------------------------------------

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
