//! The reference sample stream consumed by the dynamics and the engine.

use serde::Serialize;

use super::fit::TimingFit;
use super::path::NurbsPath;
use super::plan::Plan;
use super::profile::{SpeedProfile, Timing};
use super::spec::{MAX_SAMPLES, OmegaConvention, ProfileKind, TrajectorySpec};
use crate::error::FieldError;
use crate::units::fmt_num;

/// Degree of the arc-length-against-time fit: quadratic, so that V̇ is continuous and piecewise
/// linear (a cubic rings after a step in V̇ and overshoots it).
const TIMING_DEGREE: usize = 2;

/// Largest heading change between two samples beyond what the curvature accounts for, rad.
const MAX_HEADING_JUMP_RAD: f64 = 0.5;

/// Refuses a cusp: a heading that jumps between two samples by more than the curvature turns
/// it (Δθ ≈ κ Δs on a smooth curve; a curve whose tangent vanishes flips the heading by π).
fn check_heading_continuity(a: &Sample, b: &Sample, field: &str) -> Result<(), FieldError> {
    let turned = 0.5 * (a.kappa_1pm + b.kappa_1pm) * (b.s_m - a.s_m);
    let jump = b.theta_rad - a.theta_rad;
    if !(jump.is_finite() && turned.is_finite()) || (jump - turned).abs() > MAX_HEADING_JUMP_RAD {
        return Err(FieldError::new(
            field,
            format!(
                "the curve has a cusp near ({:.3}, {:.3}) m at s = {:.3} m: its heading jumps by {:.3} rad in one sample; move the points so that the path does not double back",
                a.x_m, a.y_m, a.s_m, jump
            ),
        ));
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
    /// The kept samples: every one (every `spec.dt_s` from t = 0 to the end of the profile) up
    /// to [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES), else every `stride`-th and the
    /// last. [`Reference::stream`] gives every sample.
    pub samples: Vec<Sample>,
    /// How many samples the motion has, kept or not.
    pub count: usize,
    /// The keep stride ([`keep_stride`](crate::series::keep_stride) of `count`).
    pub stride: usize,
    /// ∫Ω dt over every sample (trapezoid rule) minus the geometric heading change, rad (see
    /// [`Reference::heading_drift_rad`]).
    heading_drift_rad: f64,
    /// The farthest |x| or |y| any sample reaches, m.
    pub reach_m: f64,
    /// The interpolating curve (`None` for a spin in place).
    pub path: Option<NurbsPath>,
    /// The speed (or yaw-rate) profile.
    pub profile: Timing,
    /// The spec it was built from.
    pub spec: TrajectorySpec,
    /// How the path fits the plan's poses (`None`: waypoints or a spin).
    pub fit: Option<PlanFit>,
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
        self.heading_drift_rad
    }

    /// Every sample of the motion, in order: the kept ones when every sample is kept (up to
    /// [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES)), else computed as they are read
    /// (the same numbers: the kept ones came from the same stream).
    pub fn stream(&self) -> Stream<'_> {
        if self.stride == 1 && self.samples.len() == self.count {
            return Stream::Kept(self.samples.iter());
        }
        Stream::Computed(SampleStream::new(
            self.path.as_ref(),
            &self.profile,
            &self.spec,
            self.count - 1,
        ))
    }
}

/// Every sample of a reference ([`Reference::stream`]).
pub enum Stream<'a> {
    /// Read from the kept samples.
    Kept(std::slice::Iter<'a, Sample>),
    /// Computed as read.
    Computed(SampleStream<'a>),
}

impl Iterator for Stream<'_> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        match self {
            Stream::Kept(it) => it.next().copied(),
            Stream::Computed(it) => it.next(),
        }
    }
}

/// How long the motion of a validated spec (with its plan, if it has a plan file) lasts, s: its
/// profile's duration, without sampling it (for estimating the work of many runs up front).
pub(crate) fn motion_duration_s(
    spec: &TrajectorySpec,
    plan: Option<&Plan>,
) -> Result<f64, FieldError> {
    Ok(motion(spec, plan)?.1.duration_s())
}

