//! Wires the two sides: reference → analytic prediction → engine run → comparison.

use std::time::Instant;

use serde::Serialize;

use crate::compare::{CompareInputs, Comparison, compare};
use crate::dynamics::{
    CriticalSearch, Prediction, critical_payload_kg, critical_speed_mps, geometry_table,
    normal_loads, predict,
};
use crate::engine::{DriveCommand, EngineRun, StartState, run};
use crate::error::{Error, Result};
use crate::model::DdmrParams;
use crate::scenario::Scenario;
use crate::trajectory::{PathFeature, Reference, build_reference, find_features};

/// Arc-length grid of the critical-speed search, m.
const CRITICAL_GRID_M: f64 = 0.002;

/// Critical no-slip parameters of a scenario (analytic).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Critical {
    /// Largest cruise speed with max η ≤ 1, m/s (`None`: no slip up to
    /// [`MAX_CRUISE_SPEED_MPS`](crate::trajectory::MAX_CRUISE_SPEED_MPS), or a spin).
    pub speed_mps: Option<f64>,
    /// Smallest μ with max η ≤ 1 at the scenario's speed: the friction law's
    /// `critical_mu` of max η ([`FrictionLaw`](crate::friction::FrictionLaw)). The model's forces
    /// and loads do not depend on μ, so this is exact, except where the lateral split holds a
    /// wheel at its limit (max η = 1 exactly): there it is μ itself, an upper bound.
    pub mu: f64,
    /// Largest payload (at the scenario's payload position) with max η ≤ 1, kg (`None`: none up
    /// to 100 kg).
    pub payload_kg: Option<f64>,
}

/// The analytic side of a scenario.
#[derive(Debug, Clone)]
pub struct Analytic {
    /// Robot parameters.
    pub params: DdmrParams,
    /// Reference.
    pub reference: Reference,
    /// Marked points.
    pub features: Vec<PathFeature>,
    /// Prediction.
    pub prediction: Prediction,
    /// Static normal loads (left, right, caster), N.
    pub static_loads_n: [f64; 3],
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The scenario.
    pub scenario: Scenario,
    /// The analytic side.
    pub analytic: Analytic,
    /// Critical parameters.
    pub critical: Critical,
    /// The engine side.
    pub engine: EngineRun,
    /// The comparison.
    pub comparison: Comparison,
    /// Wall time of the analytic side (with the critical searches), s.
    pub analytic_wall_s: f64,
    /// Wall time of the whole run, s.
    pub total_wall_s: f64,
}

/// The analytic side alone.
pub fn analytic(s: &Scenario) -> Result<Analytic> {
    analytic_from(s, build_reference(&s.trajectory))
}

/// What [`build_reference`] made of a trajectory (its error: field, message).
pub(crate) type BuiltReference = std::result::Result<Reference, crate::error::FieldError>;

/// The analytic side from the scenario's reference, already built (scenarios with the same
/// `[trajectory]` share one).
pub(crate) fn analytic_from(s: &Scenario, built: BuiltReference) -> Result<Analytic> {
    let params = s.params();
    let reference = built.map_err(|e| e.in_file(&s.path, "trajectory"))?;
    let features = find_features(&reference);
    let prediction = predict(
        &params,
        &s.model,
        s.friction_law(),
        &reference.samples,
        s.slip.min_duration_s,
    );
    check_prediction(s, &prediction)?;
    let static_loads_n = normal_loads(&params, 0.0, 0.0, 0.0, 0.0).normal_n;
    Ok(Analytic {
        params,
        reference,
        features,
        prediction,
        static_loads_n,
    })
}

/// Refuses a prediction the model cannot make: a driving wheel whose normal load falls to zero
/// or below (the robot would lift it, and η is undefined), or any non-finite number.
fn check_prediction(s: &Scenario, p: &Prediction) -> Result<()> {
    for d in &p.samples {
        if let Some(w) = (0..2).find(|w| d.normal_n[*w] <= 0.0) {
            // A spin's load transfer comes from its yaw acceleration, a path's from its speed.
            let field = if s.trajectory.spin_angle_rad.is_some() {
                "trajectory.yaw_accel_limit_radps2"
            } else {
                "trajectory.cruise_speed_mps"
            };
            return Err(Error::invalid(
                &s.path,
                field,
                format!(
                    "at t = {:.3} s the analytic normal load on the {} wheel is {} N: the robot would lift that wheel, where the model (and eta) is undefined; lower the speed or the acceleration, widen the bends, or move the payload",
                    d.t_s,
                    crate::model::WHEEL_NAMES[w],
                    crate::units::fmt_num(d.normal_n[w])
                ),
            ));
        }
    }
    if let Some((field, v)) = crate::finite::first_non_finite("analytic", &p.samples) {
        return Err(Error::invalid(
            &s.path,
            "trajectory",
            format!(
                "the analytic model gives {v} at {field}: the motion is outside what it covers"
            ),
        ));
    }
    Ok(())
}

/// The critical searches' view of a scenario's analytic side over the geometry `table`.
fn search<'a>(s: &'a Scenario, a: &'a Analytic, table: &'a [[f64; 3]]) -> CriticalSearch<'a> {
    CriticalSearch {
        params: &a.params,
        options: &s.model,
        law: s.friction_law(),
        table,
        reference: &a.reference,
    }
}

