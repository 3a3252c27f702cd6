//! The engine's formulation, measured (issue 22): one row per candidate `[engine]`
//! formulation, its engine steps per CPU second on the paper run and every fidelity figure the
//! tests gate, each against the same tolerance as its test. A measurement, not a gate:
//!
//! ```sh
//! nice cargo test --test it formulation_table -- --ignored --nocapture
//! ```
//!
//! prints the Markdown table of `docs/engine-formulation.md` (`COSIM_FORMULATIONS=TEXT`: only
//! the candidates whose name contains TEXT, beside the baseline).

use cosim::engine::{CasterMount, EngineSettings, FrictionFormulation, JointFormulation};
use cosim::pipeline::run_scenario;
use cosim::scenario::Scenario;

use crate::common::*;
use crate::engine::{
    ACCELERATION_SLIP_MPS, ACCELERATION_TOL, STATIC_LOAD_TOL, TRACTION_LIMIT_TOL,
    acceleration_error, runs_are_bit_identical, static_load_error, traction_limit_error,
};
use crate::lateral::{
    CIRCLE_SPLIT_TOL, NEAR_CRITICAL_ETA_RMS_TOL, PAPER_ETA_RMS_TOL, REST_LATERAL_N,
    circle_split_error, scenario_with,
};
use crate::supports::{FOUR_SUPPORT_RMS_TOL, THREE_SUPPORT_RMS_TOL, four_and_three_support_rms};

/// Largest creep at 10° (the robot parked across the slope must hold), m in 5 s.
const SLOPE_HELD_M: f64 = 1e-3;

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

/// One candidate: its name and the formulation it sets on each scenario's `[engine]` (`None`:
/// `EngineSettings::default()`'s).
struct Candidate {
    name: &'static str,
    formulation: Option<Formulation>,
}

