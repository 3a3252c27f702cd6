//! A sweep's `critical.json`: the base scenario's critical speed, predicted by the model and
//! found by bisection on engine runs.

use crate::error::Result;
use crate::pipeline::{EngineCritical, critical_speed_of, engine_critical};
use crate::scenario::Scenario;

/// Tolerance of the engine critical-speed bisection, m/s.
const ENGINE_CRITICAL_TOLERANCE_MPS: f64 = 0.01;

/// The critical speed of `base`, predicted and by the engine (bisection on engine runs to
/// [`ENGINE_CRITICAL_TOLERANCE_MPS`], from the predicted speed or else the cruise speed).
pub(crate) fn engine_critical_of(base: &Scenario) -> Result<EngineCritical> {
    let predicted = critical_speed_of(base)?;
    Ok(engine_critical(
        base,
        predicted,
        base.trajectory.cruise_speed_mps,
        ENGINE_CRITICAL_TOLERANCE_MPS,
    ))
}

/// `critical.json` of a sweep of `scenario`.
pub(crate) fn critical_json(scenario: &str, c: &EngineCritical) -> String {
    let json = serde_json::json!({
        "scenario": scenario,
        "critical_speed_predicted_mps": c.predicted_mps,
        "critical_speed_engine_mps": c.engine_mps,
        "engine_over_predicted": c.engine_over_predicted(),
        "engine_bisection_tolerance_mps": c.tolerance_mps,
    });
    serde_json::to_string_pretty(&json).expect("plain data") + "\n"
}
