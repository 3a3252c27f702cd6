//! The two verdicts of a run, the path's first: does the robot hold the path (`HOLDS`), slip on
//! it (`SLIPS`: which wheel, from when, where; predicted and engine) or tip (`TIPS`: the
//! model's demand lifts a wheel before any slip); and do model and engine agree within the
//! gates.

use serde::Serialize;

use crate::dynamics::Prediction;
use crate::engine::EngineStep;
use crate::series::Interval;
use crate::trajectory::Sample;

/// What happens to the robot on the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "UPPERCASE")]
pub enum PathOutcome {
    /// Neither the model nor the engine slips, and no wheel lifts.
    #[default]
    Holds,
    /// The model predicts slip or the engine's wheels slip.
    Slips,
    /// The model's demand lifts a driving wheel before (or without) any predicted slip.
    Tips,
}

impl PathOutcome {
    /// `HOLDS`, `SLIPS` or `TIPS`.
    pub fn word(self) -> &'static str {
        match self {
            PathOutcome::Holds => "HOLDS",
            PathOutcome::Slips => "SLIPS",
            PathOutcome::Tips => "TIPS",
        }
    }
}

/// A point of the run: which wheel, when, and where on the path (the reference's arc length and
/// position at that time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PathPoint {
    /// `left` or `right`.
    pub wheel: &'static str,
    /// Time, s.
    pub t_s: f64,
    /// Arc length along the path, m.
    pub s_m: f64,
    /// Position on the path, m.
    pub x_m: f64,
    /// Position on the path, m.
    pub y_m: f64,
}

impl PathPoint {
    fn at(wheel: usize, r: &Sample) -> PathPoint {
        PathPoint {
            wheel: crate::model::WHEEL_NAMES[wheel],
            t_s: r.t_s,
            s_m: r.s_m,
            x_m: r.x_m,
            y_m: r.y_m,
        }
    }

    /// `left wheel at t = 2.290 s, s = 2.05 m, (0.95, 0.61) m`.
    pub fn words(&self) -> String {
        format!(
            "{} wheel at t = {:.3} s, s = {:.2} m, ({:.2}, {:.2}) m",
            self.wheel, self.t_s, self.s_m, self.x_m, self.y_m
        )
    }
}

/// The path's verdict.
#[derive(Debug, Clone, Serialize, Default)]
pub struct PathVerdict {
    /// `HOLDS`, `SLIPS` or `TIPS`.
    pub outcome: PathOutcome,
    /// The model's friction margin 1 − max η (negative: slip predicted).
    pub margin: f64,
    /// The tightest point: where the model's η is largest.
    pub tightest: PathPoint,
    /// The model's η there.
    pub tightest_eta: f64,
    /// The first predicted slip onset (`None`: no slip predicted).
    pub predicted_slip_from: Option<PathPoint>,
    /// The first engine slip onset (`None`: the engine's wheels do not slip).
    pub engine_slip_from: Option<PathPoint>,
    /// Where the model's no-slip motion first lifts a driving wheel (normal load ≤ 0): before
    /// any slip that is `TIPS`; after slip onset it is a remark (the no-slip motion is no
    /// longer what happens, and the engine shows what does).
    pub wheel_lifts_at: Option<PathPoint>,
}

