//! `cosim check [SCENARIO...]`: run each scenario ([`crate::suite`]), or take its verdict from
//! the verdict cache ([`crate::cache`]) when nothing it reads changed, apply its tolerances,
//! report, exit 1 on any divergence.

use std::path::{Path, PathBuf};

use super::{Force, Outcome, gate_columns};
use crate::cache::VerdictCache;
use crate::error::Result;
use crate::output::{AppendFile, Mode, OutDir};
use crate::suite::{
    Checked, Tally, check_all, expand_scenario_paths, load_all, summary_md, write_reports,
};

#[derive(Debug, Clone, clap::Args)]
pub(super) struct CheckCommand {
    /// Scenario files (default: every `scenarios/*.toml`).
    scenarios: Vec<PathBuf>,
    /// Folder for `check.json` and `junit.xml`: added to it, if cosim wrote it (it holds a
    /// `.cosim-output` file) or it is new or empty.
    #[arg(long, default_value = "out/check")]
    out: PathBuf,
    /// Also append a Markdown table of the verdicts (one row per scenario: path, agreement,
    /// result, failed gates) to this file, e.g. "$GITHUB_STEP_SUMMARY".
    #[arg(long)]
    summary_md: Option<PathBuf>,
    #[command(flatten)]
    allow: super::AllowSlip,
    #[command(flatten)]
    force: Force,
    #[command(flatten)]
    confirm: super::confirm::ConfirmFlag,
    /// The verdict cache: a folder of the verdicts of earlier checks (default: `cache` in
    /// `--out`), each keyed on the bytes of every file its scenario reads, cosim's build and
    /// the options that change a verdict. A scenario whose key is there is not run (its row says
    /// `cached`); a CI cache step can keep the folder between jobs. Not used with `--confirm`.
    #[arg(long, value_name = "DIR")]
    cache: Option<PathBuf>,
    /// Run every scenario: the verdict cache is neither read nor written.
    #[arg(long, conflicts_with = "cache")]
    no_cache: bool,
}

impl CheckCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let files = if self.scenarios.is_empty() {
            vec![PathBuf::from("scenarios")]
        } else {
            self.scenarios.clone()
        };
        if self.confirm.confirm {
            super::confirm::check_available(&files[0])?;
        }
        // Load every scenario first: a bad file is an input error (exit 2), not a divergence.
        let mut scenarios = load_all(&expand_scenario_paths(&files)?)?;
        for s in &mut scenarios {
            s.expect.slip_allowed = self.allow.allow_slip;
        }
        let inputs: Vec<PathBuf> = scenarios.iter().flat_map(|s| s.input_files()).collect();
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        let out = &OutDir::check(&self.out, Mode::Add, self.force.force, &inputs)?;
        let summary = self
            .summary_md
            .as_deref()
            .map(|p| AppendFile::check(p, &inputs))
            .transpose()?;
        let cache = if self.no_cache || self.confirm.confirm {
            None
        } else {
            let dir = self.cache.clone().unwrap_or_else(|| self.out.join("cache"));
            // The options that change a verdict: `--allow-slip` (also in each loaded scenario's
            // `[expect]`, which the key holds whole).
            let options = format!("allow_slip={}", self.allow.allow_slip);
            VerdictCache::open(&dir, self.force.force, &inputs, options)?
        };
        let clock = std::time::Instant::now();
        let results = check_all(&scenarios, cache.as_ref());
        print_results(&results);
        if let Some(cache) = &cache {
            let cached = results
                .iter()
                .filter(|(_, r)| r.as_ref().is_ok_and(|ran| ran.cached()))
                .count();
            crate::text::outln!(
                "cache: {cached} of {} verdicts taken from {} (nothing they read changed), {} run",
                results.len(),
                cache.shown().display(),
                results.len() - cached
            );
        }
        let tally = Tally::of(&results);
        let engines_agree = !self.confirm.confirm || super::confirm::confirm_all(out, &results)?;
        write_reports(out, &results, clock.elapsed().as_secs_f64())?;
        if let Some(file) = &summary {
            file.append(&summary_md(&results))?;
        }
        crate::text::outln!(
            "{} scenarios, {} in {:.1} s; reports in {}",
            results.len(),
            tally.words(),
            clock.elapsed().as_secs_f64(),
            out.path().display()
        );
        Ok(if tally.errored > 0 {
            Outcome::Errored
        } else if tally.all_pass && engines_agree {
            Outcome::Ok
        } else {
            Outcome::Diverged
        })
    }
}

/// Prints each scenario's verdict and gates (or its error); a verdict from the cache says
/// `cached` where a run gives its wall time.
fn print_results(results: &[Checked<'_>]) {
    for (path, r) in results {
        match r {
            Ok(ran) => {
                let c = &ran.reported;
                crate::text::outln!(
                    "{:<28} {}  {}; {}  ({})",
                    c.name,
                    if c.pass { "PASS" } else { "DIVERGED" },
                    c.headline,
                    c.agreement,
                    if ran.cached() {
                        "cached".to_string()
                    } else {
                        format!("{:.1} s", c.wall_s)
                    }
                );
                for g in &c.gates {
                    crate::text::outln!(
                        "  {:<28} {:<9} {}",
                        c.name,
                        g.question.word(),
                        gate_columns(g, 30)
                    );
                }
            }
            Err(e) => crate::text::outln!("{:<28} ERROR  {e}", path.display()),
        }
    }
}
