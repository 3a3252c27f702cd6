//! The one rule for every path a command writes, checked before any computation starts.
//!
//! Every command writes an output folder ([`OutDir`]); `findings` writes one Markdown file
//! ([`OutFile`]). cosim writes into, or replaces, only a folder it wrote itself (one that holds
//! the [`MARKER`] file as a regular file, not a link) or an empty or missing one, and replaces
//! only a file that begins with the header cosim gives it; anything else is refused unless
//! `--force` is given. Even with `--force` it never writes to `/` or a folder directly under it,
//! a mount point, the working folder, the home folder or one of their ancestors, an input of the
//! command (or a folder holding one, when the folder is replaced whole), or anything but a
//! folder, a regular file or a symbolic link (the link itself is replaced, never its target);
//! and it refuses up front a forced replacement of a folder it could not remove.

use std::path::{Component, Path, PathBuf};

use super::temps::Temp;
use crate::error::{Error, Result};

/// The marker file cosim writes into every output folder it creates.
pub(crate) const MARKER: &str = ".cosim-output";

/// Longest file name most file systems accept, bytes.
const NAME_MAX_BYTES: usize = 255;

/// An output folder that passed [`OutDir::check`]: an absolute path with a plain last name,
/// and the command's inputs, which no output may overwrite.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutDir {
    path: PathBuf,
    inputs: Vec<PathBuf>,
}

/// How an output folder is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The folder is replaced as a whole (`run`): nothing of the previous one survives.
    Replace,
    /// Files are added to the folder, each replacing its namesake (`sweep`'s shards go into
    /// one folder, `check`'s reports, `bench`'s figures).
    Add,
}

fn refuse(path: &Path, why: impl std::fmt::Display) -> Error {
    Error::write(path, format!("refusing to write there: {why}"))
}

/// `path` made absolute, with its existing parent resolved (symbolic links, `..`), and its last
/// name, which must be a plain name (not `.`, `..` or `/`) of at most 255 bytes.
pub(super) fn resolve(path: &Path) -> Result<PathBuf> {
    let last = path.components().next_back();
    let name = match last {
        Some(Component::Normal(n)) => n.to_owned(),
        _ => {
            return Err(refuse(
                path,
                "the path must end in a plain name (not '.', '..' or '/')",
            ));
        }
    };
    if path.as_os_str().to_string_lossy().ends_with("/.") {
        return Err(refuse(path, "the path must not end in '/.'"));
    }
    if name.len() > NAME_MAX_BYTES {
        return Err(refuse(
            path,
            format!(
                "the name is {} bytes long, above the {NAME_MAX_BYTES}-byte limit of file names",
                name.len()
            ),
        ));
    }
    let abs = std::path::absolute(path).map_err(|e| Error::write(path, e))?;
    let parent = abs
        .parent()
        .ok_or_else(|| refuse(path, "no parent folder"))?;
    let parent = match parent.canonicalize() {
        Ok(p) => p,
        Err(_) if !parent.exists() => parent.to_path_buf(),
        Err(e) => return Err(Error::write(parent, e)),
    };
    Ok(parent.join(name))
}

/// Whether `dir` is a folder on another device than its parent (a mount point).
#[cfg(unix)]
fn is_mount_point(dir: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let (Ok(d), Some(Ok(p))) = (
        std::fs::symlink_metadata(dir),
        dir.parent().map(std::fs::metadata),
    ) else {
        return false;
    };
    d.is_dir() && d.dev() != p.dev()
}

#[cfg(not(unix))]
fn is_mount_point(_: &Path) -> bool {
    false
}

/// Whether `dir` holds the marker (a regular file, not a link), or nothing at all.
fn written_by_cosim(dir: &Path) -> bool {
    if std::fs::symlink_metadata(dir.join(MARKER)).is_ok_and(|m| m.is_file()) {
        return true;
    }
    std::fs::read_dir(dir).is_ok_and(|mut it| it.next().is_none())
}

/// The first folder under `dir` (itself included, links not followed) from which this process
/// may not remove entries, if any: a forced replacement would stop half-way there.
fn first_unremovable(dir: &Path) -> Option<PathBuf> {
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if !crate::os::may_change_folder(&d) {
            return Some(d);
        }
        let Ok(entries) = std::fs::read_dir(&d) else {
            return Some(d);
        };
        for e in entries.flatten() {
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(e.path());
            }
        }
    }
    None
}

