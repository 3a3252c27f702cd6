//! The `[trajectory]` section of a scenario.

use serde::{Deserialize, Serialize};

use super::profile::SpeedProfile;
use crate::error::FieldError;
use crate::units::{fmt_num, fmt_num_below, within};

/// How speed varies along the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ProfileKind {
    /// Start at rest, accelerate at `accel_limit_mps2` (with S-curve ramps when
    /// `jerk_limit_mps3` is set) to the cruise speed, cruise, stop at rest.
    #[default]
    Trapezoidal,
    /// The paper's assumption: the cruise speed from t = 0 to the end (the robot starts moving).
    PaperConstant,
    /// The fastest profile from rest to rest that keeps both wheels at η ≤ 1 − `eta_margin`
    /// under the model, the motor torques within the URDF's `<limit effort>`, the wheel speeds
    /// within `<limit velocity>`, |V̇| ≤ `accel_limit_mps2` and V ≤ `cruise_speed_mps` (forward
    /// and backward passes over the path's geometry, after TOPP-RA's reachability analysis).
    FrictionLimited,
}

/// How Ω and Ω̇ are obtained from the path (paper's Eq. 9 or kinematics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OmegaConvention {
    /// Ω = V κ and Ω̇ = V̇ κ + V² dκ/ds, analytically (correct).
    #[default]
    Kinematic,
    /// Eq. 9 as printed: Ω = 2 V κ, and Ω̇ by forward differences of Ω.
    Paper,
}

impl OmegaConvention {
    /// Ω / (V κ): 1 (kinematics), or 2 (the paper's Eq. 9 as printed). The one statement of
    /// the paper's factor.
    pub fn yaw_rate_factor(self) -> f64 {
        match self {
            OmegaConvention::Kinematic => 1.0,
            OmegaConvention::Paper => 2.0,
        }
    }

    /// (Ω, Ω̇) at speed `v_mps`, acceleration `a_mps2`, curvature `kappa_1pm` and its rate
    /// `dkappa_ds_1pm2`, analytically: Ω = f V κ and Ω̇ = f (V̇ κ + V² dκ/ds), f the
    /// [`yaw_rate_factor`](Self::yaw_rate_factor). For the paper's convention this Ω̇ is the
    /// limit (dt → 0) of the forward difference the sampled reference takes; the critical
    /// search, which has no time step, uses it.
    pub fn yaw_rate(
        self,
        v_mps: f64,
        a_mps2: f64,
        kappa_1pm: f64,
        dkappa_ds_1pm2: f64,
    ) -> (f64, f64) {
        let f = self.yaw_rate_factor();
        (
            f * v_mps * kappa_1pm,
            f * (a_mps2 * kappa_1pm + v_mps * v_mps * dkappa_ds_1pm2),
        )
    }
}

