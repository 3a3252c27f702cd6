//! Entity paths of the recording, in one place: the recording store's (scene, map, table,
//! plots) and the blueprint store's (views, containers, viewport, panels).

use crate::dynamics::DynSample;
use crate::engine::EngineStep;
use crate::model::Body;
use crate::trajectory::Sample;

/// The 3D scene's root entity (the 3D view's origin; it carries the Z-up coordinates).
pub(super) const WORLD: &str = "world";
/// The top-down map's root entity (the map view's origin).
pub(super) const MAP: &str = "map";

/// The entity of `body` of the robot drawn under `root` (the robot or its ghost):
/// `<root>/chassis`, `<root>/left_wheel`, `<root>/right_wheel`.
pub(super) fn body(root: &str, body: Body) -> String {
    let name = match body {
        Body::Chassis => "chassis",
        Body::LeftWheel => "left_wheel",
        Body::RightWheel => "right_wheel",
    };
    format!("{root}/{name}")
}

/// The entity of visual shape `k` (of URDF link `link`) on `on_body` of the robot under
/// `root`: `<root>/<body>/<link>_<k>`.
pub(super) fn visual_shape(root: &str, on_body: Body, link: &str, k: usize) -> String {
    format!("{}/{link}_{k}", body(root, on_body))
}

/// The entity of a visual shape's mesh asset: `<shape>/mesh`.
pub(super) fn mesh(shape: &str) -> String {
    format!("{shape}/mesh")
}

/// A plot group's entity (`plots/<group>`), the origin of its time-series view.
pub(super) fn plot_group(group: &str) -> String {
    format!("plots/{group}")
}

/// The blueprint store's prefix of view paths (`view/<id>`).
pub(super) const VIEW: &str = "view";
/// The blueprint store's prefix of container paths (`container/<id>`).
pub(super) const CONTAINER: &str = "container";
/// The blueprint store's viewport entity.
pub(super) const VIEWPORT: &str = "viewport";
/// The blueprint store's panel entities: blueprint, selection, time.
pub(super) const PANELS: [&str; 3] = ["blueprint_panel", "selection_panel", "time_panel"];
/// The property of a view that holds its query (not a view property archetype).
pub(super) const VIEW_CONTENTS: &str = "ViewContents";

/// A view's blueprint path: `view/<id>`.
pub(super) fn view(id: impl std::fmt::Display) -> String {
    format!("{VIEW}/{id}")
}

/// A container's blueprint path: `container/<id>`.
pub(super) fn container(id: impl std::fmt::Display) -> String {
    format!("{CONTAINER}/{id}")
}

/// The blueprint path of `property` (an archetype's short name, or [`VIEW_CONTENTS`]) of the
/// view at `view_path`: `<view>/<property>`.
pub(super) fn view_property(view_path: &str, property: &str) -> String {
    format!("{view_path}/{property}")
}

/// The 3D entity paths.
#[derive(Debug, Clone, Copy)]
pub(super) struct EntityPaths {
    /// Ground grid.
    pub ground: &'static str,
    /// The ground's plate under the grid.
    pub ground_plate: &'static str,
    /// The reference path.
    pub reference_path: &'static str,
    /// The engine's track of the axle midpoint.
    pub engine_track: &'static str,
    /// Waypoints, knots, inflexions and curvature extrema, as dots.
    pub features: &'static str,
    /// Inflexions and curvature extrema, labelled (`I1`, `E2 ρ=0.42 m`).
    pub feature_labels: &'static str,
    /// The robot at its engine pose.
    pub robot: &'static str,
    /// A marker of fixed screen size at the robot, so it shows at the run's scale.
    pub robot_marker: &'static str,
    /// The robot's deck at the reference pose.
    pub ghost: &'static str,
    /// Wheel contact-force arrows.
    pub contact_forces: &'static str,
    /// Where slip happened (the comparison's engine slip intervals), so far.
    pub slip_markers: &'static str,
    /// Top-down map: the reference path.
    pub map_reference_path: &'static str,
    /// Top-down map: the engine's track, coloured by its η.
    pub map_engine_track: &'static str,
    /// Top-down map: every slip point of the run.
    pub map_slip_markers: &'static str,
    /// Top-down map: marked points, as dots.
    pub map_features: &'static str,
    /// Top-down map: inflexions and curvature extrema, labelled.
    pub map_feature_labels: &'static str,
    /// Top-down map: the robot's footprint at the current time.
    pub map_robot_footprint: &'static str,
    /// Top-down map: a marker of fixed screen size at the robot's position.
    pub map_robot_marker: &'static str,
    /// The per-point table (Markdown).
    pub points_table: &'static str,
}

