//! `sweep` and `sweep-merge` through the binary: shards merge into the whole grid, shards of
//! different sweeps or hand-edited ones are refused, a grid that cannot finish is refused up
//! front; and sweeps on the batch schedulers people run (issue 22): the templates of
//! `docs/schedulers/` run shard by shard under each scheduler's environment and merge into the
//! single-machine sweep, byte for byte, and a wrong environment is exit 2 naming the variable.

use std::path::Path;
use std::process::Output;

use crate::ci_templates::{repository_copy, run_steps};
use crate::common::*;

/// The variables of the schedulers `--shard` reads, removed from every test's cosim (the
/// machine running the tests may itself be a Slurm task).
const SCHEDULER_VARIABLES: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_STEP",
    "JOB_COMPLETION_INDEX",
];

/// `vars` as a list of `(name, value)` the test helpers take.
fn pairs<'a>(vars: &'a [(&'static str, String)]) -> Vec<(&'static str, &'a str)> {
    vars.iter().map(|(k, v)| (*k, v.as_str())).collect()
}

/// The cosim command lines of a template, in order: each line's text from `cosim sweep ` or
/// `cosim sweep-merge ` to its end, the quotes and brackets that close it trimmed; comments
/// left out.
fn cosim_lines(template: &str) -> Vec<String> {
    template
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter_map(|l| {
            let at = l
                .find("cosim sweep ")
                .or_else(|| l.find("cosim sweep-merge "))?;
            Some(l[at..].trim_end().trim_end_matches(['"', ']']).to_string())
        })
        .collect()
}

/// The template `name` of `docs/schedulers/`, its sweep line and its merge line (its last
/// cosim line).
fn template(name: &str) -> (String, String, String) {
    let text = std::fs::read_to_string(root().join("docs/schedulers").join(name)).unwrap();
    let lines = cosim_lines(&text);
    assert_eq!(
        lines.len(),
        2,
        "{name}: one sweep, then the merge: {lines:?}"
    );
    assert!(lines[0].starts_with("cosim sweep "), "{name}: {lines:?}");
    assert!(
        lines[1].starts_with("cosim sweep-merge "),
        "{name}: {lines:?}"
    );
    (text, lines[0].clone(), lines[1].clone())
}

/// The number after `key` on the template's line that starts with it (white space trimmed).
fn template_number(text: &str, key: &str) -> usize {
    text.lines()
        .find_map(|l| l.trim().strip_prefix(key))
        .unwrap_or_else(|| panic!("no line {key}"))
        .trim()
        .parse()
        .unwrap()
}

/// The CSV of the single-machine sweep of `sweep_line`'s grid (its `--shard`, `--shard-count`
/// and `--out` left out, no engine bisection), run in a fresh copy of the repository.
fn single_machine(sweep_line: &str, name: &str) -> String {
    let dir = repository_copy(&format!("sched_{name}_single"));
    let words: Vec<&str> = sweep_line.split_whitespace().skip(1).collect();
    let mut args = Vec::new();
    let mut k = 0;
    while k < words.len() {
        if ["--shard", "--shard-count", "--out"].contains(&words[k]) {
            k += 2;
            continue;
        }
        args.push(words[k]);
        k += 1;
    }
    args.extend(["--no-engine-critical", "--out", "single"]);
    let o = cosim(&args, &dir);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    std::fs::read_to_string(dir.join("single/sweep.csv")).unwrap()
}

#[track_caller]
fn ran(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: exit {:?}\n{}\n{}",
        o.status.code(),
        stdout(o),
        stderr(o)
    );
}

