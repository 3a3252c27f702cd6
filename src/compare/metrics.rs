//! The comparison metrics and the check's gates.

use serde::Serialize;

use super::spec::{Expectations, SlipThresholds, Tolerances};
use super::verdict::{
    Creep, CreepSum, PathOutcome, PathVerdict, TIP_ONSET_WINDOW_S, VerdictPoints, first_onset,
    lifted,
};
use crate::dynamics::{DynSample, Prediction};
use crate::engine::{EngineRun, EngineStep, EngineStop};
use crate::model::Motor;
use crate::series::{Interval, IntervalTracker, overlap_s, total_s};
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

/// An engine contact at or above this utilisation is at its friction limit (rapier's sliding
/// friction reads μN to 1e-4).
pub const ENGINE_AT_LIMIT_ETA: f64 = 0.999;

/// Whether both of the engine's wheel contacts are at the friction limit at this step (η ≥
/// [`ENGINE_AT_LIMIT_ETA`] on both: the robot slides as a whole).
pub fn both_contacts_at_limit(step: &EngineStep) -> bool {
    step.eta[0].min(step.eta[1]) >= ENGINE_AT_LIMIT_ETA
}

/// Inputs of a [`Comparer`]: everything but the samples, which it is fed one at a time.
pub struct CompareInputs<'a> {
    /// Analytic prediction (its aggregates and slip intervals cover every sample).
    pub prediction: &'a Prediction,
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
    /// A wheel, or every caster, off the engine's ground for at least this long has lifted
    /// (`engine.max_airborne_s`), s.
    pub lift_min_s: f64,
    /// Each wheel's motor (`None`: unbounded): the model's demand is checked against it.
    pub motors: [Option<Motor>; 2],
    /// The wheels whose URDF mass looks like a placeholder (the robot's plausibility report), in
    /// words: a failing creep gate names them as the likely cause.
    pub placeholder_wheels: Option<String>,
}

/// Root-mean-square accumulator, summed in the order of the values.
#[derive(Debug, Clone, Copy, Default)]
struct Rms {
    sum: f64,
    n: usize,
}

impl Rms {
    fn push(&mut self, x: f64) {
        self.sum += x * x;
        self.n += 1;
    }

    fn value(self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum / self.n as f64).sqrt()
        }
    }
}

/// One wheel's engine slip, accumulated step by step.
struct WheelSum {
    slip: IntervalTracker<Sample>,
    creep: CreepSum,
    max_slip_speed_mps: f64,
    max_abs_slip_ratio: f64,
    torque_residual: Rms,
    eta_difference: Rms,
    applied_vs_feedforward: Rms,
}

/// The comparison, computed as the run goes: fed each reference sample with its prediction and
/// the engine's step ([`Comparer::push`]), it holds no series, only sums, extremes, the slip
/// intervals and the samples the verdict points at; [`Comparer::finish`] applies the gates.
pub struct Comparer<'a> {
    i: CompareInputs<'a>,
    wheels: [WheelSum; 2],
    normal_load: [Rms; 3],
    /// Samples compared.
    n: usize,
    last: Option<(Sample, DynSample, EngineStep)>,
    final_position_error_m: f64,
    max_path_divergence_m: f64,
    max_heading_divergence_rad: f64,
    final_heading_error_rad: f64,
    predicted_friction_limit_at_s: Option<f64>,
    engine_friction_limit_at_s: Option<f64>,
    /// Feature indices by time, the next one to reach, and each one's row once reached.
    feature_order: Vec<usize>,
    next_feature: usize,
    feature_rows: Vec<Option<FeatureRow>>,
    /// The predicted first slip (wheel, start time).
    predicted_onset_at: Option<(usize, f64)>,
    points: VerdictPoints,
    /// Each engine support's (left, right, the casters together) current time off the ground,
    /// s, and the sample where it left.
    airborne: [(f64, Option<Sample>); 3],
    /// The last engine step at which a wheel's contact slid faster than the slip threshold:
    /// its time, s, and the robot's position then, m.
    last_sliding: Option<(f64, [f64; 2])>,
}

