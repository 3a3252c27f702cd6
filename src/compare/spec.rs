//! The `[slip]`, `[tolerances]` and `[expect]` sections of a scenario; the tolerances are one
//! table ([`TOLERANCES`]), which the struct, its validation and the gates are made from.

use serde::{Deserialize, Serialize};

use super::comparison::{Comparison, worst, worst_onset_error_s, worst_slip_iou};
use crate::error::FieldError;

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

/// How a tolerance of [`TOLERANCES`] is gated.
#[derive(Clone, Copy)]
pub(crate) enum Held {
    /// `metric <= limit`, the metric read from the comparison (`None`: not measurable in this
    /// run, no gate).
    AtMost(fn(&Comparison) -> Option<f64>),
    /// `metric >= limit`, likewise.
    AtLeast(fn(&Comparison) -> Option<f64>),
    /// With the path's default bounds (a default applies when it is not set): not by the
    /// table's walk.
    WithThePath,
}

/// One tolerance of `[tolerances]`: its field, the metric it gates, the largest value the
/// field takes, how it is gated, and its value in a section.
pub(crate) struct Tolerance {
    /// The field (`max_final_position_error_m`).
    pub(crate) field: &'static str,
    /// The gate's metric (`final_position_error_m`).
    pub(crate) metric: &'static str,
    /// The largest value the field takes.
    pub(crate) most: f64,
    /// How it is gated.
    pub(crate) held: Held,
    /// Its value in a section (`None`: not set).
    pub(crate) limit: fn(&Tolerances) -> Option<f64>,
}

/// The tolerances, one row each: the struct's field (its doc, with the bound appended) and the
/// row of [`TOLERANCES`] that [`Tolerances::validate`] and the gates walk. Adding a tolerance is
/// adding a row.
macro_rules! tolerances {
    ($($(#[doc = $doc:expr])* $field:ident: $metric:literal, at most $most:literal, $held:expr;)*) => {
        /// The gates of `cosim check`. A tolerance that is not set makes no gate (its metric is
        /// still in `summary.json`).
        #[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, Default)]
        #[serde(deny_unknown_fields)]
        pub struct Tolerances {
            $(
                $(#[doc = $doc])*
                #[doc = concat!("\n\nAt least 0, at most ", stringify!($most), ".")]
                pub $field: Option<f64>,
            )*
            /// Whether predicted and engine must agree on whether a wheel slips at all (default:
            /// yes, unless `[expect]` declares `engine_slip` or `predicted_slip`, which then gate
            /// instead).
            pub require_slip_agreement: Option<bool>,
        }

        /// Every tolerance of [`Tolerances`] but `require_slip_agreement`, in the gates' order.
        pub(crate) const TOLERANCES: &[Tolerance] = &[$(Tolerance {
            field: stringify!($field),
            metric: $metric,
            most: $most,
            held: $held,
            limit: |t| t.$field,
        },)*];
    };
}

tolerances! {
    /// Engine vs reference position of the axle midpoint at the end, m.
    max_final_position_error_m: "final_position_error_m", at most 1e4,
        Held::AtMost(|c| Some(c.final_position_error_m));
    /// Engine vs reference position, worst over the run, m.
    max_path_divergence_m: "max_path_divergence_m", at most 1e4,
        Held::AtMost(|c| Some(c.max_path_divergence_m));
    /// Engine vs reference heading, worst over the run, rad.
    max_heading_divergence_rad: "max_heading_divergence_rad", at most 1e3,
        Held::AtMost(|c| Some(c.max_heading_divergence_rad));
    /// Engine vs analytic static loads after settling, relative.
    max_static_load_error_rel: "static_load_error_rel", at most 10.0,
        Held::AtMost(|c| Some(c.static_load_error_rel));
    /// Engine vs analytic normal loads over the run, RMS, N.
    max_normal_load_rms_n: "normal_load_rms_n", at most 1e5,
        Held::AtMost(|c| Some(worst(&c.normal_load_rms_n)));
    /// Engine contact μ vs the scenario's μ, absolute.
    max_contact_mu_error: "contact_mu_error", at most 10.0,
        Held::AtMost(|c| Some(c.contact_mu_error));
    /// RMS of the PI's torque (the model residual), N m (`feedforward_pi`; with `velocity` the
    /// motors' torque minus the feed-forward; refused with `open_loop`, where it is zero).
    max_torque_residual_rms_nm: "torque_residual_rms_nm", at most 1e4,
        Held::AtMost(|c| Some(worst(&c.torque_residual_rms_nm)));
    /// RMS over the run of engine η minus predicted η, worst wheel (each η capped at 2).
    max_eta_rms_difference: "eta_rms_difference", at most 2.0,
        Held::AtMost(|c| Some(worst(&c.eta_rms_difference)));
    /// |first engine slip onset − first predicted onset|, s, worst wheel where both slip.
    max_slip_onset_error_s: "slip_onset_error_s", at most 1e5,
        Held::AtMost(|c| worst_onset_error_s(&c.slip));
    /// Intersection over union of predicted and engine slip time, worst wheel where either has
    /// slip.
    min_slip_iou: "slip_iou", at most 1.0,
        Held::AtLeast(|c| worst_slip_iou(&c.slip));
    /// The engine contacts' creep below the slip threshold (outside the slip intervals) as a
    /// fraction of the distance the wheel rolled, worst wheel (default
    /// [`DEFAULT_MAX_CREEP_FRACTION`](super::DEFAULT_MAX_CREEP_FRACTION), gated unless the
    /// scenario declares engine slip or leaving the path).
    max_creep_fraction: "creep_fraction", at most 1.0, Held::WithThePath;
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

    /// Checks the section against [`TOLERANCES`]: each set value finite and at least 0, and at
    /// most its row's bound (an upper tolerance above it is a gate that cannot fail; the lower
    /// one, `min_slip_iou`, one that cannot hold, checked last); the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        let set = || {
            TOLERANCES
                .iter()
                .filter_map(|row| Some((row, (row.limit)(self)?)))
        };
        let lower = |row: &Tolerance| matches!(row.held, Held::AtLeast(_));
        for (row, v) in set() {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FieldError::new(
                    row.field,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
            if v > row.most && !lower(row) {
                return Err(FieldError::new(
                    row.field,
                    format!(
                        "must be at most {} (a larger one is a gate that cannot fail), got {}",
                        crate::units::fmt_num(row.most),
                        crate::units::fmt_num(v)
                    ),
                ));
            }
        }
        if let Some((row, v)) = set().find(|(row, v)| lower(row) && *v > row.most) {
            return Err(FieldError::new(
                row.field,
                format!("must be <= {}, got {v}", row.most),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The section with only `field` set to `v`, read as a scenario's would be.
    fn with(field: &str, v: f64) -> Tolerances {
        serde_json::from_value(serde_json::json!({ field: v })).expect("a tolerance field")
    }

    #[test]
    fn every_row_of_the_table_is_a_field_its_validation_bounds() {
        for row in TOLERANCES {
            let t = with(row.field, row.most);
            assert_eq!((row.limit)(&t), Some(row.most), "{}", row.field);
            assert_eq!(t.validate(), Ok(()), "{}", row.field);
            for bad in [2.0 * row.most, -1.0] {
                let e = with(row.field, bad).validate().unwrap_err();
                assert_eq!(e.field, row.field, "{bad}");
            }
        }
    }
}
