//! `--confirm` of `run` and `check`: the flag, and the confirmations printed; the runs on the
//! other engine are [`crate::confirm`]'s.

use crate::compare::confirm::Confirmation;
pub(super) use crate::confirm::{check_available, confirm_run};
use crate::error::Result;

/// `--confirm`.
#[derive(Debug, Clone, clap::Args)]
pub(super) struct ConfirmFlag {
    /// Also run the scenario on the other engine (rapier and MuJoCo) and add a third verdict:
    /// do the two engines agree on slip (onset, intervals), loads and path (docs/mujoco.md)?
    /// A disagreement exits 1. Needs a cosim built with `--features mujoco`.
    #[arg(long)]
    pub(super) confirm: bool,
}

/// Prints the confirmation: its line, then its gates.
pub(super) fn print(name: &str, c: &Confirmation) {
    crate::text::outln!("  confirm:  {name}: {}", c.words());
    crate::text::outln!(
        "            steps/s {:.0} ({:?}) vs {:.0} ({:?}); final positions {:.4} m apart",
        c.steps_per_s[0],
        c.engines[0],
        c.steps_per_s[1],
        c.engines[1],
        c.final_position_difference_m
    );
    for g in &c.gates {
        crate::text::outln!(
            "  {:<6} {:<36} {:>12.6}  {}",
            if g.pass { "ok" } else { "FAIL" },
            g.metric,
            g.value,
            g.limit
        );
    }
}

/// `check --confirm`: every scenario that ran is run on the other engine too and confirmed
/// ([`crate::confirm::confirm_each`]); prints each confirmation, writes them all to
/// `confirm.json` in `out`, and says whether the engines agree on every scenario (a scenario
/// the other engine could not run disagrees, with its error).
pub(super) fn confirm_all(
    out: &crate::output::OutDir,
    results: &[crate::suite::Checked<'_>],
) -> Result<bool> {
    let confirmed = crate::confirm::confirm_each(results);
    for (name, c) in &confirmed {
        match c {
            Ok(c) => print(name, c),
            Err(e) => crate::text::outln!("  confirm:  {name}: ERROR on the other engine: {e}"),
        }
    }
    let agreeing = confirmed
        .iter()
        .filter(|(_, c)| c.as_ref().is_ok_and(|c| c.agree))
        .count();
    crate::text::outln!(
        "confirm: the engines agree on {agreeing} of {} scenarios",
        confirmed.len()
    );
    let text = crate::confirm::confirmations_json(&confirmed, out.path())?;
    out.add(|t| t.write("confirm.json", text + "\n"))?;
    Ok(agreeing == confirmed.len())
}