/// The model's critical speed of a scenario's analytic side alone (the first of
/// [`critical`]'s searches), m/s.
pub(crate) fn critical_speed(s: &Scenario, a: &Analytic) -> Option<f64> {
    let table = geometry_table(&a.reference, CRITICAL_GRID_M);
    critical_speed_mps(&search(s, a, &table))
}

/// Critical speed, μ and payload of a scenario.
pub fn critical(s: &Scenario, a: &Analytic) -> Critical {
    let table = geometry_table(&a.reference, CRITICAL_GRID_M);
    let search = search(s, a, &table);
    let speed_mps = critical_speed_mps(&search);
    let max_eta_now = if table.is_empty() {
        a.prediction.max_eta
    } else {
        search.max_eta_at_speed(s.trajectory.cruise_speed_mps)
    };
    let payload_kg = if table.is_empty() {
        None
    } else {
        critical_payload_kg(
            |kg| match s.with_payload_kg(kg) {
                Ok(sp) => {
                    let p = sp.params();
                    CriticalSearch {
                        params: &p,
                        ..search
                    }
                    .max_eta_at_speed(s.trajectory.cruise_speed_mps)
                }
                Err(_) => f64::INFINITY,
            },
            100.0,
        )
    };
    Critical {
        speed_mps,
        mu: s.friction_law().critical_mu(max_eta_now),
        payload_kg,
    }
}

/// The model's critical speed of a scenario ([`critical_speed`]), m/s.
pub(crate) fn critical_speed_of(s: &Scenario) -> Result<Option<f64>> {
    Ok(critical_speed(s, &analytic(s)?))
}

/// Feed-forward commands for the engine, one per reference sample.
pub(crate) fn commands(a: &Analytic) -> Vec<DriveCommand> {
    a.prediction
        .samples
        .iter()
        .zip(&a.reference.samples)
        .map(|(d, r)| DriveCommand {
            t_s: d.t_s,
            tau_ff_nm: d.tau_nm,
            wheel_speed_ref_radps: d.wheel_speed_radps,
            reference_position_m: [r.x_m, r.y_m],
        })
        .collect()
}

/// The engine's start: the reference's first pose and twist.
pub(crate) fn start_state(a: &Analytic) -> StartState {
    let first = a.reference.samples[0];
    StartState {
        x_m: first.x_m,
        y_m: first.y_m,
        theta_rad: first.theta_rad,
        v_mps: first.v_mps,
        omega_radps: first.omega_radps,
    }
}

/// The engine driven by a scenario's analytic side (its commands, from its start state).
/// `progress` gets (engine step, total steps).
pub(crate) fn engine_run(
    s: &Scenario,
    a: &Analytic,
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    run(
        &s.robot,
        s.engine_friction_law(),
        &s.engine,
        s.trajectory.dt_s,
        &start_state(a),
        &commands(a),
        progress,
    )
}

/// The engine run of a scenario's analytic side, compared with it.
fn engine_and_compare(
    s: &Scenario,
    a: &Analytic,
    progress: impl FnMut(usize, usize),
) -> Result<(EngineRun, Comparison)> {
    let engine = engine_run(s, a, progress)?;
    let comparison = compare(&CompareInputs {
        reference: &a.reference.samples,
        prediction: &a.prediction,
        engine: &engine,
        features: &a.features,
        static_loads_n: a.static_loads_n,
        mu: s.mu,
        thresholds: &s.slip,
        tolerances: &s.tolerances,
        expect: &s.expect,
    });
    Ok((engine, comparison))
}

/// Runs both sides of a scenario and compares them; the critical searches run on one core
/// while the engine runs on the other. `progress` gets (engine step, total steps).
pub fn run_scenario(s: &Scenario, progress: impl FnMut(usize, usize) + Send) -> Result<RunResult> {
    let clock = Instant::now();
    let analytic = analytic(s)?;
    let ((critical, analytic_wall_s), sides) = rayon::join(
        || (critical(s, &analytic), clock.elapsed().as_secs_f64()),
        || engine_and_compare(s, &analytic, progress),
    );
    let (engine, comparison) = sides?;
    Ok(RunResult {
        scenario: s.clone(),
        analytic,
        critical,
        engine,
        comparison,
        analytic_wall_s,
        total_wall_s: clock.elapsed().as_secs_f64(),
    })
}

/// What a verdict needs and nothing more: both sides of a scenario and their comparison,
/// without the critical searches (`cosim check`, the speed sweeps and the bisections).
#[derive(Debug, Clone)]
pub struct Verdict {
    /// The analytic side.
    pub analytic: Analytic,
    /// The engine side.
    pub engine: EngineRun,
    /// The comparison.
    pub comparison: Comparison,
    /// Wall time of the whole run, s.
    pub total_wall_s: f64,
}

/// Runs both sides of a scenario and compares them, without the critical searches.
pub fn verdict(s: &Scenario) -> Result<Verdict> {
    verdict_with(s, build_reference(&s.trajectory))
}

/// [`verdict`], with the reference `reference` (a shared one, for instance).
pub(crate) fn verdict_with(s: &Scenario, reference: BuiltReference) -> Result<Verdict> {
    let clock = Instant::now();
    let analytic = analytic_from(s, reference)?;
    let (engine, comparison) = engine_and_compare(s, &analytic, |_, _| {})?;
    Ok(Verdict {
        analytic,
        engine,
        comparison,
        total_wall_s: clock.elapsed().as_secs_f64(),
    })
}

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
