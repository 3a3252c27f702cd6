//! Engine against engine: the third verdict of `--confirm`. The same scenario (the same robot,
//! commands and start) run on two backends; do the two contact models agree on slip (whether,
//! when it starts, which intervals), on the loads (normal and lateral force per wheel) and on the
//! path (final position)? Each tolerance is stated here, with what it was set against
//! (docs/mujoco.md has the measured figures on every shipped scenario).

use serde::Serialize;

use crate::engine::{Backend, EngineRun};
use crate::series::{Interval, overlap_s, total_s};

use super::Comparison;

/// Largest difference of the two engines' first slip onsets, s (when both slip). A slip onset
/// is a threshold crossing of the slip speed: the engines' contact softness differs (MuJoCo's
/// soft contact creeps inside the cone), which shifts a crossing by a few steps of a rising
/// slip, not by a tenth of a second.
pub const MAX_ONSET_DIFFERENCE_S: f64 = 0.1;

/// Largest difference of the two engines' slide ends (the last step a wheel slid faster than
/// the slip threshold, when both slide and both grip again), s: like the onset, the end is a
/// threshold crossing of a slip speed, here a falling one.
pub const MAX_SLIDE_END_DIFFERENCE_S: f64 = MAX_ONSET_DIFFERENCE_S;

/// Least intersection-over-union of the two engines' slip time per wheel (when either slips).
pub const MIN_SLIP_IOU: f64 = 0.7;

/// Largest RMS difference of a support's normal force over the run, as a fraction of the
/// robot's weight.
pub const MAX_NORMAL_RMS_FRACTION_OF_WEIGHT: f64 = 0.02;

/// Largest RMS difference of a wheel's lateral friction force, as a fraction of the weight.
pub const MAX_LATERAL_RMS_FRACTION_OF_WEIGHT: f64 = 0.02;

/// Largest distance between the two engines' final positions: this fraction of the distance
/// driven, at least [`MIN_FINAL_POSITION_DIFFERENCE_M`].
pub const MAX_FINAL_POSITION_DIFFERENCE_FRACTION: f64 = 0.01;

/// The floor of the final-position tolerance, m (a short path's rounding).
pub const MIN_FINAL_POSITION_DIFFERENCE_M: f64 = 0.01;

/// One engine-against-engine gate.
#[derive(Debug, Clone, Serialize)]
pub struct ConfirmGate {
    /// Metric name.
    pub metric: String,
    /// The measured value (boolean gates: 1 = true).
    pub value: f64,
    /// The limit, in words.
    pub limit: String,
    /// Whether it holds.
    pub pass: bool,
}

/// One wheel's slip, engine against engine.
#[derive(Debug, Clone, Serialize)]
pub struct WheelConfirm {
    /// `left` or `right`.
    pub wheel: &'static str,
    /// The first engine's slip intervals.
    pub first: Vec<Interval>,
    /// The second engine's slip intervals.
    pub second: Vec<Interval>,
    /// Intersection over union of their slip time (`None` when neither slips).
    pub iou: Option<f64>,
    /// Second engine's first onset minus the first engine's, s (`None` unless both slip).
    pub onset_difference_s: Option<f64>,
    /// RMS over the common steps of the difference of the normal force, N.
    pub normal_rms_difference_n: f64,
    /// RMS of the difference of the lateral friction force, N.
    pub lateral_rms_difference_n: f64,
    /// RMS of the difference of the longitudinal friction force, N.
    pub longitudinal_rms_difference_n: f64,
    /// RMS of the difference of η.
    pub eta_rms_difference: f64,
}

