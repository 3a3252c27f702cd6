//! The MuJoCo backend: the same [`Robot`](crate::model::Robot) as the rapier side, built as an
//! MJCF model in memory, stepped by the MuJoCo library (through `mujoco-rs`, whose only home is
//! this module), driven by the same run loop (`engine`'s session, built by [`crate::backend`]) through the
//! [`Physics`](crate::engine::Physics) seam, read back in the same units and signs.
//!
//! Files by job: `mjcf` (the model text from the robot, the contact settings), `world` (the
//! world: actuation, stepping, read-back, consistency, health).
//!
//! # The robot
//! The chassis is a free body at the robot frame `P` carrying the chassis's mass, CoM and full
//! inertia tensor; each wheel a child body at its centre on a hinge about the chassis's +y with
//! its own mass, CoM and inertia, colliding as a sphere of the wheel radius (one contact point,
//! like the analytic point contact and rapier's ball); each caster a frictionless sphere at its
//! place, on a body of the stand-in's mass welded to the chassis (`engine.casters` `body`) or a
//! geom of the chassis (`compound`), exactly as `engine/build.rs` splits the masses. The floor is
//! an infinite plane at z = 0. Only explicit `<pair>`s collide (wheel–floor, caster–floor).
//!
//! # Contact settings, and why
//! - **cone = elliptic, impratio = 10**: the Coulomb cone is a circle, like the analytic
//!   η = |F| / (μN) and rapier's per-point Coulomb cone (the default pyramid would make η
//!   direction-dependent, up to √2 along its edges); MuJoCo recommends `impratio` > 1 with
//!   elliptic cones: friction 10 times harder than the normal, so a wheel well inside its cone
//!   creeps 10 times less (soft constraints let contacts slide slightly inside the cone).
//! - **condim = 3 on the wheels** (sliding friction in the plane, no torsional or rolling
//!   friction: the analytic model and rapier's ball contact have neither), **condim = 1 on the
//!   casters** (frictionless, as in the model and in rapier).
//! - **friction = μ** (the friction law's Coulomb μ) on the pair itself, so no combination rule
//!   is involved.
//! - **solref = (max(5 ms, 2 dt), 1)**: a critically damped contact with a 5 ms time constant,
//!   as stiff as MuJoCo allows at the step (its rule: time constant ≥ 2 dt); the default 20 ms
//!   lets the wheels sink about 16 times deeper. That is the time constant of the most mobile
//!   support (largest `body_invweight0`); the others' normal time constants are longer by
//!   √(invweight_max / invweight), so that every support has the same force stiffness (the
//!   model's rule for indeterminate loads; `mjcf::equal_stiffness_timeconsts_s`); the wheels'
//!   friction rows all keep the 5 ms (`solreffriction`).
//! - **solimp = (0.95, 0.99, 0.001, 0.5, 2)**: impedance 0.95 rising to 0.99 within 1 mm of
//!   penetration (the default 0.9 → 0.95): less constraint softness, so less creep inside the cone
//!   and less sinkage.
//! - **integrator = implicitfast** in the torque modes (no velocity-dependent applied force, so
//!   semi-implicit Euler); **discrete** in velocity mode, whose constraint solve works in the
//!   metric M + h kv, so the contacts answer the velocity actuators' backward-Euler torque
//!   kv (target − speed at the step's end), as the wheels do (see `mjcf::integrator`: under
//!   implicitfast the contacts saw the start-of-step torque, 4 times the ramp's on
//!   `straight_velocity`, and the wheels slipped from the first step).
//!   Solver: Newton (the default), 100 iterations, tolerance 1e-8.
//! - **timestep = `trajectory.dt_s`**, gravity (0, 0, −g) with cosim's g.
//!
//! The rapier-only keys of `[engine]` (solver_iterations, pgs_iterations,
//! stabilization_iterations, joints, friction_model, ccd, contact_frequency_hz,
//! friction_relaxation_length_m) do not apply: MuJoCo solves its constraints to convergence at
//! every step and keeps no contact impulses between steps that could lock a preload.

mod mjcf;
mod world;

pub(crate) use world::world;
