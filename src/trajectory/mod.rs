//! The reference motion: NURBS interpolation through waypoints, arc-length timing with a speed
//! profile, and an analytic sample stream (pose, curvature, V, Ω and their rates).
//!
//! `curvo` is used only in `path` and `fit`. Nothing here knows the robot: the
//! friction-limited timing is computed by [`crate::dynamics`] and given back to [`retimed`].

mod basis;
mod features;
mod fit;
mod path;
mod plan;
mod profile;
mod sample;
mod spec;

pub use features::{PathFeature, PathFeatureKind, find_features};
pub use fit::TimingFit;
pub use path::NurbsPath;
pub use plan::{MAX_PLAN_POSES, Plan};
pub use profile::{SpeedProfile, Timing, TimingNode, TimingTable};
pub(crate) use sample::motion_duration_s;
pub use sample::{PlanFit, Reference, Sample, Stream, build_reference, retimed};
pub use spec::{
    DEFAULT_DT_S, MAX_CRUISE_SPEED_MPS, MAX_SAMPLES, OmegaConvention, ProfileKind, TrajectorySpec,
};