/// The third verdict: do the two engines agree?
#[derive(Debug, Clone, Serialize)]
pub struct Confirmation {
    /// The two backends (the scenario's own first).
    pub engines: [Backend; 2],
    /// Whether each engine slipped.
    pub engine_slip: [bool; 2],
    /// Per wheel.
    pub wheels: [WheelConfirm; 2],
    /// The end of the span both runs cover, s: the earlier stop when one engine stopped before
    /// the other (`engine.abort_divergence_m`, or a wheel spinning past what one engine
    /// resolves); every figure here is over `[0, common_end_s]`.
    pub common_end_s: f64,
    /// RMS difference of the casters' summed normal force, N.
    pub caster_normal_rms_difference_n: f64,
    /// Distance between the two engines' final positions, m.
    pub final_position_difference_m: f64,
    /// Largest distance between the two engines' positions at the same step, m.
    pub max_position_difference_m: f64,
    /// Each engine's final position error against the reference, m.
    pub final_position_error_m: [f64; 2],
    /// Each engine's slide end (`comparison.engine_slide.to_s`), s, when it slid.
    pub slide_end_s: [Option<f64>; 2],
    /// Each engine's stepping rate, steps per second of wall time.
    pub steps_per_s: [f64; 2],
    /// The gates.
    pub gates: Vec<ConfirmGate>,
    /// Every gate holds.
    pub agree: bool,
}

impl Confirmation {
    /// One line: `engines AGREE (n gates hold)` or the failing gates.
    pub fn words(&self) -> String {
        let name = |b: Backend| match b {
            Backend::Rapier => "rapier",
            Backend::Mujoco => "MuJoCo",
        };
        let pair = format!("{} and {}", name(self.engines[0]), name(self.engines[1]));
        if self.agree {
            format!("{pair} AGREE ({} gates hold)", self.gates.len())
        } else {
            let failed: Vec<String> = self
                .gates
                .iter()
                .filter(|g| !g.pass)
                .map(|g| format!("{} = {:.4} not {}", g.metric, g.value, g.limit))
                .collect();
            format!("{pair} DISAGREE: {}", failed.join("; "))
        }
    }
}

