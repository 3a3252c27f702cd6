//! The MuJoCo backend through the binary: the backend switch (`[engine] backend`), refused
//! naming the file and the field in a build without the `mujoco` feature; in a build with it,
//! the same robot on MuJoCo against the closed form and against rapier.

use crate::common::*;

/// `scenarios/NAME.toml` with its URDF made absolute and `[engine]` lines `engine` added (a
/// scenario without an `[engine]` section gets one), written into `dir`.
fn scenario_with_engine(dir: &std::path::Path, name: &str, engine: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(format!("scenarios/{name}.toml")))
        .unwrap()
        .replace("\"../", &format!("\"{}/", root().to_str().unwrap()));
    let text = if text.contains("\n[engine]\n") {
        text.replace("\n[engine]\n", &format!("\n[engine]\n{engine}\n"))
    } else {
        format!("{text}\n[engine]\n{engine}\n")
    };
    write(dir, &format!("{name}.toml"), &text)
}

#[cfg(not(feature = "mujoco"))]
#[test]
fn a_mujoco_backend_without_the_feature_is_refused_naming_the_file_the_field_and_the_feature() {
    let dir = scratch("mujoco_refused");
    let f = scenario_with_engine(&dir, "straight", "backend = \"mujoco\"");
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &root());
    refused(&o, &[s(&f), "engine.backend", "--features mujoco"]);
    assert!(!dir.join("out").exists(), "nothing is written");
    // An unknown backend is refused by the parser, naming the field too.
    let f = scenario_with_engine(&dir, "straight", "backend = \"bullet\"");
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &root());
    refused(&o, &[s(&f), "backend"]);
}

#[cfg(not(feature = "mujoco"))]
#[test]
fn confirm_without_the_mujoco_feature_is_refused_before_anything_runs() {
    let dir = scratch("mujoco_confirm_refused");
    let out = dir.join("out");
    let o = cosim(
        &[
            "run",
            "--confirm",
            "scenarios/straight.toml",
            "--out",
            s(&out),
        ],
        &root(),
    );
    refused(
        &o,
        &["scenarios/straight.toml", "--confirm", "--features mujoco"],
    );
    assert!(!out.exists(), "nothing is written");
    let o = cosim(
        &[
            "check",
            "--confirm",
            "scenarios/straight.toml",
            "--out",
            s(&out),
        ],
        &root(),
    );
    refused(&o, &["--confirm", "--features mujoco"]);
}

#[cfg(feature = "mujoco")]
mod with_library {
    use super::*;

