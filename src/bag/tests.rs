//! The reader on bags written message by message (hand-made CDR, chunk compressions, header
//! stamps, quaternions) and the writer's records as the MCAP crate reads them; `refusals`: each
//! bag the reader refuses, with what its message must name. The round trips through the public
//! writer and reader are in `tests/it/bag.rs`.

mod refusals;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use mcap::Compression;

use super::msgs::{self, Kind};
use super::write::{RawChannel, encode};
use super::*;
use crate::error::Error;

/// A fresh scratch folder under target/ for one test.
fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-scratch/bag")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn poses(stamped: bool) -> BagPoses {
    BagPoses {
        t_s: if stamped {
            vec![0.0, 0.5, 1.25, 1.25, 3.000_000_001]
        } else {
            vec![0.0; 5]
        },
        x_m: vec![0.0, 0.5, 1.0, 1.5, 2.0],
        y_m: vec![0.0, 0.1, 0.3, 0.6, 1.0],
        theta_rad: vec![0.0, 0.3, -2.5, 3.0, -PI / 2.0],
        stamped,
    }
}

fn twists() -> BagTwists {
    BagTwists {
        t_s: vec![0.0, 0.1, 0.2, 0.35, 100.000_000_001],
        v_mps: vec![0.0, 0.2, 0.4, 0.4, -0.1],
        omega_radps: vec![0.0, 0.0, 0.5, -0.5, 1.0],
    }
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{i}]: {x} vs {y}");
    }
}

fn read_poses(file: &Path, topic: &str) -> BagPoses {
    match read(file, topic).unwrap() {
        BagMotion::Poses(p) => p,
        other => panic!("expected poses, got {other:?}"),
    }
}

fn read_twists(file: &Path, topic: &str) -> BagTwists {
    match read(file, topic).unwrap() {
        BagMotion::Twists(t) => t,
        other => panic!("expected twists, got {other:?}"),
    }
}

/// The message of the `Error::Invalid` that reading `topic` of `file` gives, checking its file
/// and field.
fn refusal(file: &Path, topic: &str, field: &str) -> String {
    match read(file, topic) {
        Err(Error::Invalid {
            path,
            field: f,
            message,
        }) => {
            assert_eq!(path, file);
            assert_eq!(f, field, "field of: {message}");
            message
        }
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
}

/// Writes the MCAP of `channels` (zstd chunks) as `file` in the scratch folder `dir`.
fn raw_bag(dir: &Path, file: &str, channels: &[RawChannel]) -> PathBuf {
    let f = dir.join(file);
    std::fs::write(&f, encode(channels, Some(Compression::Zstd)).unwrap()).unwrap();
    f
}

fn time(s: i32, ns: u32) -> msgs::Time {
    msgs::Time {
        sec: s,
        nanosec: ns,
    }
}

fn header(stamp: msgs::Time) -> msgs::Header {
    msgs::Header {
        stamp,
        frame_id: "map".into(),
    }
}

fn pose(x: f64, y: f64, q: [f64; 4], stamp: msgs::Time) -> msgs::PoseStamped {
    msgs::PoseStamped {
        header: header(stamp),
        pose: msgs::Pose {
            position: msgs::Point { x, y, z: 0.0 },
            orientation: msgs::Quaternion {
                x: q[0],
                y: q[1],
                z: q[2],
                w: q[3],
            },
        },
    }
}

const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// A Path message of `poses` as CDR.
fn path_data(poses: Vec<msgs::PoseStamped>) -> Vec<u8> {
    msgs::encode(&msgs::PathMsg {
        header: header(time(0, 0)),
        poses,
    })
}

fn twist_data(v: f64, omega: f64) -> Vec<u8> {
    msgs::encode(&msgs::Twist {
        linear: msgs::Vector3 {
            x: v,
            y: 0.0,
            z: 0.0,
        },
        angular: msgs::Vector3 {
            x: 0.0,
            y: 0.0,
            z: omega,
        },
    })
}

#[test]
fn a_path_whose_poses_all_carry_the_paths_stamp_is_untimed() {
    let dir = scratch("path-same-stamp");
    let t = time(1_700_000_000, 5);
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(
                1,
                path_data(vec![
                    pose(0.0, 0.0, IDENTITY, t),
                    pose(1.0, 0.0, IDENTITY, t),
                ]),
            )],
        )],
    );
    let back = read_poses(&f, "/plan");
    assert!(!back.stamped);
    assert_eq!(back.t_s, vec![0.0, 0.0]);
}

