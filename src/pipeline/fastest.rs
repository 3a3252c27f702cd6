//! The friction-limited profile of a scenario's path, and the fastest constant cruise within
//! the same limits (`cosim profile`'s like-for-like baseline).

use crate::dynamics::{
    ProfileLimits, ProfilePoint, friction_limited_profile, keeps_limits, profile_table,
};
use crate::error::{Error, Result};
use crate::model::DdmrParams;
use crate::scenario::Scenario;
use crate::trajectory::{MAX_CRUISE_SPEED_MPS, Reference, TimingTable};

/// Arc-length grid of the friction-limited profile, m.
pub const PROFILE_GRID_M: f64 = 0.005;

/// The friction-limited profile of a scenario's path ([`friction_limited_profile`]).
#[derive(Debug, Clone)]
pub struct FastestProfile {
    /// One point per [`PROFILE_GRID_M`] of arc length.
    pub points: Vec<ProfilePoint>,
    /// The profile's timing (before `profile_scale`).
    pub timing: TimingTable,
    /// The η bound it keeps, 1 − `eta_margin`.
    pub eta_max: f64,
}

impl FastestProfile {
    /// Duration from rest to rest, s.
    pub fn duration_s(&self) -> f64 {
        self.timing.duration_s()
    }
}

/// The friction-limited profile of the path of `reference` for the robot `params` under the
/// scenario's model, friction law and `[trajectory]` limits (`eta_margin`, `max_speed_mps`,
/// `accel_limit_mps2`) and the URDF's wheel joint limits. `None` for a spin in place.
pub fn fastest_profile(
    s: &Scenario,
    params: &DdmrParams,
    reference: &Reference,
) -> Result<Option<FastestProfile>> {
    let table = profile_table(reference, PROFILE_GRID_M);
    if table.is_empty() {
        return Ok(None);
    }
    let limits = profile_limits(s);
    let points = friction_limited_profile(params, &s.model, s.friction_law(), &table, &limits)
        .map_err(|at| {
            Error::invalid(
                &s.path,
                "trajectory.profile",
                format!(
                    "friction_limited: the robot cannot move at s = {at:.3} m within the limits (η ≤ {}, the motor limits): no speed keeps it there",
                    limits.eta_max
                ),
            )
        })?;
    let s_m: Vec<f64> = points.iter().map(|p| p.s_m).collect();
    let v: Vec<f64> = points.iter().map(|p| p.v_mps).collect();
    let timing = TimingTable::from_speeds(&s_m, &v).map_err(|at| {
        Error::invalid(
            &s.path,
            "trajectory.profile",
            format!("friction_limited: the profile stops at s = {at:.3} m"),
        )
    })?;
    Ok(Some(FastestProfile {
        points,
        timing,
        eta_max: limits.eta_max,
    }))
}

/// The limits of a scenario's friction-limited profile: `[trajectory]`'s `eta_margin`,
/// `max_speed_mps`, `max_yaw_rate_radps`, `accel_limit_mps2` and Ω convention, and the wheels'
/// motors.
fn profile_limits(s: &Scenario) -> ProfileLimits {
    let t = &s.trajectory;
    let wheels = [&s.robot.left, &s.robot.right];
    ProfileLimits {
        eta_max: 1.0 - t.eta_margin,
        speed_cap_mps: t.max_speed_mps.unwrap_or(MAX_CRUISE_SPEED_MPS),
        yaw_rate_cap_radps: t.max_yaw_rate_radps.unwrap_or(f64::INFINITY),
        accel_mps2: t.accel_limit_mps2,
        motors: wheels.map(|w| w.motor),
        omega_factor: t.omega.yaw_rate_factor(),
    }
}

/// The fastest constant-cruise profile (the scenario's profile shape: ramps at a constant
/// acceleration, a cruise) that keeps every limit of the friction-limited profile, point by
/// point on the same grid ([`keeps_limits`]): over ramp accelerations from the bound down to
/// 1/64 of it (a ×0.8 ladder), the largest cruise speed along `reference`'s path for the robot
/// `params` that keeps them (to 1 mm/s). Returns
/// (cruise speed m/s, ramp acceleration m/s², duration s); `None` for a spin or when no
/// cruise keeps the limits. The like-for-like baseline of `cosim profile`'s saving.
pub(crate) fn best_constant_cruise(
    s: &Scenario,
    params: &DdmrParams,
    reference: &Reference,
) -> Option<(f64, f64, f64)> {
    let table = profile_table(reference, PROFILE_GRID_M);
    let &[length, _, _] = table.last()?;
    let limits = profile_limits(s);
    let cap = limits.speed_cap_mps.min(MAX_CRUISE_SPEED_MPS);
    let mut best: Option<(f64, f64, f64)> = None;
    let mut accel = s.trajectory.accel_limit_mps2;
    while accel >= s.trajectory.accel_limit_mps2 / 64.0 {
        let mut spec = s.trajectory.clone();
        spec.accel_limit_mps2 = accel;
        let keeps = |v: f64| {
            let profile = spec.path_profile(length, v);
            keeps_limits(params, &s.model, s.friction_law(), &table, &limits, |x| {
                profile.state_at_distance(x)
            })
        };
        let (mut lo, mut hi) = (0.0, cap);
        if keeps(hi) {
            lo = hi;
        } else {
            while hi - lo > 1e-3 {
                let m = 0.5 * (lo + hi);
                if keeps(m) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
        }
        if lo > 1e-3 {
            let t = spec.path_profile(length, lo).duration_s();
            if best.is_none_or(|(_, _, tb)| t < tb) {
                best = Some((lo, accel, t));
            }
        }
        accel *= 0.8;
    }
    best
}
