//! A wheel's motor as the wheel sees it through its gearbox: a DC motor's torque–speed line.

use serde::Serialize;

/// A wheel's motor at the wheel (after the gearbox): at full voltage the torque falls linearly
/// with the wheel's speed relative to the chassis, from the stall torque at rest to zero at the
/// no-load speed (back-EMF); reversed voltage gives the mirror line, so the torque at speed ω
/// lies in [−τ_s (1 + ω/ω₀), τ_s (1 − ω/ω₀)], and within ±`continuous_torque_nm` when set.
/// Beyond the no-load speed the motor can only brake. An infinite stall torque or no-load speed
/// leaves that side unbounded (a URDF joint with only one of `effort`, `velocity`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Motor {
    /// Stall torque at the wheel, N m (> 0; infinite: no torque bound).
    pub stall_torque_nm: f64,
    /// No-load speed at the wheel, rad/s (> 0; infinite: no back-EMF).
    pub no_load_speed_radps: f64,
    /// Torque bound at any speed (a continuous-current limit), N m (`None`: the stall torque).
    pub continuous_torque_nm: Option<f64>,
    /// Where the line came from, in words.
    pub source: &'static str,
}

impl Motor {
    /// The line of a URDF joint's `<limit effort velocity>` (stall torque = effort, no-load
    /// speed = velocity; either missing leaves that side unbounded; `None` when both are).
    pub fn from_urdf_limits(effort_nm: Option<f64>, velocity_radps: Option<f64>) -> Option<Motor> {
        (effort_nm.is_some() || velocity_radps.is_some()).then(|| Motor {
            stall_torque_nm: effort_nm.unwrap_or(f64::INFINITY),
            no_load_speed_radps: velocity_radps.unwrap_or(f64::INFINITY),
            continuous_torque_nm: None,
            source: "the URDF's <limit effort velocity>",
        })
    }

    /// The torque the motor can give at the wheel speed `speed_radps` (relative to the
    /// chassis), N m: `[least, most]`.
    pub fn torque_range_nm(&self, speed_radps: f64) -> [f64; 2] {
        let w = speed_radps / self.no_load_speed_radps;
        let side = |fraction: f64| {
            if self.stall_torque_nm.is_infinite() {
                // No torque bound: anything below the no-load speed, nothing past it.
                if fraction > 0.0 { f64::INFINITY } else { 0.0 }
            } else {
                self.stall_torque_nm * fraction
            }
        };
        let cap = self.continuous_torque_nm.unwrap_or(self.stall_torque_nm);
        let most = side(1.0 - w).clamp(-cap, cap);
        let least = (-side(1.0 + w)).clamp(-cap, cap);
        [least, most]
    }

    /// `tau_nm` held within [`Motor::torque_range_nm`] at `speed_radps`.
    pub fn clamp_nm(&self, tau_nm: f64, speed_radps: f64) -> f64 {
        let [least, most] = self.torque_range_nm(speed_radps);
        tau_nm.max(least).min(most)
    }

    /// What the demand `tau_nm` at `speed_radps` asks beyond the motor, if anything.
    pub fn excess(&self, tau_nm: f64, speed_radps: f64) -> Option<MotorExcess> {
        let [least, most] = self.torque_range_nm(speed_radps);
        let beyond_speed = speed_radps.abs() > self.no_load_speed_radps;
        let available_nm = tau_nm.max(least).min(most);
        let out = tau_nm > most || tau_nm < least;
        (out || beyond_speed).then_some(MotorExcess {
            demand_nm: tau_nm,
            available_nm,
            speed_radps,
            no_load_speed_radps: self.no_load_speed_radps,
            torque_beyond_nm: if out {
                (tau_nm - available_nm).abs()
            } else {
                0.0
            },
            speed_beyond_radps: (speed_radps.abs() - self.no_load_speed_radps).max(0.0),
        })
    }
}

