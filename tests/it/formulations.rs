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
use crate::robots::{FOUR_SUPPORT_RMS_TOL, THREE_SUPPORT_RMS_TOL, four_and_three_support_rms};

/// Largest creep at 10° (the robot parked across the slope must hold), m in 5 s.
const SLOPE_HELD_M: f64 = 1e-3;

/// One candidate: its name and the formulation fields it sets (on top of each scenario's own).
struct Candidate {
    name: &'static str,
    apply: fn(&mut EngineSettings),
}

/// The formulation fields of `EngineSettings::default()`, on `e`.
fn today(e: &mut EngineSettings) {
    let d = EngineSettings::default();
    e.solver_iterations = d.solver_iterations;
    e.pgs_iterations = d.pgs_iterations;
    e.stabilization_iterations = d.stabilization_iterations;
    e.joints = d.joints;
    e.friction_model = d.friction_model;
    e.casters = d.casters;
    e.ccd = d.ccd;
}

/// The baseline of issue 22 (impulse joints, 4 substeps × 1 PGS + 1 stabilization pass,
/// Coulomb friction, CCD on, casters on their own bodies).
fn issue_22(e: &mut EngineSettings) {
    e.solver_iterations = 4;
    e.pgs_iterations = 1;
    e.stabilization_iterations = 1;
    e.joints = JointFormulation::Impulse;
    e.friction_model = FrictionFormulation::Coulomb;
    e.casters = CasterMount::Body;
    e.ccd = true;
}

const CANDIDATES: &[Candidate] = &[
    Candidate {
        name: "issue 22: impulse, 4 × (1 + 1), Coulomb, CCD, caster bodies",
        apply: issue_22,
    },
    Candidate {
        name: "default now",
        apply: today,
    },
    Candidate {
        name: "CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
        },
    },
    Candidate {
        name: "Simplified friction",
        apply: |e| {
            issue_22(e);
            e.friction_model = FrictionFormulation::Simplified;
        },
    },
    Candidate {
        name: "4 substeps, no stabilization, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.stabilization_iterations = 0;
        },
    },
    Candidate {
        name: "2 substeps, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.solver_iterations = 2;
        },
    },
    Candidate {
        name: "2 substeps × 2 PGS, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.solver_iterations = 2;
            e.pgs_iterations = 2;
        },
    },
    Candidate {
        name: "1 substep × 4 PGS, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.solver_iterations = 1;
            e.pgs_iterations = 4;
        },
    },
    Candidate {
        name: "compound casters, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Compound;
        },
    },
    Candidate {
        name: "multibody joints, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.joints = JointFormulation::Multibody;
        },
    },
    Candidate {
        name: "multibody, compound casters, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.joints = JointFormulation::Multibody;
            e.casters = CasterMount::Compound;
        },
    },
    Candidate {
        name: "casters auto, CCD off",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Auto;
        },
    },
    Candidate {
        name: "casters auto, CCD off, 3 substeps",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Auto;
            e.solver_iterations = 3;
        },
    },
    Candidate {
        name: "casters auto, CCD off, 2 substeps × 2 PGS",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Auto;
            e.solver_iterations = 2;
            e.pgs_iterations = 2;
        },
    },
    Candidate {
        name: "casters auto, CCD off, 2 substeps × 2 PGS + 2 stabilization",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Auto;
            e.solver_iterations = 2;
            e.pgs_iterations = 2;
            e.stabilization_iterations = 2;
        },
    },
    Candidate {
        name: "casters auto, CCD off, 2 substeps × 3 PGS",
        apply: |e| {
            issue_22(e);
            e.ccd = false;
            e.casters = CasterMount::Auto;
            e.solver_iterations = 2;
            e.pgs_iterations = 3;
        },
    },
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

