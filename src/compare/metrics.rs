//! The comparison metrics and the check's gates.

use serde::Serialize;

use super::spec::{Expectations, SlipThresholds, Tolerances};
use super::verdict::{Creep, PathOutcome, PathVerdict};
use crate::dynamics::{DynSample, Prediction};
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
    /// When the engine run was stopped for leaving the path, s.
    pub engine_stopped_at_s: Option<f64>,
    /// Marked points.
    pub features: Vec<FeatureRow>,
    /// The gates.
    pub gates: Vec<Gate>,
    /// All gates hold.
    pub pass: bool,
}

impl Comparison {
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
/// The shipped scenarios creep 0.02–0.12 % (cosim's 200 Hz contact); a Kobuki-like
/// robot on rapier's 60 Hz contact creeps 0.4 % (3.3 mm/s) and ends 2 cm off a 5.5 m path.
pub const DEFAULT_MAX_CREEP_FRACTION: f64 = 0.0025;

/// An engine contact at or above this utilisation is at its friction limit (rapier's sliding
/// friction reads μN to 1e-4).
pub const ENGINE_AT_LIMIT_ETA: f64 = 0.999;

/// Whether both of the engine's wheel contacts are at the friction limit at this step (η ≥
/// [`ENGINE_AT_LIMIT_ETA`] on both: the robot slides as a whole).
pub fn both_contacts_at_limit(step: &EngineStep) -> bool {
    step.eta[0].min(step.eta[1]) >= ENGINE_AT_LIMIT_ETA
}

fn slip_for(
    w: usize,
    reference: &[Sample],
    prediction: &Prediction,
    steps: &[EngineStep],
    thresholds: &SlipThresholds,
    dt_s: f64,
    half_track_m: f64,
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
        creep: Creep::of(steps, reference, w, &engine, dt_s, half_track_m),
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
    /// The model's μ (the scenario's `friction.mu`): the engine's contact μ is checked against
    /// it (`contact_mu_error`, a consistency figure like the mass and the loads), so a
    /// deliberate `friction.engine_mu` shows there as the difference it is.
    pub mu: f64,
    /// Slip thresholds.
    pub thresholds: &'a SlipThresholds,
    /// Gates.
    pub tolerances: &'a Tolerances,
    /// Declared slip.
    pub expect: &'a Expectations,
    /// The robot's track (wheel centre to wheel centre), m: the default bound on how far off
    /// the path it may end.
    pub track_m: f64,
    /// The time step, s.
    pub dt_s: f64,
}

/// Compares the two sides and applies the gates.
pub fn compare(i: &CompareInputs<'_>) -> Comparison {
    let steps = &i.engine.steps;
    let n = steps
        .len()
        .min(i.reference.len())
        .min(i.prediction.samples.len());
    let (reference, steps, dyns) = (&i.reference[..n], &steps[..n], &i.prediction.samples[..n]);
    let slip = [0, 1].map(|w| {
        slip_for(
            w,
            reference,
            i.prediction,
            steps,
            i.thresholds,
            i.dt_s,
            0.5 * i.track_m,
        )
    });
    let path = PathVerdict::of(reference, i.prediction, [&slip[0].engine, &slip[1].engine]);
    let pos_err = position_errors_m(steps, reference);
    let head_err = heading_errors_rad(steps, reference);
    let c = &i.engine.consistency;
    let mut cmp = Comparison {
        predicted_slip: slip.iter().any(|s| !s.predicted.is_empty()),
        engine_slip: slip.iter().any(|s| !s.engine.is_empty()),
        final_position_error_m: pos_err.last().copied().unwrap_or(0.0),
        max_path_divergence_m: pos_err.iter().copied().fold(0.0, f64::max),
        max_heading_divergence_rad: head_err.iter().map(|e| e.abs()).fold(0.0, f64::max),
        final_heading_error_rad: head_err.last().copied().unwrap_or(0.0),
        static_load_error_rel: static_load_error_rel(&c.static_normal_n, &i.static_loads_n),
        normal_load_rms_n: [0, 1, 2]
            .map(|k| rms_difference(steps, dyns, |s, d| s.normal_n[k] - d.normal_n[k])),
        contact_mu_error: contact_mu_error(&c.contact_mu, i.mu),
        torque_residual_rms_nm: [0, 1].map(|w| rms(steps.iter().map(|s| s.tau_pi_nm[w]))),
        eta_rms_difference: [0, 1]
            .map(|w| rms_difference(steps, dyns, |s, d| s.eta[w].min(2.0) - d.eta[w].min(2.0))),
        applied_vs_feedforward_rms_nm: [0, 1]
            .map(|w| rms_difference(steps, dyns, |s, d| s.tau_applied_nm[w] - d.tau_nm[w])),
        predicted_friction_limit_at_s: predicted_friction_limit_at_s(dyns),
        engine_friction_limit_at_s: engine_friction_limit_at_s(steps),
        engine_stopped_at_s: i.engine.stopped_at_s,
        features: feature_rows(i.features, reference, steps, dyns),
        gates: Vec::new(),
        pass: true,
        path,
        agree: true,
        slip,
    };
    cmp.gates = gates(&cmp, i.tolerances, i.expect, i.track_m);
    cmp.pass = cmp.gates.iter().all(|g| g.pass);
    cmp.agree = cmp
        .gates
        .iter()
        .all(|g| g.question != Question::Agreement || g.pass);
    cmp
}

/// Per step, the distance between the engine's and the reference's axle midpoint, m.
fn position_errors_m(steps: &[EngineStep], reference: &[Sample]) -> Vec<f64> {
    steps
        .iter()
        .zip(reference)
        .map(|(s, r)| (s.position_m[0] - r.x_m).hypot(s.position_m[1] - r.y_m))
        .collect()
}

/// Per step, the engine's heading minus the reference's, rad.
fn heading_errors_rad(steps: &[EngineStep], reference: &[Sample]) -> Vec<f64> {
    steps
        .iter()
        .zip(reference)
        .map(|(s, r)| s.theta_rad - r.theta_rad)
        .collect()
}

/// Worst |engine − analytic| / analytic static load over the three contacts.
fn static_load_error_rel(engine_n: &[f64; 3], analytic_n: &[f64; 3]) -> f64 {
    (0..3)
        .map(|k| ((engine_n[k] - analytic_n[k]) / analytic_n[k]).abs())
        .fold(0.0, f64::max)
}

/// Worst |engine contact μ − μ| over the wheels.
fn contact_mu_error(contact_mu: &[f64], mu: f64) -> f64 {
    contact_mu
        .iter()
        .map(|m| (m - mu).abs())
        .fold(0.0, f64::max)
}

/// RMS over the run of `diff` between each engine step and its predicted sample.
fn rms_difference(
    steps: &[EngineStep],
    dyns: &[DynSample],
    diff: impl Fn(&EngineStep, &DynSample) -> f64,
) -> f64 {
    rms(steps.iter().zip(dyns).map(|(s, d)| diff(s, d)))
}

/// First time the model's max η exceeds 1, s.
fn predicted_friction_limit_at_s(dyns: &[DynSample]) -> Option<f64> {
    dyns.iter()
        .find(|d| d.eta[0].max(d.eta[1]) > 1.0)
        .map(|d| d.t_s)
}

/// First step at which both engine contacts are at [`ENGINE_AT_LIMIT_ETA`], s.
fn engine_friction_limit_at_s(steps: &[EngineStep]) -> Option<f64> {
    steps
        .iter()
        .find(|s| both_contacts_at_limit(s))
        .map(|s| s.t_s)
}

/// Both sides at each marked point: the first sample at or after it (the last one if none).
fn feature_rows(
    features: &[PathFeature],
    reference: &[Sample],
    steps: &[EngineStep],
    dyns: &[DynSample],
) -> Vec<FeatureRow> {
    let n = reference.len();
    features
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
        .collect()
}

impl Gate {
    fn new(metric: &str, value: f64, limit: String, pass: bool) -> Gate {
        Gate {
            question: Question::Agreement,
            metric: metric.into(),
            value,
            limit,
            pass,
        }
    }

