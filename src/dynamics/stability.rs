//! Open-loop yaw stability of the robot the URDF describes.
//!
//! Driven by feed-forward torques alone, a yaw disturbance evolves with the term m d V Ω of the
//! Ω equation (docs/physics.md): with the CoM a distance d ahead of the axle it decays, behind it it
//! grows, in both cases with the time constant I_eff / (m |d| V), I_eff = I_P + 2 l² Iw / r².

use serde::Serialize;

use crate::model::DdmrParams;

/// How a yaw disturbance evolves when the robot is driven open loop at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OpenLoopYaw {
    /// CoM ahead of the axle, m (negative: behind).
    pub com_ahead_of_axle_m: f64,
    /// The disturbance decays (CoM ahead of the axle).
    pub stable: bool,
    /// Its time constant at the speed asked for, s (`None` with the CoM on the axle: neutral).
    pub time_constant_at_cruise_s: Option<f64>,
}

impl OpenLoopYaw {
    /// The stability of `p` driven at `v_mps`.
    pub fn of(p: &DdmrParams, v_mps: f64) -> Self {
        let d = p.com_m[0];
        let i_eff = p.yaw_inertia_about_axle_kgm2
            + 2.0 * p.half_track_m.powi(2) * p.wheel_axial_inertia_kgm2 / p.wheel_radius_m.powi(2);
        OpenLoopYaw {
            com_ahead_of_axle_m: d,
            stable: d > 0.0,
            time_constant_at_cruise_s: (d != 0.0).then(|| i_eff / (p.mass_kg * d.abs() * v_mps)),
        }
    }

    /// In words, for a terminal.
    pub fn describe(&self) -> &'static str {
        if self.com_ahead_of_axle_m > 0.0 {
            "stable (CoM ahead of the axle)"
        } else if self.com_ahead_of_axle_m < 0.0 {
            "unstable (CoM behind the axle: m d V Omega amplifies yaw)"
        } else {
            "neutral (CoM on the axle)"
        }
    }
}
