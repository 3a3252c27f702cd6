//! `cosim run` writes every output, the recording decodes, and `cosim check` can fail.

use cosim::pipeline::run_scenario;
use cosim::record::{RecordingContents, read_recording, slip_mask, write_recording};
use cosim::scenario::Scenario;

use crate::common::*;

#[test]
fn run_writes_all_outputs_and_a_readable_recording() {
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
    for f in cosim::report::FILES {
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
    let rec = read_recording(&out.join("recording.rrd")).unwrap();
    assert!(rec.has_blueprint, "no blueprint in the recording");
    for path in [
        "world/ground",
        "world/ground/plate",
        "world/reference_path",
        "world/engine_track",
        "world/features",
        "world/feature_labels",
        "world/robot/chassis",
        "world/robot_marker",
        "world/ghost/chassis",
        "world/contact_forces",
        "map/reference_path",
        "map/engine_track",
        "map/features",
        "map/feature_labels",
        "map/robot/footprint",
        "map/robot/marker",
        "table/marked_points",
        "plots/torque/tau1_analytic",
        "plots/eta/eta2_engine",
        cosim::record::ETA_LIMIT,
        cosim::record::SLIP_THRESHOLD,
    ] {
        assert!(
            rec.rows_per_entity
                .keys()
                .any(|k| k.trim_start_matches('/') == path),
            "entity {path} missing: {:?}",
            rec.rows_per_entity.keys().collect::<Vec<_>>()
        );
    }
    assert_blueprint_covers_everything(&rec);
    let rows = rec
        .rows_per_entity
        .iter()
        .find(|(k, _)| k.trim_start_matches('/') == "plots/torque/tau1_analytic")
        .unwrap()
        .1;
    // Time series every 5 ms, plus the static series-style row.
    assert_eq!(*rows, samples.div_ceil(5) + 1, "rows of a time series");
}

/// The blueprint lays out the views of the story, each with the properties that frame it, and
/// every entity of the recording is shown by some laid-out view.
fn assert_blueprint_covers_everything(rec: &RecordingContents) {
    let views = rec.shown_views();
    assert_eq!(
        views.len(),
        rec.views.len(),
        "views logged but not laid out"
    );
    let of_class = |c: &str| views.iter().filter(|v| v.class == c).collect::<Vec<_>>();
    let has = |v: &cosim::record::ViewInfo, p: &str| v.properties.iter().any(|q| q == p);
    let v3d = of_class("3D");
    assert_eq!(v3d.len(), 1, "{views:?}");
    assert!(
        has(v3d[0], "EyeControls3D") && has(v3d[0], "LineGrid3D"),
        "{:?}",
        v3d[0]
    );
    let map = of_class("2D");
    assert_eq!(map.len(), 1, "{views:?}");
    assert!(
        has(map[0], "VisualBounds2D") && map[0].origin == "map",
        "{:?}",
        map[0]
    );
    assert_eq!(of_class("TextDocument").len(), 1, "{views:?}");
    let plots = of_class("TimeSeries");
    let origins: Vec<&str> = plots.iter().map(|v| v.origin.as_str()).collect();
    for group in [
        "torque",
        "eta",
        "slip_speed",
        "normal_load",
        "speed",
        "yaw_rate",
        "yaw_accel",
    ] {
        assert!(
            origins.contains(&format!("plots/{group}").as_str()),
            "{origins:?}"
        );
    }
    for v in &plots {
        for p in ["TimeAxis", "PlotLegend", "ScalarAxis"] {
            assert!(has(v, p), "{p} missing on {v:?}");
        }
    }
    for panel in [
        "viewport",
        "blueprint_panel",
        "selection_panel",
        "time_panel",
    ] {
        assert!(rec.blueprint_entities.contains(panel), "{panel} missing");
    }
    for path in rec.rows_per_entity.keys() {
        let path = path.trim_start_matches('/');
        if path.starts_with("__") {
            continue; // rerun's own properties (recording info)
        }
        assert!(
            views.iter().any(|v| v.covers(path)),
            "no view shows {path}: {views:?}"
        );
    }
}

#[test]
fn slip_markers_are_the_comparisons_slip_intervals() {
    let dir = scratch("slip_markers");
    let s = Scenario::load(&root().join("scenarios/s_bend_slip.toml")).unwrap();
    let res = run_scenario(&s, |_, _| {}).unwrap();
    let mask = slip_mask(&res);
    for w in 0..2 {
        let iv = &res.comparison.slip[w].engine;
        let marked: usize = mask.iter().filter(|m| m[w]).count();
        let in_iv = res
            .engine
            .steps
            .iter()
            .filter(|st| iv.iter().any(|i| i.start_s <= st.t_s && st.t_s <= i.end_s))
            .count();
        assert_eq!(marked, in_iv, "wheel {w}");
        // Above the raw threshold but in no interval (shorter than min_duration_s): not marked.
        for (k, st) in res.engine.steps.iter().enumerate() {
            if !iv.iter().any(|i| i.start_s <= st.t_s && st.t_s <= i.end_s) {
                assert!(!mask[k][w], "step {k} marked outside the intervals");
            }
        }
    }
    assert!(
        res.comparison.engine_slip,
        "s_bend_slip slips in the engine"
    );
    let f = dir.join("s.rrd");
    write_recording(&res, &f).unwrap();
    let rec = read_recording(&f).unwrap();
    for path in ["world/slip_markers", "map/slip_markers"] {
        assert!(
            rec.rows_per_entity
                .keys()
                .any(|k| k.trim_start_matches('/') == path),
            "{path} missing"
        );
    }
    // A run without engine slip intervals has no slip markers, whatever its slip speeds.
    let mut calm = res;
    for sc in &mut calm.comparison.slip {
        sc.engine.clear();
    }
    let f = dir.join("calm.rrd");
    write_recording(&calm, &f).unwrap();
    let rec = read_recording(&f).unwrap();
    assert!(
        !rec.rows_per_entity
            .keys()
            .any(|k| k.contains("slip_markers")),
        "{:?}",
        rec.rows_per_entity.keys().collect::<Vec<_>>()
    );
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
fn sharded_sweeps_merge_into_the_whole_grid() {
    let dir = scratch("sweep");
    for shard in ["0/2", "1/2"] {
        let o = cosim(
            &[
                "sweep",
                "scenarios/straight.toml",
                "--vary",
                "speed=0.2:0.6:0.2",
                "--vary",
                "mu=0.3,0.4",
                "--shard",
                shard,
                "--no-engine-critical",
                "--out",
                dir.to_str().unwrap(),
            ],
            &root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let shards: Vec<String> = ["sweep.shard-0-of-2.csv", "sweep.shard-1-of-2.csv"]
        .iter()
        .map(|f| dir.join(f).to_str().unwrap().to_string())
        .collect();
    let merged = dir.join("merged");
    let o = cosim(
        &[
            "sweep-merge",
            merged.to_str().unwrap(),
            &shards[0],
            &shards[1],
        ],
        &root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(merged.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 6, "3 speeds x 2 mu:\n{csv}");
    let idx: Vec<usize> = rows
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(idx, (0..6).collect::<Vec<_>>());
    assert!(merged.join("sweep_eta.png").is_file() && merged.join("sweep_slip.png").is_file());
    let o = cosim(
        &[
            "sweep",
            "scenarios/straight.toml",
            "--vary",
            "speed=1:0:0.1",
        ],
        &root(),
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "a backwards range is an input error"
    );
}

#[test]
fn path_writes_the_sampled_reference() {
    let dir = scratch("path");
    let out = dir.join("p.csv");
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
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with("t_s,s_m,x_m,y_m,theta_rad,kappa_1pm"));
    assert!(csv.lines().count() > 1000);
    let feats = std::fs::read_to_string(dir.join("p.features.csv")).unwrap();
    assert!(feats.contains("Waypoint") && feats.contains("B9"));
}
