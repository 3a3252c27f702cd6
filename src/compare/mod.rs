//! Predicted vs simulated: slip intervals, creep, divergence, loads, torques; the path's
//! verdict and the agreement's, and the gates of a check. Takes plain outputs of the other modules.

pub mod confirm;
mod metrics;
mod spec;
mod verdict;

pub use metrics::{
    CompareInputs, Comparer, Comparison, DEFAULT_MAX_CREEP_FRACTION, ENGINE_AT_LIMIT_ETA,
    EngineSlide, FeatureRow, Gate, Question, SlipComparison, both_contacts_at_limit,
};
pub use spec::{Expectations, SlipThresholds, Tolerances};
pub use verdict::{Creep, PathOutcome, PathPoint, PathVerdict};
