//! Writing bags as `ros2 bag record` does: an MCAP file of profile `ros2`, one `ros2msg` schema
//! per message type, one `cdr` channel per topic, zstd-compressed chunks, the summary and
//! indexes; written whole or not at all (a temporary beside the file, renamed into place).

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use mcap::Compression;
use mcap::records::MessageHeader;

use super::msgs::{self, Kind};
use super::read::{MESSAGE_ENCODING, SCHEMA_ENCODING};
use super::{BagPoses, BagTwists};
use crate::error::{Error, Result};
use crate::output::OutFile;

/// The time of `t_s = 0` in the bags cosim writes, ns since the Unix epoch:
/// 2023-11-14T22:13:20Z, a wall-clock time such as a recorder's, so that no written stamp is
/// zero (a zero stamp reads as "unstamped").
pub const WRITE_START_NS: i64 = 1_700_000_000_000_000_000;

/// One topic of a bag to write.
#[derive(Debug, Clone, Copy)]
pub enum BagTopic<'a> {
    /// One `nav_msgs/msg/Path` message, logged at [`WRITE_START_NS`] plus the first pose's time,
    /// of the poses in the frame `frame_id`, each headed by its yaw about z. The poses are
    /// stamped [`WRITE_START_NS`] + `t_s` when [`BagPoses::stamped`], zero otherwise (and the
    /// path's own stamp is [`WRITE_START_NS`]).
    Path {
        /// The topic (`/plan`).
        topic: &'a str,
        /// The frame of the path and its poses (`map`).
        frame_id: &'a str,
        /// The poses.
        poses: &'a BagPoses,
    },
    /// One message per sample, logged at [`WRITE_START_NS`] + `t_s`: a
    /// `geometry_msgs/msg/TwistStamped` stamped with that time (frame `base_link`) when
    /// `stamped`, else a `geometry_msgs/msg/Twist`.
    Twists {
        /// The topic (`/cmd_vel`).
        topic: &'a str,
        /// The commands.
        twists: &'a BagTwists,
        /// Whether to write TwistStamped messages.
        stamped: bool,
    },
}

/// Writes one `nav_msgs/msg/Path` message of `poses` on `topic` into the MCAP file `file` (see
/// [`BagTopic::Path`]); the file is replaced whole if it exists.
pub fn write_path(file: &Path, topic: &str, frame_id: &str, poses: &BagPoses) -> Result<()> {
    write(
        file,
        &[BagTopic::Path {
            topic,
            frame_id,
            poses,
        }],
    )
}

/// Writes one Twist (or, when `stamped`, TwistStamped) message per sample of `twists` on
/// `topic` into the MCAP file `file` (see [`BagTopic::Twists`]); the file is replaced whole if
/// it exists.
pub fn write_twists(file: &Path, topic: &str, twists: &BagTwists, stamped: bool) -> Result<()> {
    write(
        file,
        &[BagTopic::Twists {
            topic,
            twists,
            stamped,
        }],
    )
}

