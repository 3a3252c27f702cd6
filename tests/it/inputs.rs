//! Bad input ends with a message naming the file and the field, exit code 2, and no panic.

use std::path::Path;

use crate::common::*;

#[track_caller]
pub fn expect_input_error(args: &[&str], file: &str, field: &str) {
    let o = cosim(args, &root());
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit code for {args:?}; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "panic for {args:?}: {err}");
    assert!(
        err.contains(file),
        "message for {args:?} does not name the file {file}: {err}"
    );
    assert!(
        err.contains(field),
        "message for {args:?} does not name {field:?}: {err}"
    );
}

pub fn write_named(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn scenario(urdf_line: &str, trajectory: &str) -> String {
    format!(
        "name = \"t\"\n[robot]\n{urdf_line}\n[friction]\nmu = 0.355\n[trajectory]\n{trajectory}\n"
    )
}

#[test]
fn bad_scenarios_are_rejected_with_the_field_named() {
    let dir = scratch("bad_scenario");
    let u = format!("urdf = {:?}", urdf().to_str().unwrap());
    let pts = "points_m = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0], [3.0, 0.5]]";
    let cases: Vec<(&str, String, &str)> = vec![
        ("malformed.toml", "name = \n[robot".to_string(), "toml"),
        (
            "unknown_key.toml",
            scenario(&u, &format!("{pts}\nspeed = 1.0")),
            "unknown field `speed`",
        ),
        (
            "nan.toml",
            scenario(&u, &format!("{pts}\ncruise_speed_mps = nan")),
            "trajectory.cruise_speed_mps",
        ),
        (
            "negative_speed.toml",
            scenario(&u, &format!("{pts}\ncruise_speed_mps = -0.2")),
            "trajectory.cruise_speed_mps",
        ),
        (
            "degree.toml",
            scenario(&u, &format!("{pts}\ndegree = 7")),
            "trajectory.degree",
        ),
        (
            "few_points.toml",
            scenario(&u, "points_m = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]"),
            "trajectory.points_m",
        ),
        (
            "repeated.toml",
            scenario(
                &u,
                "points_m = [[0.0, 0.0], [1.0, 0.5], [1.0, 0.5], [2.0, 0.0], [3.0, 0.1]]",
            ),
            "trajectory.points_m[2]",
        ),
        (
            "missing_urdf.toml",
            scenario("urdf = \"nowhere.urdf\"", pts),
            "robot.urdf",
        ),
        (
            "wrong_type.toml",
            scenario(&u, &format!("{pts}\ndegree = \"three\"")),
            "trajectory.degree",
        ),
        (
            "stiff_contact.toml",
            scenario(&u, pts) + "[engine]\ncontact_frequency_hz = 400\n",
            "engine.contact_frequency_hz",
        ),
        (
            "payload.toml",
            scenario(&u, pts) + "[payload]\nmass_kg = 5.0\nposition_m = [-0.4, 0.0, 0.05]\n",
            "payload.position_m",
        ),
    ];
    for (name, text, field) in &cases {
        let f = write_named(&dir, name, text);
        expect_input_error(
            &["run", &f, "--out", dir.join("out").to_str().unwrap()],
            name,
            field,
        );
    }
    expect_input_error(
        &["run", "no/such/scenario.toml"],
        "no/such/scenario.toml",
        "cannot read",
    );
    expect_input_error(
        &["friction", "no/such/data.toml"],
        "no/such/data.toml",
        "cannot read",
    );
}

#[test]
fn a_failed_run_leaves_existing_outputs_untouched() {
    let dir = scratch("untouched");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("summary.json"), "previous").unwrap();
    let f = write_named(
        &dir,
        "bad.toml",
        "name = \"x\"\n[robot]\nurdf = \"missing.urdf\"\n[friction]\nmu = 0.3\n[trajectory]\n",
    );
    let o = cosim(&["run", &f, "--out", out.to_str().unwrap()], &root());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(out.join("summary.json")).unwrap(),
        "previous"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty(), "partial outputs left behind");
}

#[test]
fn every_shipped_scenario_loads_and_the_readme_lists_it() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let mut n = 0;
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            cosim::scenario::Scenario::load(&p)
                .unwrap_or_else(|e| panic!("{}: {e:#}", p.display()));
            let stem = p.file_stem().unwrap().to_string_lossy();
            assert!(
                readme.contains(&format!("`{stem}`")),
                "README's scenario table does not name `{stem}`"
            );
            n += 1;
        }
    }
    assert!(n > 0, "no scenarios shipped");
}

