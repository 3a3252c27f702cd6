//! ROS 2 bags: a planner's output read from (and written to) an MCAP file, the storage format
//! of `ros2 bag record` since ROS 2 Iron.
//!
//! cosim reads one topic of a bag ([`read`]) as either the poses of a plan
//! (`nav_msgs/msg/Path`, [`BagPoses`]) or a stream of velocity commands
//! (`geometry_msgs/msg/Twist` or `geometry_msgs/msg/TwistStamped`, [`BagTwists`]), and writes
//! such bags ([`write_path`], [`write_twists`], [`write`] for several topics) as `ros2 bag
//! record` does: profile `ros2`, schemas in `ros2msg` with their complete definitions, messages
//! in little-endian CDR, zstd-compressed chunks.
//!
//! What is read:
//! - The file is read whole, through the bounded reader of [`crate::error`] (at most 512 MiB),
//!   and scanned from start to end: chunks uncompressed, zstd- or lz4-compressed, their CRCs
//!   checked. A file that is not MCAP, truncated (a recorder killed before it closed the file:
//!   `mcap recover` repairs one) or corrupt is refused, whatever topic is asked for.
//! - Messages are taken in file order (the order `ros2 bag record` received them), the first
//!   being message 0; poses likewise from pose 0.
//! - Times (`t_s`) are relative to the first pose or message (`t_s[0] = 0`), computed from the
//!   integer nanoseconds, so a bag recorded on the wall clock (1.7e9 s) keeps its nanoseconds.
//! - Yaw (`theta_rad`, in `[-π, π]`) comes from the whole quaternion,
//!   `atan2(2(wz + xy), w² + x² − y² − z²)`, which needs no normalised quaternion; a quaternion
//!   with no heading (zero, or pitched straight up or down) is refused.
//! - A Path's times are its poses' header stamps. A topic may hold several Path messages (a
//!   planner republishes its plan as it replans): cosim takes the **first** one, the plan the
//!   robot started on, and ignores the rest. Its poses are untimed ([`BagPoses::stamped`] is
//!   false, every `t_s` is 0) when every pose has the same stamp: all zero (Nav2's planners and
//!   most others leave them unset) or all one time (a planner that copies the path's stamp into
//!   every pose). Otherwise every stamp must be non-zero and none earlier than the one before
//!   (equal stamps, a pause, are kept).
//! - A Twist is timed by its message's log time (when the recorder received it), a
//!   TwistStamped by its header stamp; each must be later than the one before. Of a twist,
//!   `linear.x` is [`BagTwists::v_mps`] and `angular.z` is [`BagTwists::omega_radps`]; the other
//!   four components, which a differential-drive robot cannot follow, are ignored (but must be
//!   finite, like every number read).
//!
//! Every problem is an [`Error::Invalid`](crate::Error::Invalid) naming the bag and the scenario
//! field it concerns: [`TOPIC_FIELD`] (`trajectory.topic`) for a topic the bag does not hold,
//! holds no message on, or holds in a type cosim does not read; [`FILE_FIELD`]
//! (`trajectory.file`) for the file's content. A missing or unreadable file is an
//! [`Error::Read`](crate::Error::Read).
//!
//! `mcap` and `cdr-encoding` (CDR, the serialisation of ROS 2 messages) are used only here
//! (`cdr-encoding` only in `msgs`).

mod msgs;
mod read;
#[cfg(test)]
mod tests;
mod write;

pub use read::read;
pub use write::{
    BagTopic, WRITE_START_NS, write, write_path, write_plan_and_commands, write_twists,
};

/// The scenario field of the bag's topic, named by errors about the topic.
pub const TOPIC_FIELD: &str = "trajectory.topic";

/// The scenario field of the bag file, named by errors about the file's content.
pub const FILE_FIELD: &str = "trajectory.file";

/// The poses of a plan, from a `nav_msgs/msg/Path` message: one entry per pose, in the
/// message's order.
#[derive(Debug, Clone, PartialEq)]
pub struct BagPoses {
    /// Each pose's time from the first pose's, s (all 0 when not [`Self::stamped`]).
    pub t_s: Vec<f64>,
    /// Position x in the path's frame, m.
    pub x_m: Vec<f64>,
    /// Position y in the path's frame, m.
    pub y_m: Vec<f64>,
    /// Heading (yaw about z) in the path's frame, rad, in `[-π, π]`.
    pub theta_rad: Vec<f64>,
    /// Whether the poses are timed: false when every pose carries the same stamp (all zero, as
    /// most planners leave them), and the poses give only a geometric path.
    pub stamped: bool,
}

/// Velocity commands, from `geometry_msgs/msg/Twist` messages (timed by their log time) or
/// `geometry_msgs/msg/TwistStamped` ones (timed by their header stamp): one entry per message.
#[derive(Debug, Clone, PartialEq)]
pub struct BagTwists {
    /// Each command's time from the first command's, s (strictly increasing).
    pub t_s: Vec<f64>,
    /// Forward speed (`linear.x`), m/s.
    pub v_mps: Vec<f64>,
    /// Yaw rate (`angular.z`), rad/s.
    pub omega_radps: Vec<f64>,
}

/// What a bag's topic holds.
#[derive(Debug, Clone, PartialEq)]
pub enum BagMotion {
    /// The poses of a plan (`nav_msgs/msg/Path`).
    Poses(BagPoses),
    /// Velocity commands (`geometry_msgs/msg/Twist` or `geometry_msgs/msg/TwistStamped`).
    Twists(BagTwists),
}
