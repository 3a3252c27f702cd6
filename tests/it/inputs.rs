//! Bad input ends with a message naming the file and the field, exit code 2, and no panic.

use std::path::Path;

use crate::common::*;

#[track_caller]
fn expect_input_error(args: &[&str], file: &str, field: &str) {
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

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn bad_urdfs_are_rejected_with_the_element_named() {
    let dir = scratch("bad_urdf");
    let good = std::fs::read_to_string(urdf()).unwrap();
    // A named joint that is missing: tests/it/robots.rs (joints are detected unless named).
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
        let f = write(&dir, name, &good.replacen(from, to, 1));
        expect_input_error(&["inspect", &f], name, field);
    }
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
        let f = write(&dir, name, text);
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
    let f = write(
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
