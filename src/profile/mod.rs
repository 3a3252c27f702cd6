//! `cosim profile`: the friction-limited speed profile of a scenario's path, its time against
//! the constant-cruise profile at the critical speed and at the profile's own bound, and the
//! engine's check of it at 1× and at a factor above 1: at each factor the engine must do what
//! the model predicts (hold where it holds, slip where it slips: first onsets within
//! [`ONSET_WINDOW_M`] and [`ONSET_WINDOW_S`]).

mod output;

use serde::Serialize;

use crate::compare::PathOutcome;
use crate::dynamics::Binding;
use crate::error::{Error, Result};
use crate::pipeline::{
    FastestProfile, Verdict, analytic, best_constant_cruise, critical_speed, fastest_profile,
    verdict,
};

use crate::scenario::Scenario;
use crate::trajectory::{ProfileKind, Reference};

/// The speed factor of the engine's check above the limit (accelerations × its square).
pub(crate) const ABOVE_LIMIT_SCALE: f64 = 1.15;

/// How far apart along the path the engine's and the model's first slip onsets may lie for the
/// check to call them one slip, m: both are dated where the slide passes the same detection
/// threshold, so this covers the few centimetres a slide builds up over.
pub(crate) const ONSET_WINDOW_M: f64 = 0.25;

/// How far apart in time the two first onsets may lie, s.
pub(crate) const ONSET_WINDOW_S: f64 = 0.2;

/// The engine run of the profile at one speed factor, against the model's prediction of it.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct EngineCheck {
    /// Speed factor.
    pub(crate) scale: f64,
    /// Whether the model predicts slip at this factor (its predicted slide passes the `[slip]`
    /// threshold).
    pub(crate) model_slips: bool,
    /// Where the model's first slip begins, m of arc length.
    pub(crate) model_slip_from_s_m: Option<f64>,
    /// Whether the engine's wheels slipped.
    pub(crate) engine_slips: bool,
    /// Where the engine's first slip began, m of arc length.
    pub(crate) engine_slip_from_s_m: Option<f64>,
    /// |engine's first slip onset − model's first| along the path, m, when both slip.
    pub(crate) onset_difference_m: Option<f64>,
    /// The same in time, s.
    pub(crate) onset_difference_s: Option<f64>,
    /// Whether the model and the engine each lift a support (the robot pitches or tips).
    pub(crate) model_tips: bool,
    /// See `model_tips`.
    pub(crate) engine_tips: bool,
    /// The model's max η at this factor.
    pub(crate) model_max_eta: f64,
    /// Final position error, m.
    pub(crate) final_position_error_m: f64,
    /// The path's verdict of the run: `HOLDS`, `SLIPS`, `TIPS`, `LOST`, `MOTOR-LIMITED`, or
    /// `ENGINE ERROR` (an engine-health error, `health_error`).
    pub(crate) outcome: String,
    /// Where the engine's robot lifted a support (a wheel, or every caster), if it did.
    pub(crate) engine_lifts_at: Option<crate::compare::PathPoint>,
    /// The engine-health error that ended this check, if one did (the other check's result is
    /// kept).
    pub(crate) health_error: Option<String>,
    /// Where the engine and the model part, in words (`None`: they agree).
    pub(crate) disagreement: Option<String>,
}

impl EngineCheck {
    /// The check of a run that ended in the engine-health error `e` at speed factor `scale`.
    fn failed(scale: f64, e: &Error) -> EngineCheck {
        let health = format!("{e:#}");
        EngineCheck {
            scale,
            model_slips: false,
            model_slip_from_s_m: None,
            engine_slips: false,
            engine_slip_from_s_m: None,
            onset_difference_m: None,
            onset_difference_s: None,
            model_tips: false,
            engine_tips: false,
            model_max_eta: f64::NAN,
            final_position_error_m: f64::NAN,
            outcome: "ENGINE ERROR".into(),
            engine_lifts_at: None,
            disagreement: Some(format!(
                "the engine run ended in an engine-health error ({health})"
            )),
            health_error: Some(health),
        }
    }

    /// The check of the run `v` at speed factor `scale`.
    fn of(scale: f64, v: &Verdict) -> EngineCheck {
        let path = &v.comparison.path;
        let model_from = path.predicted_slip_from.as_ref().map(|p| p.s_m);
        let engine_from = path.engine_slip_from.as_ref().map(|p| p.s_m);
        let model_t = path.predicted_slip_from.as_ref().map(|p| p.t_s);
        let engine_t = path.engine_slip_from.as_ref().map(|p| p.t_s);
        let mut c = EngineCheck {
            scale,
            model_slips: v.comparison.predicted_slip,
            model_slip_from_s_m: model_from,
            engine_slips: v.comparison.engine_slip,
            engine_slip_from_s_m: engine_from,
            onset_difference_m: model_from.zip(engine_from).map(|(m, e)| (e - m).abs()),
            onset_difference_s: model_t.zip(engine_t).map(|(m, e)| (e - m).abs()),
            model_tips: path.model_tips(),
            engine_tips: path.engine_tips(),
            model_max_eta: v.analytic.prediction.max_eta,
            final_position_error_m: v.comparison.final_position_error_m,
            outcome: path.outcome.word().into(),
            engine_lifts_at: path.engine_lifts_at,
            health_error: None,
            disagreement: None,
        };
        c.disagreement = c.part_that_fails();
        c
    }

