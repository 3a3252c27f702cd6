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
//! model itself ([`super::solve_sample`]). A backward pass from rest at the end gives the largest x at
//! each point from which the robot can still stop within the limits (the controllable set); a
//! forward pass from rest at the start takes the largest reachable x inside it. The speed at a
//! point is at most the largest x at which some control is admissible there (TOPP-RA's rule:
//! where dκ/ds ≠ 0, a non-zero V̇ offsets part of the Ω̇ term). The grid carries a pair of
//! points 1 µm either side of each knot of the spline, where dκ/ds jumps, so that both
//! one-sided values are held.

use serde::Serialize;

use super::inverse::Solver;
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
    /// The model, its support split made once for all the grid points.
    solver: Solver<'a>,
    limits: &'a ProfileLimits,
    /// The least load the casters together may carry, N: (1 − η_max) of their static load
    /// (0 for a robot whose casters carry none at rest).
    caster_floor_n: f64,
    /// The last admissible control the golden-section search found here (the next state
    /// asked is usually near the last: tried first).
    last_u: std::cell::Cell<Option<f64>>,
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
        self.solver.solve(&self.sample(x, u)).eta
    }

    /// The problem halfway to the next grid point `next` (κ and dκ/ds interpolated).
    fn halfway_to(&self, next: &Self) -> Self {
        Point {
            kappa_1pm: 0.5 * (self.kappa_1pm + next.kappa_1pm),
            dkappa_1pm2: 0.5 * (self.dkappa_1pm2 + next.dkappa_1pm2),
            last_u: std::cell::Cell::new(None),
            ..*self
        }
    }

    /// The first limit that state x with control u breaks, if any.
    fn violated(&self, x: f64, u: f64) -> Option<Binding> {
        self.violated_within(x, u, 0.0)
    }

    /// [`Self::violated`] with η allowed `eta_slack` above its bound (the segment-end check).
    fn violated_within(&self, x: f64, u: f64, eta_slack: f64) -> Option<Binding> {
        self.judged(x, u, eta_slack).1
    }

    /// max η / η_max with state x and control u (∞ where the caps or the acceleration bound
    /// are broken), and the first limit broken (η allowed `eta_slack` above its bound): one
    /// solve of the model.
    fn judged(&self, x: f64, u: f64, eta_slack: f64) -> (f64, Option<Binding>) {
        let l = self.limits;
        if x.sqrt() > l.speed_cap_mps
            || (l.omega_factor * x.sqrt() * self.kappa_1pm).abs() > l.yaw_rate_cap_radps
        {
            return (f64::INFINITY, Some(Binding::SpeedCap));
        }
        if u.abs() > l.accel_mps2 {
            return (f64::INFINITY, Some(Binding::Accel));
        }
        let d = self.solver.solve(&self.sample(x, u));
        let use_ = d.eta[0].max(d.eta[1]) / l.eta_max;
        (use_, self.broken(&d, eta_slack))
    }

    /// The first limit the model's answer `d` breaks (η allowed `eta_slack` above its bound).
    fn broken(&self, d: &crate::dynamics::DynSample, eta_slack: f64) -> Option<Binding> {
        let l = self.limits;
        let bound = l.eta_max + eta_slack;
        if !(d.eta[0] <= bound && d.eta[1] <= bound) {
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

    /// An admissible control at state x, if one exists: u = 0 when it is, else the best of a
    /// golden-section search for the control that least uses friction (η is quasi-convex in u
    /// at fixed x), returned as soon as one of its trials is admissible.
    fn admissible_u(&self, x: f64) -> Option<f64> {
        if self.violated(x, 0.0).is_none() {
            return Some(0.0);
        }
        if let Some(u) = self.last_u.get()
            && self.violated(x, u).is_none()
        {
            return Some(u);
        }
        let found = self.golden_admissible_u(x);
        if found.is_some() {
            self.last_u.set(found);
        }
        found
    }

    /// The golden-section search of [`Self::admissible_u`].
    fn golden_admissible_u(&self, x: f64) -> Option<f64> {
        let inv_phi = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (-self.limits.accel_mps2, self.limits.accel_mps2);
        let mut c = b - inv_phi * (b - a);
        let mut d = a + inv_phi * (b - a);
        let (fc, ok_c) = self.judged(x, c, 0.0);
        let (fd, ok_d) = self.judged(x, d, 0.0);
        if ok_c.is_none() {
            return Some(c);
        }
        if ok_d.is_none() {
            return Some(d);
        }
        let (mut fc, mut fd) = (fc, fd);
        // Each step replaces one trial: its one solve also says whether it is admissible.
        for _ in 0..GOLDEN_STEPS {
            if fc < fd {
                (b, d, fd) = (d, c, fc);
                c = b - inv_phi * (b - a);
                let (f, ok) = self.judged(x, c, 0.0);
                if ok.is_none() {
                    return Some(c);
                }
                fc = f;
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + inv_phi * (b - a);
                let (f, ok) = self.judged(x, d, 0.0);
                if ok.is_none() {
                    return Some(d);
                }
                fd = f;
            }
        }
        None
    }

    /// The largest x at which some control is admissible (TOPP-RA's rule for the speed cap:
    /// where dκ/ds ≠ 0 a non-zero V̇ can offset part of the Ω̇ term, so the cap is not the
    /// zero-acceleration one).
    fn x_max(&self) -> f64 {
        let x0 = furthest(self.limits.speed_cap_mps.powi(2), |x| {
            self.violated(x, 0.0).is_none()
        });
        let top = self.limits.speed_cap_mps.powi(2);
        if x0.is_nan() || x0 <= 0.0 || x0 >= top || self.admissible_u(x0 * (1.0 + 1e-6)).is_none() {
            return x0;
        }
        // A non-zero V̇ buys a few per cent at most: the search looks up to 20 % above x0.
        let (mut a, mut b) = (x0, top.min(1.2 * x0));
        if self.admissible_u(b).is_some() {
            return b;
        }
        for _ in 0..BISECTIONS {
            let m = 0.5 * (a + b);
            if self.admissible_u(m).is_some() {
                a = m;
            } else {
                b = m;
            }
        }
        a
    }

    /// The admissible control at state x furthest in the direction `sign` (+1: the largest u,
    /// −1: the smallest), from an admissible one (`None`: none is admissible at x).
    fn u_bound(&self, x: f64, sign: f64) -> Option<f64> {
        let start = self.admissible_u(x)?;
        Some(furthest_from(start, sign * self.limits.accel_mps2, |u| {
            self.violated(x, u).is_none()
        }))
    }
}

/// Golden-section steps of the search for an admissible control (0.618³⁰ ≈ 5e-7 of the bound).
const GOLDEN_STEPS: usize = 30;

/// How far above its bound η may be at a segment's end, with the segment's control (the grid
/// point ahead holds the bound exactly with its own control): the profile's stated tolerance
/// between grid points.
pub const SEGMENT_END_SLACK: f64 = 5e-4;

/// The value furthest from 0 towards `end` for which `ok` holds, `ok(0)` assumed.
fn furthest(end: f64, ok: impl Fn(f64) -> bool) -> f64 {
    furthest_from(0.0, end, ok)
}

/// The value furthest from `start` towards `end` for which `ok` holds, `ok(start)` assumed:
/// `end` itself when it holds, else by [`BISECTIONS`] halvings of [`start`, `end`].
fn furthest_from(start: f64, end: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(end) {
        return end;
    }
    let (mut a, mut b) = (start, end);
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
    let solver = Solver::new(params, options, law);
    table
        .iter()
        .map(|&[_, k, dk]| Point {
            kappa_1pm: k,
            dkappa_1pm2: dk,
            solver,
            limits,
            caster_floor_n,
            last_u: std::cell::Cell::new(None),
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
    // Each segment's control also holds halfway and at its end, with the state it reaches
    // there (x linear in s, u constant over the segment; the geometry halfway interpolated):
    // the motion between grid points keeps the bound where a control jumps.
    let ends_ok = |i: usize, x_end: f64, u: f64| {
        let ds = table[i + 1][0] - table[i][0];
        points[i + 1]
            .violated_within(x_end, u, SEGMENT_END_SLACK)
            .is_none()
            && points[i]
                .halfway_to(&points[i + 1])
                .violated_within((x_end - ds * u).max(0.0), u, SEGMENT_END_SLACK)
                .is_none()
    };
    // Backward: the controllable set K_i (largest x from which the robot can still stop),
    // by the control that lands exactly on K_{i+1}, else the hardest braking.
    let mut k = vec![0.0; n];
    for i in (0..n.saturating_sub(1)).rev() {
        let ds = table[i + 1][0] - table[i][0];
        let stops = |x: f64| {
            let Some(u_min) = points[i].u_bound(x, -1.0) else {
                return false;
            };
            if x + 2.0 * ds * u_min > k[i + 1] {
                return false;
            }
            let onto = if ds > 0.0 {
                (k[i + 1] - x) / (2.0 * ds)
            } else {
                0.0
            };
            let landing = |u: f64| {
                points[i].violated(x, u).is_none()
                    && ends_ok(i, (x + 2.0 * ds * u).min(k[i + 1]), u)
            };
            // The landing controls tried: onto K_{i+1}, the hardest braking, and three between.
            let top = onto.min(points[i].limits.accel_mps2).max(u_min);
            [0.0, 1.0, 0.5, 0.25, 0.75]
                .iter()
                .any(|f| landing(top + f * (u_min - top)))
        };
        k[i] = furthest(if i == 0 { 0.0 } else { x_max[i] }, stops);
    }
    // Forward: the largest reachable x inside the controllable sets, with a control that
    // holds at the segment's end.
    let mut x = vec![0.0; n];
    for i in 0..n.saturating_sub(1) {
        let ds = table[i + 1][0] - table[i][0];
        let u_max = points[i].u_bound(x[i], 1.0).unwrap_or(0.0);
        let mut u = if ds > 0.0 {
            u_max.min((k[i + 1] - x[i]) / (2.0 * ds))
        } else {
            u_max
        };
        if !ends_ok(i, x[i] + 2.0 * ds * u, u)
            && let Some(u_min) = points[i].u_bound(x[i], -1.0)
            && u_min < u
        {
            // The largest control down to the hardest braking that holds at the segment's
            // end: the first of eight steps down that does, refined against the one above.
            let lands = |c: f64| ends_ok(i, (x[i] + 2.0 * ds * c).max(0.0), c);
            let step = (u - u_min) / 8.0;
            if let Some(j) = (1..=8).find(|j| lands(u - *j as f64 * step)) {
                let (mut lo, mut hi) = (u - j as f64 * step, u - (j - 1) as f64 * step);
                for _ in 0..BISECTIONS {
                    let m = 0.5 * (lo + hi);
                    if lands(m) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                u = lo;
            }
        }
        x[i + 1] = (x[i] + 2.0 * ds * u).max(0.0).min(k[i + 1]);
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

    /// Duration of a profile from rest to rest, s (x linear in s over each segment).
    fn duration_s(prof: &[ProfilePoint]) -> f64 {
        prof.windows(2)
            .map(|w| {
                let v = w[0].v_mps + w[1].v_mps;
                if v > 0.0 {
                    2.0 * (w[1].s_m - w[0].s_m) / v
                } else {
                    0.0
                }
            })
            .sum()
    }

    /// Issue 34: on a straight with the acceleration bound binding (friction out of the way),
    /// the time-optimal profile is the trapezoid: L / V + V / a.
    #[test]
    fn on_a_straight_the_profile_is_the_trapezoid() {
        let p = params();
        let mut l = limits();
        (l.speed_cap_mps, l.accel_mps2) = (1.0, 0.5);
        let table: Vec<[f64; 3]> = (0..=2000).map(|i| [i as f64 * 0.005, 0.0, 0.0]).collect();
        let prof =
            friction_limited_profile(&p, &ModelOptions::default(), 5.0.into(), &table, &l).unwrap();
        let t = duration_s(&prof);
        let optimum = 10.0 / 1.0 + 1.0 / 0.5;
        assert!((t / optimum - 1.0).abs() < 1e-3, "{t} s vs {optimum} s");
    }

    /// Issue 34: a straight into a circle and out along a straight (a 5 m straight, 3 m of a
    /// 1 m-radius circle, 5 m straight), the bundled robot centred: the time-optimal profile
    /// accelerates at the bound, brakes at it to reach the circle at its cruise cap V_c (the
    /// braking point s_b = (V_c² + 2 a L₁) / (4 a)), cruises the circle at V_c, then accelerates
    /// and brakes at the bound to rest. Its time in closed form, against the profile's, within
    /// 0.1 %; η within the bound plus the segment-end slack everywhere.
    #[test]
    fn a_straight_into_a_circle_brakes_where_the_closed_form_says() {
        let mut p = params();
        p.com_m = [0.0, 0.0, p.com_m[2]];
        p.product_xz_yz_kgm2 = [0.0, 0.0];
        let mu = 0.355;
        let mut l = limits();
        l.accel_mps2 = 0.5;
        let ds = 0.005;
        let table: Vec<[f64; 3]> = (0..=2600)
            .map(|i| {
                let s = i as f64 * ds;
                [s, if (5.0..8.0).contains(&s) { 1.0 } else { 0.0 }, 0.0]
            })
            .collect();
        let prof = friction_limited_profile(
            &p,
            &ModelOptions::default(),
            FrictionLaw::from(mu),
            &table,
            &l,
        )
        .unwrap();
        // The circle's cruise cap, closed form (as in the circle test above).
        let n10 = normal_loads(&p, 0.0, 0.0, 0.0, 0.0).normal_n[0];
        let (m, h, hl) = (p.mass_kg, p.com_height_m, p.half_track_m);
        let gyro = 2.0 * p.wheel_axial_inertia_kgm2 / p.wheel_radius_m;
        let vc2 = 0.9 * mu * n10 / (0.5 * m + 0.9 * mu * (m * h + gyro) / (2.0 * hl));
        let a: f64 = 0.5;
        // A straight of length L from speed v0 to v1 at ±a with a peak between.
        let leg = |len: f64, v0: f64, v1: f64| {
            let peak = ((2.0 * a * len + v0 * v0 + v1 * v1) / 2.0).sqrt();
            (peak - v0) / a + (peak - v1) / a
        };
        let optimum = leg(5.0, 0.0, vc2.sqrt()) + 3.0 / vc2.sqrt() + leg(5.0, vc2.sqrt(), 0.0);
        let t = duration_s(&prof);
        assert!((t / optimum - 1.0).abs() < 1e-3, "{t} s vs {optimum} s");
        let braking_point = (vc2 + 2.0 * a * 5.0) / (4.0 * a);
        let peak = prof
            .iter()
            .filter(|q| q.s_m < 5.0)
            .max_by(|x, y| x.v_mps.total_cmp(&y.v_mps))
            .unwrap();
        assert!(
            (peak.s_m - braking_point).abs() < 0.02,
            "braking from s = {} m, closed form {braking_point} m",
            peak.s_m
        );
        for q in &prof {
            let e = q.eta[0].max(q.eta[1]);
            assert!(
                e <= 0.9 + SEGMENT_END_SLACK + 1e-9,
                "η {e} at s = {}",
                q.s_m
            );
        }
    }
}
