//! Hostile-but-realistic input (issue 14): the output folder never loses a user's file, extreme
//! numbers never panic, nonsense is refused with exit 2 naming the file and the field, and the
//! messages blame the right field.

use std::path::Path;

use crate::common::*;

/// A short straight scenario (0.6 m at 0.3 m/s: a few seconds of simulation) with `extra`
/// TOML lines appended to `[trajectory]` and `tail` after it.
fn tiny(name: &str, extra: &str, tail: &str) -> String {
    format!(
        "name = \"{name}\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n{extra}\n{tail}",
        urdf().to_str().unwrap()
    )
}

/// Names in `dir` that look like cosim temporaries.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial") || n.contains(".cosim-old"))
        .collect()
}

#[test]
fn an_output_folder_holding_a_users_file_is_left_intact() {
    let dir = scratch("hostile_out_user");
    let f = write(&dir, "t.toml", &tiny("t", "", ""));
    let out = dir.join("mine");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "precious").unwrap();
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    refused(&o, &["mine", "--force"]);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "precious"
    );
    // A regular file at --out is not turned into a folder either.
    let file = write(&dir, "results", "a user's file");
    refused(
        &cosim(&["run", s(&f), "--out", s(&file)], &dir),
        &["results"],
    );
    // Nor by a sweep or a check (refused before their computation).
    let sweep = [
        "sweep",
        s(&f),
        "--vary",
        "speed=0.2",
        "--no-engine-critical",
    ];
    refused(
        &cosim(&[&sweep[..], &["--out", s(&file)]].concat(), &dir),
        &["results"],
    );
    refused(
        &cosim(&["check", s(&f), "--out", s(&file)], &dir),
        &["results"],
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "a user's file");
    // Never the working folder, an ancestor of it or of an input, or '/', even with --force.
    for bad in [".", "/", "..", "sub/.", s(&dir)] {
        let o = cosim(&["run", s(&f), "--out", bad, "--force"], &dir);
        refused(&o, &["refusing"]);
    }
    let inputs = dir.join("inputs");
    std::fs::create_dir_all(&inputs).unwrap();
    let g = write(&inputs, "g.toml", &tiny("g", "", ""));
    refused(
        &cosim(&["run", s(&g), "--out", s(&inputs), "--force"], &dir),
        &["input file"],
    );
    assert!(g.is_file());
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn cosim_replaces_its_own_output_folder_and_force_replaces_others() {
    let dir = scratch("hostile_out_own");
    let f = write(&dir, "t.toml", &tiny("t", "", ""));
    let out = dir.join("o");
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join(".cosim-output").is_file());
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // --force replaces a foreign folder; a 250-byte output name works (short temporaries).
    let long = dir.join("x".repeat(250));
    std::fs::create_dir_all(&long).unwrap();
    std::fs::write(long.join("other.txt"), "x").unwrap();
    let o = cosim(&["run", s(&f), "--out", s(&long), "--force"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(long.join("summary.json").is_file() && !long.join("other.txt").exists());
    // A name above 255 bytes is refused before the computation.
    let o = cosim(&["run", s(&f), "--out", &"y".repeat(300)], &dir);
    refused(&o, &["255"]);
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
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
        let f = write(&dir, "n.toml", &tiny(name, "", ""));
        refused(&cosim(&["run", s(&f)], &dir), &["n.toml", "name"]);
    }
    assert!(!dir.join("out").exists(), "nothing may be written");
}