/// The reference motion of a scenario.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Waypoints (x, y) in the world, m, at most 1000. The interpolating curve passes through
    /// each. Each coordinate within ±10 km; consecutive points at least 1 cm apart; consecutive
    /// chords turning by at most 150° (a path that doubles back has a cusp the robot cannot
    /// follow).
    #[serde(default, deserialize_with = "crate::config::exact_rows")]
    pub points_m: Vec<[f64; 2]>,
    /// Instead of a path: spin in place by this angle, rad (sign = direction), 1e-3 ≤ |angle| ≤
    /// 200π (100 turns).
    #[serde(default)]
    pub spin_angle_rad: Option<f64>,
    /// NURBS degree, 2..=5 (default 3).
    #[serde(default = "default_degree")]
    pub degree: usize,
    /// Cruise speed V along the path, m/s, in [1e-3, 50] (the paper: 0.2).
    #[serde(default = "default_speed")]
    pub cruise_speed_mps: f64,
    /// Bound on |V̇|, m/s², in [1e-3, 100] (default 0.25).
    #[serde(default = "default_accel")]
    pub accel_limit_mps2: f64,
    /// Bound on |dV̇/dt| (S-curve ramps), m/s³, in [1e-2, 1e4] (default: none, acceleration
    /// steps).
    #[serde(default)]
    pub jerk_limit_mps3: Option<f64>,
    /// Cruise yaw rate of a spin, rad/s, in [1e-3, 50] (default 1).
    #[serde(default = "default_yaw_rate")]
    pub cruise_yaw_rate_radps: f64,
    /// Bound on |Ω̇| of a spin, rad/s², in [1e-3, 1000] (default 2).
    #[serde(default = "default_yaw_accel")]
    pub yaw_accel_limit_radps2: f64,
    /// Speed profile (default `trapezoidal`).
    #[serde(default)]
    pub profile: ProfileKind,
    /// Ω convention (default `kinematic`; `paper` for Eq. 9 as printed).
    #[serde(default)]
    pub omega: OmegaConvention,
    /// Sample period of the reference, which is also the engine's step, s, in [1e-5, 0.05]
    /// (default 0.001). The whole motion may take at most [`MAX_SAMPLES`] samples.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Instead of `points_m`: a plan file, relative to the scenario. A `.csv` of poses (header
    /// `t_s,x_m,y_m[,theta_rad][,v_mps][,omega_radps]`; without `t_s` the profile times it) or
    /// a ROS 2 bag `.mcap` with `topic`. The path is fitted to the poses
    /// (`fit_knot_spacing_m`), and timed poses keep their own timing (`fit_knot_spacing_s`)
    /// unless `profile = "friction_limited"`.
    #[serde(default)]
    pub file: Option<std::path::PathBuf>,
    /// The bag's topic: `nav_msgs/msg/Path` (poses) or `geometry_msgs/msg/Twist(Stamped)`
    /// (commands, integrated from (0, 0, 0)).
    #[serde(default)]
    pub topic: Option<String>,
    /// Knot spacing of the least-squares path fit to a plan's poses, m, in [0.01, 100]: the fit
    /// smooths features shorter than about this. Default: unset, which fits a clean log (its
    /// noise, estimated from its third differences, below 2 % of its pose spacing) with the
    /// penalised spline whose residual matches that noise, so that tight bends keep their
    /// curvature, and any other plan with knots every 0.25 m.
    #[serde(default)]
    pub fit_knot_spacing_m: Option<f64>,
    /// Knot spacing of the least-squares fit of arc length against time, s, in [0.01, 100]
    /// (default 0.5).
    #[serde(default = "default_knot_spacing_s")]
    pub fit_knot_spacing_s: f64,
    /// The friction-limited profile's margin: η ≤ 1 − margin on both wheels, in [0, 0.9]
    /// (default 0.1).
    #[serde(default = "default_eta_margin")]
    pub eta_margin: f64,
    /// The friction-limited profile's speed cap, m/s, in [1e-3, 50] (default: none, 50).
    #[serde(default)]
    pub max_speed_mps: Option<f64>,
    /// The friction-limited profile's yaw-rate cap |Ω| = V |κ|, rad/s, in [1e-3, 50] (default:
    /// none; `[drive] controller` sets it from `angular.z.max_velocity`).
    #[serde(default)]
    pub max_yaw_rate_radps: Option<f64>,
    /// The friction-limited profile's speeds multiplied by this factor (accelerations by its
    /// square), in [0.1, 3] (default 1): above 1, a check that the limit is real.
    #[serde(default = "default_profile_scale")]
    pub profile_scale: f64,
}

fn default_knot_spacing_s() -> f64 {
    0.5
}
fn default_eta_margin() -> f64 {
    0.1
}
fn default_profile_scale() -> f64 {
    1.0
}

fn default_degree() -> usize {
    3
}
fn default_speed() -> f64 {
    0.2
}
fn default_accel() -> f64 {
    0.25
}
fn default_yaw_rate() -> f64 {
    1.0
}
fn default_yaw_accel() -> f64 {
    2.0
}
/// The default sample period and engine step, s.
pub const DEFAULT_DT_S: f64 = 0.001;

fn default_dt() -> f64 {
    DEFAULT_DT_S
}

/// Most samples a motion may take: 10⁸, 27.8 h at dt = 1 ms. A run keeps at most
/// [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES) of them in memory, so the bound is on
/// time (about half an hour of engine stepping at the limit), not memory.
pub const MAX_SAMPLES: usize = 100_000_000;

/// Largest |coordinate| of a waypoint, m.
pub(super) const MAX_COORDINATE_M: f64 = 1.0e4;

/// Most waypoints a path may have: the global interpolation solves a dense system (curvo),
/// whose time grows with the cube of the count (measured: 500 points 1.6 s, 1000 points 5 s,
/// 2000 points 29 s for `cosim path`). A denser plan is thinned before it is given.
pub(super) const MAX_WAYPOINTS: usize = 1000;

/// Smallest distance between consecutive waypoints, m: finer features than this are below a
/// wheel's contact patch and make the curvature meaningless.
pub(super) const MIN_POINT_SPACING_M: f64 = 0.01;

/// Largest turn between consecutive chords of the waypoints, degrees.
pub(super) const MAX_CHORD_TURN_DEG: f64 = 150.0;

/// Largest spin in place, rad (100 turns).
const MAX_SPIN_ANGLE_RAD: f64 = 200.0 * std::f64::consts::PI;

