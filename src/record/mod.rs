//! The Rerun recording (the only user of the rerun SDK), written with a blueprint that opens on
//! the story of a run:
//! - a 3D view framing the run: the robot (drawn from the URDF geometry at its engine pose,
//!   with a yellow marker of fixed screen size above it, with a ghost at the reference pose and
//!   contact-force arrows coloured by η) over a ground sized to the run, labels only at
//!   inflexions and curvature extrema;
//! - a top-down map: reference path, engine track coloured by η, slip points, marked points,
//!   the robot's footprint now;
//! - time series grouped as the story (torques, η with η = 1, slip speed with the threshold,
//!   normal loads; the kinematics on a second tab), legends in an empty corner;
//! - the per-point table (ρ, predicted and engine η, slip speed) as a Markdown document.
//!
//! Slip markers use the comparison's engine slip intervals (threshold and
//! `slip.min_duration_s`), the same intervals the verdict counts.

mod blueprint;
mod geometry;
mod layout;
mod map;
mod paths;
mod plots;
mod scene;
mod table;

use std::path::Path;

use rerun::{RecordingStream, RecordingStreamBuilder, RecordingStreamResult};

pub use geometry::{Label, Rect, footprint, in_intervals, labels};
pub use paths::{ETA_LIMIT, EntityPaths, SLIP_THRESHOLD};
pub use plots::{GroupValues, PlotLayout, plot_layout};
pub use table::{STORY_KINDS, points_table};

use crate::error::{Error, Result};
use crate::pipeline::RunResult;

/// The recording's timeline.
pub const TIMELINE: &str = "sim_time";
/// Period of the 3D frames, s.
const FRAME_PERIOD_S: f64 = 1.0 / 30.0;

fn err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::write(path, format!("rerun: {e}"))
}

/// Writes the recording of a run to `path` (an `.rrd`).
pub fn write_recording(res: &RunResult, path: &Path) -> Result<()> {
    let rec = RecordingStreamBuilder::new("cosim")
        .recording_name(res.scenario.name.clone())
        .save(path)
        .map_err(|e| err(path, e))?;
    log_all(&rec, res).map_err(|e| err(path, e))?;
    rec.flush_blocking().map_err(|e| err(path, e))?;
    drop(rec);
    Ok(())
}

/// Per engine step and wheel, whether the comparison counts the wheel as slipping then.
pub fn slip_mask(res: &RunResult) -> Vec<[bool; 2]> {
    let times: Vec<f64> = res.engine.steps.iter().map(|s| s.t_s).collect();
    let [l, r] = [0, 1].map(|w| in_intervals(&times, &res.comparison.slip[w].engine));
    l.into_iter().zip(r).map(|(a, b)| [a, b]).collect()
}

