//! The physics-engine side: a rapier3d world built from the same [`Robot`](crate::model::Robot),
//! driven by wheel torques, with what the contacts did read back at every step.
//!
//! This is the only module that knows rapier (and parry). Its inputs and outputs are plain data:
//! [`DriveCommand`]s in, [`EngineStep`]s out.

mod convert;
mod relax;
mod settings;
mod world;

pub use settings::{DriveMode, EngineSettings, MAX_CONTACT_FREQUENCY_TIMES_DT};
pub use world::{
    Consistency, DriveCommand, EngineRun, EngineStep, StartState, push_box, run, settle_report,
};
