//! Instructions of one `cosim run`, counted by callgrind (valgrind): unlike wall and CPU time
//! they do not depend on the machine's load, so a change can be judged on a busy machine. The
//! machines here have no hardware counters for a process to read (`perf_event_open` finds no
//! PMU), hence the simulator: about 60 times slower than the run itself.
//!
//! `cosim bench --instructions` runs this binary's own `run` under `valgrind --tool=callgrind`,
//! then reads the totals from its output and the engine loop's share (the inclusive cost of
//! [`ENGINE_STEP`], one step of the engine with its readout) from `callgrind_annotate`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::{Error, Result};

/// The function whose inclusive instructions are the engine's: one engine step, driven and read
/// back (rapier's or MuJoCo's world, the drive, the contact readout), not the comparison.
pub(crate) const ENGINE_STEP: &str = "cosim::engine::run::Session::step";

/// A run's instructions: all of them, and the engine loop's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Instructions {
    /// Every instruction of the process (all threads).
    pub(crate) total: u64,
    /// Inside [`ENGINE_STEP`].
    pub(crate) engine: u64,
}

impl Instructions {
    /// Everything the run does outside the engine loop: the analytic side, the critical
    /// searches, the comparison and the outputs.
    pub(crate) fn outside_engine(&self) -> u64 {
        self.total.saturating_sub(self.engine)
    }
}

/// Whether `program` is on the PATH (`program --version` starts; callgrind_annotate 3.19
/// answers it with exit code 255).
fn available(program: &str) -> bool {
    Command::new(program).arg("--version").output().is_ok()
}

/// Counts the instructions of `cosim run scenario` (outputs into `work/instructions_run`,
/// callgrind's profile into `work/instructions.callgrind`; both removed afterwards, `work` being
/// the bench's own checked output folder). `Ok(None)` when valgrind or
/// callgrind_annotate is not installed.
pub(crate) fn count(scenario: &Path, work: &Path) -> Result<Option<Instructions>> {
    if !available("valgrind") || !available("callgrind_annotate") {
        return Ok(None);
    }
    let exe =
        std::env::current_exe().map_err(|e| Error::write(work, format!("this binary: {e}")))?;
    let profile: PathBuf = work.join("instructions.callgrind");
    let run_dir = work.join("instructions_run");
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", profile.display()))
        .arg(&exe)
        .arg("run")
        .arg(scenario)
        .arg("--out")
        .arg(&run_dir)
        .arg("--force")
        .output()
        .map_err(|e| Error::write(&profile, format!("valgrind: {e}")))?;
    let _ = std::fs::remove_dir_all(&run_dir);
    if !status.status.success() {
        let _ = std::fs::remove_file(&profile);
        return Err(Error::write(
            &profile,
            format!(
                "`cosim run {}` under callgrind failed: {}",
                scenario.display(),
                String::from_utf8_lossy(&status.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            ),
        ));
    }
    let annotated = Command::new("callgrind_annotate")
        .arg("--inclusive=yes")
        .arg(&profile)
        .output()
        .map_err(|e| Error::write(&profile, format!("callgrind_annotate: {e}")));
    let _ = std::fs::remove_file(&profile);
    let text = String::from_utf8_lossy(&annotated?.stdout).into_owned();
    Ok(parse(&text))
}

/// [`count`] printed and as `bench.json`'s `run_instructions` (`null` without valgrind).
pub(crate) fn report(scenario: &Path, work: &Path) -> Result<serde_json::Value> {
    let Some(i) = count(scenario, work)? else {
        crate::text::outln!("  instructions: valgrind (callgrind) is not installed");
        return Ok(serde_json::Value::Null);
    };
    let g = |n: u64| n as f64 * 1e-9;
    crate::text::outln!(
        "  cosim run instructions (callgrind)   {:>10.2} G: engine loop {:.2} G, outside it {:.2} G",
        g(i.total),
        g(i.engine),
        g(i.outside_engine())
    );
    Ok(serde_json::json!({
        "total": i.total,
        "engine_loop": i.engine,
        "outside_engine_loop": i.outside_engine(),
    }))
}

/// The program total and the largest inclusive count of a line naming [`ENGINE_STEP`] in
/// `callgrind_annotate --inclusive=yes` output (`None` without a total).
fn parse(text: &str) -> Option<Instructions> {
    let count = |line: &str| -> Option<u64> {
        let first = line.split_whitespace().next()?;
        first.replace(',', "").parse().ok()
    };
    let total = text
        .lines()
        .find(|l| l.contains("PROGRAM TOTALS"))
        .and_then(count)?;
    let engine = text
        .lines()
        .filter(|l| l.split_whitespace().any(|w| w.ends_with(ENGINE_STEP)))
        .filter_map(count)
        .max()
        .unwrap_or(0);
    Some(Instructions { total, engine })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The totals line and the engine step's largest inclusive line are read; lines of other
    /// functions (a caller's `=>` line included) are not the engine's.
    #[test]
    fn the_total_and_the_engine_steps_inclusive_count_are_read() {
        let text = "\
--------------------------------------------------------------------------------
14,678,281,292 (100.0%)  PROGRAM TOTALS
--------------------------------------------------------------------------------
 7,116,635,277 (41.34%)  src/pipeline/run.rs:cosim::pipeline::run::engine_and_compare [/x/cosim]
 6,955,722,723 (44.46%)  /w/src/engine/run.rs:cosim::engine::run::Session::step
 6,947,556,280 (44.41%)  src/engine/run.rs:cosim::engine::run::Session::step [/x/cosim]
 9,000,000,000 (50.00%)  src/engine/run.rs:cosim::engine::run::Session::step_all [/x/cosim]
";
        let i = parse(text).unwrap();
        assert_eq!(i.total, 14_678_281_292);
        assert_eq!(i.engine, 6_955_722_723);
        assert_eq!(i.outside_engine(), 14_678_281_292 - 6_955_722_723);
        assert!(parse("no totals here").is_none());
    }
}
