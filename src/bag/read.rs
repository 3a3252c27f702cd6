//! Reading one topic of an MCAP file: a scan of the whole file (schemas, channels, the count of
//! every channel's messages, the wanted topic's messages), then the decoding of that topic.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use mcap::McapError;
use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::msgs::{self, Kind, READ_TYPES};
use super::{BagMotion, BagPoses, BagTwists, FILE_FIELD, TOPIC_FIELD};
use crate::error::{Error, MAX_BINARY_INPUT_BYTES, Result};

/// The schema encoding of ROS 2 `.msg` definitions.
pub(super) const SCHEMA_ENCODING: &str = "ros2msg";
/// The message encoding of ROS 2 messages.
pub(super) const MESSAGE_ENCODING: &str = "cdr";

/// A schema record: the message type's name and how its definition is written.
struct Schema {
    name: String,
    encoding: String,
}

/// A channel record and the number of messages the file holds on it.
struct Channel {
    topic: String,
    /// 0: no schema.
    schema_id: u16,
    message_encoding: String,
    messages: usize,
}

/// One message of the wanted topic.
struct Raw {
    log_time_ns: u64,
    data: Vec<u8>,
}

/// What a scan of the file found.
#[derive(Default)]
struct Scan {
    schemas: HashMap<u16, Schema>,
    channels: BTreeMap<u16, Channel>,
    /// The wanted topic's messages in file order (of a Path topic, only the first).
    messages: Vec<Raw>,
}

/// Reads `topic` of the MCAP file `file` (see the [module](super) for what is read and refused).
///
/// A topic of `nav_msgs/msg/Path` gives [`BagMotion::Poses`], from the topic's first message
/// (later ones, a planner's replans, are ignored); a topic of `geometry_msgs/msg/Twist` or
/// `geometry_msgs/msg/TwistStamped` gives [`BagMotion::Twists`], one sample per message.
pub fn read(file: &Path, topic: &str) -> Result<BagMotion> {
    let bytes = read_file(file)?;
    let bad = |message: String| Error::invalid(file, FILE_FIELD, message);
    chunks_within_bound(&bytes).map_err(bad)?;
    // The MCAP reader trusts what a chunk declares (a chunk that expands past its declared size
    // made it panic): a panic inside it is this file's error.
    let scan = crate::error::parse_guarded(|| scan(file, &bytes, topic)).map_err(|e| match e {
        crate::error::Guarded::Failed(e) => e,
        crate::error::Guarded::Panicked(why) => bad(format!(
            "the MCAP file is corrupt: its reader failed on it ({why}); a chunk expands past the size it declares?"
        )),
    })?;
    let bad = |message: String| Error::invalid(file, FILE_FIELD, message);
    let wanted: Vec<(&u16, &Channel)> = scan
        .channels
        .iter()
        .filter(|(_, c)| c.topic == topic)
        .collect();
    if wanted.is_empty() {
        return Err(Error::invalid(
            file,
            TOPIC_FIELD,
            format!(
                "the bag has no topic {topic:?}{}; {}",
                did_you_mean(&scan, topic),
                list_topics(&scan)
            ),
        ));
    }
    let type_of = |c: &Channel| scan.schemas.get(&c.schema_id);
    let mut kind = None;
    for (_, channel) in &wanted {
        let Some(schema) = type_of(channel) else {
            return Err(bad(format!(
                "topic {topic:?} has no schema, so its message type is unknown"
            )));
        };
        let Some(k) = Kind::of(&schema.name) else {
            return Err(Error::invalid(
                file,
                TOPIC_FIELD,
                format!(
                    "topic {topic:?} holds {} messages, which cosim does not read; it reads \
                     {READ_TYPES}",
                    schema.name
                ),
            ));
        };
        if kind.is_some_and(|first| first != k) {
            return Err(bad(format!(
                "topic {topic:?} is recorded in two message types, {} and {}",
                kind.map_or("", Kind::name),
                k.name()
            )));
        }
        kind = Some(k);
        if schema.encoding != SCHEMA_ENCODING {
            return Err(bad(format!(
                "the schema of topic {topic:?} ({}) is encoded as {:?}, not {SCHEMA_ENCODING:?} \
                 (the ROS 2 .msg definitions)",
                schema.name, schema.encoding
            )));
        }
        if channel.message_encoding != MESSAGE_ENCODING {
            return Err(bad(format!(
                "the messages of topic {topic:?} are encoded as {:?}, not {MESSAGE_ENCODING:?} \
                 (the serialisation of ROS 2 messages)",
                channel.message_encoding
            )));
        }
    }
    let kind = kind.expect("the topic has at least one channel");
    if scan.messages.is_empty() {
        return Err(Error::invalid(
            file,
            TOPIC_FIELD,
            format!(
                "topic {topic:?} ({}) holds no messages: its channel was recorded but nothing \
                 was received on it",
                kind.name()
            ),
        ));
    }
    match kind {
        Kind::Path => path_poses(&scan.messages[0], topic).map(BagMotion::Poses),
        Kind::Twist | Kind::TwistStamped => {
            twists(&scan.messages, kind, topic).map(BagMotion::Twists)
        }
    }
    .map_err(bad)
}

