//! The ROS 2 messages cosim reads and writes, as serde types in their CDR field order, their
//! `ros2msg` definitions (what `ros2 bag record` stores in a schema), and the CDR encapsulation
//! header. `cdr-encoding` is used only here.

use serde::{Deserialize, Serialize};

/// A message type cosim reads and writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// `nav_msgs/msg/Path`.
    Path,
    /// `geometry_msgs/msg/Twist`.
    Twist,
    /// `geometry_msgs/msg/TwistStamped`.
    TwistStamped,
}

impl Kind {
    /// The kind of the ROS 2 type `name` (`pkg/msg/Type`), if cosim reads it.
    pub(super) fn of(name: &str) -> Option<Kind> {
        [Kind::Path, Kind::Twist, Kind::TwistStamped]
            .into_iter()
            .find(|k| k.name() == name)
    }

    /// The ROS 2 type name, as a schema names it.
    pub(super) fn name(self) -> &'static str {
        match self {
            Kind::Path => "nav_msgs/msg/Path",
            Kind::Twist => "geometry_msgs/msg/Twist",
            Kind::TwistStamped => "geometry_msgs/msg/TwistStamped",
        }
    }

    /// The complete `ros2msg` schema text of the type.
    pub(super) fn schema_text(self) -> String {
        const HEADER: (&str, &str) = ("std_msgs/msg/Header", HEADER_MSG);
        const TIME: (&str, &str) = ("builtin_interfaces/msg/Time", TIME_MSG);
        const VECTOR3: (&str, &str) = ("geometry_msgs/msg/Vector3", VECTOR3_MSG);
        match self {
            Kind::Path => definition(
                PATH_MSG,
                &[
                    HEADER,
                    TIME,
                    ("geometry_msgs/msg/PoseStamped", POSE_STAMPED_MSG),
                    ("geometry_msgs/msg/Pose", POSE_MSG),
                    ("geometry_msgs/msg/Point", POINT_MSG),
                    ("geometry_msgs/msg/Quaternion", QUATERNION_MSG),
                ],
            ),
            Kind::Twist => definition(TWIST_MSG, &[VECTOR3]),
            Kind::TwistStamped => definition(
                TWIST_STAMPED_MSG,
                &[
                    HEADER,
                    TIME,
                    ("geometry_msgs/msg/Twist", TWIST_MSG),
                    VECTOR3,
                ],
            ),
        }
    }
}

/// The message types cosim reads, for error messages.
pub(super) const READ_TYPES: &str =
    "nav_msgs/msg/Path, geometry_msgs/msg/Twist and geometry_msgs/msg/TwistStamped";

/// `builtin_interfaces/msg/Time`: a time since the Unix epoch (or since a simulated clock's start).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(super) struct Time {
    pub sec: i32,
    /// In `[0, 1e9)`.
    pub nanosec: u32,
}

impl Time {
    /// The time as nanoseconds (`sec` may be negative; `nanosec` is added).
    pub(super) fn ns(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// The time of `ns` nanoseconds, if its seconds fit an `int32`.
    pub(super) fn from_ns(ns: i64) -> Option<Time> {
        let sec = i32::try_from(ns.div_euclid(1_000_000_000)).ok()?;
        let nanosec = ns.rem_euclid(1_000_000_000) as u32;
        Some(Time { sec, nanosec })
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `geometry_msgs/msg/Point`, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}

/// `nav_msgs/msg/Path`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct PathMsg {
    pub header: Header,
    pub poses: Vec<PoseStamped>,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Twist`: `linear` in m/s, `angular` in rad/s, in the robot's frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Twist {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistStamped`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct TwistStamped {
    pub header: Header,
    pub twist: Twist,
}

/// The line between a definition and each of its dependencies in a `ros2msg` schema.
const RULE: &str =
    "================================================================================";

const TIME_MSG: &str = "\
# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
";

const HEADER_MSG: &str = "\
# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
";

const POINT_MSG: &str = "\
# This contains the position of a point in free space
float64 x
float64 y
float64 z
";

const QUATERNION_MSG: &str = "\
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

const POSE_MSG: &str = "\
# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
";

const POSE_STAMPED_MSG: &str = "\
# A Pose with reference coordinate frame and timestamp

std_msgs/Header header
Pose pose
";

const PATH_MSG: &str = "\
# An array of poses that represents a Path for a robot to follow.

# Indicates the frame_id of the path.
std_msgs/Header header

# Array of poses to follow.
geometry_msgs/PoseStamped[] poses
";

const VECTOR3_MSG: &str = "\
# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
";

const TWIST_MSG: &str = "\
# This expresses velocity in free space broken into its linear and angular parts.

Vector3  linear
Vector3  angular
";

const TWIST_STAMPED_MSG: &str = "\
# A twist with reference coordinate frame and timestamp

std_msgs/Header header
Twist twist
";

/// The complete `ros2msg` definition of `top` (the .msg text of the type, then each dependency
/// after a rule and a `MSG: pkg/msg/Type` line), as `ros2 bag record` stores it.
fn definition(top: &str, dependencies: &[(&str, &str)]) -> String {
    let mut text = top.to_string();
    for (name, msg) in dependencies {
        text.push_str(&format!("{RULE}\nMSG: {name}\n{msg}"));
    }
    text
}

/// The CDR encapsulation header of a little-endian plain-CDR message (`CDR_LE`, no options).
const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// `message` serialised as ROS 2 does: the 4-byte encapsulation header, then little-endian CDR.
pub(super) fn encode<T: Serialize>(message: &T) -> Vec<u8> {
    let body = cdr_encoding::to_vec::<T, byteorder::LittleEndian>(message)
        .expect("cosim's messages serialise to CDR (no maps, no unsized sequences)");
    let mut bytes = CDR_LE.to_vec();
    bytes.extend_from_slice(&body);
    bytes
}

/// Decodes a ROS 2 CDR message (the encapsulation header, then plain CDR of either byte order).
/// At most 3 bytes may follow the message (the padding some middlewares add to a multiple of
/// 4); more means the data is not a `T`.
pub(super) fn decode<'de, T: Deserialize<'de>>(data: &'de [u8]) -> Result<T, String> {
    let Some((head, body)) = data.split_first_chunk::<4>() else {
        return Err(format!(
            "its {} bytes are too few for the 4-byte CDR encapsulation header",
            data.len()
        ));
    };
    let decoded = match [head[0], head[1]] {
        [0x00, 0x01] => cdr_encoding::from_bytes::<T, byteorder::LittleEndian>(body),
        [0x00, 0x00] => cdr_encoding::from_bytes::<T, byteorder::BigEndian>(body),
        [a, b] => {
            return Err(format!(
                "its CDR encapsulation {:#06x} is not plain CDR (0x0000 big endian or 0x0001 \
                 little endian); XCDR2 and parameter-list encodings are not read",
                u16::from_be_bytes([a, b])
            ));
        }
    };
    let (message, used) = decoded.map_err(|e| format!("its CDR data does not decode: {e}"))?;
    let left = body.len() - used;
    if left > 3 {
        return Err(format!(
            "{left} bytes follow its CDR data (the message is longer than its type's fields)"
        ));
    }
    Ok(message)
}
