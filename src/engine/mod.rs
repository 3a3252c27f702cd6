//! The physics-engine side: a rapier3d world built from the same [`Robot`](crate::model::Robot),
//! driven by wheel torques, with what the contacts did read back at every step.
//!
//! This is the only module that knows rapier, and parry through rapier's re-export (its collider
//! shapes; cosim declares no separate parry dependency, so the two can never disagree on a
//! version). Its inputs and outputs are plain data: [`DriveCommand`]s in, [`EngineStep`]s out.
//! Files by job: `types` (that boundary), `settings` (the `[engine]` section), `control` (the
//! drive law: PI, velocity-mode targets, the motor torque read-back; no rapier, so another
//! backend can reuse it), `build` (the physics every world shares, and the robot's world),
//! `drive` (actuation and stepping), `relax` (the contacts' warm-start relaxation), `readback`
//! (contacts, state, consistency, health), `physics` (the seam a backend implements: what the
//! run loop needs of a world; `drive` and `readback` implement its two halves for rapier) and
//! `run` (the run loop, `Session`, behind [`crate::backend`], the one place that builds a
//! world). The tests' calibration worlds on the same physics are in `calibrate`.

mod build;
#[cfg(test)]
mod calibrate;
mod control;
mod convert;
mod drive;
mod physics;
mod readback;
mod relax;
mod run;
mod settings;
mod types;

#[cfg(feature = "mujoco")]
pub(crate) use control::Actuation;
pub use control::PiGains;
pub(crate) use drive::slope_creep_m;
pub(crate) use physics::Physics;
#[cfg(feature = "mujoco")]
pub(crate) use physics::{Drive, ReadBack};
pub(crate) use run::{Session, rapier_world};
pub(crate) use settings::MAX_CONTACT_FREQUENCY_TIMES_DT;
pub use settings::{
    Backend, CasterMount, DriveMode, EngineSettings, FrictionFormulation, JointFormulation,
};
#[cfg(feature = "mujoco")]
pub(crate) use types::{ChassisReading, WheelReading};
pub use types::{Consistency, DriveCommand, EngineRun, EngineStep, EngineStop, StartState};
