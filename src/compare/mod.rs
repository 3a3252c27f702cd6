//! Predicted vs simulated: slip intervals, divergence, loads, torques, and the verdicts of a
//! check. Takes plain outputs of the other modules.

mod metrics;
mod spec;

pub use metrics::{
    CompareInputs, Comparison, ENGINE_AT_LIMIT_ETA, FeatureRow, Gate, SlipComparison, compare,
};
pub use spec::{Expectations, SlipThresholds, Tolerances};
