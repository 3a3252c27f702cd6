//! The engine's per-wheel lateral forces against the model's split (issue: a warm-started
//! antisymmetric lateral pair between the two rigid wheel contacts that never relaxed).

use cosim::engine::EngineSettings;
use cosim::pipeline::{RunResult, run_scenario};
use cosim::scenario::Scenario;

use crate::common::*;

/// Tolerance of each wheel's lateral force on the steady circle against the model's share,
/// relative.
pub const CIRCLE_SPLIT_TOL: f64 = 0.02;

/// Tolerance of the engine vs predicted η RMS on the paper path at 0.2 m/s.
pub const PAPER_ETA_RMS_TOL: f64 = 0.01;

/// Tolerance of the engine vs predicted η RMS on the paper path at 1 m/s.
pub const NEAR_CRITICAL_ETA_RMS_TOL: f64 = 0.03;

/// Largest lateral force left on a wheel at rest after the paper path at 1 m/s, N.
pub const REST_LATERAL_N: f64 = 0.05;

/// The shipped scenario `name` with `engine` applied to its `[engine]` section.
pub fn scenario_with(name: &str, engine: impl FnOnce(&mut EngineSettings)) -> Scenario {
    let mut s = Scenario::load(&root().join(format!("scenarios/{name}.toml"))).unwrap();
    engine(&mut s.engine);
    s
}

fn run(name: &str, relaxation_length_m: Option<f64>) -> RunResult {
    let s = scenario_with(name, |e| {
        if let Some(l) = relaxation_length_m {
            e.friction_relaxation_length_m = l;
        }
    });
    run_scenario(&s, |_, _| {}).unwrap()
}

/// Centred moving average over `half + 1 + half` samples (shorter at the ends).
fn smooth(x: &[f64], half: usize) -> Vec<f64> {
    (0..x.len())
        .map(|k| {
            let w = &x[k.saturating_sub(half)..(k + half + 1).min(x.len())];
            w.iter().sum::<f64>() / w.len() as f64
        })
        .collect()
}

/// Each wheel's lateral force over the cruise of `circle_arc` (21 ms averages) against the
/// model's share: the worst relative error, with its wheel and time.
pub fn circle_split_error(res: &RunResult) -> (f64, usize, f64) {
    let cruise = res.scenario.trajectory.cruise_speed_mps;
    let pred = &res.analytic.prediction.samples;
    let steps = &res.engine.steps;
    // The cruise at constant speed, from 50 ms after the ramp (the robot's own transient).
    let first = res
        .analytic
        .reference
        .samples
        .iter()
        .position(|s| (s.v_mps - cruise).abs() < 1e-12)
        .unwrap()
        + 50;
    let last = res
        .analytic
        .reference
        .samples
        .iter()
        .rposition(|s| (s.v_mps - cruise).abs() < 1e-12)
        .unwrap();
    let mut worst = (0.0, 0, 0.0);
    for w in 0..2 {
        // 21 ms averages: the engine's lateral force blips for one step now and then when its
        // contact manifold is rebuilt.
        let eng = smooth(
            &steps
                .iter()
                .map(|s| s.friction_lateral_n[w])
                .collect::<Vec<_>>(),
            10,
        );
        let model = smooth(&pred.iter().map(|s| s.lateral_n[w]).collect::<Vec<_>>(), 10);
        for k in first..last {
            let rel = eng[k] / model[k] - 1.0;
            if rel.is_nan() || rel.abs() > worst.0 {
                worst = (rel.abs(), w, steps[k].t_s);
            }
        }
    }
    worst
}

#[test]
fn on_a_steady_circle_each_wheel_carries_the_models_share_for_the_whole_arc() {
    let (err, w, t) = circle_split_error(&run("circle_arc", None));
    assert!(
        err <= CIRCLE_SPLIT_TOL,
        "wheel {w}, t = {t:.3} s: engine vs model lateral force {:+.2} %",
        100.0 * err
    );
}

#[test]
fn after_the_paper_path_at_1_mps_no_lateral_preload_is_left_and_eta_follows_the_model() {
    let res = run("paper_near_critical", None);
    let rest = res.engine.steps.last().unwrap();
    assert!(rest.v_mps.abs() < 1e-3, "not at rest: {} m/s", rest.v_mps);
    for f in rest.friction_lateral_n {
        assert!(f.abs() <= REST_LATERAL_N, "lateral force at rest {f} N");
    }
    for d in res.comparison.eta_rms_difference {
        assert!(
            d <= NEAR_CRITICAL_ETA_RMS_TOL,
            "engine vs predicted eta RMS {d} at 1 m/s"
        );
    }
    // rapier's own warm start (never forget) locks in the pair this test exists to catch.
    let locked = run("paper_near_critical", Some(f64::INFINITY));
    let rest = locked.engine.steps.last().unwrap();
    assert!(
        rest.friction_lateral_n.iter().all(|f| f.abs() > 1.0),
        "expected a locked-in pair without relaxation: {:?}",
        rest.friction_lateral_n
    );
}

#[test]
fn on_the_paper_path_at_0_2_mps_per_wheel_eta_follows_the_model() {
    let res = run("paper", None);
    for d in res.comparison.eta_rms_difference {
        assert!(
            d <= PAPER_ETA_RMS_TOL,
            "engine vs predicted eta RMS {d} at 0.2 m/s"
        );
    }
}
