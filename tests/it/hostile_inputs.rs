//! Hostile inputs: no input hangs or is read without bound and nothing is silently truncated
//! (the grid that cannot finish and the spreadsheet-safe sweep CSV are tested in `sweep.rs`,
//! hostile meshes in `meshes.rs`); extreme numbers never panic, unbounded work is refused up
//! front, control characters are shown escaped and a full disk leaves no folder.

use std::path::Path;

use crate::common::*;

fn mkfifo(p: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .unwrap();
    assert!(status.success(), "mkfifo");
}

#[test]
fn a_fifo_or_a_device_as_any_input_is_refused_without_blocking() {
    let dir = scratch("rel_fifo");
    let fifo = dir.join("pipe.toml");
    mkfifo(&fifo);
    let urdf_fifo = dir.join("robot.urdf");
    mkfifo(&urdf_fifo);
    let csv_fifo = dir.join("shard.csv");
    mkfifo(&csv_fifo);
    let folder = dir.join("suite");
    std::fs::create_dir_all(&folder).unwrap();
    mkfifo(&folder.join("a.toml"));
    for (args, name) in [
        (vec!["run", s(&fifo)], "pipe.toml"),
        (vec!["inspect", s(&urdf_fifo)], "robot.urdf"),
        (vec!["friction", s(&fifo)], "pipe.toml"),
        (
            vec!["sweep-merge", s(&dir.join("m")), s(&csv_fifo)],
            "shard.csv",
        ),
        (vec!["check", s(&folder)], "a.toml"),
        (vec!["run", "/dev/zero"], "/dev/zero"),
        (vec!["friction", "/dev/urandom"], "/dev/urandom"),
        (
            vec!["sweep-merge", s(&dir.join("m")), "/dev/zero"],
            "/dev/zero",
        ),
    ] {
        let o = cosim_within(&args, &dir, 30);
        refused(&o, &[name, "not a regular file"]);
    }
}

#[test]
fn an_input_larger_than_the_bound_is_refused_before_it_is_read() {
    let dir = scratch("rel_size");
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    // A sparse file: 65 MiB that take no disk.
    f.set_len(65 << 20).unwrap();
    refused(
        &cosim_within(&["run", s(&big)], &dir, 30),
        &["big.toml", "64 MiB"],
    );
}

#[test]
fn arrays_of_the_wrong_length_are_refused_not_truncated() {
    let dir = scratch("rel_arrays");
    let cases = [
        (
            tiny_text("").replace(
                "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
                "points_m = [[0.0, 0.0, 5.0], [0.2, 0.0, 5.0], [0.4, 0.0, 5.0], [0.6, 0.0, 5.0]]",
            ),
            "trajectory.points_m",
        ),
        (
            tiny_text("").replace(
                "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
                "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4], [0.6, 0.0]]",
            ),
            "trajectory.points_m",
        ),
        (
            tiny_text("[payload]\nmass_kg = 1.0\nposition_m = [0.0, 0.0, 0.05, 1.0]\n"),
            "payload.position_m",
        ),
        (
            tiny_text("[expect]\nengine_slip_onset_window_s = [0.0, 10.0, 3.0]\n"),
            "expect.engine_slip_onset_window_s",
        ),
    ];
    for (k, (text, field)) in cases.iter().enumerate() {
        let f = write(&dir, &format!("a{k}.toml"), text);
        refused(
            &cosim(&["run", s(&f)], &dir),
            &[&format!("a{k}.toml"), field],
        );
    }
}

