//! The comparison metrics and the check's gates.

use serde::Serialize;

use super::spec::{Expectations, SlipThresholds, Tolerances};
use crate::dynamics::Prediction;
use crate::engine::{EngineRun, EngineStep};
use crate::series::{Interval, intervals, overlap_s, rms, total_s};
use crate::trajectory::{PathFeature, Sample};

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

/// One gate of a check.
#[derive(Debug, Clone, Serialize)]
pub struct Gate {
    /// Metric name.
    pub metric: String,
    /// The measured value (for boolean gates 1 = true, 0 = false).
    pub value: f64,
    /// The limit it is held to, in words (`<= 0.05`, `== true`).
    pub limit: String,
    /// Whether it holds.
    pub pass: bool,
}

/// Everything the comparison measured.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Comparison {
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
    /// When the engine run was stopped for leaving the path, s.
    pub engine_stopped_at_s: Option<f64>,
    /// Marked points.
    pub features: Vec<FeatureRow>,
    /// The gates.
    pub gates: Vec<Gate>,
    /// All gates hold.
    pub pass: bool,
}

/// An engine contact at or above this utilisation is at its friction limit (rapier's sliding
/// friction reads μN to 1e-4).
pub const ENGINE_AT_LIMIT_ETA: f64 = 0.999;

fn slip_for(
    w: usize,
    reference: &[Sample],
    prediction: &Prediction,
    steps: &[EngineStep],
    thresholds: &SlipThresholds,
) -> SlipComparison {
    let t: Vec<f64> = steps.iter().map(|s| s.t_s).collect();
    let mask: Vec<bool> = steps
        .iter()
        .zip(reference)
        .map(|(s, r)| s.slip_speed_mps[w] > thresholds.threshold_mps(r.v_mps))
        .collect();
    let engine = intervals(&t, &mask, thresholds.min_duration_s);
    let predicted = prediction.slip_intervals[w].clone();
    let ov = overlap_s(&predicted, &engine);
    let union = total_s(&predicted) + total_s(&engine) - ov;
    let touches = |a: &Interval, list: &[Interval]| {
        list.iter()
            .any(|b| a.start_s <= b.end_s && b.start_s <= a.end_s)
    };
    SlipComparison {
        wheel: crate::model::WHEEL_NAMES[w],
        iou: (!predicted.is_empty() || !engine.is_empty())
            .then(|| if union > 0.0 { ov / union } else { 1.0 }),
        onset_error_s: match (predicted.first(), engine.first()) {
            (Some(p), Some(e)) => Some(e.start_s - p.start_s),
            _ => None,
        },
        missed: predicted.iter().filter(|p| !touches(p, &engine)).count(),
        false_alarms: engine.iter().filter(|e| !touches(e, &predicted)).count(),
        max_slip_speed_mps: steps
            .iter()
            .map(|s| s.slip_speed_mps[w])
            .fold(0.0, f64::max),
        max_abs_slip_ratio: steps
            .iter()
            .map(|s| s.slip_ratio[w].abs())
            .fold(0.0, f64::max),
        predicted,
        engine,
    }
}

/// Inputs of [`compare`].
pub struct CompareInputs<'a> {
    /// Reference samples.
    pub reference: &'a [Sample],
    /// Analytic prediction (one per sample).
    pub prediction: &'a Prediction,
    /// Engine run (one step per sample).
    pub engine: &'a EngineRun,
    /// The path's marked points.
    pub features: &'a [PathFeature],
    /// Analytic static loads, N.
    pub static_loads_n: [f64; 3],
    /// μ both sides were meant to use.
    pub mu: f64,
    /// Slip thresholds.
    pub thresholds: &'a SlipThresholds,
    /// Gates.
    pub tolerances: &'a Tolerances,
    /// Declared slip.
    pub expect: &'a Expectations,
}

