//! The check's gates: the path's (declared or undeclared slip, leaving the path, the default
//! off-path and creep bounds), the set tolerances (one walk of [`TOLERANCES`]), the slip
//! agreement and the tipping.

use super::comparison::{Comparison, DEFAULT_MAX_CREEP_FRACTION, Gate, Question, worst};
use super::spec::{Expectations, Held, TOLERANCES, Tolerances};
use super::verdict::{PathOutcome, TIP_ONSET_WINDOW_S};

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
    pub(super) fn noted(mut self, note: &str) -> Gate {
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

/// The check's gates: the path's (declared or undeclared slip, the default off-path and creep
/// bounds), then the set tolerances, the slip timing and the agreement.
pub(super) fn gates(c: &Comparison, t: &Tolerances, e: &Expectations, track_m: f64) -> Vec<Gate> {
    let mut out = expectation_gates(c, e);
    out.extend(default_path_gates(c, t, e, track_m));
    out.extend(tolerance_gates(c, t));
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
        None => Gate::at_most("creep_fraction", creep, DEFAULT_MAX_CREEP_FRACTION).noted(&format!(
            "default: {} % of the distance rolled",
            crate::units::fmt_num(100.0 * DEFAULT_MAX_CREEP_FRACTION)
        )),
    };
    out.push(gate.about_path());
    out
}

/// One gate per set tolerance that the table gates itself ([`TOLERANCES`], in its order: the
/// upper bounds on measured quantities, then the slip onset and overlap), when its metric is
/// measurable in this run (some wheel slips on both sides for the onset, on either side for
/// the overlap); unset ones make none.
fn tolerance_gates(c: &Comparison, t: &Tolerances) -> Vec<Gate> {
    TOLERANCES
        .iter()
        .filter_map(|row| {
            let limit = (row.limit)(t)?;
            match row.held {
                Held::AtMost(value) => Some(Gate::at_most(row.metric, value(c)?, limit)),
                Held::AtLeast(value) => Some(Gate::at_least(row.metric, value(c)?, limit)),
                Held::WithThePath => None,
            }
        })
        .collect()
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
    use crate::compare::PathVerdict;
    use crate::compare::comparison::{SlipComparison, worst_onset_error_s};
    use crate::series::Interval;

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
        // No engine slip is written as −1 s, outside any window (a window starts at 0 or later).
        let expect = Expectations {
            engine_slip_onset_window_s: Some([0.0, 2.0]),
            ..Expectations::default()
        };
        let onset = expectation_gates(&Comparison::default(), &expect)
            .into_iter()
            .find(|g| g.metric == "engine_slip_onset_s")
            .unwrap();
        assert_eq!((onset.value, onset.pass), (-1.0, false));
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
