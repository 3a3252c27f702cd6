//! `--confirm` of `run` and `check`: the scenario also runs on the other engine (rapier ↔
//! MuJoCo), and the two engines are held against each other ([`crate::compare::confirm`]): a
//! third verdict beside the path's and the agreement's. Needs a build with the `mujoco` feature.

use std::path::Path;

use crate::compare::Comparison;
use crate::compare::confirm::{Confirmation, confirm};
use crate::engine::{Backend, EngineRun};
use crate::error::{Error, Result};
use crate::model::GRAVITY_MPS2;
use crate::pipeline::Analytic;
use crate::scenario::Scenario;

/// `--confirm`.
#[derive(Debug, Clone, clap::Args)]
pub(super) struct ConfirmFlag {
    /// Also run the scenario on the other engine (rapier and MuJoCo) and add a third verdict:
    /// do the two engines agree on slip (onset, intervals), loads and path (docs/mujoco.md)?
    /// A disagreement exits 1. Needs a cosim built with `--features mujoco`.
    #[arg(long)]
    pub(super) confirm: bool,
}

/// Refuses `--confirm` in a build without the second engine (exit 2), naming the scenario.
pub(super) fn check_available(scenario: &Path) -> Result<()> {
    if cfg!(feature = "mujoco") {
        Ok(())
    } else {
        Err(Error::invalid(
            scenario,
            "--confirm",
            "needs the second engine: build cosim with `--features mujoco` (after `eval \"$(scripts/install-mujoco.sh)\"`)",
        ))
    }
}

/// The other backend.
fn other(b: Backend) -> Backend {
    match b {
        Backend::Rapier => Backend::Mujoco,
        Backend::Mujoco => Backend::Rapier,
    }
}

/// Runs `s` on the other engine and holds it against the run already made (`engine`,
/// `comparison`, on `s.engine.backend`).
pub(super) fn confirm_run(
    s: &Scenario,
    analytic: &Analytic,
    engine: &EngineRun,
    comparison: &Comparison,
) -> Result<Confirmation> {
    check_available(&s.path)?;
    let mut s2 = s.clone();
    s2.engine.backend = other(s.engine.backend);
    let v = crate::pipeline::verdict(&s2)?;
    let length_m = analytic
        .reference
        .samples
        .last()
        .map_or(0.0, |r| r.s_m.abs());
    Ok(confirm(
        [s.engine.backend, s2.engine.backend],
        (engine, comparison),
        (&v.engine, &v.comparison),
        analytic.params.mass_kg * GRAVITY_MPS2,
        length_m,
    ))
}

/// Prints the confirmation: its line, then its gates.
pub(super) fn print(name: &str, c: &Confirmation) {
    crate::text::outln!("  confirm:  {name}: {}", c.words());
    crate::text::outln!(
        "            steps/s {:.0} ({:?}) vs {:.0} ({:?}); final positions {:.4} m apart",
        c.steps_per_s[0],
        c.engines[0],
        c.steps_per_s[1],
        c.engines[1],
        c.final_position_difference_m
    );
    for g in &c.gates {
        crate::text::outln!(
            "  {:<6} {:<36} {:>12.6}  {}",
            if g.pass { "ok" } else { "FAIL" },
            g.metric,
            g.value,
            g.limit
        );
    }
}

/// `check --confirm`: every scenario that ran is run on the other engine too and confirmed (a
/// check with `--confirm` uses no verdict cache, so every scenario ran);
/// prints each confirmation, writes them all to `confirm.json` in `out`, and says whether the
/// engines agree on every scenario (a scenario the other engine could not run disagrees, with
/// its error).
pub(super) fn confirm_all(
    out: &crate::output::OutDir,
    results: &[crate::suite::Checked<'_>],
) -> Result<bool> {
    use rayon::prelude::*;
    let confirmed: Vec<(String, std::result::Result<Confirmation, String>)> = results
        .par_iter()
        .with_max_len(1)
        .filter_map(|(_, r)| r.as_ref().ok())
        .filter_map(|ran| Some((ran.scenario, ran.verdict.as_ref()?)))
        .map(|(s, v)| {
            let c =
                confirm_run(s, &v.analytic, &v.engine, &v.comparison).map_err(|e| format!("{e:#}"));
            (s.name.clone(), c)
        })
        .collect();
    let mut all = true;
    let mut json = serde_json::Map::new();
    for (name, c) in &confirmed {
        match c {
            Ok(c) => {
                print(name, c);
                all &= c.agree;
                json.insert(
                    name.clone(),
                    serde_json::to_value(c).unwrap_or(serde_json::Value::Null),
                );
            }
            Err(e) => {
                crate::text::outln!("  confirm:  {name}: ERROR on the other engine: {e}");
                all = false;
                json.insert(name.clone(), serde_json::json!({ "error": e }));
            }
        }
    }
    let agreeing = confirmed
        .iter()
        .filter(|(_, c)| c.as_ref().is_ok_and(|c| c.agree))
        .count();
    crate::text::outln!(
        "confirm: the engines agree on {agreeing} of {} scenarios",
        confirmed.len()
    );
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(json)).map_err(|e| {
        Error::Write {
            path: out.path().join("confirm.json"),
            message: e.to_string(),
        }
    })?;
    out.add(|t| t.write("confirm.json", text + "\n"))?;
    Ok(all)
}