/// Compares the two sides and applies the gates.
pub fn compare(i: &CompareInputs<'_>) -> Comparison {
    let steps = &i.engine.steps;
    let n = steps
        .len()
        .min(i.reference.len())
        .min(i.prediction.samples.len());
    let (reference, steps, dyns) = (&i.reference[..n], &steps[..n], &i.prediction.samples[..n]);
    let slip = [0, 1].map(|w| slip_for(w, reference, i.prediction, steps, i.thresholds));
    let pos_err: Vec<f64> = steps
        .iter()
        .zip(reference)
        .map(|(s, r)| (s.position_m[0] - r.x_m).hypot(s.position_m[1] - r.y_m))
        .collect();
    let head_err: Vec<f64> = steps
        .iter()
        .zip(reference)
        .map(|(s, r)| s.theta_rad - r.theta_rad)
        .collect();
    let c = &i.engine.consistency;
    let static_load_error_rel = (0..3)
        .map(|k| ((c.static_normal_n[k] - i.static_loads_n[k]) / i.static_loads_n[k]).abs())
        .fold(0.0, f64::max);
    let normal_load_rms_n = [0, 1, 2].map(|k| {
        rms(steps
            .iter()
            .zip(dyns)
            .map(|(s, d)| s.normal_n[k] - d.normal_n[k]))
    });
    let features = i
        .features
        .iter()
        .map(|f| {
            let k = reference
                .partition_point(|r| r.t_s < f.t_s)
                .min(n.saturating_sub(1));
            FeatureRow {
                feature: f.clone(),
                predicted_eta: dyns[k].eta[0].max(dyns[k].eta[1]),
                engine_eta: steps[k].eta[0].max(steps[k].eta[1]),
                engine_slip_speed_mps: steps[k].slip_speed_mps[0].max(steps[k].slip_speed_mps[1]),
                torque_difference_nm: dyns[k].tau_nm[1] - dyns[k].tau_nm[0],
            }
        })
        .collect();
    let predicted_slip = slip.iter().any(|s| !s.predicted.is_empty());
    let engine_slip = slip.iter().any(|s| !s.engine.is_empty());
    let mut cmp = Comparison {
        predicted_slip,
        engine_slip,
        final_position_error_m: pos_err.last().copied().unwrap_or(0.0),
        max_path_divergence_m: pos_err.iter().copied().fold(0.0, f64::max),
        max_heading_divergence_rad: head_err.iter().map(|e| e.abs()).fold(0.0, f64::max),
        final_heading_error_rad: head_err.last().copied().unwrap_or(0.0),
        static_load_error_rel,
        normal_load_rms_n,
        contact_mu_error: c
            .contact_mu
            .iter()
            .map(|m| (m - i.mu).abs())
            .fold(0.0, f64::max),
        torque_residual_rms_nm: [0, 1].map(|w| rms(steps.iter().map(|s| s.tau_pi_nm[w]))),
        eta_rms_difference: [0, 1].map(|w| {
            rms(steps
                .iter()
                .zip(dyns)
                .map(|(s, d)| s.eta[w].min(2.0) - d.eta[w].min(2.0)))
        }),
        applied_vs_feedforward_rms_nm: [0, 1].map(|w| {
            rms(steps
                .iter()
                .zip(dyns)
                .map(|(s, d)| s.tau_applied_nm[w] - d.tau_nm[w]))
        }),
        predicted_friction_limit_at_s: dyns
            .iter()
            .find(|d| d.eta[0].max(d.eta[1]) > 1.0)
            .map(|d| d.t_s),
        engine_friction_limit_at_s: steps
            .iter()
            .find(|s| s.eta[0].min(s.eta[1]) >= ENGINE_AT_LIMIT_ETA)
            .map(|s| s.t_s),
        engine_stopped_at_s: i.engine.stopped_at_s,
        features,
        gates: Vec::new(),
        pass: true,
        slip,
    };
    cmp.gates = gates(&cmp, i.tolerances, i.expect);
    cmp.pass = cmp.gates.iter().all(|g| g.pass);
    cmp
}

