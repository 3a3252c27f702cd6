//! The only module that runs xacro: a robot file that needs expansion (a `.xacro` name, or a
//! `xacro:` element / `${...}` / `$(...)` outside comments) is expanded by the real xacro (ROS's
//! own implementation, `pip install xacro`), run as a subprocess.
//!
//! - The executable: `COSIM_XACRO` (a path) if set, else `xacro` on `PATH`; without it the load
//!   is refused (exit 2) with the install command.
//! - `$(find PKG)`: PyPI's xacro asks `ament_index_python` (which PyPI does not carry) for the
//!   package's share folder. cosim puts a stand-in of that module ahead of `PYTHONPATH`, in a
//!   temporary folder removed after the run, which looks `PKG` up in the package roots the mesh
//!   resolver uses (`--package-path`, `[robot] package_path`, `ROS_PACKAGE_PATH`,
//!   `AMENT_PREFIX_PATH`'s `share` folders) by the same rule: `ROOT/PKG`, or a root that is
//!   itself the folder `PKG`. A ROS environment works as it is (its prefixes are among the roots).
//! - Arguments are given as `name:=value` after the file, in name order.
//! - A failure (xacro's exit code not 0) is the file's error carrying xacro's message; what
//!   xacro prints on success (deprecation notes) is passed on as warnings.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicU32, Ordering};

use crate::error::{Error, MAX_TEXT_INPUT_BYTES, Result};

/// The environment variable naming the xacro executable (default: `xacro` on `PATH`).
pub(super) const XACRO_ENV: &str = "COSIM_XACRO";

/// The environment variable through which the stand-in `ament_index_python` gets the roots.
const ROOTS_ENV: &str = "COSIM_XACRO_PACKAGE_ROOTS";

/// The one command that installs xacro.
pub(super) const INSTALL: &str = "pip install xacro";

/// Whether `path` needs xacro by its name (`robot.urdf.xacro`, `robot.xacro`).
pub(super) fn named_xacro(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
}

/// The xacro executable: `COSIM_XACRO`, else the first `xacro` on `PATH`.
fn executable() -> Option<PathBuf> {
    if let Some(given) = std::env::var_os(XACRO_ENV).filter(|v| !v.is_empty()) {
        return Some(PathBuf::from(given));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("xacro"))
        .find(|f| f.is_file())
}

/// The stand-in `ament_index_python` (`packages.py`): `get_package_share_directory(PKG)` by the
/// mesh resolver's rule over the roots in `COSIM_XACRO_PACKAGE_ROOTS`.
const STAND_IN: &str = r#"# cosim's stand-in for ROS's ament_index_python: $(find PKG) in the package roots cosim
# resolves meshes in (--package-path, [robot] package_path, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
import os


class PackageNotFoundError(KeyError):
    pass


def _roots():
    return [r for r in os.environ.get("COSIM_XACRO_PACKAGE_ROOTS", "").split(os.pathsep) if r]


def get_package_share_directory(package_name, print_warning=True):
    plain = package_name and os.sep not in package_name and package_name not in (".", "..")
    if plain:
        for root in _roots():
            folder = os.path.join(root, package_name)
            if os.path.isdir(folder):
                return folder
            if os.path.basename(os.path.normpath(root)) == package_name and os.path.isdir(root):
                return root
    raise PackageNotFoundError(
        "package '%s' not found in cosim's package roots [%s] (give --package-path DIR, "
        "[robot] package_path, or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH)"
        % (package_name, ", ".join(_roots()))
    )


def get_package_prefix(package_name):
    return os.path.dirname(os.path.dirname(get_package_share_directory(package_name)))
"#;

/// A temporary folder holding the stand-in module, removed on drop.
struct StandIn(PathBuf);

