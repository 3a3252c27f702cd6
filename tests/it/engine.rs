//! The rapier side against closed forms and the analytic model.

use cosim::backend::{run, settle_report};
use cosim::dynamics::{ModelOptions, solve_sample};
use cosim::engine::{DriveCommand, EngineSettings, EngineStop, StartState};
use cosim::model::{JointNames, Robot, load_robot};
use cosim::pipeline::run_scenario;
use cosim::scenario::Scenario;

use crate::common::*;

const MU: f64 = 0.355;
const DT: f64 = 0.001;

fn robot() -> Robot {
    load_robot(&urdf(), &JointNames::default())
        .unwrap()
        .with_isotropic_wheels()
}

fn constant_torque(tau: f64, duration_s: f64) -> Vec<DriveCommand> {
    (1..=(duration_s / DT) as usize)
        .map(|k| DriveCommand {
            t_s: k as f64 * DT,
            tau_ff_nm: [tau, tau],
            wheel_speed_ref_radps: [0.0; 2],
            reference_position_m: [0.0; 2],
        })
        .collect()
}

fn accel(tau: f64) -> f64 {
    let p = robot().params();
    let r = p.wheel_radius_m;
    2.0 * tau / (r * (p.mass_kg + 2.0 * p.wheel_axial_inertia_kgm2 / (r * r)))
}

/// Tolerance of the straight-line acceleration, relative.
pub const ACCELERATION_TOL: f64 = 0.005;

/// Largest contact-point speed allowed while accelerating without slip, m/s.
pub const ACCELERATION_SLIP_MPS: f64 = 0.005;

/// Tolerance of the slip-onset torque against the analytic traction limit, relative.
pub const TRACTION_LIMIT_TOL: f64 = 0.03;

/// Tolerance of each static load against the closed form, relative.
pub const STATIC_LOAD_TOL: f64 = 0.005;

/// The engine's straight-line acceleration under constant torques 0.1 and 0.3 N m (measured
/// from 0.5 to 1 s) against the model's: the worst relative error, and the largest
/// contact-point speed at 1 s, m/s.
pub fn acceleration_error(s: &EngineSettings) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for tau in [0.1, 0.3] {
        let out = run(
            &robot(),
            MU,
            s,
            DT,
            &StartState::default(),
            &constant_torque(tau, 1.0),
            |_, _| {},
        )
        .unwrap();
        let (a, b) = (&out.steps[499], &out.steps[999]);
        let measured = (b.v_mps - a.v_mps) / (b.t_s - a.t_s);
        let expected = accel(tau);
        eprintln!("tau {tau}: engine a = {measured}, analytic {expected}");
        let slip = b.slip_speed_mps.iter().copied().fold(0.0, f64::max);
        worst = (
            worst.0.max((measured / expected - 1.0).abs()),
            worst.1.max(slip),
        );
    }
    worst
}

#[test]
fn straight_line_acceleration_matches_the_model() {
    let (err, slip) = acceleration_error(&EngineSettings::default());
    assert!(err <= ACCELERATION_TOL, "acceleration error {err}");
    assert!(slip < ACCELERATION_SLIP_MPS, "no slip expected: {slip} m/s");
}

fn engine_slips(s: &EngineSettings, tau: f64) -> bool {
    let out = run(
        &robot(),
        MU,
        s,
        DT,
        &StartState::default(),
        &constant_torque(tau, 0.4),
        |_, _| {},
    )
    .unwrap();
    out.steps
        .last()
        .unwrap()
        .slip_ratio
        .iter()
        .any(|s| s.abs() > 0.05)
}

/// The engine's slip-onset torque against the analytic traction limit with load transfer:
/// engine / analytic − 1.
pub fn traction_limit_error(s: &EngineSettings) -> f64 {
    let p = robot().params();
    let eta = |tau: f64| {
        let s = sample(0.1, accel(tau), 0.0, 0.0);
        solve_sample(&p, &ModelOptions::default(), MU, &s).eta[0]
    };
    let bisect = |f: &dyn Fn(f64) -> bool| {
        let (mut lo, mut hi) = (0.2, 2.0);
        while hi - lo > 1e-3 {
            let m = 0.5 * (lo + hi);
            if f(m) { hi = m } else { lo = m }
        }
        0.5 * (lo + hi)
    };
    let analytic = bisect(&|t| eta(t) >= 1.0);
    let engine = bisect(&|t| engine_slips(s, t));
    eprintln!("slip onset torque: engine {engine:.4} N m, analytic {analytic:.4} N m");
    engine / analytic - 1.0
}

