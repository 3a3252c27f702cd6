//! The state of one URDF's conversion into a [`Robot`](crate::model::Robot): the parsed file,
//! where its meshes resolve and what its check repaired. Its methods live beside their jobs
//! (`tree`, `wheels`, `casters`, `assemble`, …), each file `impl Converter`.

use std::path::{Path, PathBuf};

use super::problems::{Folded, Repairs};
use crate::error::Error;

pub(super) struct Converter<'a> {
    pub(super) path: &'a Path,
    pub(super) urdf: &'a urdf_rs::Robot,
    pub(super) roots: Vec<PathBuf>,
    /// The light links repaired before (see `problems`).
    pub(super) repairs: Repairs,
    /// The links whose own inertia is invalid, judged with the body they fold into.
    pub(super) folded: Vec<Folded>,
    /// The zero-size collisions left out, in words.
    pub(super) empty_collisions: Vec<String>,
}

impl Converter<'_> {
    pub(super) fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::invalid(self.path, field, message)
    }

    /// The URDF's folder, where relative mesh paths resolve.
    pub(super) fn urdf_dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }
}
