//! Physical bounds on a robot read from a URDF: what the parser accepts but no real
//! differential-drive robot has (duplicate names, astronomic masses, a CoM under the floor).
//! The per-link bounds run with the URDF's other element checks (`urdf::problems`);
//! [`check_robot`] runs where [`super::load_robot`] produces the robot.

use std::path::Path;

use super::Robot;
use crate::error::{Error, Result};
use crate::units::fmt_num;

/// Largest mass of one link, kg.
pub(super) const MAX_LINK_MASS_KG: f64 = 1.0e4;

/// Largest height of the whole-robot CoM above the ground, m.
pub(super) const MAX_COM_HEIGHT_M: f64 = 10.0;

/// Wheel radii cosim accepts, m.
pub(super) const WHEEL_RADIUS_RANGE_M: [f64; 2] = [0.005, 2.0];

/// Checks the robot derived from the URDF: wheel radii and CoM height within bounds.
pub(super) fn check_robot(path: &Path, robot: &Robot) -> Result<()> {
    let bad = |field: String, message: String| Err(Error::invalid(path, field, message));
    for w in [&robot.left, &robot.right] {
        let [lo, hi] = WHEEL_RADIUS_RANGE_M;
        if !(lo..=hi).contains(&w.radius_m) {
            return bad(
                format!("link '{}'.collision", w.link),
                format!(
                    "wheel radius {} m is outside [{lo}, {hi}] m",
                    fmt_num(w.radius_m)
                ),
            );
        }
    }
    check_com_height(robot)
        .map_err(|m| Error::invalid(path, "inertial origins (whole-robot CoM)", m))
}

/// The whole-robot CoM must lie above the ground and at most [`MAX_COM_HEIGHT_M`] above it.
/// Also checked with a payload attached (see the scenario's `payload.position_m`).
pub(crate) fn check_com_height(robot: &Robot) -> std::result::Result<(), String> {
    let h = robot.params().com_height_m;
    if h > 0.0 && h <= MAX_COM_HEIGHT_M {
        Ok(())
    } else if h <= 0.0 {
        Err(format!(
            "the CoM is {} m below the ground: a robot standing on its wheels has its CoM above the floor",
            fmt_num(-h)
        ))
    } else {
        Err(format!(
            "the CoM is {} m above the ground, above the {MAX_COM_HEIGHT_M} m bound",
            fmt_num(h)
        ))
    }
}
