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
    let expected = if cfg!(feature = "record") {
        "(features: record)"
    } else {
        "(features: none;"
    };
    assert!(v.contains(expected), "{v}");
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
