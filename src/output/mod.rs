//! Output safety: which paths a command may write ([`OutDir`], [`OutFile`]: one rule, checked
//! before any computation), and how it writes them (a temporary folder or file renamed into
//! place, so a failure or a signal never leaves half an output, and never clobbers a user's
//! files). Every temporary is removed on an error and on SIGINT/SIGTERM/SIGHUP
//! ([`install_signal_cleanup`]); one left by a killed process is removed by the next cosim that
//! writes beside it.

mod dir;
mod temps;

pub(crate) use dir::{AppendFile, OutFile};
pub use dir::{Mode, OutDir, Staging};
pub(crate) use temps::install_signal_cleanup;
