//! `cosim bench [SCENARIO]`: speed figures, measured (never asserted): reference build and
//! sampling, analytic samples per second, engine steps per second, a whole `cosim run`, and a
//! 20-point speed sweep on all cores.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::json;

use super::Outcome;
use crate::dynamics::predict;
use crate::engine::run;
use crate::pipeline::{analytic, commands, run_scenario, start_state};
use crate::report::{write_atomic, write_outputs};
use crate::scenario::Scenario;
use crate::trajectory::build_reference;

fn best_of<T>(n: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..n {
        let t = Instant::now();
        let v = f();
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(v);
    }
    (best, last.expect("n >= 1"))
}

pub fn run_bench(file: &Path, out: PathBuf) -> crate::Result<Outcome> {
    let s = Scenario::load(file)?;
    let (build_s, reference) = best_of(3, || build_reference(&s.trajectory));
    let reference = reference.map_err(|e| e.in_file(file, "trajectory"))?;
    let n = reference.samples.len();
    let p = s.params();
    let (predict_s, _) = best_of(3, || predict(&p, &s.model, s.mu, &reference.samples, 0.0));
    let a = analytic(&s)?;
    let cmds = commands(&a);
    let start = start_state(&a);
    let (_, engine) = best_of(1, || {
        run(
            &s.robot,
            s.engine_mu,
            &s.engine,
            s.trajectory.dt_s,
            &start,
            &cmds,
            |_, _| {},
        )
    });
    let engine = engine?;
    let steps_per_s = engine.steps.len() as f64 / engine.wall_s;
    let (run_s, res) = best_of(1, || run_scenario(&s, |_, _| {}));
    let res = res?;
    let tmp = crate::report::OutDir::check(&out.join("bench_run"), false, &[])?;
    let (write_s, w) = best_of(1, || write_outputs(&res, &tmp));
    w?;
    let speeds: Vec<f64> = (1..=20).map(|k| 0.1 * k as f64).collect();
    let sweep_clock = Instant::now();
    let sweep: Vec<bool> = speeds
        .par_iter()
        .map(|v| {
            s.with_speed(*v)
                .and_then(|x| run_scenario(&x, |_, _| {}))
                .map(|r| r.comparison.engine_slip)
                .unwrap_or(true)
        })
        .collect();
    let sweep_s = sweep_clock.elapsed().as_secs_f64();
    let figures = json!({
        "scenario": s.name,
        "machine": { "cores": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1), "profile": if cfg!(debug_assertions) { "dev (deps optimised)" } else { "release" } },
        "reference_build_and_sample_s": build_s,
        "reference_samples": n,
        "analytic_samples_per_s": n as f64 / predict_s,
        "engine_steps_per_s": steps_per_s,
        "engine_steps": engine.steps.len(),
        "run_wall_s": run_s,
        "write_outputs_s": write_s,
        "sweep_20_speeds_wall_s": sweep_s,
        "sweep_engine_slip_count": sweep.iter().filter(|x| **x).count(),
    });
    println!(
        "benchmark on {} ({} cores, {})",
        s.name,
        figures["machine"]["cores"],
        figures["machine"]["profile"].as_str().unwrap_or("")
    );
    println!(
        "  build + sample reference at dt = {} s  {:>10.3} s ({n} samples)",
        s.trajectory.dt_s, build_s
    );
    println!(
        "  analytic samples per second          {:>10.0}",
        n as f64 / predict_s
    );
    println!(
        "  engine steps per second              {:>10.0}",
        steps_per_s
    );
    println!(
        "  cosim run (both sides, critical)     {:>10.3} s  + outputs {:.3} s",
        run_s, write_s
    );
    println!("  20-point speed sweep (all cores)     {:>10.3} s", sweep_s);
    let path = out.join("bench.json");
    write_atomic(
        &path,
        (serde_json::to_string_pretty(&figures).expect("plain data") + "\n").as_bytes(),
    )?;
    let _ = std::fs::remove_dir_all(tmp.path());
    println!("figures in {}", path.display());
    Ok(Outcome::Ok)
}
