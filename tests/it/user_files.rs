//! Every command that writes keeps a user's files (issue 23, data): one rule for `run`, `path`,
//! `sweep`, `sweep-merge`, `check`, `bench` and `findings` — cosim writes only into folders it
//! wrote (a `.cosim-output` marker that is a regular file) or new or empty ones, unless
//! `--force`; a killed run's temporaries are cleared by the next run beside them.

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
