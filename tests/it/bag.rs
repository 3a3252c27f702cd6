//! ROS 2 bags through `cosim::bag`'s public writer and reader: paths and twists round trip
//! (stamped or not, one topic or two), a bag written by another implementation (the Python
//! `mcap-ros2-support` writer) reads as written, the writer refuses bad series leaving nothing,
//! and files that are not whole MCAP are refused naming `trajectory.file`. (The reader on
//! hand-made messages and its refusals are unit tests in `src/bag/tests.rs`.)

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use cosim::Error;
use cosim::bag::{
    BagMotion, BagPoses, BagTopic, BagTwists, FILE_FIELD, read, write, write_path, write_twists,
};

use crate::common::root;

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch(&format!("bag_{name}"))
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
    let f = root().join("src/bag/testdata/mcap_ros2_python.mcap");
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
