//! Round trips through the writer and the reader, and each bag the reader refuses, with what
//! its message must name.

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
fn a_stamped_path_round_trips() {
    let dir = scratch("path-stamped");
    let f = dir.join("plan.mcap");
    write_path(&f, "/plan", "map", &poses(true)).unwrap();
    let back = read_poses(&f, "/plan");
    assert!(back.stamped);
    assert_close(&back.t_s, &poses(true).t_s, 1e-9, "t_s");
    assert_eq!(back.t_s[0], 0.0);
    assert_close(&back.x_m, &poses(true).x_m, 0.0, "x_m");
    assert_close(&back.y_m, &poses(true).y_m, 0.0, "y_m");
    assert_close(&back.theta_rad, &poses(true).theta_rad, 1e-12, "theta_rad");
    // The ns integers keep a nanosecond step after 3 s on a 1.7e9 s clock.
    assert!(back.t_s[4] > 3.0, "{}", back.t_s[4]);
    // Nothing but the bag is left in the folder.
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn a_path_without_stamps_round_trips_as_untimed() {
    let dir = scratch("path-unstamped");
    let f = dir.join("plan.mcap");
    write_path(&f, "/plan", "map", &poses(false)).unwrap();
    let back = read_poses(&f, "/plan");
    assert!(!back.stamped);
    assert_eq!(back.t_s, vec![0.0; 5]);
    assert_close(&back.x_m, &poses(false).x_m, 0.0, "x_m");
    assert_close(&back.theta_rad, &poses(false).theta_rad, 1e-12, "theta_rad");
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
fn twists_round_trip_timed_by_log_time() {
    let dir = scratch("twist");
    let f = dir.join("cmd.mcap");
    write_twists(&f, "/cmd_vel", &twists(), false).unwrap();
    let back = read_twists(&f, "/cmd_vel");
    assert_close(&back.t_s, &twists().t_s, 1e-9, "t_s");
    assert_eq!(back.t_s[0], 0.0);
    assert_close(&back.v_mps, &twists().v_mps, 0.0, "v_mps");
    assert_close(&back.omega_radps, &twists().omega_radps, 0.0, "omega_radps");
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
fn a_bag_of_two_topics_reads_each() {
    let dir = scratch("two-topics");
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
                stamped: false,
            },
        ],
    )
    .unwrap();
    assert_close(&read_poses(&f, "/plan").x_m, &poses(true).x_m, 0.0, "x_m");
    assert_close(
        &read_twists(&f, "/cmd_vel").v_mps,
        &twists().v_mps,
        0.0,
        "v_mps",
    );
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
fn an_unknown_topic_lists_every_topic_with_its_type_and_count() {
    let dir = scratch("unknown-topic");
    let imu = RawChannel {
        topic: "/imu".into(),
        schema_name: "sensor_msgs/msg/Imu".into(),
        schema_encoding: "ros2msg".into(),
        schema_text: "float64 x\n".into(),
        message_encoding: "cdr".into(),
        messages: vec![(1, vec![0, 1, 0, 0]); 3],
    };
    let cmd = RawChannel::ros2("/cmd_vel", Kind::Twist, vec![(1, twist_data(0.0, 0.0))]);
    let f = raw_bag(&dir, "bag.mcap", &[imu, cmd]);
    let m = refusal(&f, "/plan", TOPIC_FIELD);
    assert!(m.contains("no topic \"/plan\""), "{m}");
    assert!(
        m.contains("/cmd_vel (geometry_msgs/msg/Twist, 1 message)"),
        "{m}"
    );
    assert!(m.contains("/imu (sensor_msgs/msg/Imu, 3 messages)"), "{m}");
    let m = refusal(&f, "cmd_vel", TOPIC_FIELD);
    assert!(
        m.contains("no topic \"cmd_vel\" (did you mean \"/cmd_vel\"?)"),
        "{m}"
    );
    let f = raw_bag(&dir, "none.mcap", &[]);
    assert!(refusal(&f, "/plan", TOPIC_FIELD).contains("it holds no topics"));
}

#[test]
fn a_topic_of_another_type_names_its_type_and_the_types_read() {
    let dir = scratch("other-type");
    let imu = RawChannel {
        topic: "/imu".into(),
        schema_name: "sensor_msgs/msg/Imu".into(),
        schema_encoding: "ros2msg".into(),
        schema_text: "float64 x\n".into(),
        message_encoding: "cdr".into(),
        messages: vec![(1, vec![0, 1, 0, 0])],
    };
    let f = raw_bag(&dir, "bag.mcap", &[imu]);
    let m = refusal(&f, "/imu", TOPIC_FIELD);
    assert!(m.contains("sensor_msgs/msg/Imu"), "{m}");
    assert!(m.contains(msgs::READ_TYPES), "{m}");
}

#[test]
fn an_empty_topic_is_refused() {
    let dir = scratch("empty-topic");
    let f = raw_bag(
        &dir,
        "bag.mcap",
        &[RawChannel::ros2("/plan", Kind::Path, vec![])],
    );
    let m = refusal(&f, "/plan", TOPIC_FIELD);
    assert!(m.contains("holds no messages"), "{m}");
    assert!(m.contains("nav_msgs/msg/Path"), "{m}");
}

#[test]
fn a_path_of_fewer_than_two_poses_is_refused() {
    let dir = scratch("short-path");
    for (n, expected) in [(0, "has 0 poses"), (1, "has 1 pose;")] {
        let poses = (0..n)
            .map(|i| pose(f64::from(i), 0.0, IDENTITY, time(0, 0)))
            .collect();
        let f = raw_bag(
            &dir,
            &format!("{n}.mcap"),
            &[RawChannel::ros2(
                "/plan",
                Kind::Path,
                vec![(1, path_data(poses))],
            )],
        );
        let m = refusal(&f, "/plan", FILE_FIELD);
        assert!(m.contains(expected), "{m}");
        assert!(m.contains("at least 2"), "{m}");
    }
}

#[test]
fn pose_stamps_that_go_back_are_refused_with_both_times() {
    let dir = scratch("path-back");
    let stamps = [time(100, 0), time(101, 0), time(100, 500_000_000)];
    let poses = stamps
        .iter()
        .enumerate()
        .map(|(i, &t)| pose(i as f64, 0.0, IDENTITY, t))
        .collect();
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, path_data(poses))],
        )],
    );
    let m = refusal(&f, "/plan", FILE_FIELD);
    assert!(m.contains("pose 2"), "{m}");
    assert!(m.contains("100.500000000 s"), "{m}");
    assert!(m.contains("pose 1's 101.000000000 s"), "{m}");
}

