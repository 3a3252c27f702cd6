//! Physical bounds on a robot read from a URDF: what the parser accepts but no real
//! differential-drive robot has (duplicate names, astronomic masses, a CoM under the floor).
//! [`check_urdf`] and [`check_robot`] run where [`super::load_robot`] produces the robot.

use std::collections::BTreeSet;
use std::path::Path;

use super::Robot;
use crate::error::{Error, Result};

/// Largest mass of one link, kg.
pub(super) const MAX_LINK_MASS_KG: f64 = 1.0e4;

/// Largest height of the whole-robot CoM above the ground, m.
pub(super) const MAX_COM_HEIGHT_M: f64 = 10.0;

/// Wheel radii cosim accepts, m.
pub(super) const WHEEL_RADIUS_RANGE_M: [f64; 2] = [0.005, 2.0];

fn sci(v: f64) -> String {
    crate::units::fmt_num(v)
}

/// Checks the parsed URDF: unique link and joint names, link masses within bounds, a direction
/// for every rotating joint's axis.
pub(super) fn check_urdf(path: &Path, urdf: &urdf_rs::Robot) -> Result<()> {
    let bad = |field: String, message: String| Err(Error::invalid(path, field, message));
    let mut seen = BTreeSet::new();
    for l in &urdf.links {
        if !seen.insert(l.name.as_str()) {
            return bad(
                format!("link '{}'", l.name),
                "appears twice: link names must be unique".into(),
            );
        }
        let m = l.inertial.mass.value;
        if m > MAX_LINK_MASS_KG {
            return bad(
                format!("link '{}'.inertial.mass", l.name),
                format!(
                    "{} kg is above the {} kg bound",
                    sci(m),
                    sci(MAX_LINK_MASS_KG)
                ),
            );
        }
    }
    let mut seen = BTreeSet::new();
    for j in &urdf.joints {
        if !seen.insert(j.name.as_str()) {
            return bad(
                format!("joint '{}'", j.name),
                "appears twice: joint names must be unique".into(),
            );
        }
        let moves = matches!(
            j.joint_type,
            urdf_rs::JointType::Continuous | urdf_rs::JointType::Revolute
        );
        let [x, y, z] = *j.axis.xyz;
        let norm = (x * x + y * y + z * z).sqrt();
        if moves && !(norm.is_finite() && norm > 1e-9) {
            return bad(
                format!("joint '{}'.axis", j.name),
                format!(
                    "xyz = [{x}, {y}, {z}] is not a direction: a rotating joint needs a non-zero axis"
                ),
            );
        }
    }
    Ok(())
}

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
                    sci(w.radius_m)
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
            sci(-h)
        ))
    } else {
        Err(format!(
            "the CoM is {} m above the ground, above the {MAX_COM_HEIGHT_M} m bound",
            sci(h)
        ))
    }
}
