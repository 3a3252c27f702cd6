//! The robot's own drive (issue 33): the wheel-speed PI's gains from a bandwidth and each
//! mode's inertia, the tracking verdict (`LOST`) when the drive loses the path before any slip,
//! and the motors' torque–speed lines in the engine, the profile and the verdict
//! (`MOTOR-LIMITED`).
//!
//! The heavy robot is `urdf/gallery/heavy_rear_com.urdf`, written for these tests like a
//! MiR250's published description (107 kg chassis, CoM 5 cm behind the axle, four swivel
//! casters, wheel joints limited to effort 250 N m and velocity 20 rad/s).

use std::path::Path;
use std::process::Output;

use serde_json::Value;

use cosim::backend::run;
use cosim::engine::{DriveCommand, EngineSettings, StartState};
use cosim::model::{JointNames, Motor, load_robot};

use crate::common::*;

/// The paper's path (`scenarios/paper.toml`).
const PAPER: &str = "[[0.0, 0.0], [0.8, 1.05], [1.6, 0.25], [2.2, -1.15], [3.2, -1.4], [4.0, 0.0], [4.6, 1.25], [5.6, 1.5], [6.6, 0.0], [7.8, -0.9]]";

/// A 6 m straight.
const STRAIGHT: &str = "[[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [6.0, 0.0]]";

/// A 12 m straight.
const LONG_STRAIGHT: &str = "[[0.0, 0.0], [4.0, 0.0], [8.0, 0.0], [12.0, 0.0]]";

/// A scenario on `urdf` (a path) with μ, the path `points`, the cruise speed and acceleration
/// limit, driven by the feed-forward and the PI, and `tail` (more sections).
fn scenario(urdf: &Path, mu: f64, points: &str, v: f64, a: f64, tail: &str) -> String {
    format!(
        "name = \"drive\"\n[robot]\nurdf = {:?}\n[friction]\nmu = {mu}\n[trajectory]\npoints_m = {points}\ncruise_speed_mps = {v}\naccel_limit_mps2 = {a}\n[engine]\ndrive = \"feedforward_pi\"\n{tail}",
        s(urdf)
    )
}

/// `cosim run FILE --out DIR/o --force` from `dir`: the exit code, the first line, the summary.
fn run_cli(dir: &Path, text: &str) -> (Option<i32>, String, Value) {
    let file = write(dir, "drive.toml", text);
    let out = dir.join("o");
    let o: Output = cosim(&["run", s(&file), "--out", s(&out), "--force"], dir);
    let said = format!("{}{}", stdout(&o), stderr(&o));
    assert!(!said.contains("panicked"), "{said}");
    let summary = std::fs::read_to_string(out.join("summary.json"))
        .unwrap_or_else(|_| panic!("no summary: {said}"));
    (
        o.status.code(),
        said.lines().next().unwrap_or("").to_string(),
        serde_json::from_str(&summary).unwrap(),
    )
}

fn gate<'a>(summary: &'a Value, metric: &str) -> &'a Value {
    summary["comparison"]["gates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["metric"] == metric)
        .unwrap_or_else(|| panic!("no gate {metric}"))
}

/// μ of the heavy robot's floor (rubber on concrete): its critical speed on the paper path is
/// then 0.90 m/s.
const HEAVY_MU: f64 = 0.65;

/// 85 % of that critical speed, m/s.
const HEAVY_SPEED_MPS: f64 = 0.767;