#[test]
fn a_path_stamped_in_part_is_refused() {
    let dir = scratch("path-part");
    let poses = vec![
        pose(0.0, 0.0, IDENTITY, time(0, 0)),
        pose(1.0, 0.0, IDENTITY, time(7, 0)),
    ];
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, path_data(poses))],
        )],
    );
    let m = refusal(&f, "/plan", FILE_FIELD);
    assert!(m.contains("pose 0 of"), "{m}");
    assert!(m.contains("zero stamp"), "{m}");
    assert!(m.contains("pose 1 is stamped 7.000000000 s"), "{m}");
}

#[test]
fn twist_times_that_do_not_increase_are_refused_with_both_times() {
    let dir = scratch("twist-back");
    // Equal log times.
    let f = raw_bag(
        &dir,
        "equal.mcap",
        &[RawChannel::ros2(
            "/cmd_vel",
            Kind::Twist,
            vec![
                (1_000_000_000, twist_data(0.0, 0.0)),
                (2_000_000_000, twist_data(0.0, 0.0)),
                (2_000_000_000, twist_data(0.0, 0.0)),
            ],
        )],
    );
    let m = refusal(&f, "/cmd_vel", FILE_FIELD);
    assert!(
        m.contains(
            "message 2 of topic \"/cmd_vel\" has log time 2.000000000 s, not later than \
             message 1's 2.000000000 s"
        ),
        "{m}"
    );
    // A header stamp earlier than the previous one.
    let stamped = |t: msgs::Time| {
        msgs::encode(&msgs::TwistStamped {
            header: header(t),
            twist: msgs::Twist {
                linear: msgs::Vector3 {
                    x: 0.0,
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
        "earlier.mcap",
        &[RawChannel::ros2(
            "/cmd_vel",
            Kind::TwistStamped,
            vec![(1, stamped(time(5, 0))), (2, stamped(time(4, 999_999_999)))],
        )],
    );
    let m = refusal(&f, "/cmd_vel", FILE_FIELD);
    assert!(m.contains("message 1"), "{m}");
    assert!(m.contains("header stamp 4.999999999 s"), "{m}");
    assert!(m.contains("message 0's 5.000000000 s"), "{m}");
}

#[test]
fn a_single_twist_is_refused() {
    let dir = scratch("one-twist");
    let f = raw_bag(
        &dir,
        "cmd.mcap",
        &[RawChannel::ros2(
            "/cmd_vel",
            Kind::Twist,
            vec![(1, twist_data(0.0, 0.0))],
        )],
    );
    assert!(refusal(&f, "/cmd_vel", FILE_FIELD).contains("at least 2"));
}

#[test]
fn non_finite_numbers_are_refused() {
    let dir = scratch("non-finite");
    let poses = vec![
        pose(0.0, 0.0, IDENTITY, time(0, 0)),
        pose(1.0, f64::NAN, IDENTITY, time(0, 0)),
    ];
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, path_data(poses))],
        )],
    );
    let m = refusal(&f, "/plan", FILE_FIELD);
    assert!(m.contains("pose 1 of"), "{m}");
    assert!(m.contains("non-finite position.y (NaN)"), "{m}");
    let poses = vec![
        pose(0.0, 0.0, [0.0, 0.0, f64::INFINITY, 1.0], time(0, 0)),
        pose(1.0, 0.0, IDENTITY, time(0, 0)),
    ];
    let f = raw_bag(
        &dir,
        "quat.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, path_data(poses))],
        )],
    );
    assert!(refusal(&f, "/plan", FILE_FIELD).contains("orientation.z (inf)"));
    let f = raw_bag(
        &dir,
        "cmd.mcap",
        &[RawChannel::ros2(
            "/cmd_vel",
            Kind::Twist,
            vec![
                (1, twist_data(0.0, 0.0)),
                (2, twist_data(0.0, f64::NEG_INFINITY)),
            ],
        )],
    );
    let m = refusal(&f, "/cmd_vel", FILE_FIELD);
    assert!(
        m.contains("message 1 of topic \"/cmd_vel\" has a non-finite angular.z (-inf)"),
        "{m}"
    );
}

