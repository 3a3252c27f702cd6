//! `--confirm` of `run` and `check`, below the CLI: the scenario also runs on the other engine
//! (rapier ↔ MuJoCo), and the two engines are held against each other
//! ([`crate::compare::confirm`]): a third verdict beside the path's and the agreement's. Needs a
//! build with the `mujoco` feature.

use std::path::Path;

use rayon::prelude::*;

use crate::compare::Comparison;
use crate::compare::confirm::{Confirmation, confirm};
use crate::engine::{Backend, EngineRun};
use crate::error::{Error, Result};
use crate::model::GRAVITY_MPS2;
use crate::pipeline::Analytic;
use crate::scenario::Scenario;
use crate::suite::Checked;

/// Refuses `--confirm` in a build without the second engine (exit 2), naming the scenario.
pub(crate) fn check_available(scenario: &Path) -> Result<()> {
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
pub(crate) fn confirm_run(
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

/// Every scenario of a check that ran, run on the other engine too and confirmed (a check with
/// `--confirm` uses no verdict cache, so every scenario ran): its name and its confirmation, or
/// the other engine's error in words.
pub(crate) fn confirm_each(
    results: &[Checked<'_>],
) -> Vec<(String, std::result::Result<Confirmation, String>)> {
    results
        .par_iter()
        .with_max_len(1)
        .filter_map(|(_, r)| r.as_ref().ok())
        .filter_map(|ran| Some((ran.scenario, ran.verdict.as_ref()?)))
        .map(|(s, v)| {
            let c =
                confirm_run(s, &v.analytic, &v.engine, &v.comparison).map_err(|e| format!("{e:#}"));
            (s.name.clone(), c)
        })
        .collect()
}

/// `confirm.json` (to be written into `out`): each scenario's confirmation, or its error.
pub(crate) fn confirmations_json(
    confirmed: &[(String, std::result::Result<Confirmation, String>)],
    out: &Path,
) -> Result<String> {
    let mut json = serde_json::Map::new();
    for (name, c) in confirmed {
        let value = match c {
            Ok(c) => serde_json::to_value(c).unwrap_or(serde_json::Value::Null),
            Err(e) => serde_json::json!({ "error": e }),
        };
        json.insert(name.clone(), value);
    }
    serde_json::to_string_pretty(&serde_json::Value::Object(json)).map_err(|e| Error::Write {
        path: out.join("confirm.json"),
        message: e.to_string(),
    })
}
