//! `cosim run` writes every output and `cosim check` can fail (what the recording holds is tested
//! next to its writer, in `src/record/tests.rs`).

use crate::common::*;

#[test]
fn run_writes_every_output_file() {
    let dir = scratch("run_paper");
    let out = dir.join("paper");
    let o = cosim(
        &[
            "run",
            "scenarios/paper.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        &root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // A build without the `record` feature writes everything but the recording, and says so.
    let rrd = out.join("recording.rrd");
    assert_eq!(rrd.is_file(), cfg!(feature = "record"));
    assert_eq!(
        stdout(&o).contains("no recording.rrd: this cosim was built without the `record` feature"),
        !cfg!(feature = "record"),
        "{}",
        stdout(&o)
    );
    for f in [
        "summary.json",
        "report.md",
        "timeseries.csv",
        "timings.json",
        "torque.png",
        "eta.png",
        "slip.png",
        "path.png",
        "omega.png",
    ] {
        let p = out.join(f);
        assert!(
            p.is_file() && std::fs::metadata(&p).unwrap().len() > 0,
            "{f} missing"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let samples = summary["trajectory"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(summary["verdict"], "pass");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let story = md
        .split("## Marked points: inflexions, knots, curvature extrema")
        .nth(1)
        .and_then(|rest| rest.split("\n## ").next())
        .expect("the per-point table in report.md");
    assert!(
        story.contains("| ρ (m) | predicted η | engine η | engine slip speed (m/s) |")
            && story.contains("| I1 | inflexion |")
            && story.contains("| K1 | knot |")
            && story.contains("| E1 | curvature extremum |")
            && !story.contains("| B1 |"),
        "{story}"
    );
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), samples + 1, "one CSV row per sample");
}

#[test]
fn check_fails_when_the_analytic_side_is_wrong() {
    let dir = scratch("gate");
    let text = std::fs::read_to_string(root().join("scenarios/straight.toml"))
        .unwrap()
        .replace(
            "urdf = \"../urdf/ddmr.urdf\"",
            &format!("urdf = {:?}", urdf().to_str().unwrap()),
        )
        .replace("mu = 0.355", "mu = 0.355\nengine_mu = 0.03");
    let f = dir.join("wrong_mu.toml");
    std::fs::write(&f, text).unwrap();
    let o = cosim(
        &[
            "check",
            f.to_str().unwrap(),
            "--out",
            dir.join("report").to_str().unwrap(),
        ],
        &root(),
    );
    let out = stdout(&o);
    assert_eq!(
        o.status.code(),
        Some(1),
        "check must diverge: {out}{}",
        stderr(&o)
    );
    assert!(
        out.contains("FAIL") && out.contains("slip_agreement"),
        "the failing metric is not named:\n{out}"
    );
    let junit = std::fs::read_to_string(dir.join("report/junit.xml")).unwrap();
    assert!(junit.contains("<failure"), "{junit}");
    let o = cosim(
        &[
            "check",
            "scenarios/straight.toml",
            "--out",
            dir.join("ok").to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
}

#[test]
fn path_writes_the_sampled_reference() {
    let dir = scratch("path");
    let out = dir.join("p");
    let o = cosim(
        &[
            "path",
            "scenarios/circle_arc.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        &root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("reference.csv")).unwrap();
    assert!(csv.starts_with("t_s,s_m,x_m,y_m,theta_rad,kappa_1pm"));
    assert!(csv.lines().count() > 1000);
    let feats = std::fs::read_to_string(out.join("features.csv")).unwrap();
    assert!(feats.contains("Waypoint") && feats.contains("B9"));
}

#[test]
fn version_names_the_enabled_features() {
    let o = cosim(&["--version"], &root());
    assert!(o.status.success());
    let v = stdout(&o);
    assert!(
        v.starts_with(&format!("cosim {}", env!("CARGO_PKG_VERSION"))),
        "{v}"
    );
    let expected = match (cfg!(feature = "record"), cfg!(feature = "mujoco")) {
        (true, false) => "(features: record)",
        (true, true) => "(features: record, mujoco)",
        (false, true) => "(features: mujoco;",
        (false, false) => "(features: none;",
    };
    assert!(v.contains(expected), "{v}");
}

/// A run longer than the samples a series keeps in memory (2¹⁷): its time series, verdicts and
/// metrics still cover every sample, and what the plots and the report keep is stated.
#[test]
fn a_run_longer_than_the_kept_samples_streams_every_sample_to_its_outputs() {
    let dir = scratch("long_run");
    // 150 m at 1 m/s: 152 001 samples at 1 ms, kept one in 2.
    let scenario = write(
        &dir,
        "line150.toml",
        &format!(
            "name = \"line150\"\n[robot]\nurdf = \"{}\"\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [50.0, 0.0], [100.0, 0.0], [150.0, 0.0]]\ncruise_speed_mps = 1.0\naccel_limit_mps2 = 0.5\n",
            s(&urdf())
        ),
    );
    let out = dir.join("out");
    let o = cosim(&["run", s(&scenario), "--out", s(&out)], &root());
    // A long open path may end past the default off-path bound (exit 1); it must not fail.
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}{}",
        stdout(&o),
        stderr(&o)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let samples = summary["trajectory"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(samples, 152_001);
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), samples, "one row per sample, none dropped");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k as f64 * 0.001, "row {k}: t_s");
    }
    // The online metrics are those of the streamed rows, to the bit.
    let last = rows.last().unwrap();
    let c = &summary["comparison"];
    // (To 1e-9: the robot ends 0.03 mm off, where a last-digit rounding of the text shows.)
    assert_close(
        c["final_position_error_m"].as_f64().unwrap(),
        (last[4] - last[1]).hypot(last[5] - last[2]),
        1e-9 * c["final_position_error_m"].as_f64().unwrap().max(1e-6),
        "final position error against the last streamed row",
    );
    let max_col = |j: usize| rows.iter().map(|r| r[j]).fold(0.0, f64::max);
    assert_close(
        c["slip"][0]["max_slip_speed_mps"].as_f64().unwrap(),
        max_col(26),
        1e-9 * max_col(26).max(1e-6),
        "max slip speed against the streamed rows",
    );
    assert_close(
        c["slip"][1]["max_slip_speed_mps"].as_f64().unwrap(),
        max_col(27),
        1e-9 * max_col(27).max(1e-6),
        "max slip speed against the streamed rows",
    );
    let divergence = rows
        .iter()
        .map(|r| (r[4] - r[1]).hypot(r[5] - r[2]))
        .fold(0.0, f64::max);
    assert_close(
        c["max_path_divergence_m"].as_f64().unwrap(),
        divergence,
        1e-9 * divergence.max(1e-6),
        "max path divergence against the streamed rows",
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("The run has 152001 samples")
            && report.contains("use one in 2 (and the last), 76001 in all"),
        "{report}"
    );
    assert!(
        stdout(&o).contains("engine:   152001 steps"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn run_exits_1_when_a_gate_diverges() {
    let dir = scratch("hostile_diverged");
    let f = write(
        &dir,
        "t.toml",
        &tiny_scenario("t", "", "[tolerances]\nmax_final_position_error_m = 0.0\n"),
    );
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("o"))], &dir);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("DIVERGED"));
    assert!(
        dir.join("o/summary.json").is_file(),
        "a divergence still writes outputs"
    );
}
