//! `cosim check [SCENARIO...]`: run each scenario ([`crate::suite`]), apply its tolerances,
//! report, exit 1 on any divergence.

use std::path::PathBuf;

use super::Outcome;
use crate::error::{Error, Result};
use crate::report::{check_out_folder, write_atomic};
use crate::scenario::Scenario;
use crate::suite::{check_all, check_json, junit_xml, scenarios_in};

#[derive(Debug, Clone, clap::Args)]
pub(super) struct CheckCommand {
    /// Scenario files (default: every `scenarios/*.toml`).
    scenarios: Vec<PathBuf>,
    /// Folder for `check.json` and `junit.xml`.
    #[arg(long, default_value = "out/check")]
    out: PathBuf,
}

impl CheckCommand {
    pub(super) fn run(&self) -> Result<Outcome> {
        let files = if self.scenarios.is_empty() {
            vec![PathBuf::from("scenarios")]
        } else {
            self.scenarios.clone()
        };
        // A folder stands for the scenarios in it; an empty one is an input error, not "all hold".
        let mut expanded = Vec::new();
        for f in files {
            if f.is_dir() {
                let found = scenarios_in(&f)?;
                if found.is_empty() {
                    return Err(Error::invalid(
                        &f,
                        "*.toml",
                        "no scenario files in this folder: nothing to check",
                    ));
                }
                expanded.extend(found);
            } else {
                expanded.push(f);
            }
        }
        // Load every scenario first: a bad file is an input error (exit 2), not a divergence.
        let scenarios: Vec<Scenario> = expanded
            .iter()
            .map(|f| Scenario::load(f))
            .collect::<Result<_>>()?;
        let out = &self.out;
        check_out_folder(out)?;
        let clock = std::time::Instant::now();
        let results = check_all(&scenarios);
        let mut all_pass = true;
        let mut errored = 0usize;
        for (path, r) in &results {
            match r {
                Ok((s, res)) => {
                    let c = &res.comparison;
                    all_pass &= c.pass;
                    println!(
                        "{:<28} {}  ({:.1} s)",
                        s.name,
                        if c.pass { "PASS" } else { "DIVERGED" },
                        res.total_wall_s
                    );
                    for g in &c.gates {
                        println!(
                            "  {:<28} {:<6} {:<30} {:>12.6}  {}",
                            s.name,
                            if g.pass { "ok" } else { "FAIL" },
                            g.metric,
                            g.value,
                            g.limit
                        );
                    }
                }
                Err(e) => {
                    all_pass = false;
                    errored += 1;
                    println!("{:<28} ERROR  {e}", path.display());
                }
            }
        }
        write_atomic(
            &out.join("check.json"),
            check_json(&results, clock.elapsed().as_secs_f64()),
        )?;
        write_atomic(&out.join("junit.xml"), junit_xml(&results))?;
        println!(
            "{} scenarios, {} in {:.1} s; reports in {}",
            results.len(),
            if all_pass {
                "all hold".to_string()
            } else if errored > 0 {
                format!("{errored} could not run")
            } else {
                "some diverged".to_string()
            },
            clock.elapsed().as_secs_f64(),
            out.display()
        );
        Ok(if errored > 0 {
            Outcome::Errored
        } else if all_pass {
            Outcome::Ok
        } else {
            Outcome::Diverged
        })
    }
}