#[test]
fn a_heavy_robot_with_its_com_behind_the_axle_holds_at_85_percent_of_critical_and_weak_gains_lose_it()
 {
    let dir = scratch("drive_heavy");
    let urdf = gallery("heavy_rear_com.urdf");
    // The default controller: the run holds and agrees, 12 mm off at worst.
    let own = "[tolerances]\nmax_path_divergence_m = 0.05\n";
    let text = scenario(&urdf, HEAVY_MU, PAPER, HEAVY_SPEED_MPS, 0.3, own);
    let (code, first, sum) = run_cli(&dir, &text);
    assert_eq!(code, Some(0), "{first}");
    assert!(
        first.contains("path HOLDS") && first.contains("AGREE"),
        "{first}"
    );
    let critical = sum["critical"]["speed_mps"].as_f64().unwrap();
    let ratio = HEAVY_SPEED_MPS / critical;
    assert!(
        (0.84..=0.86).contains(&ratio),
        "{HEAVY_SPEED_MPS} / {critical}"
    );
    let held = sum["comparison"]["max_path_divergence_m"].as_f64().unwrap();
    eprintln!("default gains: {held:.4} m off at worst, critical {critical:.3} m/s");
    assert!(held < 0.05, "{held}");
    // The old fixed gains (kp 0.05, ki 0.5: the 10 kg robot's) let the robot weave: 0.21 m off
    // at worst, 17 times the default's, which the scenario's 0.05 m bound catches as a
    // disagreement, never as slip. (Before the engine's wheels rolled on their radius, issue 32,
    // the same gains lost the path: 0.56 m.)
    let old = "pi_kp_nm_per_radps = 0.05\npi_ki_nm_per_rad = 0.5\n[tolerances]\nmax_path_divergence_m = 0.05\n";
    let (code, first, sum) = run_cli(
        &dir,
        &scenario(&urdf, HEAVY_MU, PAPER, HEAVY_SPEED_MPS, 0.3, old),
    );
    assert_eq!(code, Some(1), "{first}");
    assert!(
        first.contains("DISAGREE (max_path_divergence_m)") && !first.contains("SLIPS"),
        "{first}"
    );
    let weave = sum["comparison"]["max_path_divergence_m"].as_f64().unwrap();
    eprintln!("old gains: {weave:.3} m off at worst");
    assert!(weave > 10.0 * held && weave > 0.1, "{weave} against {held}");
    // Gains of 0.4 times those (kp 0.02, ki 0.2) lose it before any slip: a tracking verdict
    // naming when the error passed the track, never SLIPS.
    let weak = "pi_kp_nm_per_radps = 0.02\npi_ki_nm_per_rad = 0.2\n[tolerances]\nmax_path_divergence_m = 0.05\n";
    let (code, first, sum) = run_cli(
        &dir,
        &scenario(&urdf, HEAVY_MU, PAPER, HEAVY_SPEED_MPS, 0.3, weak),
    );
    assert_eq!(code, Some(1), "{first}");
    assert!(
        first.contains("path LOST") && !first.contains("SLIPS"),
        "{first}"
    );
    let track = 2.0 * sum["robot"]["params"]["half_track_m"].as_f64().unwrap();
    let path = &sum["path"];
    assert_eq!(path["lost_path_bound_m"].as_f64().unwrap(), track);
    let lost_s = path["engine_left_path_at"]["t_s"].as_f64().unwrap();
    assert!(first.contains(&format!("t = {lost_s:.3} s")), "{first}");
    let worst = sum["comparison"]["max_path_divergence_m"].as_f64().unwrap();
    eprintln!("weak gains: left the path (> {track} m) at {lost_s:.3} s, worst {worst:.3} m");
    assert!(worst > track, "{worst}");
    // `engine_left_path` reads what happened, and fails.
    let g = gate(&sum, "engine_left_path");
    assert_eq!(
        (g["value"].as_f64(), &g["pass"]),
        (Some(1.0), &Value::Bool(false))
    );
}

