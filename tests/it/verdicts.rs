//! Verdicts a user can act on (issue 20): the path's verdict leads every output, an undeclared
//! slip fails, demand beyond the floor is a result, the profile and the critical searches say
//! what they found, creep is gated; and the verdict rules of issue 23 (items 9, 11, 14).
//!
//! The robots are gallery robots built for these tests from published figures
//! (`urdf/gallery/verdict_*.urdf`); the scenarios are written here.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common::{cosim, root, scratch, stderr, stdout};

/// The paper's path (`scenarios/paper.toml`).
const PAPER: &str = "[[0.0, 0.0], [0.8, 1.05], [1.6, 0.25], [2.2, -1.15], [3.2, -1.4], [4.0, 0.0], [4.6, 1.25], [5.6, 1.5], [6.6, 0.0], [7.8, -0.9]]";

/// The S-bend of `s_bend_slip` (radii about 0.2 m).
const S_BEND: &str =
    "[[0.0, 0.0], [0.5, 0.0], [0.8, 0.2], [0.9, 0.5], [1.0, 0.8], [1.3, 1.0], [1.8, 1.0]]";

/// A scenario on the gallery robot `urdf` (a file name in `urdf/gallery`, or a path) with μ,
/// the path `points`, the cruise speed and acceleration limit, and `tail` (more sections).
fn scenario(name: &str, urdf: &str, mu: f64, points: &str, v: f64, a: f64, tail: &str) -> String {
    let urdf = if urdf.contains('/') {
        PathBuf::from(urdf)
    } else {
        root().join("urdf/gallery").join(urdf)
    };
    format!(
        "name = \"{name}\"\n[robot]\nurdf = {:?}\n[friction]\nmu = {mu}\n[trajectory]\npoints_m = {points}\ncruise_speed_mps = {v}\naccel_limit_mps2 = {a}\n[engine]\ndrive = \"feedforward_pi\"\n{tail}",
        urdf.to_str().unwrap()
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `cosim run FILE --out DIR/o` (plus `extra`), from `dir`.
fn run(dir: &Path, file: &Path, extra: &[&str]) -> Output {
    let out = dir.join("o");
    let mut args = vec!["run", s(file), "--out", s(&out), "--force"];
    args.extend_from_slice(extra);
    cosim(&args, dir)
}

#[track_caller]
fn exit(o: &Output, code: i32) -> String {
    let text = format!("{}{}", stdout(o), stderr(o));
    assert_eq!(o.status.code(), Some(code), "{text}");
    assert!(!text.contains("panicked"), "{text}");
    text
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("o/summary.json")).unwrap()).unwrap()
}

fn gate<'a>(summary: &'a Value, metric: &str) -> Option<&'a Value> {
    summary["comparison"]["gates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["metric"] == metric)
}

#[test]
fn the_paper_run_leads_every_output_with_the_path_verdict() {
    let dir = scratch("verdict_paper");
    let paper = root().join("scenarios/paper.toml");
    let o = run(&dir, &paper, &[]);
    let out = exit(&o, 0);
    let first = out.lines().next().unwrap();
    assert!(
        first.starts_with("paper: PASS: path HOLDS: margin 0.89")
            && first.contains("critical speed 1.1")
            && first.contains("model and engine AGREE"),
        "{first}"
    );
    // summary.json: the headline, the path's verdict and the agreement come first.
    let text = std::fs::read_to_string(dir.join("o/summary.json")).unwrap();
    let keys: Vec<usize> = ["\"headline\"", "\"path\"", "\"agreement\"", "\"analytic\""]
        .iter()
        .map(|k| text.find(k).unwrap())
        .collect();
    assert!(keys.windows(2).all(|w| w[0] < w[1]), "{}", &text[..400]);
    let sum = summary(&dir);
    assert_eq!(sum["path"]["outcome"], "HOLDS");
    assert_eq!(sum["agreement"], "agree");
    // report.md: the two verdicts before the setup.
    let md = std::fs::read_to_string(dir.join("o/report.md")).unwrap();
    let path = md
        .find("**Path: HOLDS.**")
        .expect("path verdict in report.md");
    let agree = md.find("**Agreement: AGREE.**").unwrap();
    assert!(path < agree && agree < md.find("## Setup").unwrap(), "{md}");
    // check.json and JUnit.
    let ck = dir.join("ck");
    let o = cosim(&["check", s(&paper), "--out", s(&ck)], &dir);
    exit(&o, 0);
    let json = std::fs::read_to_string(ck.join("check.json")).unwrap();
    let p = json
        .find("\"path\": \"path HOLDS")
        .expect("path verdict in check.json");
    assert!(p < json.find("\"gates\"").unwrap(), "{json}");
    let junit = std::fs::read_to_string(ck.join("junit.xml")).unwrap();
    let p = junit.find("name=\"path\"").unwrap();
    assert!(
        p < junit.find("name=\"engine_left_path\"").unwrap(),
        "{junit}"
    );
    assert!(junit.contains("path HOLDS: margin"), "{junit}");
}

