//! Robots from their xacro sources (issue 35, item 1), through the binary, on the xacro gallery
//! robot `urdf/gallery/xacro/gallery_xacro_description` (a ROS-style description package written
//! for the tests: `xacro:arg`, `xacro:property`, `xacro:macro`, `xacro:if` and
//! `xacro:include` of `$(find gallery_xacro_description)/...` files).
//!
//! These tests run the real xacro (`pip install xacro`; CI installs it with
//! `scripts/install-xacro.sh`, which exports `COSIM_XACRO`), as the MuJoCo tests run the real
//! MuJoCo: without it they fail with cosim's own message naming the install command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::*;

/// The folder holding the gallery's description package (a package root).
fn packages() -> PathBuf {
    gallery("xacro")
}

fn top() -> PathBuf {
    packages().join("gallery_xacro_description/urdf/gallery_xacro.urdf.xacro")
}

/// `cosim ARGS` from the repository root, with `env` set and no ROS package variables.
fn cosim_with(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cosim"));
    cmd.args(args)
        .current_dir(root())
        .env_remove("ROS_PACKAGE_PATH")
        .env_remove("AMENT_PREFIX_PATH");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("the cosim binary runs")
}

#[track_caller]
fn ok(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        stdout(o),
        stderr(o)
    );
    stdout(o)
}

/// The number after `total mass m` in `inspect`'s output, kg.
fn total_mass_kg(out: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("total mass m"))
        .unwrap_or_else(|| panic!("no total mass in {out}"));
    line.split_whitespace().nth(3).unwrap().parse().unwrap()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_xacro_robot_is_expanded_with_its_package_found_and_its_arguments_given() {
    let (pkgs, top) = (packages(), top());
    let base = ["inspect", s(&top), "--package-path", s(&pkgs)];
    // Defaults: base 4.0 kg, wheels 2 x 0.4 kg, caster 0.05 kg, mast 0.3 kg.
    let out = ok(&cosim_with(&base, &[]));
    assert_close(total_mass_kg(&out), 5.15, 1e-9, "default arguments");
    assert!(
        out.contains(
            "detected: xacro: expanded (its name ends in .xacro) with the file's default arguments"
        ),
        "{out}"
    );
    line_with(
        &out,
        "wheel joints            left 'left_wheel_joint', right 'right_wheel_joint'",
    );
    line_with(&out, "caster joints           'rear_caster_joint'");
    line_with(&out, "half track l                 0.150 m");
    // An argument (the macro's mass) and a xacro:if argument.
    let mut args = base.to_vec();
    args.extend([
        "--xacro-arg",
        "wheel_mass:=0.5",
        "--xacro-arg",
        "with_mast:=false",
    ]);
    let out = ok(&cosim_with(&args, &[]));
    assert_close(
        total_mass_kg(&out),
        5.15 + 0.2 - 0.3,
        1e-9,
        "with arguments",
    );
    line_with(&out, "wheel mass mw               0.5000 kg");
    assert!(
        out.contains("with wheel_mass:=0.5 with_mast:=false"),
        "{out}"
    );
    // Not NAME:=VALUE: refused by the command line (exit 2).
    let mut bad = base.to_vec();
    bad.extend(["--xacro-arg", "wheel_mass=0.5"]);
    let o = cosim_with(&bad, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("NAME:=VALUE"), "{}", stderr(&o));
}

#[track_caller]
fn line_with(out: &str, needle: &str) {
    assert!(
        out.lines().any(|l| l.contains(needle)),
        "no line with {needle:?} in:\n{out}"
    );
}

#[test]
fn a_ros_environment_finds_the_package_through_ament_prefix_path() {
    let dir = scratch("xacro_ament");
    let share = dir.join("install/share");
    std::fs::create_dir_all(&share).unwrap();
    std::os::unix::fs::symlink(
        packages().join("gallery_xacro_description"),
        share.join("gallery_xacro_description"),
    )
    .unwrap();
    let prefix = dir.join("install");
    let out = ok(&cosim_with(
        &["inspect", s(&top())],
        &[("AMENT_PREFIX_PATH", s(&prefix))],
    ));
    assert_close(total_mass_kg(&out), 5.15, 1e-9, "through AMENT_PREFIX_PATH");
    // ROS 1's ROS_PACKAGE_PATH too.
    let out = ok(&cosim_with(
        &["inspect", s(&top())],
        &[("ROS_PACKAGE_PATH", s(&packages()))],
    ));
    assert_close(total_mass_kg(&out), 5.15, 1e-9, "through ROS_PACKAGE_PATH");
}

