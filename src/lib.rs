//! cosim: a co-simulation validator for differential-drive mobile robots.
//!
//! One URDF feeds two sides: an analytic inverse-dynamics model with wheel–road friction (after
//! Ly et al.) and a rapier3d contact model. cosim drives the engine with the analytic torques and
//! compares where the model predicts slip with where the engine's wheels slip.
//!
//! Data flows one way: [`scenario`] loads [`model`] (the robot), [`friction`] (μ) and the specs
//! of [`trajectory`], [`dynamics`] and [`engine`]; [`pipeline`] runs the two sides and
//! [`compare`]s them; [`report`] and [`record`] write the results, [`findings`] the findings document; [`cli`]
//! sits on top, over three crate-private modules that hold its commands' logic: `sweep` (a
//! parameter grid, its CSV and plots), `suite` (many scenarios checked at once) and `inspect`
//! (a robot's parameters against the engine's view of them).

pub mod cli;
pub mod compare;
pub(crate) mod config;
pub mod dynamics;
pub mod engine;
pub mod error;
pub(crate) mod findings;
pub mod friction;
pub(crate) mod inspect;
pub mod model;
pub mod pipeline;
pub mod record;
pub mod report;
pub mod scenario;
pub(crate) mod series;
pub(crate) mod suite;
pub(crate) mod sweep;
pub mod trajectory;

pub use error::{Error, Result};
