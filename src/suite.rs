//! A suite of scenarios checked together (`cosim check`, `cosim bench`): every scenario's
//! verdict on all cores, the longest first, each distinct reference built once; and the
//! suite's reports (`check.json`, JUnit cases).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rayon::prelude::*;
use serde_json::json;

use crate::error::{Error, Result};
use crate::pipeline::{BuiltReference, Verdict, verdict_with};
use crate::report::{JunitCase, check_finite_verdict, junit};
use crate::scenario::Scenario;
use crate::trajectory::TrajectorySpec;
use crate::trajectory::build_reference;

/// Every `*.toml` in `dir`, sorted.
pub(crate) fn scenarios_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).map_err(|source| Error::Read {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    Ok(v)
}

/// One checked scenario: its file and its verdict (or the error it ended with).
pub(crate) type Checked<'a> = (
    PathBuf,
    std::result::Result<(&'a Scenario, Verdict), String>,
);

/// The JUnit cases of a check's results.
fn junit_cases<'a>(results: &'a [Checked<'a>]) -> Vec<JunitCase<'a>> {
    results
        .iter()
        .map(|(path, r)| match r {
            Ok((s, res)) => JunitCase::Gates {
                scenario: &s.name,
                gates: &res.comparison.gates,
            },
            Err(e) => JunitCase::Error {
                file: path.display().to_string(),
                message: e,
            },
        })
        .collect()
}

/// One reference per distinct `[trajectory]` among the scenarios, built once by whichever run
/// needs it first (the others wait for it): the same spec gives the same reference bit for bit.
struct SharedReferences<'a> {
    /// Per scenario, the index of its trajectory's slot.
    slot_of: Vec<usize>,
    /// Per distinct trajectory: its spec and, once built, its reference.
    slots: Vec<(&'a TrajectorySpec, OnceLock<BuiltReference>)>,
}

impl<'a> SharedReferences<'a> {
    fn of(scenarios: &'a [Scenario]) -> Self {
        let mut slots: Vec<(&TrajectorySpec, OnceLock<BuiltReference>)> = Vec::new();
        let slot_of = scenarios
            .iter()
            .map(
                |s| match slots.iter().position(|(t, _)| **t == s.trajectory) {
                    Some(k) => k,
                    None => {
                        slots.push((&s.trajectory, OnceLock::new()));
                        slots.len() - 1
                    }
                },
            )
            .collect();
        SharedReferences { slot_of, slots }
    }

    /// The reference of scenario `i` (a copy of the shared one).
    fn reference(&self, i: usize) -> BuiltReference {
        let (spec, cell) = &self.slots[self.slot_of[i]];
        cell.get_or_init(|| build_reference(spec)).clone()
    }
}

/// A scenario's engine steps, roughly (its waypoints' polyline, or its spin, at cruise speed):
/// only to start the longest runs first.
fn estimated_steps(s: &Scenario) -> f64 {
    let t = &s.trajectory;
    let polyline_m: f64 = t
        .points_m
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    let duration_s = match t.spin_angle_rad {
        Some(angle) => angle.abs() / t.cruise_yaw_rate_radps,
        None => polyline_m / t.cruise_speed_mps,
    };
    duration_s / t.dt_s
}

/// Runs every scenario on all cores, the longest first (by engine steps), and returns the
/// verdicts in the scenarios' order.
pub(crate) fn check_all(scenarios: &[Scenario]) -> Vec<Checked<'_>> {
    let shared = SharedReferences::of(scenarios);
    let mut order: Vec<usize> = (0..scenarios.len()).collect();
    order.sort_by(|&i, &j| {
        estimated_steps(&scenarios[j]).total_cmp(&estimated_steps(&scenarios[i]))
    });
    let mut done: Vec<(usize, Checked)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&i| {
            let s = &scenarios[i];
            let r = verdict_with(s, || shared.reference(i))
                .and_then(|v| check_finite_verdict(s, &v).map(|()| (s, v)))
                .map_err(|e| format!("{e:#}"));
            (i, (s.path.clone(), r))
        })
        .collect();
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, c)| c).collect()
}

/// The JUnit XML of a check's results (one case per scenario, or its error).
pub(crate) fn junit_xml(results: &[Checked<'_>]) -> String {
    junit(&junit_cases(results))
}

/// `check.json` of a check's results: whether all held, the wall time and, per scenario, its
/// gates (or its error).
pub(crate) fn check_json(results: &[Checked<'_>], wall_s: f64) -> String {
    let mut all_pass = true;
    let report: Vec<serde_json::Value> = results
        .iter()
        .map(|(path, r)| match r {
            Ok((s, res)) => {
                let c = &res.comparison;
                all_pass &= c.pass;
                json!({ "scenario": s.name, "file": path.display().to_string(), "pass": c.pass, "gates": c.gates, "wall_s": res.total_wall_s })
            }
            Err(e) => {
                all_pass = false;
                json!({ "file": path.display().to_string(), "pass": false, "error": e })
            }
        })
        .collect();
    let summary = json!({ "pass": all_pass, "wall_s": wall_s, "scenarios": report });
    serde_json::to_string_pretty(&summary).expect("plain data") + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(name: &str) -> Scenario {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        Scenario::load(&root.join(name)).unwrap()
    }

    #[test]
    fn scenarios_with_the_same_trajectory_share_a_reference_equal_to_their_own() {
        // paper and paper_open_loop differ only in the drive; paper_degree2 in the path.
        let scenarios = [
            load("paper.toml"),
            load("paper_degree2.toml"),
            load("paper_open_loop.toml"),
        ];
        let shared = SharedReferences::of(&scenarios);
        assert_eq!(shared.slots.len(), 2);
        assert_eq!(shared.slot_of, vec![0, 1, 0]);
        for (i, s) in scenarios.iter().enumerate() {
            let own = build_reference(&s.trajectory).unwrap();
            let got = shared.reference(i).unwrap();
            assert_eq!(got.samples, own.samples, "{}", s.name);
        }
    }
}