/// The two runs of one scenario compared: `first` on `engines[0]`, `second` on `engines[1]`,
/// each with its comparison against the analytic side; `weight_n` the robot's weight and
/// `length_m` the distance driven (the path's length; a spin's 0). The force differences are
/// over the two runs' kept steps: every step up to
/// [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES), one in `stride` in a longer run.
pub fn confirm(
    engines: [Backend; 2],
    first: (&EngineRun, &Comparison),
    second: (&EngineRun, &Comparison),
    weight_n: f64,
    length_m: f64,
) -> Confirmation {
    let (ea, ca) = first;
    let (eb, cb) = second;
    let n = ea.steps.len().min(eb.steps.len());
    let common_end_s = n.checked_sub(1).map_or(0.0, |k| ea.steps[k].t_s);
    let cut = ea.steps.len() != eb.steps.len();
    let within = |xs: &[Interval]| -> Vec<Interval> {
        xs.iter()
            .filter(|x| x.start_s <= common_end_s)
            .map(|x| Interval {
                start_s: x.start_s,
                end_s: x.end_s.min(common_end_s),
            })
            .collect()
    };
    // A run cut short slips over the common span if any of its slip intervals starts in it.
    let slips = |c: &Comparison| {
        if cut {
            c.slip.iter().any(|w| !within(&w.engine).is_empty())
        } else {
            c.engine_slip
        }
    };
    let engine_slip = [slips(ca), slips(cb)];
    let diff_rms = |get: &dyn Fn(&crate::engine::EngineStep) -> f64| -> f64 {
        if n == 0 {
            return 0.0;
        }
        let s: f64 = (0..n)
            .map(|k| (get(&ea.steps[k]) - get(&eb.steps[k])).powi(2))
            .sum();
        (s / n as f64).sqrt()
    };
    let wheels = [0, 1].map(|i| {
        let (a, b) = (within(&ca.slip[i].engine), within(&cb.slip[i].engine));
        let union = total_s(&a) + total_s(&b) - overlap_s(&a, &b);
        let iou = (!a.is_empty() || !b.is_empty())
            .then(|| overlap_s(&a, &b) / union.max(f64::MIN_POSITIVE));
        let onset = match (a.first(), b.first()) {
            (Some(x), Some(y)) => Some(y.start_s - x.start_s),
            _ => None,
        };
        WheelConfirm {
            wheel: ca.slip[i].wheel,
            first: a,
            second: b,
            iou,
            onset_difference_s: onset,
            normal_rms_difference_n: diff_rms(&|s| s.normal_n[i]),
            lateral_rms_difference_n: diff_rms(&|s| s.friction_lateral_n[i]),
            longitudinal_rms_difference_n: diff_rms(&|s| s.friction_longitudinal_n[i]),
            eta_rms_difference: diff_rms(&|s| s.eta[i]),
        }
    });
    let caster = diff_rms(&|s| s.normal_n[2]);
    let dist = |k: usize| {
        let (p, q) = (ea.steps[k].position_m, eb.steps[k].position_m);
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    let final_diff = n.checked_sub(1).map_or(0.0, dist);
    let max_diff = (0..n).map(dist).fold(0.0, f64::max);
    let rate = |e: &EngineRun| e.step_count as f64 / e.wall_s.max(f64::MIN_POSITIVE);

    let mut gates = vec![ConfirmGate {
        metric: "engine_slip_same".into(),
        value: f64::from(u8::from(engine_slip[0] == engine_slip[1])),
        limit: "== true".into(),
        pass: engine_slip[0] == engine_slip[1],
    }];
    for w in &wheels {
        if let Some(d) = w.onset_difference_s {
            gates.push(at_most(
                format!("slip_onset_difference_s_{}", w.wheel),
                d.abs(),
                MAX_ONSET_DIFFERENCE_S,
            ));
        }
        if let Some(iou) = w.iou {
            gates.push(ConfirmGate {
                metric: format!("slip_iou_{}", w.wheel),
                value: iou,
                limit: format!(">= {MIN_SLIP_IOU}"),
                pass: iou >= MIN_SLIP_IOU,
            });
        }
        gates.push(at_most(
            format!("normal_rms_difference_n_{}", w.wheel),
            w.normal_rms_difference_n,
            MAX_NORMAL_RMS_FRACTION_OF_WEIGHT * weight_n,
        ));
        gates.push(at_most(
            format!("lateral_rms_difference_n_{}", w.wheel),
            w.lateral_rms_difference_n,
            MAX_LATERAL_RMS_FRACTION_OF_WEIGHT * weight_n,
        ));
    }
    gates.push(at_most(
        "normal_rms_difference_n_casters".into(),
        caster,
        MAX_NORMAL_RMS_FRACTION_OF_WEIGHT * weight_n,
    ));
    gates.push(at_most(
        "final_position_difference_m".into(),
        final_diff,
        (MAX_FINAL_POSITION_DIFFERENCE_FRACTION * length_m).max(MIN_FINAL_POSITION_DIFFERENCE_M),
    ));
    let slide_end_s = [ca, cb].map(|c| {
        c.engine_slide
            .filter(|sl| sl.grips_again && sl.to_s <= common_end_s)
            .map(|sl| sl.to_s)
    });
    if let [Some(a), Some(b)] = slide_end_s {
        gates.push(at_most(
            "slide_end_difference_s".into(),
            (b - a).abs(),
            MAX_SLIDE_END_DIFFERENCE_S,
        ));
    }
    let agree = gates.iter().all(|g| g.pass);
    Confirmation {
        slide_end_s,
        engines,
        engine_slip,
        wheels,
        common_end_s,
        caster_normal_rms_difference_n: caster,
        final_position_difference_m: final_diff,
        max_position_difference_m: max_diff,
        final_position_error_m: [ca.final_position_error_m, cb.final_position_error_m],
        steps_per_s: [rate(ea), rate(eb)],
        gates,
        agree,
    }
}

fn at_most(metric: String, value: f64, limit: f64) -> ConfirmGate {
    ConfirmGate {
        metric,
        value,
        limit: format!("<= {limit:.4}"),
        pass: value <= limit,
    }
}