/// The refusals every written path shares: the working or home folder or an ancestor, a
/// top-level folder, a mount point.
fn protected(path: &Path, target: &Path) -> Result<()> {
    let refused = |why: &str| Err(refuse(path, why));
    if let Ok(cwd) = std::env::current_dir().and_then(|c| c.canonicalize())
        && cwd.starts_with(target)
    {
        return refused("it is the working folder or one of its ancestors");
    }
    if let Some(home) = std::env::var_os("HOME").and_then(|h| PathBuf::from(h).canonicalize().ok())
        && home.starts_with(target)
    {
        return refused("it is the home folder or one of its ancestors");
    }
    if target.parent().is_some_and(|p| p.parent().is_none()) {
        return refused("it is a top-level folder of the file system");
    }
    if is_mount_point(target) {
        return refused("it is a mount point");
    }
    Ok(())
}

/// The inputs, canonical where they exist.
fn canonical_inputs(inputs: &[&Path]) -> Vec<PathBuf> {
    inputs
        .iter()
        .map(|i| i.canonicalize().unwrap_or_else(|_| i.to_path_buf()))
        .collect()
}

impl OutDir {
    /// Checks that a command's outputs may go to the folder `path` in `mode`; `inputs` are the
    /// command's input files.
    pub fn check(path: &Path, mode: Mode, force: bool, inputs: &[&Path]) -> Result<OutDir> {
        let target = resolve(path)?;
        protected(path, &target)?;
        let inputs = canonical_inputs(inputs);
        let resolved = canonical_inputs(&[&target]).remove(0);
        if inputs.contains(&resolved) {
            return Err(refuse(path, "it is an input of this command"));
        }
        if mode == Mode::Replace
            && let Some(i) = inputs.iter().find(|i| i.starts_with(&target))
        {
            return Err(refuse(
                path,
                format!("it holds the input file {}", i.display()),
            ));
        }
        let out = OutDir {
            path: target.clone(),
            inputs,
        };
        let Ok(meta) = std::fs::symlink_metadata(&target) else {
            return Ok(out);
        };
        let kind = meta.file_type();
        let ours = kind.is_dir() && written_by_cosim(&target);
        if !(kind.is_dir() || kind.is_file() || kind.is_symlink()) {
            return Err(refuse(path, "it is neither a folder nor a regular file"));
        }
        if !ours && !force {
            let what = if kind.is_dir() {
                format!("the folder was not written by cosim (no {MARKER} file in it)")
            } else {
                "it is an existing file, not a folder cosim wrote".into()
            };
            return Err(refuse(
                path,
                format!("{what}; remove it, choose another --out, or pass --force to replace it"),
            ));
        }
        if mode == Mode::Add && !kind.is_dir() {
            return Err(refuse(
                path,
                "it exists and is not a folder; remove it or choose another --out",
            ));
        }
        if mode == Mode::Replace
            && kind.is_dir()
            && let Some(d) = first_unremovable(&target)
        {
            return Err(refuse(
                path,
                format!(
                    "cosim may not remove what is in {} (no write permission), so it could not \
                     replace the folder; choose another --out",
                    d.display()
                ),
            ));
        }
        Ok(out)
    }

    /// The resolved path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replaces the folder as a whole by what `fill` writes into a fresh temporary folder
    /// beside it (with the [`MARKER`]): if `fill` fails, or a signal comes, the previous folder
    /// is untouched and no temporary is left.
    pub fn replace(&self, fill: impl FnOnce(&Staging) -> Result<()>) -> Result<()> {
        let parent = self.path.parent().unwrap_or(Path::new("."));
        let created = first_missing(parent);
        std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
        let result = self.replace_under(parent, fill);
        if result.is_err()
            && let Some(top) = created
        {
            remove_created(parent, &top);
        }
        result
    }

    /// [`Self::replace`] once `parent` exists.
    fn replace_under(
        &self,
        parent: &Path,
        fill: impl FnOnce(&Staging) -> Result<()>,
    ) -> Result<()> {
        let dir = &self.path;
        let tmp = Temp::new_in(parent, "partial");
        let t = tmp.path();
        std::fs::create_dir(t).map_err(|e| Error::write(t, e))?;
        write_marker(t, dir)?;
        fill(&Staging { tmp: t, shown: dir })?;
        let old = Temp::new_in(parent, "old");
        tmp.commit(|t| {
            let replacing = std::fs::symlink_metadata(dir).is_ok();
            if replacing {
                std::fs::rename(dir, old.path()).map_err(|e| Error::write(dir, e))?;
            }
            if let Err(e) = std::fs::rename(t, dir) {
                if replacing {
                    // Put the previous output back.
                    let _ = std::fs::rename(old.path(), dir);
                }
                return Err(Error::write(dir, e));
            }
            Ok(())
        })
        // `old` is removed when it drops here.
    }

