//! `[drive]`: the wheels' motors, when the URDF's `<limit effort velocity>` does not say them
//! (or says them otherwise).

use serde::{Deserialize, Serialize};

use crate::error::FieldError;
use crate::model::{Motor, Robot};

/// Largest gear ratio accepted.
const MAX_GEAR_RATIO: f64 = 1.0e3;

/// Largest motor stall torque at the shaft, N m.
const MAX_STALL_TORQUE_NM: f64 = 1.0e4;

/// Largest motor no-load speed at the shaft, rad/s (about 95 000 rpm).
const MAX_NO_LOAD_SPEED_RADPS: f64 = 1.0e4;

/// Largest rotor inertia accepted, kg m².
const MAX_ROTOR_INERTIA_KGM2: f64 = 1.0;

/// `[drive]`: one motor and gearbox for both wheels. Without `stall_torque_nm` and
/// `no_load_speed_radps` each wheel keeps the line of its URDF joint's `<limit effort
/// velocity>` (stall torque = effort, no-load speed = velocity), or none.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveSection {
    /// A ros2_control `diff_drive_controller` parameter file (YAML), relative to the scenario:
    /// its `linear.x` velocity, acceleration and jerk limits bound the profile
    /// (`cruise_speed_mps`, `accel_limit_mps2`, `jerk_limit_mps3`; for `friction_limited`
    /// `max_speed_mps`, and `angular.z.max_velocity` its yaw rate), and its wheel separation and
    /// radius (with their multipliers) are checked against the URDF; each bound applied and
    /// each mismatch is stated in the run's warnings.
    pub controller: Option<std::path::PathBuf>,
    /// The motor's stall torque at its shaft, N m (in (0, 10000]; with `no_load_speed_radps`).
    /// The wheel gets `gear_ratio` times it.
    pub stall_torque_nm: Option<f64>,
    /// The motor's no-load speed at its shaft, rad/s (in (0, 10000]; with `stall_torque_nm`). The
    /// wheel's is it over `gear_ratio`.
    pub no_load_speed_radps: Option<f64>,
    /// Motor turns per wheel turn (default 1; in (0, 1000]).
    pub gear_ratio: f64,
    /// The rotor's inertia about its shaft, kg m² (default 0; in [0, 1]): the wheel's axial
    /// inertia grows by `gear_ratio`² times it, on both sides.
    pub rotor_inertia_kgm2: f64,
    /// The motor's continuous torque at its shaft, N m (finite, > 0, at most the stall torque;
    /// default: the stall torque): the wheel's torque stays within `gear_ratio` times it.
    pub continuous_torque_nm: Option<f64>,
}

impl Default for DriveSection {
    fn default() -> Self {
        DriveSection {
            controller: None,
            stall_torque_nm: None,
            no_load_speed_radps: None,
            gear_ratio: 1.0,
            rotor_inertia_kgm2: 0.0,
            continuous_torque_nm: None,
        }
    }
}

fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

impl DriveSection {
    /// Checks the bounds the field docs state; the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        match (self.stall_torque_nm, self.no_load_speed_radps) {
            (Some(t), Some(w)) => {
                positive("stall_torque_nm", t)?;
                positive("no_load_speed_radps", w)?;
                crate::units::within("stall_torque_nm", t, 0.0, MAX_STALL_TORQUE_NM, "N m")?;
                crate::units::within(
                    "no_load_speed_radps",
                    w,
                    0.0,
                    MAX_NO_LOAD_SPEED_RADPS,
                    "rad/s",
                )?;
            }
            (Some(_), None) => {
                return Err(FieldError::new(
                    "no_load_speed_radps",
                    "missing: a motor's line needs its stall torque and its no-load speed",
                ));
            }
            (None, Some(_)) => {
                return Err(FieldError::new(
                    "stall_torque_nm",
                    "missing: a motor's line needs its stall torque and its no-load speed",
                ));
            }
            (None, None) => {}
        }
        positive("gear_ratio", self.gear_ratio)?;
        crate::units::within("gear_ratio", self.gear_ratio, 0.0, MAX_GEAR_RATIO, "")?;
        crate::units::within(
            "rotor_inertia_kgm2",
            self.rotor_inertia_kgm2,
            0.0,
            MAX_ROTOR_INERTIA_KGM2,
            "kg m²",
        )?;
        if let Some(c) = self.continuous_torque_nm {
            positive("continuous_torque_nm", c)?;
            let Some(stall) = self.stall_torque_nm else {
                return Err(FieldError::new(
                    "continuous_torque_nm",
                    "needs the motor's line: set stall_torque_nm and no_load_speed_radps",
                ));
            };
            if c > stall {
                return Err(FieldError::new(
                    "continuous_torque_nm",
                    format!("must be at most stall_torque_nm = {stall}, got {c}"),
                ));
            }
        }
        Ok(())
    }

    /// The motor at the wheel this section gives (`None`: none set here).
    pub fn motor(&self) -> Option<Motor> {
        let g = self.gear_ratio;
        match (self.stall_torque_nm, self.no_load_speed_radps) {
            (Some(t), Some(w)) => Some(Motor {
                stall_torque_nm: g * t,
                no_load_speed_radps: w / g,
                continuous_torque_nm: self.continuous_torque_nm.map(|c| g * c),
                source: "the scenario's [drive]",
            }),
            _ => None,
        }
    }

    /// `robot` with this section's motor on both wheels (when set) and the rotor's reflected
    /// inertia `gear_ratio`² × `rotor_inertia_kgm2` added to each wheel's axial inertia.
    pub fn apply(&self, robot: &Robot) -> Robot {
        let mut out = robot.clone();
        let reflected_kgm2 = self.gear_ratio * self.gear_ratio * self.rotor_inertia_kgm2;
        for w in [&mut out.left, &mut out.right] {
            if let Some(m) = self.motor() {
                w.motor = Some(m);
            }
            if reflected_kgm2 > 0.0 {
                w.part.inertia_kgm2[(1, 1)] += reflected_kgm2;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{JointNames, load_robot};

    #[test]
    fn the_gearbox_scales_the_line_and_reflects_the_rotor_onto_the_wheel() {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        let robot = load_robot(&urdf, &JointNames::default()).unwrap();
        let d = DriveSection {
            controller: None,
            stall_torque_nm: Some(0.1),
            no_load_speed_radps: Some(60.0),
            gear_ratio: 3.0,
            rotor_inertia_kgm2: 1e-5,
            continuous_torque_nm: Some(0.05),
        };
        assert!(d.validate().is_ok());
        let geared = d.apply(&robot);
        let m = geared.left.motor.unwrap();
        assert!((m.stall_torque_nm - 0.3).abs() < 1e-15);
        assert!((m.no_load_speed_radps - 20.0).abs() < 1e-12);
        assert!((m.continuous_torque_nm.unwrap() - 0.15).abs() < 1e-15);
        // 3² × 1e-5 kg m² more about each axle.
        let added = geared.right.axial_inertia_kgm2() - robot.right.axial_inertia_kgm2();
        assert!((added - 9e-5).abs() < 1e-15, "{added}");
        // Without a line of its own the section keeps the URDF's (none here).
        let rotor_only = DriveSection {
            rotor_inertia_kgm2: 1e-5,
            ..DriveSection::default()
        };
        assert_eq!(rotor_only.apply(&robot).left.motor, None);
    }
}
