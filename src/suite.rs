//! A suite of scenarios checked together (`cosim check`, `cosim bench`): the scenario files a
//! list of files and folders stands for, loaded before anything runs; every scenario's verdict
//! on all cores, the longest first, each distinct reference built once, or taken from the
//! verdict cache ([`crate::cache`]) when nothing it reads changed; the tally; and the suite's
//! reports (`check.json`, `junit.xml`), written from what is [`Reported`] of each verdict,
//! fresh or cached alike.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rayon::prelude::*;
use serde_json::json;

use crate::cache::VerdictCache;
use crate::compare::{Gate, Question};
use crate::error::{Error, Result};
use crate::output::OutDir;
use crate::pipeline::{BuiltReference, Verdict, verdict_with};
use crate::report::{JunitCase, check_finite_verdict, junit};
use crate::scenario::Scenario;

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

/// The scenario files `paths` stand for: a folder stands for the `*.toml` in it (an empty one
/// is an input error, not "all hold"), a file for itself; in the order given.
pub(crate) fn expand_scenario_paths(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut expanded = Vec::new();
    for f in paths {
        if f.is_dir() {
            let found = scenarios_in(f)?;
            if found.is_empty() {
                return Err(Error::invalid(
                    f,
                    "*.toml",
                    "no scenario files in this folder: nothing to check",
                ));
            }
            expanded.extend(found);
        } else {
            expanded.push(f.clone());
        }
    }
    Ok(expanded)
}

/// Loads every scenario file, stopping at the first that does not load: a bad file is an input
/// error, found before anything runs.
pub(crate) fn load_all(files: &[PathBuf]) -> Result<Vec<Scenario>> {
    files.iter().map(|f| Scenario::load(f)).collect()
}

/// What `check` reports of one scenario's verdict: everything its table, `check.json`,
/// `junit.xml`, `--summary-md` and `timings.json` say, and all that a cache entry keeps.
#[derive(Debug, Clone)]
pub(crate) struct Reported {
    /// The scenario's name.
    pub(crate) name: String,
    /// The path's verdict in one line.
    pub(crate) headline: String,
    /// The path's outcome in one word (`HOLDS`, `SLIPS`, ...).
    pub(crate) outcome: String,
    /// The agreement's verdict in words.
    pub(crate) agreement: String,
    /// Every agreement gate holds.
    pub(crate) agree: bool,
    /// Every gate holds.
    pub(crate) pass: bool,
    /// Every path gate holds.
    pub(crate) path_pass: bool,
    /// The gates.
    pub(crate) gates: Vec<Gate>,
    /// Wall time of the run that gave the verdict, s (for a cached one: of the run stored).
    pub(crate) wall_s: f64,
}

impl Reported {
    /// What is reported of the verdict `v` of `s`.
    fn of(s: &Scenario, v: &Verdict) -> Reported {
        let c = &v.comparison;
        Reported {
            name: s.name.clone(),
            headline: c.path.headline(None),
            outcome: c.path.outcome.word().to_string(),
            agreement: c.agreement_words(),
            agree: c.agree,
            pass: c.pass,
            path_pass: c.path_pass(),
            gates: c.gates.clone(),
            wall_s: v.total_wall_s,
        }
    }

    /// The cache's payload: JSON, each number as the bits of its `f64` (exact both ways).
    fn to_payload(&self) -> String {
        let gates: Vec<serde_json::Value> = self
            .gates
            .iter()
            .map(|g| {
                json!({
                    "question": g.question.word(),
                    "metric": g.metric,
                    "value_bits": g.value.to_bits(),
                    "limit": g.limit,
                    "pass": g.pass,
                })
            })
            .collect();
        let v = json!({
            "name": self.name,
            "headline": self.headline,
            "outcome": self.outcome,
            "agreement": self.agreement,
            "agree": self.agree,
            "pass": self.pass,
            "path_pass": self.path_pass,
            "gates": gates,
            "wall_s_bits": self.wall_s.to_bits(),
        });
        serde_json::to_string(&v).expect("plain data") + "\n"
    }

