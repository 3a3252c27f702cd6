//! The friction-limited speed profile: the fastest motion along a fixed path, from rest to rest,
//! that keeps both wheels at η ≤ 1 − margin under the model (load transfer and lateral split
//! included), the casters on the ground with the same margin of their static load (a robot whose
//! CoM sits near its axle pitches onto its wheels when it brakes or accelerates hard), the motor
//! torques within their motors' torque–speed lines (the engine's, `model::Motor`), |V̇| within
//! the acceleration bound and V within the speed cap.
//!
//! The method is the reachability analysis of TOPP-RA (Pham & Pham, IEEE T-RO 2018) on a
//! uniform arc-length grid, with x = V² as the state and u = V̇ as the control, u constant and x
//! linear in s over each segment: at grid point i and state x, the admissible controls form an
//! interval [u_min(x), u_max(x)] (η is convex in u at fixed x), found by bisection against the
//! model itself ([`solve_sample`]). A backward pass from rest at the end gives the largest x at
//! each point from which the robot can still stop within the limits (the controllable set); a
//! forward pass from rest at the start takes the largest reachable x inside it. The speed at a
//! point is at most the largest x admissible there with u = 0 (a slight under-estimate where a
//! non-zero V̇ would offset the Ω̇ term of dκ/ds).

use serde::Serialize;

use super::inverse::solve_sample;
use super::options::ModelOptions;
use crate::friction::FrictionLaw;
use crate::model::{DdmrParams, Motor};
use crate::trajectory::Sample;

/// Bisection steps on a speed or an acceleration (2⁻⁴⁰ of the bracket).
const BISECTIONS: usize = 40;

/// The limits of the friction-limited profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileLimits {
    /// Largest η on either wheel (1 − margin).
    pub eta_max: f64,
    /// Speed cap, m/s.
    pub speed_cap_mps: f64,
    /// Yaw-rate cap |Ω|, rad/s (infinite: none).
    pub yaw_rate_cap_radps: f64,
    /// Bound on |V̇|, m/s².
    pub accel_mps2: f64,
    /// Each wheel's motor (left, right; `None`: unbounded).
    pub motors: [Option<Motor>; 2],
    /// The Ω convention's factor (1 kinematic, 2 the paper's Eq. 9).
    pub omega_factor: f64,
}

/// Which limit holds the profile back over a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Binding {
    /// Friction: η reaches its bound on a wheel.
    Friction,
    /// Tipping: the casters' load falls to its floor (the robot would pitch onto its wheels).
    Tip,
    /// A motor's torque bound (its stall or continuous torque).
    Effort,
    /// A wheel's speed: its motor's torque–speed line below the torque bound (back-EMF), or
    /// its no-load speed.
    WheelSpeed,
    /// The acceleration bound.
    Accel,
    /// The speed cap.
    SpeedCap,
    /// Braking for a limit further on, or to stop at the end.
    Braking,
}

impl Binding {
    /// The name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Binding::Friction => "friction",
            Binding::Tip => "tip",
            Binding::Effort => "effort",
            Binding::WheelSpeed => "wheel_speed",
            Binding::Accel => "accel",
            Binding::SpeedCap => "speed_cap",
            Binding::Braking => "braking",
        }
    }
}

/// One grid point of the profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfilePoint {
    /// Arc length, m.
    pub s_m: f64,
    /// Speed, m/s.
    pub v_mps: f64,
    /// Acceleration over the segment that starts here, m/s².
    pub a_mps2: f64,
    /// Yaw rate, rad/s.
    pub omega_radps: f64,
    /// η of each wheel (left, right) with this speed and acceleration.
    pub eta: [f64; 2],
    /// What holds the speed here.
    pub binds: Binding,
}

/// The problem at one grid point: geometry, robot and limits.
struct Point<'a> {
    kappa_1pm: f64,
    dkappa_1pm2: f64,
    params: &'a DdmrParams,
    options: &'a ModelOptions,
    law: FrictionLaw,
    limits: &'a ProfileLimits,
    /// The least load the casters together may carry, N: (1 − η_max) of their static load
    /// (0 for a robot whose casters carry none at rest).
    caster_floor_n: f64,
}