/// How well the path fitted to a plan's poses follows them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanFit {
    /// Poses in the plan.
    pub poses: usize,
    /// Knot spans of the path fit.
    pub path_spans: usize,
    /// Distance from each pose to the fitted path: RMS and largest, m.
    pub residual_rms_m: f64,
    /// Largest distance from a pose to the fitted path, m.
    pub residual_max_m: f64,
    /// The fitted speed against the plan's own `v_mps` column at its times, RMS, m/s (`None`:
    /// no such column, or untimed).
    pub speed_residual_rms_mps: Option<f64>,
    /// Whether the plan's own timing is kept (`false`: the scenario's profile times it).
    pub timed_by_plan: bool,
}

/// `reach_m` grown to the point `[x_m, y_m]`: the farthest |x| or |y| a run reaches, m (the
/// one rule behind [`Reference::reach_m`] and an engine run's floor).
pub(crate) fn farther_reach_m(reach_m: f64, [x_m, y_m]: [f64; 2]) -> f64 {
    reach_m.max(x_m.abs()).max(y_m.abs())
}

/// Builds the reference from a validated spec: the motion (a path and its speed profile, or a
/// spin's yaw profile), sampled every `dt_s`, checked for cusps, its end state at rest for a
/// rest-to-rest profile and, under the paper's Ω convention, the paper's Ω and Ω̇. Fails with
/// (field, message) when the curve cannot be built or the motion has too many samples. A
/// `friction_limited` profile is timed here as the trapezoidal one; [`retimed`] gives it its
/// own timing once the robot is known. A spec with a plan `file` needs its plan read:
/// [`build_reference_from`].
pub fn build_reference(spec: &TrajectorySpec) -> Result<Reference, FieldError> {
    build_reference_from(spec, None)
}

/// [`build_reference`] with the plan read from the spec's `file` (the scenario loader reads
/// it): the path is fitted to the plan's poses instead of interpolated through `points_m`.
pub fn build_reference_from(
    spec: &TrajectorySpec,
    plan: Option<&Plan>,
) -> Result<Reference, FieldError> {
    let (path, timing, fit) = motion(spec, plan)?;
    sample_reference(spec, path, timing, fit)
}

/// The reference's path with another timing (the friction-limited profile).
pub fn retimed(reference: &Reference, timing: Timing) -> Result<Reference, FieldError> {
    sample_reference(
        &reference.spec,
        reference.path.clone(),
        timing,
        reference.fit,
    )
}

fn sample_reference(
    spec: &TrajectorySpec,
    path: Option<NurbsPath>,
    profile: Timing,
    fit: Option<PlanFit>,
) -> Result<Reference, FieldError> {
    let n = sample_count(spec, path.as_ref(), &profile)?;
    let count = n + 1;
    let stride = crate::series::keep_stride(count);
    let field = if spec.file.is_some() {
        "file"
    } else {
        "points_m"
    };
    let mut samples = Vec::with_capacity(count.div_ceil(stride) + 1);
    let mut integral: f64 = std::iter::empty::<f64>().sum();
    let mut reach_m = 0.0f64;
    let mut prev: Option<Sample> = None;
    for (k, x) in SampleStream::new(path.as_ref(), &profile, spec, n).enumerate() {
        if let Some(p) = prev {
            if path.is_some() {
                check_heading_continuity(&p, &x, field)?;
            }
            integral += 0.5 * (p.omega_radps + x.omega_radps) * spec.dt_s;
        }
        reach_m = farther_reach_m(reach_m, [x.x_m, x.y_m]);
        if crate::series::kept(k, count, stride) {
            samples.push(x);
        }
        prev = Some(x);
    }
    let first = samples.first().map_or(0.0, |s| s.theta_rad);
    let last = samples.last().map_or(0.0, |s| s.theta_rad);
    Ok(Reference {
        samples,
        count,
        stride,
        heading_drift_rad: integral - (last - first),
        reach_m,
        path,
        profile,
        spec: spec.clone(),
        fit,
    })
}