#[test]
fn a_zero_quaternion_is_refused() {
    let dir = scratch("zero-quaternion");
    let poses = vec![
        pose(0.0, 0.0, IDENTITY, time(0, 0)),
        pose(1.0, 0.0, [0.0; 4], time(0, 0)),
    ];
    let f = raw_bag(
        &dir,
        "plan.mcap",
        &[RawChannel::ros2(
            "/plan",
            Kind::Path,
            vec![(1, path_data(poses))],
        )],
    );
    let m = refusal(&f, "/plan", FILE_FIELD);
    assert!(m.contains("pose 1 of") && m.contains("no heading"), "{m}");
}

#[test]
fn files_that_are_not_whole_mcap_are_refused() {
    let dir = scratch("not-mcap");
    let good = dir.join("good.mcap");
    write_twists(&good, "/cmd_vel", &twists(), false).unwrap();
    let bytes = std::fs::read(&good).unwrap();

    let text = dir.join("text.mcap");
    std::fs::write(&text, "t_s,v_mps\n0,0\n").unwrap();
    let m = refusal(&text, "/cmd_vel", FILE_FIELD);
    assert!(m.contains("not an MCAP file"), "{m}");

    let db3 = dir.join("bag.db3");
    std::fs::write(&db3, b"SQLite format 3\0rest").unwrap();
    assert!(refusal(&db3, "/cmd_vel", FILE_FIELD).contains("db3"));

    let empty = dir.join("empty.mcap");
    std::fs::write(&empty, b"").unwrap();
    assert!(refusal(&empty, "/cmd_vel", FILE_FIELD).contains("it is empty"));

    for cut in [9, bytes.len() / 2, bytes.len() - 1] {
        let truncated = dir.join(format!("cut-{cut}.mcap"));
        std::fs::write(&truncated, &bytes[..cut]).unwrap();
        let m = refusal(&truncated, "/cmd_vel", FILE_FIELD);
        assert!(m.contains("truncated or corrupt"), "cut at {cut}: {m}");
        assert!(m.contains("mcap recover"), "{m}");
    }

    // A flipped byte in the middle (inside the compressed chunk) fails its CRC or its
    // decompression.
    let mut flipped = bytes.clone();
    let mid = bytes.len() / 3;
    flipped[mid] ^= 0x55;
    let corrupt = dir.join("corrupt.mcap");
    std::fs::write(&corrupt, &flipped).unwrap();
    let m = refusal(&corrupt, "/cmd_vel", FILE_FIELD);
    assert!(m.contains("truncated or corrupt"), "{m}");

    let folder = dir.join("rosbag2_2026_12_17");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(&good, folder.join("rosbag2_2026_12_17_0.mcap")).unwrap();
    let m = refusal(&folder, "/cmd_vel", FILE_FIELD);
    assert!(m.contains("rosbag2_2026_12_17_0.mcap"), "{m}");

    assert!(matches!(
        read(&dir.join("missing.mcap"), "/cmd_vel"),
        Err(Error::Read { .. })
    ));
}

