//! `cosim bench [SCENARIO]`: the speed figures of [`crate::bench`] (measured, never
//! asserted; medians of several repetitions), printed and written as `bench.json`.

use std::path::{Path, PathBuf};

use serde_json::json;

use super::{Force, Outcome};
use crate::bench::{
    Figures, GOAL_CHECK_WALL_S, GOAL_ENGINE_STEPS_PER_S, GOAL_RUN_WALL_S, GOAL_SWEEP_WALL_S,
    REPEATS, Timed, measure,
};
use crate::error::Result;
use crate::output::{Mode, OutDir};
use crate::scenario::Scenario;

fn print_figures(s: &Scenario, f: &Figures, cores: usize) {
    let profile = if cfg!(debug_assertions) {
        "dev profile"
    } else {
        "release"
    };
    crate::text::outln!(
        "benchmark on {} ({cores} cores, {profile}; medians)",
        s.name
    );
    crate::text::outln!(
        "  build + sample reference at dt = {} s  {:>10.3} s ({} samples)",
        s.trajectory.dt_s,
        f.build_s,
        f.samples
    );
    crate::text::outln!(
        "  analytic samples per second          {:>10.0}",
        f.analytic_samples_per_s
    );
    crate::text::outln!(
        "  engine steps per second (readout)    {:>10.0} wall, {:.0} per CPU s; goal >= {GOAL_ENGINE_STEPS_PER_S}",
        f.engine.steps_per_wall_s,
        f.engine.steps_per_cpu_s
    );
    let timed = |what: &str, t: Timed, goal: &str| {
        crate::text::outln!(
            "  {what:<36} {:>10.3} s wall, {:.3} s CPU; goal {goal}",
            t.wall_s,
            t.cpu_s
        );
    };
    timed(
        "cosim run (both sides, all outputs)",
        f.run,
        &format!("<= {GOAL_RUN_WALL_S} s"),
    );
    timed(
        "20-point speed sweep (all cores)",
        f.sweep,
        &format!("<= {GOAL_SWEEP_WALL_S} s"),
    );
    timed(
        &format!("cosim check ({} scenarios)", f.check_scenarios),
        f.check,
        &format!("<= {GOAL_CHECK_WALL_S} s"),
    );
}

#[derive(Debug, Clone, clap::Args)]
pub(super) struct BenchCommand {
    /// A scenario `.toml` (default `scenarios/paper.toml`).
    #[arg(default_value = "scenarios/paper.toml")]
    scenario: PathBuf,
    /// Output folder for `bench.json` (added to it, if cosim wrote it or it is new or
    /// empty).
    #[arg(long, default_value = "out/bench")]
    out: PathBuf,
    /// Measure the engine formulations instead (those named with TEXT), into formulations.json.
    #[arg(long, value_name = "TEXT", num_args = 0..=1, default_missing_value = "")]
    formulations: Option<String>,
    /// Also count one run's instructions under callgrind (valgrind; ~60 times a run's time).
    #[arg(long)]
    instructions: bool,
    #[command(flatten)]
    force: Force,
}

impl BenchCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        if let Some(filter) = &self.formulations {
            crate::bench::formulations::run(&self.scenario, &self.out, self.force.force, filter)?;
            return Ok(Outcome::Ok);
        }
        run_bench(
            &self.scenario,
            &self.out,
            self.force.force,
            self.instructions,
        )
    }
}

fn run_bench(file: &Path, out: &Path, force: bool, instructions: bool) -> Result<Outcome> {
    let s = Scenario::load(file)?;
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let out = OutDir::check(out, Mode::Add, force, &inputs)?;
    let f = measure(file, &s, out.path())?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut figures = f.json(&s.name, cores);
    print_figures(&s, &f, cores);
    if cfg!(feature = "mujoco") {
        figures["backend_steps_per_s"] = backend_rates(&s)?;
    }
    if instructions {
        figures["run_instructions"] = crate::bench::instructions::report(file, out.path())?;
    }
    let path = out.path().join("bench.json");
    out.add(|t| {
        t.write(
            "bench.json",
            serde_json::to_string_pretty(&figures).expect("plain data") + "\n",
        )
    })?;
    crate::text::outln!("figures in {}", path.display());
    Ok(Outcome::Ok)
}

/// rapier and MuJoCo side by side on the same scenario: the engine loop of each, interleaved
/// over [`REPEATS`] rounds (so a change of the machine's load falls on both), median steps per
/// wall and CPU second; printed and returned for `bench.json`.
fn backend_rates(s: &Scenario) -> Result<serde_json::Value> {
    use crate::engine::{Backend, EngineSettings};
    let on = |backend| EngineSettings {
        backend,
        ..s.engine
    };
    let r =
        crate::bench::formulation_rates(s, &[on(Backend::Rapier), on(Backend::Mujoco)], REPEATS)?;
    crate::text::outln!(
        "  engine steps per second, rapier / MuJoCo (interleaved) {:>8.0} / {:.0} wall, {:.0} / {:.0} per CPU s",
        r[0].steps_per_wall_s,
        r[1].steps_per_wall_s,
        r[0].steps_per_cpu_s,
        r[1].steps_per_cpu_s
    );
    Ok(json!({
        "rapier": { "wall": r[0].steps_per_wall_s, "cpu": r[0].steps_per_cpu_s },
        "mujoco": { "wall": r[1].steps_per_wall_s, "cpu": r[1].steps_per_cpu_s },
    }))
}
