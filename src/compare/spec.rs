//! The `[slip]`, `[tolerances]` and `[expect]` sections of a scenario.

use crate::error::FieldError;
use serde::{Deserialize, Serialize};

/// Highest slip-speed floor, m/s.
const MAX_SLIP_SPEED_FLOOR_MPS: f64 = 1.0;
/// Highest slip-speed fraction of the reference speed.
const MAX_SLIP_FRACTION: f64 = 0.5;
/// Longest slip run that may be ignored, s.
const MAX_SLIP_MIN_DURATION_S: f64 = 10.0;

/// When the engine's wheel counts as slipping.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlipThresholds {
    /// Absolute floor on the contact-point slip speed, m/s (default 0.005; in [0, 1]: a
    /// higher floor switches slip detection off).
    #[serde(default = "d_floor")]
    pub speed_floor_mps: f64,
    /// Slip speed above this fraction of the reference speed counts too (default 0.02; in
    /// [0, 0.5]).
    #[serde(default = "d_frac")]
    pub fraction_of_speed: f64,
    /// Shorter slip runs are ignored, s (default 0.02; in [0, 10]).
    #[serde(default = "d_min")]
    pub min_duration_s: f64,
}
fn d_floor() -> f64 {
    0.005
}
fn d_frac() -> f64 {
    0.02
}
fn d_min() -> f64 {
    0.02
}
impl Default for SlipThresholds {
    fn default() -> Self {
        SlipThresholds {
            speed_floor_mps: d_floor(),
            fraction_of_speed: d_frac(),
            min_duration_s: d_min(),
        }
    }
}
impl SlipThresholds {
    /// Checks the section; the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        for (n, v, hi) in [
            (
                "speed_floor_mps",
                self.speed_floor_mps,
                MAX_SLIP_SPEED_FLOOR_MPS,
            ),
            (
                "fraction_of_speed",
                self.fraction_of_speed,
                MAX_SLIP_FRACTION,
            ),
            (
                "min_duration_s",
                self.min_duration_s,
                MAX_SLIP_MIN_DURATION_S,
            ),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FieldError::new(
                    n,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
            if v > hi {
                return Err(FieldError::new(
                    n,
                    format!(
                        "must be at most {} (a larger one switches slip detection off), got {}",
                        crate::units::fmt_num(hi),
                        crate::units::fmt_num(v)
                    ),
                ));
            }
        }
        if self.speed_floor_mps == 0.0 && self.fraction_of_speed == 0.0 {
            return Err(FieldError::new(
                "speed_floor_mps",
                "a zero floor and a zero fraction would call every step slip",
            ));
        }
        Ok(())
    }

    /// The same rule for the model's predicted slide ([`crate::dynamics::SlipRule`]), for an
    /// engine drive whose wheel-speed controller has the proportional gain
    /// `wheel_speed_gain_nms_per_rad` (`None`: torque drive).
    pub fn rule(&self, wheel_speed_gain_nms_per_rad: Option<f64>) -> crate::dynamics::SlipRule {
        crate::dynamics::SlipRule {
            speed_floor_mps: self.speed_floor_mps,
            fraction_of_speed: self.fraction_of_speed,
            min_duration_s: self.min_duration_s,
            wheel_speed_gain_nms_per_rad,
        }
    }

    /// The slip-speed threshold at reference speed `v_ref_mps`, m/s.
    pub fn threshold_mps(&self, v_ref_mps: f64) -> f64 {
        self.speed_floor_mps
            .max(self.fraction_of_speed * v_ref_mps.abs())
    }
}

