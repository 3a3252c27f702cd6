//! §5–§6: the model's critical speed against the engine's (by the friction limit and by the
//! slip criterion), and with each identified μ and a payload.

use std::fmt::Write as _;

use super::words::mps;
use crate::compare::{ENGINE_AT_LIMIT_ETA, both_contacts_at_limit};
use crate::engine::EngineStep;
use crate::error::Result;
use crate::friction::FrictionEstimate;
use crate::pipeline::{
    critical_speed_of, engine_critical, engine_friction_limit_speed, run_scenario, speed_ratio,
};
use crate::scenario::Scenario;

/// Where §5's bisections start when the model finds no critical speed, m/s.
const HINT_WITHOUT_PREDICTION_MPS: f64 = 1.0;

/// How far §5's bisections narrow the engine's critical speed, m/s.
const BISECTION_TOLERANCE_MPS: f64 = 0.005;

/// An engine critical speed against the model's `predicted`, in percent (`-` without both).
fn vs_model(predicted: Option<f64>, engine_mps: Option<f64>) -> String {
    speed_ratio(predicted, engine_mps)
        .map_or("-".into(), |r| format!("{:+.1} %", 100.0 * (r - 1.0)))
}

/// The larger contact-point slip speed of the two wheels, worst over the steps, m/s.
fn max_contact_slip_speed_mps(steps: &[EngineStep]) -> f64 {
    steps
        .iter()
        .map(|s| s.slip_speed_mps[0].max(s.slip_speed_mps[1]))
        .fold(0.0, f64::max)
}

/// How long the engine's two contacts are at the friction limit together, s: each kept step
/// stands for the time to the next kept one (a long run keeps every few steps), the last for
/// `dt_s`.
fn time_at_friction_limit_s(steps: &[EngineStep], dt_s: f64) -> f64 {
    steps
        .iter()
        .enumerate()
        .filter(|(_, s)| both_contacts_at_limit(s))
        .map(|(k, s)| steps.get(k + 1).map_or(dt_s, |next| next.t_s - s.t_s))
        .sum()
}

/// §5: the model's critical speed against the engine's, by the friction limit and by the slip
/// criterion, and how much of the difference the criterion makes.
pub(super) fn section_critical_speed(
    o: &mut String,
    base: &Scenario,
    predicted: Option<f64>,
) -> Result<()> {
    let _ = writeln!(o, "## 5. Critical speed: predicted vs the engine\n");
    let hint = predicted.unwrap_or(HINT_WITHOUT_PREDICTION_MPS);
    let tol = BISECTION_TOLERANCE_MPS;
    let at_limit = engine_friction_limit_speed(base, hint, tol);
    let slipping = engine_critical(base, predicted, HINT_WITHOUT_PREDICTION_MPS, tol).engine_mps;
    let _ = writeln!(
        o,
        "The model's critical speed is the largest cruise speed (same {:.2} m/s² ramps) at which the demand never exceeds what the two wheels can carry together (max η ≤ 1; a wheel at its limit while the other has room is held there, η = 1, since neither can slide sideways alone on a rigid axle): {} on the paper path. The engine's counterpart, with no threshold involved, is the largest speed at which its two wheel contacts never reach the friction limit together (both η ≥ {ENGINE_AT_LIMIT_ETA}): {} ({} against the model; bisection to {tol} m/s). The engine's slip criterion (contact-point slip speed above max({} m/s, {} V) for {} s) holds up to {} ({}) and fires above it.\n",
        base.trajectory.accel_limit_mps2,
        mps(predicted),
        mps(at_limit),
        vs_model(predicted, at_limit),
        base.slip.speed_floor_mps,
        base.slip.fraction_of_speed,
        base.slip.min_duration_s,
        mps(slipping),
        vs_model(predicted, slipping),
    );
    if let Some(v) = slipping {
        let steps = run_scenario(&base.with_speed(v)?, |_, _| {})?
            .verdict
            .engine
            .steps;
        let _ = writeln!(
            o,
            "At {}, the last speed the slip criterion passes, the engine's two contacts are at the friction limit together for {:.3} s and its contact points reach {:.1} mm/s (the criterion: above {:.1} mm/s for {:.0} ms): the gap between the friction limit and detected slip is the time a short excess of demand needs to build a measurable sliding speed, not a difference in the physics.\n",
            mps(Some(v)),
            time_at_friction_limit_s(&steps, base.trajectory.dt_s),
            1e3 * max_contact_slip_speed_mps(&steps),
            1e3 * base.slip.threshold_mps(v),
            1e3 * base.slip.min_duration_s,
        );
    }
    let creep = max_contact_slip_speed_mps(
        &run_scenario(&base.with_speed(0.9 * hint)?, |_, _| {})?
            .engine
            .steps,
    );
    let _ = writeln!(
        o,
        "The slip criterion moves the engine's critical speed (fraction of V set to 0, so the threshold is the floor alone; model {}). Rolling without sliding, at {:.3} m/s, the engine's contact points already move at up to {:.1} mm/s (the soft contact's creep under the moving load: a wheel's sinkage, which its grown ball makes up for at rest, changes with the load transfer), {}:\n",
        mps(predicted),
        0.9 * hint,
        1e3 * creep,
        if creep > THRESHOLD_FLOORS_MPS[0] {
            "so a threshold below that fires without any sliding"
        } else {
            "below every threshold of the table"
        }
    );
    threshold_table(o, base, predicted);
    Ok(())
}

