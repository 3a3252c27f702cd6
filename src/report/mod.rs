//! The run's files: `summary.json`, `timeseries.csv`, `report.md`, PNG plots and the recording.
//!
//! Everything is written into a temporary sibling folder that is renamed into place at the end,
//! so a failed run never leaves half a result (and never clobbers the previous one).

mod csv;
mod markdown;
mod plots;
mod summary;

use std::path::{Path, PathBuf};

pub use plots::xy_chart;
pub use summary::summary_json;

use crate::error::{Error, Result};
use crate::pipeline::RunResult;

/// The files a run writes, relative to its output folder.
pub const FILES: &[&str] = &[
    "summary.json",
    "timeseries.csv",
    "report.md",
    "path.png",
    "omega.png",
    "torque.png",
    "eta.png",
    "slip.png",
    "recording.rrd",
];

/// Writes `body` to `path` through a temporary sibling and a rename, creating the parent
/// folder; a failure never leaves a half-written `path`.
pub fn write_atomic(path: &Path, body: impl AsRef<[u8]>) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".partial-{}", std::process::id()));
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, body).map_err(|e| Error::write(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::write(path, e))
}

/// Writes every output of `res` into `dir` atomically (temporary folder, then rename).
pub fn write_outputs(res: &RunResult, dir: &Path) -> Result<()> {
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
    let name = dir
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let tmp: PathBuf = parent.join(format!(".{name}.partial-{}", std::process::id()));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(|e| Error::write(&tmp, e))?;
    }
    std::fs::create_dir_all(&tmp).map_err(|e| Error::write(&tmp, e))?;
    let result = (|| -> Result<()> {
        let json = serde_json::to_string_pretty(&summary_json(res)).expect("plain data serialises");
        std::fs::write(tmp.join("summary.json"), json + "\n")
            .map_err(|e| Error::write(&tmp.join("summary.json"), e))?;
        csv::write_timeseries(res, &tmp.join("timeseries.csv"))?;
        std::fs::write(tmp.join("report.md"), markdown::report(res))
            .map_err(|e| Error::write(&tmp.join("report.md"), e))?;
        plots::write_plots(res, &tmp)?;
        crate::record::write_recording(res, &tmp.join("recording.rrd"))?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if dir.exists() {
        let old = parent.join(format!(".{name}.old-{}", std::process::id()));
        std::fs::rename(dir, &old).map_err(|e| Error::write(dir, e))?;
        std::fs::rename(&tmp, dir).map_err(|e| Error::write(dir, e))?;
        let _ = std::fs::remove_dir_all(&old);
    } else {
        std::fs::rename(&tmp, dir).map_err(|e| Error::write(dir, e))?;
    }
    Ok(())
}
