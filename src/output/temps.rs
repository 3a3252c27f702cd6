//! Temporary outputs, registered so that an error, SIGINT, SIGTERM or SIGHUP removes every one of them.
//!
//! A temporary is named `.cosim-KIND-PID-N` in the folder of the output it stands for. A
//! process killed outright (SIGKILL, power loss) cannot remove its own; the next cosim that makes
//! a temporary in that folder removes every `.cosim-partial-*` and `.cosim-old-*` whose process
//! no longer exists ([`clear_stale`]).
//!
//! A [`Temp`] removes its path when dropped (an error path) unless [`Temp::commit`] renamed it
//! into place. The signal thread started by [`install_signal_cleanup`] removes every registered
//! temporary and exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP); it takes
//! the same lock as [`Temp::commit`], so a rename into place is never cut in half.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::Result;

/// The registered temporaries.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A counter that keeps temporary names unique within the process.
static NEXT: AtomicUsize = AtomicUsize::new(0);

fn registry() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes a file or a folder, whichever `path` is (a missing path is fine).
pub(super) fn remove_any(path: &Path) {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => {
            let _ = std::fs::remove_dir_all(path);
        }
        Ok(_) => {
            let _ = std::fs::remove_file(path);
        }
        Err(_) => {}
    }
}

/// A temporary path next to a final output, removed on drop unless committed.
#[derive(Debug)]
pub(super) struct Temp {
    path: PathBuf,
}

impl Temp {
    /// A fresh temporary name in `parent` (short: at most ~40 bytes, whatever the output's
    /// name), registered for removal. Nothing is created yet.
    pub(super) fn new_in(parent: &Path, kind: &str) -> Temp {
        clear_stale(parent);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path = parent.join(format!(".cosim-{kind}-{}-{n}", std::process::id()));
        registry().push(path.clone());
        Temp { path }
    }

    /// The temporary path.
    pub(super) fn path(&self) -> &Path {
        &self.path
    }

    /// Runs `install` (the renames that move the temporary into place) under the registry lock,
    /// then forgets the temporary. On an error the temporary is removed.
    pub(super) fn commit(self, install: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        let mut reg = registry();
        let result = install(&self.path);
        if result.is_err() {
            remove_any(&self.path);
        }
        reg.retain(|p| p != &self.path);
        drop(reg);
        std::mem::forget(self);
        result
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        let mut reg = registry();
        remove_any(&self.path);
        reg.retain(|p| p != &self.path);
    }
}

/// The kinds of temporaries cosim makes.
const KINDS: [&str; 2] = ["partial", "old"];

/// The process id in a temporary's name `.cosim-KIND-PID-N`, if `name` is one.
fn owner_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(".cosim-")?;
    let (kind, rest) = rest.split_once('-')?;
    if !KINDS.contains(&kind) {
        return None;
    }
    let (pid, n) = rest.split_once('-')?;
    n.parse::<usize>().ok()?;
    pid.parse().ok()
}

/// Removes the temporaries in `dir` left by processes that no longer exist (or by an earlier
/// process that had this one's id and is not in this process's registry).
pub(super) fn clear_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let own = std::process::id();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(owner_pid) else {
            continue;
        };
        let path = entry.path();
        let stale = if pid == own {
            !registry().contains(&path)
        } else {
            !crate::os::process_exists(pid)
        };
        if stale {
            remove_any(&path);
        }
    }
}

/// Blocks SIGINT, SIGTERM and SIGHUP (a closed terminal or SSH session) in this thread (and so in every thread started after it) and
/// starts a thread that waits for them, removes every registered temporary and exits with
/// 128 + the signal. Call first thing in `main`, before any other thread exists.
#[cfg(unix)]
pub(crate) fn install_signal_cleanup() {
    let signals = crate::os::TerminationSignals::block();
    std::thread::spawn(move || {
        loop {
            if let Some(sig) = signals.wait() {
                let reg = registry();
                // The other threads may still be writing into a temporary folder while it is
                // removed (a file created after `remove_dir_all` listed the folder leaves it
                // non-empty, and so in place): remove until every temporary stays gone.
                for _ in 0..1000 {
                    for p in reg.iter() {
                        remove_any(p);
                    }
                    if reg.iter().all(|p| std::fs::symlink_metadata(p).is_err()) {
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(1));
                }
                // Exit holding the lock: no rename into place can start after the removal.
                std::process::exit(128 + sig);
            }
        }
    });
}

/// No signal handling off Unix.
#[cfg(not(unix))]
pub(crate) fn install_signal_cleanup() {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_cosim_temporary_names_carry_an_owner() {
        assert_eq!(owner_pid(".cosim-partial-123-0"), Some(123));
        assert_eq!(owner_pid(".cosim-old-7-12"), Some(7));
        assert_eq!(owner_pid(".cosim-output"), None);
        assert_eq!(owner_pid(".cosim-partial-123"), None);
        assert_eq!(owner_pid(".cosim-other-123-0"), None);
        assert_eq!(owner_pid("cosim-partial-123-0"), None);
        assert_eq!(owner_pid(".cosim-partial-x-0"), None);
    }
}
