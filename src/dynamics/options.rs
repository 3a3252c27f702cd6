//! The `[model]` section of a scenario.

use crate::error::FieldError;
use crate::friction::FrictionLaw;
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
    /// the feed-forward torques carry an extra r μ N_i (μ: the `coulomb_mu` of
    /// the [`FrictionLaw`]).
    PaperDrag,
}

/// How the two wheels share the lateral force m a_y (statically indeterminate with rigid
/// contacts: the model needs a rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LateralSplit {
    /// In proportion to the normal loads (equal lateral utilisation of the two wheels), as a
    /// tyre whose cornering stiffness grows with its load would share it.
    LoadProportional,
    /// Half each, whatever the loads: what two rigid point contacts of equal lateral compliance
    /// share (the default: the engine follows it to 0.02 N RMS at 1 m/s on the paper path, the
    /// load-proportional rule is 0.26 N RMS off; docs/findings.md §7).
    #[default]
    Equal,
}

impl LateralSplit {
    /// The lateral force on each wheel (left, right), N, for a total `fy_n` and normal loads
    /// `normal_n` (left, right), before any wheel reaches its friction limit.
    pub fn split(self, fy_n: f64, normal_n: [f64; 2]) -> [f64; 2] {
        let wheel_load = normal_n[0] + normal_n[1];
        match self {
            LateralSplit::LoadProportional if wheel_load > 0.0 => {
                normal_n.map(|n| fy_n * n / wheel_load)
            }
            _ => [0.5 * fy_n; 2],
        }
    }

    /// The lateral force on each wheel, N, and whether it is held at its friction limit: the
    /// one saturation rule of the model (the critical searches, the profile, the runs and the
    /// comparisons all ask it, through `solve_sample`).
    ///
    /// The two wheels sit on one rigid axle, so neither can slide sideways alone. Each wheel's
    /// lateral room is `law`'s `lateral_room_n`: √(L² − Fx²), L = μN for Coulomb.
    /// - Within both rooms, the rule's share stands.
    /// - When the rule's share would take one wheel past its room while the other has room, the
    ///   saturated wheel holds at its limit (η = 1) and the other takes the rest.
    /// - Beyond both rooms together the axle slides: the wheels share the force in proportion to
    ///   their rooms (with no longitudinal force, both are then over their limit by the same
    ///   factor; continuous with the rule above at the pair's capacity, where each wheel is
    ///   exactly at its limit).
    ///
    /// A wheel whose longitudinal force alone reaches its limit has no lateral room: it spins
    /// or locks, its friction lies along its slide, and the other wheel takes the lateral force
    /// (the engine shows this split, though its spinning wheel keeps a little lateral force:
    /// docs/physics.md). With a load of zero or less on either wheel, or no room on both
    /// (both spin), the rule's share stands and nothing is held.
    pub fn share(
        self,
        fy_n: f64,
        longitudinal_n: [f64; 2],
        normal_n: [f64; 2],
        law: &FrictionLaw,
    ) -> ([f64; 2], [bool; 2]) {
        let mut fy = self.split(fy_n, normal_n);
        let mut held = [false; 2];
        let cap = [0, 1].map(|i| law.lateral_room_n(longitudinal_n[i], normal_n[i]));
        let capacity = cap[0] + cap[1];
        if normal_n.iter().any(|n| *n <= 0.0) || capacity.is_nan() || capacity <= 0.0 {
            return (fy, held);
        }
        if fy_n.abs() > capacity {
            return (cap.map(|c| fy_n * c / capacity), held);
        }
        for i in 0..2 {
            if fy[i].abs() > cap[i] {
                fy[i] = cap[i].copysign(fy_n);
                fy[1 - i] = fy_n - fy[i];
                // A wheel with no room left (its longitudinal force alone at or past its
                // limit) is not held at η = 1: its η is that force's.
                held[i] = cap[i] > 0.0;
            }
        }
        (fy, held)
    }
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
    /// How the wheels share the lateral force (default `equal`).
    #[serde(default)]
    pub lateral_split: LateralSplit,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            friction_reading: FrictionReading::Traction,
            rolling_resistance: 0.0,
            lateral_split: LateralSplit::default(),
        }
    }
}

impl ModelOptions {
    /// Checks the section; the error is (field, message).
    pub fn validate(&self) -> Result<(), FieldError> {
        let c = self.rolling_resistance;
        if !(c.is_finite() && (0.0..1.0).contains(&c)) {
            return Err(FieldError::new(
                "rolling_resistance",
                format!("must be in [0, 1), got {c}"),
            ));
        }
        Ok(())
    }

    /// The coefficient c of the resisting term r c N in each wheel's torque balance: c_rr for
    /// the traction reading, the law's Coulomb μ for the paper's drag.
    pub fn resist_coefficient(&self, law: &FrictionLaw) -> f64 {
        match self.friction_reading {
            FrictionReading::Traction => self.rolling_resistance,
            FrictionReading::PaperDrag => law.coulomb_mu(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::LateralSplit;
    use crate::friction::FrictionLaw;

    #[test]
    fn a_share_past_the_laws_limit_holds_that_wheel_and_the_other_takes_the_rest() {
        // Loads 10 and 30 N at μ = 0.5: limits 5 and 15 N. Equal halves of 16 N would take the
        // left wheel to 8 N; it holds at 5 N and the right wheel carries 11 N.
        let law = FrictionLaw::Coulomb { mu: 0.5 };
        let (fy, held) = LateralSplit::Equal.share(16.0, [0.0, 0.0], [10.0, 30.0], &law);
        assert_eq!(fy, [5.0, 11.0]);
        assert_eq!(held, [true, false]);
        // Beyond both limits together (20 N): the axle slides, each wheel over its limit by
        // the same factor 21/20, nothing held.
        let (fy, held) = LateralSplit::Equal.share(21.0, [0.0, 0.0], [10.0, 30.0], &law);
        assert_eq!((fy, held), ([5.25, 15.75], [false, false]));
        // Continuous at the pair's capacity: both at their limits from either side.
        let below = LateralSplit::Equal
            .share(20.0 - 1e-9, [0.0, 0.0], [10.0, 30.0], &law)
            .0;
        let above = LateralSplit::Equal
            .share(20.0 + 1e-9, [0.0, 0.0], [10.0, 30.0], &law)
            .0;
        assert!((below[1] - above[1]).abs() < 1e-8 && (below[0] - above[0]).abs() < 1e-8);
        // A larger μ leaves room on both wheels.
        let (fy, held) = LateralSplit::Equal.share(16.0, [0.0, 0.0], [10.0, 30.0], &1.0.into());
        assert_eq!((fy, held), ([8.0, 8.0], [false, false]));
    }
}