fn log_all(rec: &RecordingStream, res: &RunResult) -> RecordingStreamResult<()> {
    let p = EntityPaths::default();
    let extent = geometry::run_extent(res);
    let slipping = slip_mask(res);
    rec.log_static(paths::WORLD, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    scene::log_ground(rec, &p, &extent)?;
    scene::log_paths(rec, res, &p)?;
    scene::log_shapes(rec, res, p.robot, false)?;
    scene::log_shapes(rec, res, p.ghost, true)?;
    map::log_map(rec, res, &p, &slipping)?;
    log_table(rec, res, &p)?;
    scene::log_slip(rec, res, &p, &slipping)?;
    log_frames(rec, res, &p)?;
    let groups = plots::log_series(rec, res)?;
    let inputs = layout::LayoutInputs {
        extent,
        duration_s: res.engine.steps.last().map_or(0.0, |s| s.t_s),
        groups: &groups,
    };
    layout::send_blueprint(rec, &inputs)
}

/// The 3D frames and the robot on the map, every [`FRAME_PERIOD_S`].
fn log_frames(
    rec: &RecordingStream,
    res: &RunResult,
    p: &EntityPaths,
) -> RecordingStreamResult<()> {
    let n = res
        .engine
        .steps
        .len()
        .min(res.analytic.reference.samples.len())
        .min(res.analytic.prediction.samples.len());
    let dt = res.scenario.trajectory.dt_s;
    let frame_every = ((FRAME_PERIOD_S / dt).round() as usize).max(1);
    let mut wheel_angle_rad = [0.0f64; 2];
    for k in 0..n {
        let s = &res.engine.steps[k];
        for (angle, speed) in wheel_angle_rad.iter_mut().zip(s.wheel_speed_radps) {
            *angle += speed * dt;
        }
        if k % frame_every != 0 && k + 1 != n {
            continue;
        }
        rec.set_duration_secs(TIMELINE, s.t_s);
        scene::log_frame(rec, res, p, k, wheel_angle_rad)?;
        map::log_robot(rec, res, p, k)?;
    }
    Ok(())
}

/// The per-point table as a Markdown document, headed by the slip verdict.
fn log_table(rec: &RecordingStream, res: &RunResult, p: &EntityPaths) -> RecordingStreamResult<()> {
    let c = &res.comparison;
    let mut md = format!(
        "# {}: marked points\n\nPredicted slip: **{}**, engine slip: **{}** (threshold and \
         min. duration {:.3} s). η = 1 is the friction limit.\n\n",
        res.scenario.name,
        if c.predicted_slip { "yes" } else { "no" },
        if c.engine_slip { "yes" } else { "no" },
        res.scenario.slip.min_duration_s
    );
    for sc in &c.slip {
        let spans: Vec<String> = sc
            .engine
            .iter()
            .map(|i| format!("{:.3}–{:.3} s", i.start_s, i.end_s))
            .collect();
        if !spans.is_empty() {
            md += &format!("- engine slip, {} wheel: {}\n", sc.wheel, spans.join(", "));
        }
    }
    md += "\n";
    md += &points_table(&c.features, STORY_KINDS)
        .unwrap_or_else(|| "No inflexions, knots or curvature extrema on this path.\n".into());
    rec.log_static(p.points_table, &rerun::TextDocument::from_markdown(md))
}

/// One view of a recording's blueprint, read back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewInfo {
    /// The viewer's class (`3D`, `2D`, `TimeSeries`, `TextDocument`).
    pub class: String,
    /// Display name.
    pub name: String,
    /// Space origin (the view shows `$origin/**`).
    pub origin: String,
    /// The property archetypes set on it (`EyeControls3D`, `PlotLegend`, ...).
    pub properties: Vec<String>,
}

impl ViewInfo {
    /// Whether the view shows entity `path` (`$origin/**`).
    pub fn covers(&self, path: &str) -> bool {
        let origin = self.origin.trim_matches('/');
        let path = path.trim_start_matches('/');
        origin.is_empty() || path == origin || path.starts_with(&format!("{origin}/"))
    }
}

/// What a recording holds, read back with rerun's own decoder.
#[derive(Debug, Clone, Default)]
pub struct RecordingContents {
    /// Rows per entity path of the recording store (not the blueprint).
    pub rows_per_entity: std::collections::BTreeMap<String, usize>,
    /// Whether a blueprint store was found.
    pub has_blueprint: bool,
    /// The blueprint's views, by blueprint path (`view/<id>`).
    pub views: std::collections::BTreeMap<String, ViewInfo>,
    /// Every entity path of the blueprint store (containers, panels, view properties).
    pub blueprint_entities: std::collections::BTreeSet<String>,
    /// Each container's contents (blueprint paths), by container path (`container/<id>`).
    pub containers: std::collections::BTreeMap<String, Vec<String>>,
    /// The viewport's root container (`container/<id>`).
    pub root_container: Option<String>,
}

impl RecordingContents {
    /// The views the viewer lays out: those reachable from the viewport's root container.
    pub fn shown_views(&self) -> Vec<&ViewInfo> {
        let mut out = Vec::new();
        let mut todo: Vec<&str> = self.root_container.iter().map(String::as_str).collect();
        let mut seen = std::collections::BTreeSet::new();
        while let Some(node) = todo.pop() {
            if !seen.insert(node) {
                continue;
            }
            if let Some(v) = self.views.get(node) {
                out.push(v);
            }
            if let Some(children) = self.containers.get(node) {
                todo.extend(children.iter().map(String::as_str));
            }
        }
        out
    }
}