#[test]
fn traction_limit_torque_matches_the_analytic_limit_with_load_transfer() {
    let err = traction_limit_error(&EngineSettings::default());
    assert!(
        err.abs() <= TRACTION_LIMIT_TOL,
        "slip onset torque error {err}"
    );
}

/// The engine's static loads after settling against the closed form: the worst relative error.
pub fn static_load_error(s: &EngineSettings) -> f64 {
    let r = robot();
    let c = settle_report(&r, MU, s, DT).unwrap();
    let analytic = cosim::dynamics::normal_loads(&r.params(), 0.0, 0.0, 0.0, 0.0).normal_n;
    c.static_normal_n
        .iter()
        .zip(analytic)
        .map(|(engine, model)| (engine / model - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn static_loads_and_inertia_match_the_model() {
    let r = robot();
    let p = r.params();
    let err = static_load_error(&EngineSettings::default());
    assert!(err <= STATIC_LOAD_TOL, "static load error {err}");
    let c = settle_report(&r, MU, &EngineSettings::default(), DT).unwrap();
    assert_close(c.mass_kg, p.mass_kg, 1e-9, "engine mass");
    assert_close(
        c.yaw_inertia_about_axle_kgm2,
        p.yaw_inertia_about_axle_kgm2,
        1e-6,
        "engine yaw inertia",
    );
    assert_close(
        c.contact_mu[0],
        MU,
        1e-12,
        "contact mu read from the manifold",
    );
    assert_close(c.caster_contact_mu, 0.0, 0.0, "caster friction");
}

#[test]
fn velocity_mode_reads_back_the_feedforward_torque() {
    let s = Scenario::load(&root().join("scenarios/straight_velocity.toml")).unwrap();
    let res = run_scenario(&s, |_, _| {}).unwrap();
    for d in res.comparison.eta_rms_difference {
        assert!(d < 0.01, "straight line: engine vs predicted eta RMS {d}");
    }
    // During the acceleration ramp (skip the first 200 ms while the motors take up the load).
    for (e, d) in res
        .engine
        .steps
        .iter()
        .zip(&res.analytic.prediction.samples)
        .skip(200)
        .take(750)
    {
        for w in 0..2 {
            assert!(
                (e.tau_applied_nm[w] - d.tau_nm[w]).abs() <= 0.01 * d.tau_nm[w].abs(),
                "t = {}: motor torque {} N m, analytic {} N m",
                e.t_s,
                e.tau_applied_nm[w],
                d.tau_nm[w]
            );
            assert!(
                (e.eta[w] - d.eta[w]).abs() <= 0.01 * d.eta[w],
                "t = {}: engine eta {}, predicted {}",
                e.t_s,
                e.eta[w],
                d.eta[w]
            );
        }
    }
}

/// Whether two runs of `s` give the same engine steps, predictions and comparison, bit for bit
/// (Debug prints every f64 to round trip, and the sign of zero: equal text is equal bits).
pub fn runs_are_bit_identical(s: &Scenario) -> Result<(), String> {
    let a = run_scenario(s, |_, _| {}).unwrap();
    let b = run_scenario(s, |_, _| {}).unwrap();
    if a.engine.steps.len() != b.engine.steps.len() {
        return Err("step counts differ".into());
    }
    for (x, y) in a.engine.steps.iter().zip(&b.engine.steps) {
        if format!("{x:?}") != format!("{y:?}") {
            return Err(format!("step at t = {} differs", x.t_s));
        }
    }
    let (pa, pb) = (
        &a.analytic.prediction.samples,
        &b.analytic.prediction.samples,
    );
    if format!("{pa:?}") != format!("{pb:?}") {
        return Err("predictions differ".into());
    }
    if format!("{:?}", a.comparison) != format!("{:?}", b.comparison) {
        return Err("comparisons differ".into());
    }
    Ok(())
}

#[test]
fn two_runs_are_bit_identical() {
    let s = Scenario::load(&root().join("scenarios/circle_arc.toml")).unwrap();
    runs_are_bit_identical(&s).unwrap();
}

#[test]
fn paper_path_at_0_2_mps_does_not_slip_in_the_engine() {
    let s = Scenario::load(&root().join("scenarios/paper.toml")).unwrap();
    let res = run_scenario(&s, |_, _| {}).unwrap();
    assert!(
        !res.comparison.engine_slip,
        "engine slip on the paper path: {:?}",
        res.comparison.slip
    );
    assert!(!res.comparison.predicted_slip);
    assert!(res.comparison.pass, "gates: {:?}", res.comparison.gates);
}

/// 5 N m on each wheel (seven times the traction limit): the wheels slide at μN (η = 1 at every
/// step) while they spin up past 2000 rad/s, the engine splitting its steps to resolve them, and
/// the reaction of 10 N m pitches the chassis up onto its wheels (its front caster off the ground
/// from the first step) until it has fallen over: the run stops there, a result with its reason,
/// everything before it kept.
#[test]
fn a_wheel_spinning_past_2000_rad_per_s_slides_at_mu_n_until_the_robot_falls_over() {
    let out = run(
        &robot(),
        MU,
        &EngineSettings::default(),
        DT,
        &StartState::default(),
        &constant_torque(5.0, 0.5),
        |_, _| {},
    )
    .expect("falling over is not an error");
    let Some(EngineStop::Overturned { t_s, tilt_rad }) = out.stop else {
        panic!("expected the overturned stop, got {:?}", out.stop);
    };
    assert!(tilt_rad > std::f64::consts::FRAC_PI_4, "{tilt_rad}");
    assert!(t_s > 0.05 && t_s < 0.5, "stopped at {t_s} s");
    assert_eq!(out.steps.len(), out.step_count);
    let fastest = out
        .steps
        .iter()
        .map(|s| s.wheel_speed_radps[0].abs())
        .fold(0.0, f64::max);
    assert!(fastest > 2000.0, "the wheels reached {fastest} rad/s");
    for s in &out.steps[5..] {
        assert!(
            s.eta[0].min(s.eta[1]) > 0.999 && s.normal_n[2] == 0.0,
            "at {} s: η {:?}, caster load {} N",
            s.t_s,
            s.eta,
            s.normal_n[2]
        );
    }
}

#[test]
fn a_runaway_is_a_health_error_with_its_time() {
    let settings = EngineSettings {
        max_speed_mps: 0.5,
        ..EngineSettings::default()
    };
    let err = run(
        &robot(),
        MU,
        &settings,
        DT,
        &StartState::default(),
        &constant_torque(0.3, 5.0),
        |_, _| {},
    )
    .unwrap_err();
    match err {
        cosim::Error::EngineHealth {
            time_s,
            ref message,
        } => {
            assert!(time_s > 0.0 && time_s < 5.0, "detected at {time_s} s");
            assert!(message.contains("engine.max_speed_mps = 0.5"), "{message}");
        }
        other => panic!("expected an engine health error, got {other:#}"),
    }
}

/// The paper's drag torques on a straight line with no divergence limit: the robot accelerates
/// away from the reference, its wheels gripping (friction use 0.86–0.95) up to about 25 m/s (500
/// rad/s, past the old 60 rad/s stop), and the run goes to the path's end: no stop line, the
/// final position error the path end's, the default divergence gate failed (exit 1).
#[test]
fn a_run_past_the_old_spin_bound_runs_to_the_paths_end() {
    let dir = scratch("unresolved_spin");
    let text = std::fs::read_to_string(root().join("scenarios/straight_paper_drag.toml"))
        .unwrap()
        .replace("../urdf/ddmr.urdf", &urdf().display().to_string())
        .replace("abort_divergence_m = 1.0", "")
        .replace("engine_leaves_path = true", "");
    std::fs::write(dir.join("fast.toml"), text).unwrap();
    let o = cosim(&["run", "fast.toml", "--out", "out"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("FAIL   max_path_divergence_m"),
        "{}",
        stdout(&o)
    );
    assert!(!stdout(&o).contains("stopped:"), "{}", stdout(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        summary.pointer("/comparison/engine_stop"),
        Some(&serde_json::Value::Null)
    );
    assert_eq!(
        summary
            .pointer("/comparison/engine_slip")
            .and_then(|v| v.as_bool()),
        Some(false)
    );
    // 1.5 m of path in 8.3 s; the robot, accelerating at about 3 m/s², ends tens of metres on.
    let end = summary
        .pointer("/comparison/final_position_error_m")
        .and_then(|v| v.as_f64())
        .unwrap();
    assert!(end > 50.0, "final position error {end} m");
}

/// Issue 32: `sharp_s_bend` slides to the path's end: the engine no longer stops after the
/// onset, the slide is described (its span, where the wheels grip again, the largest slip
/// speed), and the final position error is the path end's, as the last streamed row says.
#[test]
fn sharp_s_bend_slides_to_the_paths_end() {
    let dir = scratch("sharp_slide");
    let o = cosim(
        &[
            "run",
            s(&root().join("scenarios/sharp_s_bend.toml")),
            "--out",
            s(&dir.join("out")),
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains("stopped:"), "{text}");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("slide:"))
        .unwrap_or_else(|| panic!("no slide line: {text}"));
    assert!(
        line.contains("the wheels grip again at t = ") && line.contains("off the path's end"),
        "{line}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    let c = &summary["comparison"];
    assert!(c["engine_stop"].is_null(), "{c}");
    let slide = &c["engine_slide"];
    let (from, to) = (
        slide["from_s"].as_f64().unwrap(),
        slide["to_s"].as_f64().unwrap(),
    );
    assert!(from > 1.9 && from < 2.2 && to > from + 0.3, "{slide}");
    assert_eq!(slide["grips_again"], true);
    // The robot slid off the bend and ends about a metre from the path's end: the error of the
    // path's last sample.
    let end = c["final_position_error_m"].as_f64().unwrap();
    assert_eq!(slide["final_position_error_m"].as_f64().unwrap(), end);
    assert!(end > 0.5 && end < 3.0, "{end}");
    let csv = std::fs::read_to_string(dir.join("out/timeseries.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let samples = summary["trajectory"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(
        csv.lines().count() - 1,
        samples,
        "the engine ran every sample"
    );
    assert_close(
        (last[4] - last[1]).hypot(last[5] - last[2]),
        end,
        1e-9,
        "the last row's error",
    );
}

/// Issue 32: a 1000 m straight at 1 m/s (1 000 001 steps) holds the default gates: the wheels,
/// grown by half their sinkage, roll on their radius, and the split that shares the substeps
/// keeps the heading: the robot ends 25 mm off (0.35 m without the split, 0.96 m behind without
/// the growth).
#[test]
fn a_1000_m_straight_passes_the_default_gates() {
    let dir = scratch("straight_1km");
    let f = write(
        &dir,
        "km.toml",
        &format!(
            "name = \"straight_1km\"\n[robot]\nurdf = \"{}\"\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [250.0, 0.0], [500.0, 0.0], [750.0, 0.0], [1000.0, 0.0]]\ncruise_speed_mps = 1.0\naccel_limit_mps2 = 0.5\n[engine]\ndrive = \"feedforward_pi\"\n",
            s(&urdf())
        ),
    );
    let o = cosim(&["check", s(&f), "--out", s(&dir.join("out"))], &dir);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let check: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/check.json")).unwrap())
            .unwrap();
    let text = check.to_string();
    let gates = check
        .pointer("/scenarios/0/gates")
        .and_then(|g| g.as_array())
        .unwrap_or_else(|| panic!("no gates in {text}"));
    let value = |m: &str| {
        gates
            .iter()
            .find(|g| g["metric"] == m)
            .and_then(|g| g["value"].as_f64())
            .unwrap_or_else(|| panic!("no {m} in {text}"))
    };
    let end = value("final_position_error_m");
    eprintln!(
        "1 km: final error {end} m, creep {}",
        value("creep_fraction")
    );
    assert!(end < 0.1, "{end} m");
    assert!(value("creep_fraction") < 1e-4);
}
