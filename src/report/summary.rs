//! `summary.json`: the two verdicts first (the path's, then the agreement's), then every
//! headline number, units in the key names; and `timings.json`, the only file of a run that
//! differs between two runs of one scenario (wall times, steps per second).

use serde::Serialize;
use serde_json::{Value, json};

use crate::dynamics::OpenLoopYaw;
use crate::pipeline::RunResult;

/// The one-line headline of a run: the path's verdict (with the critical-speed finding), then
/// the agreement's.
pub(crate) fn headline(res: &RunResult) -> String {
    format!(
        "{}; {}",
        res.comparison
            .path
            .headline(Some(&res.critical.speed_words())),
        res.comparison.agreement_words()
    )
}

/// The leading keys of `summary.json`, in this order, before the rest (sorted).
#[derive(Serialize)]
struct Summary<'a> {
    /// The one-line headline.
    headline: String,
    /// The path's verdict.
    path: &'a crate::compare::PathVerdict,
    /// `agree` or `disagree`.
    agreement: &'static str,
    /// Warnings about what the run really did (the profile's peak speed).
    warnings: Vec<String>,
    #[serde(flatten)]
    rest: Value,
}

/// The summary of a run as JSON text (pretty, with a final newline).
pub(super) fn summary_text(res: &RunResult) -> String {
    let c = &res.comparison;
    let summary = Summary {
        headline: headline(res),
        path: &c.path,
        agreement: if c.agree { "agree" } else { "disagree" },
        warnings: res
            .analytic
            .profile_reach()
            .warning()
            .into_iter()
            .chain(res.scenario.drive_notes.iter().cloned())
            .collect(),
        rest: with_confirmation(summary_json(res), res),
    };
    serde_json::to_string_pretty(&summary).expect("plain data serialises") + "\n"
}

/// `summary` with the other engine's confirmation (`--confirm`) under `confirm`, when there is
/// one.
fn with_confirmation(mut summary: Value, res: &RunResult) -> Value {
    if let (Some(c), Some(map)) = (&res.confirmation, summary.as_object_mut()) {
        map.insert(
            "confirm".into(),
            serde_json::to_value(c).expect("plain data serialises"),
        );
    }
    summary
}

/// How long the run took: wall times and the engine's rate, kept apart from the results so that
/// every other file compares byte for byte between runs.
pub(super) fn timings_json(res: &RunResult) -> Value {
    let e = &res.engine;
    let steps_per_s = if e.wall_s > 0.0 {
        e.step_count as f64 / e.wall_s
    } else {
        0.0
    };
    json!({
        "scenario": res.scenario.name,
        "analytic_wall_s": res.analytic_wall_s,
        "engine_wall_s": e.wall_s,
        "engine_steps": e.step_count,
        "engine_physics_steps": e.physics_steps,
        "engine_steps_per_s": steps_per_s,
        "total_wall_s": res.total_wall_s,
    })
}

/// The summary of a run as JSON (after the leading keys of [`summary_text`]; no timings: see
/// [`timings_json`]).
fn summary_json(res: &RunResult) -> Value {
    let s = &res.scenario;
    let a = &res.analytic;
    let p = &a.params;
    let pred = &a.prediction;
    let w = pred.max_eta_at.1;
    let at = pred.tightest;
    let e = &res.engine;
    let wheel = crate::model::WHEEL_NAMES[w];
    json!({
        "scenario": { "name": s.name, "file": s.path.display().to_string(), "description": s.description },
        "robot": {
            "params": p,
            "substitutions": s.robot.substitutions,
            "payload_kg": s.payload.mass_kg,
            "payload_position_m": s.payload.position_m,
            "open_loop_yaw": OpenLoopYaw::of(p, s.trajectory.cruise_speed_mps),
        },
        "friction": {
            "mu": s.mu,
            "engine_mu": s.engine_mu,
            "source": s.mu_source,
            "identification": s.friction,
            "model_reading": s.model.friction_reading,
            "rolling_resistance": s.model.rolling_resistance,
        },
        "trajectory": {
            "kind": if a.reference.path.is_some() { "nurbs_path" } else { "spin_in_place" },
            "degree": s.trajectory.degree,
            "length_m": a.reference.path.as_ref().map(|p| p.length_m()),
            "duration_s": a.reference.profile.duration_s(),
            "cruise_speed_mps": s.trajectory.cruise_speed_mps,
            "profile": s.trajectory.profile,
            "omega_convention": s.trajectory.omega,
            "dt_s": s.trajectory.dt_s,
            "samples": a.reference.count,
            "profile_reach": a.profile_reach(),
            "heading_drift_rad": a.reference.heading_drift_rad(),
            "plan_file": s.plan.as_ref().map(|p| p.file.display().to_string()),
            "plan_topic": s.trajectory.topic,
            "plan_fit": a.reference.fit,
            "fastest_profile": res.fastest().map(|f| {
                let length = a.reference.path.as_ref().map_or(0.0, |p| p.length_m());
                let at_critical = res
                    .critical
                    .speed_mps
                    .map(|v| s.trajectory.path_profile(length, v).duration_s());
                // The constant cruise at the critical speed keeps η ≤ 1, not the profile's bound:
                // its time is given, no saving against it (`cosim profile` measures the saving
                // against the fastest cruise within the same limits).
                json!({
                    "eta_max": f.eta_max,
                    "duration_s": f.duration_s(),
                    "constant_at_critical_duration_s": at_critical,
                })
            }),
            "friction_limited": a.fastest.as_ref().map(|f| json!({
                "eta_max": f.eta_max,
                "duration_s": f.duration_s(),
                "profile_scale": s.trajectory.profile_scale,
            })),
        },
        "analytic": {
            "peak_tau_nm": pred.peak_tau_nm,
            "max_eta": pred.max_eta,
            "margin": pred.margin(),
            "max_eta_at": at.map(|r| json!({ "t_s": r.t_s, "s_m": r.s_m, "x_m": r.x_m, "y_m": r.y_m, "wheel": wheel })),
            "static_loads_n": a.static_loads_n,
            "lift_intervals": pred.lift_intervals,
        },
        "critical": res.critical,
        "critical_words": { "speed": res.critical.speed_words(), "payload": res.critical.payload_words() },
        "engine": {
            "backend": s.engine.backend,
            "drive": s.engine.drive,
            // The wheel-speed PI's gains per mode [common, differential] (feedforward_pi).
            "pi_gains": (s.engine.drive == crate::engine::DriveMode::FeedforwardPi)
                .then(|| crate::engine::PiGains::of(&s.engine, &a.params, s.trajectory.dt_s)),
            // Each wheel's motor line (null: unbounded).
            "motors": [s.robot.left.motor, s.robot.right.motor],
            "solver_iterations": s.engine.solver_iterations,
            "consistency": e.consistency,
            "steps": e.step_count,
            "physics_steps": e.physics_steps,
        },
        "comparison": res.comparison,
        "verdict": if res.comparison.pass { "pass" } else { "diverged" },
        "path_gates_pass": res.comparison.path_pass(),
        // Issue 19 (robots as published): the plausibility of the URDF's mass numbers.
        "plausibility": s.robot.plausibility,
    })
}