impl<'a> Comparer<'a> {
    /// Nothing compared yet.
    pub fn new(i: CompareInputs<'a>) -> Self {
        let half_track_m = 0.5 * i.track_m;
        let wheel = |w: usize| WheelSum {
            slip: IntervalTracker::new(i.thresholds.min_duration_s),
            creep: CreepSum::new(w, half_track_m, i.dt_s),
            max_slip_speed_mps: 0.0,
            max_abs_slip_ratio: 0.0,
            torque_residual: Rms::default(),
            eta_difference: Rms::default(),
            applied_vs_feedforward: Rms::default(),
        };
        let mut feature_order: Vec<usize> = (0..i.features.len()).collect();
        feature_order.sort_by(|a, b| i.features[*a].t_s.total_cmp(&i.features[*b].t_s));
        let p = i.prediction;
        Comparer {
            wheels: [wheel(0), wheel(1)],
            normal_load: [Rms::default(); 3],
            n: 0,
            last: None,
            final_position_error_m: 0.0,
            max_path_divergence_m: 0.0,
            max_heading_divergence_rad: 0.0,
            final_heading_error_rad: 0.0,
            predicted_friction_limit_at_s: None,
            engine_friction_limit_at_s: None,
            feature_rows: vec![None; i.features.len()],
            feature_order,
            next_feature: 0,
            predicted_onset_at: first_onset([&p.slip_intervals[0], &p.slip_intervals[1]]),
            points: VerdictPoints::default(),
            airborne: [(0.0, None); 3],
            last_sliding: None,
            i,
        }
    }

    /// The next compared sample: the reference `r`, its prediction `d` and the engine's step `e`.
    pub fn push(&mut self, r: &Sample, d: &DynSample, e: &EngineStep) {
        self.push_lift(r, e);
        for (w, sum) in self.wheels.iter_mut().enumerate() {
            let on = e.slip_speed_mps[w] > self.i.thresholds.threshold_mps(r.v_mps);
            if on {
                self.last_sliding = Some((e.t_s, e.position_m));
            }
            let state = sum.slip.push(e.t_s, on, || *r);
            sum.creep.push(e.slip_speed_mps[w], r, state);
            sum.max_slip_speed_mps = sum.max_slip_speed_mps.max(e.slip_speed_mps[w]);
            sum.max_abs_slip_ratio = sum.max_abs_slip_ratio.max(e.slip_ratio[w].abs());
            sum.torque_residual.push(e.tau_pi_nm[w]);
            sum.eta_difference
                .push(e.eta[w].min(2.0) - d.eta[w].min(2.0));
            sum.applied_vs_feedforward
                .push(e.tau_applied_nm[w] - d.tau_nm[w]);
        }
        for (c, acc) in self.normal_load.iter_mut().enumerate() {
            acc.push(e.normal_n[c] - d.normal_n[c]);
        }
        let pos_err = (e.position_m[0] - r.x_m).hypot(e.position_m[1] - r.y_m);
        if self.points.left_path.is_none() && pos_err > self.i.track_m {
            self.points.left_path = Some((*r, self.i.track_m));
        }
        self.final_position_error_m = pos_err;
        self.max_path_divergence_m = self.max_path_divergence_m.max(pos_err);
        let head_err = e.theta_rad - r.theta_rad;
        self.final_heading_error_rad = head_err;
        self.max_heading_divergence_rad = self.max_heading_divergence_rad.max(head_err.abs());
        if self.engine_friction_limit_at_s.is_none() && both_contacts_at_limit(e) {
            self.engine_friction_limit_at_s = Some(e.t_s);
        }
        while let Some(&f) = self.feature_order.get(self.next_feature) {
            if r.t_s < self.i.features[f].t_s {
                break;
            }
            self.feature_rows[f] = Some(feature_row(&self.i.features[f], d, e));
            self.next_feature += 1;
        }
        self.push_model(r, d);
        self.last = Some((*r, *d, *e));
    }

