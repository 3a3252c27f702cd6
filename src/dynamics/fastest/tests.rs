//! The friction-limited profile's tests: the limits held at every grid point, the closed forms
//! where one exists.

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
