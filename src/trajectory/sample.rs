//! The reference sample stream consumed by the dynamics and the engine.

use serde::Serialize;

use super::path::NurbsPath;
use super::profile::SpeedProfile;
use super::spec::{MAX_SAMPLES, OmegaConvention, ProfileKind, TrajectorySpec, fmt_num};
use crate::error::FieldError;

/// Largest heading change between two samples beyond what the curvature accounts for, rad.
const MAX_HEADING_JUMP_RAD: f64 = 0.5;

/// Refuses a cusp: a heading that jumps between two samples by more than the curvature turns
/// it (Δθ ≈ κ Δs on a smooth curve; a curve whose tangent vanishes flips the heading by π).
fn check_heading_continuity(samples: &[Sample]) -> Result<(), FieldError> {
    for w in samples.windows(2) {
        let turned = 0.5 * (w[0].kappa_1pm + w[1].kappa_1pm) * (w[1].s_m - w[0].s_m);
        let jump = w[1].theta_rad - w[0].theta_rad;
        if !(jump.is_finite() && turned.is_finite()) || (jump - turned).abs() > MAX_HEADING_JUMP_RAD
        {
            return Err(FieldError::new(
                "points_m",
                format!(
                    "the curve has a cusp near ({:.3}, {:.3}) m at s = {:.3} m: its heading jumps by {:.3} rad in one sample; move the points so that the path does not double back",
                    w[0].x_m, w[0].y_m, w[0].s_m, jump
                ),
            ));
        }
    }
    Ok(())
}

/// The reference state at one instant. Ω and Ω̇ follow the spec's [`OmegaConvention`]; all other
/// fields are geometric.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Arc length travelled (rad turned, for a spin), m.
    pub s_m: f64,
    /// Position of the axle midpoint, m.
    pub x_m: f64,
    /// Position of the axle midpoint, m.
    pub y_m: f64,
    /// Heading (unwrapped), rad.
    pub theta_rad: f64,
    /// Signed path curvature, 1/m (0 for a spin).
    pub kappa_1pm: f64,
    /// dκ/ds, 1/m².
    pub dkappa_ds_1pm2: f64,
    /// Forward speed V, m/s.
    pub v_mps: f64,
    /// dV/dt, m/s².
    pub v_dot_mps2: f64,
    /// Yaw rate Ω, rad/s.
    pub omega_radps: f64,
    /// dΩ/dt, rad/s².
    pub omega_dot_radps2: f64,
}

/// The sampled reference motion.
#[derive(Debug, Clone)]
pub struct Reference {
    /// One sample every `spec.dt_s`, from t = 0 to the end of the profile.
    pub samples: Vec<Sample>,
    /// The interpolating curve (`None` for a spin in place).
    pub path: Option<NurbsPath>,
    /// The speed (or yaw-rate) profile.
    pub profile: SpeedProfile,
    /// The spec it was built from.
    pub spec: TrajectorySpec,
}

impl Reference {
    /// Sample period, s.
    pub fn dt_s(&self) -> f64 {
        self.spec.dt_s
    }

    /// ∫Ω dt over the stream (trapezoid rule) minus the geometric heading change, rad. Zero (to
    /// the integration error) for the kinematic convention; the paper's Ω = 2V/ρ builds up a
    /// heading error equal to the whole heading change.
    pub fn heading_drift_rad(&self) -> f64 {
        let dt = self.dt_s();
        let integral: f64 = self
            .samples
            .windows(2)
            .map(|w| 0.5 * (w[0].omega_radps + w[1].omega_radps) * dt)
            .sum();
        let first = self.samples.first().map_or(0.0, |s| s.theta_rad);
        let last = self.samples.last().map_or(0.0, |s| s.theta_rad);
        integral - (last - first)
    }
}

/// How long the motion of a validated spec lasts, s: its profile's duration, without sampling
/// it (for estimating the work of many runs up front).
pub(crate) fn motion_duration_s(spec: &TrajectorySpec) -> Result<f64, FieldError> {
    Ok(motion(spec)?.1.duration_s())
}