#[test]
fn path_into_a_users_folder_is_refused_without_a_partial() {
    let dir = scratch("hostile_path_dir");
    let f = write(&dir, "t.toml", &tiny("t", "", ""));
    let target = dir.join("existing");
    std::fs::create_dir_all(&target).unwrap();
    std::fs::write(target.join("features.csv"), "mine\n").unwrap();
    refused(
        &cosim(&["path", s(&f), "--out", s(&target)], &dir),
        &["existing", "not written by cosim"],
    );
    assert_eq!(
        std::fs::read_to_string(target.join("features.csv")).unwrap(),
        "mine\n"
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(
        temporaries(&target).is_empty(),
        "{:?}",
        temporaries(&target)
    );
}

#[test]
fn sigterm_or_sighup_in_the_write_phase_leaves_no_temporary() {
    signal_in_the_write_phase(libc::SIGTERM, "hostile_sigterm");
    signal_in_the_write_phase(libc::SIGHUP, "hostile_sighup");
}

fn signal_in_the_write_phase(sig: libc::c_int, scratch_name: &str) {
    use std::time::{Duration, Instant};
    let dir = scratch(scratch_name);
    let f = write(&dir, "t.toml", &tiny("t", "", ""));
    let out = dir.join("o");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", s(&f), "--out", s(&out)])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let clock = Instant::now();
    let mut seen = false;
    while clock.elapsed() < Duration::from_secs(120) {
        if !temporaries(&dir).is_empty() {
            seen = true;
            // SAFETY: sending a signal to our own child process by its id.
            unsafe {
                libc::kill(child.id() as libc::pid_t, sig);
            }
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let status = child.wait().unwrap();
    assert!(seen, "the write phase was never seen (status {status:?})");
    assert_eq!(
        status.code(),
        Some(128 + sig),
        "exit code after signal {sig}"
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(!out.exists(), "half an output was installed");
}

#[test]
fn extreme_numbers_do_not_panic() {
    let dir = scratch("hostile_panics");
    for pts in [
        "[[0,0],[1e200,0],[2e200,0],[3e200,0]]",
        "[[-1e308,0],[0,1e308],[1e308,0],[0,-1e308]]",
    ] {
        let text = tiny("t", "", "").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            &format!("points_m = {pts}"),
        );
        let f = write(&dir, "huge.toml", &text);
        for cmd in ["run", "path"] {
            refused(
                &cosim(&[cmd, s(&f)], &dir),
                &["huge.toml", "trajectory.points_m"],
            );
        }
    }
}

#[test]
fn unbounded_work_is_refused_up_front() {
    let dir = scratch("hostile_hangs");
    let f = write(
        &dir,
        "settle.toml",
        &tiny("t", "", "[engine]\nsettle_s = 1e9\n"),
    );
    refused(
        &cosim(&["run", s(&f)], &dir),
        &["settle.toml", "engine.settle_s"],
    );
    // 10 km at 0.2 m/s with dt = 0.1 ms: 5e8 samples (above 1e8), refused with the reason
    // before any simulation.
    let text = tiny("t", "", "").replace(
        "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3",
        "points_m = [[0,0],[3000,0],[6000,10],[10000,0]]\ncruise_speed_mps = 0.2\ndt_s = 0.0001",
    );
    let f = write(&dir, "long.toml", &text);
    refused(
        &cosim(&["run", s(&f)], &dir),
        &["long.toml", "trajectory.cruise_speed_mps", "samples"],
    );
}

#[test]
fn a_path_longer_than_a_kilometre_stays_on_the_ground() {
    // The ground used to end at ±1 km: a wheel "left the ground" at the end of a 1 km path.
    let dir = scratch("hostile_long");
    let text = tiny("long", "", "").replace(
        "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5",
        "points_m = [[0,0],[400,0],[800,0],[1200,0]]\ncruise_speed_mps = 10\naccel_limit_mps2 = 1",
    );
    let f = write(&dir, "long.toml", &text);
    // Open loop at 10 m/s the contacts creep 0.6 % below the slip threshold and the robot ends
    // 2.7 m off after 1.2 km, which the default off-path and creep gates fail (issue 20):
    // `--allow-slip` reports that without failing, so this test still sees only the ground.
    let o = cosim(
        &["run", s(&f), "--out", s(&dir.join("o")), "--allow-slip"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn nonsense_is_refused_with_the_field_named() {
    let dir = scratch("hostile_nonsense");
    let pts = "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]";
    let cases: Vec<(String, &str)> = vec![
        (
            tiny("t", "", "").replace(
                pts,
                "points_m = [[0,0],[1.1e-6,0],[2.2e-6,1e-7],[3.3e-6,0]]",
            ),
            "trajectory.points_m[1]",
        ),
        (
            tiny("t", "", "").replace(pts, "points_m = [[0,0],[1,0],[0.5,0],[2,0]]"),
            "trajectory.points_m[2]",
        ),
        (
            tiny("t", "", "")
                .replace("cruise_speed_mps = 0.3", "cruise_speed_mps = 1e300")
                .replace("accel_limit_mps2 = 0.5", "accel_limit_mps2 = 1e300"),
            "trajectory.cruise_speed_mps",
        ),
        (
            tiny("t", "", "").replace("accel_limit_mps2 = 0.5", "accel_limit_mps2 = 1e-300"),
            "trajectory.accel_limit_mps2",
        ),
        (spin("spin_angle_rad = 1e-300"), "trajectory.spin_angle_rad"),
        (
            tiny(
                "t",
                "",
                "[payload]\nmass_kg = 1.0\nposition_m = [0.05, 0, -5]\n",
            ),
            "payload.position_m",
        ),
        (
            tiny(
                "t",
                "",
                "[expect]\nengine_slip_onset_window_s = [nan, -5]\n",
            ),
            "expect.engine_slip_onset_window_s",
        ),
        (
            tiny("t", "", "[expect]\nengine_slip_onset_window_s = [10, 1]\n"),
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
fn run_exits_1_when_a_gate_diverges() {
    let dir = scratch("hostile_diverged");
    let f = write(
        &dir,
        "t.toml",
        &tiny("t", "", "[tolerances]\nmax_final_position_error_m = 0.0\n"),
    );
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("o"))], &dir);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("DIVERGED"));
    assert!(
        dir.join("o/summary.json").is_file(),
        "a divergence still writes outputs"
    );
}

#[test]
fn messages_blame_the_right_field() {
    let dir = scratch("hostile_messages");
    let cases: Vec<(String, &str)> = vec![
        (
            tiny("t", "", "").replace("cruise_speed_mps = 0.3", "cruise_speed_mps = 1e-9"),
            "trajectory.cruise_speed_mps",
        ),
        (
            tiny("t", "jerk_limit_mps3 = 1e-12", ""),
            "trajectory.jerk_limit_mps3",
        ),
        (
            spin("spin_angle_rad = 1.0\ncruise_yaw_rate_radps = 1e-300"),
            "trajectory.cruise_yaw_rate_radps",
        ),
        (spin("spin_angle_rad = 1e300"), "trajectory.spin_angle_rad"),
        (
            tiny("t", "", "[payload]\nmass_kg = 1e6\n"),
            "payload.mass_kg",
        ),
        (
            tiny("t", "", "[engine]\ncontact_frequency_hz = 1e-300\n"),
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
        let text = tiny("t", "", "").replace(urdf().to_str().unwrap(), u);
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

/// A TOML float for any f64 (TOML spells the non-finite ones `nan`, `inf`, `-inf`).
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:e}")
    }
}

/// `text` with `from` replaced by `to`, asserting that `from` is there: a template that stopped
/// matching must fail the property test, not leave the scenario unchanged and pass.
#[track_caller]
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "{from:?} is not in the scenario:\n{text}"
    );
    text.replace(from, to)
}

/// One scenario value set to `v`: (section line placement, TOML text).
fn mutated(field: usize, v: f64) -> String {
    let x = toml_float(v);
    let pts = "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]";
    match field {
        0 => replaced(
            &tiny("p", "", ""),
            "cruise_speed_mps = 0.3",
            &format!("cruise_speed_mps = {x}"),
        ),
        1 => replaced(
            &tiny("p", "", ""),
            "accel_limit_mps2 = 0.5",
            &format!("accel_limit_mps2 = {x}"),
        ),
        2 => tiny("p", &format!("jerk_limit_mps3 = {x}"), ""),
        3 => tiny("p", &format!("dt_s = {x}"), ""),
        4 => replaced(&tiny("p", "", ""), "mu = 0.355", &format!("mu = {x}")),
        5 => tiny("p", "", &format!("[payload]\nmass_kg = {x}\n")),
        6 => tiny(
            "p",
            "",
            &format!("[payload]\nmass_kg = 1.0\nposition_m = [0.05, 0.0, {x}]\n"),
        ),
        7 => tiny("p", "", &format!("[engine]\nsettle_s = {x}\n")),
        8 => tiny("p", "", &format!("[engine]\ncontact_frequency_hz = {x}\n")),
        9 => tiny("p", "", &format!("[engine]\nmax_airborne_s = {x}\n")),
        10 => tiny("p", "", &format!("[slip]\nspeed_floor_mps = {x}\n")),
        11 => replaced(
            &tiny("p", "", ""),
            "mu = 0.355",
            &format!("mu = 0.355\nengine_mu = {x}"),
        ),
        12 => replaced(
            &tiny("p", "", ""),
            pts,
            &format!("points_m = [[0.0, 0.0], [{x}, 0.0], [0.4, 0.0], [0.6, 0.0]]"),
        ),
        13 => replaced(
            &tiny("p", "", ""),
            pts,
            &format!("points_m = [[0.0, 0.0], [0.2, {x}], [0.4, 0.0], [0.6, 0.0]]"),
        ),
        _ => tiny(
            "p",
            "",
            &format!("[tolerances]\nmax_final_position_error_m = {x}\n"),
        ),
    }
}

#[test]
fn every_mutation_sets_its_value_in_the_scenario() {
    let base = tiny("p", "", "");
    for field in 0..15 {
        let text = mutated(field, 12345.0);
        assert!(
            text != base && text.contains("1.2345e4"),
            "field {field}:\n{text}"
        );
    }
}

fn any_value() -> impl proptest::strategy::Strategy<Value = f64> {
    use proptest::prelude::*;
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-1.0),
        Just(1e-300),
        Just(1e300),
        Just(-1e300),
        (-12i32..12, 1.0f64..10.0).prop_map(|(e, m)| m * 10f64.powi(e)),
        -2.0f64..2.0,
    ]
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 16, ..Default::default() })]

    /// No scenario value, finite or not, makes the binary panic, or exit 0/1 with a non-finite
    /// number in `summary.json` (JSON writes it as null) or `timeseries.csv`.
    #[test]
    fn no_value_panics_or_passes_a_non_finite_result(field in 0usize..15, v in any_value()) {
        let dir = scratch(&format!("hostile_prop_{}", std::process::id()));
        let f = write(&dir, "p.toml", &mutated(field, v));
        let out = dir.join("o");
        let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
        let err = stderr(&o);
        proptest::prop_assert!(!err.contains("panicked"), "field {} = {}: {}", field, v, err);
        let code = o.status.code();
        proptest::prop_assert!(matches!(code, Some(0..=2)), "field {} = {}: exit {:?}: {}", field, v, code, err);
        if code != Some(2) {
            let json: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
            for key in ["/analytic/max_eta", "/analytic/peak_tau_nm/0", "/analytic/peak_tau_nm/1",
                        "/critical/mu", "/comparison/final_position_error_m",
                        "/comparison/max_path_divergence_m", "/trajectory/duration_s"] {
                proptest::prop_assert!(json.pointer(key).is_some_and(|x| x.as_f64().is_some_and(f64::is_finite)),
                    "field {} = {}: {} is {:?}", field, v, key, json.pointer(key));
            }
            let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
            proptest::prop_assert!(!csv.contains("inf") && !csv.contains("NaN"), "field {} = {}: non-finite in timeseries.csv", field, v);
        }
    }
}