#[test]
fn scenario_names_are_plain_file_names() {
    let dir = scratch("hostile_names");
    let long = "n".repeat(250);
    for name in [
        "",
        "../scenarios",
        "/tmp/x",
        ".hidden",
        "a,b",
        long.as_str(),
    ] {
        let f = write(&dir, "n.toml", &tiny_scenario(name, "", ""));
        refused(&cosim(&["run", s(&f)], &dir), &["n.toml", "name"]);
    }
    assert!(!dir.join("out").exists(), "nothing may be written");
}

#[test]
fn nonsense_is_refused_with_the_field_named() {
    let dir = scratch("hostile_nonsense");
    let pts = "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]";
    let cases: Vec<(String, &str)> = vec![
        (
            tiny_scenario("t", "", "").replace(
                pts,
                "points_m = [[0,0],[1.1e-6,0],[2.2e-6,1e-7],[3.3e-6,0]]",
            ),
            "trajectory.points_m[1]",
        ),
        (
            tiny_scenario("t", "", "").replace(pts, "points_m = [[0,0],[1,0],[0.5,0],[2,0]]"),
            "trajectory.points_m[2]",
        ),
        (
            tiny_scenario("t", "", "")
                .replace("cruise_speed_mps = 0.3", "cruise_speed_mps = 1e300")
                .replace("accel_limit_mps2 = 0.5", "accel_limit_mps2 = 1e300"),
            "trajectory.cruise_speed_mps",
        ),
        (
            tiny_scenario("t", "", "")
                .replace("accel_limit_mps2 = 0.5", "accel_limit_mps2 = 1e-300"),
            "trajectory.accel_limit_mps2",
        ),
        (spin("spin_angle_rad = 1e-300"), "trajectory.spin_angle_rad"),
        (
            tiny_scenario(
                "t",
                "",
                "[payload]\nmass_kg = 1.0\nposition_m = [0.05, 0, -5]\n",
            ),
            "payload.position_m",
        ),
        (
            tiny_scenario(
                "t",
                "",
                "[expect]\nengine_slip_onset_window_s = [nan, -5]\n",
            ),
            "expect.engine_slip_onset_window_s",
        ),
        (
            tiny_scenario("t", "", "[expect]\nengine_slip_onset_window_s = [10, 1]\n"),
            "expect.engine_slip_onset_window_s",
        ),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let name = format!("case{i}.toml");
        let f = write(&dir, &name, text);
        refused(&cosim(&["run", s(&f)], &dir), &[&name, field]);
        refused(&cosim(&["check", s(&f)], &dir), &[&name, field]);
    }
    // The paper's path at a constant 20 m/s lifts a wheel in the model before any slip: a
    // result (the path TIPS, exit 1), not bad input (issue 20). (With the default acceleration
    // limit the robot never gets above ~1.8 m/s on it.)
    let f = write(&dir, "fast.toml", &paper_at_20_mps());
    let o = cosim(&["run", s(&f)], &dir);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("path TIPS: the model's demand lifts the"),
        "{}",
        stdout(&o)
    );
    // The CoM of the URDF below the floor.
    let good = std::fs::read_to_string(urdf()).unwrap();
    let from = "<origin xyz=\"0.05 0 0.03\" rpy=\"0 0 0\"/>";
    assert!(good.contains(from), "fixture");
    let low = write(
        &dir,
        "low.urdf",
        &good.replacen(from, "<origin xyz=\"0.05 0 -3\" rpy=\"0 0 0\"/>", 1),
    );
    refused(
        &cosim(&["inspect", s(&low)], &dir),
        &["low.urdf", "below the ground"],
    );
}

fn spin(line: &str) -> String {
    format!(
        "name = \"spin\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\n{line}\n",
        urdf().to_str().unwrap()
    )
}

#[test]
fn friction_data_out_of_physical_range_is_refused() {
    let dir = scratch("hostile_friction");
    let data = |mass: &str, pulls: &str| {
        format!(
            "robot_mass_kg = {mass}\nforce_unit = \"kgf\"\n[[case]]\nname = \"a\"\nload_mass_kg = 0.0\npulls = {pulls}\n"
        )
    };
    for (i, (text, field)) in [
        (data("10.0", "[1e308, 1e308]"), "case[0].pulls"),
        (data("1e-300", "[3.5]"), "robot_mass_kg"),
        (data("10.0", "[53.0]"), "case[0].pulls"),
    ]
    .iter()
    .enumerate()
    {
        let name = format!("lc{i}.toml");
        let f = write(&dir, &name, text);
        refused(
            &cosim(&["friction", s(&f), "--json"], &dir),
            &[&name, field],
        );
    }
}

