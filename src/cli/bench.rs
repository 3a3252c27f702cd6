//! `cosim bench [SCENARIO]`: speed figures, measured (never asserted), each the median of
//! several repetitions: reference build and sampling, analytic samples per second, engine steps
//! per second (with the per-step readout), a whole `cosim run` (both sides, critical searches,
//! all outputs), a 20-point speed sweep and `cosim check` over the scenario's folder, on all
//! cores.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::json;

use super::Outcome;
use crate::dynamics::predict;
use crate::error::Result;
use crate::pipeline::{analytic, engine_run, run_scenario};
use crate::report::{OutDir, check_and_write, write_atomic};
use crate::scenario::Scenario;
use crate::suite::{check_all, scenarios_in};
use crate::sweep::engine_slip_count;
use crate::trajectory::build_reference;

/// Repetitions of the short figures (the sweep and `check` run three times).
const REPEATS: usize = 5;

/// CPU time this process has used so far (user + system, all threads), s.
fn cpu_s() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

/// A figure measured `n` times: the median wall time and the median CPU time, s (on a loaded
/// machine the wall time grows, the CPU time much less: CPU / cores bounds an idle run's wall).
#[derive(Debug, Clone, Copy)]
struct Timed {
    wall_s: f64,
    cpu_s: f64,
}

/// `f` timed `n` times ([`Timed`]), and the last value it returned.
fn median_of<T>(n: usize, mut f: impl FnMut() -> T) -> (Timed, T) {
    let mut walls = Vec::with_capacity(n);
    let mut cpus = Vec::with_capacity(n);
    let mut last = None;
    for _ in 0..n.max(1) {
        let (t, c) = (Instant::now(), cpu_s());
        last = Some(f());
        walls.push(t.elapsed().as_secs_f64());
        cpus.push(cpu_s() - c);
    }
    let timed = Timed {
        wall_s: median(&mut walls),
        cpu_s: median(&mut cpus),
    };
    (timed, last.expect("n >= 1"))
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
    run: Timed,
    sweep: Timed,
    sweep_slip_count: usize,
    check: Timed,
    check_scenarios: usize,
}

/// Engine steps per second on `s` (the stepping loop with its readout), median of `REPEATS`.
fn engine_rate(s: &Scenario) -> Result<(f64, usize)> {
    let a = analytic(s)?;
    let mut rates = Vec::new();
    let mut steps = 0;
    for _ in 0..REPEATS {
        let e = engine_run(s, &a, |_, _| {})?;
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
    engine_slip_count(s, &speeds)
}

fn measure(file: &Path, s: &Scenario, out: &Path) -> Result<Figures> {
    let (build, reference) = median_of(REPEATS, || build_reference(&s.trajectory));
    let reference = reference.map_err(|e| e.in_file(file, "trajectory"))?;
    let samples = reference.samples.len();
    let p = s.params();
    let (predict, _) = median_of(REPEATS, || {
        predict(&p, &s.model, s.friction_law(), &reference.samples, 0.0)
    });
    let (engine_steps_per_s, engine_steps) = engine_rate(s)?;
    let dir = out.join("bench_run");
    let (run, ran) = median_of(REPEATS, || whole_run(s, &dir));
    let _ = std::fs::remove_dir_all(&dir);
    ran?;
    let (sweep, sweep_slip_count) = median_of(3, || sweep(s));
    let folder = file.parent().unwrap_or(Path::new("."));
    let suite: Vec<Scenario> = scenarios_in(folder)?
        .iter()
        .map(|f| Scenario::load(f))
        .collect::<Result<_>>()?;
    let (check, _) = median_of(3, || check_all(&suite).len());
    Ok(Figures {
        build_s: build.wall_s,
        samples,
        analytic_samples_per_s: samples as f64 / predict.wall_s,
        engine_steps_per_s,
        engine_steps,
        run,
        sweep,
        sweep_slip_count,
        check,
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
    let timed = |what: &str, t: Timed, goal: &str| {
        println!(
            "  {what:<36} {:>10.3} s wall, {:.3} s CPU; goal {goal}",
            t.wall_s, t.cpu_s
        );
    };
    timed("cosim run (both sides, all outputs)", f.run, "<= 0.5 s");
    timed("20-point speed sweep (all cores)", f.sweep, "<= 4 s");
    timed(
        &format!("cosim check ({} scenarios)", f.check_scenarios),
        f.check,
        "<= 3 s",
    );
}

#[derive(Debug, Clone, clap::Args)]
pub(super) struct BenchCommand {
    /// A scenario `.toml` (default `scenarios/paper.toml`).
    #[arg(default_value = "scenarios/paper.toml")]
    scenario: PathBuf,
    /// Output folder for `bench.json`.
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

impl BenchCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        run_bench(&self.scenario, &self.out)
    }
}

fn run_bench(file: &Path, out: &Path) -> Result<Outcome> {
    let s = Scenario::load(file)?;
    crate::report::check_out_folder(out)?;
    let f = measure(file, &s, out)?;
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
        "run_wall_s": f.run.wall_s,
        "run_cpu_s": f.run.cpu_s,
        "sweep_20_speeds_wall_s": f.sweep.wall_s,
        "sweep_20_speeds_cpu_s": f.sweep.cpu_s,
        "sweep_engine_slip_count": f.sweep_slip_count,
        "check_wall_s": f.check.wall_s,
        "check_cpu_s": f.check.cpu_s,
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
