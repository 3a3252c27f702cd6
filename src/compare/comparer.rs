//! The streaming comparer: fed each reference sample with its prediction and the engine's step,
//! it keeps sums, extremes and the slip intervals, and finishes into a [`Comparison`] held to
//! the gates.

use super::comparison::{Comparison, EngineSlide, FeatureRow, Question, SlipComparison};
use super::creep::{Creep, CreepSum};
use super::gates::gates;
use super::spec::{Expectations, SlipThresholds, Tolerances};
use super::verdict::{PathVerdict, VerdictPoints, first_onset, lifted};
use crate::dynamics::{DynSample, Prediction};
use crate::engine::{EngineRun, EngineStep, EngineStop};
use crate::model::Motor;
use crate::series::{Interval, IntervalTracker, overlap_s, total_s};
use crate::trajectory::{PathFeature, Sample};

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
    /// Half the robot's track (wheel centre to the axle midpoint), m: the track 2l is the
    /// default bound on how far off the path it may end ([`CompareInputs::track_m`]).
    pub half_track_m: f64,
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

impl CompareInputs<'_> {
    /// The robot's track (wheel centre to wheel centre), m.
    pub fn track_m(&self) -> f64 {
        2.0 * self.half_track_m
    }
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
        let half_track_m = i.half_track_m;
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

    /// The next compared sample: the reference sample, the model's prediction there and the
    /// engine's step.
    pub fn push(&mut self, reference: &Sample, model: &DynSample, step: &EngineStep) {
        self.push_lift(reference, step);
        for (w, sum) in self.wheels.iter_mut().enumerate() {
            let on = step.slip_speed_mps[w] > self.i.thresholds.threshold_mps(reference.v_mps);
            if on {
                self.last_sliding = Some((step.t_s, step.position_m));
            }
            let state = sum.slip.push(step.t_s, on, || *reference);
            sum.creep.push(step.slip_speed_mps[w], reference, state);
            sum.max_slip_speed_mps = sum.max_slip_speed_mps.max(step.slip_speed_mps[w]);
            sum.max_abs_slip_ratio = sum.max_abs_slip_ratio.max(step.slip_ratio[w].abs());
            sum.torque_residual.push(step.tau_pi_nm[w]);
            sum.eta_difference
                .push(step.eta[w].min(2.0) - model.eta[w].min(2.0));
            sum.applied_vs_feedforward
                .push(step.tau_applied_nm[w] - model.tau_nm[w]);
        }
        for (c, acc) in self.normal_load.iter_mut().enumerate() {
            acc.push(step.normal_n[c] - model.normal_n[c]);
        }
        let off_path_m =
            (step.position_m[0] - reference.x_m).hypot(step.position_m[1] - reference.y_m);
        if self.points.left_path.is_none() && off_path_m > self.i.track_m() {
            self.points.left_path = Some((*reference, self.i.track_m()));
        }
        self.final_position_error_m = off_path_m;
        self.max_path_divergence_m = self.max_path_divergence_m.max(off_path_m);
        let heading_error_rad = step.theta_rad - reference.theta_rad;
        self.final_heading_error_rad = heading_error_rad;
        self.max_heading_divergence_rad =
            self.max_heading_divergence_rad.max(heading_error_rad.abs());
        if self.engine_friction_limit_at_s.is_none() && both_contacts_at_limit(step) {
            self.engine_friction_limit_at_s = Some(step.t_s);
        }
        while let Some(&f) = self.feature_order.get(self.next_feature) {
            if reference.t_s < self.i.features[f].t_s {
                break;
            }
            self.feature_rows[f] = Some(feature_row(&self.i.features[f], model, step));
            self.next_feature += 1;
        }
        self.push_model(reference, model);
        self.last = Some((*reference, *model, *step));
    }

    /// Tracks each engine support's time off the ground; the first to stay off for
    /// `lift_min_s` is the engine's lift, dated from when it left (the casters count only on a
    /// robot whose casters carry load at rest, as in the model's [`lifted`]).
    fn push_lift(&mut self, reference: &Sample, step: &EngineStep) {
        for (c, (air_s, left_at)) in self.airborne.iter_mut().enumerate() {
            if step.normal_n[c] > 0.0 || (c == 2 && self.i.static_loads_n[2] <= 0.0) {
                *air_s = 0.0;
                *left_at = None;
                continue;
            }
            let start = *left_at.get_or_insert(*reference);
            *air_s += self.i.dt_s;
            if self.points.engine_lift.is_none() && *air_s >= self.i.lift_min_s - 1e-12 {
                self.points.engine_lift = Some((c, start));
            }
        }
    }

    /// One reference sample and the model's answer there, with no engine step: the samples after
    /// the engine run stopped, so that the path verdict (the model's tightest point, its slip
    /// onset, a lifted wheel) covers the whole path.
    pub fn push_model(&mut self, reference: &Sample, model: &DynSample) {
        let k = self.n;
        self.n += 1;
        if self.predicted_friction_limit_at_s.is_none() && model.eta[0].max(model.eta[1]) > 1.0 {
            self.predicted_friction_limit_at_s = Some(model.t_s);
        }
        let p = &mut self.points;
        if k == self.i.prediction.max_eta_at.0 {
            p.tightest = Some(*reference);
        }
        if p.predicted_onset.is_none()
            && let Some((w, t)) = self.predicted_onset_at
            && reference.t_s >= t
        {
            p.predicted_onset = Some((w, *reference));
        }
        if p.lift.is_none()
            && let Some(w) = (0..3).find(|&w| lifted(model, w, self.i.static_loads_n[2]))
        {
            p.lift = Some((w, *reference));
        }
        for (w, m) in self.i.motors.iter().enumerate() {
            let Some(step) = m.and_then(|m| m.excess(model.tau_nm[w], model.wheel_speed_radps[w]))
            else {
                continue;
            };
            p.motor_first.get_or_insert((w, *reference, step));
            if p.motor_worst.is_none_or(|(_, _, x)| step.worse_than(&x)) {
                p.motor_worst = Some((w, *reference, step));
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
        cmp.gates = gates(&cmp, i.tolerances, i.expect, i.track_m());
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
