//! The engine's critical speeds, by bisection over cruise speed: where the slip criterion first
//! finds engine slip, and where both wheel contacts first reach the friction limit together.

use super::verdict;
use crate::compare::Comparison;
use crate::scenario::Scenario;

/// Whether the engine's wheels slip when the scenario runs at `v_mps` (an engine error counts
/// as slip: the run did not hold).
pub(crate) fn engine_slips_at(base: &Scenario, v_mps: f64) -> bool {
    engine_fails_at(base, v_mps, |c| c.engine_slip)
}

/// Whether `fails` holds for the comparison of the scenario run at `v_mps` (an engine error
/// counts as failing).
fn engine_fails_at(base: &Scenario, v_mps: f64, fails: impl Fn(&Comparison) -> bool) -> bool {
    match base.with_speed(v_mps).and_then(|s| verdict(&s)) {
        Ok(r) => fails(&r.comparison),
        Err(_) => true,
    }
}

/// The engine's critical speed by bisection to `tol` m/s, bracketed from `hint`: the largest
/// cruise speed at which the scenario's slip criterion finds no engine slip.
pub fn engine_critical_speed(base: &Scenario, hint: f64, tol: f64) -> Option<f64> {
    bisect_speed(hint, tol, |v| engine_slips_at(base, v))
}

/// The model's critical speed next to the engine's (by the slip criterion, [`engine_critical`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EngineCritical {
    /// The model's critical speed, m/s (`None`: none found).
    pub(crate) predicted_mps: Option<f64>,
    /// The engine's critical speed, m/s (`None`: no slip up to the largest cruise speed).
    pub(crate) engine_mps: Option<f64>,
    /// The bisection's tolerance, m/s.
    pub(crate) tolerance_mps: f64,
}

impl EngineCritical {
    /// Engine over predicted critical speed (`None` unless both exist and the prediction is
    /// above zero).
    pub(crate) fn engine_over_predicted(&self) -> Option<f64> {
        speed_ratio(self.predicted_mps, self.engine_mps)
    }
}

/// `engine_mps / predicted_mps`, when both exist and the prediction is above zero.
pub(crate) fn speed_ratio(predicted_mps: Option<f64>, engine_mps: Option<f64>) -> Option<f64> {
    match (predicted_mps, engine_mps) {
        (Some(p), Some(e)) if p > 0.0 => Some(e / p),
        _ => None,
    }
}

/// The engine's critical speed ([`engine_critical_speed`], to `tol` m/s) next to the model's
/// `predicted_mps`: the bisection is bracketed from the prediction, or from `fallback_hint_mps`
/// when there is none.
pub(crate) fn engine_critical(
    base: &Scenario,
    predicted_mps: Option<f64>,
    fallback_hint_mps: f64,
    tol: f64,
) -> EngineCritical {
    EngineCritical {
        predicted_mps,
        engine_mps: engine_critical_speed(base, predicted_mps.unwrap_or(fallback_hint_mps), tol),
        tolerance_mps: tol,
    }
}

/// The largest cruise speed (bisection to `tol` m/s, bracketed from `hint`) at which the
/// engine's two wheel contacts never reach the friction limit together: the engine's
/// counterpart of the model's critical speed, with no slip-speed threshold involved.
pub fn engine_friction_limit_speed(base: &Scenario, hint: f64, tol: f64) -> Option<f64> {
    bisect_speed(hint, tol, |v| {
        engine_fails_at(base, v, |c| c.engine_friction_limit_at_s.is_some())
    })
}

/// Bisection for the largest speed at which `fails` is false (assumed monotone), from a bracket
/// grown from `hint`; `None` above [`crate::trajectory::MAX_CRUISE_SPEED_MPS`].
fn bisect_speed(hint: f64, tol: f64, fails: impl Fn(f64) -> bool) -> Option<f64> {
    let mut lo = 0.0;
    let mut hi = hint.max(0.05);
    while !fails(hi) {
        lo = hi;
        hi *= 1.5;
        if hi > crate::trajectory::MAX_CRUISE_SPEED_MPS {
            return None;
        }
    }
    while hi - lo > tol {
        let m = 0.5 * (lo + hi);
        if fails(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    Some(lo)
}