    /// [`Reported::to_payload`] read back; `None` for anything else.
    fn from_payload(payload: &str) -> Option<Reported> {
        let v: serde_json::Value = serde_json::from_str(payload).ok()?;
        let text = |v: &serde_json::Value, k: &str| v.get(k)?.as_str().map(str::to_string);
        let flag = |v: &serde_json::Value, k: &str| v.get(k)?.as_bool();
        let number = |v: &serde_json::Value, k: &str| v.get(k)?.as_u64().map(f64::from_bits);
        let gates = v
            .get("gates")?
            .as_array()?
            .iter()
            .map(|g| {
                Some(Gate {
                    question: match g.get("question")?.as_str()? {
                        "path" => Question::Path,
                        "agreement" => Question::Agreement,
                        _ => return None,
                    },
                    metric: text(g, "metric")?,
                    value: number(g, "value_bits")?,
                    limit: text(g, "limit")?,
                    pass: flag(g, "pass")?,
                })
            })
            .collect::<Option<Vec<Gate>>>()?;
        Some(Reported {
            name: text(&v, "name")?,
            headline: text(&v, "headline")?,
            outcome: text(&v, "outcome")?,
            agreement: text(&v, "agreement")?,
            agree: flag(&v, "agree")?,
            pass: flag(&v, "pass")?,
            path_pass: flag(&v, "path_pass")?,
            gates,
            wall_s: number(&v, "wall_s_bits")?,
        })
    }
}

/// A scenario that ran, or whose verdict came from the cache.
#[derive(Debug)]
pub(crate) struct Ran<'a> {
    /// The scenario.
    pub(crate) scenario: &'a Scenario,
    /// What is reported of its verdict.
    pub(crate) reported: Reported,
    /// The whole verdict, when it ran here (`None`: taken from the cache).
    pub(crate) verdict: Option<Verdict>,
}

impl Ran<'_> {
    /// Whether the verdict came from the cache.
    pub(crate) fn cached(&self) -> bool {
        self.verdict.is_none()
    }
}

/// One checked scenario: its file and its verdict (or the error it ended with).
pub(crate) type Checked<'a> = (PathBuf, std::result::Result<Ran<'a>, String>);

/// The JUnit cases of a check's results.
fn junit_cases<'a>(results: &'a [Checked<'a>]) -> Vec<JunitCase<'a>> {
    results
        .iter()
        .map(|(path, r)| match r {
            Ok(ran) => {
                let res = &ran.reported;
                JunitCase::Gates {
                    scenario: &res.name,
                    path: res.headline.clone(),
                    path_pass: res.path_pass,
                    gates: &res.gates,
                }
            }
            Err(e) => JunitCase::Error {
                file: path.display().to_string(),
                message: e,
            },
        })
        .collect()
}

/// One reference per distinct `[trajectory]` (and plan) among the scenarios, built once by
/// whichever run needs it first (the others wait for it): the same spec and plan give the same
/// reference bit for bit.
struct SharedReferences<'a> {
    /// Per scenario, the index of its trajectory's slot.
    slot_of: Vec<usize>,
    /// Per distinct trajectory: the first scenario with it and, once built, its reference.
    slots: Vec<(&'a Scenario, OnceLock<BuiltReference>)>,
}

impl<'a> SharedReferences<'a> {
    fn of(scenarios: &'a [Scenario]) -> Self {
        let mut slots: Vec<(&Scenario, OnceLock<BuiltReference>)> = Vec::new();
        let slot_of = scenarios
            .iter()
            .map(|s| {
                match slots
                    .iter()
                    .position(|(t, _)| t.trajectory == s.trajectory && t.plan == s.plan)
                {
                    Some(k) => k,
                    None => {
                        slots.push((s, OnceLock::new()));
                        slots.len() - 1
                    }
                }
            })
            .collect();
        SharedReferences { slot_of, slots }
    }

    /// The reference of scenario `i` (a copy of the shared one).
    fn reference(&self, i: usize) -> BuiltReference {
        let (scenario, cell) = &self.slots[self.slot_of[i]];
        cell.get_or_init(|| scenario.reference()).clone()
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
/// verdicts in the scenarios' order. With a `cache`, a scenario whose key has a whole entry
/// there is not run (its verdict is the entry's), and each verdict that ran is stored under its
/// key; an error is never stored.
pub(crate) fn check_all<'a>(
    scenarios: &'a [Scenario],
    cache: Option<&VerdictCache>,
) -> Vec<Checked<'a>> {
    let keys: Vec<Option<String>> = scenarios
        .par_iter()
        .map(|s| cache.and_then(|c| c.key(s)))
        .collect();
    let hits: Vec<Option<Reported>> = keys
        .iter()
        .zip(scenarios)
        .map(|(k, s)| {
            let hit = Reported::from_payload(&cache?.load(k.as_deref()?)?)?;
            (hit.name == s.name).then_some(hit)
        })
        .collect();
    let shared = SharedReferences::of(scenarios);
    let mut order: Vec<usize> = (0..scenarios.len())
        .filter(|&i| hits[i].is_none())
        .collect();
    let steps: Vec<f64> = scenarios.iter().map(estimated_steps).collect();
    order.sort_by(|&i, &j| steps[j].total_cmp(&steps[i]));
    let mut done: Vec<(usize, Checked)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&i| {
            let s = &scenarios[i];
            let r = verdict_with(s, shared.reference(i))
                .and_then(|v| check_finite_verdict(s, &v).map(|()| v))
                .map(|v| Ran {
                    scenario: s,
                    reported: Reported::of(s, &v),
                    verdict: Some(v),
                })
                .map_err(|e| format!("{e:#}"));
            (i, (s.path.clone(), r))
        })
        .collect();
    if let Some(cache) = cache {
        let fresh: Vec<(String, String)> = done
            .iter()
            .filter_map(|(i, (_, r))| {
                Some((keys[*i].clone()?, r.as_ref().ok()?.reported.to_payload()))
            })
            .collect();
        cache.store(&fresh);
    }
    for (i, hit) in hits.into_iter().enumerate() {
        if let Some(reported) = hit {
            let s = &scenarios[i];
            let ran = Ran {
                scenario: s,
                reported,
                verdict: None,
            };
            done.push((i, (s.path.clone(), Ok(ran))));
        }
    }
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, c)| c).collect()
}

