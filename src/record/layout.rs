//! The views of the recording and how they share the window: at the top the 3D view (framing
//! the run, the per-point table as a second tab) beside the top-down map; below, the story
//! plots two by two (torques and η with η = 1; slip speed with its threshold and normal loads),
//! the kinematics on a second tab. The side panels start collapsed.

use std::collections::BTreeMap;

use rerun::external::re_sdk_types::blueprint::archetypes as bp;
use rerun::external::re_sdk_types::blueprint::components as bpc;
use rerun::external::re_sdk_types::datatypes as dt;
use rerun::{AsComponents, RecordingStream, RecordingStreamResult};

use super::TIMELINE;
use super::blueprint::{BlueprintLog, ContainerKind, Panels, ViewSpec};
use super::geometry::Rect;
use super::map::map_bounds;
use super::paths::{self, EntityPaths, KINEMATICS, STORY};
use super::plots::{GroupValues, plot_layout};

/// What the layout needs to know about the run.
pub(super) struct LayoutInputs<'a> {
    /// Where the run happens, m.
    pub extent: Rect,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// Each plot group's values.
    pub groups: &'a BTreeMap<String, GroupValues>,
}

/// Elevation of the eye above the ground plane, rad.
const EYE_ELEVATION_RAD: f64 = 0.95;
/// Distance of the eye from the centre of the run, per metre of the run's width (x) and of its
/// depth (y): enough to hold the whole run in the default view's field.
const EYE_PER_WIDTH: f64 = 0.62;
const EYE_PER_DEPTH: f64 = 1.25;

/// The 3D eye: south of the run and above it, looking at its centre, far enough to frame the
/// whole run (rerun 0.36 does not follow `tracking_entity` for a plain entity, measured; the
/// robot carries a yellow marker of fixed screen size instead).
pub(super) fn eye(inp: &LayoutInputs<'_>) -> bp::EyeControls3D {
    let e = &inp.extent;
    let [cx, cy] = e.center_m();
    let width_m = e.x_max_m - e.x_min_m;
    let depth_m = e.y_max_m - e.y_min_m;
    let d = (EYE_PER_WIDTH * width_m)
        .max(EYE_PER_DEPTH * depth_m)
        .max(0.5);
    let position = [
        cx as f32,
        (cy - d * EYE_ELEVATION_RAD.cos()) as f32,
        (d * EYE_ELEVATION_RAD.sin()) as f32,
    ];
    bp::EyeControls3D::new()
        .with_position(position)
        .with_look_target([cx as f32, cy as f32, 0.0])
        .with_eye_up([0.0, 0.0, 1.0])
}

fn view_3d(b: &mut BlueprintLog, inp: &LayoutInputs<'_>) -> RecordingStreamResult<String> {
    b.view(ViewSpec {
        class: "3D",
        name: "3D: robot (yellow marker), path, contact forces, slip in magenta",
        origin: paths::WORLD,
        properties: vec![
            Box::new(eye(inp)),
            Box::new(bp::LineGrid3D::new().with_visible(false)),
        ],
    })
}

fn view_map(b: &mut BlueprintLog, inp: &LayoutInputs<'_>) -> RecordingStreamResult<String> {
    let (x, y) = map_bounds(&inp.extent);
    let bounds = bpc::VisualBounds2D(dt::Range2D {
        x_range: dt::Range1D(x),
        y_range: dt::Range1D(y),
    });
    b.view(ViewSpec {
        class: "2D",
        name: "map from above: track coloured by η (green→red), slip in magenta",
        origin: paths::MAP,
        properties: vec![Box::new(bp::VisualBounds2D::new(bounds))],
    })
}

fn view_table(b: &mut BlueprintLog) -> RecordingStreamResult<String> {
    let p = EntityPaths::default();
    b.view(ViewSpec {
        class: "TextDocument",
        name: "verdicts; marked points: ρ, η, slip",
        origin: p.points_table,
        properties: Vec::new(),
    })
}

/// The title of a plot group's view (with units).
pub(super) fn plot_title(group: &str) -> &'static str {
    match group {
        "torque" => "wheel torque τ (N m): blue left, orange right; thick analytic, thin engine",
        "eta" => {
            "friction use η: blue left, orange right; thick predicted, thin engine; red η = 1 (slip)"
        }
        "slip_speed" => "engine slip speed (m/s): blue left, orange right; red the slip threshold",
        "normal_load" => {
            "normal load N (N): blue left, orange right, green caster; thick analytic, thin engine"
        }
        "speed" => "V (m/s)",
        "yaw_rate" => "Ω (rad/s)",
        "yaw_accel" => "Ω̇ (rad/s²)",
        _ => "",
    }
}

