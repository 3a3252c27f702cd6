//! `cosim profile`: the friction-limited speed profile of a scenario's path, its time against
//! the constant-cruise profile at the critical speed, and the engine's check of it at 1× (it
//! must hold) and at a factor above 1 (it must slip where friction binds).

use std::fmt::Write as _;

use serde::Serialize;

use crate::compare::PathOutcome;
use crate::dynamics::Binding;
use crate::error::{Error, Result};
use crate::pipeline::{FastestProfile, analytic, critical_speed, fastest_profile, verdict};

use crate::scenario::Scenario;
use crate::trajectory::{ProfileKind, Reference};

/// The speed factor of the engine's check above the limit (accelerations × its square).
pub(crate) const ABOVE_LIMIT_SCALE: f64 = 1.15;

/// How far from a friction-bound stretch of the profile the engine's slip onset may lie, m:
/// the slip builds up over a few centimetres before the detector's duration is met.
pub(crate) const ONSET_NEAR_BINDING_M: f64 = 0.25;

/// The engine run of the profile at one speed factor.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct EngineCheck {
    /// Speed factor.
    pub(crate) scale: f64,
    /// Whether the engine's wheels slipped.
    pub(crate) engine_slips: bool,
    /// Where the engine's first slip began, m of arc length.
    pub(crate) engine_slip_from_s_m: Option<f64>,
    /// Distance from that onset to the nearest stretch where friction binds, m.
    pub(crate) onset_from_binding_m: Option<f64>,
    /// The model's max η at this factor.
    pub(crate) model_max_eta: f64,
    /// Final position error, m.
    pub(crate) final_position_error_m: f64,
    /// The path's verdict of the run: `HOLDS`, `SLIPS` or `TIPS` (the engine's robot or the
    /// model lifting a support before any slip), or `ENGINE ERROR` (an engine-health error,
    /// `health_error`).
    pub(crate) outcome: String,
    /// Where the engine's robot lifted a support (a wheel, or every caster), if it did.
    pub(crate) engine_lifts_at: Option<crate::compare::PathPoint>,
    /// The engine-health error that ended this check, if one did (the other check's result is
    /// kept).
    pub(crate) health_error: Option<String>,
}

impl EngineCheck {
    /// The check of a run that ended in the engine-health error `e` at speed factor `scale`.
    fn failed(scale: f64, e: &Error) -> EngineCheck {
        EngineCheck {
            scale,
            engine_slips: false,
            engine_slip_from_s_m: None,
            onset_from_binding_m: None,
            model_max_eta: f64::NAN,
            final_position_error_m: f64::NAN,
            outcome: "ENGINE ERROR".into(),
            engine_lifts_at: None,
            health_error: Some(format!("{e:#}")),
        }
    }
}

/// Everything `cosim profile` finds.
#[derive(Debug, Clone)]
pub(crate) struct ProfileReport {
    pub(crate) scenario: Scenario,
    pub(crate) fastest: FastestProfile,
    /// The friction-limited reference (at 1×).
    pub(crate) reference: Reference,
    /// The model's critical cruise speed with the constant-cruise profile (max η = 1), m/s,
    /// and that profile's duration, s.
    pub(crate) critical: Option<(f64, f64)>,
    /// The constant cruise at the profile's own bound (max η = 1 − margin), m/s, and its
    /// duration, s: the like-for-like comparison.
    pub(crate) margin_cruise: Option<(f64, f64)>,
    /// The engine at 1× and at [`ABOVE_LIMIT_SCALE`].
    pub(crate) checks: Vec<EngineCheck>,
}

impl ProfileReport {
    /// The time saved against a constant-cruise profile of duration `c`, s.
    pub(crate) fn saved_against(&self, c: Option<(f64, f64)>) -> Option<f64> {
        c.map(|(_, t)| t - self.fastest.duration_s())
    }

    /// Whether friction binds anywhere along the profile (else the engine has nothing to
    /// confirm: another limit holds the whole profile).
    pub(crate) fn friction_binds(&self) -> bool {
        self.fastest
            .points
            .iter()
            .any(|p| p.binds == Binding::Friction)
    }

    /// Whether the engine confirms the profile: it holds at 1× and slips above, near a
    /// friction-bound stretch.
    pub(crate) fn confirmed(&self) -> bool {
        let at_one = self
            .checks
            .first()
            .is_some_and(|c| !c.engine_slips && c.outcome == PathOutcome::Holds.word());
        let above = self.checks.get(1).is_some_and(|c| {
            c.engine_slips
                && c.onset_from_binding_m
                    .is_some_and(|d| d <= ONSET_NEAR_BINDING_M)
        });
        at_one && above
    }
}

/// The scenario with the friction-limited profile at speed factor `scale`.
fn friction_limited(s: &Scenario, scale: f64) -> Scenario {
    let mut v = s.clone();
    v.trajectory.profile = ProfileKind::FrictionLimited;
    v.trajectory.profile_scale = scale;
    v
}

/// Distance from arc length `s_m` to the nearest profile point where friction binds, m.
fn distance_to_binding(f: &FastestProfile, s_m: f64) -> Option<f64> {
    f.points
        .iter()
        .filter(|p| p.binds == Binding::Friction)
        .map(|p| (p.s_m - s_m).abs())
        .min_by(f64::total_cmp)
}

