//! Reads an `.rrd` back with rerun's own decoder (for the tests): the rows logged per entity
//! path, and the blueprint's views, containers and panels.

use std::path::Path;

use super::paths;
use crate::error::{Error, Result};

/// One view of a recording's blueprint, read back.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct ViewInfo {
    /// The viewer's class (`3D`, `2D`, `TimeSeries`, `TextDocument`).
    pub(super) class: String,
    /// Display name.
    pub(super) name: String,
    /// Space origin (the view shows `$origin/**`).
    pub(super) origin: String,
    /// The property archetypes set on it (`EyeControls3D`, `PlotLegend`, ...).
    pub(super) properties: Vec<String>,
}

impl ViewInfo {
    /// Whether the view shows entity `path` (`$origin/**`).
    pub(super) fn covers(&self, path: &str) -> bool {
        let origin = self.origin.trim_matches('/');
        let path = path.trim_start_matches('/');
        origin.is_empty() || path == origin || path.starts_with(&format!("{origin}/"))
    }
}

/// What a recording holds, read back with rerun's own decoder.
#[derive(Debug, Clone, Default)]
pub(super) struct RecordingContents {
    /// Rows per entity path of the recording store (not the blueprint).
    pub(super) rows_per_entity: std::collections::BTreeMap<String, usize>,
    /// Whether a blueprint store was found.
    pub(super) has_blueprint: bool,
    /// The blueprint's views, by blueprint path (`view/<id>`).
    pub(super) views: std::collections::BTreeMap<String, ViewInfo>,
    /// Every entity path of the blueprint store (containers, panels, view properties).
    pub(super) blueprint_entities: std::collections::BTreeSet<String>,
    /// Each container's contents (blueprint paths), by container path (`container/<id>`).
    pub(super) containers: std::collections::BTreeMap<String, Vec<String>>,
    /// The viewport's root container (`container/<id>`).
    pub(super) root_container: Option<String>,
}

impl RecordingContents {
    /// The views the viewer lays out: those reachable from the viewport's root container.
    pub(super) fn shown_views(&self) -> Vec<&ViewInfo> {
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
pub(super) fn read_recording(path: &Path) -> Result<RecordingContents> {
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