impl Candidate {
    /// Sets the candidate's formulation fields on `e`, leaving the others.
    fn apply(&self, e: &mut EngineSettings) {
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
        e.solver_iterations = n;
        e.pgs_iterations = pgs;
        e.stabilization_iterations = stab;
        e.joints = joints;
        e.friction_model = friction;
        e.casters = casters;
        e.ccd = ccd;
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

/// The candidates whose name contains `COSIM_FORMULATIONS` (all without it), and always the
/// first (the issue's baseline, the unit of the speed ratios).
fn chosen() -> Vec<&'static Candidate> {
    let filter = std::env::var("COSIM_FORMULATIONS").unwrap_or_default();
    CANDIDATES
        .iter()
        .enumerate()
        .filter(|(k, c)| *k == 0 || c.name.contains(filter.as_str()))
        .map(|(_, c)| c)
        .collect()
}

/// The paper's path at a constant 20 m/s (tests/it/common.rs): the model's demand lifts a
/// wheel, a result; an engine that loses a wheel for longer than `max_airborne_s` turns it into
/// an engine-health error. `Ok` when it stays a result, else the error.
fn tipping_is_a_result(apply: impl Fn(&mut EngineSettings)) -> Result<(), String> {
    let f = write(
        &scratch("formulations_tipping"),
        "fast.toml",
        &crate::common::paper_at_20_mps(),
    );
    let mut s = Scenario::load(&f).unwrap();
    apply(&mut s.engine);
    run_scenario(&s, |_, _| {})
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The largest of `v` (the worst wheel or support).
fn worst<const N: usize>(v: [f64; N]) -> f64 {
    v.into_iter().fold(0.0, f64::max)
}

/// A figure and whether it holds its tolerance, as a table cell.
fn cell(text: String, holds: bool) -> String {
    if holds {
        text
    } else {
        format!("**{text} FAIL**")
    }
}

/// Every shipped scenario run with `apply` on its `[engine]`: how many pass their gates, and
/// the names of those that do not (or fail to run).
fn shipped_scenarios(apply: impl Fn(&mut EngineSettings)) -> (usize, usize, Vec<String>) {
    let mut files: Vec<_> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut failed = Vec::new();
    for f in &files {
        let mut s = Scenario::load(f).unwrap();
        apply(&mut s.engine);
        let ok = run_scenario(&s, |_, _| {}).is_ok_and(|r| r.comparison.pass);
        if !ok {
            failed.push(s.name.clone());
        }
    }
    (files.len() - failed.len(), files.len(), failed)
}

#[test]
#[ignore = "a measurement (minutes): cargo test --test it formulation_table -- --ignored --nocapture"]
fn formulation_table() {
    let paper = Scenario::load(&root().join("scenarios/paper.toml")).unwrap();
    let candidates = chosen();
    let settings: Vec<EngineSettings> = candidates
        .iter()
        .map(|c| {
            let mut e = paper.engine;
            c.apply(&mut e);
            e
        })
        .collect();
    let rates = cosim::formulation_rates(&paper, &settings, 3).unwrap();
    let base = rates[0].steps_per_cpu_s;

    println!(
        "| candidate | steps / CPU s (× issue 22) | steps / wall s | static loads ≤ {STATIC_LOAD_TOL} | acceleration ≤ {ACCELERATION_TOL}, slip < {ACCELERATION_SLIP_MPS} m/s | traction limit ≤ {TRACTION_LIMIT_TOL} | circle split ≤ {CIRCLE_SPLIT_TOL} | 10° slope creep < {SLOPE_HELD_M} m | paper η RMS ≤ {PAPER_ETA_RMS_TOL} | 1 m/s η RMS ≤ {NEAR_CRITICAL_ETA_RMS_TOL}, rest lateral ≤ {REST_LATERAL_N} N | s_bend_slip onset error (gates) | four / three supports RMS ≤ {FOUR_SUPPORT_RMS_TOL} / {THREE_SUPPORT_RMS_TOL} m g | bit-identical | shipped scenarios hold | 20 m/s tipping a result |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (c, rate) in candidates.iter().zip(&rates) {
        let mut e = EngineSettings::default();
        c.apply(&mut e);
        let apply = |e: &mut EngineSettings| c.apply(e);
        let stat = static_load_error(&e);
        let (acc, slip) = acceleration_error(&e);
        let traction = traction_limit_error(&e);
        let circle = run_scenario(&scenario_with("circle_arc", apply), |_, _| {}).unwrap();
        let (split, _, _) = circle_split_error(&circle);
        let urdf_robot = cosim::model::load_robot(&urdf(), &cosim::model::JointNames::default())
            .unwrap()
            .with_isotropic_wheels();
        let creep = cosim::engine::slope_creep_m(&urdf_robot, &e, 10.0);
        let paper_res = run_scenario(&scenario_with("paper", apply), |_, _| {}).unwrap();
        let paper_eta = worst(paper_res.comparison.eta_rms_difference);
        let near = run_scenario(&scenario_with("paper_near_critical", apply), |_, _| {}).unwrap();
        let near_eta = worst(near.comparison.eta_rms_difference);
        let rest = near.engine.steps.last().unwrap().friction_lateral_n;
        let rest_lat = rest.iter().map(|f| f.abs()).fold(0.0, f64::max);
        let sbend = run_scenario(&scenario_with("s_bend_slip", apply), |_, _| {}).unwrap();
        let onset = sbend
            .comparison
            .slip
            .iter()
            .filter_map(|w| w.onset_error_s)
            .map(f64::abs)
            .fold(f64::NAN, f64::max);
        let (rms4, rms3) = four_and_three_support_rms(apply);
        let (r4, r3) = (worst(rms4), worst(rms3));
        let same = runs_are_bit_identical(&scenario_with("circle_arc", apply));
        let (held, total, failed) = shipped_scenarios(apply);
        let tipping = tipping_is_a_result(apply);
        println!(
            "| {} | {:.0} ({:.2}×) | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            rate.steps_per_cpu_s,
            rate.steps_per_cpu_s / base,
            rate.steps_per_wall_s,
            cell(format!("{:.3} %", 100.0 * stat), stat <= STATIC_LOAD_TOL),
            cell(
                format!("{:.3} %, {:.1e} m/s", 100.0 * acc, slip),
                acc <= ACCELERATION_TOL && slip < ACCELERATION_SLIP_MPS
            ),
            cell(
                format!("{:+.2} %", 100.0 * traction),
                traction.abs() <= TRACTION_LIMIT_TOL
            ),
            cell(format!("{:.2} %", 100.0 * split), split <= CIRCLE_SPLIT_TOL),
            cell(format!("{creep:.1e} m"), creep < SLOPE_HELD_M),
            cell(format!("{paper_eta:.4}"), paper_eta <= PAPER_ETA_RMS_TOL),
            cell(
                format!("{near_eta:.4}, {rest_lat:.3} N"),
                near_eta <= NEAR_CRITICAL_ETA_RMS_TOL && rest_lat <= REST_LATERAL_N
            ),
            cell(format!("{onset:.3} s"), sbend.comparison.pass),
            cell(
                format!("{:.3} / {:.3} %", 100.0 * r4, 100.0 * r3),
                r4 <= FOUR_SUPPORT_RMS_TOL && r3 <= THREE_SUPPORT_RMS_TOL
            ),
            cell(
                match &same {
                    Ok(()) => "yes".to_string(),
                    Err(e) => e.clone(),
                },
                same.is_ok()
            ),
            cell(
                if failed.is_empty() {
                    format!("{held} / {total}")
                } else {
                    format!("{held} / {total} ({})", failed.join(", "))
                },
                failed.is_empty()
            ),
            cell(
                match &tipping {
                    Ok(()) => "yes".to_string(),
                    Err(e) => e.clone(),
                },
                tipping.is_ok()
            ),
        );
    }
}
