//! The one dispatch point between the engines: [`session`] starts a run of the scenario's robot
//! on the backend `settings.backend` names (rapier, or MuJoCo in a build with the `mujoco`
//! feature), behind the same [`Session`] and run loop. The scenario's validation already
//! refused `mujoco` in a build without it; [`session`] refuses it again rather than run another
//! engine than the one asked for.

use crate::engine::{Backend, DriveCommand, EngineRun, EngineSettings, Session, StartState};
use crate::error::Result;
use crate::friction::FrictionLaw;
use crate::model::Robot;

/// A session of `settings.backend`: the robot standing at `start`, the floor past `reach_m`
/// (the farthest |x| or |y| the run goes), settled (see [`Session::rapier`]).
pub(crate) fn session(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    reach_m: f64,
) -> Result<Session> {
    match settings.backend {
        Backend::Rapier => Ok(Session::rapier(robot, law, settings, dt_s, start, reach_m)),
        #[cfg(feature = "mujoco")]
        Backend::Mujoco => {
            let world = crate::mujoco::world(robot, law, settings, dt_s, start)?;
            Ok(Session::new(world, robot, settings, dt_s, start, reach_m))
        }
        #[cfg(not(feature = "mujoco"))]
        Backend::Mujoco => Err(crate::error::Error::EngineHealth {
            message: "engine.backend = \"mujoco\" needs a cosim built with --features mujoco"
                .into(),
            time_s: 0.0,
        }),
    }
}

/// The engine run of `settings.backend` over `commands`, every step kept: see
/// [`crate::engine::run`].
pub(crate) fn run(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    commands: &[DriveCommand],
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let reach_m = crate::engine::reach_m(start, commands);
    let session = session(robot, law, settings, dt_s, start, reach_m)?;
    crate::engine::run_session(session, commands, progress)
}
