//! `cosim profile`: the friction-limited speed profile, its limits, and the engine's check.

use crate::common::{cosim, gallery, root, s, scratch, stderr, stdout, write};

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The paper path's fastest profile: at 1× engine and model hold; at 1.15× both slip, but the
/// model's first slip (a slide it predicts on the right wheel from s = 0.44 m, where it gives the
/// left wheel, spinning, no lateral room) comes 0.8 m before the engine's (whose spinning wheel
/// keeps 1.6–2 N across, and whose right wheel stays at its limit below the slip threshold):
/// NOT CONFIRMED, exit 1, the line naming the first onsets and the windows.
#[test]
fn the_paper_paths_fastest_profile_holds_in_the_engine_and_slips_above_it_where_friction_binds() {
    let out = scratch("profile_paper").join("out");
    let o = cosim(
        &["profile", "scenarios/paper_fastest.toml", "--out", s(&out)],
        &root(),
    );
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("NOT CONFIRMED: at 1.15x both slip, but their first onsets lie")
            && stdout(&o).contains("windows 0.25 m and 0.2 s"),
        "{}",
        stdout(&o)
    );
    let j = json(&out.join("profile.json"));
    let checks = j["engine_checks"].as_array().unwrap();
    assert_eq!(checks[0]["scale"], 1.0);
    assert_eq!(checks[0]["engine_slips"], false, "{j}");
    assert!(checks[1]["scale"].as_f64().unwrap() > 1.0);
    assert_eq!(checks[1]["engine_slips"], true, "{j}");
    // Agreement at 1x; at 1.15x both slip and the first onsets are compared, s and t.
    assert!(checks[0]["disagreement"].is_null(), "{j}");
    // η ≤ bound + 0.001 on the sampled reference at 1×.
    assert!(
        checks[0]["model_max_eta"].as_f64().unwrap() <= 0.9 + 1e-3,
        "{j}"
    );
    assert_eq!(checks[1]["model_slips"], true, "{j}");
    assert!(
        checks[1]["onset_difference_m"].as_f64().unwrap() > 0.25
            && checks[1]["onset_difference_s"].as_f64().unwrap() > 0.2,
        "{j}"
    );
    assert!(checks[1]["disagreement"].is_string(), "{j}");
    // Faster than the fastest constant cruise within the same limits (like for like).
    assert!(
        j["time_saved_vs_margin_cruise_s"].as_f64().unwrap() > 0.0,
        "{j}"
    );
    // The profile keeps η ≤ 1 − margin at its grid points, from rest to rest.
    let csv = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for r in &rows {
        let eta = r[5].parse::<f64>().unwrap().max(r[6].parse().unwrap());
        assert!(eta <= 0.9 + 1e-6, "η {eta} at s = {}", r[0]);
    }
    assert_eq!(rows[0][2], "0");
    assert_eq!(rows.last().unwrap()[2], "0");
    assert!(rows.iter().any(|r| r[7] == "friction"));
    // The timed plan it writes, as CSV and as a bag, is a plan cosim reads back, with the
    // profile's duration. (It is not asserted to hold again: refitted, a plan that rides the
    // friction bound loses its margin to the fit's curvature error; see docs/physics.md.)
    let duration = j["duration_s"].as_f64().unwrap();
    let dir = out.parent().unwrap();
    for (name, plan, topic) in [
        ("from_csv", out.join("plan.csv"), ""),
        ("from_bag", out.join("plan.mcap"), "\ntopic = \"/plan\""),
        (
            "from_cmd_vel",
            out.join("plan.mcap"),
            "\ntopic = \"/cmd_vel\"",
        ),
    ] {
        let sc = crate::plans::paper_with(dir, name, &format!("file = \"{}\"{topic}", s(&plan)));
        let o = cosim(&["path", s(&sc), "--out", s(&dir.join(name))], &root());
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let said = stdout(&o);
        let (_, secs) = crate::plans::path_length_and_duration(&said);
        assert!(
            (secs - duration).abs() <= 0.005 * duration,
            "{name}: {secs} s against the profile's {duration} s"
        );
    }
}