impl Point<'_> {
    fn sample(&self, x: f64, u: f64) -> Sample {
        let v = x.max(0.0).sqrt();
        let f = self.limits.omega_factor;
        Sample {
            t_s: 0.0,
            s_m: 0.0,
            x_m: 0.0,
            y_m: 0.0,
            theta_rad: 0.0,
            kappa_1pm: self.kappa_1pm,
            dkappa_ds_1pm2: self.dkappa_1pm2,
            v_mps: v,
            v_dot_mps2: u,
            omega_radps: f * v * self.kappa_1pm,
            omega_dot_radps2: f * (u * self.kappa_1pm + x * self.dkappa_1pm2),
        }
    }

    fn eta(&self, x: f64, u: f64) -> [f64; 2] {
        solve_sample(self.params, self.options, self.law, &self.sample(x, u)).eta
    }

    /// The first limit that state x with control u breaks, if any.
    fn violated(&self, x: f64, u: f64) -> Option<Binding> {
        let l = self.limits;
        if x.sqrt() > l.speed_cap_mps
            || (l.omega_factor * x.sqrt() * self.kappa_1pm).abs() > l.yaw_rate_cap_radps
        {
            return Some(Binding::SpeedCap);
        }
        if u.abs() > l.accel_mps2 {
            return Some(Binding::Accel);
        }
        let d = solve_sample(self.params, self.options, self.law, &self.sample(x, u));
        if !(d.eta[0] <= l.eta_max && d.eta[1] <= l.eta_max) {
            return Some(Binding::Friction);
        }
        let caster_n = d.normal_n[2];
        if self.caster_floor_n > 0.0 && (caster_n < self.caster_floor_n || caster_n.is_nan()) {
            return Some(Binding::Tip);
        }
        for (m, (tau, w)) in l
            .motors
            .iter()
            .zip(d.tau_nm.into_iter().zip(d.wheel_speed_radps))
        {
            if let Some(m) = m
                && m.excess(tau, w).is_some()
            {
                let bound = m.continuous_torque_nm.unwrap_or(m.stall_torque_nm);
                return Some(if tau.abs() > bound {
                    Binding::Effort
                } else {
                    Binding::WheelSpeed
                });
            }
        }
        None
    }

    /// The limit that holds state x with control u: the first that a slightly larger speed
    /// or a slightly larger |u| would break ([`Binding::Braking`] when none is within 0.5 %:
    /// the motion slows for a limit further on).
    fn active(&self, x: f64, u: f64) -> Binding {
        let grow = 1.0 + 5e-3;
        self.violated(x * grow * grow, u)
            .or_else(|| self.violated(x, u * grow + u.signum() * 1e-6))
            .unwrap_or(Binding::Braking)
    }

    /// The largest x admissible with u = 0.
    fn x_max(&self) -> f64 {
        furthest(self.limits.speed_cap_mps.powi(2), |x| {
            self.violated(x, 0.0).is_none()
        })
    }

    /// The admissible control at state x furthest in the direction `sign` (+1: the largest u,
    /// −1: the smallest), assuming u = 0 is admissible.
    fn u_bound(&self, x: f64, sign: f64) -> f64 {
        furthest(sign * self.limits.accel_mps2, |u| {
            self.violated(x, u).is_none()
        })
    }
}

/// The value furthest from 0 towards `end` for which `ok` holds, `ok(0)` assumed: `end` itself
/// when it holds, else by [`BISECTIONS`] halvings of [0, `end`].
fn furthest(end: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(end) {
        return end;
    }
    let (mut a, mut b) = (0.0, end);
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if ok(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// The profile's problem at each grid point of `table`.
fn grid_points<'a>(
    params: &'a DdmrParams,
    options: &'a ModelOptions,
    law: FrictionLaw,
    table: &[[f64; 3]],
    limits: &'a ProfileLimits,
) -> Vec<Point<'a>> {
    // A robot whose casters carry (next to) nothing at rest balances on its wheels by design.
    let caster_static_n = super::normal_loads(params, 0.0, 0.0, 0.0, 0.0).normal_n[2];
    let caster_floor_n = if caster_static_n > 1e-6 * params.mass_kg * params.gravity_mps2 {
        (1.0 - limits.eta_max).max(0.0) * caster_static_n
    } else {
        0.0
    };
    table
        .iter()
        .map(|&[_, k, dk]| Point {
            kappa_1pm: k,
            dkappa_1pm2: dk,
            params,
            options,
            law,
            limits,
            caster_floor_n,
        })
        .collect()
}

/// Whether a motion along the geometry `table`, with speed and acceleration `state(s)` (m/s,
/// m/s²) at each grid point's arc length, keeps every limit of the friction-limited profile
/// (the same test, point by point): how a constant-cruise profile is held to the same rules.
pub fn keeps_limits(
    params: &DdmrParams,
    options: &ModelOptions,
    law: FrictionLaw,
    table: &[[f64; 3]],
    limits: &ProfileLimits,
    state: impl Fn(f64) -> (f64, f64),
) -> bool {
    grid_points(params, options, law, table, limits)
        .iter()
        .zip(table)
        .all(|(p, row)| {
            let (v, a) = state(row[0]);
            p.violated(v * v, a).is_none()
        })
}

