//! The `[trajectory]` section of a scenario.

use serde::{Deserialize, Serialize};

use super::profile::SpeedProfile;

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

/// The reference motion of a scenario.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Waypoints (x, y) in the world, m. The interpolating curve passes through each.
    #[serde(default)]
    pub points_m: Vec<[f64; 2]>,
    /// Instead of a path: spin in place by this angle, rad (sign = direction).
    #[serde(default)]
    pub spin_angle_rad: Option<f64>,
    /// NURBS degree, 2..=5 (default 3).
    #[serde(default = "default_degree")]
    pub degree: usize,
    /// Cruise speed V along the path, m/s (the paper: 0.2).
    #[serde(default = "default_speed")]
    pub cruise_speed_mps: f64,
    /// Bound on |V̇|, m/s² (default 0.25).
    #[serde(default = "default_accel")]
    pub accel_limit_mps2: f64,
    /// Bound on |dV̇/dt| (S-curve ramps), m/s³ (default: none, acceleration steps).
    #[serde(default)]
    pub jerk_limit_mps3: Option<f64>,
    /// Cruise yaw rate of a spin, rad/s (default 1).
    #[serde(default = "default_yaw_rate")]
    pub cruise_yaw_rate_radps: f64,
    /// Bound on |Ω̇| of a spin, rad/s² (default 2).
    #[serde(default = "default_yaw_accel")]
    pub yaw_accel_limit_radps2: f64,
    /// Speed profile (default `trapezoidal`).
    #[serde(default)]
    pub profile: ProfileKind,
    /// Ω convention (default `kinematic`; `paper` for Eq. 9 as printed).
    #[serde(default)]
    pub omega: OmegaConvention,
    /// Sample period of the reference, which is also the engine's step, s (default 0.001).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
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
fn default_dt() -> f64 {
    0.001
}

fn positive(field: &str, v: f64) -> Result<(), (String, String)> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((
            field.into(),
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

impl TrajectorySpec {
    /// The speed profile of a path of `length_m` driven at cruise speed `cruise_mps` with this
    /// spec's profile kind and bounds.
    pub fn path_profile(&self, length_m: f64, cruise_mps: f64) -> SpeedProfile {
        match self.profile {
            ProfileKind::Trapezoidal => SpeedProfile::rest_to_rest(
                length_m,
                cruise_mps,
                self.accel_limit_mps2,
                self.jerk_limit_mps3.unwrap_or(f64::INFINITY),
            ),
            ProfileKind::PaperConstant => SpeedProfile::constant(length_m, cruise_mps),
        }
    }

    /// Checks the section; the error is (field, message) with the field relative to the section.
    pub fn validate(&self) -> Result<(), (String, String)> {
        positive("dt_s", self.dt_s)?;
        if self.dt_s > 0.05 {
            return Err((
                "dt_s".into(),
                format!("must be <= 0.05 s, got {}", self.dt_s),
            ));
        }
        if let Some(a) = self.spin_angle_rad {
            if !self.points_m.is_empty() {
                return Err((
                    "spin_angle_rad".into(),
                    "give either points_m or spin_angle_rad, not both".into(),
                ));
            }
            if !(a.is_finite() && a != 0.0) {
                return Err((
                    "spin_angle_rad".into(),
                    format!("must be finite and non-zero, got {a}"),
                ));
            }
            positive("cruise_yaw_rate_radps", self.cruise_yaw_rate_radps)?;
            positive("yaw_accel_limit_radps2", self.yaw_accel_limit_radps2)?;
            return Ok(());
        }
        if !(2..=5).contains(&self.degree) {
            return Err((
                "degree".into(),
                format!("must be 2..=5, got {}", self.degree),
            ));
        }
        if self.points_m.len() < self.degree + 1 {
            return Err((
                "points_m".into(),
                format!(
                    "a degree-{} curve needs at least {} points, got {}",
                    self.degree,
                    self.degree + 1,
                    self.points_m.len()
                ),
            ));
        }
        for (i, p) in self.points_m.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err((
                    format!("points_m[{i}]"),
                    format!("non-finite coordinate {p:?}"),
                ));
            }
            if i > 0 {
                let q = self.points_m[i - 1];
                if (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-6 {
                    return Err((
                        format!("points_m[{i}]"),
                        format!(
                            "repeats the previous point {q:?} (consecutive points must be > 1 um apart)"
                        ),
                    ));
                }
            }
        }
        positive("cruise_speed_mps", self.cruise_speed_mps)?;
        positive("accel_limit_mps2", self.accel_limit_mps2)?;
        if let Some(j) = self.jerk_limit_mps3 {
            positive("jerk_limit_mps3", j)?;
        }
        Ok(())
    }
}
