//! The one dispatch point between the engines: [`run`] has the signature of
//! [`engine::run`](crate::engine::run) and hands the run to the backend `settings.backend`
//! names (rapier, or MuJoCo in a build with the `mujoco` feature). The scenario's validation
//! already refused `mujoco` in a build without it; [`run`] refuses it again rather than run
//! another engine than the one asked for.

use crate::engine::{Backend, DriveCommand, EngineRun, EngineSettings, StartState};
use crate::error::Result;
use crate::friction::FrictionLaw;
use crate::model::Robot;

/// The engine run of `settings.backend`: see [`crate::engine::run`].
pub(crate) fn run(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    commands: &[DriveCommand],
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    match settings.backend {
        Backend::Rapier => {
            crate::engine::run(robot, law, settings, dt_s, start, commands, progress)
        }
        #[cfg(feature = "mujoco")]
        Backend::Mujoco => {
            crate::mujoco::run(robot, law, settings, dt_s, start, commands, progress)
        }
        #[cfg(not(feature = "mujoco"))]
        Backend::Mujoco => Err(crate::error::Error::EngineHealth {
            message: "engine.backend = \"mujoco\" needs a cosim built with --features mujoco"
                .into(),
            time_s: 0.0,
        }),
    }
}
