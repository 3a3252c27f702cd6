//! The analytic side: inverse dynamics of the DDMR (the paper's Eq. 3–5 reduced, with the CoM
//! offset the URDF implies), normal loads with load transfer, friction utilisation, predicted
//! slip and critical no-slip parameters.
//!
//! Depends on the model's lumped parameters and the trajectory's samples only.

mod critical;
mod fastest;
mod inverse;
mod options;
mod stability;

pub use critical::{
    CriticalSearch, LOWEST_SEARCHED_SPEED_MPS, PayloadLimit, critical_mu, critical_payload_kg,
    critical_speed_mps, geometry_table, profile_table,
};
pub use fastest::{Binding, ProfileLimits, ProfilePoint, friction_limited_profile, keeps_limits};
pub(crate) use inverse::Predictor;
pub use inverse::{
    DynSample, LIFTED_WHEEL_ETA, Prediction, SlipRule, WheelLoads, normal_loads, predict,
    predict_stream, solve_sample,
};
pub use options::{FrictionReading, LateralSplit, ModelOptions};
pub use stability::OpenLoopYaw;