    /// Where engine and model part at this factor, in words; `None` when they agree: both hold,
    /// or both slip with onsets within [`ONSET_WINDOW_M`], or both tip.
    fn part_that_fails(&self) -> Option<String> {
        let at = |s: Option<f64>| s.map(|s| format!(" from s = {s:.2} m")).unwrap_or_default();
        if self.model_tips || self.engine_tips {
            return match (self.model_tips, self.engine_tips) {
                (true, true) => None,
                (true, false) => {
                    Some("the model lifts a support, the engine's robot stays down".into())
                }
                _ => Some("the engine's robot lifts a support, the model keeps it down".into()),
            };
        }
        match (self.model_slips, self.engine_slips) {
            (false, false) => None,
            (true, false) => Some(format!(
                "the model predicts slip{}, the engine holds",
                at(self.model_slip_from_s_m)
            )),
            (false, true) => Some(format!(
                "the engine slips{}, the model predicts none",
                at(self.engine_slip_from_s_m)
            )),
            (true, true) => match (self.onset_difference_m, self.onset_difference_s) {
                (Some(d), Some(t)) if d <= ONSET_WINDOW_M && t <= ONSET_WINDOW_S => None,
                (Some(d), Some(t)) => Some(format!(
                    "both slip, but their first onsets lie {d:.2} m and {t:.3} s apart (model{}, engine{}; windows {ONSET_WINDOW_M} m and {ONSET_WINDOW_S} s)",
                    at(self.model_slip_from_s_m),
                    at(self.engine_slip_from_s_m)
                )),
                _ => Some("both slip, but an onset is missing".into()),
            },
        }
    }

    /// What both sides do at this factor, in words (`hold`, `slip`, `tip`).
    pub(crate) fn engine_words(&self) -> &'static str {
        if self.engine_tips {
            "tips"
        } else if self.engine_slips {
            "slips"
        } else {
            "holds"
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
    /// and that profile's duration, s (a different bound from the profile's: no saving is
    /// measured against it).
    pub(crate) critical: Option<(f64, f64)>,
    /// The fastest constant cruise within every limit of the profile (its η bound, motors,
    /// casters, caps; [`best_constant_cruise`]): speed m/s, ramp acceleration m/s², duration s.
    /// The like-for-like comparison.
    pub(crate) margin_cruise: Option<(f64, f64, f64)>,
    /// The engine at 1× and at [`ABOVE_LIMIT_SCALE`].
    pub(crate) checks: Vec<EngineCheck>,
}

impl ProfileReport {
    /// The time the profile saves against the fastest constant cruise within the same limits,
    /// s.
    pub(crate) fn saved(&self) -> Option<f64> {
        self.margin_cruise
            .map(|(_, _, t)| t - self.fastest.duration_s())
    }

    /// Whether friction binds anywhere along the profile (else the engine has nothing to
    /// confirm: another limit holds the whole profile).
    pub(crate) fn friction_binds(&self) -> bool {
        self.fastest
            .points
            .iter()
            .any(|p| p.binds == Binding::Friction)
    }

    /// Whether the engine confirms the profile: at every factor it does what the model
    /// predicts ([`EngineCheck::disagreement`] is `None`), and at 1× the model itself holds.
    pub(crate) fn confirmed(&self) -> bool {
        self.failed_part().is_none()
    }

    /// The first part of the confirmation that fails, in words (`None`: confirmed).
    pub(crate) fn failed_part(&self) -> Option<String> {
        if let Some(one) = self.checks.first()
            && one.outcome != PathOutcome::Holds.word()
            && one.health_error.is_none()
        {
            return Some(format!(
                "at 1.00x the model's path verdict is {}, not HOLDS",
                one.outcome
            ));
        }
        self.checks.iter().find_map(|c| {
            c.disagreement
                .as_ref()
                .map(|d| format!("at {:.2}x {d}", c.scale))
        })
    }
}

/// The scenario with the friction-limited profile at speed factor `scale`.
fn friction_limited(s: &Scenario, scale: f64) -> Scenario {
    let mut v = s.clone();
    v.trajectory.profile = ProfileKind::FrictionLimited;
    v.trajectory.profile_scale = scale;
    v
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
    // The baseline ramps up from rest as the profile does: a trapezoid (the paper's constant
    // profile starts at full speed, a step no limit check sees).
    if matches!(
        constant.trajectory.profile,
        ProfileKind::FrictionLimited | ProfileKind::PaperConstant
    ) {
        constant.trajectory.profile = ProfileKind::Trapezoidal;
    }
    let length = base.reference.path.as_ref().map_or(0.0, |p| p.length_m());
    let constant_base = analytic(&constant)?;
    // A crossing at the search's lowest speed is the acceleration bound's own slip: no
    // constant-cruise profile with this bound holds, so there is no critical speed.
    let critical = critical_speed(&constant, &constant_base)
        .filter(|v| *v > crate::dynamics::LOWEST_SEARCHED_SPEED_MPS)
        .map(|v| (v, constant.trajectory.path_profile(length, v).duration_s()));
    let margin_cruise =
        best_constant_cruise(&constant, &constant_base.params, &constant_base.reference);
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
            Ok(EngineCheck::of(k, &v))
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