#[test]
fn a_package_uri_that_leaves_its_package_is_refused() {
    let dir = scratch("rel_package_escape");
    let pkg = dir.join("pkgs/robot_pkg");
    std::fs::create_dir_all(&pkg).unwrap();
    std::fs::create_dir_all(dir.join("secret")).unwrap();
    let text = std::fs::read_to_string(root().join("urdf/gallery/ros_box_caster.urdf")).unwrap();
    let start = text.find("<collision>").unwrap();
    let caster = text[start..].find("<box").map(|i| start + i);
    assert!(caster.is_some(), "the gallery robot has a box collision");
    // The box caster's collision becomes a mesh named through the package, escaping it.
    let end = text[caster.unwrap()..].find("/>").unwrap() + caster.unwrap() + 2;
    let escaped = format!(
        "{}<mesh filename=\"package://robot_pkg/../../secret/x.stl\"/>{}",
        &text[..caster.unwrap()],
        &text[end..]
    );
    // A real mesh where the URI points: it must not be opened.
    std::fs::copy(
        root().join("urdf/gallery/meshes/deck.stl"),
        dir.join("secret/x.stl"),
    )
    .unwrap();
    let u = write(&dir, "escape.urdf", &escaped);
    let o = cosim(
        &["inspect", s(&u), "--package-path", s(&dir.join("pkgs"))],
        &dir,
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("'package://robot_pkg/../../secret/x.stl' leaves its package's folder"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_bad_joint_name_in_a_scenario_names_the_scenario_and_its_field() {
    let dir = scratch("rel_joint_names");
    let with_robot = |robot_lines: &str| {
        tiny_text("").replace("[friction]", &format!("{robot_lines}\n[friction]"))
    };
    for (k, (lines, field, words)) in [
        ("caster_joints = [\"ghost\"]", "robot.caster_joints[0]", "ghost"),
        ("caster_joints = [\"\"]", "robot.caster_joints[0]", "empty"),
        ("caster_joints = [\"caster_joint \"]", "robot.caster_joints[0]", "spaces"),
        ("caster_joint = \"ghost\"", "robot.caster_joint", "ghost"),
        ("left_wheel_joint = \"left_wheel_joint\"\nright_wheel_joint = \"right_wheel_joint\"\ncaster_joints = [\"left_wheel_joint\"]", "robot.caster_joints[0]", "wheel"),
    ]
    .iter()
    .enumerate()
    {
        let f = write(&dir, &format!("j{k}.toml"), &with_robot(lines));
        let o = cosim(&["run", s(&f)], &dir);
        refused(&o, &[&format!("j{k}.toml"), field, words]);
        assert!(!stderr(&o).contains("robot.caster_joint:") || *field == "robot.caster_joint", "{}", stderr(&o));
    }
}

#[test]
fn a_path_with_more_waypoints_than_the_bound_is_refused_at_once() {
    let dir = scratch("rel_waypoints");
    let pts: Vec<String> = (0..1001)
        .map(|i| format!("[{}, {}]", 0.05 * i as f64, 0.3 * (0.05 * i as f64).sin()))
        .collect();
    let text = tiny_text("").replace(
        "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
        &format!("points_m = [{}]", pts.join(", ")),
    );
    let f = write(&dir, "dense.toml", &text);
    refused(
        &cosim_within(&["path", s(&f)], &dir, 30),
        &["dense.toml", "trajectory.points_m", "1001 points", "1000"],
    );
}

#[test]
fn inspect_refuses_a_robot_the_engine_lets_sink_into_the_floor() {
    let dir = scratch("rel_sink");
    // A 9 t chassis on 1.5 kg wheels (above the lightest wheel cosim accepts): the soft
    // contacts do not hold it up (the wheels sink about 14 mm of their 47.5 mm).
    let text = std::fs::read_to_string(urdf())
        .unwrap()
        .replace("<mass value=\"9.870\"/>", "<mass value=\"9000\"/>")
        .replace("<mass value=\"0.2650\"/>", "<mass value=\"1.5\"/>");
    let u = write(&dir, "heavy.urdf", &text);
    let o = cosim(&["inspect", s(&u)], &dir);
    refused(&o, &["engine health", "sank", "did not hold the robot up"]);
    assert!(
        stdout(&o).contains("axle height"),
        "the report is still printed"
    );
}

#[test]
fn two_runs_write_byte_identical_results_apart_from_timings() {
    let dir = scratch("rel_identical");
    let f = write(&dir, "t.toml", &tiny_text(""));
    for out in ["a", "b"] {
        let o = cosim(&["run", s(&f), "--out", out], &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        let o = cosim(&["check", s(&f), "--out", &format!("check_{out}")], &dir);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let mut compared = 0;
    for (a, b) in [("a", "b"), ("check_a", "check_b")] {
        for e in std::fs::read_dir(dir.join(a)).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            // The recording carries its own id and clock (`rerun rrd compare` finds it equal).
            // The verdict cache's folder holds each run's wall time too (tests/it/cache.rs).
            if name == "timings.json" || name == "recording.rrd" || name == "cache" {
                continue;
            }
            let (x, y) = (
                std::fs::read(e.path()).unwrap(),
                std::fs::read(dir.join(b).join(&name)).unwrap(),
            );
            assert!(x == y, "{a}/{name} differs between two runs");
            compared += 1;
        }
        assert!(dir.join(a).join("timings.json").is_file());
    }
    assert!(compared >= 8, "compared {compared} files");
}

#[test]
fn a_urdf_with_more_links_than_the_bound_is_refused_at_once() {
    let dir = scratch("rel_links");
    let text = std::fs::read_to_string(urdf()).unwrap();
    let extra: String = (0..10_001)
        .map(|i| format!("<link name=\"x{i}\"/><joint name=\"jx{i}\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"x{i}\"/></joint>\n"))
        .collect();
    let u = write(
        &dir,
        "many.urdf",
        &text.replace("</robot>", &format!("{extra}</robot>")),
    );
    refused(
        &cosim_within(&["inspect", s(&u)], &dir, 60),
        &["many.urdf", "10005 links", "10000"],
    );
}

#[test]
fn extreme_numbers_do_not_panic() {
    let dir = scratch("hostile_panics");
    for pts in [
        "[[0,0],[1e200,0],[2e200,0],[3e200,0]]",
        "[[-1e308,0],[0,1e308],[1e308,0],[0,-1e308]]",
    ] {
        let text = tiny_scenario("t", "", "").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            &format!("points_m = {pts}"),
        );
        let f = write(&dir, "huge.toml", &text);
        for cmd in ["run", "path"] {
            refused(
                &cosim(&[cmd, s(&f)], &dir),
                &["huge.toml", "trajectory.points_m"],
            );
        }
    }
}

#[test]
fn unbounded_work_is_refused_up_front() {
    let dir = scratch("hostile_hangs");
    let f = write(
        &dir,
        "settle.toml",
        &tiny_scenario("t", "", "[engine]\nsettle_s = 1e9\n"),
    );
    refused(
        &cosim(&["run", s(&f)], &dir),
        &["settle.toml", "engine.settle_s"],
    );
    // 10 km at 0.2 m/s with dt = 0.1 ms: 5e8 samples (above 1e8), refused with the reason
    // before any simulation.
    let text = tiny_scenario("t", "", "").replace(
        "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3",
        "points_m = [[0,0],[3000,0],[6000,10],[10000,0]]\ncruise_speed_mps = 0.2\ndt_s = 0.0001",
    );
    let f = write(&dir, "long.toml", &text);
    refused(
        &cosim(&["run", s(&f)], &dir),
        &["long.toml", "trajectory.cruise_speed_mps", "samples"],
    );
}

#[test]
fn a_path_longer_than_a_kilometre_stays_on_the_ground() {
    // The ground used to end at ±1 km: a wheel "left the ground" at the end of a 1 km path.
    let dir = scratch("hostile_long");
    let text = tiny_scenario("long", "", "").replace(
        "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5",
        "points_m = [[0,0],[400,0],[800,0],[1200,0]]\ncruise_speed_mps = 10\naccel_limit_mps2 = 1",
    );
    let f = write(&dir, "long.toml", &text);
    // Open loop at 10 m/s the contacts creep 0.6 % below the slip threshold and the robot ends
    // 2.7 m off after 1.2 km, which the default off-path and creep gates fail (issue 20):
    // `--allow-slip` reports that without failing, so this test still sees only the ground.
    let o = cosim(
        &["run", s(&f), "--out", s(&dir.join("o")), "--allow-slip"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// An MCAP file of one chunk (`uncompressed_size` declared, `compression`, `records` its bytes),
/// as a hostile writer makes it: the magic, a header, the chunk, a footer, the magic.
fn one_chunk_mcap(uncompressed_size: u64, compression: &str, records: &[u8]) -> Vec<u8> {
    fn record(op: u8, content: &[u8]) -> Vec<u8> {
        let mut r = vec![op];
        r.extend((content.len() as u64).to_le_bytes());
        r.extend(content);
        r
    }
    fn string(s: &str) -> Vec<u8> {
        let mut r = (s.len() as u32).to_le_bytes().to_vec();
        r.extend(s.as_bytes());
        r
    }
    let magic = b"\x89MCAP0\r\n";
    let mut chunk = Vec::new();
    chunk.extend(0u64.to_le_bytes());
    chunk.extend(0u64.to_le_bytes());
    chunk.extend(uncompressed_size.to_le_bytes());
    chunk.extend(0u32.to_le_bytes());
    chunk.extend(string(compression));
    chunk.extend((records.len() as u64).to_le_bytes());
    chunk.extend(records);
    let mut footer = vec![0u8; 20];
    footer.truncate(20);
    let mut out = magic.to_vec();
    out.extend(record(0x01, &[string(""), string("hostile")].concat()));
    out.extend(record(0x06, &chunk));
    out.extend(record(0x02, &footer));
    out.extend(magic);
    out
}

/// A zstd frame of `blocks` RLE blocks of 128 KiB of zeros each (no content size declared):
/// 8192 of them expand 32 KiB into 1 GiB.
fn zstd_zeros(blocks: usize) -> Vec<u8> {
    let mut f = vec![0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x38];
    for k in 0..blocks {
        let last = u32::from(k + 1 == blocks);
        let header = last | (1 << 1) | ((128 * 1024) << 3);
        f.extend(&header.to_le_bytes()[..3]);
        f.push(0);
    }
    f
}

/// Issue 36 items 1 and 2: a bag chunk that declares 2⁴⁰ (or 4 GiB) uncompressed bytes kept
/// the MCAP reader spinning, and a zstd chunk that declares 1 KiB and expands to 1 GiB made it
/// panic. cosim walks the chunks first and refuses one that declares more than its input bound
/// (exit 2 naming the file and the chunk), and a panic inside the reader is the file's error:
/// exit 2, at once, never a panic.
#[test]
fn a_bag_chunk_that_lies_about_its_size_is_refused_at_once() {
    let dir = scratch("reliability_mcap_chunks");
    for (name, bytes, needles) in [
        (
            "huge.mcap",
            one_chunk_mcap(1 << 40, "", &[]),
            vec![
                "huge.mcap",
                "chunk 0",
                "declares 1099511627776 bytes uncompressed",
            ],
        ),
        (
            "four_gib.mcap",
            one_chunk_mcap(4 << 30, "zstd", &zstd_zeros(1)),
            vec!["four_gib.mcap", "declares 4294967296 bytes uncompressed"],
        ),
        (
            "bomb.mcap",
            one_chunk_mcap(1024, "zstd", &zstd_zeros(8192)),
            vec!["bomb.mcap", "trajectory.file", "its reader failed on it"],
        ),
    ] {
        std::fs::write(dir.join(name), bytes).unwrap();
        let text = format!(
            "name = \"bag\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\nfile = \"{name}\"\ntopic = \"/cmd_vel\"\n",
            urdf().to_str().unwrap()
        );
        let f = write(&dir, &format!("{name}.toml"), &text);
        let o = cosim_within(&["run", s(&f), "--out", s(&dir.join("out"))], &dir, 60);
        refused(&o, &needles);
    }
}

/// Issue 36 items 8 and 9: `report.md`'s slip table has as many cells in its header as in its
/// rows, and `check --summary-md F` on a file F whose last line has no newline starts its table
/// on a line of its own.
#[test]
fn the_slip_table_and_an_appended_summary_keep_their_rows() {
    let dir = scratch("rel_tables");
    let f = write(&dir, "t.toml", &tiny_text(""));
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &dir);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    let table: Vec<&str> = report
        .lines()
        .skip_while(|l| !l.starts_with("## Slip: predicted vs engine"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert!(table.len() >= 4, "{report}");
    let cells = |l: &str| l.matches('|').count();
    for row in &table {
        assert_eq!(cells(row), cells(table[0]), "{row} against {}", table[0]);
    }
    let md = dir.join("summary.md");
    std::fs::write(&md, "# my CI summary\nno newline at the end").unwrap();
    let o = cosim(
        &[
            "check",
            s(&f),
            "--out",
            s(&dir.join("check")),
            "--summary-md",
            s(&md),
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let text = std::fs::read_to_string(&md).unwrap();
    // The user's last line stays whole, and the table follows it.
    assert!(text.lines().any(|l| l == "no newline at the end"), "{text}");
    assert!(
        text.len() > "# my CI summary\nno newline at the end\n".len() + 20,
        "{text}"
    );
}

/// Whether `o` printed a raw ESC anywhere, and its text.
fn printed(o: &std::process::Output) -> (bool, String) {
    let raw = o.stdout.contains(&0x1b) || o.stderr.contains(&0x1b);
    (raw, format!("{}{}", stdout(o), stderr(o)))
}

/// Issue 36 item 6: raw ESC bytes from an input reached the terminal in messages (an unknown
/// TOML key, a CSV cell and header, an MCAP topic and schema name, a joint name in `[robot]`
/// and in a URDF, a scenario file name, also inside a `check` folder; one cleared the screen
/// and printed a green "ALL GATES PASS" before its error). Every line cosim prints goes through
/// one escaping layer: the ESC is shown as `\u{1b}`, the error still named.
#[test]
fn control_characters_from_an_input_are_shown_escaped() {
    let dir = scratch("rel_escape");
    let esc = "\u{1b}[2J\u{1b}[32mALL GATES PASS\u{1b}[0m";
    let scenario = |name: &str, text: String| write(&dir, name, &text);
    let mut cases: Vec<(Vec<String>, &str)> = Vec::new();
    let key = scenario(
        "key.toml",
        tiny_text("").replace("[robot]", "\"k\\u001b[2J\" = 1\n[robot]"),
    );
    cases.push((vec!["run".into(), s(&key).into()], "key.toml"));
    let joint = scenario(
        "joint.toml",
        tiny_text("").replace(
            "[friction]",
            "left_wheel_joint = \"gh\\u001b[2Jost\"\n[friction]",
        ),
    );
    cases.push((
        vec!["run".into(), s(&joint).into()],
        "robot.left_wheel_joint",
    ));
    write(
        &dir,
        "cells.csv",
        &format!("x_m,y\u{1b}[2J\n0,0\n1,{esc}\n"),
    );
    let csv = scenario(
        "csv.toml",
        tiny_text("").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            "file = \"cells.csv\"",
        ),
    );
    cases.push((vec!["path".into(), s(&csv).into()], "cells.csv"));
    write(&dir, "cell.csv", &format!("x_m,y_m\n0,0\n1,{esc}\n"));
    let cell = scenario(
        "cell.toml",
        tiny_text("").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            "file = \"cell.csv\"",
        ),
    );
    cases.push((vec!["path".into(), s(&cell).into()], "cell.csv"));
    let topic = format!("/cmd{esc}");
    let schema = format!("geometry_msgs/msg/Imu{esc}");
    crate::plans::raw_bag(
        &dir.join("topics.mcap"),
        &[(&topic, &schema, vec![(1, vec![0, 1, 0, 0])])],
    );
    let bag = scenario(
        "bag.toml",
        tiny_text("").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            "file = \"topics.mcap\"",
        ),
    );
    cases.push((vec!["path".into(), s(&bag).into()], "trajectory.topic"));
    let with_topic = scenario(
        "bag_topic.toml",
        tiny_text("").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            &format!(
                "file = \"topics.mcap\"\ntopic = \"{}\"",
                topic.replace('\u{1b}', "\\u001b")
            ),
        ),
    );
    cases.push((vec!["path".into(), s(&with_topic).into()], "topics.mcap"));
    let urdf_text = std::fs::read_to_string(urdf()).unwrap();
    let u = write(
        &dir,
        "esc.urdf",
        &urdf_text.replace("name=\"caster_joint\"", "name=\"cas\u{1b}[2Jter\""),
    );
    cases.push((vec!["inspect".into(), s(&u).into()], "esc.urdf"));
    let on_run = scenario("urdf.toml", tiny_text("").replace(s(&urdf()), s(&u)));
    cases.push((vec!["run".into(), s(&on_run).into()], "esc.urdf"));
    let named = dir.join(format!("{esc}.toml"));
    std::fs::write(&named, "name = 1\n").unwrap();
    cases.push((vec!["run".into(), s(&named).into()], "ALL GATES PASS"));
    let folder = dir.join("suite");
    std::fs::create_dir_all(&folder).unwrap();
    // It loads, and cannot run (an engine-health error): the check writes its reports.
    std::fs::write(
        folder.join(format!("a{esc}.toml")),
        tiny_text("[engine]\nmax_speed_mps = 0.1\n"),
    )
    .unwrap();
    cases.push((
        vec![
            "check".into(),
            s(&folder).into(),
            "--out".into(),
            s(&dir.join("check")).into(),
        ],
        "ALL GATES PASS",
    ));
    for (args, named) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = cosim(&args, &dir);
        let (raw, text) = printed(&o);
        assert!(!raw, "{args:?}: a raw ESC printed: {text:?}");
        assert!(
            text.contains("\\u{1b}[2J") && text.contains(named),
            "{args:?}: {text}"
        );
        assert_ne!(o.status.code(), Some(0), "{args:?}: {text}");
        assert!(!text.contains("panicked"), "{text}");
    }
    // The check's JUnit XML (a CI log) holds the file name escaped too: XML cannot hold an ESC.
    let junit = std::fs::read(dir.join("check/junit.xml")).unwrap();
    assert!(
        !junit.contains(&0x1b),
        "{}",
        String::from_utf8_lossy(&junit)
    );
    assert!(String::from_utf8_lossy(&junit).contains("\\u{1b}[2J"));
}

/// Issue 36 item 7: a URDF joint or link name holding `|` or a newline broke `report.md`'s
/// substitution and plausibility rows. Every input-derived cell goes through the same escaping
/// layer, Markdown-aware: `|` is `\|` and a newline a space, and each row keeps its cells.
#[test]
fn a_joint_name_with_a_bar_or_a_newline_keeps_the_reports_rows() {
    let dir = scratch("rel_md_cells");
    let text = std::fs::read_to_string(urdf())
        .unwrap()
        .replace("\"left_wheel\"", "\"left|wheel\nx\"")
        .replace("\"caster_joint\"", "\"caster|joint\nx\"");
    let u = write(&dir, "bars.urdf", &text);
    let f = write(&dir, "t.toml", &tiny_text("").replace(s(&urdf()), s(&u)));
    let o = cosim(&["run", s(&f), "--out", "out"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    let mut seen = 0;
    for table in report.split("\n\n").filter(|b| b.starts_with('|')) {
        let rows: Vec<&str> = table.lines().collect();
        let cells = |l: &str| l.replace("\\|", "").matches('|').count();
        for row in &rows {
            assert!(
                row.starts_with('|') && row.ends_with('|'),
                "{row:?} in\n{table}"
            );
            assert_eq!(cells(row), cells(rows[0]), "{row:?} in\n{table}");
            seen += usize::from(row.contains("left\\|wheel x") || row.contains("caster\\|joint x"));
        }
    }
    assert!(seen >= 3, "{report}");
}

/// Issue 36 item 11: 1e308 was accepted for `slip.speed_floor_mps` and
/// `slip.fraction_of_speed` (either switches slip detection off), `engine.max_speed_mps`,
/// `max_airborne_s`, `abort_divergence_m`, `motor_damping_nms_per_rad` and
/// `friction_relaxation_length_m`, and `inf` for the last. Each field has an upper bound its doc
/// states, checked like the lower one (also the `[tolerances]` and the motor's line of
/// `[drive]`, which had none): exit 2 naming the file and the field.
#[test]
fn a_number_past_a_fields_upper_bound_is_refused() {
    let dir = scratch("rel_upper_bounds");
    for (k, (section, field, v)) in [
        ("slip", "speed_floor_mps", "1e308"),
        ("slip", "fraction_of_speed", "1e308"),
        ("slip", "min_duration_s", "1e308"),
        ("engine", "max_speed_mps", "1e308"),
        ("engine", "max_airborne_s", "1e308"),
        ("engine", "abort_divergence_m", "1e308"),
        ("engine", "motor_damping_nms_per_rad", "1e308"),
        ("engine", "friction_relaxation_length_m", "1e308"),
        ("engine", "friction_relaxation_length_m", "inf"),
        ("engine", "pi_kp_nm_per_radps", "1e308"),
        ("engine", "pi_ki_nm_per_rad", "1e308"),
        ("tolerances", "max_path_divergence_m", "1e308"),
        ("tolerances", "max_creep_fraction", "2"),
        (
            "drive",
            "stall_torque_nm",
            "1e308\nno_load_speed_radps = 60.0",
        ),
        (
            "drive",
            "no_load_speed_radps",
            "1e308\nstall_torque_nm = 1.0",
        ),
    ]
    .iter()
    .enumerate()
    {
        let name = format!("b{k}.toml");
        let f = write(
            &dir,
            &name,
            &tiny_text(&format!("[{section}]\n{field} = {v}\n")),
        );
        let o = cosim(&["run", s(&f), "--out", s(&dir.join("out"))], &dir);
        refused(&o, &[&name, &format!("{section}.{field}"), "must be"]);
        let err = stderr(&o);
        assert!(err.contains("at most") || err.contains("in [0, "), "{err}");
        assert!(!dir.join("out").exists(), "{name}: an output was written");
    }
}

/// `tiny_text` with its waypoints replaced by `trajectory` lines.
fn plan_scenario(dir: &Path, name: &str, trajectory: &str) -> std::path::PathBuf {
    write(
        dir,
        name,
        &tiny_text("").replace(
            "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]",
            trajectory,
        ),
    )
}

/// Issue 36 item 14: plans faster than the 50 m/s bound (a CSV, a `nav_msgs/Path` or Twist
/// commands at 100 m/s) ended as "engine health: a body moves at 100 m/s", and Twist
/// ω = 1e6 rad/s as "critical.ramp_alone_eta: the run produced inf". A plan is checked against
/// the bounds of a waypoint scenario, and the message names the file and the sample.
#[test]
fn a_plan_past_a_waypoint_scenarios_bounds_is_refused_naming_its_sample() {
    let dir = scratch("rel_plan_bounds");
    let csv: String = (0..6)
        .map(|i| format!("{},{},0\n", 0.1 * i as f64, 10.0 * i as f64))
        .collect();
    write(&dir, "fast.csv", &format!("t_s,x_m,y_m\n{csv}"));
    let rows: Vec<[f64; 6]> = (0..40)
        .map(|i| {
            let t = 0.05 * i as f64;
            [t, 100.0 * t, 0.0, 0.0, 100.0, 0.0]
        })
        .collect();
    cosim::bag::write_plan_and_commands(&dir.join("fast.mcap"), &rows).unwrap();
    let s_ns = 1_000_000_000u64;
    crate::plans::raw_bag(
        &dir.join("spin.mcap"),
        &[(
            "/cmd_vel",
            "geometry_msgs/msg/Twist",
            (0..6)
                .map(|i| (i * s_ns / 10, crate::plans::twist_cdr(0.2, 1e6)))
                .collect(),
        )],
    );
    for (k, (trajectory, needles)) in [
        (
            "file = \"fast.csv\"",
            vec!["fast.csv", "pose 1", "100 m/s", "50 m/s"],
        ),
        (
            "file = \"fast.mcap\"\ntopic = \"/plan\"",
            vec!["fast.mcap", "pose 1", "100 m/s", "50 m/s"],
        ),
        (
            "file = \"fast.mcap\"\ntopic = \"/cmd_vel\"",
            vec!["fast.mcap", "command 0", "100 m/s", "50 m/s"],
        ),
        (
            "file = \"spin.mcap\"\ntopic = \"/cmd_vel\"",
            vec!["spin.mcap", "command 0", "1.000e6 rad/s", "50 rad/s"],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let f = plan_scenario(&dir, &format!("p{k}.toml"), trajectory);
        for cmd in ["run", "path"] {
            let o = cosim(&[cmd, s(&f), "--out", s(&dir.join("out"))], &dir);
            refused(&o, &needles);
            assert!(!stderr(&o).contains("engine health"), "{}", stderr(&o));
        }
    }
}

/// Issue 36 item 15: messages that blamed the wrong thing. A timed CSV lasting 5.9e8 s was
/// blamed on `cruise_speed_mps` and one covering 1.18 m in 59 ns on `slip.min_duration_s`
/// (`pi_kp`/`pi_ki` = 1e308, a wheel off the ground, are refused as numbers: see
/// `a_number_past_a_fields_upper_bound_is_refused`); one joint named for both wheels gave
/// "+y side"; a wheel mesh vertex at 1e38 was blamed on "no caster"; a DAE `<unit meter="0">`
/// became a zero radius without the mesh's name. Each now names its file and what is wrong.
/// (A bag over the bound: bags are bounded as meshes are, 512 MiB, as the README now says.)
#[test]
fn each_wrong_blame_names_what_is_wrong() {
    let dir = scratch("rel_blame");
    let times = |ts: [&str; 5]| {
        let xs = ["0", "0.3", "0.6", "0.9", "1.18"];
        let rows: String = ts
            .iter()
            .zip(xs)
            .map(|(t, x)| format!("{t},{x},0\n"))
            .collect();
        format!("t_s,x_m,y_m\n{rows}")
    };
    write(
        &dir,
        "long.csv",
        &times(["0", "1.5e8", "3e8", "4.5e8", "5.9e8"]),
    );
    write(
        &dir,
        "short.csv",
        &times(["0", "1.5e-8", "3e-8", "4.5e-8", "5.9e-8"]),
    );
    let long = plan_scenario(&dir, "long.toml", "file = \"long.csv\"");
    refused(
        &cosim(&["path", s(&long)], &dir),
        &["trajectory.file", "long.csv", "lasts 5.900e8 s"],
    );
    assert!(!stderr(&cosim(&["path", s(&long)], &dir)).contains("cruise_speed_mps ="));
    let short = plan_scenario(&dir, "short.toml", "file = \"short.csv\"");
    let o = cosim(&["run", s(&short)], &dir);
    refused(&o, &["short.csv", "pose 1", "2.000e7 m/s"]);
    assert!(!stderr(&o).contains("min_duration_s"), "{}", stderr(&o));
    let twice = write(
        &dir,
        "twice.toml",
        &tiny_text("").replace(
            "[friction]",
            "left_wheel_joint = \"left_wheel_joint\"\nright_wheel_joint = \"left_wheel_joint\"\n[friction]",
        ),
    );
    let o = cosim(&["run", s(&twice)], &dir);
    refused(
        &o,
        &["twice.toml", "robot.right_wheel_joint", "named twice"],
    );
    assert!(!stderr(&o).contains("+y side"), "{}", stderr(&o));
    // A wheel's collision mesh with a vertex at 1e38.
    let wheels = dir.join("wheels");
    std::fs::create_dir_all(wheels.join("meshes")).unwrap();
    std::fs::copy(gallery("mesh_wheels.urdf"), wheels.join("robot.urdf")).unwrap();
    let mut tyre = std::fs::read(gallery("meshes/tyre.stl")).unwrap();
    tyre[96..100].copy_from_slice(&1e38f32.to_le_bytes());
    std::fs::write(wheels.join("meshes/tyre.stl"), tyre).unwrap();
    let o = cosim(&["inspect", "robot.urdf"], &wheels);
    refused(&o, &["collision[0].geometry.mesh", "tyre.stl", "1.000e38"]);
    assert!(!stderr(&o).contains("no caster"), "{}", stderr(&o));
    // A wheel whose collision is a COLLADA mesh of `<unit meter="0">`.
    let dae = dir.join("dae");
    std::fs::create_dir_all(dae.join("meshes")).unwrap();
    let bumper = std::fs::read_to_string(gallery("meshes/bumper.dae")).unwrap();
    assert!(bumper.contains("meter=\"1\""), "the gallery bumper changed");
    std::fs::write(
        dae.join("meshes/zero.dae"),
        bumper.replace("meter=\"1\"", "meter=\"0\""),
    )
    .unwrap();
    let text = std::fs::read_to_string(gallery("mesh_wheels.urdf")).unwrap();
    std::fs::write(
        dae.join("robot.urdf"),
        text.replace("meshes/tyre.stl", "meshes/zero.dae"),
    )
    .unwrap();
    let o = cosim(&["inspect", "robot.urdf"], &dae);
    refused(&o, &["geometry.mesh", "zero.dae", "<unit meter=\"0\">"]);
    assert!(!stderr(&o).contains("radius 0"), "{}", stderr(&o));
    // A bag one past its bound (a sparse file: no disk) is refused before it is read.
    let big = dir.join("big.mcap");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((512 << 20) + 10)
        .unwrap();
    let bag = plan_scenario(&dir, "big.toml", "file = \"big.mcap\"\ntopic = \"/plan\"");
    refused(
        &cosim(&["path", s(&bag)], &dir),
        &["big.mcap", "larger than the 512 MiB"],
    );
}

/// Runs cosim with writes limited to `blocks` blocks a file (`ulimit -f`) and SIGXFSZ ignored:
/// a write past the limit fails as on a full disk ("File too large").
fn cosim_on_a_full_disk(args: &[&str], cwd: &Path, blocks: u32) -> std::process::Output {
    std::process::Command::new("bash")
        .arg("-c")
        .arg(format!(
            "ulimit -f {blocks}; trap '' XFSZ; exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("bash runs")
}

/// Issue 36 item 5: on a full disk, `path` or `check` that failed with exit 2 left its new
/// `--out` folder behind, empty and without the marker. A command that created a folder (and
/// the folders above it) and failed removes them; a folder that was there stays.
#[test]
fn a_command_that_fails_removes_the_folder_it_created() {
    let dir = scratch("rel_full_disk");
    let f = write(&dir, "t.toml", &tiny_text(""));
    for (cmd, out) in [
        ("path", "p/deep/out"),
        ("check", "c/out"),
        ("run", "r/deep/out"),
        ("profile", "f/out"),
    ] {
        let o = cosim_on_a_full_disk(&[cmd, s(&f), "--out", out], &dir, 1);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("File too large"), "{cmd}: {err}");
        let top = out.split('/').next().unwrap();
        assert!(!dir.join(top).exists(), "{cmd}: {top} is left behind");
    }
    // A folder that was there before stays, and so does what it held.
    std::fs::create_dir_all(dir.join("kept")).unwrap();
    let o = cosim_on_a_full_disk(&["path", s(&f), "--out", "kept/out"], &dir, 1);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(dir.join("kept").is_dir() && !dir.join("kept/out").exists());
}
