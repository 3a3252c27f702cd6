//! `check`'s verdict cache (issue 38, item 1), through the binary: a second check takes every
//! verdict from the cache with byte-identical reports, `--no-cache` reruns them, a one-byte
//! change of any input kind reruns exactly the scenarios that read it, a corrupt entry is a
//! miss, another build or another verdict-changing option never takes the stored verdicts, and
//! an unusable cache folder is refused naming it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;

/// The scenarios whose row says `cached`, and those that ran (their row gives a wall time).
fn cached_and_ran(o: &Output) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut cached = BTreeSet::new();
    let mut ran = BTreeSet::new();
    for line in stdout(o).lines().filter(|l| !l.starts_with(' ')) {
        let Some(name) = line.split_whitespace().next() else {
            continue;
        };
        if !(line.contains(" PASS ") || line.contains(" DIVERGED ")) {
            continue;
        }
        if line.ends_with("(cached)") {
            cached.insert(name.to_string());
        } else if line.ends_with(" s)") {
            ran.insert(name.to_string());
        }
    }
    (cached, ran)
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|n| n.to_string()).collect()
}

/// `check` of `scenarios` into `dir/out` (the default cache, `dir/out/cache`) with `extra`
/// options; exit 0 or 1 (a verdict), never an error.
#[track_caller]
fn check(dir: &Path, scenarios: &[&Path], extra: &[&str]) -> Output {
    let out = dir.join("out");
    let mut args = vec!["check", "--out", s(&out)];
    args.extend(scenarios.iter().map(|p| s(p)));
    args.extend(extra);
    let o = cosim(&args, dir);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "stdout: {}\nstderr: {}",
        stdout(&o),
        stderr(&o)
    );
    o
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Changes the byte at `at` of `file` to `to` (it must differ).
fn change_byte(file: &Path, at: usize, to: u8) {
    let mut bytes = read(file);
    assert_ne!(bytes[at], to, "{} byte {at}", file.display());
    bytes[at] = to;
    std::fs::write(file, bytes).unwrap();
}

/// Changes the first byte of `needle` in `file` to `to`.
fn change_byte_of(file: &Path, needle: &str, to: u8) {
    let bytes = read(file);
    let at = bytes
        .windows(needle.len())
        .position(|w| w == needle.as_bytes())
        .unwrap_or_else(|| panic!("{needle:?} not in {}", file.display()));
    change_byte(file, at, to);
}

