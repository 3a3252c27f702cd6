//! The flags several commands share: `--package-path` and `--xacro-arg`, `--allow-slip`,
//! `--force`.

use std::path::PathBuf;

/// `--package-path DIR` and `--xacro-arg NAME:=VALUE`, for the commands that load a robot
/// (`inspect`, `run`, `profile`).
#[derive(Debug, Clone, Default, clap::Args)]
pub(super) struct PackagePaths {
    /// A folder searched for packages, `package://` mesh URIs and xacro's `$(find PKG)`
    /// (repeatable): before a scenario's `[robot] package_path`, then `ROS_PACKAGE_PATH`, then
    /// `AMENT_PREFIX_PATH`.
    #[arg(long)]
    package_path: Vec<PathBuf>,
    /// An argument for a robot file that needs xacro, `NAME:=VALUE` (repeatable): after a
    /// scenario's `[robot] xacro_args`, the last of a name wins.
    #[arg(long, value_name = "NAME:=VALUE", value_parser = xacro_arg)]
    xacro_arg: Vec<(String, String)>,
}

impl PackagePaths {
    /// The folders and xacro arguments as the robot loader takes them.
    pub(super) fn sources(&self) -> crate::model::Sources {
        crate::model::Sources {
            package_paths: self.package_path.clone(),
            xacro_args: self.xacro_arg.clone(),
        }
    }
}

/// `NAME:=VALUE` (xacro's own form) as a pair; a plain name is required.
fn xacro_arg(s: &str) -> Result<(String, String), String> {
    let (name, value) = s
        .split_once(":=")
        .ok_or_else(|| format!("'{s}' is not NAME:=VALUE (xacro's form, e.g. use_sim:=false)"))?;
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !plain {
        return Err(format!(
            "'{name}' is not an argument name (letters, digits, '_' or '-')"
        ));
    }
    Ok((name.to_string(), value.to_string()))
}

/// `--allow-slip`, for the commands that gate a run (`run`, `check`).
#[derive(Debug, Clone, Default, clap::Args)]
pub(super) struct AllowSlip {
    /// Report the path's verdict (slip, tipping) without failing on it: the undeclared-slip
    /// gate and the default off-path and creep gates are left out; the agreement's gates and
    /// the scenario's own `[tolerances]` and `[expect]` still apply.
    #[arg(long)]
    pub(super) allow_slip: bool,
}

/// `--force`, for the commands that write (each also has `--out`).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub(super) struct Force {
    /// Write to `--out` even when cosim did not write it before (a folder without a
    /// `.cosim-output` file, or a file it did not write); never `/`, a mount point, the working
    /// or home folder, their ancestors, or one of the command's inputs.
    #[arg(long)]
    pub(super) force: bool,
}