#[test]
fn the_slurm_template_runs_its_array_and_merges_into_the_single_machine_sweep() {
    let (text, sweep, merge) = template("slurm.sbatch");
    let script = root().join("docs/schedulers/slurm.sbatch");
    let syntax = std::process::Command::new("bash")
        .arg("-n")
        .arg(&script)
        .output()
        .unwrap();
    ran(&syntax, "bash -n slurm.sbatch");
    let array = text
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .expect("an #SBATCH --array line");
    let (min, max) = array.split_once('-').expect("--array=MIN-MAX");
    let (min, max): (usize, usize) = (min.parse().unwrap(), max.parse().unwrap());
    assert!(min > 0, "the template shows an array that starts at 1");
    let dir = repository_copy("sched_slurm");
    let task = |id: usize| {
        vec![
            ("SLURM_ARRAY_TASK_ID", id.to_string()),
            ("SLURM_ARRAY_TASK_MIN", min.to_string()),
            ("SLURM_ARRAY_TASK_MAX", max.to_string()),
            ("SLURM_ARRAY_TASK_COUNT", (max - min + 1).to_string()),
            ("SLURM_ARRAY_JOB_ID", "4242".to_string()),
        ]
    };
    for id in min..=max {
        ran(
            &run_steps(std::slice::from_ref(&sweep), &dir, &pairs(&task(id))),
            &format!("task {id}"),
        );
    }
    ran(&run_steps(&[merge], &dir, &pairs(&task(min))), "merge");
    let merged = std::fs::read_to_string(dir.join("out/sweep/sweep.csv")).unwrap();
    assert_eq!(merged, single_machine(&sweep, "slurm"));
    assert!(dir.join("out/sweep/critical.json").is_file());
}

#[test]
fn the_kubernetes_template_runs_its_indexed_job_and_merges_into_the_single_machine_sweep() {
    let (text, sweep, merge) = template("k8s-indexed-job.yaml");
    assert!(text.contains("completionMode: Indexed"), "{text}");
    let completions = template_number(&text, "completions:");
    assert!(
        sweep.contains(&format!("--shard k8s --shard-count {completions} ")),
        "--shard-count is the Job's completions: {sweep}"
    );
    let dir = repository_copy("sched_k8s");
    for k in 0..completions {
        let pod = [("JOB_COMPLETION_INDEX", k.to_string())];
        ran(
            &run_steps(std::slice::from_ref(&sweep), &dir, &pairs(&pod)),
            &format!("pod {k}"),
        );
    }
    ran(&run_steps(&[merge], &dir, &[]), "merge");
    let merged = std::fs::read_to_string(dir.join("out/sweep/sweep.csv")).unwrap();
    assert_eq!(merged, single_machine(&sweep, "k8s"));
}

#[test]
fn the_github_matrix_template_runs_its_jobs_and_merges_into_the_single_machine_sweep() {
    let (text, sweep, merge) = template("github-actions-matrix.yml");
    let list = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("shard: ["))
        .expect("a matrix `shard: [...]`");
    let shards: Vec<&str> = list.trim_end_matches(']').split(", ").collect();
    for (upload, download) in [
        ("out/sweep/sweep.shard-*.csv", "path: shards"),
        ("out/sweep/critical.json", "merge-multiple: true"),
    ] {
        assert!(text.contains(upload) && text.contains(download), "{upload}");
    }
    // Each matrix job on a runner of its own; its upload and the merge's download, a copy into
    // the merge job's `shards/`.
    let merge_dir = scratch("sched_github_merge");
    let downloads = merge_dir.join("shards");
    std::fs::create_dir(&downloads).unwrap();
    for k in &shards {
        let line = sweep
            .replace("${{ matrix.shard }}", k)
            .replace("${{ strategy.job-total }}", &shards.len().to_string());
        let dir = repository_copy(&format!("sched_github_{k}"));
        ran(&run_steps(&[line], &dir, &[]), &format!("matrix job {k}"));
        for f in std::fs::read_dir(dir.join("out/sweep")).unwrap().flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if name.starts_with("sweep.shard-") || name == "critical.json" {
                std::fs::copy(f.path(), downloads.join(&name)).unwrap();
            }
        }
    }
    assert!(downloads.join("critical.json").is_file());
    ran(&run_steps(&[merge], &merge_dir, &[]), "merge");
    let merged = std::fs::read_to_string(merge_dir.join("out/sweep/sweep.csv")).unwrap();
    let first = sweep
        .replace("${{ matrix.shard }}", "0")
        .replace("${{ strategy.job-total }}", "1");
    assert_eq!(merged, single_machine(&first, "github"));
}

