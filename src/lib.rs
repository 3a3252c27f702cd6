//! cosim: a co-simulation validator for differential-drive mobile robots.
//!
//! One URDF feeds two sides: an analytic inverse-dynamics model with wheel–road friction (after
//! Ly et al.) and a rapier3d contact model. cosim drives the engine with the analytic torques and
//! compares where the model predicts slip with where the engine's wheels slip.
//!
//! Data flows one way: [`scenario`] loads [`model`] (the robot), [`friction`] (the wheel–ground
//! law and its identification from load-cell pulls) and the specs of [`trajectory`] (whose
//! reference may be a planner's output, read from a ROS 2 bag by [`bag`], the only user of the
//! MCAP and CDR crates), [`dynamics`] and [`engine`]; [`pipeline`] runs the two sides and
//! [`compare`]s them; [`report`] and [`record`] write the results, through [`output`] (which
//! paths a command may write, and writing them whole or not at all); [`cli`] sits on top. Below
//! them all, `finite` finds a non-finite number in a result and [`error`] reads bounded input
//! files. The floors are drawn in `docs/house.md` and checked by `tests/it/house.rs`: no module
//! uses one above it, and the imports have no cycle.
//!
//! The library's surface is what a program using cosim needs: [`Scenario::load`],
//! [`run_scenario`] and its [`RunResult`], the writers ([`report::check_and_write`] into an
//! [`output::OutDir`], [`record::write_recording`]), and each side's own entry points for custom runs
//! ([`model::load_robot`], [`trajectory::build_reference`], [`dynamics::predict`],
//! [`backend::run`], which runs the engine `[engine] backend` names). Everything else is crate-private: the TOML reader (`config`), the
//! findings document (`findings`), the command logic under the CLI (`sweep`: a parameter grid,
//! its CSV and plots; `suite`: many scenarios checked at once; `cache`: its verdict cache; `inspect`: a robot's parameters
//! against the engine's view of them; `bench`: the speed figures; `confirm`: a run confirmed on
//! the other engine), the operating-system calls
//! (`os`, the only libc user), the finiteness check (`finite`) and the small series helpers
//! (`series`).

pub mod backend;
pub mod bag;
pub(crate) mod bench;
pub(crate) mod cache;
pub mod cli;
pub mod compare;
pub(crate) mod config;
pub(crate) mod confirm;
pub mod dynamics;
pub mod engine;
pub mod error;
pub(crate) mod findings;
pub(crate) mod finite;
pub mod friction;
pub(crate) mod inspect;
pub mod model;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub(crate) mod os;
pub mod output;
pub mod pipeline;
pub(crate) mod profile;
pub mod record;
pub mod report;
pub mod scenario;
pub(crate) mod series;
pub(crate) mod suite;
pub(crate) mod sweep;
pub mod text;
pub mod trajectory;
pub(crate) mod units;

pub use error::{Error, Result};
pub use pipeline::{RunResult, run_scenario};
pub use scenario::Scenario;
