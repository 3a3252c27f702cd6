//! One-dimensional motion profiles: distance, speed and acceleration against time.

/// A rest-to-rest trapezoidal profile over a distance, or a constant-speed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProfile {
    /// Distance covered, in the profile's unit (m, or rad for a spin).
    pub distance: f64,
    /// Peak speed reached (≤ the cruise speed when the distance is short).
    pub peak_speed: f64,
    /// Acceleration bound (infinite for a constant profile).
    pub accel: f64,
    /// Duration of the acceleration (and of the deceleration) phase, s.
    pub ramp_s: f64,
    /// Duration of the cruise phase, s.
    pub cruise_s: f64,
}

impl SpeedProfile {
    /// Rest to rest over `distance` with speed at most `cruise` and |acceleration| at most
    /// `accel`; triangular when the distance is too short to reach the cruise speed.
    pub fn trapezoidal(distance: f64, cruise: f64, accel: f64) -> Self {
        let full = cruise * cruise / accel;
        let peak_speed = if full <= distance {
            cruise
        } else {
            (accel * distance).sqrt()
        };
        let ramp_s = peak_speed / accel;
        let ramp_dist = 0.5 * peak_speed * ramp_s;
        SpeedProfile {
            distance,
            peak_speed,
            accel,
            ramp_s,
            cruise_s: (distance - 2.0 * ramp_dist).max(0.0) / peak_speed,
        }
    }

    /// Constant speed `cruise` from t = 0 to the end (the paper's assumption).
    pub fn constant(distance: f64, cruise: f64) -> Self {
        SpeedProfile {
            distance,
            peak_speed: cruise,
            accel: f64::INFINITY,
            ramp_s: 0.0,
            cruise_s: distance / cruise,
        }
    }

    /// Total duration, s.
    pub fn duration_s(&self) -> f64 {
        2.0 * self.ramp_s + self.cruise_s
    }

    /// (distance, speed, acceleration) at time `t_s`, clamped to [0, duration].
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let t = t_s.clamp(0.0, self.duration_s());
        let (a, v, tr) = (self.accel, self.peak_speed, self.ramp_s);
        let ramp_dist = 0.5 * v * tr;
        if t < tr {
            (0.5 * a * t * t, a * t, a)
        } else if t <= tr + self.cruise_s {
            (ramp_dist + v * (t - tr), v, 0.0)
        } else if tr > 0.0 {
            let td = (t - tr - self.cruise_s).min(tr);
            let s = ramp_dist + v * self.cruise_s + v * td - 0.5 * a * td * td;
            (s.min(self.distance), (v - a * td).max(0.0), -a)
        } else {
            (self.distance, v, 0.0)
        }
    }

    /// Time at which the distance `s` is reached (the inverse of [`Self::at`]), s.
    pub fn time_at(&self, s: f64) -> f64 {
        let (a, v, tr) = (self.accel, self.peak_speed, self.ramp_s);
        let ramp_dist = 0.5 * v * tr;
        let s = s.clamp(0.0, self.distance);
        if s < ramp_dist {
            (2.0 * s / a).sqrt()
        } else if s <= ramp_dist + v * self.cruise_s {
            tr + (s - ramp_dist) / v
        } else {
            // v td - a td²/2 = s - ramp_dist - v cruise
            let rem = (s - ramp_dist - v * self.cruise_s).min(ramp_dist);
            let disc = (v * v - 2.0 * a * rem).max(0.0);
            tr + self.cruise_s + (v - disc.sqrt()) / a
        }
    }

    /// (speed, acceleration) when the distance `s` has been covered.
    pub fn state_at_distance(&self, s: f64) -> (f64, f64) {
        let (a, v, tr) = (self.accel, self.peak_speed, self.ramp_s);
        if tr == 0.0 {
            return (v, 0.0);
        }
        let ramp_dist = 0.5 * v * tr;
        let s = s.clamp(0.0, self.distance);
        if s < ramp_dist {
            ((2.0 * a * s).sqrt(), a)
        } else if s <= self.distance - ramp_dist {
            (v, 0.0)
        } else {
            ((2.0 * a * (self.distance - s)).max(0.0).sqrt(), -a)
        }
    }
}
