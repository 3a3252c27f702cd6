//! The files a scenario names, read: the check that an input is a readable regular file, the
//! plan of `[trajectory] file`, the `[drive] controller` parameters; and the error of a
//! section's check, located in the scenario file.

use std::path::Path;

use super::ros_controller::DiffDriveParams;
use crate::bag::BagMotion;
use crate::error::{Error, FieldError, Result, read_text};
use crate::trajectory::{Plan, TrajectorySpec};

/// Why an input file cannot be read, before it is opened: missing, a folder, a symbolic-link
/// loop, or not a regular file.
pub(super) fn check_input_file(file: &Path) -> std::result::Result<(), String> {
    match std::fs::metadata(file) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) if m.is_dir() => Err(format!("{} is a folder, not a file", file.display())),
        Ok(_) => Err(format!("{} is not a regular file", file.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(file).is_ok() {
                Err(format!("{} is a link to a missing file", file.display()))
            } else {
                Err(format!("no such file: {}", file.display()))
            }
        }
        Err(e) if crate::os::is_symlink_loop(&e) => {
            Err(format!("{} is a loop of symbolic links", file.display()))
        }
        Err(e) => Err(format!("cannot read {}: {e}", file.display())),
    }
}

/// `r`'s error as the scenario file's, in `section`.
pub(super) fn section<T>(
    path: &Path,
    section: &str,
    r: std::result::Result<T, FieldError>,
) -> Result<T> {
    r.map_err(|e| e.in_file(path, section))
}

/// Reads the plan a `[trajectory] file` names (relative to the scenario's folder), if any: a
/// `.csv` of poses, or a ROS 2 bag (`.mcap`) with `topic`.
pub(super) fn read_plan(path: &Path, dir: &Path, t: &TrajectorySpec) -> Result<Option<Plan>> {
    let Some(name) = &t.file else {
        return Ok(None);
    };
    let file = dir.join(name);
    check_input_file(&file).map_err(|m| Error::invalid(path, "trajectory.file", m))?;
    let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let plan = match (ext.to_ascii_lowercase().as_str(), t.topic.as_deref()) {
        ("csv", None) => Plan::from_csv(&file, &read_text(&file)?)?,
        ("csv", Some(_)) => {
            return Err(Error::invalid(
                path,
                "trajectory.topic",
                "a topic is for a bag (.mcap); a CSV plan has none",
            ));
        }
        ("mcap", Some(topic)) => match crate::bag::read(&file, topic)? {
            BagMotion::Poses(p) => {
                Plan::from_poses(&file, p.stamped.then_some(p.t_s), p.x_m, p.y_m, p.theta_rad)?
            }
            BagMotion::Twists(w) => Plan::from_twists(&file, &w.t_s, &w.v_mps, &w.omega_radps)?,
        },
        ("mcap", None) => {
            // The bag's own message for an unknown topic lists what the file holds.
            let listing = match crate::bag::read(&file, "") {
                Err(Error::Invalid { message, .. }) => message,
                Err(e) => return Err(e),
                Ok(_) => String::new(),
            };
            return Err(Error::invalid(
                path,
                "trajectory.topic",
                format!("a bag needs the topic to read, e.g. topic = \"/plan\": {listing}"),
            ));
        }
        _ => {
            return Err(Error::invalid(
                path,
                "trajectory.file",
                format!(
                    "{}: a plan is a .csv of poses or a ROS 2 bag (.mcap)",
                    file.display()
                ),
            ));
        }
    };
    Ok(Some(plan))
}

/// The `diff_drive_controller` parameters of `file` (the `[drive] controller` of `path`).
pub(super) fn read_controller(path: &Path, file: &Path) -> Result<DiffDriveParams> {
    check_input_file(file).map_err(|m| Error::invalid(path, "drive.controller", m))?;
    let text = read_text(file)?;
    DiffDriveParams::parse(&text)
        .map_err(|m| Error::invalid(path, "drive.controller", format!("{}: {m}", file.display())))
}
