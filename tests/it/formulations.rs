//! The engine's formulation, measured (issue 22): one row per candidate `[engine]`
//! formulation, its engine steps per CPU second on the paper run and every fidelity figure the
//! tests gate, each against the same tolerance as its test. A measurement, not a gate:
//!
//! ```sh
//! nice cargo test --test it formulation_table -- --ignored --nocapture
//! ```
//!
//! prints the Markdown table of `docs/engine-formulation.md` (`COSIM_FORMULATIONS=TEXT`: only
//! the candidates whose name contains TEXT, beside the baseline). The candidates, their speed
//! and their slope creep come from `cosim bench --formulations` (`src/bench/formulations.rs`,
//! its `formulations.json`); the fidelity figures are measured here.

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

/// The formulation fields of `[engine]` that a candidate sets (`formulations.json`'s
/// `formulation`, by their `[engine]` names).
#[derive(Debug, Clone, Copy, serde::Deserialize)]
struct Formulation {
    solver_iterations: usize,
    pgs_iterations: usize,
    stabilization_iterations: usize,
    joints: JointFormulation,
    friction_model: FrictionFormulation,
    casters: CasterMount,
    ccd: bool,
}

/// One candidate as `cosim bench --formulations` measured it.
#[derive(Debug, Clone, serde::Deserialize)]
struct Candidate {
    name: String,
    formulation: Formulation,
    steps_per_cpu_s: f64,
    steps_per_wall_s: f64,
    speed_vs_baseline: f64,
    slope_creep_m: f64,
}

impl Candidate {
    /// Sets the candidate's formulation fields on `e`, leaving the others.
    fn apply(&self, e: &mut EngineSettings) {
        let f = self.formulation;
        e.solver_iterations = f.solver_iterations;
        e.pgs_iterations = f.pgs_iterations;
        e.stabilization_iterations = f.stabilization_iterations;
        e.joints = f.joints;
        e.friction_model = f.friction_model;
        e.casters = f.casters;
        e.ccd = f.ccd;
    }
}

/// The candidates whose name contains `COSIM_FORMULATIONS` (all without it) and the baseline,
/// measured by `cosim bench --formulations` on the paper run.
fn measured() -> Vec<Candidate> {
    let filter = std::env::var("COSIM_FORMULATIONS").unwrap_or_default();
    let out = scratch("formulations_bench");
    let o = cosim(
        &[
            "bench",
            "scenarios/paper.toml",
            &format!("--formulations={filter}"),
            "--out",
            s(&out),
        ],
        &root(),
    );
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("formulations.json")).unwrap())
            .unwrap();
    serde_json::from_value(json["candidates"].clone()).unwrap()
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
    let candidates = measured();

    println!(
        "| candidate | steps / CPU s (× issue 22) | steps / wall s | static loads ≤ {STATIC_LOAD_TOL} | acceleration ≤ {ACCELERATION_TOL}, slip < {ACCELERATION_SLIP_MPS} m/s | traction limit ≤ {TRACTION_LIMIT_TOL} | circle split ≤ {CIRCLE_SPLIT_TOL} | 10° slope creep < {SLOPE_HELD_M} m | paper η RMS ≤ {PAPER_ETA_RMS_TOL} | 1 m/s η RMS ≤ {NEAR_CRITICAL_ETA_RMS_TOL}, rest lateral ≤ {REST_LATERAL_N} N | s_bend_slip onset error (gates) | four / three supports RMS ≤ {FOUR_SUPPORT_RMS_TOL} / {THREE_SUPPORT_RMS_TOL} m g | bit-identical | shipped scenarios hold | 20 m/s tipping a result |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in &candidates {
        let mut e = EngineSettings::default();
        c.apply(&mut e);
        let apply = |e: &mut EngineSettings| c.apply(e);
        let stat = static_load_error(&e);
        let (acc, slip) = acceleration_error(&e);
        let traction = traction_limit_error(&e);
        let circle = run_scenario(&scenario_with("circle_arc", apply), |_, _| {}).unwrap();
        let (split, _, _) = circle_split_error(&circle);
        let creep = c.slope_creep_m;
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
            c.steps_per_cpu_s,
            c.speed_vs_baseline,
            c.steps_per_wall_s,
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