/// Builds the reference from a validated spec: the motion (a path and its speed profile, or a
/// spin's yaw profile), sampled every `dt_s`, checked for cusps, its end state at rest for a
/// rest-to-rest profile and, under the paper's Ω convention, the paper's Ω and Ω̇. Fails with
/// (field, message) when the curve cannot be built or the motion has too many samples.
pub fn build_reference(spec: &TrajectorySpec) -> Result<Reference, FieldError> {
    let (path, profile) = motion(spec)?;
    let n = sample_count(spec, path.as_ref(), &profile)?;
    let mut samples = match &path {
        Some(path) => {
            let samples = path_samples(path, &profile, spec.dt_s, n);
            check_heading_continuity(&samples)?;
            samples
        }
        None => spin_samples(
            spec.spin_angle_rad.unwrap_or(1.0).signum(),
            &profile,
            spec.dt_s,
            n,
        ),
    };
    // The last sample is the end state: at rest for a rest-to-rest profile.
    if let (Some(last), ProfileKind::Trapezoidal) = (samples.last_mut(), spec.profile) {
        last.v_dot_mps2 = 0.0;
        last.omega_dot_radps2 = 0.0;
    }
    if spec.omega == OmegaConvention::Paper && path.is_some() {
        apply_paper_omega(&mut samples, spec.dt_s);
    }
    Ok(Reference {
        samples,
        path,
        profile,
        spec: spec.clone(),
    })
}

/// The motion of a spec: for a spin its yaw-angle profile and no path; otherwise the curve
/// through the points and its speed profile. Fails on a curve that cannot be built or has no
/// usable length.
fn motion(spec: &TrajectorySpec) -> Result<(Option<NurbsPath>, SpeedProfile), FieldError> {
    if let Some(angle) = spec.spin_angle_rad {
        let p = match spec.profile {
            ProfileKind::Trapezoidal => SpeedProfile::trapezoidal(
                angle.abs(),
                spec.cruise_yaw_rate_radps,
                spec.yaw_accel_limit_radps2,
            ),
            ProfileKind::PaperConstant => {
                SpeedProfile::constant(angle.abs(), spec.cruise_yaw_rate_radps)
            }
        };
        return Ok((None, p));
    }
    let path = NurbsPath::interpolate(&spec.points_m, spec.degree)
        .map_err(|e| FieldError::new("points_m", e))?;
    let length = path.length_m();
    if !(length.is_finite() && length > 0.0) {
        return Err(FieldError::new(
            "points_m",
            format!("the curve through the points has no usable length ({length})"),
        ));
    }
    let p = spec.path_profile(length, spec.cruise_speed_mps);
    Ok((Some(path), p))
}

/// The number of sample intervals, ⌈duration / dt⌉; fails (blaming the cruise speed or yaw
/// rate) when it is not finite or above [`MAX_SAMPLES`].
fn sample_count(
    spec: &TrajectorySpec,
    path: Option<&NurbsPath>,
    profile: &SpeedProfile,
) -> Result<usize, FieldError> {
    let dt = spec.dt_s;
    let duration = profile.duration_s();
    let n_f = (duration / dt).ceil();
    if n_f.is_finite() && n_f <= MAX_SAMPLES as f64 {
        return Ok(n_f as usize);
    }
    let (field, what) = match path {
        Some(p) => (
            "cruise_speed_mps",
            format!(
                "a {} m path at cruise_speed_mps = {}",
                fmt_num(p.length_m()),
                fmt_num(spec.cruise_speed_mps)
            ),
        ),
        None => (
            "cruise_yaw_rate_radps",
            format!(
                "a spin of {} rad at cruise_yaw_rate_radps = {}",
                fmt_num(spec.spin_angle_rad.unwrap_or(0.0)),
                fmt_num(spec.cruise_yaw_rate_radps)
            ),
        ),
    };
    Err(FieldError::new(
        field,
        format!(
            "the motion ({what}) lasts {} s: {} samples at dt_s = {} s is above the limit of {MAX_SAMPLES} (a run keeps every step in memory); drive faster, raise dt_s or shorten the path",
            fmt_num(duration),
            fmt_num(n_f),
            fmt_num(dt)
        ),
    ))
}

