//! The library's error type. Every error that comes from the user's input names the file and the
//! field; the binary maps all of them to exit code 2.

use std::path::{Path, PathBuf};

/// Result alias used across the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong in cosim.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value in an input file is missing, malformed or impossible.
    #[error("{field}: {message} (in {})", path.display())]
    Invalid {
        /// The file the value came from.
        path: PathBuf,
        /// The field, as a dotted path (`trajectory.cruise_speed_mps`) or a URDF element.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// Several values in one input file are missing, malformed or impossible: every one of them,
    /// each with its field (one value gives [`Error::Invalid`]).
    #[error("{} problems:{} (in {})", problems.len(), list(problems), path.display())]
    Problems {
        /// The file the values came from.
        path: PathBuf,
        /// Each field and what is wrong with it, in the file's order.
        problems: Vec<FieldError>,
    },
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An output could not be written.
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The physics engine produced a state that must not be written into results.
    #[error("engine health: {message} at t = {time_s:.4} s")]
    EngineHealth {
        /// What was detected.
        message: String,
        /// Simulation time of the detection, s.
        time_s: f64,
    },
}

/// A bad value in one field of an input section, before the file it came from is known: the
/// field's dotted name within the section and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// The field, relative to its section (`cruise_speed_mps`, `points_m[3]`).
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

impl FieldError {
    /// A field error.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The [`Error::Invalid`] it is in the file `path`, under `section` (empty: top level).
    pub fn in_file(self, path: &Path, section: &str) -> Error {
        let field = if section.is_empty() {
            self.field
        } else if self.field.is_empty() {
            section.to_string()
        } else {
            format!("{section}.{}", self.field)
        };
        Error::invalid(path, field, self.message)
    }
}

/// `problems` one a line, indented.
fn list(problems: &[FieldError]) -> String {
    problems
        .iter()
        .map(|p| format!("\n  {}: {}", p.field, p.message))
        .collect()
}

impl Error {
    /// Every problem of the file `path` in one error: [`Error::Invalid`] for one,
    /// [`Error::Problems`] for more. `problems` must not be empty.
    pub fn problems(path: &Path, mut problems: Vec<FieldError>) -> Self {
        if problems.len() == 1 {
            let p = problems.remove(0);
            return Error::invalid(path, p.field, p.message);
        }
        Error::Problems {
            path: path.to_path_buf(),
            problems,
        }
    }

    /// An [`Error::Invalid`] for `field` of the file `path`.
    pub fn invalid(path: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            path: path.to_path_buf(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// An [`Error::Write`] for `path`.
    pub fn write(path: &Path, message: impl std::fmt::Display) -> Self {
        Error::Write {
            path: path.to_path_buf(),
            message: message.to_string(),
        }
    }
}

/// The largest text input cosim reads (a scenario, a URDF, a load-cell table, a sweep shard),
/// bytes: 64 MiB, a hundred times a large expanded URDF with its inertias (a few hundred kB).
pub(crate) const MAX_TEXT_INPUT_BYTES: u64 = 64 << 20;

/// The largest binary input cosim reads (a mesh), bytes: 512 MiB (a binary STL of about ten
/// million triangles).
pub(crate) const MAX_BINARY_INPUT_BYTES: u64 = 512 << 20;

/// Reads a whole text file of at most [`MAX_TEXT_INPUT_BYTES`], mapping every failure to
/// [`Error::Read`]; see [`read_bytes`] for what is refused before the file is opened.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bounded(path, MAX_TEXT_INPUT_BYTES)?;
    String::from_utf8(bytes).map_err(|e| Error::Read {
        path: path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "it is not UTF-8 text (at byte {})",
                e.utf8_error().valid_up_to()
            ),
        ),
    })
}

/// Reads a whole binary file of at most [`MAX_BINARY_INPUT_BYTES`].
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_bounded(path, MAX_BINARY_INPUT_BYTES)
}

/// Reads `path`, which must be a regular file (after links) of at most `max` bytes: a FIFO, a
/// device (`/dev/zero`) or a folder is refused before it is opened (opening a FIFO would
/// block), and the read stops past `max` whatever the file claims its size is.
fn read_bounded(path: &Path, max: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let fail = |source: std::io::Error| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    let refuse = |m: String| fail(std::io::Error::new(std::io::ErrorKind::InvalidInput, m));
    let meta = std::fs::metadata(path).map_err(fail)?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a folder"
        } else {
            "a FIFO, socket or device"
        };
        return Err(refuse(format!("it is {kind}, not a regular file")));
    }
    let too_big = || {
        refuse(format!(
            "it is larger than the {} MiB cosim reads",
            max >> 20
        ))
    };
    if meta.len() > max {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(fail)?
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() as u64 > max {
        return Err(too_big());
    }
    Ok(bytes)
}

thread_local! {
    /// Whether this thread is inside [`parse_guarded`] (its panics are a file's error, not news).
    static IN_GUARD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// How a guarded parse failed: with the parser's own error, or by a panic inside it (its
/// message).
pub(crate) enum Guarded<E> {
    Failed(E),
    Panicked(String),
}

/// Runs a parser of untrusted input so that a panic inside it, ours or a dependency's, becomes
/// an error of the input ([`Guarded::Panicked`] with the panic's message) instead of the
/// process's end; the default panic report is not printed for it (a panic hook installed once
/// stays quiet on a thread inside a guard and reports every other panic as before).
pub(crate) fn parse_guarded<T, E>(
    parse: impl FnOnce() -> std::result::Result<T, E>,
) -> std::result::Result<T, Guarded<E>> {
    static QUIET_HOOK: std::sync::Once = std::sync::Once::new();
    QUIET_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_GUARD.with(|g| g.get()) {
                previous(info);
            }
        }));
    });
    let was = IN_GUARD.with(|g| g.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(parse));
    IN_GUARD.with(|g| g.set(was));
    match result {
        Ok(r) => r.map_err(Guarded::Failed),
        Err(panic) => Err(Guarded::Panicked(
            panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".into()),
        )),
    }
}