/// The engine's critical speed by the slip criterion with the threshold `floor_mps` alone (no
/// fraction of V) held for `min_duration_s`, m/s.
fn critical_with_threshold(
    base: &Scenario,
    predicted: Option<f64>,
    floor_mps: f64,
    min_duration_s: f64,
) -> Option<f64> {
    let mut s = base.clone();
    s.slip.speed_floor_mps = floor_mps;
    s.slip.fraction_of_speed = 0.0;
    s.slip.min_duration_s = min_duration_s;
    engine_critical(
        &s,
        predicted,
        HINT_WITHOUT_PREDICTION_MPS,
        BISECTION_TOLERANCE_MPS,
    )
    .engine_mps
}

/// The slip-speed thresholds of §5's table, m/s (smallest first).
const THRESHOLD_FLOORS_MPS: [f64; 5] = [0.001, 0.002, 0.005, 0.01, 0.02];

/// §5's table: the engine's critical speed per slip-speed threshold (rows) and duration
/// (columns).
fn threshold_table(o: &mut String, base: &Scenario, predicted: Option<f64>) {
    let durations_s = [0.005, 0.02, 0.05];
    let _ = writeln!(
        o,
        "| slip-speed threshold | {} |\n|---|---|---|---|",
        durations_s
            .map(|d| format!("{:.0} ms", 1e3 * d))
            .join(" | ")
    );
    for floor in THRESHOLD_FLOORS_MPS {
        let cells = durations_s.map(|d| {
            let v = critical_with_threshold(base, predicted, floor, d);
            format!("{} ({})", mps(v), vs_model(predicted, v))
        });
        let _ = writeln!(o, "| {:.0} mm/s | {} |", 1e3 * floor, cells.join(" | "));
    }
    let _ = writeln!(o);
}

/// The μ of each load case of the identification, then μ_c and μ_c ± one between-case
/// standard deviation (in the order −, 0, +).
fn mu_cases(est: &FrictionEstimate) -> Vec<(String, f64)> {
    let mut cases: Vec<(String, f64)> = est.cases.iter().map(|c| (c.name.clone(), c.mu)).collect();
    cases.push((
        "μ_c − 1σ between cases".into(),
        est.mu_c - est.mu_between_case_std,
    ));
    cases.push(("μ_c".into(), est.mu_c));
    cases.push((
        "μ_c + 1σ between cases".into(),
        est.mu_c + est.mu_between_case_std,
    ));
    cases
}

/// The payloads §6 runs, kg.
const PAYLOADS_KG: [f64; 2] = [1.0, 2.0];

/// `n` as an English word, for prose ("three load cases"); digits above ten.
fn count_word(n: usize) -> String {
    const WORDS: [&str; 11] = [
        "no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    WORDS.get(n).map_or(n.to_string(), |w| (*w).to_string())
}

/// §6: the model's critical speed for each identified μ and with a payload, and the spread
/// of μ carried to it.
pub(super) fn section_load_and_mu(
    o: &mut String,
    base: &Scenario,
    predicted: Option<f64>,
) -> Result<()> {
    let _ = writeln!(
        o,
        "## 6. Load and the μ uncertainty carried to the critical speed\n"
    );
    let _ = writeln!(
        o,
        "| case | μ | payload (kg) | predicted critical speed |\n|---|---|---|---|"
    );
    let mut speeds = Vec::new();
    if let Some(est) = &base.friction {
        for (name, mu) in mu_cases(est) {
            let v = critical_speed_of(&base.with_mu(mu)?)?;
            speeds.push(v);
            let _ = writeln!(o, "| {name} | {mu:.4} | 0 | {} |", mps(v));
        }
    }
    let mut loaded = Vec::new();
    for kg in PAYLOADS_KG {
        let s = base.with_payload_kg(kg)?;
        let v = critical_speed_of(&s)?;
        loaded.push(v);
        let _ = writeln!(o, "| load case | {:.4} | {kg} | {} |", s.mu, mps(v));
    }
    // The spread of the critical speed over the load cases (the rows before the ±1σ ones).
    let case_speeds: Option<Vec<f64>> = base
        .friction
        .as_ref()
        .map(|est| speeds.iter().take(est.cases.len()).copied().collect())
        .and_then(|v: Vec<Option<f64>>| v.into_iter().collect());
    let span = case_speeds.filter(|v| !v.is_empty()).map(|v| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    });
    if let (Some(est), Some((lo, hi)), Some(v0)) = (&base.friction, span, predicted) {
        let mu_spread = 100.0 * (est.mu_range[1] - est.mu_range[0]) / est.mu_c;
        let v_spread = 100.0 * (hi - lo) / v0;
        let load_shift = loaded
            .last()
            .copied()
            .flatten()
            .map_or(0.0, |v| 100.0 * (v - v0) / v0);
        let _ = writeln!(
            o,
            "\nAcross the paper's {} load cases μ spans {mu_spread:.1} % of μ_c and the critical speed {v_spread:.1} % of its μ_c value (on curves η ∝ V²/μ, so V_crit ∝ √μ would give {:.1} %). A {} kg payload moves the critical speed by {load_shift:+.2} %{}.\n",
            count_word(est.cases.len()),
            mu_spread / 2.0,
            PAYLOADS_KG[PAYLOADS_KG.len() - 1],
            if load_shift.abs() < 1.0 {
                ": friction and inertia scale together"
            } else {
                ": more than friction and inertia scaling together would (the payload moves the CoM and its height)"
            }
        );
    }
    Ok(())
}
