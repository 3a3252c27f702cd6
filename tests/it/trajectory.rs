//! NURBS interpolation, arc-length timing, curvature and marked points, against closed forms.

use std::path::Path;

use cosim::trajectory::{
    NurbsPath, PathFeatureKind, TrajectorySpec, build_reference, find_features,
};

use crate::common::*;

fn spec(text: &str) -> TrajectorySpec {
    let s = TrajectorySpec::parse(Path::new("inline.toml"), text).unwrap();
    s.validate().unwrap();
    s
}

fn chord_params(points: &[[f64; 2]]) -> Vec<f64> {
    let mut u = vec![0.0];
    for w in points.windows(2) {
        u.push(u.last().unwrap() + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
    }
    let total = *u.last().unwrap();
    u.iter().map(|x| x / total).collect()
}

#[test]
fn the_curve_passes_through_every_point() {
    let pts = [
        [0.0, 0.0],
        [1.0, 1.2],
        [2.0, 1.4],
        [3.0, 0.2],
        [4.0, -1.2],
        [5.0, -1.3],
        [6.0, -0.2],
    ];
    for degree in 2..=5 {
        let path = NurbsPath::interpolate(&pts, degree).unwrap();
        for (p, u) in pts.iter().zip(chord_params(&pts)) {
            let q = path.point_at_parameter(u).position_m;
            assert!(
                (q[0] - p[0]).hypot(q[1] - p[1]) <= 1e-9,
                "degree {degree}: point {p:?} missed, curve at {q:?}"
            );
        }
    }
}

#[test]
fn knots_and_control_points_follow_a9_1() {
    // Five evenly spaced collinear points, cubic: chord parameters 0, 1/4, 1/2, 3/4, 1; knot
    // averaging gives one interior knot (1/4 + 1/2 + 3/4)/3 = 1/2. The interpolant of linear data
    // is linear in u, so the control points sit at 4 x the Greville abscissae 0, 1/6, 1/2, 5/6, 1.
    let pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [4.0, 0.0]];
    let path = NurbsPath::interpolate(&pts, 3).unwrap();
    let knots = path.knot_vector();
    let expected = [0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0];
    assert_eq!(knots.len(), expected.len());
    for (k, e) in knots.iter().zip(expected) {
        assert_close(*k, e, 1e-12, "knot");
    }
    let cps = path.control_points_m();
    for (c, e) in cps.iter().zip([0.0, 2.0 / 3.0, 2.0, 10.0 / 3.0, 4.0]) {
        assert_close(c[0], e, 1e-9, "control point x");
        assert_close(c[1], 0.0, 1e-12, "control point y");
    }
    assert_close(path.length_m(), 4.0, 1e-9, "length of a straight path");
}

#[test]
fn circle_points_give_curvature_one_over_r_and_a_line_zero() {
    let r = 2.0;
    let pts: Vec<[f64; 2]> = (0..=48)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 48.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let path = NurbsPath::interpolate(&pts, 3).unwrap();
    let len = path.length_m();
    assert_close(
        len,
        std::f64::consts::PI * r,
        1e-3 * len,
        "half-circle length",
    );
    for k in 1..20 {
        let s = len * (0.15 + 0.7 * k as f64 / 20.0);
        let kappa = path.point_at(s).curvature_1pm;
        assert!(
            (kappa * r - 1.0).abs() <= 1e-3,
            "kappa at s = {s}: {kappa}, expected {}",
            1.0 / r
        );
    }
    let line =
        NurbsPath::interpolate(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.5, 3.5]], 3).unwrap();
    for k in 0..=10 {
        let g = line.point_at(line.length_m() * k as f64 / 10.0);
        assert!(
            g.curvature_1pm.abs() < 1e-9 && g.curvature_rate_1pm2.abs() < 1e-9,
            "line curvature {g:?}"
        );
    }
}