    fn summary(out: &std::path::Path) -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    }

    fn f(v: &serde_json::Value, ptr: &str) -> f64 {
        v.pointer(ptr)
            .and_then(serde_json::Value::as_f64)
            .unwrap_or_else(|| panic!("{ptr} is not a number in summary.json"))
    }

    /// The engine's three static loads (left, right, casters) against the analytic split, N.
    fn static_loads_within(
        consistency: &serde_json::Value,
        summary: &serde_json::Value,
        tol_n: f64,
    ) {
        for i in 0..3 {
            assert_close(
                f(consistency, &format!("/static_normal_n/{i}")),
                f(&summary["analytic"], &format!("/static_loads_n/{i}")),
                tol_n,
                &format!("static load {i}, N"),
            );
        }
    }

    /// Runs `scenarios/NAME.toml` with `[engine] backend = BACKEND` (plus `extra` lines), and
    /// returns (exit code, stdout, summary).
    fn run(name: &str, backend: &str, extra: &str) -> (Option<i32>, String, serde_json::Value) {
        let dir = scratch(&format!("mujoco_{name}_{backend}"));
        let f = scenario_with_engine(&dir, name, &format!("backend = \"{backend}\"\n{extra}"));
        let out = dir.join("out");
        let o = cosim(&["run", s(&f), "--out", s(&out)], &root());
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{name} on {backend}: {}{}",
            stdout(&o),
            stderr(&o)
        );
        (o.status.code(), stdout(&o), summary(&out))
    }

    #[test]
    fn the_mujoco_robot_weighs_what_the_urdf_says_and_stands_on_the_analytic_static_loads() {
        let (_, _, sum) = run("straight", "mujoco", "");
        let c = &sum["engine"]["consistency"];
        let params = &sum["robot"]["params"];
        // Mass: MuJoCo's bodies carry exactly the URDF's masses (the stand-ins are taken out of
        // the chassis): to rounding.
        assert_close(
            f(c, "/mass_kg"),
            f(params, "/mass_kg"),
            1e-9 * f(params, "/mass_kg"),
            "total mass, kg",
        );
        // Yaw inertia about the axle: the same rigid robot, to rounding of MuJoCo's
        // diagonalisation of each body's inertia.
        assert_close(
            f(c, "/yaw_inertia_about_axle_kgm2"),
            f(params, "/yaw_inertia_about_axle_kgm2"),
            1e-6 * f(params, "/yaw_inertia_about_axle_kgm2"),
            "yaw inertia about the axle, kg m^2",
        );
        // Static loads (three supports: determinate): the analytic split within 0.01 % of the
        // weight (measured: 0.0008 N of 102 N; the soft contact settles to rest in 0.5 s).
        let weight = f(params, "/mass_kg") * f(params, "/gravity_mps2");
        static_loads_within(c, &sum, 1e-4 * weight);
        // The contacts carry the friction law's μ; the caster none (condim 1).
        for i in 0..2 {
            assert_close(f(c, &format!("/contact_mu/{i}")), 0.355, 1e-12, "wheel μ");
        }
        assert_eq!(
            f(c, "/caster_contact_mu"),
            0.0,
            "the caster is frictionless"
        );
        // Sinkage: the axle (at the wheel centres' height on this robot) stands within 0.1 mm
        // of r.
        assert_close(
            f(c, "/axle_height_m"),
            f(c, "/wheel_radius_m"),
            1e-4,
            "axle height, m",
        );
        assert_eq!(sum["engine"]["backend"], "mujoco");
        let words = c["substitutions"].to_string();
        assert!(words.contains("MuJoCo 3.17.0"), "{words}");
    }

    #[test]
    fn four_supports_on_mujoco_stand_on_the_models_equal_stiffness_split() {
        // Indeterminate loads follow the supports' force stiffness; every MuJoCo pair gets the
        // same one (`mjcf::equal_stiffness_timeconsts_s`). Measured: within 0.0003 N of the
        // analytic split; at one time constant for every pair the rear caster carried 0.93 N
        // (2 % of the weight) less.
        let (_, _, sum) = run("gallery_front_rear_casters", "mujoco", "");
        let c = &sum["engine"]["consistency"];
        let weight =
            f(&sum["robot"]["params"], "/mass_kg") * f(&sum["robot"]["params"], "/gravity_mps2");
        static_loads_within(c, &sum, 1e-4 * weight);
    }

    #[test]
    fn a_straight_line_on_mujoco_agrees_with_the_closed_form_and_with_rapier() {
        let (code, out, mj) = run("straight", "mujoco", "");
        // The shipped gates (final position within 1 cm, η RMS within 0.01, static loads within
        // 0.5 %, heading within 0.01 rad) hold on MuJoCo as on rapier.
        assert_eq!(code, Some(0), "{out}");
        let (_, _, ra) = run("straight", "rapier", "");
        let cm = &mj["comparison"];
        let cr = &ra["comparison"];
        // The closed form (no slip on a straight line at η ≤ 0.2) puts the robot on the
        // reference: what is left is creep, the contact point's drift inside the friction cone.
        // Measured: MuJoCo creeps 0.012 % of the distance rolled (impratio 10); rapier, its balls
        // grown by half their sinkage so that they roll on the URDF's radius (issue 32), less
        // still (it crept 0.10 % on balls of the URDF's radius). Both end within 1 cm, and the
        // two final errors differ by no more than the two creeps and 1 mm of start-up (the
        // settle and the first steps of the ramp).
        let fm = f(cm, "/final_position_error_m");
        let fr = f(cr, "/final_position_error_m");
        let creep = |c: &serde_json::Value| f(c, "/slip/0/creep/distance_m");
        let rolled = |c: &serde_json::Value| f(c, "/slip/0/creep/fraction_of_rolled");
        assert!(
            fm < 0.01 && fr < 0.01,
            "final position errors: MuJoCo {fm} m, rapier {fr} m"
        );
        assert!(
            rolled(cm) < 2e-4 && rolled(cr) < 2e-4,
            "creep: MuJoCo {}, rapier {} of the distance rolled",
            rolled(cm),
            rolled(cr)
        );
        assert_close(
            fm,
            fr,
            creep(cm) + creep(cr) + 1e-3,
            "final position error, MuJoCo vs rapier, m",
        );
        // η against the closed form: MuJoCo's RMS difference within the scenario's 0.01, and
        // within 0.002 of rapier's.
        for i in 0..2 {
            let p = format!("/eta_rms_difference/{i}");
            assert!(f(cm, &p) < 0.01, "MuJoCo η RMS difference {}", f(cm, &p));
            assert_close(
                f(cm, &p),
                f(cr, &p),
                2e-3,
                "η RMS difference, MuJoCo vs rapier",
            );
        }
        for i in 0..3 {
            let p = format!("/engine/consistency/static_normal_n/{i}");
            assert_close(f(&mj, &p), f(&ra, &p), 0.05, &format!("static load {i}, N"));
        }
        assert_eq!(cm["engine_slip"], false);
    }

    #[test]
    fn the_paper_scenario_runs_on_mujoco() {
        let (code, out, sum) = run("paper", "mujoco", "");
        assert!(matches!(code, Some(0 | 1)), "{out}");
        assert!(sum["comparison"]["final_position_error_m"].is_number());
        assert!(
            sum["engine"]["consistency"]["substitutions"]
                .to_string()
                .contains("MuJoCo"),
            "{sum}"
        );
    }

    #[test]
    fn the_same_mujoco_scenario_gives_bit_identical_numbers() {
        let (_, _, a) = run("straight", "mujoco", "");
        let dir = scratch("mujoco_straight_again");
        let f = scenario_with_engine(&dir, "straight", "backend = \"mujoco\"");
        let out = dir.join("out");
        cosim(&["run", s(&f), "--out", s(&out)], &root());
        let b = summary(&out);
        assert_eq!(a["comparison"], b["comparison"]);
        assert_eq!(a["engine"]["consistency"], b["engine"]["consistency"]);
    }

    /// Issue 32: `sharp_s_bend` slides to the path's end on both engines (MuJoCo's sliding hop
    /// is a wheel's flight after the slip onset, a remark, never an error): the span compared is
    /// the whole run, the slides start within 10 ms and end within `MAX_SLIDE_END_DIFFERENCE_S`
    /// (measured: rapier grips again at 2.755 s, MuJoCo at 2.661 s), and each robot ends about a
    /// metre off the path's end (1.07 and 1.11 m). The loads while sliding and the final
    /// positions (0.078 m apart, against 1 % of the 3.6 m path) still disagree: MuJoCo's hop
    /// (docs/mujoco.md).
    #[test]
    fn sharp_s_bend_slides_to_the_end_on_both_engines() {
        let dir = scratch("mujoco_sharp_slide");
        let out = dir.join("o");
        let o = cosim(
            &[
                "run",
                "--confirm",
                "scenarios/sharp_s_bend.toml",
                "--out",
                s(&out),
            ],
            &root(),
        );
        assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
        let sum = summary(&out);
        let c = &sum["confirm"];
        let samples = sum["trajectory"]["samples"].as_u64().unwrap() as f64;
        let end = c["common_end_s"].as_f64().unwrap();
        assert!(
            end > 0.001 * (samples - 2.0),
            "compared up to {end} s of {samples} samples"
        );
        let gate = |m: &str| {
            c["gates"]
                .as_array()
                .unwrap()
                .iter()
                .find(|g| g["metric"] == m)
                .unwrap_or_else(|| panic!("no {m}: {c}"))
                .clone()
        };
        for m in [
            "engine_slip_same",
            "slip_onset_difference_s_left",
            "slip_onset_difference_s_right",
            "slide_end_difference_s",
        ] {
            assert_eq!(gate(m)["pass"], true, "{m}: {c}");
        }
        let ends = c["final_position_error_m"].as_array().unwrap();
        for e in ends {
            let e = e.as_f64().unwrap();
            assert!(e > 0.5 && e < 3.0, "{ends:?}");
        }
        assert_eq!(gate("normal_rms_difference_n_left")["pass"], false);
    }

    #[test]
    fn run_confirm_adds_the_engines_verdict_to_summary_json_and_a_disagreement_exits_1() {
        let dir = scratch("mujoco_confirm");
        let out = dir.join("straight");
        let o = cosim(
            &[
                "run",
                "--confirm",
                "scenarios/straight.toml",
                "--out",
                s(&out),
            ],
            &root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
        assert!(
            stdout(&o).contains("confirm:  straight: rapier and MuJoCo AGREE"),
            "{}",
            stdout(&o)
        );
        let c = &summary(&out)["confirm"];
        assert_eq!(c["agree"], true);
        assert_eq!(c["engines"], serde_json::json!(["rapier", "mujoco"]));
        // Velocity mode: both engines apply the motors' law c (target − speed) (docs/mujoco.md).
        let out = dir.join("velocity");
        let o = cosim(
            &[
                "run",
                "--confirm",
                "scenarios/straight_velocity.toml",
                "--out",
                s(&out),
            ],
            &root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
        assert_eq!(summary(&out)["confirm"]["agree"], true);
        // Measured disagreement (docs/mujoco.md): both engines slip on s_bend_slip at the same
        // onsets, but MuJoCo's sliding contacts hop, so the loads after the onset differ by more
        // than 2 % of the weight.
        let out = dir.join("slip");
        let o = cosim(
            &[
                "run",
                "--confirm",
                "scenarios/s_bend_slip.toml",
                "--out",
                s(&out),
            ],
            &root(),
        );
        assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
        let c = &summary(&out)["confirm"];
        assert_eq!(c["agree"], false);
        assert_eq!(c["engine_slip"], serde_json::json!([true, true]));
        let failed: Vec<&str> = c["gates"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|g| g["pass"] == false)
            .map(|g| g["metric"].as_str().unwrap())
            .collect();
        assert!(
            failed.contains(&"normal_rms_difference_n_left"),
            "{failed:?}"
        );
        assert!(!failed.contains(&"engine_slip_same"), "{failed:?}");
        assert!(
            stdout(&o).contains("DISAGREE: ")
                && stdout(&o).contains("normal_rms_difference_n_left = "),
            "{}",
            stdout(&o)
        );
    }
}
