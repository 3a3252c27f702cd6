//! The two verdicts of a run, the path's first: does the robot hold the path (`HOLDS`), slip on
//! it (`SLIPS`: which wheel, from when, where; predicted and engine) or tip (`TIPS`: the
//! model's demand lifts a wheel before any slip) or is lost (`LOST`: the engine's robot leaves
//! the path before any slip, so its drive lost it, not the floor) or asks more than its motors
//! give (`MOTOR-LIMITED`: which motor, when, where, by how much); and do model and engine agree
//! within the gates.

use serde::Serialize;

use crate::dynamics::Prediction;
use crate::model::MotorExcess;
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
    /// The model's demand lifts a driving wheel, or every caster, before (or without) any
    /// predicted slip.
    Tips,
    /// The engine's robot leaves the path (its axle midpoint farther from the reference than
    /// the stated bound, [`PathVerdict::lost_path_bound_m`]) before any slip onset, predicted or
    /// engine: its drive (the controller, the motors) lost the path, not the floor.
    Lost,
    /// The model's demand on a wheel exceeds its motor's torque–speed line (or its no-load
    /// speed) before any slip onset or departure from the path.
    #[serde(rename = "MOTOR_LIMITED")]
    MotorLimited,
}

impl PathOutcome {
    /// `HOLDS`, `SLIPS` or `TIPS`.
    pub fn word(self) -> &'static str {
        match self {
            PathOutcome::Holds => "HOLDS",
            PathOutcome::Slips => "SLIPS",
            PathOutcome::Tips => "TIPS",
            PathOutcome::Lost => "LOST",
            PathOutcome::MotorLimited => "MOTOR-LIMITED",
        }
    }
}

/// The supports a path point names: the two wheels, and the casters together.
const SUPPORT_NAMES: [&str; 3] = ["left", "right", "casters"];

