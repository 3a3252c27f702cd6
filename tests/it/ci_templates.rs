//! cosim in a user's CI (issue 26): `check --summary-md` through the binary, and the shell steps
//! of the shipped workflow templates (`docs/ci/`) run on a copy of the repository.

use std::path::{Path, PathBuf};

use crate::common::*;

/// A copy of the repository's inputs (scenarios and what they read) in a fresh folder.
pub fn repository_copy(name: &str) -> PathBuf {
    let dir = scratch(name);
    for sub in ["scenarios", "urdf", "data"] {
        let status = std::process::Command::new("cp")
            .args([
                "-r",
                root().join(sub).to_str().unwrap(),
                dir.to_str().unwrap(),
            ])
            .status()
            .unwrap();
        assert!(status.success(), "cp {sub}");
    }
    dir
}

/// The folder holding the cosim binary under test, for PATH.
fn bin_dir() -> PathBuf {
    Path::new(env!("CARGO_BIN_EXE_cosim"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Runs `steps` with bash -e in `dir`, cosim on PATH, with `env`.
pub fn run_steps(steps: &[String], dir: &Path, env: &[(&str, &str)]) -> std::process::Output {
    let path = format!(
        "{}:{}",
        bin_dir().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut c = std::process::Command::new("bash");
    c.args(["-euo", "pipefail", "-c", &steps.join("\n")])
        .current_dir(dir)
        .env("PATH", path);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

#[test]
fn summary_md_appends_one_row_per_scenario_with_the_failed_gate() {
    let dir = scratch("ci_summary_md");
    let scenario = |name: &str, extra: &str| {
        let text = format!(
            "name = \"{name}\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n{extra}\n[trajectory]\npoints_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n",
            urdf().to_str().unwrap()
        );
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = scenario("good", "");
    let bad = scenario("slippery", "engine_mu = 0.03");
    let summary = dir.join("summary.md");
    std::fs::write(&summary, "# earlier step\n").unwrap();
    let o = cosim(
        &[
            "check",
            good.to_str().unwrap(),
            bad.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--summary-md",
            summary.to_str().unwrap(),
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let md = std::fs::read_to_string(&summary).unwrap();
    assert!(
        md.starts_with("# earlier step\n## cosim check\n"),
        "appended, not replaced: {md}"
    );
    assert!(
        md.contains("| scenario | path | agreement | result | failed gates |"),
        "{md}"
    );
    assert!(md.contains("| good | HOLDS | AGREE | pass |  |"), "{md}");
    let row = md
        .lines()
        .find(|l| l.starts_with("| slippery |"))
        .expect("a row per scenario");
    assert!(row.contains("**diverged**"), "{row}");
    // The failed gate with its value and limit, in the same words as the JUnit failure.
    let junit = std::fs::read_to_string(dir.join("out/junit.xml")).unwrap();
    let failed = row.trim_end_matches(" |").rsplit(" | ").next().unwrap();
    let first = failed.split("; ").next().unwrap();
    assert!(
        !first.is_empty() && junit.contains(&format!("failure message=\"{first}\"")),
        "{row}\n{junit}"
    );
    assert!(md.ends_with("2 scenarios: not all hold\n"), "{md}");
}

/// The `run:` steps of the GitHub Actions template (one-line steps).
fn github_steps(yml: &str) -> Vec<String> {
    yml.lines()
        .filter_map(|l| l.trim_start().strip_prefix("run: "))
        .map(str::to_string)
        .collect()
}

/// The `script:` lines of the GitLab CI template.
fn gitlab_steps(yml: &str) -> Vec<String> {
    yml.lines()
        .skip_while(|l| l.trim() != "script:")
        .skip(1)
        .take_while(|l| l.trim_start().starts_with("- "))
        .map(|l| l.trim_start().trim_start_matches("- ").to_string())
        .collect()
}

#[test]
fn the_ci_templates_steps_run_on_a_copy_of_the_repository() {
    let gh = std::fs::read_to_string(root().join("docs/ci/github-actions.yml")).unwrap();
    let steps = github_steps(&gh);
    assert_eq!(steps.len(), 2, "{steps:?}");
    assert!(
        steps[0].starts_with("command -v cosim || cargo install --locked --no-default-features")
    );
    let dir = repository_copy("ci_template_github");
    let summary = dir.join("step_summary.md");
    std::fs::write(&summary, "").unwrap();
    let o = run_steps(
        &steps,
        &dir,
        &[("GITHUB_STEP_SUMMARY", summary.to_str().unwrap())],
    );
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    let md = std::fs::read_to_string(&summary).unwrap();
    assert!(md.contains("| paper | HOLDS | AGREE | pass |"), "{md}");
    assert!(
        dir.join("out/cosim/junit.xml").is_file() && dir.join("out/cosim/check.json").is_file()
    );
    // Each shipped scenario's header states the verdict this check found.
    crate::scenarios::expected_verdicts_are_the_checks(
        &dir.join("scenarios"),
        &dir.join("out/cosim/check.json"),
    );
    // The verdict cache the template keeps between jobs (issue 38): the folder the check
    // writes is the one the cache step saves, and a second job takes every verdict from it.
    assert!(
        gh.contains("path: .cosim-cache") && dir.join(".cosim-cache/.cosim-output").is_file(),
        "{gh}"
    );
    let o = run_steps(
        &steps[1..],
        &dir,
        &[("GITHUB_STEP_SUMMARY", summary.to_str().unwrap())],
    );
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    let n = scenario_count(&dir);
    assert!(
        stdout(&o).contains(&format!(
            "cache: {n} of {n} verdicts taken from .cosim-cache"
        )),
        "{}",
        stdout(&o)
    );

    let gl = std::fs::read_to_string(root().join("docs/ci/gitlab-ci.yml")).unwrap();
    let steps = gitlab_steps(&gl);
    assert_eq!(steps.len(), 3, "{steps:?}");
    let dir = repository_copy("ci_template_gitlab");
    let o = run_steps(
        &steps,
        &dir,
        &[("CARGO_HOME", dir.join(".cargo").to_str().unwrap())],
    );
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    assert!(dir.join("out/cosim/junit.xml").is_file());
    let md = std::fs::read_to_string(dir.join("out/cosim-summary.md")).unwrap();
    assert!(md.contains("scenarios: all hold"), "{md}");

    // A failing scenario fails the job (exit 1 passes through the steps).
    let broken = dir.join("scenarios/paper.toml");
    let text = std::fs::read_to_string(&broken).unwrap();
    std::fs::write(
        &broken,
        text.replace("[friction]", "[friction]\nengine_mu = 0.03"),
    )
    .unwrap();
    let o = run_steps(
        &steps,
        &dir,
        &[("CARGO_HOME", dir.join(".cargo").to_str().unwrap())],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // Only the changed scenario ran again; the others came from the kept cache.
    let n = scenario_count(&dir);
    let taken = format!("cache: {} of {n} verdicts taken from .cosim-cache", n - 1);
    assert!(
        gl.contains("- .cosim-cache") && stdout(&o).contains(&taken),
        "{}",
        stdout(&o)
    );
}

/// The scenario files of a repository copy.
fn scenario_count(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("scenarios"))
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .count()
}