    /// `value <= limit`.
    fn at_most(metric: &str, value: f64, limit: f64) -> Gate {
        Gate::new(metric, value, format!("<= {limit}"), value <= limit)
    }

    /// `value >= limit`.
    fn at_least(metric: &str, value: f64, limit: f64) -> Gate {
        Gate::new(metric, value, format!(">= {limit}"), value >= limit)
    }

    /// `value == expected`, with the value as 1 (true) or 0 (false).
    fn equals(metric: &str, value: bool, expected: bool) -> Gate {
        let v = if value { 1.0 } else { 0.0 };
        Gate::new(metric, v, format!("== {expected}"), value == expected)
    }

    /// The same gate, about the path's verdict.
    fn about_path(mut self) -> Gate {
        self.question = Question::Path;
        self
    }

    /// The same gate with `note` after its limit.
    fn noted(mut self, note: &str) -> Gate {
        self.limit = format!("{} ({note})", self.limit);
        self
    }

    /// `lo <= value <= hi`.
    fn within(metric: &str, value: f64, [lo, hi]: [f64; 2]) -> Gate {
        Gate::new(
            metric,
            value,
            format!("in [{lo}, {hi}]"),
            value >= lo && value <= hi,
        )
    }
}

/// The worst of per-wheel (or per-contact) values, 0 for none.
fn worst(values: &[f64]) -> f64 {
    values.iter().copied().fold(0.0, f64::max)
}

/// The check's gates: the path's (declared or undeclared slip, the default off-path and creep
/// bounds), then the set tolerances, the slip timing and the agreement.
fn gates(c: &Comparison, t: &Tolerances, e: &Expectations, track_m: f64) -> Vec<Gate> {
    let mut out = expectation_gates(c, e);
    out.extend(default_path_gates(c, t, e, track_m));
    out.extend(tolerance_gates(c, t));
    out.extend(slip_timing_gates(c, t));
    out.extend(slip_agreement_gate(c, t, e));
    out
}

/// Whether both sides agree on slip at all: by default when the scenario declares neither.
fn slip_agreement_gate(c: &Comparison, t: &Tolerances, e: &Expectations) -> Option<Gate> {
    let declared = e.engine_slip.is_some() || e.predicted_slip.is_some();
    t.require_slip_agreement
        .unwrap_or(!declared)
        .then(|| Gate::equals("slip_agreement", c.engine_slip == c.predicted_slip, true))
}

/// Whether the defaults that catch a robot off its path apply: not when the scenario declares
/// that the engine slips or leaves the path, nor under `--allow-slip`.
fn off_path_defaults_apply(e: &Expectations) -> bool {
    !(e.engine_slip == Some(true) || e.engine_leaves_path == Some(true) || e.slip_allowed)
}

/// The gates that catch a robot off its path when the scenario sets no bound of its own: the
/// final position error and the path divergence each at most the robot's track, and the
/// contacts' mean creep speed below the slip threshold at most
/// [`DEFAULT_MAX_CREEP_FRACTION`] of the distance rolled (or `tolerances.max_creep_fraction`).
fn default_path_gates(c: &Comparison, t: &Tolerances, e: &Expectations, track_m: f64) -> Vec<Gate> {
    let mut out = Vec::new();
    if !off_path_defaults_apply(e) {
        return out;
    }
    if t.max_final_position_error_m.is_none() {
        out.push(
            Gate::at_most("final_position_error_m", c.final_position_error_m, track_m)
                .noted("default: the track")
                .about_path(),
        );
    }
    if t.max_path_divergence_m.is_none() {
        out.push(
            Gate::at_most("max_path_divergence_m", c.max_path_divergence_m, track_m)
                .noted("default: the track")
                .about_path(),
        );
    }
    let creep = worst(&c.slip.each_ref().map(|s| s.creep.fraction_of_rolled));
    let gate = match t.max_creep_fraction {
        Some(limit) => Gate::at_most("creep_fraction", creep, limit),
        None => Gate::at_most("creep_fraction", creep, DEFAULT_MAX_CREEP_FRACTION)
            .noted("default: 0.25 % of the distance rolled"),
    };
    out.push(gate.about_path());
    out
}

/// One `<=` gate per set upper tolerance on a measured quantity (unset ones make none).
fn tolerance_gates(c: &Comparison, t: &Tolerances) -> Vec<Gate> {
    [
        (
            "final_position_error_m",
            c.final_position_error_m,
            t.max_final_position_error_m,
        ),
        (
            "max_path_divergence_m",
            c.max_path_divergence_m,
            t.max_path_divergence_m,
        ),
        (
            "max_heading_divergence_rad",
            c.max_heading_divergence_rad,
            t.max_heading_divergence_rad,
        ),
        (
            "static_load_error_rel",
            c.static_load_error_rel,
            t.max_static_load_error_rel,
        ),
        (
            "normal_load_rms_n",
            worst(&c.normal_load_rms_n),
            t.max_normal_load_rms_n,
        ),
        (
            "contact_mu_error",
            c.contact_mu_error,
            t.max_contact_mu_error,
        ),
        (
            "torque_residual_rms_nm",
            worst(&c.torque_residual_rms_nm),
            t.max_torque_residual_rms_nm,
        ),
        (
            "eta_rms_difference",
            worst(&c.eta_rms_difference),
            t.max_eta_rms_difference,
        ),
    ]
    .into_iter()
    .filter_map(|(metric, value, limit)| limit.map(|limit| Gate::at_most(metric, value, limit)))
    .collect()
}

/// The worst |engine − predicted onset| over the wheels where both slip, s.
fn worst_onset_error_s(slip: &[SlipComparison]) -> Option<f64> {
    slip.iter()
        .filter_map(|s| s.onset_error_s)
        .map(f64::abs)
        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))))
}

