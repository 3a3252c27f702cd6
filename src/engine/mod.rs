//! The physics-engine side: a rapier3d world built from the same [`Robot`](crate::model::Robot),
//! driven by wheel torques, with what the contacts did read back at every step.
//!
//! This is the only module that knows rapier, and parry through rapier's re-export (its collider
//! shapes; cosim declares no separate parry dependency, so the two can never disagree on a
//! version). Its inputs and outputs are plain data: [`DriveCommand`]s in, [`EngineStep`]s out.

mod convert;
mod relax;
mod settings;
mod world;

pub use settings::{DriveMode, EngineSettings, MAX_CONTACT_FREQUENCY_TIMES_DT};
pub use world::{
    Consistency, DriveCommand, EngineRun, EngineStep, StartState, push_box, run, settle_report,
};