#[test]
fn a_robot_whose_urdf_caps_its_wheel_speed_asked_faster_gets_the_motor_verdict() {
    // The heavy robot's wheels: effort 250 N m, velocity 20 rad/s, so 1.25 m/s at r = 0.0625 m.
    // Asked for 1.6 m/s on a straight with 0.3 m/s² ramps, the demand leaves the motors' line
    // where 250 (1 − ω / 20) falls to the ramp's torque r M_eff a / 2, at ω = 19.92 rad/s
    // (t = 4.15 s).
    let dir = scratch("drive_capped");
    let urdf = gallery("heavy_rear_com.urdf");
    let (code, first, sum) = run_cli(
        &dir,
        &scenario(&urdf, HEAVY_MU, LONG_STRAIGHT, 1.6, 0.3, ""),
    );
    assert_eq!(code, Some(1), "{first}");
    assert!(first.contains("path MOTOR-LIMITED"), "{first}");
    assert!(first.contains("motor at t = "), "{first}");
    let p = &sum["robot"]["params"];
    let (r, m, iw) = (
        p["wheel_radius_m"].as_f64().unwrap(),
        p["mass_kg"].as_f64().unwrap(),
        p["wheel_axial_inertia_kgm2"].as_f64().unwrap(),
    );
    let ramp_tau = r * (m + 2.0 * iw / (r * r)) * 0.3 / 2.0;
    let omega = 20.0 * (1.0 - ramp_tau / 250.0);
    let t_expected = omega * r / 0.3;
    let path = &sum["path"];
    let at = &path["motor_limit_at"];
    let t = at["t_s"].as_f64().unwrap();
    eprintln!("motor limit at {t:.3} s (closed form {t_expected:.3} s), {first}");
    assert_close(t, t_expected, 0.01, "when the demand leaves the line");
    let first_excess = &path["motor_excess_first"];
    // At cruise the wheels are asked 1.6 / r = 25.6 rad/s, 5.6 rad/s past the no-load speed.
    let worst = &path["motor_excess_worst"][1];
    assert_close(
        worst["speed_beyond_radps"].as_f64().unwrap(),
        1.6 / r - 20.0,
        0.01,
        "the worst speed excess",
    );
    assert_close(
        first_excess["speed_radps"].as_f64().unwrap(),
        omega,
        0.05,
        "the wheel's speed there",
    );
    // The engine's motors hold the robot below the no-load speed all along, torque-driven and
    // in velocity mode (rapier's joint motors, their force bounded by the line).
    let top_speed = || {
        let csv = std::fs::read_to_string(dir.join("o/timeseries.csv")).unwrap();
        let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = head.iter().position(|h| *h == "eng_v_mps").unwrap();
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
            .fold(0.0, f64::max)
    };
    let pi_top = top_speed();
    let velocity = scenario(&urdf, HEAVY_MU, LONG_STRAIGHT, 1.6, 0.3, "").replace(
        "drive = \"feedforward_pi\"",
        "drive = \"velocity\"\nsolver_iterations = 12",
    );
    let (code, first, _) = run_cli(&dir, &velocity);
    assert_eq!(code, Some(1), "{first}");
    assert!(first.contains("path MOTOR-LIMITED"), "{first}");
    let velocity_top = top_speed();
    for (mode, fastest) in [("feedforward_pi", pi_top), ("velocity", velocity_top)] {
        eprintln!(
            "{mode}: engine top speed {fastest:.4} m/s against r ω₀ = {:.4}",
            20.0 * r
        );
        assert!(fastest <= 20.0 * r * 1.002, "{mode}: {fastest}");
        assert!(fastest >= 20.0 * r * 0.98, "{mode}: {fastest}");
    }
}

#[test]
fn the_engine_follows_a_torque_speed_line_to_its_closed_form() {
    // The paper robot with a line of stall torque 0.3 N m and no-load speed 20 rad/s on each
    // wheel, given 5 N m open loop: the motors hold the torque at 0.3 (1 − ω / 20), so on the
    // straight V(t) = r ω₀ (1 − exp(−t / T)), T = r² M_eff ω₀ / (2 τ_s), M_eff = m + 2 Iw / r².
    let mut robot = load_robot(&urdf(), &JointNames::default())
        .unwrap()
        .with_isotropic_wheels();
    let line = Motor {
        stall_torque_nm: 0.3,
        no_load_speed_radps: 20.0,
        continuous_torque_nm: None,
        source: "test",
    };
    robot.left.motor = Some(line);
    robot.right.motor = Some(line);
    let p = robot.params();
    let (r, dt) = (p.wheel_radius_m, 1e-3);
    let m_eff = p.mass_kg + 2.0 * p.wheel_axial_inertia_kgm2 / (r * r);
    let tau = r * r * m_eff * 20.0 / (2.0 * 0.3);
    let commands: Vec<DriveCommand> = (1..=3000)
        .map(|k| DriveCommand {
            t_s: k as f64 * dt,
            tau_ff_nm: [5.0; 2],
            wheel_speed_ref_radps: [0.0; 2],
            reference_position_m: [0.0; 2],
        })
        .collect();
    let out = run(
        &robot,
        0.355,
        &EngineSettings::default(),
        dt,
        &StartState::default(),
        &commands,
        |_, _| {},
    )
    .unwrap();
    let v0 = 20.0 * r;
    let mut worst = 0.0f64;
    for k in [249, 499, 999, 1999, 2999] {
        let step = &out.steps[k];
        let expected = v0 * (1.0 - (-step.t_s / tau).exp());
        worst = worst.max((step.v_mps - expected).abs() / v0);
        // The applied torque is the line's at the wheel's speed.
        let w = step.wheel_speed_radps[0];
        assert!(
            step.tau_applied_nm[0] <= 0.3 * (1.0 - w / 20.0) + 0.3 * 0.02,
            "{step:?}"
        );
    }
    eprintln!("T = {tau:.3} s, V0 = {v0:.4} m/s: worst |V − closed form| {worst:.2e} of V0");
    assert!(worst < 0.01, "{worst}");
}