/// Fastest cruise yaw rate of a spin, rad/s.
pub(super) const MAX_YAW_RATE_RADPS: f64 = 50.0;

/// Largest yaw acceleration of a spin, rad/s².
const MAX_YAW_ACCEL_RADPS2: f64 = 1000.0;

/// Largest acceleration limit of a path's profile, m/s².
const MAX_ACCEL_MPS2: f64 = 100.0;

/// The fastest cruise speed a scenario may ask for, and the top of the critical-speed search,
/// m/s.
pub const MAX_CRUISE_SPEED_MPS: f64 = 50.0;

impl TrajectorySpec {
    /// A `[trajectory]` section read from TOML `text` (a program that writes its own paths; a
    /// scenario file is read by [`Scenario::load`](crate::scenario::Scenario::load)). Errors
    /// name `source` and the field; the values are not yet checked (see [`Self::validate`]).
    pub fn parse(source: &std::path::Path, text: &str) -> crate::Result<TrajectorySpec> {
        crate::config::parse_toml(source, text)
    }

    /// The speed profile of a path of `length_m` driven at cruise speed `cruise_mps` with this
    /// spec's profile kind and bounds (the friction-limited kind's constant-cruise counterpart
    /// is the trapezoidal profile).
    pub fn path_profile(&self, length_m: f64, cruise_mps: f64) -> SpeedProfile {
        match self.profile {
            ProfileKind::Trapezoidal | ProfileKind::FrictionLimited => SpeedProfile::rest_to_rest(
                length_m,
                cruise_mps,
                self.accel_limit_mps2,
                self.jerk_limit_mps3.unwrap_or(f64::INFINITY),
            ),
            ProfileKind::PaperConstant => SpeedProfile::constant(length_m, cruise_mps),
        }
    }

    /// Checks the section against the bounds in the field docs; the error is (field, message)
    /// with the field relative to the section.
    pub fn validate(&self) -> Result<(), FieldError> {
        within("dt_s", self.dt_s, 1e-5, 0.05, "s")?;
        if let Some(a) = self.spin_angle_rad {
            if !self.points_m.is_empty() || self.file.is_some() {
                return Err(FieldError::new(
                    "spin_angle_rad",
                    "give one of points_m, file or spin_angle_rad",
                ));
            }
            if self.profile == ProfileKind::FrictionLimited {
                return Err(FieldError::new(
                    "profile",
                    "friction_limited times a path, not a spin in place",
                ));
            }
            within(
                "spin_angle_rad",
                a.abs(),
                1e-3,
                MAX_SPIN_ANGLE_RAD,
                "rad (magnitude)",
            )?;
            within(
                "cruise_yaw_rate_radps",
                self.cruise_yaw_rate_radps,
                1e-3,
                MAX_YAW_RATE_RADPS,
                "rad/s",
            )?;
            within(
                "yaw_accel_limit_radps2",
                self.yaw_accel_limit_radps2,
                1e-3,
                MAX_YAW_ACCEL_RADPS2,
                "rad/s^2",
            )?;
            return Ok(());
        }
        if let Some(spacing) = self.fit_knot_spacing_m {
            within("fit_knot_spacing_m", spacing, 0.01, 100.0, "m")?;
        }
        within(
            "fit_knot_spacing_s",
            self.fit_knot_spacing_s,
            0.01,
            100.0,
            "s",
        )?;
        within("eta_margin", self.eta_margin, 0.0, 0.9, "")?;
        within("profile_scale", self.profile_scale, 0.1, 3.0, "")?;
        if let Some(w) = self.max_yaw_rate_radps {
            within("max_yaw_rate_radps", w, 1e-3, 50.0, "rad/s")?;
        }
        if let Some(v) = self.max_speed_mps {
            within("max_speed_mps", v, 1e-3, MAX_CRUISE_SPEED_MPS, "m/s")?;
        }
        if self.file.is_some() && !self.points_m.is_empty() {
            return Err(FieldError::new(
                "file",
                "give either points_m or file, not both",
            ));
        }
        if self.topic.is_some() && self.file.is_none() {
            return Err(FieldError::new("topic", "a topic needs a bag: set file"));
        }
        if !(2..=5).contains(&self.degree) {
            return Err(FieldError::new(
                "degree",
                format!("must be 2..=5, got {}", self.degree),
            ));
        }
        if self.file.is_some() {
            return self.validate_speeds();
        }
        if self.points_m.len() > MAX_WAYPOINTS {
            return Err(FieldError::new(
                "points_m",
                format!(
                    "{} points, above the limit of {MAX_WAYPOINTS} (the interpolation's time grows with the cube of the count): thin the path",
                    self.points_m.len()
                ),
            ));
        }
        if self.points_m.len() < self.degree + 1 {
            return Err(FieldError::new(
                "points_m",
                format!(
                    "a degree-{} curve needs at least {} points, got {}",
                    self.degree,
                    self.degree + 1,
                    self.points_m.len()
                ),
            ));
        }
        self.validate_points()?;
        self.validate_speeds()
    }

