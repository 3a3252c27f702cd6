//! One-dimensional rest-to-rest motion profiles: distance, speed and acceleration against time.
//!
//! The ramps are trapezoidal in acceleration (S-curve) when a jerk limit is given, and steps in
//! acceleration (trapezoidal speed) when it is infinite.

/// The first time in [0, `duration_s`] at which the non-decreasing distance `distance_at(t)`
/// reaches `s` (bisection, 100 halvings). A halving that leaves the bracket as it was leaves
/// it so for good (the next is the same computation): the search stops there, with the number
/// 100 halvings would give (about 55 suffice for a bracket of seconds).
fn first_time_at(distance_at: impl Fn(f64) -> f64, duration_s: f64, s: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, duration_s);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        let before = (lo.to_bits(), hi.to_bits());
        if distance_at(m) < s {
            lo = m;
        } else {
            hi = m;
        }
        if (lo.to_bits(), hi.to_bits()) == before {
            break;
        }
    }
    0.5 * (lo + hi)
}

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
        first_time_at(
            |t| self.at(t).0,
            self.duration_s(),
            s.clamp(0.0, self.distance),
        )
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

/// One node of a [`TimingTable`]: the state when the node's distance is reached, and the
/// constant acceleration until the next node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimingNode {
    /// Time, s.
    pub t_s: f64,
    /// Distance, m.
    pub s_m: f64,
    /// Speed, m/s.
    pub v_mps: f64,
    /// Acceleration until the next node, m/s² (0 at the last).
    pub a_mps2: f64,
}

/// A motion given node by node with constant acceleration between nodes (V² linear in the
/// distance over each segment): the friction-limited profile.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingTable {
    /// Nodes in increasing time and distance, the first at t = 0.
    pub nodes: Vec<TimingNode>,
}

impl TimingTable {
    /// The table of speeds `v_mps` at distances `s_m` (increasing; V² linear in between): each
    /// segment's acceleration (v₁² − v₀²) / (2 Δs) and duration 2 Δs / (v₀ + v₁). Fails (with
    /// the distance) where two consecutive speeds are both zero: the motion would stop there.
    pub fn from_speeds(s_m: &[f64], v_mps: &[f64]) -> Result<TimingTable, f64> {
        let mut nodes = Vec::with_capacity(s_m.len());
        let mut t = 0.0;
        for i in 0..s_m.len() {
            let a = if i + 1 < s_m.len() {
                let ds = s_m[i + 1] - s_m[i];
                let (v0, v1) = (v_mps[i], v_mps[i + 1]);
                if (v0 + v1).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                    return Err(s_m[i]);
                }
                (v1 * v1 - v0 * v0) / (2.0 * ds)
            } else {
                0.0
            };
            nodes.push(TimingNode {
                t_s: t,
                s_m: s_m[i],
                v_mps: v_mps[i],
                a_mps2: a,
            });
            if i + 1 < s_m.len() {
                t += 2.0 * (s_m[i + 1] - s_m[i]) / (v_mps[i] + v_mps[i + 1]);
            }
        }
        Ok(TimingTable { nodes })
    }

    /// The same motion with every speed multiplied by `k` (accelerations by k², times by 1/k).
    pub fn scaled(&self, k: f64) -> TimingTable {
        TimingTable {
            nodes: self
                .nodes
                .iter()
                .map(|n| TimingNode {
                    t_s: n.t_s / k,
                    s_m: n.s_m,
                    v_mps: n.v_mps * k,
                    a_mps2: n.a_mps2 * k * k,
                })
                .collect(),
        }
    }

    /// Total duration, s.
    pub fn duration_s(&self) -> f64 {
        self.nodes.last().map_or(0.0, |n| n.t_s)
    }

    /// (distance, speed, acceleration) at time `t_s`, clamped to [0, duration].
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let Some(last) = self.nodes.last() else {
            return (0.0, 0.0, 0.0);
        };
        if t_s >= last.t_s {
            return (last.s_m, last.v_mps, 0.0);
        }
        let i = self
            .nodes
            .partition_point(|n| n.t_s <= t_s)
            .saturating_sub(1);
        let n = self.nodes[i];
        let tau = (t_s - n.t_s).max(0.0);
        let s = n.s_m + n.v_mps * tau + 0.5 * n.a_mps2 * tau * tau;
        let s_next = self.nodes.get(i + 1).map_or(last.s_m, |m| m.s_m);
        (s.min(s_next), (n.v_mps + n.a_mps2 * tau).max(0.0), n.a_mps2)
    }
}

/// A motion's distance against time: an analytic profile, a table (the friction-limited
/// profile), or a fit to a plan's timed poses.
#[derive(Debug, Clone)]
pub enum Timing {
    /// A rest-to-rest or constant-speed profile.
    Profile(SpeedProfile),
    /// Node by node, constant acceleration between nodes.
    Table(TimingTable),
    /// Arc length against time fitted to timed poses, on a path of the given length, m.
    Fitted(super::fit::TimingFit, f64),
}

impl Timing {
    /// Total duration, s.
    pub fn duration_s(&self) -> f64 {
        match self {
            Timing::Profile(p) => p.duration_s(),
            Timing::Table(t) => t.duration_s(),
            Timing::Fitted(f, _) => f.duration_s,
        }
    }

    /// (distance, speed, acceleration) at time `t_s`, the distance within the path.
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        match self {
            Timing::Profile(p) => p.at(t_s),
            Timing::Table(t) => t.at(t_s),
            Timing::Fitted(f, length_m) => {
                let (s, v, a) = f.at(t_s);
                (s.clamp(0.0, *length_m), v, a)
            }
        }
    }

    /// The first time the distance `s` is reached, s.
    pub fn time_at(&self, s: f64) -> f64 {
        if let Timing::Profile(p) = self {
            return p.time_at(s);
        }
        first_time_at(|t| self.at(t).0, self.duration_s(), s)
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

    #[test]
    fn a_table_of_speeds_moves_at_constant_acceleration_between_its_nodes() {
        // 0 → 1 m/s over 0.5 m is 1 m/s² for 1 s; then 1 m/s for 1 m (1 s).
        let t = TimingTable::from_speeds(&[0.0, 0.5, 1.5], &[0.0, 1.0, 1.0]).unwrap();
        assert_eq!(t.duration_s(), 2.0);
        assert_eq!(t.at(0.5), (0.125, 0.5, 1.0));
        assert_eq!(t.at(1.5), (1.0, 1.0, 0.0));
        let k = t.scaled(2.0);
        assert_eq!(k.duration_s(), 1.0);
        assert_eq!(k.at(0.25), (0.125, 1.0, 4.0));
        assert_eq!(TimingTable::from_speeds(&[0.0, 1.0], &[0.0, 0.0]), Err(0.0));
    }
}