/// Writes the MCAP file `file` holding every topic of `topics` (each topic once), its messages
/// in log-time order. The file is written whole or not at all, through a temporary beside it
/// renamed into place, and replaces the file if there is one; what cosim never writes over (a
/// folder, the home folder, ...) is refused as for any output.
///
/// Refused before anything is written: series of different lengths, a non-finite number, times
/// that go backwards (of a stamped path) or do not increase (of twists), and times before the
/// Unix epoch or past 2038 once [`WRITE_START_NS`] is added.
pub fn write(file: &Path, topics: &[BagTopic<'_>]) -> Result<()> {
    let out = OutFile::check(file, "", true, &[])?;
    let channels = topics
        .iter()
        .map(channel)
        .collect::<Result<Vec<_>, String>>()
        .map_err(|m| Error::write(file, m))?;
    let bytes = encode(&channels, Some(Compression::Zstd)).map_err(|m| Error::write(file, m))?;
    out.write(bytes)
}

/// A channel to write: its topic, schema and messages (log time, ns; CDR data), with the
/// encodings named (tests write other ones).
pub(super) struct RawChannel {
    pub topic: String,
    pub schema_name: String,
    pub schema_encoding: String,
    pub schema_text: String,
    pub message_encoding: String,
    pub messages: Vec<(u64, Vec<u8>)>,
}

impl RawChannel {
    /// A ROS 2 channel of `kind` on `topic` (`ros2msg` schema, `cdr` messages).
    pub(super) fn ros2(topic: &str, kind: Kind, messages: Vec<(u64, Vec<u8>)>) -> RawChannel {
        RawChannel {
            topic: topic.to_string(),
            schema_name: kind.name().to_string(),
            schema_encoding: SCHEMA_ENCODING.to_string(),
            schema_text: kind.schema_text(),
            message_encoding: MESSAGE_ENCODING.to_string(),
            messages,
        }
    }
}

/// `t_s` after [`WRITE_START_NS`], as a ROS time (seconds within `int32`, not before the
/// epoch).
fn stamp(t_s: f64, what: &str) -> Result<msgs::Time, String> {
    // In integers: 1.7e18 ns as an f64 would keep only every 256th nanosecond.
    let after_ns = (t_s * 1e9).round();
    let time = (after_ns.abs() < 2f64.powi(62))
        .then(|| WRITE_START_NS + after_ns as i64)
        .filter(|&ns| ns >= 0)
        .and_then(msgs::Time::from_ns);
    time.ok_or_else(|| {
        format!("{what}'s time {t_s} s is before the Unix epoch or past 2038 as a ROS time")
    })
}

/// The log time of a ROS time, ns.
fn log_ns(t: msgs::Time) -> u64 {
    u64::try_from(t.ns()).expect("stamp() gives times after the epoch")
}

/// Checks that every series of `series` has `n` entries and holds finite numbers.
fn check_series(topic: &str, n: usize, series: &[(&str, &[f64])]) -> Result<(), String> {
    for (name, s) in series {
        if s.len() != n {
            return Err(format!(
                "topic {topic:?}: {name} has {} entries, t_s has {n}",
                s.len()
            ));
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "topic {topic:?}: {name}[{i}] is not finite ({})",
                s[i]
            ));
        }
    }
    Ok(())
}

/// The channel of one topic to write.
fn channel(topic: &BagTopic<'_>) -> Result<RawChannel, String> {
    match *topic {
        BagTopic::Path {
            topic,
            frame_id,
            poses,
        } => {
            let n = poses.t_s.len();
            check_series(
                topic,
                n,
                &[
                    ("t_s", &poses.t_s),
                    ("x_m", &poses.x_m),
                    ("y_m", &poses.y_m),
                    ("theta_rad", &poses.theta_rad),
                ],
            )?;
            if let Some(i) = (1..n).find(|&i| poses.stamped && poses.t_s[i] < poses.t_s[i - 1]) {
                return Err(format!(
                    "topic {topic:?}: pose {i}'s time {} s is earlier than pose {}'s {} s",
                    poses.t_s[i],
                    i - 1,
                    poses.t_s[i - 1]
                ));
            }
            let header = |stamp| msgs::Header {
                stamp,
                frame_id: frame_id.to_string(),
            };
            let start = stamp(poses.t_s.first().copied().unwrap_or(0.0), "pose 0")?;
            let zero = msgs::Time { sec: 0, nanosec: 0 };
            let mut path = msgs::PathMsg {
                header: header(stamp(0.0, "the path")?),
                poses: Vec::with_capacity(n),
            };
            for i in 0..n {
                let half = poses.theta_rad[i] / 2.0;
                let t = if poses.stamped {
                    stamp(poses.t_s[i], &format!("pose {i}"))?
                } else {
                    zero
                };
                path.poses.push(msgs::PoseStamped {
                    header: header(t),
                    pose: msgs::Pose {
                        position: msgs::Point {
                            x: poses.x_m[i],
                            y: poses.y_m[i],
                            z: 0.0,
                        },
                        orientation: msgs::Quaternion {
                            x: 0.0,
                            y: 0.0,
                            z: half.sin(),
                            w: half.cos(),
                        },
                    },
                });
            }
            let message = (log_ns(start), msgs::encode(&path));
            Ok(RawChannel::ros2(topic, Kind::Path, vec![message]))
        }
        BagTopic::Twists {
            topic,
            twists,
            stamped,
        } => {
            let n = twists.t_s.len();
            check_series(
                topic,
                n,
                &[
                    ("t_s", &twists.t_s),
                    ("v_mps", &twists.v_mps),
                    ("omega_radps", &twists.omega_radps),
                ],
            )?;
            let mut messages = Vec::with_capacity(n);
            let mut last = None;
            for i in 0..n {
                let t = stamp(twists.t_s[i], &format!("twist {i}"))?;
                if last.is_some_and(|l| log_ns(t) <= l) {
                    return Err(format!(
                        "topic {topic:?}: twist {i}'s time {} s is not later than twist {}'s \
                         {} s (in whole nanoseconds)",
                        twists.t_s[i],
                        i - 1,
                        twists.t_s[i - 1]
                    ));
                }
                last = Some(log_ns(t));
                let twist = msgs::Twist {
                    linear: msgs::Vector3 {
                        x: twists.v_mps[i],
                        y: 0.0,
                        z: 0.0,
                    },
                    angular: msgs::Vector3 {
                        x: 0.0,
                        y: 0.0,
                        z: twists.omega_radps[i],
                    },
                };
                let data = if stamped {
                    msgs::encode(&msgs::TwistStamped {
                        header: msgs::Header {
                            stamp: t,
                            frame_id: "base_link".to_string(),
                        },
                        twist,
                    })
                } else {
                    msgs::encode(&twist)
                };
                messages.push((log_ns(t), data));
            }
            let kind = if stamped {
                Kind::TwistStamped
            } else {
                Kind::Twist
            };
            Ok(RawChannel::ros2(topic, kind, messages))
        }
    }
}