    /// Tracks each engine support's time off the ground; the first to stay off for
    /// `lift_min_s` is the engine's lift, dated from when it left (the casters count only on a
    /// robot whose casters carry load at rest, as in the model's [`lifted`]).
    fn push_lift(&mut self, r: &Sample, e: &EngineStep) {
        for (c, (air_s, left_at)) in self.airborne.iter_mut().enumerate() {
            if e.normal_n[c] > 0.0 || (c == 2 && self.i.static_loads_n[2] <= 0.0) {
                *air_s = 0.0;
                *left_at = None;
                continue;
            }
            let start = *left_at.get_or_insert(*r);
            *air_s += self.i.dt_s;
            if self.points.engine_lift.is_none() && *air_s >= self.i.lift_min_s - 1e-12 {
                self.points.engine_lift = Some((c, start));
            }
        }
    }

    /// One reference sample and the model's answer there, with no engine step: the samples after
    /// the engine run stopped, so that the path verdict (the model's tightest point, its slip
    /// onset, a lifted wheel) covers the whole path.
    pub fn push_model(&mut self, r: &Sample, d: &DynSample) {
        let k = self.n;
        self.n += 1;
        if self.predicted_friction_limit_at_s.is_none() && d.eta[0].max(d.eta[1]) > 1.0 {
            self.predicted_friction_limit_at_s = Some(d.t_s);
        }
        let p = &mut self.points;
        if k == self.i.prediction.max_eta_at.0 {
            p.tightest = Some(*r);
        }
        if p.predicted_onset.is_none()
            && let Some((w, t)) = self.predicted_onset_at
            && r.t_s >= t
        {
            p.predicted_onset = Some((w, *r));
        }
        if p.lift.is_none()
            && let Some(w) = (0..3).find(|&w| lifted(d, w, self.i.static_loads_n[2]))
        {
            p.lift = Some((w, *r));
        }
        for (w, m) in self.i.motors.iter().enumerate() {
            let Some(e) = m.and_then(|m| m.excess(d.tau_nm[w], d.wheel_speed_radps[w])) else {
                continue;
            };
            p.motor_first.get_or_insert((w, *r, e));
            if p.motor_worst.is_none_or(|(_, _, x)| e.worse_than(&x)) {
                p.motor_worst = Some((w, *r, e));
            }
        }
    }

    /// The comparison of the samples pushed, with the engine's consistency report and when
    /// the engine run stopped; the gates applied.
    pub fn finish(self, engine: &EngineRun) -> Comparison {
        let i = &self.i;
        let prediction = i.prediction;
        let mut points = self.points;
        if let Some((r, _, _)) = &self.last {
            points.tightest.get_or_insert(*r);
            if let Some(EngineStop::LeftPath { limit_m, .. }) = engine.stop
                && points.left_path.is_none()
            {
                // The run stopped at the last compared engine step, off by `limit_m`.
                points.left_path = Some((*r, limit_m));
            }
            if points.predicted_onset.is_none()
                && let Some((w, _)) = self.predicted_onset_at
            {
                points.predicted_onset = Some((w, *r));
            }
        }
        let features = i
            .features
            .iter()
            .zip(self.feature_rows)
            .filter_map(|(f, row)| {
                row.or_else(|| self.last.as_ref().map(|(_, d, e)| feature_row(f, d, e)))
            })
            .collect();
        let [left, right] = self.wheels;
        let sums = [left, right];
        let mut first_samples: [Option<Sample>; 2] = [None; 2];
        let mut slip: Vec<SlipComparison> = Vec::with_capacity(2);
        let mut torque_residual_rms_nm = [0.0; 2];
        let mut eta_rms_difference = [0.0; 2];
        let mut applied_vs_feedforward_rms_nm = [0.0; 2];
        for (w, sum) in sums.into_iter().enumerate() {
            torque_residual_rms_nm[w] = sum.torque_residual.value();
            eta_rms_difference[w] = sum.eta_difference.value();
            applied_vs_feedforward_rms_nm[w] = sum.applied_vs_feedforward.value();
            let (runs, open_dropped) = sum.slip.finish();
            first_samples[w] = runs.first().map(|(_, r)| *r);
            let engine: Vec<Interval> = runs.into_iter().map(|(iv, _)| iv).collect();
            slip.push(slip_comparison(
                w,
                &prediction.slip_intervals[w],
                engine,
                sum.max_slip_speed_mps,
                sum.max_abs_slip_ratio,
                sum.creep.finish(open_dropped),
            ));
        }
        let slip: [SlipComparison; 2] = slip.try_into().expect("two wheels");
        // The one onset rule (`first_onset`), with the sample its run began at.
        points.engine_onset = first_onset([&slip[0].engine, &slip[1].engine])
            .and_then(|(w, _)| first_samples[w].map(|r| (w, r)));
        let path = PathVerdict::from_points(prediction, (self.n > 0).then_some(points));
        let engine_slide = engine_slide(
            &slip,
            self.last_sliding,
            self.last.as_ref().map(|(_, _, e)| e.t_s),
            [self.final_position_error_m, self.final_heading_error_rad],
        );
        let c = &engine.consistency;
        let mut cmp = Comparison {
            predicted_slip: slip.iter().any(|s| !s.predicted.is_empty()),
            engine_slip: slip.iter().any(|s| !s.engine.is_empty()),
            final_position_error_m: self.final_position_error_m,
            max_path_divergence_m: self.max_path_divergence_m,
            max_heading_divergence_rad: self.max_heading_divergence_rad,
            final_heading_error_rad: self.final_heading_error_rad,
            static_load_error_rel: static_load_error_rel(&c.static_normal_n, &i.static_loads_n),
            normal_load_rms_n: self.normal_load.map(Rms::value),
            contact_mu_error: contact_mu_error(&c.contact_mu, i.mu),
            torque_residual_rms_nm,
            eta_rms_difference,
            applied_vs_feedforward_rms_nm,
            predicted_friction_limit_at_s: self.predicted_friction_limit_at_s,
            engine_friction_limit_at_s: self.engine_friction_limit_at_s,
            engine_stop: engine.stop,
            engine_slide,
            features,
            gates: Vec::new(),
            pass: true,
            path,
            agree: true,
            slip,
        };
        cmp.gates = gates(&cmp, i.tolerances, i.expect, i.track_m);
        if let Some(words) = &i.placeholder_wheels {
            for g in cmp.gates.iter_mut() {
                if g.metric == "creep_fraction" && !g.pass {
                    *g = g.clone().noted(&format!(
                        "the wheels' masses look like placeholders, {words}: a light wheel's contact in the engine is soft and can creep; give the wheels their real masses to tell"
                    ));
                }
            }
        }
        cmp.pass = cmp.gates.iter().all(|g| g.pass);
        cmp.agree = cmp
            .gates
            .iter()
            .all(|g| g.question != Question::Agreement || g.pass);
        cmp
    }
}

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

