//! The default blueprint, logged archetype by archetype into a blueprint store.
//!
//! rerun 0.36's Rust `Blueprint` builder lays out containers and views but cannot set a view's
//! properties (the 3D eye, 2D bounds, plot legends, axis ranges); the viewer reads those from
//! `view/<id>/<Archetype>` in the blueprint store, so this module logs the whole blueprint
//! itself, with the same entity layout the builder uses, and sends it with the recording.

use super::paths;
use rerun::external::re_log_types::{BlueprintActivationCommand, LogMsg};
use rerun::external::re_sdk_types::blueprint::archetypes as bp;
use rerun::external::re_sdk_types::blueprint::components as bpc;
use rerun::external::uuid::Uuid;
use rerun::{AsComponents, RecordingStream, RecordingStreamBuilder, RecordingStreamResult};

/// Container kinds, as the viewer names them.
pub(super) use bpc::ContainerKind;

/// High bits of every id in this blueprint (ids are deterministic, so two runs of one scenario
/// write the same blueprint).
const ID_PREFIX: u64 = 0xc051_0000_0000_0012;

/// A blueprint under construction: a memory blueprint stream and an id counter.
pub(super) struct BlueprintLog {
    stream: RecordingStream,
    storage: rerun::sink::MemorySinkStorage,
    next_id: u64,
}

/// One view: its class (`3D`, `2D`, `TimeSeries`, `TextDocument`), name, origin and the
/// property archetypes (logged at `view/<id>/<archetype short name>`).
pub(super) struct ViewSpec<'a> {
    /// The viewer's class identifier.
    pub class: &'static str,
    /// Display name.
    pub name: &'a str,
    /// Space origin; the view shows `$origin/**`.
    pub origin: &'a str,
    /// View properties.
    pub properties: Vec<Box<dyn AsComponents>>,
}

impl BlueprintLog {
    /// A new, empty blueprint for application `app_id`.
    pub(super) fn new(app_id: &'static str) -> RecordingStreamResult<Self> {
        let (stream, storage) = RecordingStreamBuilder::new(app_id)
            .recording_id(rerun::external::re_log_types::RecordingId::random())
            .blueprint()
            .memory()?;
        // The viewer identifies blueprint data by this timeline.
        stream.set_time_sequence("blueprint", 0);
        Ok(BlueprintLog {
            stream,
            storage,
            next_id: 1,
        })
    }

    fn id(&mut self) -> Uuid {
        self.next_id += 1;
        Uuid::from_u64_pair(ID_PREFIX, self.next_id)
    }

    /// Logs a view; returns its blueprint path (`view/<id>`).
    pub(super) fn view(&mut self, spec: ViewSpec<'_>) -> RecordingStreamResult<String> {
        let path = paths::view(self.id());
        self.stream.log(
            paths::view_property(&path, paths::VIEW_CONTENTS),
            &bp::ViewContents::new([bpc::QueryExpression("$origin/**".into())]),
        )?;
        self.stream.log(
            path.clone(),
            &bp::ViewBlueprint::new(bpc::ViewClass(spec.class.into()))
                .with_display_name(spec.name)
                .with_space_origin(spec.origin),
        )?;
        for property in &spec.properties {
            let batches = property.as_serialized_batches();
            let Some(archetype) = batches.iter().find_map(|b| b.descriptor.archetype) else {
                continue;
            };
            self.stream.log_serialized_batches(
                paths::view_property(&path, archetype.short_name()),
                false,
                batches,
            )?;
        }
        Ok(path)
    }

    /// Logs a container of `children` (blueprint paths) with layout `shares` (columns of a
    /// horizontal container, rows of a vertical one; empty for even shares); returns its path.
    pub(super) fn container(
        &mut self,
        kind: ContainerKind,
        name: &str,
        children: &[String],
        shares: &[f32],
    ) -> RecordingStreamResult<String> {
        let path = paths::container(self.id());
        let mut arch = bp::ContainerBlueprint::new(kind)
            .with_display_name(name)
            .with_contents(
                children
                    .iter()
                    .map(|c| bpc::IncludedContent(c.as_str().into())),
            );
        if !shares.is_empty() {
            arch = match kind {
                ContainerKind::Horizontal => {
                    arch.with_col_shares(shares.iter().map(|&s| bpc::ColumnShare(s.into())))
                }
                _ => arch.with_row_shares(shares.iter().map(|&s| bpc::RowShare(s.into()))),
            };
        }
        if kind == ContainerKind::Tabs
            && let Some(first) = children.first()
        {
            arch = arch.with_active_tab(bpc::ActiveTab(first.as_str().into()));
        }
        self.stream.log(path.clone(), &arch)?;
        Ok(path)
    }

    /// Logs the viewport (rooted at container `root`) and the three panels, then sends the
    /// blueprint to `rec` as its active and default blueprint.
    pub(super) fn send(
        self,
        rec: &RecordingStream,
        root: &str,
        panels: Panels,
    ) -> RecordingStreamResult<()> {
        let root_id = root
            .rsplit('/')
            .next()
            .and_then(|s| Uuid::parse_str(s).ok())
            .expect("a container path made by BlueprintLog");
        self.stream.log(
            paths::VIEWPORT,
            &bp::ViewportBlueprint::new()
                .with_root_container(bpc::RootContainer(root_id.into()))
                .with_auto_layout(false)
                .with_auto_views(false),
        )?;
        self.stream.log(
            paths::PANELS[0],
            &bp::PanelBlueprint::new().with_state(panels.blueprint),
        )?;
        self.stream.log(
            paths::PANELS[1],
            &bp::PanelBlueprint::new().with_state(panels.selection),
        )?;
        self.stream.log(paths::PANELS[2], &panels.time)?;
        let msgs: Vec<LogMsg> = self.storage.take();
        let Some(blueprint_id) = msgs.first().map(|m| m.store_id().clone()) else {
            return Ok(());
        };
        rec.send_blueprint(
            msgs,
            BlueprintActivationCommand {
                blueprint_id,
                make_active: true,
                make_default: true,
            },
        );
        Ok(())
    }
}

/// The states of the viewer's side panels.
pub(super) struct Panels {
    /// The blueprint (and sources) panel on the left.
    pub blueprint: bpc::PanelState,
    /// The selection panel on the right.
    pub selection: bpc::PanelState,
    /// The time panel at the bottom, with its timeline and play state.
    pub time: bp::TimePanelBlueprint,
}