#[test]
fn encodings_other_than_ros2msg_and_cdr_are_refused() {
    let dir = scratch("encodings");
    let mut json = RawChannel::ros2("/cmd_vel", Kind::Twist, vec![(1, b"{}".to_vec())]);
    json.message_encoding = "json".into();
    let f = raw_bag(&dir, "json.mcap", &[json]);
    let m = refusal(&f, "/cmd_vel", FILE_FIELD);
    assert!(m.contains("\"json\"") && m.contains("\"cdr\""), "{m}");

    let mut idl = RawChannel::ros2("/cmd_vel", Kind::Twist, vec![(1, twist_data(0.0, 0.0))]);
    idl.schema_encoding = "jsonschema".into();
    let f = raw_bag(&dir, "jsonschema.mcap", &[idl]);
    let m = refusal(&f, "/cmd_vel", FILE_FIELD);
    assert!(
        m.contains("\"jsonschema\"") && m.contains("\"ros2msg\""),
        "{m}"
    );
}

#[test]
fn cdr_that_is_not_the_topics_type_is_refused() {
    let dir = scratch("bad-cdr");
    let cases: [(&str, Vec<u8>, &str); 3] = [
        ("short", vec![0x00, 0x01], "too few"),
        ("xcdr2", vec![0x00, 0x07, 0x00, 0x00, 0, 0, 0, 0], "0x0007"),
        // A Twist is 48 bytes: 8 more are not padding.
        (
            "long",
            {
                let mut d = twist_data(0.0, 0.0);
                d.extend([0u8; 8]);
                d
            },
            "8 bytes follow",
        ),
    ];
    for (name, data, expected) in cases {
        let f = raw_bag(
            &dir,
            &format!("{name}.mcap"),
            &[RawChannel::ros2(
                "/cmd_vel",
                Kind::Twist,
                vec![(1, data), (2, twist_data(0.0, 0.0))],
            )],
        );
        let m = refusal(&f, "/cmd_vel", FILE_FIELD);
        assert!(m.contains("message 0 of topic"), "{name}: {m}");
        assert!(m.contains(expected), "{name}: {m}");
    }
    // A Path cut short: its sequence claims more poses than the bytes hold.
    let mut data = path_data(vec![pose(0.0, 0.0, IDENTITY, time(0, 0)); 3]);
    data.truncate(data.len() - 10);
    let f = raw_bag(
        &dir,
        "path.mcap",
        &[RawChannel::ros2("/plan", Kind::Path, vec![(1, data)])],
    );
    let m = refusal(&f, "/plan", FILE_FIELD);
    assert!(
        m.contains("cannot be read") && m.contains("end of input"),
        "{m}"
    );
}