#[test]
fn a_single_output_file_is_never_one_of_the_commands_inputs() {
    let dir = scratch("hostile_out_is_input");
    let f = write(&dir, "t.toml", &tiny("t", "", ""));
    let before = std::fs::read(&f).unwrap();
    refused(
        &cosim(&["path", s(&f), "--out", s(&f), "--force"], &dir),
        &["t.toml", "input of this command"],
    );
    assert_eq!(
        std::fs::read(&f).unwrap(),
        before,
        "the scenario was overwritten"
    );
    // findings checks its output against every scenario and what they read, before computing.
    let scenarios = dir.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    let g = write(&scenarios, "t.toml", &tiny("t", "", ""));
    let before = std::fs::read(&g).unwrap();
    let o = cosim(
        &["findings", "--scenarios", s(&scenarios), "--out", s(&g)],
        &dir,
    );
    refused(&o, &["t.toml", "input of this command"]);
    assert_eq!(
        std::fs::read(&g).unwrap(),
        before,
        "the scenario was overwritten"
    );
}

#[test]
fn force_never_replaces_a_folder_holding_a_mesh_the_urdf_reads() {
    let dir = scratch("hostile_force_meshes");
    let gallery = root().join("urdf/gallery");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let robot = dir.join("stl_visual.urdf");
    std::fs::copy(gallery.join("stl_visual.urdf"), &robot).unwrap();
    for m in ["caster_cone.stl", "deck.stl"] {
        std::fs::copy(gallery.join("meshes").join(m), dir.join("meshes").join(m)).unwrap();
    }
    let text = tiny("t", "", "").replace(urdf().to_str().unwrap(), robot.to_str().unwrap());
    let f = write(&dir, "t.toml", &text);
    let meshes = dir.join("meshes");
    refused(
        &cosim(&["run", s(&f), "--out", s(&meshes), "--force"], &dir),
        &["meshes"],
    );
    assert!(
        meshes.join("caster_cone.stl").is_file(),
        "the caster mesh was deleted"
    );
}