/// The gates of `cosim check`. A tolerance that is not set makes no gate (its metric is still in
/// `summary.json`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Engine vs reference position of the axle midpoint at the end, m (in [0, 10000]).
    pub max_final_position_error_m: Option<f64>,
    /// Engine vs reference position, worst over the run, m (in [0, 10000]).
    pub max_path_divergence_m: Option<f64>,
    /// Engine vs reference heading, worst over the run, rad (in [0, 1000]).
    pub max_heading_divergence_rad: Option<f64>,
    /// Engine vs analytic static loads after settling, relative (in [0, 10]).
    pub max_static_load_error_rel: Option<f64>,
    /// Engine vs analytic normal loads over the run, RMS, N (in [0, 100000]).
    pub max_normal_load_rms_n: Option<f64>,
    /// Engine contact μ vs the scenario's μ, absolute (in [0, 10]).
    pub max_contact_mu_error: Option<f64>,
    /// RMS of the PI's torque (the model residual), N m (`feedforward_pi`; with `velocity` the
    /// motors' torque minus the feed-forward; refused with `open_loop`, where it is zero; in
    /// [0, 10000]).
    pub max_torque_residual_rms_nm: Option<f64>,
    /// RMS over the run of engine η minus predicted η, worst wheel (each η capped at 2; in
    /// [0, 2]).
    pub max_eta_rms_difference: Option<f64>,
    /// Intersection over union of predicted and engine slip time, when either has slip (in
    /// [0, 1]).
    pub min_slip_iou: Option<f64>,
    /// |first engine slip onset − first predicted onset|, s (in [0, 100000]).
    pub max_slip_onset_error_s: Option<f64>,
    /// The engine contacts' creep below the slip threshold (outside the slip intervals) as a
    /// fraction of the distance the wheel rolled, worst wheel (default
    /// [`DEFAULT_MAX_CREEP_FRACTION`](super::DEFAULT_MAX_CREEP_FRACTION), gated unless the
    /// scenario declares engine slip or leaving the path; in [0, 1]).
    pub max_creep_fraction: Option<f64>,
    /// Whether predicted and engine must agree on whether a wheel slips at all (default: yes,
    /// unless `[expect]` declares `engine_slip` or `predicted_slip`, which then gate instead).
    pub require_slip_agreement: Option<bool>,
}

impl Tolerances {
    /// Refuses a gate that cannot fail under the drive mode `drive`: the torque residual (the
    /// PI's share, or the motors' torque minus the feed-forward) is zero by construction in
    /// `open_loop`.
    pub fn validate_for(&self, drive: crate::engine::DriveMode) -> Result<(), FieldError> {
        if self.max_torque_residual_rms_nm.is_some() && drive == crate::engine::DriveMode::OpenLoop
        {
            return Err(FieldError::new(
                "max_torque_residual_rms_nm",
                "gates the torque residual, which is zero by construction with `engine.drive = \"open_loop\"` (the default): the gate could never fail; remove it or drive with `feedforward_pi` or `velocity`",
            ));
        }
        Ok(())
    }

    /// Checks the section; the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        // Each with the upper bound its doc states (a larger one is a gate that cannot fail).
        let all = [
            (
                "max_final_position_error_m",
                self.max_final_position_error_m,
                1e4,
            ),
            ("max_path_divergence_m", self.max_path_divergence_m, 1e4),
            (
                "max_heading_divergence_rad",
                self.max_heading_divergence_rad,
                1e3,
            ),
            (
                "max_static_load_error_rel",
                self.max_static_load_error_rel,
                10.0,
            ),
            ("max_normal_load_rms_n", self.max_normal_load_rms_n, 1e5),
            ("max_contact_mu_error", self.max_contact_mu_error, 10.0),
            (
                "max_torque_residual_rms_nm",
                self.max_torque_residual_rms_nm,
                1e4,
            ),
            ("max_eta_rms_difference", self.max_eta_rms_difference, 2.0),
            ("min_slip_iou", self.min_slip_iou, 1.0),
            ("max_slip_onset_error_s", self.max_slip_onset_error_s, 1e5),
            ("max_creep_fraction", self.max_creep_fraction, 1.0),
        ];
        for (n, v, hi) in all {
            if let Some(v) = v
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(FieldError::new(
                    n,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
            if let Some(v) = v
                && v > hi
                && n != "min_slip_iou"
            {
                return Err(FieldError::new(
                    n,
                    format!(
                        "must be at most {} (a larger one is a gate that cannot fail), got {}",
                        crate::units::fmt_num(hi),
                        crate::units::fmt_num(v)
                    ),
                ));
            }
        }
        if let Some(v) = self.min_slip_iou
            && v > 1.0
        {
            return Err(FieldError::new(
                "min_slip_iou",
                format!("must be <= 1, got {v}"),
            ));
        }
        Ok(())
    }
}

/// What the scenario declares will happen. Unset means "not declared".
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Expectations {
    /// The engine's wheels slip (true) or do not (false).
    pub engine_slip: Option<bool>,
    /// The analytic model predicts slip (true) or does not (false).
    pub predicted_slip: Option<bool>,
    /// The engine run is stopped by `engine.abort_divergence_m` (default: it must not be).
    pub engine_leaves_path: Option<bool>,
    /// The first engine slip starts inside this time window `[from, to]`, s (0 ≤ from ≤ to).
    #[serde(default, deserialize_with = "crate::config::exact_opt")]
    pub engine_slip_onset_window_s: Option<[f64; 2]>,
    /// Slip (and tipping) is reported, not gated: set by `--allow-slip`, never by the file.
    #[serde(skip)]
    pub slip_allowed: bool,
}
