//! Wires the two sides: reference → analytic prediction → engine run → comparison. Files by
//! job: `analytic` (the analytic side), `fastest` (the friction-limited profile and the best
//! constant cruise), `critical` (the model's critical searches and their words), `run` (one
//! run: the engine and the comparison in one loop, beside the searches) and `bisect` (the
//! engine's critical speeds, by bisection over runs).

mod analytic;
mod bisect;
mod critical;
mod fastest;
mod run;

use crate::compare::Comparison;
use crate::compare::confirm::Confirmation;
use crate::engine::EngineRun;
use crate::scenario::Scenario;

pub use analytic::{Analytic, ProfileReach, analytic};
pub(crate) use analytic::{BuiltReference, analytic_from};
pub(crate) use bisect::{EngineCritical, engine_critical, engine_slips_at, speed_ratio};
pub use bisect::{engine_critical_speed, engine_friction_limit_speed};
pub use critical::{Critical, critical};
pub(crate) use critical::{critical_speed, critical_speed_of};
pub(crate) use fastest::best_constant_cruise;
pub use fastest::{FastestProfile, PROFILE_GRID_M, fastest_profile};
pub use run::{Observer, run_analysed, run_scenario, verdict};
pub(crate) use run::{engine_run, verdict_with};

/// Both sides of a scenario and their comparison: what a verdict needs and nothing more
/// (`cosim check`, the speed sweeps and the bisections stop here; a [`RunResult`] holds one,
/// with the critical searches beside it).
#[derive(Debug, Clone)]
pub struct Verdict {
    /// The analytic side.
    pub analytic: Analytic,
    /// The engine side.
    pub engine: EngineRun,
    /// The comparison.
    pub comparison: Comparison,
    /// Wall time of the whole run, s (of a [`RunResult`]'s: with its critical searches).
    pub total_wall_s: f64,
}

/// Everything a run produced: its [`Verdict`] (read through it: `res.comparison` is
/// `res.verdict.comparison`), the critical searches and the friction-limited profile of the
/// path, each held once.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The scenario.
    pub scenario: Scenario,
    /// Both sides and their comparison.
    pub verdict: Verdict,
    /// Critical parameters.
    pub critical: Critical,
    /// The friction-limited profile of the path when the reference is not timed by it (when it
    /// is, `verdict.analytic.fastest` holds it): see [`RunResult::fastest`].
    path_profile: Option<FastestProfile>,
    /// Wall time of the analytic side (with the critical searches), s.
    pub analytic_wall_s: f64,
    /// The other engine's run held against this one (`--confirm`; `None`: not asked).
    pub confirmation: Option<Confirmation>,
}

impl RunResult {
    /// The friction-limited profile of the path (`None`: a spin, or the limits let the robot
    /// stand only), whether or not it times the reference.
    pub fn fastest(&self) -> Option<&FastestProfile> {
        self.analytic
            .fastest
            .as_ref()
            .or(self.path_profile.as_ref())
    }
}

impl std::ops::Deref for RunResult {
    type Target = Verdict;

    fn deref(&self) -> &Verdict {
        &self.verdict
    }
}