/// A demand beyond a motor: the torque asked and what the motor gives at that speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct MotorExcess {
    /// The torque asked, N m.
    pub demand_nm: f64,
    /// The torque the motor gives nearest to the demand at that speed, N m.
    pub available_nm: f64,
    /// The wheel's speed, rad/s.
    pub speed_radps: f64,
    /// The motor's no-load speed, rad/s.
    pub no_load_speed_radps: f64,
    /// How far the demand lies beyond the line at that speed, N m (0: the torque is within it,
    /// the speed is not).
    pub torque_beyond_nm: f64,
    /// How far the speed lies past the no-load speed, rad/s (0: below it).
    pub speed_beyond_radps: f64,
}

impl MotorExcess {
    /// Whether this excess is worse than `other`: more torque beyond the line, or as much and
    /// more speed past the no-load speed.
    pub fn worse_than(&self, other: &MotorExcess) -> bool {
        (self.torque_beyond_nm, self.speed_beyond_radps)
            > (other.torque_beyond_nm, other.speed_beyond_radps)
    }

    /// `asks 3.200 N m at 25.6 rad/s where it gives 0.000 N m (no-load speed 20.0 rad/s)`.
    pub fn words(&self) -> String {
        let speed = if self.no_load_speed_radps.is_finite() {
            format!(" (no-load speed {:.1} rad/s)", self.no_load_speed_radps)
        } else {
            String::new()
        };
        let past = if self.speed_beyond_radps > 0.0 {
            format!(
                ", {:.2} rad/s past its no-load speed",
                self.speed_beyond_radps
            )
        } else {
            String::new()
        };
        format!(
            "asks {:.3} N m at {:.2} rad/s where it gives {:.3} N m{speed}{past}",
            self.demand_nm, self.speed_radps, self.available_nm
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(stall: f64, no_load: f64) -> Motor {
        Motor {
            stall_torque_nm: stall,
            no_load_speed_radps: no_load,
            continuous_torque_nm: None,
            source: "test",
        }
    }

    #[test]
    fn the_torque_falls_linearly_with_speed_and_only_brakes_past_the_no_load_speed() {
        let m = line(2.0, 10.0);
        assert_eq!(m.torque_range_nm(0.0), [-2.0, 2.0]);
        assert_eq!(m.torque_range_nm(5.0), [-2.0, 1.0]);
        assert_eq!(m.torque_range_nm(-5.0), [-1.0, 2.0]);
        assert_eq!(m.torque_range_nm(10.0), [-2.0, 0.0]);
        // Past the no-load speed the most it gives is a braking torque.
        assert_eq!(m.torque_range_nm(12.5), [-2.0, -0.5]);
        assert_eq!(m.clamp_nm(1.5, 5.0), 1.0);
        let e = m.excess(1.5, 5.0).unwrap();
        assert_eq!((e.available_nm, e.torque_beyond_nm), (1.0, 0.5));
        assert!(m.excess(0.9, 5.0).is_none());
        // A speed above the no-load speed is an excess whatever the torque.
        let past = m.excess(-0.5, 10.5).unwrap();
        assert_eq!((past.torque_beyond_nm, past.speed_beyond_radps), (0.0, 0.5));
        assert!(e.worse_than(&past) && !past.worse_than(&e));
        let capped = Motor {
            continuous_torque_nm: Some(0.5),
            ..m
        };
        assert_eq!(capped.torque_range_nm(5.0), [-0.5, 0.5]);
    }

    #[test]
    fn one_urdf_limit_bounds_one_side() {
        let speed_only = Motor::from_urdf_limits(None, Some(20.0)).unwrap();
        assert_eq!(speed_only.torque_range_nm(19.0)[1], f64::INFINITY);
        assert_eq!(speed_only.torque_range_nm(21.0)[1], 0.0);
        let torque_only = Motor::from_urdf_limits(Some(3.0), None).unwrap();
        assert_eq!(torque_only.torque_range_nm(1e6), [-3.0, 3.0]);
        assert!(Motor::from_urdf_limits(None, None).is_none());
    }
}
