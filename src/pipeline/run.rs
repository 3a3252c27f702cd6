//! One run: the engine driven by the analytic side's commands, compared with it as it goes (the
//! one loop, [`Session::drive`](crate::engine)), with the critical searches beside it.

use std::time::Instant;

use super::critical::critical;
use super::fastest::fastest_profile;
use super::{Analytic, BuiltReference, RunResult, Verdict, analytic, analytic_from};
use crate::compare::{CompareInputs, Comparer, Comparison};
use crate::dynamics::{DynSample, Predictor};
use crate::engine::{DriveCommand, EngineRun, EngineStep, StartState};
use crate::error::Result;
use crate::scenario::Scenario;
use crate::trajectory::Sample;

/// The engine's start: the reference's first pose and twist.
fn start_state(a: &Analytic) -> StartState {
    let first = a.reference.samples[0];
    StartState {
        x_m: first.x_m,
        y_m: first.y_m,
        theta_rad: first.theta_rad,
        v_mps: first.v_mps,
        omega_radps: first.omega_radps,
    }
}

/// The feed-forward command for the reference sample `x` and its prediction `d`.
fn command(x: &Sample, d: &DynSample) -> DriveCommand {
    DriveCommand {
        t_s: d.t_s,
        tau_ff_nm: d.tau_nm,
        wheel_speed_ref_radps: d.wheel_speed_radps,
        reference_position_m: [x.x_m, x.y_m],
    }
}

/// The model of a scenario's analytic side, one sample at a time.
fn predictor<'a>(s: &'a Scenario, a: &'a Analytic) -> Predictor<'a> {
    Predictor::new(&a.params, &s.model, s.friction_law(), s.slip_rule())
}

/// The engine alone, driven by every command of a scenario's analytic side, computed up front
/// (the bench's engine loop; a run streams them instead). `progress` gets (step, total steps).
pub(crate) fn engine_run(
    s: &Scenario,
    a: &Analytic,
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let model = predictor(s, a);
    let commands: Vec<DriveCommand> = a
        .reference
        .stream()
        .map(|x| command(&x, &model.sample(&x)))
        .collect();
    crate::backend::run(
        &s.robot,
        s.engine_friction_law(),
        &s.engine,
        s.trajectory.dt_s,
        &start_state(a),
        &commands,
        progress,
    )
}

/// Every compared sample as the run goes: the reference, its prediction and the engine's step
/// (the full-rate time series is written from here; an error stops the run).
pub type Observer<'a> = dyn FnMut(&Sample, &DynSample, &EngineStep) -> Result<()> + Send + 'a;

/// The engine driven by a scenario's analytic side, compared with it as it runs: each reference
/// sample with its prediction (the kept ones when every sample is kept; else streamed again,
/// [`Reference::stream`](crate::trajectory::Reference::stream), and solved again: the same
/// numbers), and the command, the engine's step and the comparison's sums made from them one
/// sample at a time; only the kept steps are held.
/// `progress` gets (engine step, total steps).
fn engine_and_compare(
    s: &Scenario,
    a: &Analytic,
    progress: impl FnMut(usize, usize),
    observe: &mut Observer<'_>,
) -> Result<(EngineRun, Comparison)> {
    let r = &a.reference;
    let mut session = crate::backend::session(
        &s.robot,
        s.engine_friction_law(),
        &s.engine,
        s.trajectory.dt_s,
        &start_state(a),
        r.reach_m,
    )?;
    let mut comparer = Comparer::new(CompareInputs {
        prediction: &a.prediction,
        features: &a.features,
        static_loads_n: a.static_loads_n,
        mu: s.mu,
        thresholds: &s.slip,
        tolerances: &s.tolerances,
        expect: &s.expect,
        half_track_m: a.params.half_track_m,
        dt_s: s.trajectory.dt_s,
        lift_min_s: s.engine.max_airborne_s,
        motors: [s.robot.left.motor, s.robot.right.motor],
        placeholder_wheels: s.urdf_robot.plausibility.placeholder_wheels(),
    });
    let model = predictor(s, a);
    // A run that keeps every sample has them at hand; a longer one computes them again.
    let mut samples: Box<dyn Iterator<Item = (Sample, DynSample)>> = if r.stride == 1 {
        Box::new(
            r.samples
                .iter()
                .copied()
                .zip(a.prediction.samples.iter().copied()),
        )
    } else {
        Box::new(r.stream().map(|x| (x, model.sample(&x))))
    };
    let mut kept = Vec::with_capacity(r.samples.len());
    session.drive(
        &mut samples,
        r.count,
        |(reference, model)| command(reference, model),
        |k, (reference, model), step| {
            comparer.push(&reference, &model, &step);
            observe(&reference, &model, &step)?;
            if crate::series::kept(k, r.count, r.stride) {
                kept.push(step);
            }
            Ok(())
        },
        progress,
    )?;
    // The model's side of the path verdict goes on to the path's end.
    for (reference, model) in samples {
        comparer.push_model(&reference, &model);
    }
    let engine = session.finish(kept);
    let comparison = comparer.finish(&engine);
    Ok((engine, comparison))
}

/// Runs both sides of a scenario and compares them; the critical searches run on one core
/// while the engine runs on the other. `progress` gets (engine step, total steps).
pub fn run_scenario(s: &Scenario, progress: impl FnMut(usize, usize) + Send) -> Result<RunResult> {
    let clock = Instant::now();
    run_analysed(s, analytic(s)?, clock, progress, &mut |_, _, _| Ok(()))
}

/// [`run_scenario`] from the scenario's analytic side, already computed (from the `clock` that
/// times the run), with every compared sample given to `observe` as the engine runs: its inputs
/// are known good before anything is written.
pub fn run_analysed(
    s: &Scenario,
    analytic: Analytic,
    clock: Instant,
    progress: impl FnMut(usize, usize) + Send,
    observe: &mut Observer<'_>,
) -> Result<RunResult> {
    let ((critical, path_profile, analytic_wall_s), sides) = rayon::join(
        || {
            // The friction-limited profile of the path, for the run's outputs, unless it
            // already times the reference (a motion the limits do not let move is simply not
            // given one).
            let path_profile = analytic.fastest.is_none().then(|| {
                fastest_profile(s, &analytic.params, &analytic.reference)
                    .ok()
                    .flatten()
            });
            (
                critical(s, &analytic),
                path_profile.flatten(),
                clock.elapsed().as_secs_f64(),
            )
        },
        || engine_and_compare(s, &analytic, progress, observe),
    );
    let (engine, comparison) = sides?;
    Ok(RunResult {
        scenario: s.clone(),
        verdict: Verdict {
            analytic,
            engine,
            comparison,
            total_wall_s: clock.elapsed().as_secs_f64(),
        },
        critical,
        path_profile,
        analytic_wall_s,
        confirmation: None,
    })
}

/// Runs both sides of a scenario and compares them, without the critical searches.
pub fn verdict(s: &Scenario) -> Result<Verdict> {
    verdict_with(s, s.reference())
}

/// [`verdict`], with the reference `reference` (a shared one, for instance).
pub(crate) fn verdict_with(s: &Scenario, reference: BuiltReference) -> Result<Verdict> {
    let clock = Instant::now();
    let analytic = analytic_from(s, reference)?;
    let (engine, comparison) = engine_and_compare(s, &analytic, |_, _| {}, &mut |_, _, _| Ok(()))?;
    Ok(Verdict {
        analytic,
        engine,
        comparison,
        total_wall_s: clock.elapsed().as_secs_f64(),
    })
}
