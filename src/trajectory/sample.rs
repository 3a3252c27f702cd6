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

/// Builds the reference from a validated spec. Fails with (field, message) when the curve cannot
/// be built.
pub fn build_reference(spec: &TrajectorySpec) -> Result<Reference, FieldError> {
    let dt = spec.dt_s;
    let (path, profile) = if let Some(angle) = spec.spin_angle_rad {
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
        (None, p)
    } else {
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
        (Some(path), p)
    };
    let duration = profile.duration_s();
    let n_f = (duration / dt).ceil();
    if !(n_f.is_finite() && n_f <= MAX_SAMPLES as f64) {
        let (field, what) = match &path {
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
        return Err(FieldError::new(
            field,
            format!(
                "the motion ({what}) lasts {} s: {} samples at dt_s = {} s is above the limit of {MAX_SAMPLES} (a run keeps every step in memory); drive faster, raise dt_s or shorten the path",
                fmt_num(duration),
                fmt_num(n_f),
                fmt_num(dt)
            ),
        ));
    }
    let n = n_f as usize;
    let mut samples = Vec::with_capacity(n + 1);
    let mut theta_prev: Option<f64> = None;
    let mut last_u_s: Option<(f64, f64)> = None;
    for k in 0..=n {
        // Uniform times; past the end the profile holds its end state.
        let t = k as f64 * dt;
        let (s, v, a) = profile.at(t);
        let sample = match &path {
            Some(path) => {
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
                Sample {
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
                }
            }
            None => {
                let sign = spec.spin_angle_rad.unwrap_or(1.0).signum();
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
            }
        };
        samples.push(sample);
    }
    if path.is_some() {
        check_heading_continuity(&samples)?;
    }
    // The last sample is the end state: at rest for a rest-to-rest profile.
    if let (Some(last), ProfileKind::Trapezoidal) = (samples.last_mut(), spec.profile) {
        last.v_dot_mps2 = 0.0;
        last.omega_dot_radps2 = 0.0;
    }
    if spec.omega == OmegaConvention::Paper && path.is_some() {
        for s in &mut samples {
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
    Ok(Reference {
        samples,
        path,
        profile,
        spec: spec.clone(),
    })
}