/// A point of the run: which wheel, when, and where on the path (the reference's arc length and
/// position at that time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PathPoint {
    /// `left` or `right`; for a lift, also `casters` (every caster off the ground: the robot
    /// pitches onto its wheels).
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
    /// The point of the support `wheel` (0 left, 1 right, 2 the casters together) at `r`.
    fn at(wheel: usize, r: &Sample) -> PathPoint {
        PathPoint {
            wheel: SUPPORT_NAMES[wheel.min(2)],
            t_s: r.t_s,
            s_m: r.s_m,
            x_m: r.x_m,
            y_m: r.y_m,
        }
    }

    /// `left wheel at t = 2.290 s, s = 2.05 m, (0.95, 0.61) m` (`casters at …`).
    pub fn words(&self) -> String {
        let what = if self.wheel == SUPPORT_NAMES[2] {
            self.wheel.to_string()
        } else {
            format!("{} wheel", self.wheel)
        };
        format!("{what} at {}", self.place_words())
    }

    /// `t = 2.290 s, s = 2.05 m, (0.95, 0.61) m`.
    pub fn place_words(&self) -> String {
        format!(
            "t = {:.3} s, s = {:.2} m, ({:.2}, {:.2}) m",
            self.t_s, self.s_m, self.x_m, self.y_m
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
    /// Where the model's no-slip motion first lifts a driving wheel, or every caster (the robot
    /// pitches onto its wheels; normal load ≤ 0): before
    /// any slip that is `TIPS`; after slip onset it is a remark (the no-slip motion is no
    /// longer what happens, and the engine shows what does).
    pub wheel_lifts_at: Option<PathPoint>,
    /// Where the engine's robot first lifts a wheel, or every caster, off its ground for
    /// `engine.max_airborne_s` (dated from when it left): before any engine slip that is `TIPS`,
    /// after it a remark.
    pub engine_lifts_at: Option<PathPoint>,
    /// Where the engine's robot first was farther from the reference than
    /// [`PathVerdict::lost_path_bound_m`] (the reference's point at that time; `wheel` is
    /// `robot`): before any slip onset that is `LOST`.
    pub engine_left_path_at: Option<PathPoint>,
    /// The bound on the engine's distance from the reference that counts as leaving the path, m:
    /// the robot's track 2l (the default path-divergence bound), or less when the run was
    /// stopped at `engine.abort_divergence_m`.
    pub lost_path_bound_m: f64,
    /// Where the model's demand first exceeds a wheel's motor (`None`: never, or no motors).
    pub motor_limit_at: Option<PathPoint>,
    /// What it asked there and what the motor gives.
    pub motor_excess_first: Option<MotorExcess>,
    /// The largest excess over the path (torque beyond the line), where it is.
    pub motor_excess_worst: Option<(PathPoint, MotorExcess)>,
}

/// The largest |engine − model| tipping onset at which the two agree, s: a lift is a transient
/// of the contact stiffness and the suspension of the load, so the engine's support leaves the
/// ground up to a few tens of milliseconds from where the model's normal load crosses zero.
pub const TIP_ONSET_WINDOW_S: f64 = 0.2;

impl PathVerdict {
    /// Whether the model tips: its demand lifts a support before any predicted slip.
    pub fn model_tips(&self) -> bool {
        self.wheel_lifts_at
            .is_some_and(|l| self.predicted_slip_from.is_none_or(|p| l.t_s <= p.t_s))
    }

    /// Whether the engine's robot tips: it lifts a support before any engine slip.
    pub fn engine_tips(&self) -> bool {
        self.engine_lifts_at
            .is_some_and(|l| self.engine_slip_from.is_none_or(|p| l.t_s <= p.t_s))
    }
}

/// The first onset over the two wheels' intervals, with its wheel (the one rule, also behind
/// [`super::Comparison::first_engine_slip_s`]).
pub(super) fn first_onset(intervals: [&[Interval]; 2]) -> Option<(usize, f64)> {
    (0..2)
        .filter_map(|w| intervals[w].first().map(|i| (w, i.start_s)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The reference sample at (or just after) time `t_s`.
#[cfg(test)]
fn sample_at(reference: &[Sample], t_s: f64) -> &Sample {
    let k = reference
        .partition_point(|r| r.t_s < t_s)
        .min(reference.len().saturating_sub(1));
    &reference[k]
}

/// The reference samples a path verdict points at, found as the compared samples go by.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct VerdictPoints {
    /// Where η is largest (the prediction's `max_eta_at`, or the last compared sample when the
    /// run stopped before it).
    pub(crate) tightest: Option<Sample>,
    /// The first predicted slip: its wheel and the sample at (or just after) its start.
    pub(crate) predicted_onset: Option<(usize, Sample)>,
    /// The first engine slip: its wheel and the sample at its start.
    pub(crate) engine_onset: Option<(usize, Sample)>,
    /// The first sample where the model lifts a wheel or every caster, and which (0, 1; 2 the
    /// casters).
    pub(crate) lift: Option<(usize, Sample)>,
    /// The sample where the engine's first lift began (a support off the ground for
    /// `engine.max_airborne_s`), and which support.
    pub(crate) engine_lift: Option<(usize, Sample)>,
    /// The first sample where the engine's robot is off the path by more than the bound, and
    /// the bound, m.
    pub(crate) left_path: Option<(Sample, f64)>,
    /// The first and the largest motor excess of the model's demand: wheel, sample, excess.
    pub(crate) motor_first: Option<(usize, Sample, MotorExcess)>,
    pub(crate) motor_worst: Option<(usize, Sample, MotorExcess)>,
}

impl PathVerdict {
    /// The verdict of a run from the prediction and the samples it points at (`None` for a run
    /// that compared no sample).
    pub(crate) fn from_points(prediction: &Prediction, p: Option<VerdictPoints>) -> PathVerdict {
        let Some(p) = p else {
            return PathVerdict::default();
        };
        let (_, w) = prediction.max_eta_at;
        let before = |t_s: f64, o: Option<(usize, Sample)>| o.is_none_or(|(_, x)| t_s < x.t_s);
        let lost = p.left_path.is_some_and(|(r, _)| {
            before(r.t_s, p.predicted_onset) && before(r.t_s, p.engine_onset)
        });
        let motor_first = p.motor_first.is_some_and(|(_, r, _)| {
            let not_after = |o: Option<(usize, Sample)>| o.is_none_or(|(_, x)| r.t_s <= x.t_s);
            not_after(p.predicted_onset)
                && not_after(p.engine_onset)
                && p.left_path.is_none_or(|(x, _)| r.t_s <= x.t_s)
        });
        let point = |o: Option<(usize, Sample)>| o.map(|(w, r)| PathPoint::at(w, &r));
        let mut v = PathVerdict {
            outcome: PathOutcome::Holds,
            margin: prediction.margin(),
            tightest: p.tightest.map(|r| PathPoint::at(w, &r)).unwrap_or_default(),
            tightest_eta: prediction.max_eta,
            predicted_slip_from: point(p.predicted_onset),
            engine_slip_from: point(p.engine_onset),
            wheel_lifts_at: point(p.lift),
            engine_lifts_at: point(p.engine_lift),
            engine_left_path_at: p.left_path.map(|(r, _)| PathPoint {
                wheel: "robot",
                ..PathPoint::at(0, &r)
            }),
            lost_path_bound_m: p.left_path.map_or(0.0, |(_, b)| b),
            motor_limit_at: p.motor_first.map(|(w, r, _)| PathPoint::at(w, &r)),
            motor_excess_first: p.motor_first.map(|(_, _, e)| e),
            motor_excess_worst: p.motor_worst.map(|(w, r, e)| (PathPoint::at(w, &r), e)),
        };
        v.outcome = if v.model_tips() || v.engine_tips() {
            PathOutcome::Tips
        } else if motor_first {
            PathOutcome::MotorLimited
        } else if lost {
            PathOutcome::Lost
        } else if p.predicted_onset.is_some() || p.engine_onset.is_some() {
            PathOutcome::Slips
        } else {
            PathOutcome::Holds
        };
        v
    }

    /// [`PathVerdict::from_points`] over stored samples: the prediction, the engine's slip
    /// intervals per wheel and the reference (all over the compared samples).
    #[cfg(test)]
    pub(crate) fn of(
        reference: &[Sample],
        prediction: &Prediction,
        engine_slip: [&[Interval]; 2],
    ) -> PathVerdict {
        if reference.is_empty() {
            return PathVerdict::default();
        }
        let k = prediction.max_eta_at.0.min(reference.len() - 1);
        let at = |o: Option<(usize, f64)>| o.map(|(w, t)| (w, *sample_at(reference, t)));
        let lift = prediction.samples.iter().zip(reference).find_map(|(d, r)| {
            (0..3)
                .find(|&w| lifted(d, w, prediction.samples[0].normal_n[2]))
                .map(|w| (w, *r))
        });
        let points = VerdictPoints {
            tightest: Some(reference[k]),
            predicted_onset: at(first_onset([
                &prediction.slip_intervals[0],
                &prediction.slip_intervals[1],
            ])),
            engine_onset: at(first_onset(engine_slip)),
            lift,
            engine_lift: None,
            left_path: None,
            motor_first: None,
            motor_worst: None,
        };
        PathVerdict::from_points(prediction, Some(points))
    }

    /// The path's verdict in one line: `path HOLDS: margin …` / `path SLIPS: …` / `path TIPS: …`
    /// (`critical` adds the critical-speed finding when the run made one).
    pub fn headline(&self, critical: Option<&str>) -> String {
        let mut o = format!("path {}: ", self.outcome.word());
        match self.outcome {
            PathOutcome::Holds if self.margin < 0.0 => {
                o += &format!(
                    "at the friction limit, not past it: max η {:.3} at the {}, but the slide that over-demand predicts stays below the slip threshold",
                    self.tightest_eta,
                    self.tightest.words()
                );
            }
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
                if let Some(e) = &self.engine_lifts_at {
                    o += &format!(
                        "; after its slip the engine's robot lifts the {}",
                        e.words()
                    );
                }
            }
            PathOutcome::MotorLimited => {
                o += &self.motor_words();
                o += &format!(
                    " (model margin {:.3}, max η {:.3})",
                    self.margin, self.tightest_eta
                );
                if let Some(e) = &self.engine_slip_from {
                    o += &format!("; engine slip from the {}", e.words());
                }
            }
            PathOutcome::Lost => {
                let at = self.engine_left_path_at.unwrap_or_default();
                o += &format!(
                    "the engine's robot left the path (farther than {:.3} m from the reference) at {}, before any slip: the drive lost it (its controller, its motors or the torques it was given), not the floor (model margin {:.3}, max η {:.3})",
                    self.lost_path_bound_m,
                    at.place_words(),
                    self.margin,
                    self.tightest_eta
                );
                if let Some(e) = &self.engine_slip_from {
                    o += &format!("; engine slip afterwards, from the {}", e.words());
                }
            }
            PathOutcome::Tips => {
                o += &match self.wheel_lifts_at.filter(|_| self.model_tips()) {
                    Some(l) => {
                        format!("the model's demand lifts the {} before any slip", l.words())
                    }
                    None => "the model's demand lifts no support before its slip".to_string(),
                };
                match self.engine_lifts_at {
                    Some(e) if self.engine_tips() => {
                        o += &format!("; the engine's robot lifts the {}", e.words());
                        if let Some(m) = self.wheel_lifts_at.filter(|_| self.model_tips()) {
                            o += &format!(" ({:+.3} s from the model's)", e.t_s - m.t_s);
                        }
                    }
                    Some(e) => {
                        o += &format!(
                            "; the engine's robot slips first and lifts the {} after",
                            e.words()
                        )
                    }
                    None => o += "; the engine's robot lifts no support",
                }
                if let Some(e) = &self.engine_slip_from {
                    o += &format!("; engine slip from the {}", e.words());
                }
            }
        }
        if self.outcome != PathOutcome::MotorLimited && self.motor_limit_at.is_some() {
            o += &format!("; later {}", self.motor_words());
        }
        if let Some(c) = critical {
            o += &format!("; {c}");
        }
        o
    }

    /// `the demand exceeds the right motor at t = …: asks … N m at … rad/s where it gives …;
    /// worst … N m beyond at t = …` (empty without a motor excess).
    pub fn motor_words(&self) -> String {
        let (Some(at), Some(first)) = (self.motor_limit_at, self.motor_excess_first) else {
            return String::new();
        };
        let mut o = format!(
            "the demand exceeds the {} motor at {}: it {}",
            at.wheel,
            at.place_words(),
            first.words()
        );
        if let Some((w, e)) = &self.motor_excess_worst {
            o += &format!(
                "; worst {:.3} N m beyond its line and {:.2} rad/s past its no-load speed, the {} motor at {}",
                e.torque_beyond_nm,
                e.speed_beyond_radps,
                w.wheel,
                w.place_words()
            );
        }
        o
    }
}

/// Whether the model's sample `d` lifts the support `w` (0, 1 the wheels; 2 the casters
/// together, which count only on a robot whose casters carry load at rest,
/// `static_caster_load_n` > 0: a robot without casters balances on its wheels by design).
pub(crate) fn lifted(d: &crate::dynamics::DynSample, w: usize, static_caster_load_n: f64) -> bool {
    d.normal_n[w] <= 0.0 && (w < 2 || static_caster_load_n > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::creep::tests::reference;
    use crate::dynamics::DynSample;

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
            friction_limit_at_s: slip_at.map(|a| r[a].t_s),
            max_slide_mps: [0.0; 2],
            max_eta: if slip_at.is_some() { 1.5 } else { 0.5 },
            max_eta_at: (slip_at.unwrap_or(3), 1),
            tightest: None,
            peak_tau_nm: [0.0; 2],
            first_non_finite: None,
        }
    }

    #[test]
    fn a_robot_off_the_path_before_any_slip_is_lost_and_a_motor_excess_before_it_names_the_motor() {
        let r = reference(10);
        let points = |slip_at: Option<usize>, off_at: usize, motor_at: Option<usize>| {
            let p = prediction(10, slip_at, None);
            let excess = MotorExcess {
                demand_nm: 2.0,
                available_nm: 1.5,
                speed_radps: 9.0,
                no_load_speed_radps: 10.0,
                torque_beyond_nm: 0.5,
                speed_beyond_radps: 0.0,
            };
            let v = VerdictPoints {
                tightest: Some(r[3]),
                predicted_onset: slip_at.map(|k| (1, r[k])),
                left_path: Some((r[off_at], 0.3)),
                motor_first: motor_at.map(|k| (0, r[k], excess)),
                motor_worst: motor_at.map(|k| (0, r[k], excess)),
                ..VerdictPoints::default()
            };
            PathVerdict::from_points(&p, Some(v))
        };
        let lost = points(None, 5, None);
        assert_eq!(lost.outcome, PathOutcome::Lost);
        let words = lost.headline(None);
        assert!(
            words.starts_with("path LOST: the engine's robot left the path (farther than 0.300 m")
                && words.contains("t = 0.500 s"),
            "{words}"
        );
        // Off the path after the slip onset: the floor lost it.
        assert_eq!(points(Some(4), 5, None).outcome, PathOutcome::Slips);
        assert_eq!(points(Some(6), 5, None).outcome, PathOutcome::Lost);
        // A motor excess before both: MOTOR-LIMITED, naming the motor, when and by how much.
        let motor = points(Some(6), 5, Some(2));
        assert_eq!(motor.outcome, PathOutcome::MotorLimited);
        let words = motor.headline(None);
        assert!(
            words.starts_with(
                "path MOTOR-LIMITED: the demand exceeds the left motor at t = 0.200 s"
            ) && words.contains("asks 2.000 N m at 9.00 rad/s where it gives 1.500 N m"),
            "{words}"
        );
        // After the slip onset it is a remark.
        let late = points(Some(1), 5, Some(2));
        assert_eq!(late.outcome, PathOutcome::Slips);
        assert!(
            late.headline(None)
                .contains("; later the demand exceeds the left motor")
        );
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
        // Every caster off the ground (the robot pitching onto its wheels: a TurtleBot3 Burger
        // braking on its friction-limited profile) tips the path too; a robot with no load on
        // casters at rest balances on its wheels by design and does not.
        let mut pitched = prediction(10, None, None);
        for d in &mut pitched.samples[5..] {
            d.normal_n = [12.5, 12.5, 0.0];
        }
        let onto_wheels = PathVerdict::of(&r, &pitched, none);
        assert_eq!(onto_wheels.outcome, PathOutcome::Tips);
        assert!(
            onto_wheels
                .headline(None)
                .contains("lifts the casters at t = 0.500 s"),
            "{}",
            onto_wheels.headline(None)
        );
        for d in &mut pitched.samples {
            d.normal_n[2] = 0.0;
        }
        assert_eq!(
            PathVerdict::of(&r, &pitched, none).outcome,
            PathOutcome::Holds
        );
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