impl StandIn {
    fn create() -> std::io::Result<StandIn> {
        static N: AtomicU32 = AtomicU32::new(0);
        let dir = std::env::temp_dir().join(format!(
            "cosim-xacro-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let guard = StandIn(dir);
        let module = guard.0.join("ament_index_python");
        std::fs::create_dir_all(&module)?;
        std::fs::write(module.join("packages.py"), STAND_IN)?;
        std::fs::write(
            module.join("__init__.py"),
            "from .packages import PackageNotFoundError, get_package_prefix, get_package_share_directory  # noqa: F401\n",
        )?;
        Ok(guard)
    }
}

impl Drop for StandIn {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `PYTHONPATH` with `first` ahead of what it was.
fn python_path(first: &Path) -> std::result::Result<OsString, std::env::JoinPathsError> {
    let old = std::env::var_os("PYTHONPATH").unwrap_or_default();
    let rest = std::env::split_paths(&old).filter(|p| !p.as_os_str().is_empty());
    std::env::join_paths(std::iter::once(first.to_path_buf()).chain(rest))
}

/// The text of `path` expanded by xacro, with `$(find PKG)` looked up in `roots` and the
/// arguments `args` (`name:=value`, in the order given: the last of a name wins). `why` says
/// what made the file need xacro (for the message when there is no xacro). Also returns what
/// xacro printed on stderr (warnings), one entry a line.
pub(super) fn expand(
    path: &Path,
    why: &str,
    roots: &[PathBuf],
    args: &[(String, String)],
) -> Result<(String, Vec<String>)> {
    let refuse = |message: String| Error::invalid(path, "robot", message);
    let Some(xacro) = executable() else {
        return Err(refuse(format!(
            "this file needs xacro ({why}) and no `xacro` was found on PATH (nor in {XACRO_ENV}): install it with `{INSTALL}`"
        )));
    };
    for (name, _) in args {
        if name.is_empty() || name.contains(":=") || name.chars().any(char::is_whitespace) {
            return Err(refuse(format!(
                "xacro argument name '{name}' is not a plain name (give NAME:=VALUE)"
            )));
        }
    }
    let stand_in = StandIn::create().map_err(|e| {
        refuse(format!(
            "cannot write the package index stand-in for xacro in {}: {e}",
            std::env::temp_dir().display()
        ))
    })?;
    let python_path = python_path(&stand_in.0)
        .map_err(|e| refuse(format!("PYTHONPATH with the stand-in: {e}")))?;
    // Absolute: xacro resolves an include relative to the including file's folder.
    let roots: Vec<PathBuf> = roots
        .iter()
        .map(|r| std::path::absolute(r).unwrap_or_else(|_| r.clone()))
        .collect();
    let roots_var = std::env::join_paths(&roots)
        .map_err(|e| refuse(format!("a package root cannot be passed to xacro: {e}")))?;
    let mut cmd = Command::new(&xacro);
    cmd.arg(path)
        .args(args.iter().map(|(k, v)| format!("{k}:={v}")))
        .env("PYTHONPATH", python_path)
        .env(ROOTS_ENV, roots_var)
        .stdin(std::process::Stdio::null());
    let out = cmd.output().map_err(|e| {
        refuse(format!(
            "cannot run xacro ({}): {e}; install it with `{INSTALL}` or set {XACRO_ENV}",
            xacro.display()
        ))
    })?;
    drop(stand_in);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<String> = stderr
        .lines()
        .map(str::trim_end)
        .filter(|l| !l.trim().is_empty())
        .map(String::from)
        .collect();
    if !out.status.success() {
        let said = if lines.is_empty() {
            "no message".to_string()
        } else {
            lines.join(" / ")
        };
        let status = out
            .status
            .code()
            .map_or("a signal".to_string(), |c| format!("exit code {c}"));
        return Err(refuse(format!(
            "xacro ({}) failed with {status}: {said}",
            xacro.display()
        )));
    }
    if out.stdout.len() as u64 > MAX_TEXT_INPUT_BYTES {
        return Err(refuse(format!(
            "xacro's expansion is {} bytes, above cosim's bound of {MAX_TEXT_INPUT_BYTES} bytes for a text input",
            out.stdout.len()
        )));
    }
    let text = String::from_utf8(out.stdout)
        .map_err(|_| refuse("xacro's output is not UTF-8".to_string()))?;
    let warnings = lines.into_iter().map(|l| format!("xacro: {l}")).collect();
    Ok((text, warnings))
}