    /// Adds what `fill` writes into a fresh temporary folder to the folder (created with the
    /// [`MARKER`] if missing), each file renamed onto its namesake; a file that is one of the
    /// command's inputs is refused before anything moves.
    /// A folder this call created is removed again when it fails (with the folders above it it
    /// created): a failed command leaves no empty folder behind.
    pub fn add(&self, fill: impl FnOnce(&Staging) -> Result<()>) -> Result<()> {
        let dir = &self.path;
        let created = first_missing(dir);
        std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
        let result = self.add_into(fill);
        if result.is_err()
            && let Some(top) = created
        {
            remove_created(dir, &top);
        }
        result
    }

    /// [`Self::add`] once the folder exists.
    fn add_into(&self, fill: impl FnOnce(&Staging) -> Result<()>) -> Result<()> {
        let dir = &self.path;
        let tmp = Temp::new_in(dir, "partial");
        let t = tmp.path();
        std::fs::create_dir(t).map_err(|e| Error::write(t, e))?;
        fill(&Staging { tmp: t, shown: dir })?;
        let mut names: Vec<_> = std::fs::read_dir(t)
            .map_err(|e| Error::write(t, e))?
            .flatten()
            .map(|e| e.file_name())
            .collect();
        names.sort();
        for name in &names {
            let target = dir.join(name);
            let target = target.canonicalize().unwrap_or(target);
            if self.inputs.contains(&target) {
                return Err(refuse(
                    &dir.join(name),
                    "it is an input of this command; choose another --out",
                ));
            }
            if std::fs::symlink_metadata(dir.join(name)).is_ok_and(|m| m.is_dir()) {
                return Err(refuse(&dir.join(name), "it is an existing folder"));
            }
        }
        ensure_marker(dir)?;
        tmp.commit(|t| {
            for name in &names {
                let to = dir.join(name);
                std::fs::rename(t.join(name), &to).map_err(|e| Error::write(&to, e))?;
            }
            let _ = std::fs::remove_dir(t);
            Ok(())
        })
    }
}

/// The topmost of `dir` and its ancestors that does not exist yet (the first folder
/// `create_dir_all(dir)` would create), if any.
fn first_missing(dir: &Path) -> Option<PathBuf> {
    let mut missing = None;
    let mut at = Some(dir);
    while let Some(d) = at {
        if d.as_os_str().is_empty() || std::fs::symlink_metadata(d).is_ok() {
            break;
        }
        missing = Some(d.to_path_buf());
        at = d.parent();
    }
    missing
}

/// Removes the folders a failed command created, `dir` and its ancestors up to `top`, each only
/// if it is empty (or holds nothing but the [`MARKER`] this command wrote).
fn remove_created(dir: &Path, top: &Path) {
    let only_marker = std::fs::read_dir(dir).is_ok_and(|entries| {
        let names: Vec<_> = entries.flatten().map(|e| e.file_name()).collect();
        names.len() == 1 && names[0] == MARKER
    });
    if only_marker {
        let _ = std::fs::remove_file(dir.join(MARKER));
    }
    let mut at = Some(dir);
    while let Some(d) = at {
        if std::fs::remove_dir(d).is_err() || d == top {
            break;
        }
        at = d.parent();
    }
}

/// The temporary folder a command writes its outputs into, before they move into place.
#[derive(Debug)]
pub struct Staging<'a> {
    tmp: &'a Path,
    shown: &'a Path,
}

impl Staging<'_> {
    /// The temporary folder (for writers that take a path).
    pub fn path(&self) -> &Path {
        self.tmp
    }

    /// The path of `name` in the temporary folder.
    pub fn join(&self, name: &str) -> PathBuf {
        self.tmp.join(name)
    }

    /// The final path of `name`, for messages.
    pub fn shown(&self, name: &str) -> PathBuf {
        self.shown.join(name)
    }

    /// Writes the file `name`; an error names its final path.
    pub fn write(&self, name: &str, body: impl AsRef<[u8]>) -> Result<()> {
        std::fs::write(self.join(name), body).map_err(|e| Error::write(&self.shown(name), e))
    }
}

/// Writes the [`MARKER`] into `dir` unless it holds it as a regular file; whatever else has
/// its name (a link, which is never followed) is removed first.
fn ensure_marker(dir: &Path) -> Result<()> {
    let marker = dir.join(MARKER);
    match std::fs::symlink_metadata(&marker) {
        Ok(m) if m.is_file() => return Ok(()),
        Ok(m) if m.is_dir() => {
            return Err(refuse(
                &marker,
                "it is a folder, where cosim keeps its marker file",
            ));
        }
        Ok(_) => std::fs::remove_file(&marker).map_err(|e| Error::write(&marker, e))?,
        Err(_) => {}
    }
    write_marker(dir, dir)
}

