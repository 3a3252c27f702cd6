//! Property tests: random valid inputs keep the invariants; malformed inputs never panic.

use std::path::Path;

use cosim::dynamics::{ModelOptions, predict};
use cosim::model::{JointNames, load_robot};
use cosim::scenario::Scenario;
use cosim::trajectory::{NurbsPath, TrajectorySpec, build_reference};
use proptest::prelude::*;

use crate::common::*;

fn waypoints() -> impl Strategy<Value = Vec<[f64; 2]>> {
    // A walk with steps of 0.3..1.5 m, turning at most 100 degrees per step.
    (4usize..9, any::<u64>()).prop_map(|(n, seed)| {
        let mut rng = seed;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts = vec![[0.0, 0.0]];
        let mut heading: f64 = 0.0;
        for _ in 1..n {
            heading += (next() - 0.5) * 1.75;
            let step = 0.3 + 1.2 * next();
            let last = *pts.last().unwrap();
            pts.push([
                last[0] + step * heading.cos(),
                last[1] + step * heading.sin(),
            ]);
        }
        pts
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_paths_keep_the_invariants(pts in waypoints(), degree in 2usize..=3, v in 0.05f64..2.0, a in 0.1f64..3.0, mu in 0.1f64..1.0) {
        let degree = degree.min(pts.len() - 1);
        let text = format!("points_m = {pts:?}\ndegree = {degree}\ncruise_speed_mps = {v}\naccel_limit_mps2 = {a}\ndt_s = 0.005");
        let spec = TrajectorySpec::parse(Path::new("prop.toml"), &text).unwrap();
        spec.validate().unwrap();
        let path = NurbsPath::interpolate(&pts, degree).unwrap();
        let reference = build_reference(&spec).unwrap();
        // Through every waypoint (chord-length parameters).
        let chords: Vec<f64> = pts.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).collect();
        let total: f64 = chords.iter().sum();
        let mut acc = 0.0;
        for (i, p) in pts.iter().enumerate() {
            if i > 0 { acc += chords[i - 1]; }
            let q = path.point_at_parameter(acc / total).position_m;
            prop_assert!((q[0] - p[0]).hypot(q[1] - p[1]) < 1e-8, "waypoint {i} missed");
        }
        let params = load_robot(&urdf(), &JointNames::default()).unwrap().params();
        let pred = predict(&params, &ModelOptions::default(), mu, &reference.samples, 0.0);
        let weight = params.mass_kg * params.gravity_mps2;
        for d in &pred.samples {
            prop_assert!((d.normal_n.iter().sum::<f64>() - weight).abs() < 1e-9 * weight);
            prop_assert!(d.eta.iter().all(|e| *e >= 0.0 && !e.is_nan()));
            prop_assert!(d.tau_nm.iter().all(|t| t.is_finite()));
        }
    }

    #[test]
    fn mangled_scenarios_never_panic(cut in 0usize..2000, junk in "[ -~\n]{0,12}") {
        let good = std::fs::read_to_string(root().join("scenarios/paper.toml")).unwrap().replace("\"../", &format!("\"{}/", root().display()));
        let cut = cut.min(good.len());
        let cut = (0..=cut).rev().find(|c| good.is_char_boundary(*c)).unwrap_or(0);
        let text = format!("{}{}{}", &good[..cut], junk, &good[cut..]);
        let f = scratch(&format!("prop_scenario_{}", std::process::id())).join("scenario.toml");
        std::fs::write(&f, text).unwrap();
        let _ = Scenario::load(&f);
    }

    #[test]
    fn mangled_urdfs_never_panic(cut in 0usize..9000, junk in "[ -~\n]{0,12}") {
        let good = std::fs::read_to_string(urdf()).unwrap();
        let cut = cut.min(good.len());
        let cut = (0..=cut).rev().find(|c| good.is_char_boundary(*c)).unwrap_or(0);
        let text = format!("{}{}{}", &good[..cut], junk, &good[cut..]);
        let dir = scratch(&format!("prop_urdf_{}", std::process::id()));
        let f = dir.join("robot.urdf");
        std::fs::write(&f, text).unwrap();
        let _ = load_robot(&f, &JointNames::default());
    }
}