/// The paper's path at a constant 20 m/s (tests/it/hostile.rs): the model's demand lifts a
/// wheel, a result; an engine that loses a wheel for longer than `max_airborne_s` turns it into
/// an engine-health error. `Ok` when it stays a result, else the error.
fn tipping_is_a_result(apply: fn(&mut EngineSettings)) -> Result<(), String> {
    let paper = std::fs::read_to_string(root().join("scenarios/paper.toml"))
        .unwrap()
        .replace("\"../", &format!("\"{}/", root().display()))
        .replace(
            "cruise_speed_mps = 0.2",
            "cruise_speed_mps = 20\nprofile = \"paper_constant\"",
        );
    let f = write(&scratch("formulations_tipping"), "fast.toml", &paper);
    let mut s = Scenario::load(&f).unwrap();
    apply(&mut s.engine);
    run_scenario(&s, |_, _| {})
        .map(|_| ())
        .map_err(|e| e.to_string())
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
fn shipped_scenarios(apply: fn(&mut EngineSettings)) -> (usize, usize, Vec<String>) {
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
            (c.apply)(&mut e);
            e
        })
        .collect();
    let rates = cosim::formulation_rates(&paper, &settings, 3).unwrap();
    let base = rates[0].steps_per_cpu_s;
    let robot_settings = |apply: fn(&mut EngineSettings)| {
        let mut e = EngineSettings::default();
        apply(&mut e);
        e
    };
    println!(
        "| candidate | steps / CPU s (× issue 22) | steps / wall s | static loads ≤ {STATIC_LOAD_TOL} | acceleration ≤ {ACCELERATION_TOL}, slip < {ACCELERATION_SLIP_MPS} m/s | traction limit ≤ {TRACTION_LIMIT_TOL} | circle split ≤ {CIRCLE_SPLIT_TOL} | 10° slope creep < {SLOPE_HELD_M} m | paper η RMS ≤ {PAPER_ETA_RMS_TOL} | 1 m/s η RMS ≤ {NEAR_CRITICAL_ETA_RMS_TOL}, rest lateral ≤ {REST_LATERAL_N} N | s_bend_slip onset error (gates) | four / three supports RMS ≤ {FOUR_SUPPORT_RMS_TOL} / {THREE_SUPPORT_RMS_TOL} m g | bit-identical | shipped scenarios hold | 20 m/s tipping a result |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (c, rate) in candidates.iter().zip(&rates) {
        let e = robot_settings(c.apply);
        let stat = static_load_error(&e);
        let (acc, slip) = acceleration_error(&e);
        let traction = traction_limit_error(&e);
        let circle = run_scenario(&scenario_with("circle_arc", c.apply), |_, _| {}).unwrap();
        let (split, _, _) = circle_split_error(&circle);
        let urdf_robot = cosim::model::load_robot(&urdf(), &cosim::model::JointNames::default())
            .unwrap()
            .with_isotropic_wheels();
        let creep = cosim::engine::slope_creep_m(&urdf_robot, &e, 10.0);
        let paper_res = run_scenario(&scenario_with("paper", c.apply), |_, _| {}).unwrap();
        let paper_eta = paper_res
            .comparison
            .eta_rms_difference
            .into_iter()
            .fold(0.0, f64::max);
        let near = run_scenario(&scenario_with("paper_near_critical", c.apply), |_, _| {}).unwrap();
        let near_eta = near
            .comparison
            .eta_rms_difference
            .into_iter()
            .fold(0.0, f64::max);
        let rest = near.engine.steps.last().unwrap().friction_lateral_n;
        let rest_lat = rest.iter().map(|f| f.abs()).fold(0.0, f64::max);
        let sbend = run_scenario(&scenario_with("s_bend_slip", c.apply), |_, _| {}).unwrap();
        let onset = sbend
            .comparison
            .slip
            .iter()
            .filter_map(|w| w.onset_error_s)
            .map(f64::abs)
            .fold(f64::NAN, f64::max);
        let (rms4, rms3) = four_and_three_support_rms(c.apply);
        let (r4, r3) = (
            rms4.into_iter().fold(0.0, f64::max),
            rms3.into_iter().fold(0.0, f64::max),
        );
        let same = runs_are_bit_identical(&scenario_with("circle_arc", c.apply));
        let (held, total, failed) = shipped_scenarios(c.apply);
        let tipping = tipping_is_a_result(c.apply);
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
