//! The operating-system calls cosim makes, the only user of libc: the process's CPU time, the
//! signal dispositions of the binary, and telling a loop of symbolic links from other errors.

/// CPU time this process has used so far (user + system, all threads), s; NaN if the OS does
/// not say.
pub(crate) fn cpu_time_s() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

/// Whether `e` is the OS's "too many levels of symbolic links" (a link loop).
pub(crate) fn is_symlink_loop(e: &std::io::Error) -> bool {
    e.raw_os_error() == Some(libc::ELOOP)
}

/// Restores the default SIGPIPE action (Rust ignores SIGPIPE, which turns `cosim … | head`
/// into a panic on the next print), so a closed pipe ends the process quietly, like other
/// tools. Call before any thread starts.
#[cfg(unix)]
pub(crate) fn restore_default_sigpipe() {
    // SAFETY: setting a signal disposition to its default at start-up, before any threads.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// SIGINT, SIGTERM and SIGHUP (a closed terminal or SSH session), blocked in the calling
/// thread and so in every thread started after it, to be waited for by one thread.
#[cfg(unix)]
pub(crate) struct TerminationSignals(libc::sigset_t);

#[cfg(unix)]
impl TerminationSignals {
    /// Blocks the three signals in this thread. Call before any other thread exists, so that
    /// every later thread inherits the mask.
    pub(crate) fn block() -> TerminationSignals {
        // SAFETY: plain libc signal-mask calls on a zeroed, then initialised, sigset_t.
        unsafe {
            let mut set: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut set);
            libc::sigaddset(&mut set, libc::SIGINT);
            libc::sigaddset(&mut set, libc::SIGTERM);
            libc::sigaddset(&mut set, libc::SIGHUP);
            libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut());
            TerminationSignals(set)
        }
    }

    /// Waits for one of the signals; its number, or `None` if the wait failed.
    pub(crate) fn wait(&self) -> Option<i32> {
        let mut sig: libc::c_int = 0;
        // SAFETY: the set is initialised; `sig` is a valid out pointer.
        (unsafe { libc::sigwait(&self.0, &mut sig) } == 0).then_some(sig)
    }
}

/// Whether a process with this id exists (it may belong to another user): `kill(pid, 0)`
/// succeeds or fails only for lack of permission.
#[cfg(unix)]
pub(crate) fn process_exists(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return false;
    }
    // SAFETY: signal 0 sends nothing; it only checks that the process exists.
    if unsafe { libc::kill(pid, 0) } == 0 {
        return true;
    }
    std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// Off Unix every process is taken to exist (nothing is ever cleared as stale).
#[cfg(not(unix))]
pub(crate) fn process_exists(_: u32) -> bool {
    true
}

/// Whether this process may remove entries from the folder `dir` (write and search
/// permission, as `access(2)` judges them for the real user).
#[cfg(unix)]
pub(crate) fn may_change_folder(dir: &std::path::Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else {
        return false;
    };
    // SAFETY: a valid NUL-terminated path; access only reads it.
    unsafe { libc::access(c.as_ptr(), libc::W_OK | libc::X_OK) == 0 }
}

/// Off Unix the removal itself is the test.
#[cfg(not(unix))]
pub(crate) fn may_change_folder(_: &std::path::Path) -> bool {
    true
}