#[test]
fn check_over_an_empty_folder_is_an_input_error() {
    let dir = scratch("hostile_check_empty");
    std::fs::create_dir_all(dir.join("scenarios")).unwrap();
    refused(
        &cosim(&["check"], &dir),
        &["scenarios", "no scenario files"],
    );
    refused(
        &cosim(&["check", "scenarios"], &dir),
        &["no scenario files"],
    );
}

#[test]
fn messages_blame_the_right_field() {
    let dir = scratch("hostile_messages");
    let cases: Vec<(String, &str)> = vec![
        (
            tiny_scenario("t", "", "").replace("cruise_speed_mps = 0.3", "cruise_speed_mps = 1e-9"),
            "trajectory.cruise_speed_mps",
        ),
        (
            tiny_scenario("t", "jerk_limit_mps3 = 1e-12", ""),
            "trajectory.jerk_limit_mps3",
        ),
        (
            spin("spin_angle_rad = 1.0\ncruise_yaw_rate_radps = 1e-300"),
            "trajectory.cruise_yaw_rate_radps",
        ),
        (spin("spin_angle_rad = 1e300"), "trajectory.spin_angle_rad"),
        (
            tiny_scenario("t", "", "[payload]\nmass_kg = 1e6\n"),
            "payload.mass_kg",
        ),
        (
            tiny_scenario("t", "", "[engine]\ncontact_frequency_hz = 1e-300\n"),
            "engine.contact_frequency_hz",
        ),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let name = format!("m{i}.toml");
        let f = write(&dir, &name, text);
        refused(&cosim(&["run", s(&f)], &dir), &[&name, field]);
    }
    // The URDF is a folder, or a loop of links.
    std::fs::create_dir_all(dir.join("adir.urdf")).unwrap();
    let _ = std::fs::remove_file(dir.join("loop.urdf"));
    std::os::unix::fs::symlink(dir.join("loop.urdf"), dir.join("loop.urdf")).unwrap();
    for (u, why) in [("adir.urdf", "folder"), ("loop.urdf", "loop")] {
        let text = tiny_scenario("t", "", "").replace(urdf().to_str().unwrap(), u);
        let f = write(&dir, "u.toml", &text);
        refused(&cosim(&["run", s(&f)], &dir), &["robot.urdf", why]);
    }
    // URDF-side bounds: a duplicate link, an astronomic mass, a CoM a kilometre up.
    let good = std::fs::read_to_string(urdf()).unwrap();
    let mass = "<mass value=\"9.870\"/>";
    let com = "<origin xyz=\"0.05 0 0.03\" rpy=\"0 0 0\"/>";
    let dup = good.replacen("</robot>", "<link name=\"left_wheel\"/>\n</robot>", 1);
    for (name, text, needle) in [
        ("dup.urdf", dup, "appears twice"),
        (
            "mass.urdf",
            good.replacen(mass, "<mass value=\"1e300\"/>", 1),
            "inertial.mass",
        ),
        (
            "high.urdf",
            good.replacen(com, "<origin xyz=\"0.05 0 1e6\" rpy=\"0 0 0\"/>", 1),
            "CoM",
        ),
    ] {
        let u = write(&dir, name, &text);
        refused(&cosim(&["inspect", s(&u)], &dir), &[name, needle]);
    }
}

#[test]
fn check_exits_2_when_a_scenario_cannot_run() {
    let dir = scratch("hostile_check_error");
    let f = write(
        &dir,
        "kp.toml",
        &tiny_scenario(
            "kp",
            "",
            // A body faster than 0.1 m/s is an engine-health error (a PI gain of 1e300 was, until
            // the gains got their upper bound: issue 36 item 11).
            "[engine]\nmax_speed_mps = 0.1\n",
        ),
    );
    let o = cosim(&["check", s(&f), "--out", s(&dir.join("ck"))], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stdout(&o).contains("could not run"), "{}", stdout(&o));
    assert!(
        dir.join("ck/check.json").is_file(),
        "the reports are still written"
    );
}