#[test]
fn an_undeclared_slip_fails_and_allow_slip_reports_it_without_failing() {
    let dir = scratch("verdict_undeclared");
    let f = write(
        &dir,
        "s_bend.toml",
        &scenario(
            "s_bend",
            &root().join("urdf/ddmr.urdf").display().to_string(),
            0.355,
            S_BEND,
            1.0,
            0.5,
            "",
        ),
    );
    let out = exit(&run(&dir, &f, &[]), 1);
    let first = out.lines().next().unwrap();
    assert!(
        first.starts_with("s_bend: DIVERGED: path SLIPS: predicted from the")
            && first.contains("engine from the"),
        "{first}"
    );
    let sum = summary(&dir);
    assert_eq!(sum["path"]["outcome"], "SLIPS");
    assert!(sum["path"]["predicted_slip_from"]["t_s"].as_f64().unwrap() > 0.0);
    assert_eq!(gate(&sum, "path_holds").unwrap()["pass"], false);
    // The same run, reported without failing.
    let out = exit(&run(&dir, &f, &["--allow-slip"]), 0);
    assert!(out.lines().next().unwrap().contains("path SLIPS"), "{out}");
    assert!(gate(&summary(&dir), "path_holds").is_none());
    // Declared in [expect], it holds as before.
    let declared = write(
        &dir,
        "declared.toml",
        &(std::fs::read_to_string(&f).unwrap()
            + "[expect]\npredicted_slip = true\nengine_slip = true\n"),
    );
    exit(&run(&dir, &declared, &[]), 0);
    // check gates the same way.
    let o = cosim(&["check", s(&f), "--out", s(&dir.join("ck"))], &dir);
    let out = exit(&o, 1);
    assert!(out.contains("path_holds"), "{out}");
    let o = cosim(
        &["check", s(&f), "--out", s(&dir.join("ck")), "--allow-slip"],
        &dir,
    );
    exit(&o, 0);
}

#[test]
fn a_pioneer_like_robot_ending_metres_off_the_path_fails() {
    let dir = scratch("verdict_pioneer");
    let f = write(
        &dir,
        "pioneer.toml",
        &scenario(
            "pioneer",
            "verdict_pioneer_like.urdf",
            0.355,
            PAPER,
            1.2,
            1.0,
            "",
        ),
    );
    let out = exit(&run(&dir, &f, &[]), 1);
    assert!(out.lines().next().unwrap().contains("path SLIPS"), "{out}");
    let sum = summary(&dir);
    let track = 2.0 * sum["robot"]["params"]["half_track_m"].as_f64().unwrap();
    let g = gate(&sum, "final_position_error_m").expect("the default off-path gate");
    assert_eq!(g["question"], "path");
    assert!(g["value"].as_f64().unwrap() > track, "{g}");
    assert_eq!(g["pass"], false);
    assert!(
        g["limit"].as_str().unwrap().contains("default: the track"),
        "{g}"
    );
}