/// Every sample `0..=n` of a motion at uniform times `k dt`, computed as it is read: along a
/// path, the parameter found from the previous one and the heading unwrapped onto the previous
/// (past the end the profile holds its end state); for a spin, the profile is the yaw angle. The
/// last sample is the end state (at rest for a rest-to-rest profile) and, under the paper's Ω
/// convention, Ω = 2 V κ with Ω̇ its forward difference (the last sample repeats the last
/// difference; a single sample has Ω̇ = 0).
pub struct SampleStream<'a> {
    path: Option<&'a NurbsPath>,
    profile: &'a Timing,
    dt: f64,
    n: usize,
    /// The next raw sample's index.
    k: usize,
    spin_sign: f64,
    rest_to_rest: bool,
    paper: bool,
    theta_prev: Option<f64>,
    last_u_s: Option<(f64, f64)>,
    /// The raw sample after the one to give (the paper's Ω̇ looks one ahead).
    ahead: Option<Sample>,
    /// The last given sample's Ω (the paper's last Ω̇ looks one back).
    omega_prev: f64,
}

impl<'a> SampleStream<'a> {
    fn new(
        path: Option<&'a NurbsPath>,
        profile: &'a Timing,
        spec: &TrajectorySpec,
        n: usize,
    ) -> Self {
        let rest_to_rest = !matches!(profile, Timing::Fitted(..))
            && matches!(
                spec.profile,
                ProfileKind::Trapezoidal | ProfileKind::FrictionLimited
            );
        SampleStream {
            path,
            profile,
            dt: spec.dt_s,
            n,
            k: 0,
            spin_sign: spec.spin_angle_rad.unwrap_or(1.0).signum(),
            rest_to_rest,
            paper: spec.omega == OmegaConvention::Paper && path.is_some(),
            theta_prev: None,
            last_u_s: None,
            ahead: None,
            omega_prev: 0.0,
        }
    }

    /// The next raw sample (before the paper's Ω), `None` past `n`.
    fn raw(&mut self) -> Option<Sample> {
        if self.k > self.n {
            return None;
        }
        let k = self.k;
        self.k += 1;
        let t = k as f64 * self.dt;
        let (s, v, a) = self.profile.at(t);
        let mut x = match self.path {
            Some(path) => {
                let u = match self.last_u_s {
                    Some((u0, s0)) => path.parameter_from(s, u0, s0),
                    None => path.parameter_at(s),
                };
                self.last_u_s = Some((u, s));
                let g = path.point_at_parameter(u);
                let mut theta = g.heading_rad;
                if let Some(prev) = self.theta_prev {
                    theta = crate::series::unwrap_near(prev, theta);
                }
                self.theta_prev = Some(theta);
                let (k1, k2) = (g.curvature_1pm, g.curvature_rate_1pm2);
                let (omega_radps, omega_dot_radps2) =
                    OmegaConvention::Kinematic.yaw_rate(v, a, k1, k2);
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
                    omega_radps,
                    omega_dot_radps2,
                }
            }
            None => {
                let sign = self.spin_sign;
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
        if k == self.n && self.rest_to_rest {
            x.v_dot_mps2 = 0.0;
            x.omega_dot_radps2 = 0.0;
        }
        if self.paper {
            x.omega_radps = OmegaConvention::Paper.yaw_rate_factor() * x.v_mps * x.kappa_1pm;
        }
        Some(x)
    }
}

impl Iterator for SampleStream<'_> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        if !self.paper {
            return self.raw();
        }
        let mut x = match self.ahead.take() {
            Some(x) => x,
            None if self.k == 0 => self.raw()?,
            None => return None,
        };
        self.ahead = self.raw();
        x.omega_dot_radps2 = match self.ahead {
            Some(next) => (next.omega_radps - x.omega_radps) / self.dt,
            None if self.n > 0 => (x.omega_radps - self.omega_prev) / self.dt,
            None => 0.0,
        };
        self.omega_prev = x.omega_radps;
        Some(x)
    }
}

/// The motion of a spec: for a spin its yaw-angle profile and no path; otherwise the curve
/// through the points (or fitted to `plan`'s poses) and its timing. Fails on a curve that
/// cannot be built or has no usable length.
fn motion(
    spec: &TrajectorySpec,
    plan: Option<&Plan>,
) -> Result<(Option<NurbsPath>, Timing, Option<PlanFit>), FieldError> {
    if let Some(angle) = spec.spin_angle_rad {
        let p = match spec.profile {
            ProfileKind::PaperConstant => {
                SpeedProfile::constant(angle.abs(), spec.cruise_yaw_rate_radps)
            }
            _ => SpeedProfile::trapezoidal(
                angle.abs(),
                spec.cruise_yaw_rate_radps,
                spec.yaw_accel_limit_radps2,
            ),
        };
        return Ok((None, Timing::Profile(p), None));
    }
    if let Some(plan) = plan {
        return plan_motion(spec, plan);
    }
    let path = NurbsPath::interpolate(&spec.points_m, spec.degree)
        .map_err(|e| FieldError::new("points_m", e))?;
    let length = usable_length(&path, "points_m")?;
    let p = spec.path_profile(length, spec.cruise_speed_mps);
    Ok((Some(path), Timing::Profile(p), None))
}

