//! Which output paths cosim may replace, checked before any computation starts.
//!
//! A run's folder is replaced as a whole. cosim replaces only a folder it wrote itself (one that
//! holds the [`MARKER`] file) or an empty one; anything else is refused unless `--force` is
//! given. Even with `--force` it never replaces `/` or a folder directly under it, a mount
//! point, the working folder, the home folder or one of their ancestors, a folder that holds one
//! of the run's input files, or anything but a folder, a regular file or a symbolic link (the
//! link itself is replaced, never its target).

use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

/// The marker file cosim writes into every output folder it creates.
pub(crate) const MARKER: &str = ".cosim-output";

/// Longest file name most file systems accept, bytes.
const NAME_MAX_BYTES: usize = 255;

/// An output folder that passed [`OutDir::check`]: an absolute path with a plain last name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutDir {
    path: PathBuf,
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

/// Whether `dir` holds the marker, or nothing at all.
fn written_by_cosim(dir: &Path) -> bool {
    if dir.join(MARKER).is_file() {
        return true;
    }
    std::fs::read_dir(dir).is_ok_and(|mut it| it.next().is_none())
}

impl OutDir {
    /// Checks that the run's outputs may replace `path`; `inputs` are the run's input files.
    pub fn check(path: &Path, force: bool, inputs: &[&Path]) -> Result<OutDir> {
        let target = resolve(path)?;
        let protected = |why: &str| Err(refuse(path, why));
        if let Ok(cwd) = std::env::current_dir().and_then(|c| c.canonicalize())
            && cwd.starts_with(&target)
        {
            return protected("it is the working folder or one of its ancestors");
        }
        if let Some(home) =
            std::env::var_os("HOME").and_then(|h| PathBuf::from(h).canonicalize().ok())
            && home.starts_with(&target)
        {
            return protected("it is the home folder or one of its ancestors");
        }
        if target.parent().is_some_and(|p| p.parent().is_none()) {
            return protected("it is a top-level folder of the file system");
        }
        if is_mount_point(&target) {
            return protected("it is a mount point");
        }
        for input in inputs {
            if let Ok(i) = input.canonicalize()
                && i.starts_with(&target)
            {
                return Err(refuse(
                    path,
                    format!("it holds the input file {}", input.display()),
                ));
            }
        }
        let Ok(meta) = std::fs::symlink_metadata(&target) else {
            return Ok(OutDir { path: target });
        };
        let kind = meta.file_type();
        let replaceable = if kind.is_dir() {
            force || written_by_cosim(&target)
        } else if kind.is_file() || kind.is_symlink() {
            force
        } else {
            return protected("it is neither a folder nor a regular file");
        };
        if !replaceable {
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
        Ok(OutDir { path: target })
    }

    /// The resolved path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Checks, before any computation, that a single output file may be written at `path`: a plain
/// name, not an existing folder or special file (an existing regular file is replaced).
pub(crate) fn check_out_file(path: &Path) -> Result<PathBuf> {
    let target = resolve(path)?;
    match std::fs::symlink_metadata(&target) {
        Ok(m) if m.is_dir() => Err(refuse(path, "it is an existing folder, not a file")),
        Ok(m) if !(m.is_file() || m.file_type().is_symlink()) => {
            Err(refuse(path, "it is neither a regular file nor a link"))
        }
        _ => Ok(target),
    }
}

/// [`check_out_file`], before any computation, for a command's single output file, which must
/// not be one of the command's `inputs` under any name.
pub(crate) fn check_out_file_against(path: &Path, inputs: &[PathBuf]) -> Result<PathBuf> {
    let target = check_out_file(path)?;
    if let Ok(out) = std::fs::canonicalize(&target) {
        for input in inputs {
            if std::fs::canonicalize(input).is_ok_and(|i| i == out) {
                return Err(refuse(
                    path,
                    format!("it is an input of this command ({})", input.display()),
                ));
            }
        }
    }
    Ok(target)
}

/// Checks, before any computation, a folder that outputs are written into file by file (a
/// sweep's or a check's: other files in it are left alone): a plain name, and a folder if it
/// exists.
pub(crate) fn check_out_folder(path: &Path) -> Result<()> {
    let target = resolve(path)?;
    match std::fs::metadata(&target) {
        Ok(m) if !m.is_dir() => Err(refuse(path, "it exists and is not a folder")),
        _ => Ok(()),
    }
}