    /// The cruise speed and the acceleration and jerk bounds of a path.
    fn validate_speeds(&self) -> Result<(), FieldError> {
        within(
            "cruise_speed_mps",
            self.cruise_speed_mps,
            1e-3,
            MAX_CRUISE_SPEED_MPS,
            "m/s",
        )?;
        within(
            "accel_limit_mps2",
            self.accel_limit_mps2,
            1e-3,
            MAX_ACCEL_MPS2,
            "m/s^2",
        )?;
        if let Some(j) = self.jerk_limit_mps3 {
            within("jerk_limit_mps3", j, 1e-2, 1e4, "m/s^3")?;
        }
        Ok(())
    }

    /// The waypoints: finite, within ±[`MAX_COORDINATE_M`], at least [`MIN_POINT_SPACING_M`]
    /// apart, chords turning by at most [`MAX_CHORD_TURN_DEG`].
    fn validate_points(&self) -> Result<(), FieldError> {
        let pts = &self.points_m;
        for (i, p) in pts.iter().enumerate() {
            let field = format!("points_m[{i}]");
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(FieldError::new(
                    field,
                    format!("non-finite coordinate {p:?}"),
                ));
            }
            if p.iter().any(|c| c.abs() > MAX_COORDINATE_M) {
                return Err(FieldError::new(
                    field,
                    format!(
                        "({}, {}) m is farther than {} m from the origin in x or y",
                        fmt_num(p[0]),
                        fmt_num(p[1]),
                        fmt_num(MAX_COORDINATE_M)
                    ),
                ));
            }
            if i > 0 {
                let q = pts[i - 1];
                let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                if d < MIN_POINT_SPACING_M {
                    return Err(FieldError::new(
                        field,
                        format!(
                            "is {} m from the previous point {q:?}; consecutive points must be at least {MIN_POINT_SPACING_M} m apart",
                            fmt_num_below(d, MIN_POINT_SPACING_M)
                        ),
                    ));
                }
            }
            if i > 1 {
                let (a, b) = (pts[i - 2], pts[i - 1]);
                let (u, v) = ([b[0] - a[0], b[1] - a[1]], [p[0] - b[0], p[1] - b[1]]);
                let turn = (u[0] * v[1] - u[1] * v[0])
                    .atan2(u[0] * v[0] + u[1] * v[1])
                    .abs()
                    .to_degrees();
                if turn > MAX_CHORD_TURN_DEG {
                    return Err(FieldError::new(
                        field,
                        format!(
                            "the path turns by {turn:.1} degrees at points_m[{}] (at most {MAX_CHORD_TURN_DEG}): a path that doubles back has a cusp where the heading flips",
                            i - 1
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_just_below_a_bound_does_not_print_as_the_bound() {
        assert_eq!(fmt_num(0.0099999), "0.01");
        assert_eq!(fmt_num_below(0.0099999, 0.01), "0.0099999");
        let tiny = 0.01 - 1e-17;
        let shown = fmt_num_below(tiny, 0.01);
        assert!(shown.parse::<f64>().unwrap() < 0.01, "{shown}");
        assert_eq!(fmt_num_below(9.99999e-4, 1e-3), "9.99999e-4");
    }

    #[test]
    fn a_value_that_already_reads_below_or_is_not_below_is_printed_as_fmt_num_does() {
        for (v, bound) in [
            (0.005, 0.01),
            (0.0, 0.01),
            (0.01, 0.01),
            (2.0, 0.01),
            (1e-5, 0.01),
        ] {
            assert_eq!(fmt_num_below(v, bound), fmt_num(v), "{v}");
        }
    }

    #[test]
    fn a_spacing_just_under_the_bound_is_reported_with_a_value_other_than_the_bound() {
        let spec = TrajectorySpec::parse(
            std::path::Path::new("test.toml"),
            "points_m = [[0.0, 0.0], [0.0099999, 0.0], [1.0, 0.0], [2.0, 0.0]]\n",
        )
        .unwrap();
        let e = spec.validate_points().unwrap_err();
        assert_eq!(e.field, "points_m[1]");
        assert!(
            e.message
                .starts_with("is 0.0099999 m from the previous point"),
            "{}",
            e.message
        );
    }
}