/// The bytes of the bag `file`, through the bounded reader; a folder (a ROS 2 bag folder, with
/// its `metadata.yaml`) is refused with the `.mcap` files it holds.
fn read_file(file: &Path) -> Result<Vec<u8>> {
    if file.is_dir() {
        let mut mcaps: Vec<String> = std::fs::read_dir(file)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
            .map(|p| p.display().to_string())
            .collect();
        mcaps.sort();
        let hint = if mcaps.is_empty() {
            "it holds no .mcap file".to_string()
        } else {
            format!("give the .mcap file inside it: {}", mcaps.join(", "))
        };
        return Err(Error::invalid(
            file,
            FILE_FIELD,
            format!("it is a folder, not an MCAP file (a ROS 2 bag folder?); {hint}"),
        ));
    }
    crate::error::read_bytes(file)
}

/// ` (did you mean "/plan"?)` when `topic` lacks only the leading slash of a topic of the scan.
fn did_you_mean(scan: &Scan, topic: &str) -> String {
    let slashed = format!("/{topic}");
    if !topic.starts_with('/') && scan.channels.values().any(|c| c.topic == slashed) {
        format!(" (did you mean {slashed:?}?)")
    } else {
        String::new()
    }
}

/// Every topic of the scan, with its type and message count, for an error message.
fn list_topics(scan: &Scan) -> String {
    if scan.channels.is_empty() {
        return "it holds no topics".to_string();
    }
    let mut topics: BTreeMap<&str, (Vec<&str>, usize)> = BTreeMap::new();
    for channel in scan.channels.values() {
        let name = scan
            .schemas
            .get(&channel.schema_id)
            .map_or("no schema", |s| s.name.as_str());
        let entry = topics.entry(&channel.topic).or_default();
        if !entry.0.contains(&name) {
            entry.0.push(name);
        }
        entry.1 += channel.messages;
    }
    let items: Vec<String> = topics
        .iter()
        .map(|(topic, (types, n))| {
            let s = if *n == 1 { "" } else { "s" };
            format!("{topic} ({}, {n} message{s})", types.join(" and "))
        })
        .collect();
    format!("it holds {}", items.join(", "))
}

/// MCAP's chunk record opcode.
const CHUNK_OPCODE: u8 = 0x06;

/// MCAP's footer record opcode (the last record).
const FOOTER_OPCODE: u8 = 0x02;

/// Checks, before the MCAP reader sees them, that no top-level chunk of `bytes` declares more
/// uncompressed bytes than cosim's input bound: the reader sizes its work by what a chunk
/// declares, and one declaring 4 GiB, or 2⁴⁰ bytes, kept it spinning. The error names the chunk
/// (its byte offset) and its declared size. A file whose records cannot be walked is left to
/// the reader, which names what is wrong.
fn chunks_within_bound(bytes: &[u8]) -> std::result::Result<(), String> {
    let u64_at = |at: usize| -> Option<u64> {
        bytes
            .get(at..at.checked_add(8)?)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
    };
    let mut at = mcap::MAGIC.len();
    let mut chunk = 0usize;
    while let (Some(&opcode), Some(len)) = (bytes.get(at), u64_at(at + 1)) {
        let content = at + 9;
        if opcode == CHUNK_OPCODE {
            // message_start_time, message_end_time, then uncompressed_size.
            if let Some(declared) = u64_at(content + 16)
                && declared > MAX_BINARY_INPUT_BYTES
            {
                return Err(format!(
                    "chunk {chunk} (at byte {at}) declares {declared} bytes uncompressed, above cosim's bound of {MAX_BINARY_INPUT_BYTES} bytes for an input"
                ));
            }
            chunk += 1;
        }
        if opcode == FOOTER_OPCODE {
            break;
        }
        match usize::try_from(len)
            .ok()
            .and_then(|l| content.checked_add(l))
        {
            Some(next) if next <= bytes.len() => at = next,
            _ => break,
        }
    }
    Ok(())
}