/// The first onset over the two wheels' intervals, with its wheel (the one rule, also behind
/// [`super::Comparison::first_engine_slip_s`]).
pub(super) fn first_onset(intervals: [&[Interval]; 2]) -> Option<(usize, f64)> {
    (0..2)
        .filter_map(|w| intervals[w].first().map(|i| (w, i.start_s)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The reference sample at (or just after) time `t_s`.
fn sample_at(reference: &[Sample], t_s: f64) -> &Sample {
    let k = reference
        .partition_point(|r| r.t_s < t_s)
        .min(reference.len().saturating_sub(1));
    &reference[k]
}

impl PathVerdict {
    /// The verdict of a run from the prediction, the engine's slip intervals per wheel and the
    /// reference (all over the compared samples).
    pub(crate) fn of(
        reference: &[Sample],
        prediction: &Prediction,
        engine_slip: [&[Interval]; 2],
    ) -> PathVerdict {
        if reference.is_empty() {
            return PathVerdict::default();
        }
        let (k, w) = prediction.max_eta_at;
        let k = k.min(reference.len() - 1);
        let predicted = first_onset([&prediction.slip_intervals[0], &prediction.slip_intervals[1]]);
        let engine = first_onset(engine_slip);
        let lift = prediction
            .samples
            .iter()
            .zip(reference)
            .find_map(|(d, r)| (0..2).find(|&w| d.normal_n[w] <= 0.0).map(|w| (w, r)));
        let outcome = match (lift, predicted) {
            (Some((_, r)), p) if p.is_none_or(|(_, t)| r.t_s <= t) => PathOutcome::Tips,
            _ if predicted.is_some() || engine.is_some() => PathOutcome::Slips,
            _ => PathOutcome::Holds,
        };
        let point =
            |o: Option<(usize, f64)>| o.map(|(w, t)| PathPoint::at(w, sample_at(reference, t)));
        PathVerdict {
            outcome,
            margin: prediction.margin(),
            tightest: PathPoint::at(w, &reference[k]),
            tightest_eta: prediction.max_eta,
            predicted_slip_from: point(predicted),
            engine_slip_from: point(engine),
            wheel_lifts_at: lift.map(|(w, r)| PathPoint::at(w, r)),
        }
    }

    /// The path's verdict in one line: `path HOLDS: margin …` / `path SLIPS: …` / `path TIPS: …`
    /// (`critical` adds the critical-speed finding when the run made one).
    pub fn headline(&self, critical: Option<&str>) -> String {
        let mut o = format!("path {}: ", self.outcome.word());
        match self.outcome {
            PathOutcome::Holds => {
                o += &format!(
                    "margin {:.3} (max η {:.3}, tightest at the {})",
                    self.margin,
                    self.tightest_eta,
                    self.tightest.words()
                );
            }
            PathOutcome::Slips => {
                let side = |p: &Option<PathPoint>| {
                    p.as_ref()
                        .map_or("none".to_string(), |p| format!("from the {}", p.words()))
                };
                o += &format!(
                    "predicted {}; engine {}",
                    side(&self.predicted_slip_from),
                    side(&self.engine_slip_from)
                );
                if let Some(l) = &self.wheel_lifts_at {
                    o += &format!(
                        "; after the slip onset the no-slip motion would lift the {} (the engine still runs)",
                        l.words()
                    );
                }
            }
            PathOutcome::Tips => {
                let l = self.wheel_lifts_at.unwrap_or_default();
                o += &format!("the model's demand lifts the {} before any slip", l.words());
                if let Some(e) = &self.engine_slip_from {
                    o += &format!("; engine slip from the {}", e.words());
                }
            }
        }
        if let Some(c) = critical {
            o += &format!("; {c}");
        }
        o
    }
}

/// The contact points' drift below the slip threshold, per wheel: what the engine's wheels
/// slide while no slip interval is open.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Creep {
    /// Distance the contact point slid outside the engine slip intervals, m.
    pub distance_m: f64,
    /// Its mean contact-point speed there, m/s.
    pub mean_speed_mps: f64,
    /// The distance over what the wheel rolled there (the reference's wheel ground speed
    /// |V ∓ l Ω| integrated), 0 when it did not roll.
    pub fraction_of_rolled: f64,
}

impl Creep {
    /// The creep of wheel `w` over `steps` and their `reference` samples (step `dt_s`, half
    /// track `half_track_m`), outside the slip intervals `slip`.
    pub(crate) fn of(
        steps: &[EngineStep],
        reference: &[Sample],
        w: usize,
        slip: &[Interval],
        dt_s: f64,
        half_track_m: f64,
    ) -> Creep {
        let side = if w == 0 { -1.0 } else { 1.0 };
        let (mut distance_m, mut rolled_m, mut n) = (0.0, 0.0, 0usize);
        for (s, r) in steps.iter().zip(reference) {
            if slip.iter().any(|i| s.t_s >= i.start_s && s.t_s <= i.end_s) {
                continue;
            }
            distance_m += s.slip_speed_mps[w].abs() * dt_s;
            rolled_m += (r.v_mps + side * half_track_m * r.omega_radps).abs() * dt_s;
            n += 1;
        }
        Creep {
            distance_m,
            mean_speed_mps: if n > 0 {
                distance_m / (n as f64 * dt_s)
            } else {
                0.0
            },
            fraction_of_rolled: if rolled_m > 0.0 {
                distance_m / rolled_m
            } else {
                0.0
            },
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::DynSample;

    fn reference(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                t_s: k as f64 * 0.1,
                s_m: k as f64 * 0.01,
                x_m: k as f64 * 0.01,
                y_m: 0.0,
                theta_rad: 0.0,
                kappa_1pm: 0.0,
                dkappa_ds_1pm2: 0.0,
                v_mps: 0.1,
                v_dot_mps2: 0.0,
                omega_radps: 0.0,
                omega_dot_radps2: 0.0,
            })
            .collect()
    }

    /// A prediction with slip on the right wheel from `slip_at` and the left wheel's load at
    /// zero from `lift_at` (sample indices).
    fn prediction(n: usize, slip_at: Option<usize>, lift_at: Option<usize>) -> Prediction {
        let r = reference(n);
        let samples: Vec<DynSample> = r
            .iter()
            .enumerate()
            .map(|(k, s)| DynSample {
                t_s: s.t_s,
                tau_nm: [0.0; 2],
                wheel_speed_radps: [0.0; 2],
                wheel_accel_radps2: [0.0; 2],
                longitudinal_n: [0.0; 2],
                lateral_n: [0.0; 2],
                normal_n: if lift_at.is_some_and(|l| k >= l) {
                    [0.0, 20.0, 5.0]
                } else {
                    [10.0, 10.0, 5.0]
                },
                eta: [
                    0.5,
                    if slip_at.is_some_and(|a| k >= a) {
                        1.5
                    } else {
                        0.5
                    },
                ],
            })
            .collect();
        let slip = slip_at.map_or(Vec::new(), |a| {
            vec![Interval {
                start_s: r[a].t_s,
                end_s: r[n - 1].t_s,
            }]
        });
        Prediction {
            samples,
            slip_intervals: [Vec::new(), slip],
            lift_intervals: Vec::new(),
            max_eta: if slip_at.is_some() { 1.5 } else { 0.5 },
            max_eta_at: (slip_at.unwrap_or(3), 1),
            peak_tau_nm: [0.0; 2],
        }
    }

    #[test]
    fn holds_slips_or_tips_by_what_comes_first() {
        let r = reference(10);
        let none: [&[Interval]; 2] = [&[], &[]];
        let v = |slip, lift| PathVerdict::of(&r, &prediction(10, slip, lift), none);
        assert_eq!(v(None, None).outcome, PathOutcome::Holds);
        assert!(
            v(None, None)
                .headline(None)
                .starts_with("path HOLDS: margin 0.500")
        );
        let slips = v(Some(4), None);
        assert_eq!(slips.outcome, PathOutcome::Slips);
        assert_eq!(slips.predicted_slip_from.unwrap().wheel, "right");
        assert_eq!(slips.predicted_slip_from.unwrap().t_s, r[4].t_s);
        // A lift after the slip onset is a remark on SLIPS; before it, the path TIPS.
        let late = v(Some(4), Some(7));
        assert_eq!(late.outcome, PathOutcome::Slips);
        assert!(
            late.headline(None)
                .contains("would lift the left wheel at t = 0.700 s")
        );
        let tips = v(Some(7), Some(4));
        assert_eq!(tips.outcome, PathOutcome::Tips);
        assert_eq!(v(None, Some(4)).outcome, PathOutcome::Tips);
        // Engine slip alone is SLIPS too.
        let engine = [Interval {
            start_s: 0.3,
            end_s: 0.5,
        }];
        let e = PathVerdict::of(&r, &prediction(10, None, None), [&[], &engine]);
        assert_eq!(e.outcome, PathOutcome::Slips);
        assert!(
            e.headline(None)
                .contains("predicted none; engine from the right wheel at t = 0.300 s")
        );
    }
}
