//! The findings' shared pieces: the runs they make, numbers in words, sentences chosen from the
//! numbers they summarise, and [`claim`], the sentence whose premise is asserted.

use std::path::Path;

use crate::engine::EngineStep;
use crate::error::Result;
use crate::pipeline::{RunResult, run_scenario};
use crate::scenario::Scenario;

pub(super) fn load(root: &Path, name: &str) -> Result<Scenario> {
    Scenario::load(&root.join(format!("{name}.toml")))
}

pub(super) fn run(root: &Path, name: &str) -> Result<RunResult> {
    run_scenario(&load(root, name)?, |_, _| {})
}

pub(super) fn mps(v: Option<f64>) -> String {
    v.map_or("none".into(), |v| format!("{v:.3} m/s"))
}

/// A scenario's `engine.abort_divergence_m`, m.
pub(super) fn fmt_limit(limit_m: Option<f64>) -> String {
    limit_m.map_or("(no limit)".into(), |m| format!("{m}"))
}

/// Size of the step in `f` across time `t`: the change over the two samples around it (to be
/// set against [`median_step`], to tell a jump from smooth change).
pub(super) fn jump_at(t_s: &[f64], f: &[f64], t: f64) -> f64 {
    let k = t_s.partition_point(|x| *x < t).clamp(1, f.len() - 1);
    (f[k] - f[k - 1]).abs()
}

/// The median step size of `f` over the run.
pub(super) fn median_step(f: &[f64]) -> f64 {
    let mut d: Vec<f64> = f.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

/// Who slips, in words, from the two sides' verdicts.
pub(super) fn slip_words(predicted: bool, engine: bool) -> &'static str {
    match (predicted, engine) {
        (false, false) => "**no slip on either side**",
        (true, true) => "**slip on both sides**",
        (true, false) => "**slip predicted, none in the engine**",
        (false, true) => "**slip in the engine, none predicted**",
    }
}

/// What the two sides' slip verdicts say together, for a run whose model reading is in doubt.
pub(super) fn both_sides_words(predicted: bool, engine: bool) -> &'static str {
    match (predicted, engine) {
        (false, true) => {
            "predicts no slip, so the two sides disagree completely: this reading of the paper's model cannot produce its own trajectory"
        }
        (true, true) => "predicts slip too, so both sides agree that this reading slips",
        (true, false) => {
            "predicts slip while the engine's wheels hold, so the two sides disagree the other way round"
        }
        (false, false) => {
            "predicts no slip either: the two sides agree that this reading does not make the wheels slip, but neither follows the trajectory the torques were computed for"
        }
    }
}

/// Whether the engine's wheels slip, in words (`still reports no slip` / `slips`).
pub(super) fn engine_slip_words(engine: bool) -> &'static str {
    if engine {
        "does slip"
    } else {
        "still reports no slip"
    }
}

/// A sentence whose premise `holds` is asserted: `sentence` when it holds, else an error that
/// stops the generation and names the premise.
pub(super) fn claim<'a>(holds: bool, sentence: &'a str, premise: &str) -> Result<&'a str> {
    if holds {
        Ok(sentence)
    } else {
        Err(crate::Error::invalid(
            Path::new("docs/findings.md"),
            "findings",
            format!(
                "the sentence \"{sentence}\" no longer follows from the runs ({premise}): rewrite it"
            ),
        ))
    }
}

/// The motion phase of a sample with acceleration `v_dot_mps2`, in words.
pub(super) fn phase(v_dot_mps2: f64) -> &'static str {
    if v_dot_mps2 > 0.0 {
        "start-up acceleration"
    } else if v_dot_mps2 < 0.0 {
        "final braking"
    } else {
        "cruise"
    }
}

/// What the PI's residual torque says about the feed-forward torques: below 1 % of the peak
/// torque they are what the contact model needs.
pub(super) fn residual_words(residual_nm: f64, peak_tau_nm: [f64; 2]) -> &'static str {
    if residual_nm < 0.01 * peak_tau_nm[0].max(peak_tau_nm[1]) {
        ", under 1 % of the peak torque, so the feed-forward torques are what the contact model needs"
    } else {
        ", 1 % of the peak torque or more: the feed-forward torques miss part of what the contact model needs"
    }
}

/// The reference's yaw rate per sample, rad/s.
pub(super) fn omega_radps(r: &RunResult) -> Vec<f64> {
    r.analytic
        .reference
        .samples
        .iter()
        .map(|s| s.omega_radps)
        .collect()
}

/// The largest change of `f` from one sample to the next.
pub(super) fn max_step(f: &[f64]) -> f64 {
    f.windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
}

/// The larger friction use η of the two wheels, worst over the steps.
pub(super) fn max_engine_eta(steps: &[EngineStep]) -> f64 {
    steps
        .iter()
        .flat_map(|s| s.eta)
        .filter(|e| e.is_finite())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flipped_premise_changes_the_sentence_or_stops_the_generation() {
        // §1: who slips.
        assert_eq!(slip_words(false, false), "**no slip on either side**");
        for flipped in [(true, false), (false, true), (true, true)] {
            assert!(!slip_words(flipped.0, flipped.1).contains("no slip on either side"));
        }
        // §4: the two sides together.
        assert!(both_sides_words(false, true).contains("disagree completely"));
        for flipped in [(true, true), (false, false), (true, false)] {
            assert!(!both_sides_words(flipped.0, flipped.1).contains("disagree completely"));
        }
        // §2: the degree-2 run.
        assert_eq!(engine_slip_words(false), "still reports no slip");
        assert!(!engine_slip_words(true).contains("no slip"));
        // §1: the residual against the peak torque.
        assert!(residual_words(3e-5, [0.1, 0.1]).contains("are what the contact model needs"));
        assert!(residual_words(2e-3, [0.1, 0.1]).contains("miss part"));
        // An asserted sentence stops the generation when its premise fails.
        assert_eq!(claim(true, "A jumps", "p").unwrap(), "A jumps");
        let e = claim(false, "A jumps", "it does not")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no longer follows") && e.contains("it does not"),
            "{e}"
        );
    }
}