/// Scans the whole MCAP `bytes`, keeping every schema and channel, counting every channel's
/// messages and keeping those of `topic` (of a Path topic, only the first).
fn scan(file: &Path, bytes: &[u8], topic: &str) -> Result<Scan> {
    let bad = |message: String| Error::invalid(file, FILE_FIELD, message);
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(bad(not_mcap(bytes)));
    }
    let limit = usize::try_from(MAX_BINARY_INPUT_BYTES).unwrap_or(usize::MAX);
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_record_length_limit(limit)
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut rest = bytes;
    let mut scan = Scan::default();
    while let Some(event) = reader.next_event() {
        let (opcode, data) = match event.map_err(|e| bad(corrupt(e)))? {
            LinearReadEvent::ReadRequest(need) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
                continue;
            }
            LinearReadEvent::Record { opcode, data } => (opcode, data),
        };
        match mcap::parse_record(opcode, data).map_err(|e| bad(corrupt(e)))? {
            Record::Schema { header, .. } => {
                scan.schemas.entry(header.id).or_insert(Schema {
                    name: header.name,
                    encoding: header.encoding,
                });
            }
            Record::Channel(c) => {
                scan.channels.entry(c.id).or_insert(Channel {
                    topic: c.topic,
                    schema_id: c.schema_id,
                    message_encoding: c.message_encoding,
                    messages: 0,
                });
            }
            Record::Message { header, data } => {
                let Some(channel) = scan.channels.get_mut(&header.channel_id) else {
                    return Err(bad(format!(
                        "the MCAP file is corrupt: a message refers to channel {}, which no \
                         channel record defines before it",
                        header.channel_id
                    )));
                };
                channel.messages += 1;
                if channel.topic != topic {
                    continue;
                }
                // Only messages of a type cosim reads are kept; of a Path topic, only the first
                // (the only one read).
                let kind = scan
                    .schemas
                    .get(&channel.schema_id)
                    .and_then(|s| Kind::of(&s.name));
                let keep = match kind {
                    None => false,
                    Some(Kind::Path) => scan.messages.is_empty(),
                    Some(_) => true,
                };
                if keep {
                    scan.messages.push(Raw {
                        log_time_ns: header.log_time,
                        data: data.into_owned(),
                    });
                }
            }
            _ => {}
        }
    }
    Ok(scan)
}

/// Why `bytes`, which do not begin with the MCAP magic, are not a bag cosim reads.
fn not_mcap(bytes: &[u8]) -> String {
    let what = if bytes.starts_with(b"SQLite format 3\0") {
        "it is an SQLite database (a ROS 2 bag in the older db3 storage? `ros2 bag convert` \
         turns it into MCAP)"
    } else if bytes.starts_with(b"#ROSBAG") {
        "it is a ROS 1 bag (convert it to a ROS 2 MCAP bag first, for example with \
         `rosbags-convert`)"
    } else if bytes.is_empty() {
        "it is empty"
    } else {
        "it does not begin with the MCAP magic bytes"
    };
    format!("it is not an MCAP file: {what}")
}

/// The message of an MCAP parse error.
fn corrupt(e: McapError) -> String {
    match e {
        McapError::UnsupportedCompression(c) => format!(
            "a chunk of the MCAP file is compressed with {c:?}, which cosim does not read (it \
             reads uncompressed, zstd and lz4 chunks)"
        ),
        e => format!(
            "the MCAP file is truncated or corrupt ({e}); a bag whose recorder was killed before \
             it closed the file can be repaired with `mcap recover`"
        ),
    }
}

/// `ns` nanoseconds as seconds with all nine decimals (`1700000000.250000000 s`).
fn show_ns(ns: i128) -> String {
    let sign = if ns < 0 { "-" } else { "" };
    let a = ns.unsigned_abs();
    format!("{sign}{}.{:09} s", a / 1_000_000_000, a % 1_000_000_000)
}

/// Seconds from `ns0` to `ns`.
fn rel_s(ns: i128, ns0: i128) -> f64 {
    (ns - ns0) as f64 * 1e-9
}

/// The name of a non-finite number, for an error message.
fn non_finite(fields: &[(&str, f64)]) -> Option<String> {
    fields
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, v)| format!("a non-finite {name} ({v})"))
}

