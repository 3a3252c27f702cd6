//! The shipped scenarios (`scenarios/*.toml`): each header states its expected verdict as
//! `Expected verdict: path HOLDS|SLIPS|LOST|TIPS, agreement AGREE|DISAGREE|not gated, check
//! PASS|FAIL`, and that is what `cosim check` finds. The check itself is the one the CI
//! template test runs over a copy of the repository (`ci_templates.rs`), which calls
//! [`expected_verdicts_are_the_checks`] on its `check.json`.

use std::path::{Path, PathBuf};

use crate::common::root;

/// A scenario's expected verdict, as its header states it: (path, agreement, check).
type Expected = (String, String, String);

/// The scenario files of `folder`, sorted.
fn scenario_files(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// The expected verdict of a scenario's `text` (its leading `#` lines), or why it has none.
fn expected(text: &str) -> Result<Expected, String> {
    let header: String = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim())
        .collect::<Vec<_>>()
        .join(" ");
    let (_, after) = header
        .split_once("Expected verdict: ")
        .ok_or("no `Expected verdict:` in the header")?;
    let word = |rest: &str, key: &str, words: &[&str]| -> Result<(String, usize), String> {
        let rest = rest
            .strip_prefix(key)
            .ok_or(format!("`{key}` expected at `{rest}`"))?;
        words
            .iter()
            .find(|w| rest.starts_with(**w))
            .map(|w| (w.to_string(), key.len() + w.len()))
            .ok_or(format!(
                "one of {words:?} expected after `{key}` at `{rest}`"
            ))
    };
    let (path, n) = word(after, "path ", &["HOLDS", "SLIPS", "LOST", "TIPS"])?;
    let (agreement, m) = word(
        &after[n..],
        ", agreement ",
        &["AGREE", "DISAGREE", "not gated"],
    )?;
    let (check, _) = word(&after[n + m..], ", check ", &["PASS", "FAIL"])?;
    Ok((path, agreement, check))
}

/// What `check.json` says of one scenario, in the header's words.
fn found(scenario: &serde_json::Value) -> Expected {
    let path = scenario["path"].as_str().unwrap();
    let path = path
        .strip_prefix("path ")
        .and_then(|p| p.split(|c: char| !c.is_alphabetic()).next())
        .unwrap_or(path);
    let agreement = scenario["agreement"].as_str().unwrap();
    let agreement = if agreement.contains("no agreement gate set") {
        "not gated"
    } else if agreement.contains("DISAGREE") {
        "DISAGREE"
    } else if agreement.contains("AGREE") {
        "AGREE"
    } else {
        agreement
    };
    let check = if scenario["pass"].as_bool().unwrap() {
        "PASS"
    } else {
        "FAIL"
    };
    (path.into(), agreement.into(), check.into())
}

/// Every scenario of `folder` has the verdict its header expects in `check_json` (a `cosim
/// check` of that folder), and `check_json` covers every one.
pub fn expected_verdicts_are_the_checks(folder: &Path, check_json: &Path) {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(check_json).unwrap()).unwrap();
    let checked = json["scenarios"].as_array().unwrap();
    let mut wrong = Vec::new();
    let files = scenario_files(folder);
    for f in &files {
        let want = expected(&std::fs::read_to_string(f).unwrap()).unwrap();
        let name = f.file_stem().unwrap().to_str().unwrap();
        let Some(got) = checked.iter().find(|s| s["scenario"] == name) else {
            wrong.push(format!("{name}: not in {}", check_json.display()));
            continue;
        };
        let got = found(got);
        if got != want {
            wrong.push(format!(
                "{name}: the header expects {want:?}, check found {got:?}"
            ));
        }
    }
    assert!(
        wrong.is_empty() && checked.len() == files.len(),
        "expected verdicts that are not the check's:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn every_shipped_scenario_states_its_expected_verdict() {
    let files = scenario_files(&root().join("scenarios"));
    assert!(files.len() >= 20, "{files:?}");
    let bad: Vec<String> = files
        .iter()
        .filter_map(|f| {
            expected(&std::fs::read_to_string(f).unwrap())
                .err()
                .map(|e| format!("{}: {e}", f.display()))
        })
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn an_expected_verdict_is_read_across_lines_and_a_wrong_one_is_named() {
    let text = "# A robot. Expected verdict: path SLIPS, agreement not\n# gated, check PASS (declared).\nname = \"x\"\n";
    assert_eq!(
        expected(text),
        Ok(("SLIPS".into(), "not gated".into(), "PASS".into()))
    );
    assert!(expected("# Expected verdict: PASS: no slip.\n").is_err());
    assert!(expected("name = \"x\"\n# Expected verdict: path HOLDS\n").is_err());
    let scenario = serde_json::json!({
        "scenario": "x",
        "path": "path LOST: the engine's robot left the path",
        "agreement": "model and engine: no agreement gate set (predicted no slip, engine no slip)",
        "pass": true,
    });
    assert_eq!(
        found(&scenario),
        ("LOST".into(), "not gated".into(), "PASS".into())
    );
    let dir = crate::common::scratch("scenario_headers_wrong");
    crate::common::write(
        &dir,
        "x.toml",
        "# Expected verdict: path HOLDS, agreement AGREE, check PASS.\n",
    );
    let json = serde_json::json!({ "pass": true, "scenarios": [scenario] });
    let check = crate::common::write(&dir, "check.json", &json.to_string());
    let wrong = std::panic::catch_unwind(|| expected_verdicts_are_the_checks(&dir, &check));
    assert!(
        wrong.is_err(),
        "a header that the check contradicts must fail"
    );
}
