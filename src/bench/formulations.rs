//! `cosim bench --formulations`: the candidate `[engine]` formulations of
//! `docs/engine-formulation.md`, each measured on one scenario: its engine steps per CPU and
//! wall second (interleaved rounds, [`formulation_rates`]) and its 10° slope creep (the robot
//! parked across the slope must hold: stiction). Printed as Markdown rows and written as
//! `formulations.json`, whose `formulation` objects are `[engine]` fields; the fidelity columns
//! of the document's table are measured from them by the tests
//! (`cargo test --test it formulation_table -- --ignored --nocapture`).

use std::path::{Path, PathBuf};

use serde_json::json;

use super::formulation_rates;
use crate::engine::{CasterMount, EngineSettings, FrictionFormulation, JointFormulation};
use crate::error::Result;
use crate::output::{Mode, OutDir};
use crate::scenario::Scenario;

/// Rounds of the interleaved speed measurement.
const ROUNDS: usize = 3;

/// The slope of the creep figure, degrees.
const CREEP_SLOPE_DEG: f64 = 10.0;

/// The formulation fields of `[engine]`: (substeps, PGS passes, stabilization passes, joints,
/// friction model, casters, CCD).
type Formulation = (
    usize,
    usize,
    usize,
    JointFormulation,
    FrictionFormulation,
    CasterMount,
    bool,
);

/// One candidate: its name and the formulation it sets on a scenario's `[engine]` (`None`:
/// `EngineSettings::default()`'s).
struct Candidate {
    name: &'static str,
    formulation: Option<Formulation>,
}

impl Candidate {
    /// `e` with the candidate's formulation fields set, the others kept.
    fn apply(&self, e: &EngineSettings) -> EngineSettings {
        let d = EngineSettings::default();
        let (n, pgs, stab, joints, friction, casters, ccd) = self.formulation.unwrap_or((
            d.solver_iterations,
            d.pgs_iterations,
            d.stabilization_iterations,
            d.joints,
            d.friction_model,
            d.casters,
            d.ccd,
        ));
        EngineSettings {
            solver_iterations: n,
            pgs_iterations: pgs,
            stabilization_iterations: stab,
            joints,
            friction_model: friction,
            casters,
            ccd,
            ..*e
        }
    }
}

use CasterMount::{Auto, Body, Compound};
use FrictionFormulation::{Coulomb, Simplified};
use JointFormulation::{Impulse, Multibody};

/// A candidate named `name` of `formulation`.
const fn candidate(name: &'static str, formulation: Formulation) -> Candidate {
    Candidate {
        name,
        formulation: Some(formulation),
    }
}

/// The baseline first (issue 22: impulse joints, 4 substeps × 1 PGS + 1 stabilization pass,
/// Coulomb friction, CCD on, casters on their own bodies), the unit of the speed ratios.
const CANDIDATES: &[Candidate] = &[
    candidate(
        "issue 22: impulse, 4 × (1 + 1), Coulomb, CCD, caster bodies",
        (4, 1, 1, Impulse, Coulomb, Body, true),
    ),
    Candidate {
        name: "default now",
        formulation: None,
    },
    candidate("CCD off", (4, 1, 1, Impulse, Coulomb, Body, false)),
    candidate(
        "Simplified friction",
        (4, 1, 1, Impulse, Simplified, Body, true),
    ),
    candidate(
        "4 substeps, no stabilization, CCD off",
        (4, 1, 0, Impulse, Coulomb, Body, false),
    ),
    candidate(
        "2 substeps, CCD off",
        (2, 1, 1, Impulse, Coulomb, Body, false),
    ),
    candidate(
        "2 substeps × 2 PGS, CCD off",
        (2, 2, 1, Impulse, Coulomb, Body, false),
    ),
    candidate(
        "1 substep × 4 PGS, CCD off",
        (1, 4, 1, Impulse, Coulomb, Body, false),
    ),
    candidate(
        "compound casters, CCD off",
        (4, 1, 1, Impulse, Coulomb, Compound, false),
    ),
    candidate(
        "multibody joints, CCD off",
        (4, 1, 1, Multibody, Coulomb, Body, false),
    ),
    candidate(
        "multibody, compound casters, CCD off",
        (4, 1, 1, Multibody, Coulomb, Compound, false),
    ),
    candidate(
        "casters auto, CCD off",
        (4, 1, 1, Impulse, Coulomb, Auto, false),
    ),
    candidate(
        "casters auto, CCD off, 3 substeps",
        (3, 1, 1, Impulse, Coulomb, Auto, false),
    ),
    candidate(
        "casters auto, CCD off, 2 substeps × 2 PGS",
        (2, 2, 1, Impulse, Coulomb, Auto, false),
    ),
    candidate(
        "casters auto, CCD off, 2 substeps × 2 PGS + 2 stabilization",
        (2, 2, 2, Impulse, Coulomb, Auto, false),
    ),
    candidate(
        "casters auto, CCD off, 2 substeps × 3 PGS",
        (2, 3, 1, Impulse, Coulomb, Auto, false),
    ),
];

