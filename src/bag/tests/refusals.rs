//! Each bag the reader refuses, written message by message, with what its message must name
//! (the file and the field: `trajectory.file` or `trajectory.topic`).

use super::*;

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