#[test]
fn a_robot_balancing_on_its_wheels_is_refused_with_the_support_named() {
    let dir = scratch("hostile_balance");
    // The paper robot with 5 kg on the chassis: at x = -0.09 m the caster keeps 1.4 % of the
    // weight (under the 2 % bound), at x = -0.08 m 3 %.
    let at = |x: f64| format!("[payload]\nmass_kg = 5.0\nposition_m = [{x}, 0.0, 0.05]\n");
    let tipping = write(&dir, "tipping.toml", &tiny("tipping", "", &at(-0.09)));
    refused(
        &cosim(&["run", s(&tipping)], &dir),
        &[
            "tipping.toml",
            "payload.position_m",
            "2 % of the weight",
            "caster",
        ],
    );
    let held = write(&dir, "held.toml", &tiny("held", "", &at(-0.08)));
    let o = cosim(&["inspect", s(&held)], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn check_exits_2_when_a_scenario_cannot_run() {
    let dir = scratch("hostile_check_error");
    let f = write(
        &dir,
        "kp.toml",
        &tiny(
            "kp",
            "",
            "[engine]\ndrive = \"feedforward_pi\"\npi_kp_nm_per_radps = 1e300\n",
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

/// `scenarios/paper.toml` at a constant 20 m/s (its paths absolute): the model's demand lifts a
/// wheel before any slip.
pub fn paper_at_20_mps() -> String {
    std::fs::read_to_string(root().join("scenarios/paper.toml"))
        .unwrap()
        .replace("\"../", &format!("\"{}/", root().display()))
        .replace(
            "cruise_speed_mps = 0.2",
            "cruise_speed_mps = 20\nprofile = \"paper_constant\"",
        )
}