fn view_plot(
    b: &mut BlueprintLog,
    inp: &LayoutInputs<'_>,
    group: &str,
) -> RecordingStreamResult<String> {
    let layout = inp.groups.get(group).map(plot_layout);
    let mut properties: Vec<Box<dyn AsComponents>> = vec![Box::new(
        bp::TimeAxis::new().with_view_range(bpc::TimeRange(dt::TimeRange {
            start: dt::TimeRangeBoundary::Absolute(dt::TimeInt(0)),
            end: dt::TimeRangeBoundary::Absolute(dt::TimeInt((inp.duration_s * 1e9).ceil() as i64)),
        })),
    )];
    if let Some(l) = layout {
        let legend = bp::PlotLegend::new().with_visible(l.legend.is_some());
        let legend = match l.legend {
            Some(corner) => legend.with_corner(corner),
            None => legend,
        };
        properties.push(Box::new(legend));
        properties
            .push(Box::new(bp::ScalarAxis::new().with_range(
                rerun::components::Range1D::new(l.range[0], l.range[1]),
            )));
    }
    let origin = paths::plot_group(group);
    b.view(ViewSpec {
        class: "TimeSeries",
        name: plot_title(group),
        origin: &origin,
        properties,
    })
}

/// Logs the layout and sends it to `rec` as the recording's blueprint.
pub(super) fn send_blueprint(
    rec: &RecordingStream,
    inp: &LayoutInputs<'_>,
) -> RecordingStreamResult<()> {
    let mut b = BlueprintLog::new("cosim")?;
    let v3d = view_3d(&mut b, inp)?;
    let table = view_table(&mut b)?;
    let scene = b.container(ContainerKind::Tabs, "3D and table", &[v3d, table], &[])?;
    let map = view_map(&mut b, inp)?;
    let top = b.container(
        ContainerKind::Horizontal,
        "scene",
        &[scene, map],
        &[0.5, 0.5],
    )?;
    let mut plot = |group: &str| view_plot(&mut b, inp, group);
    let story: Vec<String> = STORY
        .iter()
        .map(|g| plot(g))
        .collect::<RecordingStreamResult<_>>()?;
    let kin: Vec<String> = KINEMATICS
        .iter()
        .map(|g| plot(g))
        .collect::<RecordingStreamResult<_>>()?;
    let (left, right) = story.split_at(story.len().div_ceil(2));
    let left = b.container(ContainerKind::Vertical, "torque and η", left, &[])?;
    let right = b.container(ContainerKind::Vertical, "slip and loads", right, &[])?;
    let story = b.container(ContainerKind::Horizontal, "the story", &[left, right], &[])?;
    let kin = b.container(ContainerKind::Horizontal, "kinematics", &kin, &[])?;
    let plots = b.container(ContainerKind::Tabs, "plots", &[story, kin], &[])?;
    let root = b.container(
        ContainerKind::Vertical,
        "cosim",
        &[top, plots],
        &[0.45, 0.55],
    )?;
    let panels = Panels {
        blueprint: bpc::PanelState::Collapsed,
        selection: bpc::PanelState::Collapsed,
        time: bp::TimePanelBlueprint::new()
            .with_state(bpc::PanelState::Collapsed)
            .with_timeline(bpc::TimelineName(TIMELINE.into())),
    };
    b.send(rec, &root, panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(extent: Rect, groups: &BTreeMap<String, GroupValues>) -> LayoutInputs<'_> {
        LayoutInputs {
            extent,
            duration_s: 1.0,
            groups,
        }
    }

    fn field(eye: &bp::EyeControls3D, name: &str) -> Vec<f32> {
        use rerun::external::arrow::array::AsArray;
        use rerun::external::arrow::datatypes::Float32Type;
        let batches = eye.as_serialized_batches();
        let b = batches
            .iter()
            .find(|b| b.descriptor.component.as_str().ends_with(name))
            .unwrap_or_else(|| panic!("{name} not set"));
        let list = b.array.as_fixed_size_list();
        let values = list.values().as_primitive::<Float32Type>();
        (0..values.len()).map(|i| values.value(i)).collect()
    }

    #[test]
    fn the_eye_looks_at_the_run_from_far_enough_to_hold_it() {
        let groups = BTreeMap::new();
        let run = Rect {
            x_min_m: -1.0,
            x_max_m: 13.0,
            y_min_m: -1.0,
            y_max_m: 5.0,
        };
        let e = eye(&inputs(run, &groups));
        let target = field(&e, "look_target");
        assert_eq!(target, [6.0, 2.0, 0.0]);
        let pos = field(&e, "position");
        let d =
            ((pos[0] - target[0]).powi(2) + (pos[1] - target[1]).powi(2) + pos[2].powi(2)).sqrt();
        assert!((d - 0.62 * 14.0).abs() < 1e-3, "distance {d}");
        assert!(
            pos[1] < target[1] && pos[2] > 0.0,
            "south of the run and above it: {pos:?}"
        );
    }
}