/// Reads the view fields and property names out of one blueprint chunk.
/// Every value of the component `id` (of type `C`) in `chunk`, as text.
fn strings<C: rerun::Component>(
    chunk: &rerun::log::Chunk,
    id: rerun::ComponentIdentifier,
    text: impl Fn(&C) -> String,
) -> Vec<String> {
    chunk
        .iter_component::<C>(id)
        .flat_map(|c| c.as_slice().iter().map(&text).collect::<Vec<_>>())
        .collect()
}

fn read_blueprint_chunk(out: &mut RecordingContents, chunk: &rerun::log::Chunk) {
    use rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint;
    use rerun::external::re_sdk_types::blueprint::components::{ViewClass, ViewOrigin};
    let path = chunk.entity_path().to_string();
    let path = path.trim_start_matches('/').to_string();
    out.blueprint_entities.insert(path.clone());
    read_layout(out, chunk, &path);
    let mut parts = path.splitn(3, '/');
    let (Some(paths::VIEW), Some(id)) = (parts.next(), parts.next()) else {
        return;
    };
    let view = out.views.entry(paths::view(id)).or_default();
    if let Some(property) = parts.next() {
        if property != paths::VIEW_CONTENTS && !view.properties.iter().any(|p| p == property) {
            view.properties.push(property.to_string());
        }
        return;
    }
    let last = |v: Vec<String>| v.into_iter().last();
    let class = strings::<ViewClass>(
        chunk,
        ViewBlueprint::descriptor_class_identifier().component,
        |v| v.0.to_string(),
    );
    let name = strings::<rerun::components::Name>(
        chunk,
        ViewBlueprint::descriptor_display_name().component,
        |v| v.0.to_string(),
    );
    let origin = strings::<ViewOrigin>(
        chunk,
        ViewBlueprint::descriptor_space_origin().component,
        |v| v.0.to_string(),
    );
    if let Some(c) = last(class) {
        view.class = c;
    }
    if let Some(n) = last(name) {
        view.name = n;
    }
    if let Some(o) = last(origin) {
        view.origin = o;
    }
}

/// Reads a container's contents or the viewport's root container out of a blueprint chunk.
fn read_layout(out: &mut RecordingContents, chunk: &rerun::log::Chunk, path: &str) {
    use rerun::external::re_sdk_types::blueprint::archetypes::{
        ContainerBlueprint, ViewportBlueprint,
    };
    use rerun::external::re_sdk_types::blueprint::components::{IncludedContent, RootContainer};
    if path.starts_with(&paths::container("")) {
        let contents: Vec<String> = chunk
            .iter_component::<IncludedContent>(ContainerBlueprint::descriptor_contents().component)
            .flat_map(|c| {
                c.as_slice()
                    .iter()
                    .map(|v| v.0.to_string().trim_start_matches('/').to_string())
                    .collect::<Vec<_>>()
            })
            .collect();
        if !contents.is_empty() {
            out.containers.insert(path.to_string(), contents);
        }
    } else if path == paths::VIEWPORT {
        let root = chunk
            .iter_component::<RootContainer>(
                ViewportBlueprint::descriptor_root_container().component,
            )
            .flat_map(|c| c.as_slice().to_vec())
            .last();
        if let Some(r) = root {
            let id = rerun::external::uuid::Uuid::from_bytes(r.0.bytes);
            out.root_container = Some(paths::container(id));
        }
    }
}

/// Decodes an `.rrd` file: the rows logged per entity path and the blueprint's views.
pub fn read_recording(path: &Path) -> Result<RecordingContents> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut out = RecordingContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| Error::invalid(path, "rrd", format!("cannot decode: {e}")))?;
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            let chunk = Chunk::from_arrow_msg(&arrow)
                .map_err(|e| Error::invalid(path, "rrd", format!("bad chunk: {e}")))?;
            if store.kind() == rerun::StoreKind::Blueprint {
                out.has_blueprint = true;
                read_blueprint_chunk(&mut out, &chunk);
                continue;
            }
            *out.rows_per_entity
                .entry(chunk.entity_path().to_string())
                .or_default() += chunk.num_rows();
        }
    }
    Ok(out)
}