#[test]
fn a_second_check_takes_every_verdict_from_the_cache_with_identical_reports_and_no_cache_reruns_them()
 {
    let dir = scratch("cache_second_check");
    let good = write(&dir, "good.toml", &tiny_scenario("good", "", ""));
    // A diverging scenario: its verdict (exit 1, failed gates) is cached like a passing one.
    let bad = write(
        &dir,
        "slippery.toml",
        &tiny_scenario("slippery", "", "").replace("[friction]", "[friction]\nengine_mu = 0.03"),
    );
    let summary = dir.join("summary.md");
    let md = ["--summary-md", s(&summary)];
    let reports = |dir: &Path| -> Vec<Vec<u8>> {
        ["out/check.json", "out/junit.xml"]
            .iter()
            .map(|f| read(&dir.join(f)))
            .collect()
    };

    let first = check(&dir, &[&good, &bad], &md);
    assert_eq!(first.status.code(), Some(1), "{}", stdout(&first));
    assert_eq!(
        cached_and_ran(&first),
        (set(&[]), set(&["good", "slippery"]))
    );
    assert!(stdout(&first).contains("cache: 0 of 2 verdicts taken from"));
    let fresh = reports(&dir);
    let entries = std::fs::read_dir(dir.join("out/cache")).unwrap().count();
    assert_eq!(entries, 3, "two entries and the marker");

    let second = check(&dir, &[&good, &bad], &md);
    assert_eq!(
        second.status.code(),
        Some(1),
        "the cached divergence still exits 1"
    );
    assert_eq!(
        cached_and_ran(&second),
        (set(&["good", "slippery"]), set(&[]))
    );
    assert!(stdout(&second).contains("cache: 2 of 2 verdicts taken from"));
    assert_eq!(
        reports(&dir),
        fresh,
        "check.json and junit.xml byte-identical"
    );
    let timings = std::fs::read_to_string(dir.join("out/timings.json")).unwrap();
    assert!(timings.contains("\"cached\": true"), "{timings}");
    // The gate lines are the same; only the wall time became `cached`.
    let gates = |o: &Output| -> Vec<String> {
        stdout(o)
            .lines()
            .filter(|l| l.starts_with("  "))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(gates(&first), gates(&second));
    let md_text = std::fs::read_to_string(&summary).unwrap();
    let tables: Vec<&str> = md_text.split("## cosim check\n").skip(1).collect();
    assert_eq!(tables.len(), 2);
    assert_eq!(tables[0], tables[1], "--summary-md the same");

    // --no-cache: every scenario runs, the same reports, the cache untouched.
    let listing = |d: &Path| -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .flatten()
            .map(|e| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    read(&e.path()),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = listing(&dir.join("out/cache"));
    let forced = check(&dir, &[&good, &bad], &["--no-cache"]);
    assert_eq!(
        cached_and_ran(&forced),
        (set(&[]), set(&["good", "slippery"]))
    );
    assert!(!stdout(&forced).contains("cache:"), "{}", stdout(&forced));
    assert_eq!(reports(&dir), fresh);
    assert_eq!(listing(&dir.join("out/cache")), before);
    let elsewhere = dir.join("never");
    check(&dir, &[&good], &["--no-cache"]);
    assert!(!elsewhere.exists());

    // --cache DIR: another folder, empty at first.
    let own = dir.join("ci-cache");
    let o = check(&dir, &[&good], &["--cache", s(&own)]);
    assert_eq!(cached_and_ran(&o), (set(&[]), set(&["good"])));
    let o = check(&dir, &[&good], &["--cache", s(&own)]);
    assert_eq!(cached_and_ran(&o), (set(&["good"]), set(&[])));
}

/// A folder of inputs of every kind, and one scenario per kind that reads it, each reading the
/// one URDF `robot.urdf` unless named otherwise.
struct Fixture {
    dir: PathBuf,
    scenarios: Vec<PathBuf>,
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
}

fn fixture(name: &str) -> Fixture {
    let dir = scratch(name);
    copy(&urdf(), &dir.join("robot.urdf"));
    copy(
        &root().join("data/load_cell_table1.toml"),
        &dir.join("pulls.toml"),
    );
    // The shipped bag with its data section's CRC left out (0, as a recorder that does not
    // compute it writes; the reader then skips the check): a one-byte change of its header
    // record is then a valid bag, not a corrupt one.
    let mut bag = read(&root().join("scenarios/plans/paper_run.mcap"));
    let data_end = bag.len() - 8 - (1 + 8 + 20) - (1 + 8 + 4);
    assert_eq!(bag[data_end..data_end + 9], [0x0F, 4, 0, 0, 0, 0, 0, 0, 0]);
    bag[data_end + 9..data_end + 13].fill(0);
    std::fs::write(dir.join("plan.mcap"), bag).unwrap();
    copy(
        &gallery("mesh_wheels.urdf"),
        &dir.join("mesh_robot/mesh_wheels.urdf"),
    );
    copy(
        &gallery("meshes/tyre.stl"),
        &dir.join("mesh_robot/meshes/tyre.stl"),
    );
    let pkg = gallery("xacro/gallery_xacro_description");
    for f in [
        "package.xml",
        "urdf/gallery_xacro.urdf.xacro",
        "urdf/wheel.xacro",
        "urdf/caster.xacro",
        "urdf/inertia.xacro",
    ] {
        copy(
            &pkg.join(f),
            &dir.join("packages/gallery_xacro_description").join(f),
        );
    }
    write(
        &dir,
        "plan.csv",
        "x_m,y_m\n0.0,0.0\n1e-1,0.0\n0.2,0.005\n0.3,0.01\n0.4,0.01\n0.5,0.005\n0.6,0.0\n",
    );
    let tiny = |name: &str, robot: &str, friction: &str, trajectory: &str| {
        format!(
            "name = \"{name}\"\n[robot]\n{robot}\n[friction]\n{friction}\n[trajectory]\n{trajectory}\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n"
        )
    };
    let points = "points_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]";
    let robot = "urdf = \"robot.urdf\"";
    let mu = "mu = 0.355";
    let xacro_robot = format!(
        "urdf = \"packages/gallery_xacro_description/urdf/gallery_xacro.urdf.xacro\"\npackage_path = [{:?}]\nxacro_args = {{ with_mast = \"false\" }}",
        s(&dir.join("packages"))
    );
    let texts = [
        ("plain", tiny("plain", robot, mu, points)),
        (
            "load_cell",
            tiny(
                "load_cell",
                robot,
                "load_cell_data = \"pulls.toml\"",
                points,
            ),
        ),
        (
            "csv_plan",
            tiny("csv_plan", robot, mu, "file = \"plan.csv\"\ndegree = 3"),
        ),
        (
            "bag_plan",
            // The bag's commands carry their own timing: no cruise speed of ours.
            format!(
                "name = \"bag_plan\"\n[robot]\n{robot}\n[friction]\n{mu}\n[trajectory]\nfile = \"plan.mcap\"\ntopic = \"/cmd_vel\"\ndegree = 3\n[engine]\ndrive = \"feedforward_pi\"\n[tolerances]\nmax_final_position_error_m = 0.05\nmax_path_divergence_m = 0.05\n"
            ),
        ),
        (
            "mesh_robot",
            tiny(
                "mesh_robot",
                "urdf = \"mesh_robot/mesh_wheels.urdf\"",
                mu,
                points,
            ),
        ),
        ("xacro_robot", tiny("xacro_robot", &xacro_robot, mu, points)),
    ];
    let scenarios = texts
        .iter()
        .map(|(name, text)| write(&dir, &format!("{name}.toml"), text))
        .collect();
    Fixture { dir, scenarios }
}

#[test]
fn each_input_kind_changed_by_one_byte_reruns_exactly_the_scenarios_that_read_it() {
    let f = fixture("cache_one_byte");
    let d = &f.dir;
    let all: Vec<&Path> = f.scenarios.iter().map(PathBuf::as_path).collect();
    let names = [
        "plain",
        "load_cell",
        "csv_plan",
        "bag_plan",
        "mesh_robot",
        "xacro_robot",
    ];
    let first = check(d, &all, &[]);
    assert_eq!(cached_and_ran(&first), (set(&[]), set(&names)));
    let reports = read(&d.join("out/check.json"));
    let again = check(d, &all, &[]);
    assert_eq!(cached_and_ran(&again), (set(&names), set(&[])));

    // Each change, and the scenarios that read the file changed. Every change but the xacro
    // one leaves the robot and its path as they were (a comment, a header, a number's last
    // digit within the file's own precision would not): the rerun's reports are the same
    // bytes, so only the key can have told the cache apart.
    type Change = (&'static str, Box<dyn Fn(&Path)>, &'static [&'static str]);
    let changes: Vec<Change> = vec![
        (
            "the scenario file (a space in its name's line)",
            Box::new(|d| change_byte_of(&d.join("plain.toml"), " = \"plain\"", b'\t')),
            &["plain"],
        ),
        (
            "the URDF (a space of its XML declaration)",
            Box::new(|d| change_byte_of(&d.join("robot.urdf"), " version=", b'\t')),
            &["plain", "load_cell", "csv_plan", "bag_plan"],
        ),
        (
            "a mesh (the binary STL's free-text header)",
            Box::new(|d| change_byte(&d.join("mesh_robot/meshes/tyre.stl"), 0, b'B')),
            &["mesh_robot"],
        ),
        (
            "the CSV plan (1e-1 written 1E-1)",
            Box::new(|d| change_byte_of(&d.join("plan.csv"), "e-1", b'E')),
            &["csv_plan"],
        ),
        (
            "the MCAP bag (the library string of its header record)",
            Box::new(|d| change_byte_of(&d.join("plan.mcap"), "cosim 0.1.0", b'C')),
            &["bag_plan"],
        ),
        (
            "the load-cell data (a space)",
            Box::new(|d| change_byte_of(&d.join("pulls.toml"), " = ", b'\t')),
            &["load_cell"],
        ),
        (
            "a file the xacro source includes (the caster's mass, 0.05 to 0.06 kg)",
            Box::new(|d| {
                change_byte_of(
                    &d.join("packages/gallery_xacro_description/urdf/caster.xacro"),
                    "5\" r=",
                    b'6',
                )
            }),
            &["xacro_robot"],
        ),
    ];
    for (what, change, readers) in &changes {
        change(d);
        let o = check(d, &all, &[]);
        let rerun = set(readers);
        let rest: BTreeSet<String> = set(&names).difference(&rerun).cloned().collect();
        assert_eq!(
            cached_and_ran(&o),
            (rest, rerun),
            "after changing {what}:\n{}",
            stdout(&o)
        );
        if !what.starts_with("a file the xacro") {
            assert_eq!(
                read(&d.join("out/check.json")),
                reports,
                "after changing {what}"
            );
        }
        // And nothing more reruns after that.
        let o = check(d, &all, &[]);
        assert_eq!(cached_and_ran(&o), (set(&names), set(&[])), "{what}");
    }
}

#[test]
fn a_corrupt_or_partial_entry_is_a_miss_that_is_rerun_and_replaced() {
    let dir = scratch("cache_corrupt");
    let a = write(&dir, "a.toml", &tiny_scenario("a", "", ""));
    let b = write(
        &dir,
        "b.toml",
        &tiny_scenario("b", "", "[engine]\nsolver_iterations = 5"),
    );
    check(&dir, &[&a, &b], &[]);
    let reports = read(&dir.join("out/check.json"));
    let entries: Vec<PathBuf> = std::fs::read_dir(dir.join("out/cache"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    assert_eq!(entries.len(), 2);
    let whole = read(&entries[0]);
    for damage in [
        whole[..whole.len() / 2].to_vec(), // cut short
        Vec::new(),                        // empty
        b"not an entry\n".to_vec(),        // garbage
        {
            // One digit of a stored number changed: the entry's own hash no longer matches.
            let mut v = whole.clone();
            let at = v.iter().rposition(u8::is_ascii_digit).unwrap();
            v[at] = if v[at] == b'1' { b'2' } else { b'1' };
            v
        },
    ] {
        std::fs::write(&entries[0], &damage).unwrap();
        let o = check(&dir, &[&a, &b], &[]);
        let (cached, ran) = cached_and_ran(&o);
        assert_eq!((cached.len(), ran.len()), (1, 1), "{}", stdout(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
        assert_eq!(read(&dir.join("out/check.json")), reports);
        // Replaced by a whole entry (the same but for the new run's wall time), taken next.
        assert_eq!(
            read(&entries[0]).len(),
            whole.len(),
            "the entry is replaced whole"
        );
        let o = check(&dir, &[&a, &b], &[]);
        assert_eq!(cached_and_ran(&o), (set(&["a", "b"]), set(&[])));
        assert_eq!(read(&dir.join("out/check.json")), reports);
    }
    assert!(temporaries(&dir.join("out/cache")).is_empty());
}

#[test]
fn another_build_or_a_verdict_changing_option_never_takes_the_cached_verdicts() {
    let dir = scratch("cache_build");
    let a = write(&dir, "a.toml", &tiny_scenario("a", "", ""));
    check(&dir, &[&a], &[]);
    assert_eq!(cached_and_ran(&check(&dir, &[&a], &[])).0, set(&["a"]));
    // --allow-slip changes verdicts: its own entries.
    let o = check(&dir, &[&a], &["--allow-slip"]);
    assert_eq!(cached_and_ran(&o), (set(&[]), set(&["a"])));
    let o = check(&dir, &[&a], &["--allow-slip"]);
    assert_eq!(cached_and_ran(&o), (set(&["a"]), set(&[])));
    // A rebuilt binary (here: one byte more at the end of the executable) reruns everything.
    let bin = dir.join("cosim-rebuilt");
    let mut exe = read(Path::new(env!("CARGO_BIN_EXE_cosim")));
    exe.push(0);
    std::fs::write(&bin, exe).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&bin, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let run = |bin: &Path| {
        std::process::Command::new(bin)
            .args(["check", s(&a), "--out", s(&dir.join("out"))])
            .current_dir(&dir)
            .output()
            .unwrap()
    };
    let o = run(&bin);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(cached_and_ran(&o), (set(&[]), set(&["a"])));
    assert_eq!(cached_and_ran(&run(&bin)), (set(&["a"]), set(&[])));
}

#[test]
fn an_unusable_cache_folder_is_refused_naming_it() {
    let dir = scratch("cache_unusable");
    let a = write(&dir, "a.toml", &tiny_scenario("a", "", ""));
    let file = write(&dir, "not_a_folder", "x\n");
    let out = dir.join("out");
    let o = cosim(
        &["check", s(&a), "--out", s(&out), "--cache", s(&file)],
        &dir,
    );
    refused(&o, &["not_a_folder"]);
    // A folder cosim did not write (no marker, not empty), like any output folder.
    let theirs = dir.join("theirs");
    write(&theirs_dir(&theirs), "notes.txt", "mine\n");
    let o = cosim(
        &["check", s(&a), "--out", s(&out), "--cache", s(&theirs)],
        &dir,
    );
    refused(&o, &["theirs", "not written by cosim"]);
    // The scenario's own folder holds its inputs.
    let o = cosim(
        &[
            "check",
            s(&a),
            "--out",
            s(&out),
            "--cache",
            s(&dir),
            "--force",
        ],
        &dir.join("theirs"),
    );
    refused(&o, &["cache_unusable"]);
    let o = cosim(
        &[
            "check",
            s(&a),
            "--out",
            s(&out),
            "--cache",
            s(&out),
            "--no-cache",
        ],
        &dir,
    );
    refused(&o, &["--no-cache"]);
    assert!(!out.join("check.json").exists(), "refused before any run");
}

fn theirs_dir(p: &Path) -> PathBuf {
    std::fs::create_dir_all(p).unwrap();
    p.to_path_buf()
}