#[test]
fn the_writer_refuses_bad_series_and_leaves_nothing() {
    let dir = scratch("writer");
    let f = dir.join("cmd.mcap");
    let mut t = twists();
    t.t_s[2] = t.t_s[1];
    let e = write_twists(&f, "/cmd_vel", &t, false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("twist 2's time") && e.contains("not later"),
        "{e}"
    );
    let mut t = twists();
    t.v_mps.pop();
    let e = write_twists(&f, "/cmd_vel", &t, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("v_mps has 4 entries"), "{e}");
    let mut p = poses(true);
    p.x_m[1] = f64::NAN;
    let e = write_path(&f, "/plan", "map", &p).unwrap_err().to_string();
    assert!(e.contains("x_m[1] is not finite"), "{e}");
    let e = write(
        &f,
        &[
            BagTopic::Twists {
                topic: "/cmd_vel",
                twists: &twists(),
                stamped: false,
            },
            BagTopic::Twists {
                topic: "/cmd_vel",
                twists: &twists(),
                stamped: true,
            },
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("given twice"), "{e}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    // A file there is replaced whole.
    std::fs::write(&f, "old").unwrap();
    write_twists(&f, "/cmd_vel", &twists(), false).unwrap();
    assert_eq!(read_twists(&f, "/cmd_vel").v_mps, twists().v_mps);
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

/// Writes a bag of a stamped path and stamped twists to `COSIM_BAG_OUT` for an outside check
/// (`scripts/bag_crosscheck.py decode`); does nothing without it.
#[test]
fn write_a_bag_for_an_outside_decoder() {
    let Some(out) = std::env::var_os("COSIM_BAG_OUT") else {
        return;
    };
    write(
        Path::new(&out),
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
            BagTopic::Twists {
                topic: "/cmd_vel_raw",
                twists: &twists(),
                stamped: false,
            },
        ],
    )
    .unwrap();
}

/// A bag written by the Python `mcap-ros2-support` writer (`scripts/bag_crosscheck.py write`):
/// another implementation's schemas, CDR and zstd chunks read as they were written.
#[test]
fn a_bag_written_by_mcap_ros2_python_reads() {
    let f =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/bag/testdata/mcap_ros2_python.mcap");
    let p = read_poses(&f, "/plan");
    assert!(p.stamped);
    assert_close(&p.t_s, &[0.0, 0.25, 0.5, 0.75], 1e-12, "t_s");
    assert_close(&p.x_m, &[0.0, 0.5, 1.0, 1.5], 0.0, "x_m");
    assert_close(&p.y_m, &[0.0, -0.25, -0.5, -0.75], 0.0, "y_m");
    assert_close(&p.theta_rad, &[-0.5, -0.1, 0.3, 0.7], 1e-12, "theta_rad");
    let t = read_twists(&f, "/cmd_vel");
    assert_close(&t.t_s, &[0.0, 0.1, 0.2], 1e-12, "t_s");
    assert_close(&t.v_mps, &[0.0, 0.1, 0.2], 1e-15, "v_mps");
    assert_close(&t.omega_radps, &[0.0, -0.2, -0.4], 1e-15, "omega_radps");
}
