//! The one dispatch point between the engines: `world` builds the robot's world on the backend
//! `settings.backend` names (rapier, or MuJoCo in a build with the `mujoco` feature), and every
//! engine run goes through it, behind the same run loop: [`run`] (a library user's engine run,
//! every step kept), `session` (the pipeline's, one command at a time) and [`settle_report`]
//! (`cosim inspect`'s settled robot). A backend this build lacks is refused here, with the one
//! message [`Backend::built`](crate::engine::Backend::built) gives (the scenario's validation
//! refuses it with the same words, naming the file).

use crate::engine::{
    Consistency, DriveCommand, EngineRun, EngineSettings, Physics, Session, StartState,
};
use crate::error::Result;
use crate::friction::FrictionLaw;
use crate::model::Robot;

/// The world of `robot` standing at `start` on the backend `settings.backend`, not yet settled.
/// Fails with [`Error::Invalid`](crate::error::Error::Invalid) (`engine.backend`) on a backend
/// this build lacks.
fn world(
    robot: &Robot,
    law: FrictionLaw,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
) -> Result<Box<dyn Physics>> {
    settings
        .backend
        .built()
        .map_err(|e| e.in_file(std::path::Path::new("the engine settings"), "engine"))?;
    #[cfg(feature = "mujoco")]
    if settings.backend == crate::engine::Backend::Mujoco {
        return crate::mujoco::world(robot, law, settings, dt_s, start);
    }
    Ok(crate::engine::rapier_world(
        robot, law, settings, dt_s, start,
    ))
}

/// Builds the world of `settings.backend`, lets the robot settle for `settings.settle_s`, and
/// reports the engine's robot against what the model says. Fails with
/// [`Error::Invalid`](crate::error::Error::Invalid) (`engine.backend`) on a backend this build
/// lacks.
pub fn settle_report(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
) -> Result<Consistency> {
    let mut w = world(robot, law.into(), settings, dt_s, &StartState::default())?;
    w.settle(settings.settle_s);
    Ok(w.consistency())
}

/// A session of `settings.backend`: the robot standing at `start`, the floor past `reach_m`
/// (the farthest |x| or |y| the run goes), settled and launched.
pub(crate) fn session(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    reach_m: f64,
) -> Result<Session> {
    let world = world(robot, law.into(), settings, dt_s, start)?;
    Ok(Session::new(world, robot, settings, dt_s, start, reach_m))
}

/// The engine run of `settings.backend`: settles the robot at `start`, gives it the start twist,
/// then steps once per command; `progress(step, total)` is called every 1000 steps. Every step
/// is kept.
///
/// Fails with [`Error::EngineHealth`](crate::error::Error::EngineHealth) on a NaN, a runaway
/// velocity, or a wheel out of contact for longer than `settings.max_airborne_s`.
pub fn run(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    commands: &[DriveCommand],
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let mut session = session(robot, law, settings, dt_s, start, reach_m(start, commands))?;
    let mut steps = Vec::with_capacity(commands.len());
    session.drive(
        &mut commands.iter(),
        commands.len(),
        |c| **c,
        |_, _, step| {
            steps.push(step);
            Ok(())
        },
        progress,
    )?;
    Ok(session.finish(steps))
}

/// The farthest |x| or |y| the run reaches: the start and every reference position, m.
fn reach_m(start: &StartState, commands: &[DriveCommand]) -> f64 {
    commands
        .iter()
        .map(|c| c.reference_position_m)
        .chain([[start.x_m, start.y_m]])
        .fold(0.0, crate::trajectory::farther_reach_m)
}