impl Default for EntityPaths {
    fn default() -> Self {
        EntityPaths {
            ground: "world/ground",
            ground_plate: "world/ground/plate",
            reference_path: "world/reference_path",
            engine_track: "world/engine_track",
            features: "world/features",
            feature_labels: "world/feature_labels",
            robot: "world/robot",
            robot_marker: "world/robot_marker",
            ghost: "world/ghost",
            contact_forces: "world/contact_forces",
            slip_markers: "world/slip_markers",
            map_reference_path: "map/reference_path",
            map_engine_track: "map/engine_track",
            map_slip_markers: "map/slip_markers",
            map_features: "map/features",
            map_feature_labels: "map/feature_labels",
            map_robot_footprint: "map/robot/footprint",
            map_robot_marker: "map/robot/marker",
            points_table: "table/marked_points",
        }
    }
}

/// Colour of the slip markers (magenta, apart from the green→red η scale).
pub(super) const SLIP_RGB: [u8; 3] = [255, 40, 255];

/// Colour of the reference path, in the 3D view and on the map.
pub(super) const REFERENCE_PATH_RGB: [u8; 3] = [80, 140, 255];

/// How the marked points are drawn, in the 3D view and on the map alike.
pub(super) struct MarkedPointColours {
    /// The dot at every marked point.
    pub dot_rgb: [u8; 3],
    /// The labels of inflexions and curvature extrema ([`super::geometry::labels`]).
    pub label_rgb: [u8; 3],
}

/// The marked points' colours: pale blue dots, white labels.
pub(super) const MARKED_POINTS: MarkedPointColours = MarkedPointColours {
    dot_rgb: [200, 200, 255],
    label_rgb: [255, 255, 255],
};

/// A recording colour from sRGB.
pub(super) fn rgb(c: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(c[0], c[1], c[2])
}

/// How a series is drawn: colour and line width (UI points).
#[derive(Debug, Clone, Copy)]
pub(super) struct Style {
    /// sRGB colour.
    pub rgb: [u8; 3],
    /// Line width, UI points.
    pub width_pt: f32,
}

/// A reference (kinematic) series: thick grey.
pub(super) const REF: Style = Style {
    rgb: [170, 170, 170],
    width_pt: 3.0,
};
/// An engine series without a wheel: thin yellow.
pub(super) const ENGINE: Style = Style {
    rgb: [255, 205, 60],
    width_pt: 1.5,
};
/// Left wheel, analytic side: thick light blue.
pub(super) const LEFT_MODEL: Style = Style {
    rgb: [130, 180, 255],
    width_pt: 3.0,
};
/// Left wheel, engine side: thin deep blue.
pub(super) const LEFT_ENGINE: Style = Style {
    rgb: [40, 100, 235],
    width_pt: 1.5,
};
/// Right wheel, analytic side: thick light orange.
pub(super) const RIGHT_MODEL: Style = Style {
    rgb: [255, 195, 120],
    width_pt: 3.0,
};
/// Right wheel, engine side: thin deep orange.
pub(super) const RIGHT_ENGINE: Style = Style {
    rgb: [235, 110, 20],
    width_pt: 1.5,
};
/// Caster, analytic side: thick light green.
pub(super) const CASTER_MODEL: Style = Style {
    rgb: [160, 225, 160],
    width_pt: 3.0,
};
/// Caster, engine side: thin deep green.
pub(super) const CASTER_ENGINE: Style = Style {
    rgb: [40, 160, 60],
    width_pt: 1.5,
};
/// A limit line (η = 1, the slip threshold): red.
pub(super) const LIMIT: Style = Style {
    rgb: [235, 50, 50],
    width_pt: 2.0,
};

/// The plot groups, each one time-series view (`plots/<group>`), in story order: wheel
/// torques, η with the η = 1 line, slip speed with the threshold, normal loads; then the
/// kinematics (V, Ω, Ω̇).
pub(super) const STORY: &[&str] = &["torque", "eta", "slip_speed", "normal_load"];
/// The kinematic plot groups.
pub(super) const KINEMATICS: &[&str] = &["speed", "yaw_rate", "yaw_accel"];

/// The η = 1 line (where the friction cone is reached).
pub(super) const ETA_LIMIT: &str = "plots/eta/limit";
/// The slip-speed threshold line, m/s.
pub(super) const SLIP_THRESHOLD: &str = "plots/slip_speed/threshold";

/// One time series of the recording.
pub(super) struct SeriesSpec {
    /// Entity path.
    pub path: &'static str,
    /// Legend name.
    pub name: &'static str,
    /// How it is drawn.
    pub style: Style,
    /// Value at one sample.
    pub value: fn(&Sample, &DynSample, &EngineStep) -> f64,
}