#[test]
fn demand_beyond_the_floor_is_a_result_not_an_input_error() {
    let dir = scratch("verdict_sharp");
    // The shipped scenario, without its [expect].
    let shipped = std::fs::read_to_string(root().join("scenarios/sharp_s_bend.toml")).unwrap();
    // At 0.5 ms steps: at the shipped 1 ms the sliding wheels spin past what rapier resolves
    // (60 rad/s) and the run stops at 2.13 s, before the model's lift at 2.17 s.
    let text = shipped[..shipped.rfind("[expect]").unwrap()]
        .replace("\"../", &format!("\"{}/", root().display()))
        .replace(
            "accel_limit_mps2 = 1.0",
            "accel_limit_mps2 = 1.0\ndt_s = 0.0005",
        );
    let f = write(&dir, "sharp.toml", &text);
    let out = exit(&run(&dir, &f, &[]), 1);
    let first = out.lines().next().unwrap();
    assert!(
        first.contains("path SLIPS") && first.contains("would lift the"),
        "{first}"
    );
    let sum = summary(&dir);
    let p = &sum["path"];
    let slip_s = p["predicted_slip_from"]["t_s"].as_f64().unwrap();
    let lift_s = p["wheel_lifts_at"]["t_s"].as_f64().unwrap();
    assert!(slip_s < lift_s, "slip {slip_s} s, lift {lift_s} s");
    // The engine still ran the whole reference.
    assert_eq!(sum["engine"]["steps"], sum["trajectory"]["samples"]);
    assert!(p["engine_slip_from"]["t_s"].as_f64().is_some(), "{p}");
    // Every number is finite (the lifted wheel's η is written as 10); no μ holds such a path.
    assert!(sum["analytic"]["max_eta"].as_f64().unwrap() >= 10.0);
    let csv = std::fs::read_to_string(dir.join("o/timeseries.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (t, n1, eta1) = (col("t_s"), col("n1_pred_n"), col("eta1_pred"));
    let lifted = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<&str>>())
        .find(|r| r[t].parse::<f64>().unwrap() >= lift_s)
        .unwrap();
    assert!(lifted[n1].parse::<f64>().unwrap() <= 0.0, "{lifted:?}");
    assert_eq!(lifted[eta1], "10", "{lifted:?}");
    assert!(sum["critical"]["mu"].is_null());
}

#[test]
fn the_profile_and_the_critical_speed_say_what_they_found() {
    let dir = scratch("verdict_profile");
    // A Kobuki-like robot asked for 5 m/s on a 5.5 m path with 0.5 m/s² ramps.
    let kobuki = write(
        &dir,
        "kobuki.toml",
        &scenario(
            "kobuki",
            "verdict_kobuki_like.urdf",
            0.5,
            "[[0.0, 0.0], [1.5, 0.3], [3.0, 0.6], [4.2, 0.4], [5.3, 0.0]]",
            5.0,
            0.5,
            "",
        ),
    );
    let out = run(&dir, &kobuki, &["--allow-slip"]);
    let text = format!("{}{}", stdout(&out), stderr(&out));
    assert!(
        text.contains("the profile never reaches the requested cruise speed 5: it peaks at 1.6"),
        "{text}"
    );
    assert!(
        text.contains("the profile never exceeds 1.6") && !text.contains("up to 50"),
        "{text}"
    );
    let reach = &summary(&dir)["trajectory"]["profile_reach"];
    assert_eq!(reach["reached"], false);
    let md = std::fs::read_to_string(dir.join("o/report.md")).unwrap();
    assert!(
        md.contains("**Warning:** the profile never reaches"),
        "{md}"
    );
    // s_bend_slip's path with 2 m/s² ramps: the ramps alone slip.
    let ramp = write(
        &dir,
        "ramp.toml",
        &scenario(
            "ramp",
            &root().join("urdf/ddmr.urdf").display().to_string(),
            0.355,
            S_BEND,
            1.0,
            2.0,
            "",
        ),
    );
    let out = run(&dir, &ramp, &["--allow-slip"]);
    let text = stdout(&out);
    assert!(
        text.contains(
            "the acceleration limit alone passes the friction limit (η 1.07 on the braking ramp)"
        )
            && !text.contains("critical speed 0.000")
            // A payload search on a path that slips with none (issue 34).
            && text.contains("critical payload none: past the friction limit without payload")
            && !text.contains("0.000 kg"),
        "{text}"
    );
    let c = &summary(&dir)["critical"];
    assert!(
        c["speed_mps"].is_null() && c["ramp_alone_eta"].as_f64().unwrap() > 1.0,
        "{c}"
    );
}

#[test]
fn the_critical_payload_comes_from_slip_only() {
    let dir = scratch("verdict_payload");
    // The Pioneer-like robot carries its CoM 3 cm behind the axle, its caster behind: a payload
    // 5 cm ahead of the axle unloads the caster long before it makes the slow path slip.
    let f = write(
        &dir,
        "payload.toml",
        &scenario(
            "payload",
            "verdict_pioneer_like.urdf",
            0.5,
            S_BEND,
            0.2,
            0.5,
            "",
        ),
    );
    let out = exit(&run(&dir, &f, &[]), 0);
    assert!(
        out.contains("critical payload none by slip: beyond 3.") && out.contains("2 %"),
        "{out}"
    );
    let c = &summary(&dir)["critical"];
    assert_eq!(c["payload_limit"]["kind"], "refused");
    assert!(c["payload_kg"].is_null(), "{c}");
}

#[test]
fn creep_below_the_slip_threshold_is_reported_and_gated() {
    let dir = scratch("verdict_creep");
    let f = write(
        &dir,
        "kobuki.toml",
        &scenario(
            "kobuki",
            "verdict_kobuki_like.urdf",
            0.5,
            "[[0.0, 0.0], [1.5, 0.3], [3.0, 0.6], [4.2, 0.4], [5.3, 0.0]]",
            0.6,
            0.5,
            "",
        ),
    );
    // With cosim's 200 Hz contact the creep is the soft contact's own drift, under the bound.
    let out = exit(&run(&dir, &f, &[]), 0);
    let g = gate(&summary(&dir), "creep_fraction")
        .cloned()
        .expect("the default creep gate");
    assert!(
        g["value"].as_f64().unwrap() < 0.0025 && g["pass"] == true,
        "{out}"
    );
    // On rapier's own 60 Hz contact the wheels sink 4 times deeper; grown by half their sinkage
    // they still roll on their radius and the creep stays under the bound.
    let soft_text = std::fs::read_to_string(&f)
        .unwrap()
        .replace("[engine]\n", "[engine]\ncontact_frequency_hz = 60\n");
    let grown = write(&dir, "grown.toml", &soft_text);
    let out = exit(&run(&dir, &grown, &[]), 0);
    let g = gate(&summary(&dir), "creep_fraction")
        .cloned()
        .expect("the default creep gate");
    assert!(g["value"].as_f64().unwrap() < 0.0025, "{out}");
    // Balls of the URDF's radius roll on r − δ/2: the wheels creep about 3 mm/s below the slip
    // threshold (at 0.6 m/s), and the gate fails.
    let soft = write(
        &dir,
        "soft.toml",
        &soft_text.replace("[engine]\n", "[engine]\nsettled_rolling_radius = false\n"),
    );
    let out = exit(&run(&dir, &soft, &[]), 1);
    let sum = summary(&dir);
    assert_eq!(sum["path"]["outcome"], "HOLDS", "no slip interval: {out}");
    let creep = &sum["comparison"]["slip"][0]["creep"];
    assert!(creep["mean_speed_mps"].as_f64().unwrap() > 0.002, "{creep}");
    assert!(creep["distance_m"].as_f64().unwrap() > 0.01, "{creep}");
    let g = gate(&sum, "creep_fraction").expect("the default creep gate");
    assert_eq!(
        (&g["pass"], &g["question"]),
        (&Value::Bool(false), &Value::from("path")),
        "{out}"
    );
    assert!(out.contains("mm/s mean"), "{out}");
    // A bound of the scenario's own replaces the default.
    let own = write(
        &dir,
        "own.toml",
        &(std::fs::read_to_string(&soft).unwrap() + "[tolerances]\nmax_creep_fraction = 0.01\n"),
    );
    exit(&run(&dir, &own, &[]), 0);
}

#[test]
fn verdict_rules_that_cannot_hold_are_refused_or_fail() {
    let dir = scratch("verdict_rules");
    let straight = "[[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.5, 0.0]]";
    let ddmr = root().join("urdf/ddmr.urdf").display().to_string();
    // Issue 23 item 9: a minimum slip duration no shorter than the run.
    let f = write(
        &dir,
        "long.toml",
        &scenario(
            "long",
            &ddmr,
            0.355,
            straight,
            0.3,
            0.5,
            "[slip]\nmin_duration_s = 100\n",
        ),
    );
    let err = exit(&run(&dir, &f, &[]), 2);
    assert!(
        err.contains("long.toml") && err.contains("slip.min_duration_s"),
        "{err}"
    );
    // Item 11: a gate the drive mode cannot fail.
    let f = write(
        &dir,
        "open.toml",
        &scenario(
            "open",
            &ddmr,
            0.355,
            straight,
            0.3,
            0.5,
            "[tolerances]\nmax_torque_residual_rms_nm = 0.01\n",
        )
        .replace("drive = \"feedforward_pi\"", "drive = \"open_loop\""),
    );
    let err = exit(&run(&dir, &f, &[]), 2);
    assert!(
        err.contains("open.toml") && err.contains("tolerances.max_torque_residual_rms_nm"),
        "{err}"
    );
    // Item 14: an expected engine slip onset on a run without slip is a failed gate.
    let f = write(
        &dir,
        "window.toml",
        &scenario(
            "window",
            &ddmr,
            0.355,
            straight,
            0.3,
            0.5,
            "[expect]\nengine_slip_onset_window_s = [0.0, 1.0]\n",
        ),
    );
    let out = exit(&run(&dir, &f, &[]), 1);
    let g = gate(&summary(&dir), "engine_slip_onset_s")
        .cloned()
        .unwrap();
    assert_eq!(
        (g["value"].as_f64(), &g["pass"]),
        (Some(-1.0), &Value::Bool(false)),
        "{out}"
    );
}

/// Issue 32: a TurtleBot 4-like robot (Create 3 base, CoM 3.8 mm ahead of the axle, 1.6 N on its
/// front caster of 53 N) launched at 1 m/s²: its caster lifts where the model says (a > g d / h
/// = 0.42 m/s²) and the engine's robot pitches back onto its wheels. The path TIPS on both
/// sides, their onsets compared (`tip_onset_error_s` within 0.2 s), exit 1 with every output;
/// the engine's robot, its chassis without a collider, goes on pitching until it has fallen
/// over, and the run says so.
#[test]
fn a_turtlebot4_like_launch_tips_on_both_sides_with_every_output() {
    let dir = scratch("verdict_tb4_launch");
    let f = write(
        &dir,
        "tb4.toml",
        &scenario(
            "tb4_launch",
            "turtlebot4_like.urdf",
            0.355,
            "[[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [2.0, 0.0]]",
            0.5,
            1.0,
            "",
        ),
    );
    let out = exit(&run(&dir, &f, &[]), 1);
    let first = out.lines().next().unwrap();
    assert!(
        first.contains("path TIPS: the model's demand lifts the casters at t = 0.000 s")
            && first.contains("the engine's robot lifts the casters at t = 0.00"),
        "{out}"
    );
    assert!(out.contains("the robot has fallen over"), "{out}");
    for file in [
        "summary.json",
        "report.md",
        "timeseries.csv",
        "path.png",
        "eta.png",
        "timings.json",
    ] {
        assert!(dir.join("o").join(file).is_file(), "{file} missing: {out}");
    }
    let sum = summary(&dir);
    assert_eq!(sum["path"]["outcome"], "TIPS");
    assert_eq!(sum["path"]["engine_lifts_at"]["wheel"], "casters");
    let model_t = sum["path"]["wheel_lifts_at"]["t_s"].as_f64().unwrap();
    let engine_t = sum["path"]["engine_lifts_at"]["t_s"].as_f64().unwrap();
    assert!((engine_t - model_t).abs() <= 0.2, "{model_t} vs {engine_t}");
    for metric in ["tip_agreement", "tip_onset_error_s"] {
        assert_eq!(gate(&sum, metric).unwrap()["pass"], true, "{metric}: {out}");
    }
    assert_eq!(gate(&sum, "path_holds").unwrap()["pass"], false);
    // The same robot launched at 0.25 m/s² holds: the caster stays down.
    let gentle = write(
        &dir,
        "gentle.toml",
        &std::fs::read_to_string(&f)
            .unwrap()
            .replace("accel_limit_mps2 = 1", "accel_limit_mps2 = 0.25"),
    );
    let out = exit(&run(&dir, &gentle, &[]), 0);
    assert!(out.starts_with("tb4_launch: PASS: path HOLDS"), "{out}");
}