#[test]
fn stamped_twists_round_trip_timed_by_their_header() {
    let dir = scratch("twist-stamped");
    let f = dir.join("cmd.mcap");
    write_twists(&f, "/cmd_vel", &twists(), true).unwrap();
    let back = read_twists(&f, "/cmd_vel");
    assert_close(&back.t_s, &twists().t_s, 1e-9, "t_s");
    assert_close(&back.v_mps, &twists().v_mps, 0.0, "v_mps");
    assert_close(&back.omega_radps, &twists().omega_radps, 0.0, "omega_radps");
    // The header stamp, not the log time, times a TwistStamped: log times in reverse order
    // read in stamp order.
    let stamped = |s: i32| {
        msgs::encode(&msgs::TwistStamped {
            header: header(time(s, 0)),
            twist: msgs::Twist {
                linear: msgs::Vector3 {
                    x: f64::from(s),
                    y: 0.0,
                    z: 0.0,
                },
                angular: msgs::Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
            },
        })
    };
    let f = raw_bag(
        &dir,
        "by-stamp.mcap",
        &[RawChannel::ros2(
            "/cmd_vel",
            Kind::TwistStamped,
            vec![(9, stamped(10)), (9, stamped(12)), (9, stamped(15))],
        )],
    );
    let back = read_twists(&f, "/cmd_vel");
    assert_eq!(back.t_s, vec![0.0, 2.0, 5.0]);
    assert_eq!(back.v_mps, vec![10.0, 12.0, 15.0]);
}

#[test]
fn uncompressed_and_lz4_chunks_read_like_zstd_ones() {
    let dir = scratch("compression");
    for (name, compression) in [("none", None), ("lz4", Some(Compression::Lz4))] {
        let channel = RawChannel::ros2(
            "/cmd_vel",
            Kind::Twist,
            vec![(5, twist_data(1.0, 0.1)), (7, twist_data(2.0, 0.2))],
        );
        let f = dir.join(format!("{name}.mcap"));
        std::fs::write(&f, encode(&[channel], compression).unwrap()).unwrap();
        let back = read_twists(&f, "/cmd_vel");
        assert_eq!(back.v_mps, vec![1.0, 2.0], "{name}");
        assert_close(&back.t_s, &[0.0, 2e-9], 1e-18, name);
    }
}

#[test]
fn big_endian_cdr_decodes() {
    let twist = msgs::Twist {
        linear: msgs::Vector3 {
            x: 1.5,
            y: 0.0,
            z: 0.0,
        },
        angular: msgs::Vector3 {
            x: 0.0,
            y: 0.0,
            z: -0.25,
        },
    };
    let mut data = vec![0x00, 0x00, 0x00, 0x00];
    data.extend(cdr_encoding::to_vec::<_, byteorder::BigEndian>(&twist).unwrap());
    assert_eq!(msgs::decode::<msgs::Twist>(&data).unwrap(), twist);
    // The same bytes read as little endian would be other numbers: the header matters.
    data[1] = 0x01;
    assert_ne!(msgs::decode::<msgs::Twist>(&data).ok(), Some(twist));
}