/// Every time series, analytic and engine side by side.
pub(super) const PLOTS: &[SeriesSpec] = &[
    SeriesSpec {
        path: "plots/speed/reference",
        name: "V reference",
        style: REF,
        value: |r, _, _| r.v_mps,
    },
    SeriesSpec {
        path: "plots/speed/engine",
        name: "V engine",
        style: ENGINE,
        value: |_, _, e| e.v_mps,
    },
    SeriesSpec {
        path: "plots/yaw_rate/reference",
        name: "Ω reference",
        style: REF,
        value: |r, _, _| r.omega_radps,
    },
    SeriesSpec {
        path: "plots/yaw_rate/engine",
        name: "Ω engine",
        style: ENGINE,
        value: |_, _, e| e.omega_radps,
    },
    SeriesSpec {
        path: "plots/yaw_accel/reference",
        name: "Ω̇ reference",
        style: REF,
        value: |r, _, _| r.omega_dot_radps2,
    },
    SeriesSpec {
        path: "plots/torque/tau1_analytic",
        name: "τ1 analytic",
        style: LEFT_MODEL,
        value: |_, d, _| d.tau_nm[0],
    },
    SeriesSpec {
        path: "plots/torque/tau2_analytic",
        name: "τ2 analytic",
        style: RIGHT_MODEL,
        value: |_, d, _| d.tau_nm[1],
    },
    SeriesSpec {
        path: "plots/torque/tau1_engine",
        name: "τ1 engine",
        style: LEFT_ENGINE,
        value: |_, _, e| e.tau_applied_nm[0],
    },
    SeriesSpec {
        path: "plots/torque/tau2_engine",
        name: "τ2 engine",
        style: RIGHT_ENGINE,
        value: |_, _, e| e.tau_applied_nm[1],
    },
    SeriesSpec {
        path: "plots/normal_load/n1_analytic",
        name: "N1 analytic",
        style: LEFT_MODEL,
        value: |_, d, _| d.normal_n[0],
    },
    SeriesSpec {
        path: "plots/normal_load/n2_analytic",
        name: "N2 analytic",
        style: RIGHT_MODEL,
        value: |_, d, _| d.normal_n[1],
    },
    SeriesSpec {
        path: "plots/normal_load/caster_analytic",
        name: "N caster analytic",
        style: CASTER_MODEL,
        value: |_, d, _| d.normal_n[2],
    },
    SeriesSpec {
        path: "plots/normal_load/n1_engine",
        name: "N1 engine",
        style: LEFT_ENGINE,
        value: |_, _, e| e.normal_n[0],
    },
    SeriesSpec {
        path: "plots/normal_load/n2_engine",
        name: "N2 engine",
        style: RIGHT_ENGINE,
        value: |_, _, e| e.normal_n[1],
    },
    SeriesSpec {
        path: "plots/normal_load/caster_engine",
        name: "N caster engine",
        style: CASTER_ENGINE,
        value: |_, _, e| e.normal_n[2],
    },
    SeriesSpec {
        path: "plots/eta/eta1_predicted",
        name: "η1 predicted",
        style: LEFT_MODEL,
        value: |_, d, _| d.eta[0],
    },
    SeriesSpec {
        path: "plots/eta/eta2_predicted",
        name: "η2 predicted",
        style: RIGHT_MODEL,
        value: |_, d, _| d.eta[1],
    },
    SeriesSpec {
        path: "plots/eta/eta1_engine",
        name: "η1 engine",
        style: LEFT_ENGINE,
        value: |_, _, e| e.eta[0],
    },
    SeriesSpec {
        path: "plots/eta/eta2_engine",
        name: "η2 engine",
        style: RIGHT_ENGINE,
        value: |_, _, e| e.eta[1],
    },
    SeriesSpec {
        path: "plots/slip_speed/left",
        name: "slip speed left",
        style: LEFT_ENGINE,
        value: |_, _, e| e.slip_speed_mps[0],
    },
    SeriesSpec {
        path: "plots/slip_speed/right",
        name: "slip speed right",
        style: RIGHT_ENGINE,
        value: |_, _, e| e.slip_speed_mps[1],
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_paths_are_the_recorded_ones() {
        let p = EntityPaths::default();
        assert_eq!(body(p.robot, Body::Chassis), "world/robot/chassis");
        assert_eq!(body(p.ghost, Body::RightWheel), "world/ghost/right_wheel");
        let shape = visual_shape(p.robot, Body::LeftWheel, "wheel_l", 3);
        assert_eq!(shape, "world/robot/left_wheel/wheel_l_3");
        assert_eq!(mesh(&shape), "world/robot/left_wheel/wheel_l_3/mesh");
        assert_eq!(plot_group("eta"), "plots/eta");
        assert!(ETA_LIMIT.starts_with(&plot_group("eta")));
        assert!(p.ground_plate.starts_with(p.ground));
        assert_eq!(
            view_property(&view(7), VIEW_CONTENTS),
            "view/7/ViewContents"
        );
        assert_eq!(container("x"), "container/x");
    }

    #[test]
    fn every_series_is_under_a_plot_group() {
        for s in PLOTS {
            let groups = STORY.iter().chain(KINEMATICS);
            assert!(
                groups
                    .clone()
                    .any(|g| s.path.starts_with(&(plot_group(g) + "/"))),
                "{} is under no plot group",
                s.path
            );
        }
    }
}
