//! `cosim bench [SCENARIO]`: speed figures, measured (never asserted), each the median of
//! several repetitions: reference build and sampling, analytic samples per second, engine steps
//! per second (with the per-step readout), a whole `cosim run` (both sides, critical searches,
//! all outputs), a 20-point speed sweep and `cosim check` over the scenario's folder, on all
//! cores.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::json;

use super::Outcome;
use super::check::{check_all, scenarios_in};
use crate::dynamics::predict;
use crate::engine::run;
use crate::error::{Error, Result};
use crate::pipeline::{analytic, commands, run_scenario, start_state, verdict};
use crate::report::{OutDir, check_and_write, write_atomic};
use crate::scenario::Scenario;
use crate::trajectory::build_reference;

/// Repetitions of the short figures (the sweep and `check` run three times).
const REPEATS: usize = 5;

/// The median of `n` wall times of `f`, s, and the last value it returned.
fn median_of<T>(n: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut walls = Vec::with_capacity(n);
    let mut last = None;
    for _ in 0..n.max(1) {
        let t = Instant::now();
        last = Some(f());
        walls.push(t.elapsed().as_secs_f64());
    }
    (median(&mut walls), last.expect("n >= 1"))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The measured figures.
struct Figures {
    build_s: f64,
    samples: usize,
    analytic_samples_per_s: f64,
    engine_steps_per_s: f64,
    engine_steps: usize,
    run_wall_s: f64,
    sweep_wall_s: f64,
    sweep_slip_count: usize,
    check_wall_s: f64,
    check_scenarios: usize,
}

/// Engine steps per second on `s` (the stepping loop with its readout), median of `REPEATS`.
fn engine_rate(s: &Scenario) -> Result<(f64, usize)> {
    let a = analytic(s)?;
    let cmds = commands(&a);
    let start = start_state(&a);
    let mut rates = Vec::new();
    let mut steps = 0;
    for _ in 0..REPEATS {
        let e = run(
            &s.robot,
            s.engine_mu,
            &s.engine,
            s.trajectory.dt_s,
            &start,
            &cmds,
            |_, _| {},
        )?;
        steps = e.steps.len();
        rates.push(steps as f64 / e.wall_s);
    }
    Ok((median(&mut rates), steps))
}

/// What `cosim run` does after loading: both sides, the critical searches, the finiteness
/// check and every output, into `dir`.
fn whole_run(s: &Scenario, dir: &Path) -> Result<()> {
    let res = run_scenario(s, |_, _| {})?;
    check_and_write(&res, &OutDir::check(dir, false, &[])?)
}

/// The 20-point speed sweep (0.1 to 2.0 m/s, verdicts only) on all cores; how many slipped.
fn sweep(s: &Scenario) -> usize {
    let speeds: Vec<f64> = (1..=20).map(|k| 0.1 * k as f64).collect();
    speeds
        .par_iter()
        .map(|v| {
            s.with_speed(*v)
                .and_then(|x| verdict(&x))
                .map(|r| r.comparison.engine_slip)
                .unwrap_or(true)
        })
        .filter(|slipped| *slipped)
        .count()
}

fn measure(file: &Path, s: &Scenario, out: &Path) -> Result<Figures> {
    let (build_s, reference) = median_of(REPEATS, || build_reference(&s.trajectory));
    let reference =
        reference.map_err(|(f, m)| Error::invalid(file, format!("trajectory.{f}"), m))?;
    let samples = reference.samples.len();
    let p = s.params();
    let (predict_s, _) = median_of(REPEATS, || {
        predict(&p, &s.model, s.mu, &reference.samples, 0.0)
    });
    let (engine_steps_per_s, engine_steps) = engine_rate(s)?;
    let dir = out.join("bench_run");
    let (run_wall_s, ran) = median_of(REPEATS, || whole_run(s, &dir));
    let _ = std::fs::remove_dir_all(&dir);
    ran?;
    let (sweep_wall_s, sweep_slip_count) = median_of(3, || sweep(s));
    let folder = file.parent().unwrap_or(Path::new("."));
    let suite: Vec<Scenario> = scenarios_in(folder)?
        .iter()
        .map(|f| Scenario::load(f))
        .collect::<Result<_>>()?;
    let (check_wall_s, _) = median_of(3, || check_all(&suite).len());
    Ok(Figures {
        build_s,
        samples,
        analytic_samples_per_s: samples as f64 / predict_s,
        engine_steps_per_s,
        engine_steps,
        run_wall_s,
        sweep_wall_s,
        sweep_slip_count,
        check_wall_s,
        check_scenarios: suite.len(),
    })
}

fn print_figures(s: &Scenario, f: &Figures, cores: usize) {
    let profile = if cfg!(debug_assertions) {
        "dev profile"
    } else {
        "release"
    };
    println!(
        "benchmark on {} ({cores} cores, {profile}; medians)",
        s.name
    );
    println!(
        "  build + sample reference at dt = {} s  {:>10.3} s ({} samples)",
        s.trajectory.dt_s, f.build_s, f.samples
    );
    println!(
        "  analytic samples per second          {:>10.0}",
        f.analytic_samples_per_s
    );
    println!(
        "  engine steps per second (readout)    {:>10.0}   goal >= 184000",
        f.engine_steps_per_s
    );
    println!(
        "  cosim run (both sides, all outputs)  {:>10.3} s goal <= 0.5 s",
        f.run_wall_s
    );
    println!(
        "  20-point speed sweep (all cores)     {:>10.3} s goal <= 4 s",
        f.sweep_wall_s
    );
    println!(
        "  cosim check ({} scenarios)           {:>10.3} s goal <= 3 s",
        f.check_scenarios, f.check_wall_s
    );
}

pub fn run_bench(file: &Path, out: PathBuf) -> Result<Outcome> {
    let s = Scenario::load(file)?;
    crate::report::check_out_folder(&out)?;
    let f = measure(file, &s, &out)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let figures = json!({
        "scenario": s.name,
        "machine": { "cores": cores, "profile": if cfg!(debug_assertions) { "dev" } else { "release" } },
        "repeats": REPEATS,
        "reference_build_and_sample_s": f.build_s,
        "reference_samples": f.samples,
        "analytic_samples_per_s": f.analytic_samples_per_s,
        "engine_steps_per_s": f.engine_steps_per_s,
        "engine_steps": f.engine_steps,
        "run_wall_s": f.run_wall_s,
        "sweep_20_speeds_wall_s": f.sweep_wall_s,
        "sweep_engine_slip_count": f.sweep_slip_count,
        "check_wall_s": f.check_wall_s,
        "check_scenarios": f.check_scenarios,
        "goals": {
            "engine_steps_per_s_min": 184000,
            "run_wall_s_max": 0.5,
            "sweep_20_speeds_wall_s_max": 4.0,
            "check_wall_s_max": 3.0,
        },
    });
    print_figures(&s, &f, cores);
    let path = out.join("bench.json");
    write_atomic(
        &path,
        (serde_json::to_string_pretty(&figures).expect("plain data") + "\n").as_bytes(),
    )?;
    println!("figures in {}", path.display());
    Ok(Outcome::Ok)
}
