//! Hostile inputs of the second sweep (issue 23): no input hangs or is read without bound and
//! nothing is silently truncated (the grid that cannot finish and the spreadsheet-safe sweep
//! CSV are tested in `sweep.rs`); and those of the first (issue 14): extreme numbers never
//! panic, unbounded work is refused up front.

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
fn a_cylinder_wheel_that_does_not_turn_about_its_joint_is_refused() {
    let dir = scratch("rel_puck");
    let text = std::fs::read_to_string(urdf()).unwrap();
    // The left wheel's collision without the rotation that turns its axis onto the joint axis.
    let i = text
        .find("<collision>\n      <!-- [paper] r = 0.0475 m")
        .unwrap();
    let j = i + text[i..].find("</collision>").unwrap();
    let puck = text[i..j].replace("rpy=\"1.5707963267948966 0 0\"", "rpy=\"0 0 0\"");
    assert_ne!(puck, text[i..j], "the wheel's collision has its rotation");
    let u = write(
        &dir,
        "puck.urdf",
        &format!("{}{}{}", &text[..i], puck, &text[j..]),
    );
    refused(
        &cosim(&["inspect", s(&u)], &dir),
        &["link 'left_wheel'.collision[0].origin.rpy", "flat puck"],
    );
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

/// Issue 36 item 3: a COLLADA `<p>` index past its source (999999999) made mesh-loader panic.
/// Every mesh parser runs guarded: the panic becomes the file's error. As a visual (and the
/// bumper's collision) it is a warning naming the file and the parser's failure, exit 0; as a
/// wheel's collision it is exit 2 naming the field and the file; never a panic.
#[test]
fn a_mesh_parsers_panic_is_the_files_error() {
    let dir = scratch("reliability_dae_index");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let gallery_dir = root().join("urdf/gallery");
    let urdf = std::fs::read_to_string(gallery_dir.join("dae_visuals.urdf")).unwrap();
    std::fs::copy(
        gallery_dir.join("meshes/body.dae"),
        dir.join("meshes/body.dae"),
    )
    .unwrap();
    let bumper = std::fs::read_to_string(gallery_dir.join("meshes/bumper.dae")).unwrap();
    assert!(bumper.contains("<p>2 6 7"), "the gallery bumper changed");
    std::fs::write(
        dir.join("meshes/bumper.dae"),
        bumper.replacen("<p>2 6 7", "<p>999999999 6 7", 1),
    )
    .unwrap();
    std::fs::write(dir.join("visual.urdf"), &urdf).unwrap();
    let o = cosim(&["inspect", "visual.urdf"], &dir);
    let text = format!("{}{}", stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{text}");
    assert!(
        text.contains("bumper.dae: not a readable COLLADA file: the COLLADA parser failed on")
            && !text.contains("panicked"),
        "{text}"
    );
    let start = urdf.find("<link name=\"left_wheel\">").unwrap();
    let end = start + urdf[start..].find("</link>").unwrap();
    let wheel = urdf[start..end].replace(
        "<collision>\n      <origin rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder radius=\"0.036\" length=\"0.02\"/></geometry>\n    </collision>",
        "<collision>\n      <geometry><mesh filename=\"meshes/bumper.dae\"/></geometry>\n    </collision>",
    );
    assert!(wheel.contains("bumper.dae"), "the gallery wheel changed");
    std::fs::write(
        dir.join("wheel.urdf"),
        format!("{}{}{}", &urdf[..start], wheel, &urdf[end..]),
    )
    .unwrap();
    let o = cosim(&["inspect", "wheel.urdf"], &dir);
    refused(
        &o,
        &[
            "'left_wheel'.collision[0].geometry.mesh",
            "bumper.dae",
            "the COLLADA parser failed",
        ],
    );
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

/// Issue 36 item 4: a `package://` visual that is a link to a file outside its package was read
/// and its bytes copied into the recording. A package-relative path must stay inside its
/// package once links are resolved: the visual is not opened, and the warning says why.
#[test]
fn a_package_mesh_that_links_out_of_its_package_is_not_read() {
    let dir = scratch("rel_package_link");
    let meshes = dir.join("pkgs/gallery_description/meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::create_dir_all(dir.join("secret")).unwrap();
    std::fs::copy(
        root().join("urdf/gallery/meshes/deck.stl"),
        dir.join("secret/base.stl"),
    )
    .unwrap();
    std::os::unix::fs::symlink(dir.join("secret/base.stl"), meshes.join("base.stl")).unwrap();
    // A link that stays inside the package is read as before.
    std::fs::copy(
        root().join("urdf/gallery/meshes/deck.stl"),
        meshes.join("lds_real.stl"),
    )
    .unwrap();
    std::os::unix::fs::symlink(meshes.join("lds_real.stl"), meshes.join("lds.stl")).unwrap();
    let urdf = root().join("urdf/gallery/ros_box_caster.urdf");
    let o = cosim(
        &["inspect", s(&urdf), "--package-path", s(&dir.join("pkgs"))],
        &dir,
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("'package://gallery_description/meshes/base.stl'")
            && err.contains("is a link to a file outside its package"),
        "{err}"
    );
    assert!(
        !err.contains("meshes/lds.stl"),
        "the link inside the package is read: {err}"
    );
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
