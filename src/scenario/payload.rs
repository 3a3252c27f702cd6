//! `[payload]`: extra mass rigidly carried by the chassis.

use serde::Deserialize;

/// Extra mass rigidly carried by the chassis (the paper's load cases).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// Mass, kg, in [0, 100] (default 0).
    #[serde(default)]
    pub mass_kg: f64,
    /// Position of its centre in the robot frame (axle midpoint, axle height), m
    /// (default: 5 cm ahead of the axle, 8 cm above it); each coordinate within ±5 m, and above
    /// the ground (z > −wheel radius).
    #[serde(default = "d_payload_pos", deserialize_with = "crate::config::exact")]
    pub position_m: [f64; 3],
}
fn d_payload_pos() -> [f64; 3] {
    [0.05, 0.0, 0.08]
}
impl Default for Payload {
    fn default() -> Self {
        Payload {
            mass_kg: 0.0,
            position_m: d_payload_pos(),
        }
    }
}