#[test]
fn without_xacro_a_xacro_file_is_refused_with_the_install_command() {
    // No xacro on PATH and no COSIM_XACRO: exit 2, the file named, the one install command.
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cosim"));
    let o = cmd
        .args(["inspect", s(&top()), "--package-path", s(&packages())])
        .current_dir(root())
        .env_remove("COSIM_XACRO")
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    refused(
        &o,
        &[
            "gallery_xacro.urdf.xacro",
            "needs xacro",
            "`pip install xacro`",
        ],
    );
    // COSIM_XACRO naming nothing: the same command, and what failed.
    let o = cosim_with(
        &["inspect", s(&top()), "--package-path", s(&packages())],
        &[("COSIM_XACRO", "/nonexistent/xacro")],
    );
    refused(
        &o,
        &[
            "gallery_xacro.urdf.xacro",
            "/nonexistent/xacro",
            "pip install xacro",
        ],
    );
}

#[test]
fn a_xacro_failure_is_the_files_error_carrying_xacros_message() {
    // The package not found: xacro's error, with the roots cosim searched.
    let o = cosim_with(&["inspect", s(&top())], &[]);
    refused(
        &o,
        &[
            "gallery_xacro.urdf.xacro",
            "xacro",
            "failed",
            "package 'gallery_xacro_description' not found",
            "--package-path",
        ],
    );
    // A file named .urdf whose content needs xacro (as the Nav2 tutorial's sam_bot) is expanded
    // too; an undefined property is xacro's error.
    let dir = scratch("xacro_failure");
    let f = write(
        &dir,
        "bot.urdf",
        "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<link name=\"base_link\"><inertial><mass value=\"${undefined_mass}\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>\n",
    );
    let o = cosim_with(&["inspect", s(&f)], &[]);
    refused(&o, &["bot.urdf", "xacro", "undefined_mass"]);
}

/// A straight-line scenario of `urdf` with the `[robot]` lines `robot`, `length_m` long.
fn scenario_of(dir: &Path, name: &str, urdf: &Path, robot: &str, length_m: f64) -> PathBuf {
    let points: Vec<String> = (0..4)
        .map(|k| format!("[{}, 0.0]", length_m * f64::from(k) / 3.0))
        .collect();
    write(
        dir,
        &format!("{name}.toml"),
        &format!(
            "name = \"{name}\"\n[robot]\nurdf = {:?}\n{robot}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [{}]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\n",
            s(urdf),
            points.join(", ")
        ),
    )
}

fn scenario(dir: &Path, name: &str, urdf: &Path, robot: &str) -> PathBuf {
    scenario_of(dir, name, urdf, robot, 0.9)
}

#[test]
fn a_run_of_a_xacro_robot_writes_its_expansion_which_runs_again_without_xacro() {
    let dir = scratch("xacro_run");
    let robot = format!(
        "package_path = [{:?}]\nxacro_args = {{ wheel_mass = \"0.5\", with_mast = \"false\" }}",
        s(&packages())
    );
    let f = scenario(&dir, "from_xacro", &top(), &robot);
    let out = dir.join("out");
    let o = cosim_with(&["run", s(&f), "--out", s(&out)], &[]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let expanded = out.join("robot.urdf");
    let text = std::fs::read_to_string(&expanded).expect("the expansion in the output folder");
    assert!(
        !text.contains("<xacro:") && text.contains("<mass value=\"0.5\"/>"),
        "{text}"
    );
    let first = summary(&out);
    let mass = first["robot"]["params"]["mass_kg"].as_f64();
    // The file's arguments: 4.0 + 2 x 0.5 + 0.05, no mast.
    assert_close(mass.expect("robot.params.mass_kg"), 5.05, 1e-9, "mass");
    // The command line's argument comes after the file's.
    let o = cosim_with(&["inspect", s(&f), "--xacro-arg", "wheel_mass:=0.6"], &[]);
    assert_close(
        total_mass_kg(&ok(&o)),
        5.25,
        1e-9,
        "--xacro-arg after xacro_args",
    );

    // The expansion runs without xacro (none on PATH) and gives the same numbers.
    let again = scenario(&dir, "from_expansion", &expanded, "");
    let out2 = dir.join("out2");
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", s(&again), "--out", s(&out2)])
        .current_dir(root())
        .env_remove("COSIM_XACRO")
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    assert!(
        !out2.join("robot.urdf").exists(),
        "a plain URDF writes no expansion"
    );
    let second = summary(&out2);
    for key in ["params", "static_loads_n"] {
        assert_eq!(first["robot"][key], second["robot"][key], "{key}");
    }
    assert_eq!(first["comparison"], second["comparison"]);

    // `profile` takes the same arguments and writes the expansion too.
    let long = scenario_of(&dir, "long", &top(), &robot, 3.0);
    let prof = dir.join("profile");
    let o = cosim_with(
        &[
            "profile",
            s(&long),
            "--out",
            s(&prof),
            "--xacro-arg",
            "wheel_mass:=0.6",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(prof.join("robot.urdf")).unwrap();
    assert!(text.contains("<mass value=\"0.6\"/>"), "{text}");
}
