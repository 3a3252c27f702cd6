//! One-dimensional rest-to-rest motion profiles: distance, speed and acceleration against time.
//!
//! The ramps are trapezoidal in acceleration (S-curve) when a jerk limit is given, and steps in
//! acceleration (trapezoidal speed) when it is infinite.

/// A rest-to-rest profile over a distance, or a constant-speed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProfile {
    /// Distance covered, in the profile's unit (m, or rad for a spin).
    pub distance: f64,
    /// Peak speed reached (≤ the cruise speed when the distance is short).
    pub peak_speed: f64,
    /// Peak acceleration reached (≤ the bound; infinite for a constant profile).
    pub peak_accel: f64,
    /// Jerk bound (infinite: acceleration steps).
    pub jerk: f64,
    /// Duration of the acceleration (and of the deceleration) phase, s.
    pub ramp_s: f64,
    /// Duration of the cruise phase, s.
    pub cruise_s: f64,
}

/// (distance, peak acceleration, ramp duration) of a ramp from rest to `v` under the bounds.
fn ramp(v: f64, accel: f64, jerk: f64) -> (f64, f64, f64) {
    if v <= 0.0 {
        return (0.0, accel, 0.0);
    }
    let a_peak = if jerk.is_finite() {
        accel.min((v * jerk).sqrt())
    } else {
        accel
    };
    let t_jerk = if jerk.is_finite() { a_peak / jerk } else { 0.0 };
    let duration = v / a_peak + t_jerk;
    // By symmetry of the acceleration pulse the mean speed over the ramp is v / 2.
    (0.5 * v * duration, a_peak, duration)
}

impl SpeedProfile {
    /// Rest to rest over `distance` with |speed| ≤ `cruise`, |acceleration| ≤ `accel` and, when
    /// finite, |jerk| ≤ `jerk`; the peak speed is lowered when the distance is too short.
    pub fn rest_to_rest(distance: f64, cruise: f64, accel: f64, jerk: f64) -> Self {
        let mut v = cruise;
        if 2.0 * ramp(v, accel, jerk).0 > distance {
            let (mut lo, mut hi) = (0.0, cruise);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if 2.0 * ramp(m, accel, jerk).0 > distance {
                    hi = m;
                } else {
                    lo = m;
                }
            }
            v = lo;
        }
        let (d, a_peak, ramp_s) = ramp(v, accel, jerk);
        SpeedProfile {
            distance,
            peak_speed: v,
            peak_accel: a_peak,
            jerk,
            ramp_s,
            cruise_s: if v > 0.0 {
                (distance - 2.0 * d).max(0.0) / v
            } else {
                0.0
            },
        }
    }

    /// Trapezoidal speed (acceleration steps): [`Self::rest_to_rest`] with no jerk bound.
    pub fn trapezoidal(distance: f64, cruise: f64, accel: f64) -> Self {
        Self::rest_to_rest(distance, cruise, accel, f64::INFINITY)
    }

    /// Constant speed `cruise` from t = 0 to the end (the paper's assumption).
    pub fn constant(distance: f64, cruise: f64) -> Self {
        SpeedProfile {
            distance,
            peak_speed: cruise,
            peak_accel: f64::INFINITY,
            jerk: f64::INFINITY,
            ramp_s: 0.0,
            cruise_s: distance / cruise,
        }
    }

    /// Total duration, s.
    pub fn duration_s(&self) -> f64 {
        2.0 * self.ramp_s + self.cruise_s
    }

    /// (distance, speed, acceleration) `tau` seconds into the acceleration ramp.
    fn in_ramp(&self, tau: f64) -> (f64, f64, f64) {
        let (a, j) = (self.peak_accel, self.jerk);
        let t1 = if j.is_finite() { a / j } else { 0.0 };
        let t2 = (self.ramp_s - 2.0 * t1).max(0.0);
        let tau = tau.clamp(0.0, self.ramp_s);
        let (v1, s1) = if t1 > 0.0 {
            (0.5 * j * t1 * t1, j * t1.powi(3) / 6.0)
        } else {
            (0.0, 0.0)
        };
        if tau < t1 {
            (j * tau.powi(3) / 6.0, 0.5 * j * tau * tau, j * tau)
        } else if tau <= t1 + t2 {
            let u = tau - t1;
            (s1 + v1 * u + 0.5 * a * u * u, v1 + a * u, a)
        } else {
            let (v2, s2) = (v1 + a * t2, s1 + v1 * t2 + 0.5 * a * t2 * t2);
            let u = tau - t1 - t2;
            (
                s2 + v2 * u + 0.5 * a * u * u - j * u.powi(3) / 6.0,
                v2 + a * u - 0.5 * j * u * u,
                a - j * u,
            )
        }
    }

    /// (distance, speed, acceleration) at time `t_s`, clamped to [0, duration].
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let t = t_s.clamp(0.0, self.duration_s());
        let v = self.peak_speed;
        if t < self.ramp_s {
            return self.in_ramp(t);
        }
        // No ramp (the paper's constant speed) covers no distance; `in_ramp` would read its
        // infinite acceleration over zero time as NaN (and `min` below would hide it).
        let ramp_dist = if self.ramp_s > 0.0 {
            self.in_ramp(self.ramp_s).0
        } else {
            0.0
        };
        if t <= self.ramp_s + self.cruise_s || self.ramp_s == 0.0 {
            return (
                (ramp_dist + v * (t - self.ramp_s)).min(self.distance),
                v,
                0.0,
            );
        }
        let (s, sv, sa) = self.in_ramp(self.duration_s() - t);
        ((self.distance - s).max(0.0), sv, -sa)
    }

    /// Time at which the distance `s` is reached (the inverse of [`Self::at`]), s.
    pub fn time_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.distance);
        let (mut lo, mut hi) = (0.0, self.duration_s());
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if self.at(m).0 < s {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    }

    /// (speed, acceleration) when the distance `s` has been covered.
    pub fn state_at_distance(&self, s: f64) -> (f64, f64) {
        if self.ramp_s == 0.0 {
            return (self.peak_speed, 0.0);
        }
        let ramp_dist = self.in_ramp(self.ramp_s).0;
        if s >= ramp_dist && s <= self.distance - ramp_dist {
            return (self.peak_speed, 0.0);
        }
        let (_, v, a) = self.at(self.time_at(s));
        (v, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_constant_profile_covers_its_distance_at_its_speed() {
        let p = SpeedProfile::constant(1.0, 0.5);
        assert_eq!(p.duration_s(), 2.0);
        for t in [0.0, 0.5, 1.0, 1.5, 2.0] {
            assert_eq!(p.at(t), (0.5 * t, 0.5, 0.0), "t = {t}");
        }
        assert_eq!(p.time_at(0.25), 0.5);
    }
}