#[test]
fn yaw_comes_from_the_whole_quaternion() {
    // Yaw 0.7 rad after a roll of 0.4 rad (q = q_z(yaw) * q_x(roll)), scaled by 3 (not unit).
    let (yaw, roll) = (0.7f64, 0.4f64);
    let (cy, sy, cr, sr) = (
        (yaw / 2.0).cos(),
        (yaw / 2.0).sin(),
        (roll / 2.0).cos(),
        (roll / 2.0).sin(),
    );
    let q = [3.0 * cy * sr, 3.0 * sy * sr, 3.0 * sy * cr, 3.0 * cy * cr];
    let dir = scratch("yaw");
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(
                1,
                path_data(vec![
                    pose(0.0, 0.0, q, time(0, 0)),
                    pose(1.0, 0.0, [0.0, 0.0, 1.0, 0.0], time(0, 0)),
                ]),
            )],
        )],
    );
    let back = read_poses(&f, "/plan");
    assert!(
        (back.theta_rad[0] - yaw).abs() < 1e-12,
        "{}",
        back.theta_rad[0]
    );
    assert!(
        (back.theta_rad[1].abs() - PI).abs() < 1e-12,
        "{}",
        back.theta_rad[1]
    );
}

#[test]
fn the_first_of_several_path_messages_is_read() {
    let dir = scratch("replans");
    let plan = |x: f64| {
        path_data(vec![
            pose(x, 0.0, IDENTITY, time(0, 0)),
            pose(x + 1.0, 0.0, IDENTITY, time(0, 0)),
        ])
    };
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, plan(5.0)), (2, plan(7.0)), (3, plan(9.0))],
        )],
    );
    assert_eq!(read_poses(&f, "/plan").x_m, vec![5.0, 6.0]);
}

#[test]
fn the_writer_writes_ros2_schemas_and_cdr() {
    let dir = scratch("schemas");
    let f = dir.join("both.mcap");
    write(
        &f,
        &[
            BagTopic::Path {
                topic: "/plan",
                frame_id: "map",
                poses: &poses(true),
            },
            BagTopic::Twists {
                topic: "/cmd_vel",
                twists: &twists(),
                stamped: true,
            },
        ],
    )
    .unwrap();
    let bytes = std::fs::read(&f).unwrap();
    // No summary section (its channel order would change from run to run, see `encode`): the
    // channels come from the data section.
    assert!(mcap::Summary::read(&bytes).unwrap().is_none());
    let mut channels = std::collections::BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let c = m.unwrap().channel;
        channels.insert(c.topic.clone(), c);
    }
    let mut seen = Vec::new();
    for channel in channels.values() {
        let schema = channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "ros2msg");
        assert_eq!(channel.message_encoding, "cdr");
        let text = std::str::from_utf8(&schema.data).unwrap();
        seen.push((channel.topic.clone(), schema.name.clone()));
        if schema.name == "nav_msgs/msg/Path" {
            assert!(text.starts_with("# An array of poses"), "{text}");
            for dep in [
                "MSG: std_msgs/msg/Header\n",
                "MSG: builtin_interfaces/msg/Time\n",
                "MSG: geometry_msgs/msg/PoseStamped\n",
                "MSG: geometry_msgs/msg/Pose\n",
                "MSG: geometry_msgs/msg/Point\n",
                "MSG: geometry_msgs/msg/Quaternion\n",
            ] {
                assert!(
                    text.contains(&format!("{}\n{dep}", "=".repeat(80))),
                    "{dep}"
                );
            }
        }
    }
    seen.sort();
    assert_eq!(
        seen,
        [
            (
                "/cmd_vel".to_string(),
                "geometry_msgs/msg/TwistStamped".to_string()
            ),
            ("/plan".to_string(), "nav_msgs/msg/Path".to_string())
        ]
    );
    let header = mcap::read::LinearReader::new(&bytes)
        .unwrap()
        .find_map(|r| match r.unwrap() {
            mcap::records::Record::Header(h) => Some(h),
            _ => None,
        })
        .unwrap();
    assert_eq!(header.profile, "ros2");
    // Every message starts with the little-endian CDR encapsulation header.
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        assert_eq!(message.unwrap().data[..4], [0x00, 0x01, 0x00, 0x00]);
    }
}
