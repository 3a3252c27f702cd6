//! What the comparison measured: per wheel, at the marked points, over the run, and the gates
//! it was held to ([`Gate`], made by `gates.rs`).

use serde::Serialize;

use super::creep::Creep;
use super::verdict::PathVerdict;
use crate::engine::EngineStop;
use crate::series::Interval;
use crate::trajectory::PathFeature;

/// Predicted vs engine slip for one wheel.
#[derive(Debug, Clone, Default, Serialize)]
pub struct SlipComparison {
    /// `left` or `right`.
    pub wheel: &'static str,
    /// Predicted (η > 1) intervals.
    pub predicted: Vec<Interval>,
    /// Engine (slip speed above threshold) intervals.
    pub engine: Vec<Interval>,
    /// Intersection over union of the slip time (`None` when neither slips).
    pub iou: Option<f64>,
    /// First engine onset minus first predicted onset, s (`None` unless both slip).
    pub onset_error_s: Option<f64>,
    /// Predicted intervals that no engine interval overlaps.
    pub missed: usize,
    /// Engine intervals that no predicted interval overlaps.
    pub false_alarms: usize,
    /// Largest engine slip speed, m/s.
    pub max_slip_speed_mps: f64,
    /// Largest |slip ratio| in the engine.
    pub max_abs_slip_ratio: f64,
    /// The contact point's drift outside the engine slip intervals.
    pub creep: Creep,
}

/// One marked point of the path, with both sides' view of it.
#[derive(Debug, Clone, Serialize)]
pub struct FeatureRow {
    /// The feature.
    #[serde(flatten)]
    pub feature: PathFeature,
    /// max(η1, η2) predicted there.
    pub predicted_eta: f64,
    /// max(η1, η2) of the engine's contacts there.
    pub engine_eta: f64,
    /// max engine slip speed of the two wheels there, m/s.
    pub engine_slip_speed_mps: f64,
    /// Predicted τ2 − τ1 there, N m.
    pub torque_difference_nm: f64,
}

/// Which of the two verdicts a gate belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Question {
    /// Does the robot hold the path: declared or undeclared slip, leaving the path, the default
    /// off-path and creep bounds.
    Path,
    /// Do model and engine agree: the set tolerances, the slip agreement and timing.
    #[default]
    Agreement,
}

impl Question {
    /// `path` or `agreement`.
    pub fn word(self) -> &'static str {
        match self {
            Question::Path => "path",
            Question::Agreement => "agreement",
        }
    }
}

/// One gate of a check.
#[derive(Debug, Clone, Serialize)]
pub struct Gate {
    /// The verdict it belongs to.
    pub question: Question,
    /// Metric name.
    pub metric: String,
    /// The measured value (for boolean gates 1 = true, 0 = false).
    pub value: f64,
    /// The limit it is held to, in words (`<= 0.05`, `== true`).
    pub limit: String,
    /// Whether it holds.
    pub pass: bool,
}

impl Gate {
    /// What a failed gate says, the same in JUnit and in `check --summary-md`:
    /// `metric = value not limit`.
    pub fn failure_words(&self) -> String {
        format!("{} = {} not {}", self.metric, self.value, self.limit)
    }
}

/// Everything the comparison measured.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Comparison {
    /// The path's verdict.
    pub path: PathVerdict,
    /// Every agreement gate holds (model and engine agree).
    pub agree: bool,
    /// Per wheel.
    pub slip: [SlipComparison; 2],
    /// Whether the model predicts slip anywhere.
    pub predicted_slip: bool,
    /// Whether the engine's wheels slip anywhere.
    pub engine_slip: bool,
    /// Engine vs reference axle-midpoint position at the end, m.
    pub final_position_error_m: f64,
    /// Worst over the run, m.
    pub max_path_divergence_m: f64,
    /// Worst |heading difference|, rad.
    pub max_heading_divergence_rad: f64,
    /// Engine vs reference heading at the end, rad.
    pub final_heading_error_rad: f64,
    /// Engine vs analytic static loads, worst relative error.
    pub static_load_error_rel: f64,
    /// Engine vs analytic normal loads over the run: RMS for left, right, caster, N.
    pub normal_load_rms_n: [f64; 3],
    /// |engine contact μ − μ|, worst of the two wheels.
    pub contact_mu_error: f64,
    /// RMS of the PI torque per wheel, N m (0 in open loop).
    pub torque_residual_rms_nm: [f64; 2],
    /// RMS of the engine's applied minus the feed-forward torque per wheel, N m.
    pub applied_vs_feedforward_rms_nm: [f64; 2],
    /// RMS of engine minus predicted friction utilisation per wheel (η clipped at 2).
    pub eta_rms_difference: [f64; 2],
    /// First time the model's demand exceeds what both wheels can carry (max η > 1: the robot
    /// slides as a whole), s.
    pub predicted_friction_limit_at_s: Option<f64>,
    /// First step at which both of the engine's wheel contacts are at the friction limit
    /// together (η ≥ [`ENGINE_AT_LIMIT_ETA`]: the robot slides as a whole), s. Unlike the slip
    /// intervals this needs no slip-speed threshold.
    pub engine_friction_limit_at_s: Option<f64>,
    /// Why and when the engine run stopped before the reference ended.
    pub engine_stop: Option<EngineStop>,
    /// The engine's slide, from its first slip onset (`None`: its wheels do not slip).
    pub engine_slide: Option<EngineSlide>,
    /// Marked points.
    pub features: Vec<FeatureRow>,
    /// The gates.
    pub gates: Vec<Gate>,
    /// All gates hold.
    pub pass: bool,
}