/// How a check came out: whether every scenario ran and held, and how many could not run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Tally {
    /// Every scenario ran and all its gates hold.
    pub(crate) all_pass: bool,
    /// Scenarios that ended with an error.
    pub(crate) errored: usize,
}

impl Tally {
    /// The tally of a check's results.
    pub(crate) fn of(results: &[Checked<'_>]) -> Tally {
        Tally::of_outcomes(
            results
                .iter()
                .map(|(_, r)| r.as_ref().ok().map(|ran| ran.reported.pass)),
        )
    }

    /// The check's outcome in words: `all hold`, `N could not run` or `some diverged`.
    pub(crate) fn words(&self) -> String {
        if self.all_pass {
            "all hold".to_string()
        } else if self.errored > 0 {
            format!("{} could not run", self.errored)
        } else {
            "some diverged".to_string()
        }
    }

    /// The tally of per-scenario outcomes: `Some(pass)` for a run, `None` for an error.
    fn of_outcomes(outcomes: impl Iterator<Item = Option<bool>>) -> Tally {
        let mut t = Tally {
            all_pass: true,
            errored: 0,
        };
        for o in outcomes {
            match o {
                Some(pass) => t.all_pass &= pass,
                None => {
                    t.all_pass = false;
                    t.errored += 1;
                }
            }
        }
        t
    }
}

/// Writes a check's `check.json`, `junit.xml` and `timings.json` (the wall time `wall_s` and
/// each scenario's: the only file that differs between two checks) into `out`.
pub(crate) fn write_reports(out: &OutDir, results: &[Checked<'_>], wall_s: f64) -> Result<()> {
    out.add(|t| {
        t.write("check.json", check_json(results))?;
        t.write("junit.xml", junit_xml(results))?;
        t.write("timings.json", timings_json(results, wall_s))
    })
}

/// The Markdown table of a check's verdicts, one row per scenario (path verdict, agreement,
/// result, and each failed gate with its value and limit, as JUnit says it), for a CI job
/// summary or a merge-request comment.
pub(crate) fn summary_md(results: &[Checked<'_>]) -> String {
    let cell = crate::text::md_cell;
    let mut md = String::from(
        "## cosim check\n\n| scenario | path | agreement | result | failed gates |\n|---|---|---|---|---|\n",
    );
    for (path, r) in results {
        let row = match r {
            Ok(ran) => {
                let c = &ran.reported;
                let failed: Vec<String> = c
                    .gates
                    .iter()
                    .filter(|g| !g.pass)
                    .map(|g| cell(&g.failure_words()))
                    .collect();
                format!(
                    "| {} | {} | {} | {} | {} |",
                    cell(&c.name),
                    c.outcome,
                    if c.agree { "AGREE" } else { "DISAGREE" },
                    if c.pass { "pass" } else { "**diverged**" },
                    failed.join("; ")
                )
            }
            Err(e) => format!(
                "| {} | - | - | **error** | {} |",
                cell(&path.display().to_string()),
                cell(e)
            ),
        };
        md.push_str(&row);
        md.push('\n');
    }
    md.push_str(&format!(
        "\n{} scenarios: {}\n",
        results.len(),
        if Tally::of(results).all_pass {
            "all hold"
        } else {
            "not all hold"
        }
    ));
    md
}

/// `timings.json` of a check: its wall time and each scenario's (for a cached verdict, the
/// stored run's, marked `cached`).
fn timings_json(results: &[Checked<'_>], wall_s: f64) -> String {
    let scenarios: Vec<serde_json::Value> = results
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .map(|ran| {
            json!({
                "scenario": ran.reported.name,
                "wall_s": ran.reported.wall_s,
                "cached": ran.cached(),
            })
        })
        .collect();
    let t = json!({ "wall_s": wall_s, "scenarios": scenarios });
    serde_json::to_string_pretty(&t).expect("plain data") + "\n"
}

/// The JUnit XML of a check's results (one case per scenario, or its error).
pub(crate) fn junit_xml(results: &[Checked<'_>]) -> String {
    junit(&junit_cases(results))
}

/// One scenario of `check.json`: the two verdicts first, then the result and the gates.
#[derive(serde::Serialize)]
struct CheckEntry<'a> {
    scenario: &'a str,
    path: String,
    agreement: String,
    file: String,
    pass: bool,
    gates: &'a [crate::compare::Gate],
}

/// A scenario of `check.json` that ran, or one that could not.
#[derive(serde::Serialize)]
#[serde(untagged)]
enum Entry<'a> {
    Ran(CheckEntry<'a>),
    Error(serde_json::Value),
}

/// `check.json`.
#[derive(serde::Serialize)]
struct CheckReport<'a> {
    pass: bool,
    scenarios: Vec<Entry<'a>>,
}

/// `check.json` of a check's results: whether all held and, per scenario, its two verdicts (the
/// path's first) and its gates (or its error).
pub(crate) fn check_json(results: &[Checked<'_>]) -> String {
    let report: Vec<Entry> = results
        .iter()
        .map(|(path, r)| match r {
            Ok(ran) => {
                let c = &ran.reported;
                Entry::Ran(CheckEntry {
                    scenario: &c.name,
                    path: c.headline.clone(),
                    agreement: c.agreement.clone(),
                    file: path.display().to_string(),
                    pass: c.pass,
                    gates: &c.gates,
                })
            }
            Err(e) => Entry::Error(
                json!({ "file": path.display().to_string(), "pass": false, "error": e }),
            ),
        })
        .collect();
    let summary = CheckReport {
        pass: Tally::of(results).all_pass,
        scenarios: report,
    };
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
            let own = s.reference().unwrap();
            let got = shared.reference(i).unwrap();
            assert_eq!(got.samples, own.samples, "{}", s.name);
        }
    }

    #[test]
    fn a_folder_stands_for_its_scenarios_and_one_without_any_is_an_error() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let file = root.join("scenarios/paper.toml");
        let got = expand_scenario_paths(&[file.clone(), root.join("scenarios")]).unwrap();
        assert_eq!(got[0], file);
        assert_eq!(got[1..], scenarios_in(&root.join("scenarios")).unwrap()[..]);
        assert!(got.len() > 2);
        assert!(got[1..].contains(&file) && got[1..].contains(&root.join("scenarios/spin.toml")));
        let err = expand_scenario_paths(&[root.join("src/cli")]).unwrap_err();
        assert!(
            err.to_string().contains("no scenario files in this folder"),
            "{err}"
        );
    }

    #[test]
    fn a_check_holds_only_when_every_scenario_runs_and_passes() {
        let t = |o: &[Option<bool>]| Tally::of_outcomes(o.iter().copied());
        assert_eq!(
            t(&[]),
            Tally {
                all_pass: true,
                errored: 0
            }
        );
        assert_eq!(
            t(&[Some(true), Some(true)]),
            Tally {
                all_pass: true,
                errored: 0
            }
        );
        assert_eq!(
            t(&[Some(true), Some(false)]),
            Tally {
                all_pass: false,
                errored: 0
            }
        );
        assert_eq!(
            t(&[None, Some(true), None]),
            Tally {
                all_pass: false,
                errored: 2
            }
        );
    }
}