/// A refused sweep: its `--shard` arguments, the scheduler variables set, what the message says.
type Refusal = (
    Vec<&'static str>,
    Vec<(&'static str, &'static str)>,
    &'static str,
);

/// `cosim sweep` of a one-point grid with `shard_args`, under exactly the scheduler variables
/// `vars`.
fn sweep_under(shard_args: &[&str], vars: &[(&str, &str)], dir: &Path) -> Output {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"));
    c.args(["sweep", "scenarios/straight.toml", "--vary", "speed=0.3"])
        .args(shard_args)
        .args(["--no-engine-critical", "--out", s(&dir.join("o"))])
        .current_dir(root());
    for v in SCHEDULER_VARIABLES {
        c.env_remove(v);
    }
    c.envs(vars.iter().copied());
    c.output().unwrap()
}

#[test]
fn a_wrong_scheduler_environment_is_exit_2_naming_the_variable_and_its_value() {
    let dir = scratch("sched_refused");
    let slurm = |id: &'static str, min: &'static str, max: &'static str, n: &'static str| {
        vec![
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", min),
            ("SLURM_ARRAY_TASK_MAX", max),
            ("SLURM_ARRAY_TASK_COUNT", n),
        ]
    };
    let cases: Vec<Refusal> = vec![
        (
            vec!["--shard", "slurm"],
            vec![],
            "SLURM_ARRAY_TASK_ID is not set",
        ),
        (
            vec!["--shard", "slurm"],
            slurm("x", "0", "3", "4"),
            "SLURM_ARRAY_TASK_ID=\"x\" is not a whole number",
        ),
        (
            vec!["--shard", "slurm"],
            vec![("SLURM_ARRAY_TASK_ID", "1")],
            "SLURM_ARRAY_TASK_MIN is not set",
        ),
        (
            vec!["--shard", "slurm"],
            slurm("0", "0", "0", "0"),
            "SLURM_ARRAY_TASK_COUNT=0",
        ),
        (
            vec!["--shard", "slurm"],
            slurm("4", "0", "8", "3"),
            "SLURM_ARRAY_TASK_COUNT=3, but SLURM_ARRAY_TASK_MIN=0 to SLURM_ARRAY_TASK_MAX=8 span 9 ids",
        ),
        (
            vec!["--shard", "slurm"],
            [
                slurm("4", "0", "8", "3"),
                vec![("SLURM_ARRAY_TASK_STEP", "4")],
            ]
            .concat(),
            "SLURM_ARRAY_TASK_STEP=4: a stepped array",
        ),
        (
            vec!["--shard", "slurm"],
            slurm("5", "1", "4", "4"),
            "SLURM_ARRAY_TASK_ID=5 is outside",
        ),
        (
            vec!["--shard", "1/4"],
            slurm("1", "1", "4", "4"),
            "--shard 1/4, but this Slurm array task (SLURM_ARRAY_TASK_ID=1, SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_COUNT=4) is shard 0/4",
        ),
        (
            vec!["--shard", "k8s"],
            vec![("JOB_COMPLETION_INDEX", "0")],
            "--shard k8s needs --shard-count N",
        ),
        (
            vec!["--shard", "k8s", "--shard-count", "4"],
            vec![],
            "JOB_COMPLETION_INDEX is not set",
        ),
        (
            vec!["--shard", "k8s", "--shard-count", "4"],
            vec![("JOB_COMPLETION_INDEX", "four")],
            "JOB_COMPLETION_INDEX=\"four\" is not a whole number",
        ),
        (
            vec!["--shard", "k8s", "--shard-count", "4"],
            vec![("JOB_COMPLETION_INDEX", "4")],
            "JOB_COMPLETION_INDEX=4 is not below --shard-count 4",
        ),
        (
            vec!["--shard", "k8s", "--shard-count", "0"],
            vec![("JOB_COMPLETION_INDEX", "0")],
            "--shard-count 0",
        ),
        (
            vec!["--shard", "0/2"],
            vec![("JOB_COMPLETION_INDEX", "1")],
            "--shard 0/2, but this pod of an Indexed Job is JOB_COMPLETION_INDEX=1",
        ),
        (
            vec!["--shard-count", "2"],
            vec![],
            "--shard-count 2 goes with --shard k8s",
        ),
    ];
    for (args, vars, needle) in cases {
        let o = sweep_under(&args, &vars, &dir);
        refused(&o, &["<command line>", needle]);
        assert!(
            !dir.join("o").exists(),
            "{args:?} {vars:?}: nothing written"
        );
    }
    // The environment a scheduler sets, right: each is the slice it names.
    let o = sweep_under(&["--shard", "slurm"], &slurm("2", "1", "2", "2"), &dir);
    ran(&o, "slurm task 2 of 1-2");
    assert!(dir.join("o/sweep.shard-1-of-2.csv").is_file());
    let o = sweep_under(
        &["--shard", "k8s", "--shard-count", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
        &dir,
    );
    ran(&o, "pod 2 of 3");
    assert!(dir.join("o/sweep.shard-2-of-3.csv").is_file());
}

/// The header of a sweep CSV.
const HEADER: &str = "index,speed_mps,mu,payload_kg,max_eta_predicted,margin,predicted_slip,critical_speed_predicted_mps,engine_slip,max_slip_speed_mps,final_position_error_m,scenario,grid_points,grid,error";

#[test]
fn sharded_sweeps_merge_into_the_whole_grid() {
    let dir = scratch("sweep");
    for shard in ["0/2", "1/2"] {
        let o = cosim(
            &[
                "sweep",
                "scenarios/straight.toml",
                "--vary",
                "speed=0.2:0.6:0.2",
                "--vary",
                "mu=0.3,0.4",
                "--shard",
                shard,
                "--no-engine-critical",
                "--out",
                dir.to_str().unwrap(),
            ],
            &root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let shards: Vec<String> = ["sweep.shard-0-of-2.csv", "sweep.shard-1-of-2.csv"]
        .iter()
        .map(|f| dir.join(f).to_str().unwrap().to_string())
        .collect();
    let merged = dir.join("merged");
    let o = cosim(
        &[
            "sweep-merge",
            merged.to_str().unwrap(),
            &shards[0],
            &shards[1],
        ],
        &root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(merged.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 6, "3 speeds x 2 mu:\n{csv}");
    let idx: Vec<usize> = rows
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(idx, (0..6).collect::<Vec<_>>());
    assert!(merged.join("sweep_eta.png").is_file() && merged.join("sweep_slip.png").is_file());
    let o = cosim(
        &[
            "sweep",
            "scenarios/straight.toml",
            "--vary",
            "speed=1:0:0.1",
        ],
        &root(),
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "a backwards range is an input error"
    );
}

#[test]
fn a_grid_that_cannot_finish_or_repeats_an_axis_is_refused_up_front() {
    let dir = scratch("rel_grid");
    let f = write(&dir, "t.toml", &tiny_text(""));
    let o = cosim_within(
        &[
            "sweep",
            s(&f),
            "--vary",
            "speed=0.1:1.099:0.001",
            "--vary",
            "mu=0.1:1.099:0.001",
        ],
        &dir,
        60,
    );
    refused(&o, &["--vary", "engine steps", "--shard"]);
    let o = cosim(
        &[
            "sweep",
            s(&f),
            "--vary",
            "speed=0.2,0.3",
            "--vary",
            "speed=0.4",
        ],
        &dir,
    );
    refused(&o, &["--vary speed", "twice"]);
}

#[test]
fn sweep_merge_keeps_grids_apart_and_spreadsheet_formulas_out() {
    let dir = scratch("rel_merge");
    let f = write(&dir, "t.toml", &tiny_text(""));
    // Two real shards of two grids with the same ends and count.
    let run = |vary: &str, shard: &str, out: &str| {
        let o = cosim(
            &[
                "sweep",
                s(&f),
                "--vary",
                vary,
                "--shard",
                shard,
                "--no-engine-critical",
                "--out",
                out,
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    };
    run("speed=0.3,0.4,0.5", "0/2", "a");
    run("speed=0.3,0.45,0.5", "1/2", "b");
    let o = cosim(
        &[
            "sweep-merge",
            "m",
            "a/sweep.shard-0-of-2.csv",
            "b/sweep.shard-1-of-2.csv",
        ],
        &dir,
    );
    refused(&o, &["shards of different sweeps"]);
    // Hand-edited shards: a formula where the scenario's name or the grid belongs.
    let row = |scenario: &str, grid: &str| {
        format!("0,0.3,0.3,0,0.1,0.9,false,2,false,0.001,0.002,{scenario},1,{grid},")
    };
    for (k, (scenario, grid)) in [
        ("=HYPERLINK(\"x\")", "speed:0.3..0.3/1"),
        ("t", "=1+1"),
        ("@SUM(A1)", "speed:0.3..0.3/1"),
    ]
    .iter()
    .enumerate()
    {
        let p = write(
            &dir,
            &format!("f{k}.csv"),
            &format!("{HEADER}\n{}\n", row(scenario, grid)),
        );
        refused(
            &cosim(&["sweep-merge", "m", s(&p)], &dir),
            &[&format!("f{k}.csv"), "row 2"],
        );
    }
    // An error cell that would read as a formula is written with a leading quote.
    let p = write(
        &dir,
        "err.csv",
        &format!("{HEADER}\n0,0.3,0.3,0,,,,,,,,t,1,speed:0.3..0.3/1,\"=cmd|' /C calc'!A0\"\n"),
    );
    let o = cosim(&["sweep-merge", "m", s(&p)], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let merged = std::fs::read_to_string(dir.join("m/sweep.csv")).unwrap();
    let cell = merged.lines().nth(1).unwrap().rsplit(",\"").next().unwrap();
    assert!(cell.starts_with("'="), "{merged}");
}

#[test]
fn a_sweep_whose_every_point_fails_is_an_error() {
    let dir = scratch("rel_all_failed");
    // Every point moves faster than the engine's health bound allows: an engine-health error.
    let f = write(
        &dir,
        "t.toml",
        &tiny_text("[engine]\nmax_speed_mps = 0.1\n"),
    );
    let o = cosim(
        &[
            "sweep",
            s(&f),
            "--vary",
            "speed=0.3,0.4",
            "--no-engine-critical",
            "--out",
            "o",
        ],
        &dir,
    );
    refused(
        &o,
        &[
            "t.toml",
            "every one of the 2 grid points failed",
            "max_speed_mps",
        ],
    );
    let text = std::fs::read_to_string(dir.join("o/sweep.csv")).unwrap();
    assert_eq!(
        text.lines().count(),
        3,
        "the CSV with each error is still written: {text}"
    );
}

fn sweep_row(k: usize, scenario: &str, n: usize, speed: &str) -> String {
    grid_row(k, scenario, n, speed, "speed:0.2..0.4/2")
}

fn grid_row(k: usize, scenario: &str, n: usize, speed: &str, grid: &str) -> String {
    format!("{k},{speed},0.3,0,0.1,0.9,false,2.0,false,0.001,0.002,{scenario},{n},{grid},")
}

#[test]
fn sweep_merge_refuses_shards_that_do_not_make_one_sweep() {
    let dir = scratch("hostile_merge");
    let shard = |name: &str, row: String| write(&dir, name, &format!("{HEADER}\n{row}\n"));
    let a = shard("a.csv", sweep_row(0, "s1", 2, "0.2"));
    let b = shard("b.csv", sweep_row(1, "s1", 2, "0.4"));
    let other = shard("other.csv", sweep_row(1, "s2", 2, "0.4"));
    let word = shard("word.csv", sweep_row(1, "s1", 2, "abc"));
    let nan = shard("nan.csv", sweep_row(1, "s1", 2, "nan"));
    let other_grid = shard(
        "other_grid.csv",
        grid_row(1, "s1", 2, "0.4", "mu:0.2..0.4/2"),
    );
    let huge = shard(
        "huge.csv",
        sweep_row(1, "s1", 100_000_000_000_000_000, "0.4"),
    );
    let m = dir.join("m");
    let merge = |files: &[&Path]| {
        let mut args = vec!["sweep-merge", s(&m)];
        args.extend(files.iter().map(|f| s(f)));
        cosim(&args, &dir)
    };
    refused(&merge(&[&a, &other]), &["other.csv", "different sweeps"]);
    refused(
        &merge(&[&a, &other_grid]),
        &["other_grid.csv", "different sweeps"],
    );
    refused(&merge(&[&a, &huge]), &["huge.csv", "grid_points"]);
    refused(&merge(&[&a, &a]), &["a.csv", "twice"]);
    refused(&merge(&[&a]), &["missing"]);
    refused(&merge(&[&a, &word]), &["word.csv", "speed_mps"]);
    refused(&merge(&[&a, &nan]), &["nan.csv", "speed_mps"]);
    assert_eq!(merge(&[]).status.code(), Some(2), "no shard files");
    let o = merge(&[&a, &b]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = cosim(
        &["sweep-merge", s(&m), s(&a), s(&b), "--by", "temperature"],
        &dir,
    );
    refused(&o, &["--by", "temperature"]);
    assert!(!stderr(&o).contains("--vary"), "{}", stderr(&o));
}

#[test]
fn a_tiny_step_or_a_short_row_is_refused_not_a_panic() {
    let dir = scratch("sweep_extreme");
    let st = root().join("scenarios/straight.toml");
    refused(
        &cosim(&["sweep", s(&st), "--vary", "speed=0.1:1:1e-300"], &dir),
        &["--vary", "limit"],
    );
    let short = write(&dir, "short.csv", &format!("{HEADER}\n0,1\n"));
    refused(
        &cosim(&["sweep-merge", s(&dir.join("m")), s(&short)], &dir),
        &["short.csv", "columns"],
    );
}

#[test]
fn a_grid_above_the_point_limit_is_refused_up_front_even_in_shards() {
    let dir = scratch("sweep_unbounded");
    let st = root().join("scenarios/straight.toml");
    let o = cosim(
        &[
            "sweep",
            s(&st),
            "--vary",
            "speed=0.1:1.1:0.00001",
            "--vary",
            "mu=0.1:1.1:0.00001",
            "--vary",
            "payload=0:1:0.00001",
            "--shard",
            "0/1000000",
        ],
        &dir,
    );
    refused(&o, &["grid", "limit"]);
}

#[test]
fn a_vary_value_the_scenario_refuses_is_blamed_on_the_command_line() {
    let dir = scratch("sweep_blame");
    // --vary values are the command line's, not the scenario file's.
    let st = root().join("scenarios/straight.toml");
    let o = cosim(
        &[
            "sweep",
            s(&st),
            "--vary",
            "mu=0,0.3",
            "--no-engine-critical",
        ],
        &dir,
    );
    refused(&o, &["--vary mu=0", "<command line>"]);
    assert!(!stderr(&o).contains("straight.toml"), "{}", stderr(&o));
}