#[test]
fn arc_length_is_exact_and_inverts() {
    let path = NurbsPath::interpolate(
        &[[0.0, 0.0], [1.0, 1.2], [2.0, 1.4], [3.0, 0.2], [4.0, -1.2]],
        3,
    )
    .unwrap();
    // Reference length by a fine composite Simpson rule on |C'(u)|.
    let n = 200_000;
    let f = |u: f64| path.derivatives(u)[1].norm();
    let h = 1.0 / n as f64;
    let mut simpson = f(0.0) + f(1.0);
    for i in 1..n {
        simpson += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    simpson *= h / 3.0;
    assert_close(path.length_m(), simpson, 1e-9, "arc length vs Simpson");
    for k in 0..=50 {
        let s = path.length_m() * k as f64 / 50.0;
        assert_close(path.arc_length_at(path.parameter_at(s)), s, 1e-9, "s(u(s))");
    }
    // The sample stream's warm-started inversion agrees with the table one.
    let (mut u0, mut s0) = (0.0, 0.0);
    for k in 1..=4000 {
        let s = path.length_m() * k as f64 / 4000.0;
        let u = path.parameter_from(s, u0, s0);
        assert_close(u, path.parameter_at(s), 1e-11, "warm-started u(s)");
        (u0, s0) = (u, s);
    }
}

#[test]
fn integrals_of_v_and_omega_give_length_and_heading_change() {
    let reference = build_reference(&spec(
        "points_m = [[0.0, 0.0], [1.0, 1.2], [2.0, 1.4], [3.0, 0.2], [4.0, -1.2], [5.0, -1.3]]\ncruise_speed_mps = 0.4\naccel_limit_mps2 = 0.3\ndt_s = 0.001",
    ))
    .unwrap();
    let dt = reference.dt_s();
    let int_v: f64 = reference
        .samples
        .windows(2)
        .map(|w| 0.5 * (w[0].v_mps + w[1].v_mps) * dt)
        .sum();
    let len = reference.path.as_ref().unwrap().length_m();
    assert_close(int_v, len, 1e-6, "integral of V dt vs path length");
    assert_close(
        reference.heading_drift_rad(),
        0.0,
        1e-6,
        "integral of Omega dt minus heading change",
    );
}

#[test]
fn paper_convention_doubles_omega_and_builds_heading_error() {
    let text = "points_m = [[0.0, 0.0], [1.0, 1.2], [2.0, 1.4], [3.0, 0.2], [4.0, -1.2], [5.0, -1.3]]\nomega = \"paper\"";
    let paper = build_reference(&spec(text)).unwrap();
    let first = paper.samples.first().unwrap().theta_rad;
    let last = paper.samples.last().unwrap().theta_rad;
    // With Omega = 2 V / rho, the integral of Omega is twice the heading change.
    assert_close(
        paper.heading_drift_rad(),
        last - first,
        1e-5,
        "paper heading drift",
    );
}

#[test]
fn speed_profile_starts_and_ends_at_rest_within_the_limit() {
    let reference = build_reference(&spec("points_m = [[0.0, 0.0], [1.0, 0.3], [2.0, 0.0], [3.0, 0.3]]\ncruise_speed_mps = 0.8\naccel_limit_mps2 = 0.4")).unwrap();
    let s = &reference.samples;
    assert_eq!(s.first().unwrap().v_mps, 0.0);
    assert_close(s.last().unwrap().v_mps, 0.0, 1e-12, "final speed");
    for x in s {
        assert!(
            x.v_dot_mps2.abs() <= 0.4 + 1e-12,
            "acceleration {} above the limit",
            x.v_dot_mps2
        );
        assert!(x.v_mps <= 0.8 + 1e-12);
    }
    let fd_max = s
        .windows(2)
        .map(|w| ((w[1].v_mps - w[0].v_mps) / reference.dt_s()).abs())
        .fold(0.0, f64::max);
    assert!(
        fd_max <= 0.4 + 1e-9,
        "finite-difference acceleration {fd_max}"
    );
}

#[test]
fn inflexions_of_an_s_curve_are_where_kappa_vanishes() {
    // Point-symmetric S-curve about (2, 0): one inflexion, at its centre.
    let reference = build_reference(&spec(
        "points_m = [[0.0, -1.0], [1.0, -1.0], [2.0, 0.0], [3.0, 1.0], [4.0, 1.0]]",
    ))
    .unwrap();
    let path = reference.path.as_ref().unwrap();
    let feats = find_features(&reference);
    let infl: Vec<_> = feats
        .iter()
        .filter(|f| f.kind == PathFeatureKind::Inflexion)
        .collect();
    assert_eq!(infl.len(), 1, "features: {feats:?}");
    let f = infl[0];
    assert_close(f.x_m, 2.0, 1e-9, "inflexion x");
    assert_close(f.y_m, 0.0, 1e-9, "inflexion y");
    assert_close(f.s_m, 0.5 * path.length_m(), 1e-9, "inflexion arc length");
    assert!(path.point_at(f.s_m).curvature_1pm.abs() < 1e-9);
    assert!(f.heading_rate_sign_change);
    let extrema = feats
        .iter()
        .filter(|f| f.kind == PathFeatureKind::CurvatureExtremum)
        .count();
    assert_eq!(extrema, 2, "two bends, two curvature maxima: {feats:?}");
}

#[test]
fn jerk_limited_ramps_respect_every_bound() {
    for (v, a, j) in [(0.8, 0.4, 1.0), (0.8, 0.4, 100.0), (2.0, 1.0, 0.5)] {
        let reference = build_reference(&spec(&format!(
            "points_m = [[0.0, 0.0], [1.0, 0.3], [2.0, 0.0], [3.0, 0.3]]\ncruise_speed_mps = {v}\naccel_limit_mps2 = {a}\njerk_limit_mps3 = {j}"
        )))
        .unwrap();
        let s = &reference.samples;
        let dt = reference.dt_s();
        assert_eq!(s[0].v_mps, 0.0);
        assert_close(s.last().unwrap().v_mps, 0.0, 1e-9, "final speed");
        let len = reference.path.as_ref().unwrap().length_m();
        let int_v: f64 = s
            .windows(2)
            .map(|w| 0.5 * (w[0].v_mps + w[1].v_mps) * dt)
            .sum();
        assert_close(int_v, len, 1e-6, "integral of V dt");
        for w in s.windows(2) {
            assert!(w[0].v_mps <= v + 1e-12 && w[0].v_dot_mps2.abs() <= a + 1e-12);
            let jerk = (w[1].v_dot_mps2 - w[0].v_dot_mps2) / dt;
            assert!(
                jerk.abs() <= j * (1.0 + 1e-6) + 1e-9,
                "jerk {jerk} above {j} at t = {}",
                w[0].t_s
            );
            let fd = (w[1].v_mps - w[0].v_mps) / dt;
            let mean = 0.5 * (w[0].v_dot_mps2 + w[1].v_dot_mps2);
            // Exact inside a phase; a phase switch inside the step costs at most j dt / 2.
            assert!(
                (fd - mean).abs() <= 0.5 * j * dt + 1e-9,
                "V dot is not the derivative of V at t = {}: {fd} vs {mean} ({:?} {:?})",
                w[0].t_s,
                w[0],
                w[1]
            );
        }
    }
}
