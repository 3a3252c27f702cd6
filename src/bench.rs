//! Speed figures of one scenario, measured (never asserted), each the median of several
//! repetitions: reference build and sampling, analytic samples per second, engine steps per
//! wall and CPU second (with the per-step readout, the settle and the build), a whole run (both sides, critical searches, all
//! outputs), a 20-point speed sweep and a check of the scenario's folder, on all cores.
//! `cosim bench` prints them and writes them as `bench.json`; `cosim bench --formulations` measures
//! the candidate engine formulations instead ([`formulations`]).

use std::path::Path;
use std::time::Instant;

use crate::dynamics::predict_stream;
use crate::error::Result;
use crate::output::{Mode, OutDir};
use crate::pipeline::{analytic, engine_run, run_scenario};
use crate::report::check_and_write;
use crate::scenario::Scenario;
use crate::suite::{check_all, load_all, scenarios_in};
use crate::sweep::engine_slip_count;

pub(crate) mod formulations;
pub(crate) mod instructions;

/// Repetitions of the short figures (the sweep and the check run [`LONG_REPEATS`] times).
pub(crate) const REPEATS: usize = 5;

/// Repetitions of the sweep and the check.
const LONG_REPEATS: usize = 3;

/// The speed goals of issue 13 (reported beside the figures, never asserted): engine steps
/// per second at least, then a run's, the 20-point sweep's and the check's wall time at most, s.
pub(crate) const GOAL_ENGINE_STEPS_PER_S: u32 = 184_000;
pub(crate) const GOAL_RUN_WALL_S: f64 = 0.5;
pub(crate) const GOAL_SWEEP_WALL_S: f64 = 4.0;
pub(crate) const GOAL_CHECK_WALL_S: f64 = 3.0;

/// A figure measured `n` times: the median wall time and the median CPU time, s (on a loaded
/// machine the wall time grows, the CPU time much less: CPU / cores bounds an idle run's wall).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Timed {
    /// Median wall time, s.
    pub(crate) wall_s: f64,
    /// Median CPU time (all threads), s.
    pub(crate) cpu_s: f64,
}

/// `f` timed `n` times (at least once; [`Timed`]), and the last value it returned.
fn median_of<T>(n: usize, mut f: impl FnMut() -> T) -> (Timed, T) {
    let mut walls = Vec::with_capacity(n);
    let mut cpus = Vec::with_capacity(n);
    let mut last = None;
    for _ in 0..n.max(1) {
        let (t, c) = (Instant::now(), crate::os::cpu_time_s());
        last = Some(f());
        walls.push(t.elapsed().as_secs_f64());
        cpus.push(crate::os::cpu_time_s() - c);
    }
    let timed = Timed {
        wall_s: median(&mut walls),
        cpu_s: median(&mut cpus),
    };
    (timed, last.expect("n >= 1"))
}

/// The median of `v` (the upper one of an even count); sorts `v`.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The measured figures of one scenario.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Figures {
    /// Median wall time of building and sampling the reference, s.
    pub(crate) build_s: f64,
    /// How many reference samples.
    pub(crate) samples: usize,
    /// Analytic prediction rate, samples per second (median wall time).
    pub(crate) analytic_samples_per_s: f64,
    /// Engine rate with the per-step readout, steps per wall and per CPU second (median of
    /// [`REPEATS`] runs).
    pub(crate) engine: Rate,
    /// A whole run: both sides, the critical searches, every output.
    pub(crate) run: Timed,
    /// The 20-point speed sweep (verdicts only) on all cores.
    pub(crate) sweep: Timed,
    /// How many of the sweep's 20 speeds slipped in the engine.
    pub(crate) sweep_slip_count: usize,
    /// Checking every scenario in the scenario's folder.
    pub(crate) check: Timed,
    /// How many scenarios that folder holds.
    pub(crate) check_scenarios: usize,
}

impl Figures {
    /// The figures as `bench.json` holds them: the scenario's `name`, the machine's `cores` and
    /// profile, each figure, and the goals beside them.
    pub(crate) fn json(&self, name: &str, cores: usize) -> serde_json::Value {
        let f = self;
        serde_json::json!({
            "scenario": name,
            "machine": { "cores": cores, "profile": if cfg!(debug_assertions) { "dev" } else { "release" } },
            "repeats": REPEATS,
            "reference_build_and_sample_s": f.build_s,
            "reference_samples": f.samples,
            "analytic_samples_per_s": f.analytic_samples_per_s,
            "engine_steps_per_s": f.engine.steps_per_wall_s,
            "engine_steps_per_cpu_s": f.engine.steps_per_cpu_s,
            "engine_steps": f.engine.steps,
            "run_wall_s": f.run.wall_s,
            "run_cpu_s": f.run.cpu_s,
            "sweep_20_speeds_wall_s": f.sweep.wall_s,
            "sweep_20_speeds_cpu_s": f.sweep.cpu_s,
            "sweep_engine_slip_count": f.sweep_slip_count,
            "check_wall_s": f.check.wall_s,
            "check_cpu_s": f.check.cpu_s,
            "check_scenarios": f.check_scenarios,
            "goals": {
                "engine_steps_per_s_min": GOAL_ENGINE_STEPS_PER_S,
                "run_wall_s_max": GOAL_RUN_WALL_S,
                "sweep_20_speeds_wall_s_max": GOAL_SWEEP_WALL_S,
                "check_wall_s_max": GOAL_CHECK_WALL_S,
            },
        })
    }
}

