//! The `[model]` section of a scenario.

use serde::{Deserialize, Serialize};

/// How the paper's friction term Fms enters the wheel equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrictionReading {
    /// Friction is a limit the contact can supply (|F| ≤ μN); the only loss is rolling
    /// resistance `c_rr N` (default 0). Physically right for wheels that roll without slipping.
    #[default]
    Traction,
    /// The paper's reading: Fms,i = μ N_i resists each wheel's rotation like a Coulomb drag, so
    /// the feed-forward torques carry an extra r μ N_i.
    PaperDrag,
}

/// Options of the analytic model.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOptions {
    /// Reading of the friction term (default `traction`).
    #[serde(default)]
    pub friction_reading: FrictionReading,
    /// Rolling-resistance coefficient c_rr of the traction reading (default 0).
    #[serde(default)]
    pub rolling_resistance: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            friction_reading: FrictionReading::Traction,
            rolling_resistance: 0.0,
        }
    }
}

impl ModelOptions {
    /// Checks the section; the error is (field, message).
    pub fn validate(&self) -> Result<(), (String, String)> {
        let c = self.rolling_resistance;
        if !(c.is_finite() && (0.0..1.0).contains(&c)) {
            return Err((
                "rolling_resistance".into(),
                format!("must be in [0, 1), got {c}"),
            ));
        }
        Ok(())
    }

    /// The coefficient of the resisting term r c N in each wheel's torque balance.
    pub fn resist_coefficient(&self, mu: f64) -> f64 {
        match self.friction_reading {
            FrictionReading::Traction => self.rolling_resistance,
            FrictionReading::PaperDrag => mu,
        }
    }
}