/// The engine's slide of a run whose wheels slipped (`slip`), whose last sliding step was
/// `last_sliding` (time, position) and last step `last_t_s`, ending `final_error` (m, rad) off.
fn engine_slide(
    slip: &[SlipComparison; 2],
    last_sliding: Option<(f64, [f64; 2])>,
    last_t_s: Option<f64>,
    final_error: [f64; 2],
) -> Option<EngineSlide> {
    let (_, from_s) = first_onset([&slip[0].engine, &slip[1].engine])?;
    let (to_s, grip_position_m) = last_sliding?;
    Some(EngineSlide {
        from_s,
        to_s,
        duration_s: to_s - from_s,
        grips_again: last_t_s.is_some_and(|t| t > to_s),
        grip_position_m,
        max_slip_speed_mps: slip[0].max_slip_speed_mps.max(slip[1].max_slip_speed_mps),
        final_position_error_m: final_error[0],
        final_heading_error_rad: final_error[1],
    })
}

/// Wheel `w`'s predicted slip intervals against the engine's.
fn slip_comparison(
    w: usize,
    predicted: &[Interval],
    engine: Vec<Interval>,
    max_slip_speed_mps: f64,
    max_abs_slip_ratio: f64,
    creep: Creep,
) -> SlipComparison {
    let ov = overlap_s(predicted, &engine);
    let union = total_s(predicted) + total_s(&engine) - ov;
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
        false_alarms: engine.iter().filter(|e| !touches(e, predicted)).count(),
        max_slip_speed_mps,
        max_abs_slip_ratio,
        creep,
        predicted: predicted.to_vec(),
        engine,
    }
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