#[test]
fn a_wheel_speed_limit_in_the_urdf_caps_the_profile() {
    // `<limit effort="10" velocity="5">` on both wheel joints: every wheel's speed
    // (V ± l Ω) / r stays at or below 5 rad/s, and the limit binds somewhere.
    let dir = scratch("profile_limits");
    let urdf = std::fs::read_to_string(root().join("urdf/ddmr.urdf")).unwrap();
    let limited = urdf.replace(
        "<axis xyz=\"0 1 0\"/>\n  </joint>",
        "<axis xyz=\"0 1 0\"/>\n    <limit effort=\"10\" velocity=\"5\"/>\n  </joint>",
    );
    assert_eq!(
        limited.matches("velocity=\"5\"").count(),
        2,
        "both wheel joints limited"
    );
    let urdf_path = write(&dir, "limited.urdf", &limited);
    let text = std::fs::read_to_string(root().join("scenarios/paper_fastest.toml")).unwrap();
    let sc_text = text
        .replace("\"../urdf/ddmr.urdf\"", &format!("\"{}\"", s(&urdf_path)))
        .replace("\"../", &format!("\"{}/", root().display()));
    assert!(sc_text.contains("limited.urdf"));
    let sc = write(&dir, "limited.toml", &sc_text);
    let out = dir.join("out");
    let o = cosim(&["profile", s(&sc), "--out", s(&out)], &root());
    assert!(o.status.code() != Some(2), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(7).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(
        csv.contains(",wheel_speed\n"),
        "the wheel speed limit binds somewhere"
    );
    let o = cosim(&["inspect", s(&urdf_path)], &root());
    let radius: f64 = stdout(&o)
        .lines()
        .find(|l| l.trim_start().starts_with("wheel radius r"))
        .and_then(|l| l.split_whitespace().nth(3))
        .and_then(|x| x.parse().ok())
        .expect("inspect prints the wheel radius");
    let half_track = 0.15;
    for r in &rows {
        let (v, w) = (r[2], r[4]);
        let wheel = (v.abs() + half_track * w.abs()) / radius;
        assert!(
            wheel <= 5.0 * (1.0 + 1e-6),
            "wheel speed {wheel} rad/s at s = {}",
            r[0]
        );
    }
}

/// Issue 32: a check that tips is that check's result, and the other is kept. A TurtleBot
/// 4-like robot's friction-limited profile (its casters kept loaded) holds at 1×; at 1.15× its
/// ramps (1.32 times the acceleration) lift the front caster and the engine's robot pitches
/// onto its wheels: `tips`, with where, and the command still answers (exit 0: friction never
/// binds on this straight, so there is nothing for the engine to confirm).
#[test]
fn a_profile_check_that_tips_is_its_result_and_the_other_is_kept() {
    let dir = scratch("profile_tips");
    let f = write(
        &dir,
        "tb4.toml",
        &format!(
            "name = \"tb4\"\n[robot]\nurdf = \"{}\"\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [2.0, 0.0]]\ncruise_speed_mps = 0.5\naccel_limit_mps2 = 1.0\n[engine]\ndrive = \"feedforward_pi\"\n",
            s(&gallery("turtlebot4_like.urdf"))
        ),
    );
    let o = cosim(&["profile", s(&f), "--out", s(&dir.join("out"))], &dir);
    let text = format!("{}{}", stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(
        text.contains("engine at 1.00x: holds; model holds") && text.contains("path HOLDS"),
        "{text}"
    );
    assert!(
        text.contains("engine at 1.15x: tips (the engine's robot lifts the casters at t = ")
            && text.contains("model tips")
            && text.contains("path TIPS"),
        "{text}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/profile.json")).unwrap())
            .unwrap();
    assert_eq!(json["engine_checks"][1]["outcome"], "TIPS", "{json}");
}

/// Issue 34: `profile` on a short path (a 1.05 m straight at 0.5 m/s, whose length is not a
/// whole number of grid cells) answers, with `--package-path` as `run` takes it, and its
/// constant cruise within the same limits never beats the profile.
#[test]
fn a_short_straight_has_a_profile_and_profile_takes_package_paths() {
    let dir = scratch("profile_short");
    let f = write(
        &dir,
        "short.toml",
        &format!(
            "name = \"short\"\n[robot]\nurdf = \"{}\"\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.35, 0.0], [0.7, 0.0], [1.05, 0.0]]\ncruise_speed_mps = 0.5\naccel_limit_mps2 = 0.5\n",
            s(&root().join("urdf/ddmr.urdf"))
        ),
    );
    let o = cosim(
        &[
            "profile",
            s(&f),
            "--out",
            s(&dir.join("out")),
            "--package-path",
            s(&dir),
        ],
        &dir,
    );
    let text = format!("{}{}", stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(!text.contains("stops at"), "{text}");
    let j = json(&dir.join("out/profile.json"));
    // 2 √(L / a) from rest to rest on a triangle: the accel bound binds the whole way.
    let closed = 2.0 * (1.05f64 / 0.5).sqrt();
    let t = j["duration_s"].as_f64().unwrap();
    assert!((t - closed).abs() < 1e-3 * closed, "{t} s vs {closed} s");
    for sc in ["paper", "s_bend_slip"] {
        let out = dir.join(sc);
        let o = cosim(
            &["profile", &format!("scenarios/{sc}.toml"), "--out", s(&out)],
            &root(),
        );
        assert_eq!(o.status.code(), Some(0), "{sc}: {}", stdout(&o));
        let j = json(&out.join("profile.json"));
        assert!(
            j["time_saved_vs_margin_cruise_s"].as_f64().unwrap() >= 0.0,
            "{sc}: {j}"
        );
        assert!(stdout(&o).contains("CONFIRMED: the engine does what the model predicts"));
        // η ≤ bound + 0.001 on the sampled reference at 1× (every 1 ms of the run), not only
        // at the profile's grid points.
        let sampled = j["engine_checks"][0]["model_max_eta"].as_f64().unwrap();
        assert!(sampled <= 0.9 + 1e-3, "{sc}: sampled max η {sampled}");
    }
}