/// The bytes of an MCAP file of profile `ros2` holding `channels` (each topic once), its
/// messages in log-time order, its chunks compressed with `compression`.
pub(super) fn encode(
    channels: &[RawChannel],
    compression: Option<Compression>,
) -> Result<Vec<u8>, String> {
    let failed = |e: mcap::McapError| format!("the MCAP writer failed: {e}");
    let mut writer = mcap::WriteOptions::new()
        .profile("ros2")
        .library(format!("cosim {}", env!("CARGO_PKG_VERSION")))
        .compression(compression)
        .compression_threads(0)
        // The writer repeats the schemas and channels in the summary in the order of a
        // randomly seeded hash map, and a reader that finds a summary takes them from there
        // only: without a summary section the file is the same bytes on every run, and
        // readers scan it from the start (as a bag whose recorder did not close it).
        .emit_summary_records(false)
        .emit_summary_offsets(false)
        .create(Cursor::new(Vec::new()))
        .map_err(failed)?;
    let mut messages = Vec::new();
    let mut seen = BTreeMap::new();
    for (index, channel) in channels.iter().enumerate() {
        if let Some(first) = seen.insert(channel.topic.as_str(), index) {
            return Err(format!(
                "topic {:?} is given twice (topics {first} and {index})",
                channel.topic
            ));
        }
        let schema_id = writer
            .add_schema(
                &channel.schema_name,
                &channel.schema_encoding,
                channel.schema_text.as_bytes(),
            )
            .map_err(failed)?;
        let channel_id = writer
            .add_channel(
                schema_id,
                &channel.topic,
                &channel.message_encoding,
                &BTreeMap::new(),
            )
            .map_err(failed)?;
        for (sequence, (log_time, data)) in channel.messages.iter().enumerate() {
            messages.push((*log_time, channel_id, sequence, data));
        }
    }
    messages.sort_by_key(|&(log_time, ..)| log_time);
    for (log_time, channel_id, sequence, data) in messages {
        let header = MessageHeader {
            channel_id,
            sequence: u32::try_from(sequence).unwrap_or(u32::MAX),
            log_time,
            publish_time: log_time,
        };
        writer
            .write_to_known_channel(&header, data)
            .map_err(failed)?;
    }
    writer.finish().map_err(failed)?;
    Ok(writer.into_inner().into_inner())
}

/// Writes a timed motion, one row (t s, x m, y m, θ rad, V m/s, Ω rad/s) per sample, as a bag
/// of two topics: `/plan`, one stamped `nav_msgs/msg/Path` in the frame `map`, and `/cmd_vel`,
/// a `geometry_msgs/msg/TwistStamped` per row ([`write`]).
pub fn write_plan_and_commands(file: &Path, rows: &[[f64; 6]]) -> Result<()> {
    let col = |i: usize| rows.iter().map(|x| x[i]).collect::<Vec<f64>>();
    let poses = BagPoses {
        t_s: col(0),
        x_m: col(1),
        y_m: col(2),
        theta_rad: col(3),
        stamped: true,
    };
    let twists = BagTwists {
        t_s: col(0),
        v_mps: col(4),
        omega_radps: col(5),
    };
    write(
        file,
        &[
            BagTopic::Path {
                topic: "/plan",
                frame_id: "map",
                poses: &poses,
            },
            BagTopic::Twists {
                topic: "/cmd_vel",
                twists: &twists,
                stamped: true,
            },
        ],
    )
}
