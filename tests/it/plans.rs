//! The user's own plan as the reference: CSV plans (timed and untimed, noisy), the bag source,
//! and what is refused.

use std::path::{Path, PathBuf};

use crate::common::{cosim, refused, root, s, scratch, stderr, stdout, write};

/// The paper scenario with its `points_m` line replaced by `trajectory` lines, named `name`,
/// written into `dir` (paths made absolute).
pub fn paper_with(dir: &Path, name: &str, trajectory: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper.toml")).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("points_m = "))
        .expect("paper.toml has points_m");
    let replaced = text.replace(line, trajectory);
    assert_ne!(replaced, text, "the points_m line was replaced");
    let named = replaced.replace("name = \"paper\"", &format!("name = \"{name}\""));
    assert_ne!(named, replaced, "the name was replaced");
    let abs = named.replace("\"../", &format!("\"{}/", root().display()));
    assert_ne!(abs, named, "the relative paths were made absolute");
    write(dir, &format!("{name}.toml"), &abs)
}

/// The path's length, m, and the motion's duration, s, from what `cosim path` prints
/// (`N samples (L m, T s), …`).
pub fn path_length_and_duration(said: &str) -> (f64, f64) {
    let inside = said
        .split('(')
        .nth(1)
        .and_then(|x| x.split(')').next())
        .unwrap_or_else(|| panic!("cosim path said: {said}"));
    let mut parts = inside.split(", ");
    let mut number = |unit: &str| -> f64 {
        parts
            .next()
            .and_then(|x| x.strip_suffix(unit))
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("cosim path said: {said}"))
    };
    (number(" m"), number(" s"))
}

/// (t, η left, η right) of the model in a run's `timeseries.csv`.
fn predicted_eta(out: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|c| *c == n).unwrap();
    let (t, l, r) = (col("t_s"), col("eta1_pred"), col("eta2_pred"));
    lines
        .map(|line| {
            let c: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            [c[t], c[l], c[r]]
        })
        .collect()
}

/// A deterministic standard normal sequence (xorshift64* and Box–Muller).
struct Gauss(u64);