/// The profile of `s`, the constant-cruise comparison and the two engine checks.
pub(crate) fn profile(s: &Scenario) -> Result<ProfileReport> {
    let base = analytic(s)?;
    let Some(fastest) = fastest_profile(s, &base.params, &base.reference)? else {
        return Err(Error::invalid(
            &s.path,
            "trajectory.spin_angle_rad",
            "a spin in place has no path to time: cosim profile needs points_m or file",
        ));
    };
    let mut constant = s.clone();
    if constant.trajectory.profile == ProfileKind::FrictionLimited {
        constant.trajectory.profile = ProfileKind::Trapezoidal;
    }
    let length = base.reference.path.as_ref().map_or(0.0, |p| p.length_m());
    // The model's forces and loads do not depend on μ: η ≤ 1 − margin under μ is η ≤ 1 under
    // (1 − margin) μ, so the same search gives the constant cruise at the profile's margin.
    let at_margin = constant.with_mu(s.mu * (1.0 - s.trajectory.eta_margin))?;
    let cruise = |sc: &Scenario| -> Result<Option<(f64, f64)>> {
        let a = analytic(sc)?;
        // A crossing at the search's lowest speed is the acceleration bound's own slip: no
        // constant-cruise profile with this bound holds, so there is no critical speed.
        Ok(critical_speed(sc, &a)
            .filter(|v| *v > crate::dynamics::LOWEST_SEARCHED_SPEED_MPS)
            .map(|v| (v, sc.trajectory.path_profile(length, v).duration_s())))
    };
    let critical = cruise(&constant)?;
    let margin_cruise = cruise(&at_margin)?;
    let at_one = friction_limited(s, 1.0);
    let reference = analytic(&at_one)?.reference;
    let checks = [1.0, ABOVE_LIMIT_SCALE]
        .iter()
        .map(|&k| {
            let v = match verdict(&friction_limited(s, k)) {
                Ok(v) => v,
                // The check above the limit may drive the robot past what the engine holds: that
                // is its result; the 1× result is kept.
                Err(e @ Error::EngineHealth { .. }) if k != 1.0 => {
                    return Ok(EngineCheck::failed(k, &e));
                }
                Err(e) => return Err(e),
            };
            let from = v.comparison.path.engine_slip_from.as_ref().map(|p| p.s_m);
            Ok(EngineCheck {
                scale: k,
                engine_slips: v.comparison.engine_slip,
                engine_slip_from_s_m: from,
                onset_from_binding_m: from.and_then(|s_m| distance_to_binding(&fastest, s_m)),
                model_max_eta: v.analytic.prediction.max_eta,
                final_position_error_m: v.comparison.final_position_error_m,
                outcome: v.comparison.path.outcome.word().into(),
                engine_lifts_at: v.comparison.path.engine_lifts_at,
                health_error: None,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ProfileReport {
        scenario: s.clone(),
        fastest,
        reference,
        critical,
        margin_cruise,
        checks,
    })
}

/// Period of the timed plan a planner takes, s.
pub(crate) const PLAN_PERIOD_S: f64 = 0.02;

/// The friction-limited motion every [`PLAN_PERIOD_S`] (and its last sample): (t, x, y, θ,
/// V, Ω).
pub(crate) fn plan_rows(r: &Reference) -> Vec<[f64; 6]> {
    let stride = crate::series::samples_per_period(PLAN_PERIOD_S, r.dt_s());
    let last = r.count.saturating_sub(1);
    r.stream()
        .enumerate()
        .filter(|(k, _)| k % stride == 0 || *k == last)
        .map(|(_, x)| [x.t_s, x.x_m, x.y_m, x.theta_rad, x.v_mps, x.omega_radps])
        .collect()
}

/// The friction-limited motion as a timed plan (`t_s,x_m,y_m,theta_rad,v_mps,omega_radps`,
/// [`plan_rows`]): the CSV plan cosim itself reads back.
pub(crate) fn plan_csv(r: &Reference) -> String {
    let mut text = String::from("t_s,x_m,y_m,theta_rad,v_mps,omega_radps\n");
    for x in plan_rows(r) {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{}",
            x[0], x[1], x[2], x[3], x[4], x[5]
        );
    }
    text
}

/// The report as JSON.
pub(crate) fn profile_json(r: &ProfileReport) -> String {
    let count = |b: Binding| r.fastest.points.iter().filter(|p| p.binds == b).count();
    let share: serde_json::Map<String, serde_json::Value> = [
        Binding::Friction,
        Binding::Tip,
        Binding::Effort,
        Binding::WheelSpeed,
        Binding::Accel,
        Binding::SpeedCap,
        Binding::Braking,
    ]
    .iter()
    .map(|b| {
        (
            b.name().to_string(),
            serde_json::json!(count(*b) as f64 / r.fastest.points.len().max(1) as f64),
        )
    })
    .collect();
    let v = serde_json::json!({
        "scenario": r.scenario.name,
        "eta_max": r.fastest.eta_max,
        "grid_m": crate::pipeline::PROFILE_GRID_M,
        "duration_s": r.fastest.duration_s(),
        "peak_speed_mps": r.fastest.points.iter().map(|p| p.v_mps).fold(0.0, f64::max),
        "critical_speed_mps": r.critical.map(|c| c.0),
        "constant_at_critical_duration_s": r.critical.map(|c| c.1),
        "time_saved_vs_critical_s": r.saved_against(r.critical),
        "margin_cruise_speed_mps": r.margin_cruise.map(|c| c.0),
        "constant_at_margin_duration_s": r.margin_cruise.map(|c| c.1),
        "time_saved_vs_margin_cruise_s": r.saved_against(r.margin_cruise),
        "friction_binds": r.friction_binds(),
        "binding_share": share,
        "engine_checks": r.checks,
        "confirmed": r.confirmed(),
    });
    serde_json::to_string_pretty(&v).expect("JSON of plain values") + "\n"
}
