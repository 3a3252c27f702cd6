//! Every command that writes keeps a user's files (issue 23, data): one rule for `run`, `path`,
//! `sweep`, `sweep-merge`, `check`, `bench` and `findings` — cosim writes only into folders it
//! wrote (a `.cosim-output` marker that is a regular file) or new or empty ones, unless
//! `--force`; a killed run's temporaries are cleared by the next run beside them. And the
//! output folder's own rules (issue 14): a user's file in it is left intact, a path into a
//! user's folder is refused without a partial, a signal in the write phase leaves no
//! temporary, `--force` never replaces one of the command's inputs.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;

/// A short straight scenario (0.6 m at 0.3 m/s).
fn tiny(dir: &Path) -> PathBuf {
    let text = format!(
        "name = \"t\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n",
        urdf().to_str().unwrap()
    );
    let p = dir.join("t.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Every file under `dir` with its bytes, sorted by path.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let t = std::fs::symlink_metadata(&p).unwrap().file_type();
            if t.is_dir() {
                stack.push(p);
            } else if t.is_symlink() {
                out.push((
                    p.clone(),
                    std::fs::read_link(&p)
                        .unwrap()
                        .into_os_string()
                        .into_encoded_bytes(),
                ));
            } else {
                out.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// A user's folder holding files with the names cosim writes.
fn users_folder(parent: &Path, names: &[&str]) -> PathBuf {
    let d = parent.join("mine");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("notes.txt"), "my notes\n").unwrap();
    for n in names {
        std::fs::write(d.join(n), format!("my own {n}\n")).unwrap();
    }
    d
}

#[track_caller]
fn refused_unchanged(o: &Output, folder: &Path, before: &[(PathBuf, Vec<u8>)], needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(err.contains(needle), "message lacks {needle:?}: {err}");
    assert!(err.contains("--force"), "message gives no way on: {err}");
    assert_eq!(snapshot(folder), before, "the user's files changed");
}

#[test]
fn path_keeps_a_users_file_and_its_neighbours() {
    let dir = scratch("user_files_path");
    let f = tiny(&dir);
    let home = dir.join("h/user");
    std::fs::create_dir_all(&home).unwrap();
    std::fs::write(home.join("notes.txt"), "my notes\n").unwrap();
    std::fs::write(home.join("notes.features.csv"), "my features\n").unwrap();
    let before = snapshot(&dir.join("h"));
    let o = cosim(&["path", s(&f), "--out", s(&home.join("notes.txt"))], &dir);
    refused_unchanged(&o, &dir.join("h"), &before, "notes.txt");
    // A folder of the user's holding files of the names `path` writes.
    let mine = users_folder(
        &dir,
        &["reference.csv", "features.csv", "mydata.features.csv"],
    );
    let before = snapshot(&mine);
    let o = cosim(&["path", s(&f), "--out", s(&mine)], &dir);
    refused_unchanged(&o, &mine, &before, "not written by cosim");
    // --force writes, and its own folder is written again without it.
    let o = cosim(&["path", s(&f), "--out", s(&mine), "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "my notes\n"
    );
    assert!(
        std::fs::read_to_string(mine.join("reference.csv"))
            .unwrap()
            .starts_with("t_s,")
    );
    let o = cosim(&["path", s(&f), "--out", s(&dir.join("p"))], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cosim(&["path", s(&f), "--out", s(&dir.join("p"))], &dir);
    assert!(
        o.status.success(),
        "a folder cosim wrote is written again: {}",
        stderr(&o)
    );
}

#[test]
fn sweep_sweep_merge_check_and_bench_keep_a_users_folder() {
    let dir = scratch("user_files_folders");
    let f = tiny(&dir);
    let mine = users_folder(
        &dir,
        &[
            "sweep.csv",
            "junit.xml",
            "check.json",
            "bench.json",
            "critical.json",
        ],
    );
    let before = snapshot(&mine);
    let sweep = [
        "sweep",
        s(&f),
        "--vary",
        "speed=0.2,0.3",
        "--no-engine-critical",
        "--out",
        s(&mine),
    ];
    refused_unchanged(&cosim(&sweep, &dir), &mine, &before, "not written by cosim");
    refused_unchanged(
        &cosim(&["check", s(&f), "--out", s(&mine)], &dir),
        &mine,
        &before,
        "not written by cosim",
    );
    refused_unchanged(
        &cosim(&["bench", s(&f), "--out", s(&mine)], &dir),
        &mine,
        &before,
        "not written by cosim",
    );
    // sweep-merge: shards written by cosim into its own folder, merged into the user's.
    let shards = dir.join("shards");
    for k in ["0/2", "1/2"] {
        let o = cosim(
            &[
                "sweep",
                s(&f),
                "--vary",
                "speed=0.2,0.3",
                "--no-engine-critical",
                "--shard",
                k,
                "--out",
                s(&shards),
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let a = shards.join("sweep.shard-0-of-2.csv");
    let b = shards.join("sweep.shard-1-of-2.csv");
    refused_unchanged(
        &cosim(&["sweep-merge", s(&mine), s(&a), s(&b)], &dir),
        &mine,
        &before,
        "not written by cosim",
    );
    // Into the shards' own folder (cosim's): the merge lands beside them, shards untouched.
    let shard_bytes = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let o = cosim(&["sweep-merge", s(&shards), s(&a), s(&b)], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(shards.join("sweep.csv").is_file());
    assert_eq!(
        (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap()),
        shard_bytes
    );
    // --force adds to the user's folder and leaves its other files alone.
    let o = cosim(&["check", s(&f), "--out", s(&mine), "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "my notes\n"
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("sweep.csv")).unwrap(),
        "my own sweep.csv\n"
    );
    assert!(
        std::fs::read_to_string(mine.join("junit.xml"))
            .unwrap()
            .starts_with("<?xml")
    );
}

#[test]
fn findings_replaces_only_a_findings_document() {
    let dir = scratch("user_files_findings");
    let scenarios = dir.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    let mine = dir.join("notes.md");
    std::fs::write(&mine, "# My notes\n").unwrap();
    let o = cosim(
        &["findings", "--scenarios", s(&scenarios), "--out", s(&mine)],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("notes.md") && stderr(&o).contains("not written by cosim"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "# My notes\n");
}

#[test]
fn a_marker_that_is_a_link_does_not_make_a_folder_cosims() {
    let dir = scratch("user_files_marker_link");
    let f = tiny(&dir);
    let elsewhere = dir.join("marker_target");
    std::fs::write(&elsewhere, "any file\n").unwrap();
    let mine = users_folder(&dir, &["summary.json"]);
    std::os::unix::fs::symlink(&elsewhere, mine.join(".cosim-output")).unwrap();
    let before = snapshot(&dir);
    for args in [
        vec!["run", s(&f), "--out", s(&mine)],
        vec!["check", s(&f), "--out", s(&mine)],
    ] {
        refused_unchanged(&cosim(&args, &dir), &dir, &before, "not written by cosim");
    }
}

/// The id of a process that has ended.
fn dead_pid() -> u32 {
    let mut c = std::process::Command::new("true").spawn().unwrap();
    let pid = c.id();
    c.wait().unwrap();
    pid
}

#[test]
fn a_killed_runs_temporaries_are_cleared_by_the_next_run() {
    let dir = scratch("user_files_stale");
    let f = tiny(&dir);
    let pid = dead_pid();
    let stale = [
        dir.join(format!(".cosim-partial-{pid}-0")),
        dir.join(format!(".cosim-old-{pid}-1")),
    ];
    for p in &stale {
        std::fs::create_dir_all(p).unwrap();
        std::fs::write(p.join("summary.json"), "{}").unwrap();
    }
    // A live process's temporary (this test's) and a user's look-alike are left alone.
    let live = dir.join(format!(".cosim-partial-{}-0", std::process::id()));
    std::fs::create_dir_all(&live).unwrap();
    let lookalike = dir.join(".cosim-partial-notes");
    std::fs::write(&lookalike, "mine\n").unwrap();
    let o = cosim(&["run", s(&f), "--out", s(&dir.join("o"))], &dir);
    assert!(
        o.status.success() || o.status.code() == Some(1),
        "{}",
        stderr(&o)
    );
    for p in &stale {
        assert!(!p.exists(), "{} survived the rerun", p.display());
    }
    assert!(live.exists() && lookalike.exists());
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".cosim-old"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn an_output_folder_holding_a_users_file_is_left_intact() {
    let dir = scratch("hostile_out_user");
    let f = write(&dir, "t.toml", &tiny_scenario("t", "", ""));
    let out = dir.join("mine");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "precious").unwrap();
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    refused(&o, &["mine", "--force"]);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "precious"
    );
    // A regular file at --out is not turned into a folder either.
    let file = write(&dir, "results", "a user's file");
    refused(
        &cosim(&["run", s(&f), "--out", s(&file)], &dir),
        &["results"],
    );
    // Nor by a sweep or a check (refused before their computation).
    let sweep = [
        "sweep",
        s(&f),
        "--vary",
        "speed=0.2",
        "--no-engine-critical",
    ];
    refused(
        &cosim(&[&sweep[..], &["--out", s(&file)]].concat(), &dir),
        &["results"],
    );
    refused(
        &cosim(&["check", s(&f), "--out", s(&file)], &dir),
        &["results"],
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "a user's file");
    // Never the working folder, an ancestor of it or of an input, or '/', even with --force.
    for bad in [".", "/", "..", "sub/.", s(&dir)] {
        let o = cosim(&["run", s(&f), "--out", bad, "--force"], &dir);
        refused(&o, &["refusing"]);
    }
    let inputs = dir.join("inputs");
    std::fs::create_dir_all(&inputs).unwrap();
    let g = write(&inputs, "g.toml", &tiny_scenario("g", "", ""));
    refused(
        &cosim(&["run", s(&g), "--out", s(&inputs), "--force"], &dir),
        &["input file"],
    );
    assert!(g.is_file());
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn cosim_replaces_its_own_output_folder_and_force_replaces_others() {
    let dir = scratch("hostile_out_own");
    let f = write(&dir, "t.toml", &tiny_scenario("t", "", ""));
    let out = dir.join("o");
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join(".cosim-output").is_file());
    let o = cosim(&["run", s(&f), "--out", s(&out)], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // --force replaces a foreign folder; a 250-byte output name works (short temporaries).
    let long = dir.join("x".repeat(250));
    std::fs::create_dir_all(&long).unwrap();
    std::fs::write(long.join("other.txt"), "x").unwrap();
    let o = cosim(&["run", s(&f), "--out", s(&long), "--force"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(long.join("summary.json").is_file() && !long.join("other.txt").exists());
    // A name above 255 bytes is refused before the computation.
    let o = cosim(&["run", s(&f), "--out", &"y".repeat(300)], &dir);
    refused(&o, &["255"]);
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn path_into_a_users_folder_is_refused_without_a_partial() {
    let dir = scratch("hostile_path_dir");
    let f = write(&dir, "t.toml", &tiny_scenario("t", "", ""));
    let target = dir.join("existing");
    std::fs::create_dir_all(&target).unwrap();
    std::fs::write(target.join("features.csv"), "mine\n").unwrap();
    refused(
        &cosim(&["path", s(&f), "--out", s(&target)], &dir),
        &["existing", "not written by cosim"],
    );
    assert_eq!(
        std::fs::read_to_string(target.join("features.csv")).unwrap(),
        "mine\n"
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(
        temporaries(&target).is_empty(),
        "{:?}",
        temporaries(&target)
    );
}

#[test]
fn sigterm_or_sighup_in_the_write_phase_leaves_no_temporary() {
    signal_in_the_write_phase(libc::SIGTERM, "hostile_sigterm");
    signal_in_the_write_phase(libc::SIGHUP, "hostile_sighup");
}

fn signal_in_the_write_phase(sig: libc::c_int, scratch_name: &str) {
    use std::time::{Duration, Instant};
    let dir = scratch(scratch_name);
    let f = write(&dir, "t.toml", &tiny_scenario("t", "", ""));
    let out = dir.join("o");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", s(&f), "--out", s(&out)])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let clock = Instant::now();
    let mut seen = false;
    while clock.elapsed() < Duration::from_secs(120) {
        if !temporaries(&dir).is_empty() {
            seen = true;
            // SAFETY: sending a signal to our own child process by its id.
            unsafe {
                libc::kill(child.id() as libc::pid_t, sig);
            }
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let status = child.wait().unwrap();
    assert!(seen, "the write phase was never seen (status {status:?})");
    assert_eq!(
        status.code(),
        Some(128 + sig),
        "exit code after signal {sig}"
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(!out.exists(), "half an output was installed");
}

#[test]
fn a_single_output_file_is_never_one_of_the_commands_inputs() {
    let dir = scratch("hostile_out_is_input");
    let f = write(&dir, "t.toml", &tiny_scenario("t", "", ""));
    let before = std::fs::read(&f).unwrap();
    refused(
        &cosim(&["path", s(&f), "--out", s(&f), "--force"], &dir),
        &["t.toml", "input of this command"],
    );
    assert_eq!(
        std::fs::read(&f).unwrap(),
        before,
        "the scenario was overwritten"
    );
    // findings checks its output against every scenario and what they read, before computing.
    let scenarios = dir.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    let g = write(&scenarios, "t.toml", &tiny_scenario("t", "", ""));
    let before = std::fs::read(&g).unwrap();
    let o = cosim(
        &["findings", "--scenarios", s(&scenarios), "--out", s(&g)],
        &dir,
    );
    refused(&o, &["t.toml", "input of this command"]);
    assert_eq!(
        std::fs::read(&g).unwrap(),
        before,
        "the scenario was overwritten"
    );
}

#[test]
fn force_never_replaces_a_folder_holding_a_mesh_the_urdf_reads() {
    let dir = scratch("hostile_force_meshes");
    let gallery = root().join("urdf/gallery");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let robot = dir.join("stl_visual.urdf");
    std::fs::copy(gallery.join("stl_visual.urdf"), &robot).unwrap();
    for m in ["caster_cone.stl", "deck.stl"] {
        std::fs::copy(gallery.join("meshes").join(m), dir.join("meshes").join(m)).unwrap();
    }
    let text =
        tiny_scenario("t", "", "").replace(urdf().to_str().unwrap(), robot.to_str().unwrap());
    let f = write(&dir, "t.toml", &text);
    let meshes = dir.join("meshes");
    refused(
        &cosim(&["run", s(&f), "--out", s(&meshes), "--force"], &dir),
        &["meshes"],
    );
    assert!(
        meshes.join("caster_cone.stl").is_file(),
        "the caster mesh was deleted"
    );
}