/// Both sides at a marked point `f`, from the first sample at or after it (`d`, `e`).
fn feature_row(f: &PathFeature, d: &DynSample, e: &EngineStep) -> FeatureRow {
    FeatureRow {
        feature: f.clone(),
        predicted_eta: d.eta[0].max(d.eta[1]),
        engine_eta: e.eta[0].max(e.eta[1]),
        engine_slip_speed_mps: e.slip_speed_mps[0].max(e.slip_speed_mps[1]),
        torque_difference_nm: d.tau_nm[1] - d.tau_nm[0],
    }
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
    out.extend(tip_gates(c));
    out
}

/// When either side tips (a support lifted before its own slip): both must
/// (`tip_agreement`), and when both do, the engine's lift within [`TIP_ONSET_WINDOW_S`] of the
/// model's (`tip_onset_error_s`).
fn tip_gates(c: &Comparison) -> Vec<Gate> {
    let (model, engine) = (c.path.model_tips(), c.path.engine_tips());
    let mut out = Vec::new();
    if model || engine {
        out.push(Gate::equals("tip_agreement", model == engine, true));
    }
    if let (true, true, Some(m), Some(e)) =
        (model, engine, c.path.wheel_lifts_at, c.path.engine_lifts_at)
    {
        out.push(
            Gate::at_most(
                "tip_onset_error_s",
                (e.t_s - m.t_s).abs(),
                TIP_ONSET_WINDOW_S,
            )
            .noted("the engine's lift against the model's"),
        );
    }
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

/// Whether the engine's robot left the path (farther from the reference than the track 2l, or
/// stopped at `engine.abort_divergence_m`): `== engine_leaves_path` (default false). A scenario
/// that declares engine slip (or runs under `--allow-slip`) without declaring
/// `engine_leaves_path` counts only a departure before the engine's slip onset (after it the
/// slip took the robot off; before it, its drive did).
fn engine_left_path_gate(c: &Comparison, e: &Expectations) -> Gate {
    let left = c.engine_left_path_at_s();
    let gate = match e.engine_leaves_path {
        None if e.engine_slip == Some(true) || e.slip_allowed => {
            let first_slip = c.first_engine_slip_s();
            Gate::equals(
                "engine_left_path",
                left.is_some_and(|t| first_slip.is_none_or(|s| t < s)),
                false,
            )
            .noted("before the engine slip onset")
        }
        declared => Gate::equals(
            "engine_left_path",
            left.is_some(),
            declared.unwrap_or(false),
        ),
    };
    gate.about_path()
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
    out.push(engine_left_path_gate(c, e));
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
    fn engine_left_path_reads_a_robot_off_the_path_whether_or_not_the_run_stopped() {
        use super::super::verdict::PathPoint;
        let off = |t_s: f64, slip_s: Option<f64>| Comparison {
            path: PathVerdict {
                engine_left_path_at: Some(PathPoint {
                    t_s,
                    ..PathPoint::default()
                }),
                ..PathVerdict::default()
            },
            slip: [
                SlipComparison {
                    engine: slip_s
                        .map(|s| {
                            vec![Interval {
                                start_s: s,
                                end_s: s + 1.0,
                            }]
                        })
                        .unwrap_or_default(),
                    ..SlipComparison::default()
                },
                SlipComparison::default(),
            ],
            ..Comparison::default()
        };
        let gate = |c: &Comparison, e: &Expectations| {
            gates(c, &Tolerances::default(), e, 0.3)
                .into_iter()
                .find(|g| g.metric == "engine_left_path")
                .unwrap()
        };
        // No stop, but metres off: the gate reads it and fails.
        let g = gate(&off(13.0, None), &Expectations::default());
        assert_eq!((g.value, g.pass), (1.0, false));
        assert!(gate(&Comparison::default(), &Expectations::default()).pass);
        // Declared slip: leaving the path after the engine's slip onset is the slip's.
        let slips = Expectations {
            engine_slip: Some(true),
            ..Expectations::default()
        };
        assert!(gate(&off(13.0, Some(12.0)), &slips).pass);
        assert!(!gate(&off(11.0, Some(12.0)), &slips).pass);
        // Declared leaving: as declared.
        let leaves = Expectations {
            engine_leaves_path: Some(true),
            ..Expectations::default()
        };
        assert!(gate(&off(13.0, None), &leaves).pass);
        assert!(!gate(&Comparison::default(), &leaves).pass);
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
        // A value outside every finite number (∞) is outside any window.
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
