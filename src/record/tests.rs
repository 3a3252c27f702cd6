//! What a written recording holds, read back with rerun's decoder: every entity of the story,
//! a blueprint that lays out a view for each, and slip markers only where the comparison counts
//! slip.

use std::path::PathBuf;

use super::paths::{ETA_LIMIT, SLIP_THRESHOLD};
use super::read::{RecordingContents, ViewInfo, read_recording};
use super::{slip_mask, write_recording};
use crate::pipeline::run_scenario;
use crate::scenario::Scenario;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch folder under target/ for one test.
fn scratch(name: &str) -> PathBuf {
    let d = root().join("target/test-scratch/record").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_paper_recording_holds_every_entity_and_a_blueprint_showing_each() {
    let dir = scratch("paper");
    let s = Scenario::load(&root().join("scenarios/paper.toml")).unwrap();
    let res = run_scenario(&s, |_, _| {}).unwrap();
    let samples = res.analytic.reference.samples.len();
    let f = dir.join("recording.rrd");
    write_recording(&res, &f).unwrap();
    let rec = read_recording(&f).unwrap();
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
        ETA_LIMIT,
        SLIP_THRESHOLD,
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
    // The text view leads with the path's verdict, then the agreement's.
    let md = super::verdicts_markdown(&res);
    assert!(
        md.starts_with("# paper: path HOLDS\n\npath HOLDS: margin 0.89"),
        "{md}"
    );
    assert!(md.contains("model and engine AGREE"), "{md}");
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
    let has = |v: &ViewInfo, p: &str| v.properties.iter().any(|q| q == p);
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
    for sc in &mut calm.verdict.comparison.slip {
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
fn collada_visuals_are_logged_as_triangle_meshes_on_their_links() {
    let dir = scratch("collada");
    let urdf = root().join("urdf/gallery/dae_visuals.urdf");
    let f = dir.join("dae.toml");
    std::fs::write(
        &f,
        format!(
            "name = \"dae\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.3, 0.0], [0.6, 0.0], [0.9, 0.0]]\ncruise_speed_mps = 0.2\naccel_limit_mps2 = 0.3\n",
            urdf.to_str().unwrap()
        ),
    )
    .unwrap();
    let s = Scenario::load(&f).unwrap();
    let res = run_scenario(&s, |_, _| {}).unwrap();
    let out = dir.join("dae.rrd");
    write_recording(&res, &out).unwrap();
    let rec = read_recording(&out).unwrap();
    // body.dae on base_link, bumper.dae on the bumper: each a shape with a mesh child (and,
    // behind the robot, the ghost's copies).
    for link in ["base_link", "bumper"] {
        let mesh = rec
            .rows_per_entity
            .keys()
            .filter(|k| {
                k.contains("world/robot/chassis/") && k.contains(link) && k.ends_with("/mesh")
            })
            .count();
        assert_eq!(
            mesh,
            1,
            "{link}: {:?}",
            rec.rows_per_entity.keys().collect::<Vec<_>>()
        );
    }
}