/// Engine speed of one formulation: steps per wall second and per CPU second.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rate {
    /// Engine steps per wall-clock second (median of the rounds).
    pub(crate) steps_per_wall_s: f64,
    /// Engine steps per CPU second of this process (median of the rounds).
    pub(crate) steps_per_cpu_s: f64,
    /// Engine steps of one run.
    pub(crate) steps: usize,
}

/// The engine loop of `s` under each of `candidates` (its `[engine]` section replaced), run in
/// turn `rounds` times (candidate 1, 2, …, then again), so that a change of the machine's load
/// falls on every candidate alike; the median rate of each. Settling and building the world are
/// inside the timing (as they are in every run); the analytic side is computed once, outside.
pub(crate) fn formulation_rates(
    s: &Scenario,
    candidates: &[crate::engine::EngineSettings],
    rounds: usize,
) -> Result<Vec<Rate>> {
    let a = analytic(s)?;
    let mut walls = vec![Vec::new(); candidates.len()];
    let mut cpus = vec![Vec::new(); candidates.len()];
    let mut steps = 0;
    for _ in 0..rounds.max(1) {
        for (k, engine) in candidates.iter().enumerate() {
            let sk = Scenario {
                engine: *engine,
                ..s.clone()
            };
            let (t, c) = (Instant::now(), crate::os::cpu_time_s());
            steps = engine_run(&sk, &a, |_, _| {})?.step_count;
            walls[k].push(steps as f64 / t.elapsed().as_secs_f64());
            cpus[k].push(steps as f64 / (crate::os::cpu_time_s() - c));
        }
    }
    Ok(walls
        .iter_mut()
        .zip(&mut cpus)
        .map(|(w, c)| Rate {
            steps_per_wall_s: median(w),
            steps_per_cpu_s: median(c),
            steps,
        })
        .collect())
}

/// What `cosim run` does after loading: both sides, the critical searches, the finiteness
/// check and every output, into `dir`.
fn whole_run(s: &Scenario, dir: &Path) -> Result<()> {
    let res = run_scenario(s, |_, _| {})?;
    check_and_write(&res, &OutDir::check(dir, Mode::Replace, false, &[])?)
}

/// The 20-point speed sweep (0.1 to 2.0 m/s, verdicts only) on all cores; how many slipped.
fn sweep(s: &Scenario) -> usize {
    let speeds: Vec<f64> = (1..=20).map(|k| 0.1 * k as f64).collect();
    engine_slip_count(s, &speeds)
}

/// The figures of `s` (loaded from `file`; the check covers `file`'s folder). The whole run
/// writes into `out/bench_run`, removed afterwards.
pub(crate) fn measure(file: &Path, s: &Scenario, out: &Path) -> Result<Figures> {
    let (build, reference) = median_of(REPEATS, || s.reference());
    let reference = reference.map_err(|e| e.in_file(file, "trajectory"))?;
    let samples = reference.count;
    let p = s.params();
    let (predict, _) = median_of(REPEATS, || {
        predict_stream(
            &p,
            &s.model,
            s.friction_law(),
            reference.stream(),
            s.slip_rule(),
            [reference.count, reference.stride],
        )
    });
    let engine = formulation_rates(s, &[s.engine], REPEATS)?[0];
    let dir = out.join("bench_run");
    let (run, ran) = median_of(REPEATS, || whole_run(s, &dir));
    let _ = std::fs::remove_dir_all(&dir);
    ran?;
    let (sweep, sweep_slip_count) = median_of(LONG_REPEATS, || sweep(s));
    let folder = file.parent().unwrap_or(Path::new("."));
    let suite = load_all(&scenarios_in(folder)?)?;
    let (check, _) = median_of(LONG_REPEATS, || check_all(&suite, None).len());
    Ok(Figures {
        build_s: build.wall_s,
        samples,
        analytic_samples_per_s: samples as f64 / predict.wall_s,
        engine,
        run,
        sweep,
        sweep_slip_count,
        check,
        check_scenarios: suite.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_is_the_middle_value_and_the_upper_of_an_even_count() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 3.0);
        assert_eq!(median(&mut [7.0]), 7.0);
    }

    #[test]
    fn median_of_runs_n_times_at_least_once_and_keeps_the_last_value() {
        let mut calls = 0;
        let (t, last) = median_of(4, || {
            calls += 1;
            calls
        });
        assert_eq!((calls, last), (4, 4));
        assert!(t.wall_s >= 0.0 && t.cpu_s >= 0.0, "{t:?}");
        let mut calls = 0;
        let (_, last) = median_of(0, || {
            calls += 1;
            calls
        });
        assert_eq!(last, 1);
    }

    #[test]
    fn cpu_time_is_finite_and_grows_with_work() {
        let before = crate::os::cpu_time_s();
        let mut x = 0u64;
        let clock = Instant::now();
        while clock.elapsed().as_secs_f64() < 0.05 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let after = crate::os::cpu_time_s();
        assert!(before.is_finite() && after.is_finite());
        assert!(after > before, "{before} -> {after}");
    }
}