/// Writes the [`MARKER`] into `folder` (standing for `shown` in messages).
fn write_marker(folder: &Path, shown: &Path) -> Result<()> {
    std::fs::write(
        folder.join(MARKER),
        b"written by cosim; cosim writes into or replaces only folders holding this file\n",
    )
    .map_err(|e| Error::write(&shown.join(MARKER), e))
}

/// A single output file that passed [`OutFile::check`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct OutFile {
    path: PathBuf,
}

impl OutFile {
    /// Checks that a command's one output file may be written at `path`: a plain name, not one
    /// of `inputs` under any name, not a folder or special file, and, if it exists, a file that
    /// begins with `header` (the text cosim starts it with) unless `force`.
    pub(crate) fn check(
        path: &Path,
        header: &str,
        force: bool,
        inputs: &[&Path],
    ) -> Result<OutFile> {
        let target = resolve(path)?;
        protected(path, &target)?;
        let out = canonical_inputs(&[&target]).remove(0);
        if let Some(i) = canonical_inputs(inputs).iter().find(|i| **i == out) {
            return Err(refuse(
                path,
                format!("it is an input of this command ({})", i.display()),
            ));
        }
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.is_dir() => Err(refuse(path, "it is an existing folder, not a file")),
            Ok(m) if !(m.is_file() || m.file_type().is_symlink()) => {
                Err(refuse(path, "it is neither a regular file nor a link"))
            }
            Ok(_) if !force && !begins_with(&target, header) => Err(refuse(
                path,
                format!(
                    "the file was not written by cosim (it does not begin with {header:?}); \
                     remove it, choose another --out, or pass --force to replace it"
                ),
            )),
            _ => Ok(OutFile { path: target }),
        }
    }

    /// Writes `body` through a temporary sibling and a rename (creating the parent folder): a
    /// failure or a signal never leaves a half-written file or a temporary behind.
    /// Folders it created for the file are removed again when the write fails.
    pub(crate) fn write(&self, body: impl AsRef<[u8]>) -> Result<()> {
        let path = &self.path;
        let parent = path.parent().unwrap_or(Path::new("."));
        let created = first_missing(parent);
        std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
        let result = {
            let tmp = Temp::new_in(parent, "partial");
            std::fs::write(tmp.path(), body)
                .map_err(|e| Error::write(path, e))
                .and_then(|()| {
                    tmp.commit(|t| std::fs::rename(t, path).map_err(|e| Error::write(path, e)))
                })
        };
        if result.is_err()
            && let Some(top) = created
        {
            remove_created(parent, &top);
        }
        result
    }
}

/// A Markdown file a command appends to (`check --summary-md`, for example a CI job summary):
/// appending never takes a byte of what is there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct AppendFile {
    path: PathBuf,
}

impl AppendFile {
    /// Checks that `path` may be appended to: a plain name, not one of `inputs`, and a regular
    /// file (after links) if it exists, not a folder, FIFO or device.
    pub(crate) fn check(path: &Path, inputs: &[&Path]) -> Result<AppendFile> {
        let target = resolve(path)?;
        protected(path, &target)?;
        let out = canonical_inputs(&[&target]).remove(0);
        if canonical_inputs(inputs).contains(&out) {
            return Err(refuse(path, "it is an input of this command"));
        }
        match std::fs::metadata(&target) {
            Ok(m) if !m.is_file() => Err(refuse(
                path,
                "it exists and is not a regular file (a folder, FIFO or device)",
            )),
            _ => Ok(AppendFile { path: target }),
        }
    }

    /// Appends `body`, creating the file (and its folder) if missing.
    pub(crate) fn append(&self, body: &str) -> Result<()> {
        use std::io::Write;
        let path = &self.path;
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
        }
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .and_then(|mut f| {
                // A file whose last line has no newline would glue the first appended line
                // onto it.
                if !ends_with_newline_or_empty(path) {
                    f.write_all(b"\n")?;
                }
                f.write_all(body.as_bytes())
            })
            .map_err(|e| Error::write(path, e))
    }
}

/// Whether the file at `path` is empty (or absent) or its last byte is a newline.
fn ends_with_newline_or_empty(path: &Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(path) else {
        return true;
    };
    let mut last = [0u8; 1];
    match f.seek(SeekFrom::End(-1)) {
        Ok(_) => f.read_exact(&mut last).map_or(true, |()| last[0] == b'\n'),
        Err(_) => true,
    }
}

/// Whether the regular file at `path` begins with `header` (a link is not followed).
fn begins_with(path: &Path, header: &str) -> bool {
    use std::io::Read;
    if !std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut head = vec![0; header.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|()| head == header.as_bytes())
}