/// Samples `0..=n` along a path at uniform times `k dt` (past the end the profile holds its end
/// state): the parameter found from the previous one, the heading unwrapped onto the previous.
fn path_samples(path: &NurbsPath, profile: &SpeedProfile, dt: f64, n: usize) -> Vec<Sample> {
    let mut samples = Vec::with_capacity(n + 1);
    let mut theta_prev: Option<f64> = None;
    let mut last_u_s: Option<(f64, f64)> = None;
    for k in 0..=n {
        let t = k as f64 * dt;
        let (s, v, a) = profile.at(t);
        let u = match last_u_s {
            Some((u0, s0)) => path.parameter_from(s, u0, s0),
            None => path.parameter_at(s),
        };
        last_u_s = Some((u, s));
        let g = path.point_at_parameter(u);
        let mut theta = g.heading_rad;
        if let Some(prev) = theta_prev {
            theta = crate::series::unwrap_near(prev, theta);
        }
        theta_prev = Some(theta);
        let (k1, k2) = (g.curvature_1pm, g.curvature_rate_1pm2);
        samples.push(Sample {
            t_s: t,
            s_m: s,
            x_m: g.position_m[0],
            y_m: g.position_m[1],
            theta_rad: theta,
            kappa_1pm: k1,
            dkappa_ds_1pm2: k2,
            v_mps: v,
            v_dot_mps2: a,
            omega_radps: v * k1,
            omega_dot_radps2: a * k1 + v * v * k2,
        });
    }
    samples
}

/// Samples `0..=n` of a spin in place at uniform times `k dt`: the profile is the yaw angle,
/// turned in the direction `sign`.
fn spin_samples(sign: f64, profile: &SpeedProfile, dt: f64, n: usize) -> Vec<Sample> {
    (0..=n)
        .map(|k| {
            let t = k as f64 * dt;
            let (s, v, a) = profile.at(t);
            Sample {
                t_s: t,
                s_m: s,
                x_m: 0.0,
                y_m: 0.0,
                theta_rad: sign * s,
                kappa_1pm: 0.0,
                dkappa_ds_1pm2: 0.0,
                v_mps: 0.0,
                v_dot_mps2: 0.0,
                omega_radps: sign * v,
                omega_dot_radps2: sign * a,
            }
        })
        .collect()
}

/// The paper's Ω convention: Ω = 2 V κ, and Ω̇ its forward difference (the last sample
/// repeats the last difference; a single sample has Ω̇ = 0).
fn apply_paper_omega(samples: &mut [Sample], dt: f64) {
    for s in samples.iter_mut() {
        s.omega_radps = 2.0 * s.v_mps * s.kappa_1pm;
    }
    let omegas: Vec<f64> = samples.iter().map(|s| s.omega_radps).collect();
    for (k, s) in samples.iter_mut().enumerate() {
        let j = k.min(omegas.len().saturating_sub(2));
        s.omega_dot_radps2 = if omegas.len() > 1 {
            (omegas[j + 1] - omegas[j]) / dt
        } else {
            0.0
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spin_samples_turn_by_the_sign() {
        let profile = SpeedProfile::trapezoidal(1.0, 0.5, 1.0);
        let left = spin_samples(1.0, &profile, 0.5, 4);
        let right = spin_samples(-1.0, &profile, 0.5, 4);
        assert_eq!(left.len(), 5);
        for (l, r) in left.iter().zip(&right) {
            assert_eq!(l.theta_rad, -r.theta_rad);
            assert_eq!(l.omega_radps, -r.omega_radps);
            assert_eq!((l.x_m, l.y_m, l.v_mps), (0.0, 0.0, 0.0));
        }
        assert!(left[4].theta_rad > left[1].theta_rad);
    }

    #[test]
    fn paper_omega_is_twice_v_kappa_with_forward_differences() {
        let profile = SpeedProfile::constant(1.0, 0.5);
        let mut samples = spin_samples(1.0, &profile, 0.1, 2);
        for (k, s) in samples.iter_mut().enumerate() {
            s.v_mps = 1.0;
            s.kappa_1pm = k as f64;
        }
        apply_paper_omega(&mut samples, 0.1);
        let omega: Vec<f64> = samples.iter().map(|s| s.omega_radps).collect();
        assert_eq!(omega, vec![0.0, 2.0, 4.0]);
        for s in &samples {
            assert!((s.omega_dot_radps2 - 20.0).abs() < 1e-9);
        }
        let mut one = spin_samples(1.0, &profile, 0.1, 0);
        apply_paper_omega(&mut one, 0.1);
        assert_eq!(one[0].omega_dot_radps2, 0.0);
    }
}