#[test]
fn the_profile_accelerates_on_the_line_as_its_closed_form_says() {
    // `[drive]`: a motor of 0.1 N m stall torque and 60 rad/s no-load speed behind a 3:1
    // gearbox (at the wheel 0.3 N m, 20 rad/s), on the paper robot on a straight. Wherever the
    // line holds the friction-limited profile back, its acceleration at speed V is
    // 2 τ_s (1 − V / (r ω₀)) / (r M_eff), and it never passes r ω₀.
    let dir = scratch("drive_profile");
    let text = scenario(
        &urdf(),
        0.355,
        STRAIGHT,
        2.0,
        5.0,
        "[drive]\nstall_torque_nm = 0.1\nno_load_speed_radps = 60.0\ngear_ratio = 3.0\n",
    )
    .replace(
        "accel_limit_mps2 = 5",
        "accel_limit_mps2 = 5\nprofile = \"friction_limited\"\neta_margin = 0.1",
    );
    let file = write(&dir, "line.toml", &text);
    let out = dir.join("p");
    let o = cosim(&["profile", s(&file), "--out", s(&out), "--force"], &dir);
    assert_ne!(o.status.code(), Some(2), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let p = load_robot(&urdf(), &JointNames::default())
        .unwrap()
        .with_isotropic_wheels()
        .params();
    let r = p.wheel_radius_m;
    let m_eff = p.mass_kg + 2.0 * p.wheel_axial_inertia_kgm2 / (r * r);
    let v0 = 20.0 * r;
    let (mut on_line, mut worst, mut top) = (0, 0.0f64, 0.0f64);
    for l in csv.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let (v, a) = (f[2].parse::<f64>().unwrap(), f[3].parse::<f64>().unwrap());
        top = top.max(v);
        if f[7] == "wheel_speed" && a > 0.0 && v > 0.05 {
            on_line += 1;
            let expected = 2.0 * 0.3 * (1.0 - v / v0) / (r * m_eff);
            worst = worst.max((a - expected).abs() / expected);
        }
    }
    eprintln!(
        "{on_line} points on the line, worst acceleration error {worst:.2e}; top {top:.4} m/s against r ω₀ = {v0:.4}"
    );
    assert!(on_line > 100, "{on_line}");
    assert!(worst < 0.01, "{worst}");
    assert!(top <= v0 * (1.0 + 1e-6) && top > 0.95 * v0, "{top}");
}

#[test]
fn bad_drive_and_gain_inputs_are_refused_with_the_file_and_the_field() {
    let dir = scratch("drive_inputs");
    for (tail, field) in [
        (
            "[drive]\nstall_torque_nm = -1.0\nno_load_speed_radps = 10.0\n",
            "drive.stall_torque_nm",
        ),
        (
            "[drive]\nstall_torque_nm = nan\nno_load_speed_radps = 10.0\n",
            "drive.stall_torque_nm",
        ),
        (
            "[drive]\nstall_torque_nm = 1.0\n",
            "drive.no_load_speed_radps",
        ),
        (
            "[drive]\nstall_torque_nm = 1.0\nno_load_speed_radps = 10.0\ncontinuous_torque_nm = 2.0\n",
            "drive.continuous_torque_nm",
        ),
        ("[drive]\ngear_ratio = 0.0\n", "drive.gear_ratio"),
        (
            "[drive]\nrotor_inertia_kgm2 = -1e-5\n",
            "drive.rotor_inertia_kgm2",
        ),
        ("[drive]\nstall_torque = 1.0\n", "stall_torque"),
        (
            "[engine]\npi_bandwidth_hz = nan\n",
            "engine.pi_bandwidth_hz",
        ),
        (
            "[engine]\npi_damping_ratio = 0.0\n",
            "engine.pi_damping_ratio",
        ),
        (
            "[engine]\npi_kp_nm_per_radps = -0.1\n",
            "engine.pi_kp_nm_per_radps",
        ),
    ] {
        let f = write(&dir, "bad.toml", &tiny_text(tail));
        let o = cosim(&["run", s(&f), "--out", s(&dir.join("o")), "--force"], &dir);
        let said = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{tail}: {said}");
        assert!(
            said.contains("bad.toml") && said.contains(field),
            "{tail}: {said}"
        );
    }
}

