//! Property tests: random valid inputs keep the invariants; malformed inputs never panic.

use std::path::Path;

use cosim::dynamics::{ModelOptions, SlipRule, predict};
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
        let pred = predict(&params, &ModelOptions::default(), mu, &reference.samples, SlipRule::AT_THE_LIMIT);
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

/// A TOML float for any f64 (TOML spells the non-finite ones `nan`, `inf`, `-inf`).
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:e}")
    }
}

/// `text` with `from` replaced by `to`, asserting that `from` is there: a template that stopped
/// matching must fail the property test, not leave the scenario unchanged and pass.
#[track_caller]
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "{from:?} is not in the scenario:\n{text}"
    );
    text.replace(from, to)
}

/// One scenario value set to `v`: (section line placement, TOML text).
fn mutated(field: usize, v: f64) -> String {
    let x = toml_float(v);
    let pts = "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]";
    match field {
        0 => replaced(
            &tiny_scenario("p", "", ""),
            "cruise_speed_mps = 0.3",
            &format!("cruise_speed_mps = {x}"),
        ),
        1 => replaced(
            &tiny_scenario("p", "", ""),
            "accel_limit_mps2 = 0.5",
            &format!("accel_limit_mps2 = {x}"),
        ),
        2 => tiny_scenario("p", &format!("jerk_limit_mps3 = {x}"), ""),
        3 => tiny_scenario("p", &format!("dt_s = {x}"), ""),
        4 => replaced(
            &tiny_scenario("p", "", ""),
            "mu = 0.355",
            &format!("mu = {x}"),
        ),
        5 => tiny_scenario("p", "", &format!("[payload]\nmass_kg = {x}\n")),
        6 => tiny_scenario(
            "p",
            "",
            &format!("[payload]\nmass_kg = 1.0\nposition_m = [0.05, 0.0, {x}]\n"),
        ),
        7 => tiny_scenario("p", "", &format!("[engine]\nsettle_s = {x}\n")),
        8 => tiny_scenario("p", "", &format!("[engine]\ncontact_frequency_hz = {x}\n")),
        9 => tiny_scenario("p", "", &format!("[engine]\nmax_airborne_s = {x}\n")),
        10 => tiny_scenario("p", "", &format!("[slip]\nspeed_floor_mps = {x}\n")),
        11 => replaced(
            &tiny_scenario("p", "", ""),
            "mu = 0.355",
            &format!("mu = 0.355\nengine_mu = {x}"),
        ),
        12 => replaced(
            &tiny_scenario("p", "", ""),
            pts,
            &format!("points_m = [[0.0, 0.0], [{x}, 0.0], [0.4, 0.0], [0.6, 0.0]]"),
        ),
        13 => replaced(
            &tiny_scenario("p", "", ""),
            pts,
            &format!("points_m = [[0.0, 0.0], [0.2, {x}], [0.4, 0.0], [0.6, 0.0]]"),
        ),
        _ => tiny_scenario(
            "p",
            "",
            &format!("[tolerances]\nmax_final_position_error_m = {x}\n"),
        ),
    }
}

#[test]
fn every_mutation_sets_its_value_in_the_scenario() {
    let base = tiny_scenario("p", "", "");
    for field in 0..15 {
        let text = mutated(field, 12345.0);
        assert!(
            text != base && text.contains("1.2345e4"),
            "field {field}:\n{text}"
        );
    }
}

fn any_value() -> impl proptest::strategy::Strategy<Value = f64> {
    use proptest::prelude::*;
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-1.0),
        Just(1e-300),
        Just(1e300),
        Just(-1e300),
        (-12i32..12, 1.0f64..10.0).prop_map(|(e, m)| m * 10f64.powi(e)),
        -2.0f64..2.0,
    ]
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 16, ..Default::default() })]

    /// No scenario value, finite or not, makes the binary panic, or exit 0/1 with a non-finite
    /// number in `summary.json` (JSON writes it as null) or `timeseries.csv`.
    #[test]
    fn no_value_panics_or_passes_a_non_finite_result(field in 0usize..15, v in any_value()) {
        let dir = scratch(&format!("hostile_prop_{}", std::process::id()));
        let f = write(&dir, "p.toml", &mutated(field, v));
        let out = dir.join("o");
        let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
        let err = stderr(&o);
        proptest::prop_assert!(!err.contains("panicked"), "field {} = {}: {}", field, v, err);
        let code = o.status.code();
        proptest::prop_assert!(matches!(code, Some(0..=2)), "field {} = {}: exit {:?}: {}", field, v, code, err);
        if code != Some(2) {
            let json: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
            // No critical μ is the documented answer where the model's demand lifts a wheel
            // (no μ holds such a path; `verdicts::demand_beyond_the_floor_…`).
            let lifted = json.pointer("/path/wheel_lifts_at").is_some_and(|x| !x.is_null());
            let mut keys = vec!["/analytic/max_eta", "/analytic/peak_tau_nm/0", "/analytic/peak_tau_nm/1",
                        "/comparison/final_position_error_m",
                        "/comparison/max_path_divergence_m", "/trajectory/duration_s"];
            if !lifted {
                keys.push("/critical/mu");
            } else {
                proptest::prop_assert!(json.pointer("/critical/mu").is_some_and(|x| x.is_null() || x.as_f64().is_some_and(f64::is_finite)),
                    "field {} = {}: /critical/mu is {:?}", field, v, json.pointer("/critical/mu"));
            }
            for key in keys {
                proptest::prop_assert!(json.pointer(key).is_some_and(|x| x.as_f64().is_some_and(f64::is_finite)),
                    "field {} = {}: {} is {:?}", field, v, key, json.pointer(key));
            }
            let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
            proptest::prop_assert!(!csv.contains("inf") && !csv.contains("NaN"), "field {} = {}: non-finite in timeseries.csv", field, v);
        }
    }
}