/// The path's length, refused when it is not a positive finite number.
fn usable_length(path: &NurbsPath, field: &str) -> Result<f64, FieldError> {
    let length = path.length_m();
    if !(length.is_finite() && length > 0.0) {
        return Err(FieldError::new(
            field,
            format!("the curve through the points has no usable length ({length})"),
        ));
    }
    Ok(length)
}

/// The path fitted to a plan's poses, and its timing: the plan's own (arc length against time,
/// fitted) when it is timed and the profile is not `friction_limited`, else the profile.
fn plan_motion(
    spec: &TrajectorySpec,
    plan: &Plan,
) -> Result<(Option<NurbsPath>, Timing, Option<PlanFit>), FieldError> {
    let pts = plan.points_m();
    let (path, u) = NurbsPath::fit(&pts, spec.degree, spec.fit_knot_spacing_m)
        .map_err(|e| FieldError::new("file", e))?;
    let length = usable_length(&path, "file")?;
    let mut s_m = Vec::with_capacity(pts.len());
    let (mut sq, mut max) = (0.0f64, 0.0f64);
    for (p, u) in pts.iter().zip(&u) {
        let (u, d) = path.project(*p, *u);
        sq += d * d;
        max = max.max(d);
        s_m.push(path.arc_length_at(u));
    }
    let own_timing = spec.profile != ProfileKind::FrictionLimited;
    let (timing, speed_residual) = match (&plan.t_s, own_timing) {
        (Some(t), true) => {
            let fit = TimingFit::fit(t, &s_m, TIMING_DEGREE, spec.fit_knot_spacing_s)
                .map_err(|e| FieldError::new("file", e))?;
            let residual = plan.v_mps.as_ref().map(|v| {
                let sum: f64 = t
                    .iter()
                    .zip(v)
                    .map(|(t, v)| (fit.at(*t).1 - v).powi(2))
                    .sum();
                (sum / t.len() as f64).sqrt()
            });
            (Timing::Fitted(fit, length), residual)
        }
        _ => (
            Timing::Profile(spec.path_profile(length, spec.cruise_speed_mps)),
            None,
        ),
    };
    let fit = PlanFit {
        poses: pts.len(),
        path_spans: path.knots().len().saturating_sub(1),
        residual_rms_m: (sq / pts.len() as f64).sqrt(),
        residual_max_m: max,
        speed_residual_rms_mps: speed_residual,
        timed_by_plan: matches!(timing, Timing::Fitted(..)),
    };
    Ok((Some(path), timing, Some(fit)))
}

/// The number of sample intervals, ⌈duration / dt⌉; fails (blaming the cruise speed or yaw
/// rate) when it is not finite or above [`MAX_SAMPLES`].
fn sample_count(
    spec: &TrajectorySpec,
    path: Option<&NurbsPath>,
    profile: &Timing,
) -> Result<usize, FieldError> {
    let dt = spec.dt_s;
    let duration = profile.duration_s();
    let n_f = (duration / dt).ceil();
    if n_f.is_finite() && n_f <= MAX_SAMPLES as f64 {
        return Ok(n_f as usize);
    }
    if let (Timing::Fitted(..), Some(file)) = (profile, &spec.file) {
        return Err(FieldError::new(
            "file",
            format!(
                "the plan {} is timed by its own stamps and lasts {} s: {} samples at dt_s = {} s is above the limit of {MAX_SAMPLES}; cut the plan or raise dt_s",
                file.display(),
                fmt_num(duration),
                fmt_num(n_f),
                fmt_num(dt)
            ),
        ));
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
            "the motion ({what}) lasts {} s: {} samples at dt_s = {} s is above the limit of {MAX_SAMPLES}; drive faster, raise dt_s or shorten the path",
            fmt_num(duration),
            fmt_num(n_f),
            fmt_num(dt)
        ),
    ))
}

#[cfg(test)]
mod tests;