fn gates(c: &Comparison, t: &Tolerances, e: &Expectations) -> Vec<Gate> {
    let mut out = Vec::new();
    let mut max_gate = |metric: &str, value: f64, limit: Option<f64>| {
        if let Some(limit) = limit {
            out.push(Gate {
                metric: metric.into(),
                value,
                limit: format!("<= {limit}"),
                pass: value <= limit,
            });
        }
    };
    max_gate(
        "final_position_error_m",
        c.final_position_error_m,
        t.max_final_position_error_m,
    );
    max_gate(
        "max_path_divergence_m",
        c.max_path_divergence_m,
        t.max_path_divergence_m,
    );
    max_gate(
        "max_heading_divergence_rad",
        c.max_heading_divergence_rad,
        t.max_heading_divergence_rad,
    );
    max_gate(
        "static_load_error_rel",
        c.static_load_error_rel,
        t.max_static_load_error_rel,
    );
    max_gate(
        "normal_load_rms_n",
        c.normal_load_rms_n.iter().copied().fold(0.0, f64::max),
        t.max_normal_load_rms_n,
    );
    max_gate(
        "contact_mu_error",
        c.contact_mu_error,
        t.max_contact_mu_error,
    );
    max_gate(
        "torque_residual_rms_nm",
        c.torque_residual_rms_nm.iter().copied().fold(0.0, f64::max),
        t.max_torque_residual_rms_nm,
    );
    max_gate(
        "eta_rms_difference",
        c.eta_rms_difference.iter().copied().fold(0.0, f64::max),
        t.max_eta_rms_difference,
    );
    let onset = c
        .slip
        .iter()
        .filter_map(|s| s.onset_error_s)
        .map(f64::abs)
        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))));
    if let (Some(v), Some(_)) = (onset, t.max_slip_onset_error_s) {
        max_gate("slip_onset_error_s", v, t.max_slip_onset_error_s);
    }
    if let Some(limit) = t.min_slip_iou {
        let worst = c
            .slip
            .iter()
            .filter_map(|s| s.iou)
            .fold(f64::INFINITY, f64::min);
        if worst.is_finite() {
            out.push(Gate {
                metric: "slip_iou".into(),
                value: worst,
                limit: format!(">= {limit}"),
                pass: worst >= limit,
            });
        }
    }
    let mut bool_gate = |metric: &str, value: bool, expected: bool| {
        out.push(Gate {
            metric: metric.into(),
            value: if value { 1.0 } else { 0.0 },
            limit: format!("== {expected}"),
            pass: value == expected,
        });
    };
    bool_gate(
        "engine_left_path",
        c.engine_stopped_at_s.is_some(),
        e.engine_leaves_path.unwrap_or(false),
    );
    if let Some(x) = e.engine_slip {
        bool_gate("engine_slip", c.engine_slip, x);
    }
    if let Some(x) = e.predicted_slip {
        bool_gate("predicted_slip", c.predicted_slip, x);
    }
    let declared = e.engine_slip.is_some() || e.predicted_slip.is_some();
    if t.require_slip_agreement.unwrap_or(!declared) {
        bool_gate("slip_agreement", c.engine_slip == c.predicted_slip, true);
    }
    if let Some([lo, hi]) = e.engine_slip_onset_window_s {
        let first = c
            .slip
            .iter()
            .filter_map(|s| s.engine.first())
            .map(|i| i.start_s)
            .fold(f64::INFINITY, f64::min);
        out.push(Gate {
            metric: "engine_slip_onset_s".into(),
            value: first,
            limit: format!("in [{lo}, {hi}]"),
            pass: first >= lo && first <= hi,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(g: &[Gate]) -> Vec<&str> {
        g.iter().map(|g| g.metric.as_str()).collect()
    }

    #[test]
    fn unset_tolerances_make_no_gate_and_slip_agreement_is_the_undeclared_default() {
        let c = Comparison::default();
        let none = gates(&c, &Tolerances::default(), &Expectations::default());
        assert_eq!(names(&none), ["engine_left_path", "slip_agreement"]);
        let declared = Expectations {
            engine_slip: Some(false),
            ..Expectations::default()
        };
        let g = gates(&c, &Tolerances::default(), &declared);
        assert_eq!(names(&g), ["engine_left_path", "engine_slip"]);
        let both = Tolerances {
            require_slip_agreement: Some(true),
            ..Tolerances::default()
        };
        let g = gates(&c, &both, &declared);
        assert_eq!(
            names(&g),
            ["engine_left_path", "engine_slip", "slip_agreement"]
        );
    }

    #[test]
    fn a_set_tolerance_gates_its_metric_at_the_limit() {
        let c = Comparison {
            eta_rms_difference: [0.004, 0.012],
            ..Comparison::default()
        };
        let t = |limit| Tolerances {
            max_eta_rms_difference: Some(limit),
            ..Tolerances::default()
        };
        let gate = |limit| {
            gates(&c, &t(limit), &Expectations::default())
                .into_iter()
                .find(|g| g.metric == "eta_rms_difference")
                .unwrap()
        };
        // The worst wheel is gated.
        assert_eq!(gate(0.01).value, 0.012);
        assert!(!gate(0.01).pass);
        assert!(gate(0.012).pass);
    }
}