/// The candidates whose name contains `filter` (all for an empty one), and always the first
/// (the baseline, the unit of the speed ratios).
fn chosen(filter: &str) -> Vec<&'static Candidate> {
    CANDIDATES
        .iter()
        .enumerate()
        .filter(|(k, c)| *k == 0 || c.name.contains(filter))
        .map(|(_, c)| c)
        .collect()
}

/// The formulation fields of `e` by their `[engine]` names.
fn fields(e: &EngineSettings) -> serde_json::Value {
    json!({
        "solver_iterations": e.solver_iterations,
        "pgs_iterations": e.pgs_iterations,
        "stabilization_iterations": e.stabilization_iterations,
        "joints": e.joints,
        "friction_model": e.friction_model,
        "casters": e.casters,
        "ccd": e.ccd,
    })
}

/// The candidates chosen by `filter` on the scenario `file`, measured, printed and written as
/// `formulations.json` into `out` (added to it, as `bench.json` is).
pub(crate) fn run(file: &Path, out: &Path, force: bool, filter: &str) -> Result<()> {
    let s = Scenario::load(file)?;
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let out = OutDir::check(out, Mode::Add, force, &inputs)?;
    let candidates = chosen(filter);
    let settings: Vec<EngineSettings> = candidates.iter().map(|c| c.apply(&s.engine)).collect();
    let rates = formulation_rates(&s, &settings, ROUNDS)?;
    let robot = s.robot.with_isotropic_wheels();
    let base = rates[0].steps_per_cpu_s;
    crate::text::outln!(
        "formulations on {} ({ROUNDS} interleaved rounds; medians)",
        s.name
    );
    crate::text::outln!(
        "| candidate | steps / CPU s (× issue 22) | steps / wall s | {CREEP_SLOPE_DEG}° slope creep, m in 5 s |"
    );
    crate::text::outln!("|---|---|---|---|");
    let mut rows = Vec::new();
    for ((c, e), rate) in candidates.iter().zip(&settings).zip(&rates) {
        let creep_m = crate::engine::slope_creep_m(
            &robot,
            &c.apply(&EngineSettings::default()),
            CREEP_SLOPE_DEG,
        );
        crate::text::outln!(
            "| {} | {:.0} ({:.2}×) | {:.0} | {creep_m:.1e} |",
            c.name,
            rate.steps_per_cpu_s,
            rate.steps_per_cpu_s / base,
            rate.steps_per_wall_s
        );
        rows.push(json!({
            "name": c.name,
            "formulation": fields(e),
            "steps_per_cpu_s": rate.steps_per_cpu_s,
            "steps_per_wall_s": rate.steps_per_wall_s,
            "speed_vs_baseline": rate.steps_per_cpu_s / base,
            "engine_steps": rate.steps,
            "slope_creep_m": creep_m,
        }));
    }
    let table = json!({
        "scenario": s.name,
        "rounds": ROUNDS,
        "creep_slope_deg": CREEP_SLOPE_DEG,
        "candidates": rows,
    });
    out.add(|t| {
        t.write(
            "formulations.json",
            serde_json::to_string_pretty(&table).expect("plain data") + "\n",
        )
    })?;
    crate::text::outln!(
        "figures in {}",
        out.path().join("formulations.json").display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_baseline_is_always_chosen_and_the_filter_picks_by_name() {
        assert_eq!(chosen("").len(), CANDIDATES.len());
        let names: Vec<_> = chosen("multibody").iter().map(|c| c.name).collect();
        assert_eq!(
            names,
            [
                CANDIDATES[0].name,
                "multibody joints, CCD off",
                "multibody, compound casters, CCD off"
            ]
        );
        assert_eq!(chosen("no such candidate").len(), 1);
    }

    #[test]
    fn a_candidate_sets_only_its_formulation_fields() {
        let e = EngineSettings {
            contact_frequency_hz: 100.0,
            ..EngineSettings::default()
        };
        let set = CANDIDATES[0].apply(&e);
        assert_eq!((set.solver_iterations, set.ccd), (4, true));
        assert_eq!(set.contact_frequency_hz, 100.0);
        assert_eq!(
            CANDIDATES[1].apply(&EngineSettings::default()),
            EngineSettings::default()
        );
    }
}