/// The friction-limited profile over the geometry `table` ((s, κ, dκ/ds) on a uniform grid, as
/// [`super::geometry_table`] gives): one point per grid point, at rest at both ends. Fails
/// (with the arc length) where the robot cannot move at all within the limits.
pub fn friction_limited_profile(
    params: &DdmrParams,
    options: &ModelOptions,
    law: FrictionLaw,
    table: &[[f64; 3]],
    limits: &ProfileLimits,
) -> Result<Vec<ProfilePoint>, f64> {
    let n = table.len();
    let points = grid_points(params, options, law, table, limits);
    let x_max: Vec<f64> = points.iter().map(Point::x_max).collect();
    for (i, x) in x_max.iter().enumerate() {
        if x.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) && i > 0 && i + 1 < n {
            return Err(table[i][0]);
        }
    }
    // Backward: the controllable set K_i (largest x from which the robot can still stop).
    let mut k = vec![0.0; n];
    for i in (0..n.saturating_sub(1)).rev() {
        let ds = table[i + 1][0] - table[i][0];
        let stops = |x: f64| x + 2.0 * ds * points[i].u_bound(x, -1.0) <= k[i + 1];
        k[i] = furthest(if i == 0 { 0.0 } else { x_max[i] }, stops);
    }
    // Forward: the largest reachable x inside the controllable sets.
    let mut x = vec![0.0; n];
    for i in 0..n.saturating_sub(1) {
        let ds = table[i + 1][0] - table[i][0];
        let u_max = points[i].u_bound(x[i], 1.0);
        x[i + 1] = (x[i] + 2.0 * ds * u_max).min(k[i + 1]);
    }
    Ok((0..n)
        .map(|i| {
            let a = if i + 1 < n {
                (x[i + 1] - x[i]) / (2.0 * (table[i + 1][0] - table[i][0]))
            } else {
                0.0
            };
            let v = x[i].sqrt();
            ProfilePoint {
                s_m: table[i][0],
                v_mps: v,
                a_mps2: a,
                omega_radps: limits.omega_factor * v * table[i][1],
                eta: points[i].eta(x[i], a),
                binds: points[i].active(x[i], a),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::normal_loads;

    fn params() -> DdmrParams {
        crate::model::load_robot(
            std::path::Path::new("urdf/ddmr.urdf"),
            &crate::model::JointNames::default(),
        )
        .unwrap()
        .params()
    }

    fn limits() -> ProfileLimits {
        ProfileLimits {
            eta_max: 0.9,
            speed_cap_mps: 50.0,
            yaw_rate_cap_radps: f64::INFINITY,
            accel_mps2: 100.0,
            motors: [None, None],
            omega_factor: 1.0,
        }
    }

    #[test]
    fn on_a_circle_the_cruise_speed_is_where_the_lateral_force_reaches_the_bound() {
        // A 1 m-radius circle of 10 m: in the middle the profile cruises at the speed where
        // η = 0.9 on the inner wheel. The bundled robot with its CoM moved over the axle
        // midpoint and no products of inertia, so that the closed form below is exact.
        let mut p = params();
        p.com_m = [0.0, 0.0, p.com_m[2]];
        p.product_xz_yz_kgm2 = [0.0, 0.0];
        let opts = ModelOptions::default();
        let mu = 0.355;
        let table: Vec<[f64; 3]> = (0..=2000).map(|i| [i as f64 * 0.005, 1.0, 0.0]).collect();
        let prof =
            friction_limited_profile(&p, &opts, FrictionLaw::from(mu), &table, &limits()).unwrap();
        let mid = prof[1000];
        let eta = mid.eta[0].max(mid.eta[1]);
        assert!((eta - 0.9).abs() < 2e-3, "η in the middle {eta}");
        assert_eq!(mid.binds, Binding::Friction);
        assert!(prof[0].v_mps == 0.0 && prof[2000].v_mps == 0.0);
        for q in &prof {
            let e = q.eta[0].max(q.eta[1]);
            assert!(e <= 0.9 + 1e-6, "η {e} at s = {}", q.s_m);
        }
        // Closed form (the default equal lateral split, no longitudinal force at cruise): each wheel carries m a_y / 2 with a_y = V² / R; the inner (left)
        // wheel's load drops by a_y (m h + 2 Iw / r) / (2 l) (load transfer and the wheels'
        // gyroscopic moment), so η_left = 0.9 at
        // V² / R = 0.9 μ N1₀ / (m / 2 + 0.9 μ (m h + 2 Iw / r) / (2 l)).
        let n10 = normal_loads(&p, 0.0, 0.0, 0.0, 0.0).normal_n[0];
        let (m, h, l) = (p.mass_kg, p.com_height_m, p.half_track_m);
        let gyro = 2.0 * p.wheel_axial_inertia_kgm2 / p.wheel_radius_m;
        let v = (0.9 * mu * n10 / (0.5 * m + 0.9 * mu * (m * h + gyro) / (2.0 * l))).sqrt();
        assert!(
            (mid.v_mps - v).abs() < 1e-3 * v,
            "{} m/s vs closed form {v} m/s",
            mid.v_mps
        );
    }

    /// The bundled robot with its CoM moved to 1 cm from the axle towards its caster (a
    /// TurtleBot3 Burger's is 4 mm, its caster carrying 5 % of the weight) on a 10 m straight,
    /// with friction and the acceleration bound out of the way: the acceleration that moves the
    /// load off the caster is bounded exactly where the casters keep (1 − η_max) of their
    /// static load (closed form from the moment balance: `normal_loads` with the wheels' spin),
    /// and the profile says the tip limit holds it there.
    #[test]
    fn the_caster_load_bounds_the_acceleration_that_would_pitch_the_robot_onto_its_wheels() {
        let mut p = params();
        let d0 = p.com_m[0];
        p.com_m = [0.01 * d0.signum(), 0.0, p.com_m[2]];
        p.product_xz_yz_kgm2 = [0.0, 0.0];
        let mut l = limits();
        l.speed_cap_mps = 1.0;
        let table: Vec<[f64; 3]> = (0..=2000).map(|i| [i as f64 * 0.005, 0.0, 0.0]).collect();
        let prof = friction_limited_profile(
            &p,
            &ModelOptions::default(),
            FrictionLaw::from(5.0),
            &table,
            &l,
        )
        .unwrap();
        let caster_at = |a: f64| {
            let spin = 2.0 * p.wheel_axial_inertia_kgm2 * a / p.wheel_radius_m;
            normal_loads(&p, a, 0.0, 0.0, spin).normal_n[2]
        };
        let floor = 0.1 * caster_at(0.0);
        assert!(floor > 0.0);
        // The direction of acceleration that unloads the caster, and its limit.
        let sign = if caster_at(1.0) < caster_at(0.0) {
            1.0
        } else {
            -1.0
        };
        let (mut inside, mut outside) = (0.0, 100.0 * sign);
        for _ in 0..80 {
            let mid = 0.5 * (inside + outside);
            if caster_at(mid) < floor {
                outside = mid;
            } else {
                inside = mid;
            }
        }
        let hardest = prof
            .iter()
            .map(|q| q.a_mps2 * sign)
            .fold(f64::NEG_INFINITY, f64::max)
            * sign;
        assert!(
            (hardest / inside - 1.0).abs() < 0.01,
            "hardest {hardest} m/s², tip limit {inside} m/s²"
        );
        assert!(prof.iter().any(|q| q.binds == Binding::Tip));
        for q in &prof {
            assert!(
                caster_at(q.a_mps2) >= floor * (1.0 - 1e-6),
                "caster below its floor at s = {}",
                q.s_m
            );
        }
    }

    #[test]
    fn a_wheel_speed_limit_caps_the_straight() {
        let p = params();
        let mut l = limits();
        l.motors = [Motor::from_urdf_limits(None, Some(5.0)); 2];
        let table: Vec<[f64; 3]> = (0..=2000).map(|i| [i as f64 * 0.005, 0.0, 0.0]).collect();
        let prof = friction_limited_profile(
            &p,
            &ModelOptions::default(),
            FrictionLaw::from(0.355),
            &table,
            &l,
        )
        .unwrap();
        let v_cap = 5.0 * p.wheel_radius_m;
        let mid = prof[1000];
        assert!(
            (mid.v_mps - v_cap).abs() < 1e-6 * v_cap,
            "{} vs {v_cap}",
            mid.v_mps
        );
        assert_eq!(mid.binds, Binding::WheelSpeed);
        // On the straight the start is held by friction (traction) or the accel bound.
        assert!(matches!(prof[1].binds, Binding::Friction | Binding::Accel));
    }
}
