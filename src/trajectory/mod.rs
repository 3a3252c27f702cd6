//! The reference motion: NURBS interpolation through waypoints, arc-length timing with a speed
//! profile, and an analytic sample stream (pose, curvature, V, Ω and their rates).
//!
//! `curvo` is used only in [`path`]. Nothing here knows the robot.

mod features;
mod path;
mod profile;
mod sample;
mod spec;

pub use features::{PathFeature, PathFeatureKind, find_features};
pub use path::NurbsPath;
pub use profile::SpeedProfile;
pub(crate) use sample::motion_duration_s;
pub use sample::{Reference, Sample, build_reference};
pub use spec::{
    DEFAULT_DT_S, MAX_CRUISE_SPEED_MPS, MAX_SAMPLES, OmegaConvention, ProfileKind, TrajectorySpec,
    fmt_num, within,
};