impl Gauss {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The paper's reference (`cosim path`) sampled every `every`-th sample as `t_s,x_m,y_m`, with
/// Gaussian noise of `sigma_m` on each coordinate.
fn sampled_paper_plan(dir: &Path, every: usize, sigma_m: f64, timed: bool) -> String {
    let mut g = Gauss(0x9e37_79b9_7f4a_7c15);
    let mut csv = String::from(if timed { "t_s,x_m,y_m\n" } else { "x_m,y_m\n" });
    for r in paper_reference(dir, every) {
        let (x, y) = (r[1] + sigma_m * g.next(), r[2] + sigma_m * g.next());
        if timed {
            csv.push_str(&format!("{},{x},{y}\n", r[0]));
        } else {
            csv.push_str(&format!("{x},{y}\n"));
        }
    }
    csv
}

#[test]
fn the_paper_path_logged_at_20_hz_with_2_mm_noise_predicts_the_waypoint_scenarios_eta() {
    // The stated rule: a cubic least-squares fit, knots every 0.25 m of path and every 0.5 s
    // of time. Tolerances: η RMS difference ≤ 0.01 over the run, ≤ 0.03 away from the
    // acceleration steps at the ends (2 s), max η within 0.04, and no slip predicted.
    let dir = scratch("plan_noisy_paper");
    let plan = write(&dir, "log.csv", &sampled_paper_plan(&dir, 50, 0.002, true));
    let scenario = paper_with(&dir, "paper_log", &format!("file = \"{}\"", s(&plan)));
    let (logged, waypoints) = (dir.join("logged"), dir.join("waypoints"));
    let o = cosim(&["run", s(&scenario), "--out", s(&logged)], &root());
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("path HOLDS"), "{}", stdout(&o));
    let o = cosim(
        &["run", "scenarios/paper.toml", "--out", s(&waypoints)],
        &root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (predicted_eta(&waypoints), predicted_eta(&logged));
    let n = a.len().min(b.len());
    assert!(
        (a.len() as f64 - b.len() as f64).abs() < 0.005 * a.len() as f64,
        "durations: {} vs {} samples",
        a.len(),
        b.len()
    );
    let end = a[n - 1][0];
    let (mut sq, mut interior_max) = (0.0f64, 0.0f64);
    for k in 0..n {
        let d = (a[k][1] - b[k][1]).abs().max((a[k][2] - b[k][2]).abs());
        sq += d * d;
        if a[k][0] > 2.0 && a[k][0] < end - 2.0 {
            interior_max = interior_max.max(d);
        }
    }
    let rms = (sq / n as f64).sqrt();
    assert!(rms <= 0.01, "η RMS difference {rms}");
    assert!(
        interior_max <= 0.03,
        "interior max η difference {interior_max}"
    );
    let max = |v: &[[f64; 3]]| v.iter().map(|r| r[1].max(r[2])).fold(0.0, f64::max);
    assert!(
        (max(&a) - max(&b)).abs() <= 0.04,
        "max η {} vs {}",
        max(&b),
        max(&a)
    );
    let summary = std::fs::read_to_string(logged.join("summary.json")).unwrap();
    assert!(summary.contains("\"predicted_slip\": false"), "{summary}");
}

#[test]
fn an_untimed_csv_plan_is_timed_by_the_scenarios_profile() {
    let dir = scratch("plan_untimed");
    let plan = write(
        &dir,
        "poses.csv",
        &sampled_paper_plan(&dir, 100, 0.0, false),
    );
    let scenario = paper_with(&dir, "paper_untimed", &format!("file = \"{}\"", s(&plan)));
    let out = dir.join("path_out");
    let o = cosim(&["path", s(&scenario), "--out", s(&out)], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    // The waypoint path is 13.000 m at 0.2 m/s with 0.25 m/s² ramps: 65.8 s. The fitted
    // path's length is within 0.1 % of it, so the profile's duration is too.
    let said = stdout(&o);
    let (length, secs) = path_length_and_duration(&said);
    assert!(
        (length - 13.0).abs() < 0.013,
        "fitted length {length} m: {said}"
    );
    assert!((secs - 65.8).abs() < 0.1, "duration {secs} s: {said}");
}

#[test]
fn a_csv_plan_that_is_not_a_plan_is_refused_naming_the_file_and_the_line() {
    let dir = scratch("plan_refused");
    let run = |name: &str, csv: &str, extra: &str| {
        let plan = write(&dir, &format!("{name}.csv"), csv);
        let sc = paper_with(&dir, name, &format!("file = \"{}\"{extra}", s(&plan)));
        cosim(
            &["path", s(&sc), "--out", s(&dir.join(format!("{name}_out")))],
            &root(),
        )
    };
    let back = "t_s,x_m,y_m\n0,0,0\n1,1,0\n0.5,2,0\n3,3,0\n4,4,0\n";
    refused(
        &run("back_in_time", back, ""),
        &["back_in_time.csv", "pose 2 time", "must increase"],
    );
    refused(
        &run("unknown_column", "t_s,x_m,y_m,speed\n", ""),
        &["unknown_column.csv", "unknown column 'speed'"],
    );
    refused(
        &run("nan_cell", "x_m,y_m\n0,0\n1,NaN\n2,0\n3,0\n", ""),
        &["nan_cell.csv", "line 3, column y_m", "not finite"],
    );
    refused(
        &run(
            "with_topic",
            "x_m,y_m\n0,0\n1,0\n2,0\n3,0\n",
            "\ntopic = \"/plan\"",
        ),
        &["trajectory.topic", "a CSV plan has none"],
    );
    refused(
        &run("too_few", "x_m,y_m\n0,0\n1,0\n", ""),
        &["too_few.csv", "at least 4"],
    );
    refused(
        &run("far", "x_m,y_m\n0,0\n1e300,0\n2e300,0\n3e300,1\n", ""),
        &["far.csv", "pose 1", "farther than 10000 m"],
    );
    refused(
        &run("zigzag", "x_m,y_m\n0,0\n1,0\n0,0\n1,0\n0,0\n1,0\n", ""),
        &["trajectory.file", "cusp"],
    );
    let both = paper_with(
        &dir,
        "both",
        "points_m = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.5], [3.0, 0.5]]\nfile = \"x.csv\"",
    );
    refused(
        &cosim(
            &["path", s(&both), "--out", s(&dir.join("both_out"))],
            &root(),
        ),
        &["trajectory.file", "either points_m or file"],
    );
    let missing = paper_with(&dir, "missing", "file = \"no_such_plan.csv\"");
    refused(
        &cosim(
            &["path", s(&missing), "--out", s(&dir.join("missing_out"))],
            &root(),
        ),
        &["trajectory.file", "no such file", "no_such_plan.csv"],
    );
}

/// The paper's reference (`cosim path`) every `every`-th sample: (t, x, y, θ, V, Ω).
fn paper_reference(dir: &Path, every: usize) -> Vec<[f64; 6]> {
    reference_of(dir, &root().join("scenarios/paper.toml"), every)
}

/// A scenario's reference (`cosim path`) every `every`-th sample: (t, x, y, θ, V, Ω).
fn reference_of(dir: &Path, scenario: &Path, every: usize) -> Vec<[f64; 6]> {
    let out = dir.join("path");
    let o = cosim(&["path", s(scenario), "--out", s(&out), "--force"], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("reference.csv")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    rows.iter()
        .enumerate()
        .filter(|(k, _)| k % every == 0 || k + 1 == rows.len())
        .map(|(_, r)| [r[0], r[2], r[3], r[4], r[7], r[9]])
        .collect()
}

/// A bag with the paper's plan on `/plan` (a stamped `nav_msgs/Path`) and its commands on
/// `/cmd_vel` (`geometry_msgs/TwistStamped`), both every 50 ms.
fn paper_bag(dir: &Path) -> PathBuf {
    let file = dir.join("run.mcap");
    cosim::bag::write_plan_and_commands(&file, &paper_reference(dir, 50)).unwrap();
    file
}

#[test]
fn a_bag_with_a_plan_and_its_commands_is_read_by_either_topic() {
    let dir = scratch("plan_bag");
    let bag = paper_bag(&dir);
    // The plan: the paper path, timed by its stamps; it holds as the waypoint scenario does.
    let sc = paper_with(
        &dir,
        "from_plan",
        &format!("file = \"{}\"\ntopic = \"/plan\"", s(&bag)),
    );
    let o = cosim(&["run", s(&sc), "--out", s(&dir.join("plan_out"))], &root());
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("path HOLDS"), "{}", stdout(&o));
    // The commands, integrated from (0, 0, 0) with each held for 50 ms: a path as long as the
    // distance the commands drive (∑ V Δt = 13.0 m to the hold's error), timed by the bag.
    let sc = paper_with(
        &dir,
        "from_commands",
        &format!("file = \"{}\"\ntopic = \"/cmd_vel\"", s(&bag)),
    );
    let o = cosim(&["path", s(&sc), "--out", s(&dir.join("cmd_out"))], &root());
    assert!(o.status.success(), "{}", stderr(&o));
    let said = stdout(&o);
    let (length, secs) = path_length_and_duration(&said);
    assert!(
        (length - 13.0).abs() < 0.03,
        "integrated path {length} m: {said}"
    );
    assert!(
        (secs - 65.8).abs() < 0.1,
        "the bag's timing: {secs} s: {said}"
    );
}

/// A raw channel: topic, schema name, messages as (log time ns, CDR).
pub(crate) type RawChannel<'a> = (&'a str, &'a str, Vec<(u64, Vec<u8>)>);

/// Writes an MCAP file of raw channels.
pub(crate) fn raw_bag(file: &Path, channels: &[RawChannel<'_>]) {
    let mut w = mcap::Writer::new(std::io::BufWriter::new(
        std::fs::File::create(file).unwrap(),
    ))
    .unwrap();
    for (topic, schema, messages) in channels {
        let sid = w.add_schema(schema, "ros2msg", b"# test schema\n").unwrap();
        let cid = w
            .add_channel(sid, topic, "cdr", &std::collections::BTreeMap::new())
            .unwrap();
        for (seq, (t, data)) in messages.iter().enumerate() {
            let header = mcap::records::MessageHeader {
                channel_id: cid,
                sequence: seq as u32,
                log_time: *t,
                publish_time: *t,
            };
            w.write_to_known_channel(&header, data).unwrap();
        }
    }
    w.finish().unwrap();
}

/// A `geometry_msgs/msg/Twist` as little-endian CDR: V along x, Ω about z.
pub(crate) fn twist_cdr(v: f64, omega: f64) -> Vec<u8> {
    let mut b = vec![0, 1, 0, 0];
    for x in [v, 0.0, 0.0, 0.0, 0.0, omega] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b
}

#[test]
fn a_bag_that_cannot_be_a_plan_is_refused_naming_the_topic_and_what_the_file_holds() {
    let dir = scratch("plan_bag_refused");
    let bag = paper_bag(&dir);
    let path_of = |name: &str, file: &Path, topic: Option<&str>| {
        let t = topic.map_or(String::new(), |t| format!("\ntopic = \"{t}\""));
        let sc = paper_with(&dir, name, &format!("file = \"{}\"{t}", s(file)));
        cosim(
            &["path", s(&sc), "--out", s(&dir.join(format!("{name}_out")))],
            &root(),
        )
    };
    // Two topics and no topic key: the message lists both with their types.
    refused(
        &path_of("no_topic", &bag, None),
        &[
            "trajectory.topic",
            "/plan (nav_msgs/msg/Path",
            "/cmd_vel (geometry_msgs/msg/TwistStamped",
        ],
    );
    refused(
        &path_of("unknown_topic", &bag, Some("/odom")),
        &[
            "trajectory.topic",
            "no topic \"/odom\"",
            "/plan",
            "/cmd_vel",
        ],
    );
    let imu = dir.join("imu.mcap");
    raw_bag(
        &imu,
        &[("/imu", "sensor_msgs/msg/Imu", vec![(1, vec![0, 1, 0, 0])])],
    );
    refused(
        &path_of("wrong_type", &imu, Some("/imu")),
        &[
            "trajectory.topic",
            "sensor_msgs/msg/Imu",
            "nav_msgs/msg/Path",
        ],
    );
    let empty = dir.join("empty.mcap");
    raw_bag(&empty, &[("/cmd_vel", "geometry_msgs/msg/Twist", vec![])]);
    refused(
        &path_of("empty_topic", &empty, Some("/cmd_vel")),
        &["trajectory.topic", "/cmd_vel", "no messages"],
    );
    let back = dir.join("back.mcap");
    let s_ns = 1_000_000_000u64;
    raw_bag(
        &back,
        &[(
            "/cmd_vel",
            "geometry_msgs/msg/Twist",
            vec![
                (10 * s_ns, twist_cdr(0.2, 0.0)),
                (11 * s_ns, twist_cdr(0.2, 0.1)),
                (10 * s_ns + 500_000_000, twist_cdr(0.2, 0.1)),
                (12 * s_ns, twist_cdr(0.2, 0.0)),
            ],
        )],
    );
    refused(
        &path_of("back_in_time", &back, Some("/cmd_vel")),
        &["back.mcap", "message 2", "not later than"],
    );
    let not_mcap = write(&dir, "notes.mcap", "this is not a bag\n");
    refused(
        &path_of("not_mcap", &not_mcap, Some("/plan")),
        &["notes.mcap", "not an MCAP file"],
    );
}

/// The shipped examples `scenarios/plans/paper_log.csv` (the paper path logged at 20 Hz with
/// 2 mm noise) and `scenarios/plans/paper_run.mcap` (its `/plan` and `/cmd_vel`), which
/// `scenarios/paper_from_log.toml` and `scenarios/paper_from_bag.toml` read (and `cosim check`
/// runs), are what these tests write. `COSIM_WRITE_EXAMPLES=1` rewrites them.
#[test]
fn the_shipped_plan_examples_are_what_the_tests_write_and_read_back() {
    let dir = scratch("plan_examples");
    let shipped = root().join("scenarios/plans");
    let csv = sampled_paper_plan(&dir, 50, 0.002, true);
    let bag = std::fs::read(paper_bag(&dir)).unwrap();
    if std::env::var_os("COSIM_WRITE_EXAMPLES").is_some() {
        std::fs::create_dir_all(&shipped).unwrap();
        std::fs::write(shipped.join("paper_log.csv"), &csv).unwrap();
        std::fs::write(shipped.join("paper_run.mcap"), &bag).unwrap();
    }
    let stale = "stale: rerun with COSIM_WRITE_EXAMPLES=1";
    assert!(
        std::fs::read_to_string(shipped.join("paper_log.csv")).unwrap() == csv,
        "scenarios/plans/paper_log.csv is {stale}"
    );
    assert!(
        std::fs::read(shipped.join("paper_run.mcap")).unwrap() == bag,
        "scenarios/plans/paper_run.mcap is {stale}"
    );
    for name in ["paper_from_log", "paper_from_bag"] {
        let out = dir.join(name);
        let sc = format!("scenarios/{name}.toml");
        let o = cosim(&["run", &sc, "--out", s(&out)], &root());
        assert!(o.status.success(), "{name}: {}{}", stdout(&o), stderr(&o));
        assert!(stdout(&o).contains("path HOLDS"), "{}", stdout(&o));
        let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
        assert!(summary.contains("\"timed_by_plan\": true"), "{summary}");
    }
}

/// A tight S-bend: two quarter circles of radius 0.5 m, turning left then right, between
/// straights, as waypoints 0.2 m apart on the arcs, driven at 0.6 m/s.
fn tight_s_bend(dir: &Path, name: &str, trajectory: &str) -> PathBuf {
    let mut pts = vec![[0.0, 0.0], [0.5, 0.0]];
    let q = std::f64::consts::FRAC_PI_2 / 4.0;
    pts.extend((1..=4).map(|k| {
        let a = -std::f64::consts::FRAC_PI_2 + k as f64 * q;
        [0.5 + 0.5 * a.cos(), 0.5 + 0.5 * a.sin()]
    }));
    pts.extend((1..=4).map(|k| {
        let a = std::f64::consts::PI - k as f64 * q;
        [1.5 + 0.5 * a.cos(), 0.5 + 0.5 * a.sin()]
    }));
    pts.extend([[2.0, 1.0], [2.5, 1.0]]);
    let points: Vec<String> = pts
        .iter()
        .map(|p| format!("[{}, {}]", p[0], p[1]))
        .collect();
    let trajectory = if trajectory.is_empty() {
        format!("points_m = [{}]\ncruise_speed_mps = 0.6", points.join(", "))
    } else {
        trajectory.to_string()
    };
    write(
        dir,
        &format!("{name}.toml"),
        &format!(
            "name = \"{name}\"\n[robot]\nurdf = \"{}\"\n[friction]\nmu = 0.355\n[trajectory]\n{trajectory}\naccel_limit_mps2 = 1.0\n",
            s(&root().join("urdf/ddmr.urdf"))
        ),
    )
}

/// max η of a scenario's run (`summary.json`'s analytic max η).
fn run_max_eta(dir: &Path, scenario: &Path) -> f64 {
    let out = dir.join(format!(
        "{}_out",
        scenario.file_stem().unwrap().to_str().unwrap()
    ));
    let o = cosim(&["run", s(scenario), "--out", s(&out), "--force"], &root());
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    j["analytic"]["max_eta"].as_f64().unwrap()
}

/// Issue 34: the plan fit is faithful to tight bends. A clean 20 Hz log of the tight S-bend
/// (3 cm between poses), as a CSV and as a bag's `/plan`, gives the waypoint path's max η within
/// 2 % (the clean-log rule: the penalised spline whose residual matches the log's own noise);
/// the same motion's `/cmd_vel` within 3 % (its poses are integrated from the 20 Hz commands:
/// −2.8 % measured, −10.6 % with uniform knots). With the uniform 0.25 m knots of a noisy log
/// the CSV would be 10 % low.
#[test]
fn a_clean_tight_bend_log_keeps_the_waypoint_paths_max_eta() {
    let dir = scratch("plan_tight_bend");
    let source = tight_s_bend(&dir, "waypoints", "");
    let truth = run_max_eta(&dir, &source);
    let rows = reference_of(&dir, &source, 50);
    let mut csv = String::from("t_s,x_m,y_m,theta_rad\n");
    for r in &rows {
        csv.push_str(&format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]));
    }
    let plan = write(&dir, "clean.csv", &csv);
    let bag = dir.join("run.mcap");
    cosim::bag::write_plan_and_commands(&bag, &rows).unwrap();
    for (name, file) in [
        ("csv", format!("file = \"{}\"", s(&plan))),
        ("plan", format!("file = \"{}\"\ntopic = \"/plan\"", s(&bag))),
        (
            "cmd_vel",
            format!("file = \"{}\"\ntopic = \"/cmd_vel\"", s(&bag)),
        ),
        (
            "uniform",
            format!("file = \"{}\"\nfit_knot_spacing_m = 0.25", s(&plan)),
        ),
    ] {
        let eta = run_max_eta(&dir, &tight_s_bend(&dir, name, &file));
        let off = eta / truth - 1.0;
        if name == "uniform" {
            assert!(
                off < -0.05,
                "the uniform rule smooths the bend: {eta} vs {truth}"
            );
        } else {
            let within = if name == "cmd_vel" { 0.03 } else { 0.02 };
            assert!(
                off.abs() <= within,
                "{name}: max η {eta} against the waypoints' {truth}"
            );
        }
    }
}

/// Issue 34 (and issue 36 item 12): a CSV plan that drives backwards along −x with θ = 0 is
/// refused as input, naming the file and the pose, instead of being fitted as a forward motion.
#[test]
fn a_plan_that_drives_backwards_is_refused_naming_the_pose() {
    let dir = scratch("plan_reversing");
    let mut csv = String::from("t_s,x_m,y_m,theta_rad\n");
    for k in 0..40 {
        csv.push_str(&format!("{},{},0,0\n", 0.05 * k as f64, -0.02 * k as f64));
    }
    let plan = write(&dir, "reverse.csv", &csv);
    let sc = tight_s_bend(&dir, "reverse", &format!("file = \"{}\"", s(&plan)));
    let o = cosim(&["run", s(&sc), "--out", s(&dir.join("o"))], &root());
    let text = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("reverse.csv")
            && text.contains("pose 0")
            && text.contains("drives backwards"),
        "{text}"
    );
}
