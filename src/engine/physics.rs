//! The seam between the run loop and a physics engine: what a [`Session`](super::Session)
//! needs of a world holding one robot on a flat floor, in two halves: [`Drive`] (build out,
//! actuate, step) and [`ReadBack`] (what the last step did). rapier's
//! [`Sim`](super::build::Sim) implements each where its bodies are (`drive.rs`, `readback.rs`);
//! another backend (behind its cargo feature) implements the same, so the drive law, the health
//! checks, the read-back's units and the run loop are shared.

use super::control::Actuation;
use super::types::{Consistency, EngineStep};
use crate::error::Result;

/// A physics world holding one robot, stepped at a fixed time step: both halves of the seam.
pub(crate) trait Physics: Drive + ReadBack {}

impl<T: Drive + ReadBack> Physics for T {}

/// Building out, actuating and stepping a world.
pub(crate) trait Drive {
    /// Grows the floor to cover ±`half_extent_m` in x and y.
    fn fit_ground(&mut self, half_extent_m: f64);
    /// Stands the robot on the floor for `settle_s` with no torque (at least one step).
    fn settle(&mut self, settle_s: f64);
    /// Gives the robot the forward speed `v_mps` along its heading and the yaw rate
    /// `omega_radps`, each wheel rolling without slip.
    fn set_twist(&mut self, v_mps: f64, omega_radps: f64);
    /// Gives the wheels what the controller asks for the next step.
    fn actuate(&mut self, actuation: &Actuation);
    /// One time step.
    fn step(&mut self);
    /// The fastest wheel spin relative to the chassis that the engine's contact resolves, rad/s
    /// (a run stops once a wheel exceeds it). Unbounded unless the backend has measured one.
    fn resolved_wheel_spin_radps(&self) -> f64 {
        f64::INFINITY
    }
    /// How many steps the engine has taken so far (a backend that never splits a step: none
    /// counted, the run counts one per command).
    fn physics_steps(&self) -> u64 {
        0
    }
}

/// Reading a world back after a step.
pub(crate) trait ReadBack {
    /// The engine's robot against the model, read after settling.
    fn consistency(&self) -> Consistency;
    /// Each wheel's angular velocity about the axle relative to the chassis, rad/s.
    fn wheel_speeds(&self) -> [f64; 2];
    /// Each wheel's absolute angular velocity about the axle, rad/s.
    fn wheel_spins(&self) -> [f64; 2];
    /// An [`Error::EngineHealth`](crate::error::Error::EngineHealth) on a non-finite state or a
    /// body faster than `max_speed_mps`, at time `t_s`.
    fn health(&self, t_s: f64, max_speed_mps: f64) -> Result<()>;
    /// The state after the last step at time `t_s`, its heading unwrapped near
    /// `theta_prev_rad`; the torques are left at zero for the run loop, which knows what drove
    /// the wheels.
    fn read(&self, t_s: f64, theta_prev_rad: f64) -> EngineStep;
    /// The wheels' rolling radius, m.
    fn wheel_radius_m(&self) -> f64;
}