/// The slip onset and overlap gates, when set and measurable (some wheel slips on both sides
/// for the onset, on either side for the overlap).
fn slip_timing_gates(c: &Comparison, t: &Tolerances) -> Vec<Gate> {
    let mut out = Vec::new();
    if let (Some(v), Some(limit)) = (worst_onset_error_s(&c.slip), t.max_slip_onset_error_s) {
        out.push(Gate::at_most("slip_onset_error_s", v, limit));
    }
    if let Some(limit) = t.min_slip_iou {
        let worst = c
            .slip
            .iter()
            .filter_map(|s| s.iou)
            .fold(f64::INFINITY, f64::min);
        if worst.is_finite() {
            out.push(Gate::at_least("slip_iou", worst, limit));
        }
    }
    out
}

/// The path's declared outcome: no slip when none is declared (`path_holds`, unless
/// `--allow-slip`), whether the engine leaves the path (always gated, default no), the declared
/// slip on each side and the engine's slip onset window.
fn expectation_gates(c: &Comparison, e: &Expectations) -> Vec<Gate> {
    let declared = e.engine_slip.is_some() || e.predicted_slip.is_some();
    let mut out = Vec::new();
    if !declared && !e.slip_allowed {
        out.push(
            Gate::equals("path_holds", c.path.outcome == PathOutcome::Holds, true)
                .noted("no slip declared in [expect]")
                .about_path(),
        );
    }
    out.push(
        Gate::equals(
            "engine_left_path",
            c.engine_stopped_at_s.is_some(),
            e.engine_leaves_path.unwrap_or(false),
        )
        .about_path(),
    );
    if let Some(x) = e.engine_slip {
        out.push(Gate::equals("engine_slip", c.engine_slip, x).about_path());
    }
    if let Some(x) = e.predicted_slip {
        out.push(Gate::equals("predicted_slip", c.predicted_slip, x).about_path());
    }
    if let Some(window) = e.engine_slip_onset_window_s {
        let first = c.first_engine_slip_s();
        // No engine slip is a missed expectation (a diverged gate), written as −1 s.
        let gate = match first {
            Some(t) => Gate::within("engine_slip_onset_s", t, window),
            None => Gate::within("engine_slip_onset_s", -1.0, window)
                .noted("-1: the engine did not slip"),
        };
        out.push(gate.about_path());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(g: &[Gate]) -> Vec<&str> {
        g.iter().map(|g| g.metric.as_str()).collect()
    }

    const DEFAULTS: [&str; 3] = [
        "final_position_error_m",
        "max_path_divergence_m",
        "creep_fraction",
    ];

    #[test]
    fn unset_tolerances_make_no_gate_and_slip_agreement_is_the_undeclared_default() {
        let c = Comparison::default();
        let none = gates(&c, &Tolerances::default(), &Expectations::default(), 0.3);
        let mut want = vec!["path_holds", "engine_left_path"];
        want.extend(DEFAULTS);
        want.push("slip_agreement");
        assert_eq!(names(&none), want);
        let declared = Expectations {
            engine_slip: Some(false),
            ..Expectations::default()
        };
        let g = gates(&c, &Tolerances::default(), &declared, 0.3);
        let mut want = vec!["engine_left_path", "engine_slip"];
        want.extend(DEFAULTS);
        assert_eq!(names(&g), want);
        let both = Tolerances {
            require_slip_agreement: Some(true),
            ..Tolerances::default()
        };
        let g = gates(&c, &both, &declared, 0.3);
        assert_eq!(names(&g).last(), Some(&"slip_agreement"));
    }

    #[test]
    fn declared_slip_or_allow_slip_drops_the_path_defaults() {
        let c = Comparison {
            path: PathVerdict {
                outcome: PathOutcome::Slips,
                ..PathVerdict::default()
            },
            final_position_error_m: 2.0,
            ..Comparison::default()
        };
        let g = gates(&c, &Tolerances::default(), &Expectations::default(), 0.3);
        let failed: Vec<&str> = g
            .iter()
            .filter(|g| !g.pass)
            .map(|g| g.metric.as_str())
            .collect();
        assert_eq!(failed, ["path_holds", "final_position_error_m"]);
        assert!(
            g.iter().take(5).all(|g| g.question == Question::Path),
            "{g:?}"
        );
        for e in [
            Expectations {
                engine_slip: Some(true),
                ..Expectations::default()
            },
            Expectations {
                slip_allowed: true,
                ..Expectations::default()
            },
        ] {
            let g = gates(&c, &Tolerances::default(), &e, 0.3);
            assert!(
                !names(&g)
                    .iter()
                    .any(|n| *n == "path_holds" || DEFAULTS.contains(n)),
                "{g:?}"
            );
        }
        // A bound of the scenario's own replaces the default one.
        let own = Tolerances {
            max_final_position_error_m: Some(5.0),
            ..Tolerances::default()
        };
        let g = gates(&c, &own, &Expectations::default(), 0.3);
        let fpe: Vec<&Gate> = g
            .iter()
            .filter(|g| g.metric == "final_position_error_m")
            .collect();
        assert_eq!(fpe.len(), 1);
        assert!(fpe[0].pass && fpe[0].question == Question::Agreement);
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
            gates(&c, &t(limit), &Expectations::default(), 0.3)
                .into_iter()
                .find(|g| g.metric == "eta_rms_difference")
                .unwrap()
        };
        // The worst wheel is gated.
        assert_eq!(gate(0.01).value, 0.012);
        assert!(!gate(0.01).pass);
        assert!(gate(0.012).pass);
    }

    #[test]
    fn a_gate_holds_at_its_limit_and_says_which_way() {
        let g = Gate::at_most("m", 0.5, 0.5);
        assert!(g.pass);
        assert_eq!(g.limit, "<= 0.5");
        assert!(!Gate::at_most("m", 0.6, 0.5).pass);
        assert!(Gate::at_least("m", 0.5, 0.5).pass);
        assert!(!Gate::at_least("m", 0.4, 0.5).pass);
        let b = Gate::equals("m", true, false);
        assert_eq!(
            (b.value, b.limit.as_str(), b.pass),
            (1.0, "== false", false)
        );
        assert_eq!(Gate::equals("m", false, false).value, 0.0);
        let w = Gate::within("m", 2.0, [1.0, 2.0]);
        assert_eq!((w.limit.as_str(), w.pass), ("in [1, 2]", true));
        assert!(!Gate::within("m", 2.5, [1.0, 2.0]).pass);
        // No engine slip onset (infinite) is outside any window.
        assert!(!Gate::within("m", f64::INFINITY, [1.0, 2.0]).pass);
    }

    #[test]
    fn the_onset_error_is_the_largest_magnitude_over_wheels_that_have_one() {
        let wheel = |e: Option<f64>| SlipComparison {
            onset_error_s: e,
            ..SlipComparison::default()
        };
        assert_eq!(worst_onset_error_s(&[wheel(None), wheel(None)]), None);
        assert_eq!(
            worst_onset_error_s(&[wheel(Some(0.1)), wheel(Some(-0.3))]),
            Some(0.3)
        );
        assert_eq!(
            worst_onset_error_s(&[wheel(None), wheel(Some(-0.2))]),
            Some(0.2)
        );
    }
}
