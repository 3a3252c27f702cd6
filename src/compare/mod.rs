//! Predicted vs simulated: slip intervals, creep, divergence, loads, torques; the path's
//! verdict and the agreement's, and the gates of a check. Takes plain outputs of the other
//! modules. Files by job: `comparer` (the streaming comparison), `comparison` (what it
//! measured), `gates` (the check's rules), `spec` (the `[slip]`, `[tolerances]` and `[expect]`
//! sections; the tolerances one table), `verdict` (the path's verdict), `creep` (the contacts'
//! drift below the slip threshold) and `confirm` (the other engine's run held against this one).

mod comparer;
mod comparison;
pub mod confirm;
mod creep;
mod gates;
mod spec;
mod verdict;

pub use comparer::{CompareInputs, Comparer, ENGINE_AT_LIMIT_ETA, both_contacts_at_limit};
pub use comparison::{
    Comparison, DEFAULT_MAX_CREEP_FRACTION, EngineSlide, FeatureRow, Gate, Question, SlipComparison,
};
pub use creep::Creep;
pub use spec::{Expectations, SlipThresholds, Tolerances};
pub use verdict::{PathOutcome, PathPoint, PathVerdict};
