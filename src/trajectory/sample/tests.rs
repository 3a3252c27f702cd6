//! The sample stream's unit tests.

use super::*;

fn spec(text: &str) -> TrajectorySpec {
    let s = TrajectorySpec::parse(std::path::Path::new("test.toml"), text).unwrap();
    s.validate().unwrap();
    s
}

#[test]
fn a_spin_turns_by_the_sign_of_its_angle() {
    let left = build_reference(&spec("spin_angle_rad = 1.0\ndt_s = 0.01")).unwrap();
    let right = build_reference(&spec("spin_angle_rad = -1.0\ndt_s = 0.01")).unwrap();
    assert_eq!(left.count, right.count);
    assert!(left.count > 10);
    for (l, r) in left.samples.iter().zip(&right.samples) {
        assert_eq!(l.theta_rad, -r.theta_rad);
        assert_eq!(l.omega_radps, -r.omega_radps);
        assert_eq!((l.x_m, l.y_m, l.v_mps), (0.0, 0.0, 0.0));
    }
    assert!(left.samples[10].theta_rad > left.samples[1].theta_rad);
}

#[test]
fn paper_omega_is_twice_v_kappa_with_forward_differences_and_the_last_repeated() {
    let text = "points_m = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0], [3.0, 0.5]]\ndt_s = 0.01";
    let kinematic = build_reference(&spec(text)).unwrap();
    let paper = build_reference(&spec(&format!("{text}\nomega = \"paper\""))).unwrap();
    let (k, p) = (&kinematic.samples, &paper.samples);
    assert_eq!(k.len(), p.len());
    for (a, b) in k.iter().zip(p) {
        assert_eq!(b.omega_radps, 2.0 * a.v_mps * a.kappa_1pm);
        assert_eq!(
            (a.x_m, a.theta_rad, a.v_dot_mps2),
            (b.x_m, b.theta_rad, b.v_dot_mps2)
        );
    }
    let n = p.len();
    for j in 0..n - 1 {
        assert_eq!(
            p[j].omega_dot_radps2,
            (p[j + 1].omega_radps - p[j].omega_radps) / 0.01
        );
    }
    assert_eq!(p[n - 1].omega_dot_radps2, p[n - 2].omega_dot_radps2);
}

#[test]
fn a_long_motion_keeps_every_strideth_sample_and_streams_them_all() {
    // 300 s at 1 ms: 300 001 samples, kept at stride 3.
    let r = build_reference(&spec(
        "points_m = [[0.0, 0.0], [100.0, 0.0], [200.0, 5.0], [300.0, 0.0]]\ncruise_speed_mps = 1.0\naccel_limit_mps2 = 1.0",
    ))
    .unwrap();
    assert!(r.count > crate::series::MAX_KEPT_SAMPLES, "{}", r.count);
    assert_eq!(r.stride, r.count.div_ceil(crate::series::MAX_KEPT_SAMPLES));
    let all: Vec<Sample> = r.stream().collect();
    assert_eq!(all.len(), r.count);
    let kept: Vec<Sample> = all
        .iter()
        .enumerate()
        .filter(|(k, _)| crate::series::kept(*k, r.count, r.stride))
        .map(|(_, s)| *s)
        .collect();
    assert_eq!(kept, r.samples);
}