impl Comparison {
    /// When the engine run was stopped for leaving the path (`engine.abort_divergence_m`), s.
    pub fn engine_stopped_off_path_at_s(&self) -> Option<f64> {
        match self.engine_stop {
            Some(EngineStop::LeftPath { t_s, .. }) => Some(t_s),
            _ => None,
        }
    }

    /// When the engine's robot left the path: first farther from the reference than the track
    /// 2l, or stopped at `engine.abort_divergence_m`, whichever came first
    /// (`path.engine_left_path_at`), s.
    pub fn engine_left_path_at_s(&self) -> Option<f64> {
        self.path.engine_left_path_at.map(|p| p.t_s)
    }

    /// Every gate about the path's verdict holds.
    pub fn path_pass(&self) -> bool {
        self.gates
            .iter()
            .all(|g| g.question != Question::Path || g.pass)
    }

    /// The first engine slip onset over both wheels, s (`None`: the engine's wheels do not
    /// slip).
    pub fn first_engine_slip_s(&self) -> Option<f64> {
        super::verdict::first_onset([&self.slip[0].engine, &self.slip[1].engine]).map(|(_, t)| t)
    }

    /// The agreement's verdict in words: `model and engine AGREE (n gates hold)`,
    /// `DISAGREE (metric, metric)`, or, with no agreement gate, each side's slip.
    pub fn agreement_words(&self) -> String {
        let of: Vec<&Gate> = self
            .gates
            .iter()
            .filter(|g| g.question == Question::Agreement)
            .collect();
        let failed: Vec<&str> = of
            .iter()
            .filter(|g| !g.pass)
            .map(|g| g.metric.as_str())
            .collect();
        let yes_no = |b: bool| if b { "slip" } else { "no slip" };
        if of.is_empty() {
            format!(
                "model and engine: no agreement gate set (predicted {}, engine {})",
                yes_no(self.predicted_slip),
                yes_no(self.engine_slip)
            )
        } else if failed.is_empty() {
            format!(
                "model and engine AGREE ({} gate{} hold{})",
                of.len(),
                if of.len() == 1 { "" } else { "s" },
                if of.len() == 1 { "s" } else { "" }
            )
        } else {
            format!("model and engine DISAGREE ({})", failed.join(", "))
        }
    }
}

/// The bound on the engine contacts' creep below the slip threshold, as a fraction of the
/// distance the wheel rolled, gated when `tolerances.max_creep_fraction` is not set: 0.25 %.
/// The shipped scenarios creep 0.0003–0.011 % (cosim's 200 Hz contact, the wheels grown by half
/// their sinkage); a Kobuki-like robot on rapier's 60 Hz contact creeps 0.1 % (0.4 % with balls
/// of the URDF's radius, 3.3 mm/s, 2 cm off a 5.5 m path).
pub const DEFAULT_MAX_CREEP_FRACTION: f64 = 0.0025;

/// What the engine's robot did once its wheels slipped: from the first engine slip onset to the
/// last step a wheel's contact slid faster than the slip threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineSlide {
    /// The first engine slip onset, s.
    pub from_s: f64,
    /// The last step a wheel slid, s.
    pub to_s: f64,
    /// `to_s − from_s`, s.
    pub duration_s: f64,
    /// Whether both wheels grip again before the engine run ends (`false`: still sliding at its
    /// end).
    pub grips_again: bool,
    /// Where the robot was when the wheels gripped again (or at the run's end), m.
    pub grip_position_m: [f64; 2],
    /// The largest contact-point slip speed of either wheel, m/s.
    pub max_slip_speed_mps: f64,
    /// Where the robot ends against the reference's end: distance, m, and heading, rad.
    pub final_position_error_m: f64,
    /// ... and heading error (engine − reference), rad.
    pub final_heading_error_rad: f64,
}

impl EngineSlide {
    /// `the slide lasts 0.950 s (from t = 2.027 s), the wheels grip again at (2.61, 0.49) m;
    /// slip speed up to 3.21 m/s; the robot ends 1.33 m and 0.81 rad off the path's end`.
    pub fn words(&self) -> String {
        let grip = if self.grips_again {
            format!(
                "the wheels grip again at t = {:.3} s at ({:.2}, {:.2}) m",
                self.to_s, self.grip_position_m[0], self.grip_position_m[1]
            )
        } else {
            "the wheels still slide at the run's end".to_string()
        };
        format!(
            "the slide lasts {:.3} s (from t = {:.3} s), {grip}; slip speed up to {:.2} m/s; the robot ends {:.3} m and {:.3} rad off the path's end",
            self.duration_s,
            self.from_s,
            self.max_slip_speed_mps,
            self.final_position_error_m,
            self.final_heading_error_rad
        )
    }
}

/// The worst of per-wheel (or per-contact) values, 0 for none.
pub(super) fn worst(values: &[f64]) -> f64 {
    values.iter().copied().fold(0.0, f64::max)
}

/// The worst |engine − predicted onset| over the wheels where both slip, s.
pub(super) fn worst_onset_error_s(slip: &[SlipComparison]) -> Option<f64> {
    slip.iter()
        .filter_map(|s| s.onset_error_s)
        .map(f64::abs)
        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))))
}

/// The worst intersection over union of the wheels' slip time, over the wheels where either side
/// slips (`None`: neither side slips on either wheel).
pub(super) fn worst_slip_iou(slip: &[SlipComparison]) -> Option<f64> {
    let worst = slip
        .iter()
        .filter_map(|s| s.iou)
        .fold(f64::INFINITY, f64::min);
    worst.is_finite().then_some(worst)
}