/// The poses of the first Path message of `topic`.
fn path_poses(raw: &Raw, topic: &str) -> Result<BagPoses, String> {
    let which = format!("the first nav_msgs/msg/Path message of topic {topic:?}");
    let path: msgs::PathMsg =
        msgs::decode(&raw.data).map_err(|e| format!("{which} cannot be read: {e}"))?;
    let n = path.poses.len();
    if n < 2 {
        let s = if n == 1 { "" } else { "s" };
        return Err(format!("{which} has {n} pose{s}; a path needs at least 2"));
    }
    let mut poses = BagPoses {
        t_s: Vec::with_capacity(n),
        x_m: Vec::with_capacity(n),
        y_m: Vec::with_capacity(n),
        theta_rad: Vec::with_capacity(n),
        stamped: false,
    };
    for (i, pose) in path.poses.iter().enumerate() {
        let (p, q) = (pose.pose.position, pose.pose.orientation);
        let fields = [
            ("position.x", p.x),
            ("position.y", p.y),
            ("position.z", p.z),
            ("orientation.x", q.x),
            ("orientation.y", q.y),
            ("orientation.z", q.z),
            ("orientation.w", q.w),
        ];
        if let Some(what) = non_finite(&fields) {
            return Err(format!("pose {i} of {which} has {what}"));
        }
        let (s, c) = (
            2.0 * (q.w * q.z + q.x * q.y),
            q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z,
        );
        if s == 0.0 && c == 0.0 {
            return Err(format!(
                "pose {i} of {which} has an orientation quaternion ({}, {}, {}, {}) with no \
                 heading (zero, or pitched straight up or down)",
                q.x, q.y, q.z, q.w
            ));
        }
        poses.x_m.push(p.x);
        poses.y_m.push(p.y);
        poses.theta_rad.push(s.atan2(c));
    }
    let ns: Vec<i128> = path
        .poses
        .iter()
        .map(|p| i128::from(p.header.stamp.ns()))
        .collect();
    poses.stamped = ns.iter().any(|&t| t != ns[0]);
    if !poses.stamped {
        poses.t_s = vec![0.0; n];
        return Ok(poses);
    }
    if let Some(zero) = ns.iter().position(|&t| t == 0) {
        let other = ns.iter().position(|&t| t != 0).expect("the stamps differ");
        return Err(format!(
            "pose {zero} of {which} has a zero stamp but pose {other} is stamped {}: stamp every \
             pose or none",
            show_ns(ns[other])
        ));
    }
    for i in 1..n {
        if ns[i] < ns[i - 1] {
            return Err(format!(
                "pose {i} of {which} is stamped {}, earlier than pose {}'s {}",
                show_ns(ns[i]),
                i - 1,
                show_ns(ns[i - 1])
            ));
        }
    }
    poses.t_s = ns.iter().map(|&t| rel_s(t, ns[0])).collect();
    Ok(poses)
}

/// The twists of the `messages` of `topic`, of `kind` Twist or TwistStamped.
fn twists(messages: &[Raw], kind: Kind, topic: &str) -> Result<BagTwists, String> {
    let n = messages.len();
    if n < 2 {
        return Err(format!(
            "topic {topic:?} holds 1 velocity command; a motion needs at least 2"
        ));
    }
    let mut out = BagTwists {
        t_s: Vec::with_capacity(n),
        v_mps: Vec::with_capacity(n),
        omega_radps: Vec::with_capacity(n),
    };
    let mut ns = Vec::with_capacity(n);
    let stamped = kind == Kind::TwistStamped;
    let clock = if stamped { "header stamp" } else { "log time" };
    for (i, raw) in messages.iter().enumerate() {
        let which = format!("message {i} of topic {topic:?}");
        let cannot = |e: String| format!("{which} cannot be read: {e}");
        let (twist, t) = if stamped {
            let m: msgs::TwistStamped = msgs::decode(&raw.data).map_err(cannot)?;
            (m.twist, i128::from(m.header.stamp.ns()))
        } else {
            let m: msgs::Twist = msgs::decode(&raw.data).map_err(cannot)?;
            (m, i128::from(raw.log_time_ns))
        };
        let (l, a) = (twist.linear, twist.angular);
        let fields = [
            ("linear.x", l.x),
            ("linear.y", l.y),
            ("linear.z", l.z),
            ("angular.x", a.x),
            ("angular.y", a.y),
            ("angular.z", a.z),
        ];
        if let Some(what) = non_finite(&fields) {
            return Err(format!("{which} has {what}"));
        }
        if let Some(&prev) = ns.last()
            && t <= prev
        {
            return Err(format!(
                "{which} has {clock} {}, not later than message {}'s {}",
                show_ns(t),
                i - 1,
                show_ns(prev)
            ));
        }
        ns.push(t);
        out.v_mps.push(l.x);
        out.omega_radps.push(a.z);
    }
    out.t_s = ns.iter().map(|&t| rel_s(t, ns[0])).collect();
    Ok(out)
}