#[test]
fn the_example_controller_file_bounds_a_profile_and_names_a_wheel_mismatch() {
    // `scenarios/controllers/heavy_diff_drive.yaml`: linear.x.max_velocity 0.6 m/s,
    // max_acceleration 0.4 m/s², angular.z.max_velocity 0.8 rad/s. The heavy robot's
    // friction-limited profile on the paper path without it reaches 1.25 m/s; with it, no
    // point is faster than 0.6 m/s, turns faster than 0.8 rad/s or accelerates beyond 0.4.
    let dir = scratch("drive_controller");
    let yaml = root().join("scenarios/controllers/heavy_diff_drive.yaml");
    let base = scenario(
        &gallery("heavy_rear_com.urdf"),
        HEAVY_MU,
        PAPER,
        2.0,
        2.0,
        "",
    )
    .replace(
        "accel_limit_mps2 = 2",
        "accel_limit_mps2 = 2\nprofile = \"friction_limited\"",
    );
    let profile = |name: &str, text: &str| -> Vec<Vec<f64>> {
        let f = write(&dir, name, text);
        let out = dir.join(name.replace(".toml", ""));
        let o = cosim(&["profile", s(&f), "--out", s(&out), "--force"], &dir);
        assert_ne!(o.status.code(), Some(2), "{}", stderr(&o));
        std::fs::read_to_string(out.join("profile.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').take(5).map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let peak =
        |rows: &[Vec<f64>], col: usize| rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max);
    let free = profile("free.toml", &base);
    let with = format!("{base}[drive]\ncontroller = {:?}\n", s(&yaml));
    let bounded = profile("bounded.toml", &with);
    eprintln!(
        "without the file: {:.3} m/s, {:.3} rad/s, {:.3} m/s²; with it: {:.3} m/s, {:.3} rad/s, {:.3} m/s²",
        peak(&free, 2),
        peak(&free, 4),
        peak(&free, 3),
        peak(&bounded, 2),
        peak(&bounded, 4),
        peak(&bounded, 3)
    );
    assert!(
        peak(&free, 2) > 0.9 && peak(&free, 4) > 1.0,
        "the file must bind"
    );
    assert!(
        peak(&bounded, 2) <= 0.6 * (1.0 + 1e-9),
        "{}",
        peak(&bounded, 2)
    );
    assert!(
        peak(&bounded, 4) <= 0.8 * (1.0 + 1e-6),
        "{}",
        peak(&bounded, 4)
    );
    assert!(
        peak(&bounded, 3) <= 0.4 * (1.0 + 1e-9),
        "{}",
        peak(&bounded, 3)
    );
    assert!(
        peak(&bounded, 2) > 0.55,
        "the cap is reached: {}",
        peak(&bounded, 2)
    );
    // A trapezoidal run says what the file bounded; a file whose separation is not the URDF's
    // is named with both numbers.
    let wrong = write(
        &dir,
        "wrong.yaml",
        &std::fs::read_to_string(&yaml)
            .unwrap()
            .replace("wheel_separation: 0.4452", "wheel_separation: 0.50"),
    );
    let text = scenario(
        &gallery("heavy_rear_com.urdf"),
        HEAVY_MU,
        STRAIGHT,
        1.0,
        1.0,
        "",
    ) + &format!("[drive]\ncontroller = {:?}\n", s(&wrong));
    let (_, _, sum) = run_cli(&dir, &text);
    let warnings: Vec<&str> = sum["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings.iter().any(|w| w.contains(
            "linear.x.max_velocity 0.6 m/s bounds trajectory.cruise_speed_mps (1 -> 0.6)"
        )),
        "{warnings:?}"
    );
    assert!(
        warnings.iter().any(|w| w.contains(
            "wheel_separation × multiplier = 0.5000 m, but the URDF's wheels are 0.4452 m apart"
        )),
        "{warnings:?}"
    );
    assert_eq!(
        sum["trajectory"]["cruise_speed_mps"].as_f64(),
        Some(0.6),
        "{}",
        sum["trajectory"]
    );
    // A broken file is exit 2 naming the scenario's field and the file's line.
    let broken = write(
        &dir,
        "broken.yaml",
        "diff_drive_controller:\n  - wheel_radius\n",
    );
    let f = write(
        &dir,
        "broken.toml",
        &(scenario(
            &gallery("heavy_rear_com.urdf"),
            HEAVY_MU,
            STRAIGHT,
            1.0,
            1.0,
            "",
        ) + &format!("[drive]\ncontroller = {:?}\n", s(&broken))),
    );
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("b")), "--force"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let said = stderr(&o);
    assert!(
        said.contains("drive.controller")
            && said.contains("broken.yaml")
            && said.contains("line 2"),
        "{said}"
    );
}
