//! The analytic side of a scenario: its reference (retimed by the friction-limited profile when
//! the scenario asks for it), the model's prediction along it, and what is refused before the
//! engine runs.

use serde::Serialize;

use super::FastestProfile;
use super::fastest::fastest_profile;
use crate::dynamics::{Prediction, normal_loads, predict_stream};
use crate::error::{Error, Result};
use crate::model::DdmrParams;
use crate::scenario::Scenario;
use crate::trajectory::{PathFeature, ProfileKind, Reference, Timing, find_features, retimed};

/// The speed the profile reaches, against the cruise speed the scenario asks for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfileReach {
    /// The requested cruise speed, m/s (rad/s for a spin).
    pub requested: f64,
    /// The largest speed of the reference, m/s (rad/s for a spin).
    pub peak: f64,
    /// When it is first reached, s.
    pub peak_at_t_s: f64,
    /// Where it is first reached along the path, m.
    pub peak_at_s_m: f64,
    /// Whether the peak is the requested speed (to 0.1 %).
    pub reached: bool,
}

impl ProfileReach {
    /// A warning when the profile never reaches the requested speed, else `None`.
    pub fn warning(&self) -> Option<String> {
        (!self.reached).then(|| {
            format!(
                "the profile never reaches the requested cruise speed {}: it peaks at {:.3} (t = {:.3} s, s = {:.2} m); the path is too short for the acceleration limit",
                self.requested, self.peak, self.peak_at_t_s, self.peak_at_s_m
            )
        })
    }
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
    /// The friction-limited profile that times the reference (`profile = "friction_limited"`).
    pub fastest: Option<FastestProfile>,
}

impl Analytic {
    /// The speed the reference reaches against the requested one.
    pub fn profile_reach(&self) -> ProfileReach {
        let spin = self.reference.path.is_none();
        let speed = |r: &crate::trajectory::Sample| {
            if spin {
                r.omega_radps.abs()
            } else {
                r.v_mps.abs()
            }
        };
        let requested = if spin {
            self.reference.spec.cruise_yaw_rate_radps
        } else {
            self.reference.spec.cruise_speed_mps
        };
        let mut best = self.reference.samples.first().copied();
        for r in &self.reference.samples {
            if best.is_some_and(|b| speed(r) > speed(&b)) {
                best = Some(*r);
            }
        }
        let peak = best.map_or(0.0, |b| speed(&b));
        ProfileReach {
            requested,
            peak,
            peak_at_t_s: best.map_or(0.0, |b| b.t_s),
            peak_at_s_m: best.map_or(0.0, |b| b.s_m),
            reached: peak >= requested * (1.0 - 1e-3),
        }
    }
}

/// The analytic side alone.
pub fn analytic(s: &Scenario) -> Result<Analytic> {
    analytic_from(s, s.reference())
}

/// What [`Scenario::reference`] made of a trajectory (its error: field, message).
pub(crate) type BuiltReference = std::result::Result<Reference, crate::error::FieldError>;

/// The analytic side from the scenario's reference, already built (scenarios with the same
/// `[trajectory]` share one).
pub(crate) fn analytic_from(s: &Scenario, built: BuiltReference) -> Result<Analytic> {
    let params = s.params();
    let mut reference = built.map_err(|e| e.in_file(&s.path, "trajectory"))?;
    let mut fastest = None;
    if s.trajectory.profile == ProfileKind::FrictionLimited
        && let Some(f) = fastest_profile(s, &params, &reference)?
    {
        let timing = Timing::Table(f.timing.scaled(s.trajectory.profile_scale));
        reference = retimed(&reference, timing).map_err(|e| e.in_file(&s.path, "trajectory"))?;
        fastest = Some(f);
    }
    check_slip_duration(s, &reference)?;
    let features = find_features(&reference);
    let prediction = predict_stream(
        &params,
        &s.model,
        s.friction_law(),
        reference.stream(),
        s.slip_rule(),
        [reference.count, reference.stride],
    );
    check_prediction(s, &prediction)?;
    let static_loads_n = normal_loads(&params, 0.0, 0.0, 0.0, 0.0).normal_n;
    Ok(Analytic {
        params,
        reference,
        features,
        prediction,
        static_loads_n,
        fastest,
    })
}

/// Refuses a prediction that holds a non-finite number at any sample, kept or not (the motion
/// is outside what the model covers). A wheel the no-slip motion lifts is a result, not an
/// error: its η is [`LIFTED_WHEEL_ETA`](crate::dynamics::LIFTED_WHEEL_ETA) and the path's
/// verdict says so.
fn check_prediction(s: &Scenario, p: &Prediction) -> Result<()> {
    if let Some((field, v)) = &p.first_non_finite {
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

/// Refuses a `slip.min_duration_s` at least as long as the run: no slip could ever last that
/// long, so every slip would be hidden.
fn check_slip_duration(s: &Scenario, r: &Reference) -> Result<()> {
    let duration_s = r.samples.last().map_or(0.0, |x| x.t_s);
    if s.slip.min_duration_s >= duration_s {
        return Err(Error::invalid(
            &s.path,
            "slip.min_duration_s",
            format!(
                "{} s is not shorter than the run ({duration_s:.3} s): no slip could last that long, so every slip would be hidden; use a duration well below the run's",
                s.slip.min_duration_s
            ),
        ));
    }
    Ok(())
}
