//! Words that stay true: every file path and every `module::item` that `README.md` and
//! `docs/*.md` name in their code spans (`` `…` ``, fenced blocks left out) and link targets
//! exists in the tree.
//!
//! - A path whose first part is an entry of the repository's root (`src/…`, `scenarios/…`,
//!   `Cargo.toml`; not `out/` or `target/`) must exist there; one whose first part is an entry
//!   of `src/` and that names a `.rs` file (`engine/drive.rs`) must exist under `src/`; a link
//!   target must exist beside its document. An item after a file (`engine/drive.rs::Sim::step`)
//!   must be defined in that file.
//! - `module::item…` (optionally after `crate::` or `cosim::`): every part after the module must
//!   be defined (`fn`, `struct`, `enum`, `trait`, `type`, `const`, `static`, `mod`, a variant,
//!   a field, a `use` re-export, or a file or folder of that name) somewhere in the module's
//!   whole source (`src/<module>.rs` and `src/<module>/**`) or in the test file of that name
//!   (`tests/it/<module>.rs`; `it::<file>::<test>` names one). A part ending in `…`, `...` or
//!   `*` is a prefix. `Type::item` is checked when the type is the crate's (defined in `src/`),
//!   its item anywhere in `src/`; words whose first part is none of these (`rapier::…`, a
//!   dependency's type) are not checked.

use std::path::{Path, PathBuf};

use crate::common::root;

/// Root entries that are outputs or build products, never the tree's own files.
const NOT_THE_TREE: &[&str] = &["out", "target", ".git"];

/// The Markdown documents whose words are checked: `README.md` and `docs/*.md`.
fn documents() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    docs.insert(0, root().join("README.md"));
    docs
}

/// The code spans of `text` outside fenced blocks, and its link targets (`](target)`).
fn spans(text: &str) -> (Vec<&str>, Vec<&str>) {
    let (mut code, mut links) = (Vec::new(), Vec::new());
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Between the odd and even backticks of the line (a span never crosses a line here).
        let mut parts = line.split('`');
        let mut outside = vec![parts.next().unwrap_or("")];
        while let Some(inside) = parts.next() {
            match parts.next() {
                Some(after) => {
                    code.push(inside);
                    outside.push(after);
                }
                None => outside.push(inside),
            }
        }
        for prose in outside {
            for (k, _) in prose.match_indices("](") {
                let rest = &prose[k + 2..];
                if let Some(end) = rest.find(')') {
                    links.push(&rest[..end]);
                }
            }
        }
    }
    (code, links)
}

/// The files of a module's whole source: `src/<m>.rs`, everything under `src/<m>/`, and the
/// test file or folder `tests/it/<m>`; with `it` set, only the test side.
fn scope(root: &Path, module: &str, it: bool) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut bases = vec![root.join("tests/it")];
    if !it {
        bases.insert(0, root.join("src"));
    }
    for base in bases {
        let file = base.join(format!("{module}.rs"));
        if file.is_file() {
            files.push(file);
        }
        let dir = base.join(module);
        if dir.is_dir() {
            files.push(dir.clone());
            collect(&dir, &mut files);
        }
    }
    files
}

/// Every file and folder under `dir`.
fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        out.push(p.clone());
        if p.is_dir() {
            collect(&p, out);
        }
    }
}

/// Whether `name` (a prefix of the name with `prefix`) is defined in one of `files`: a file
/// or folder of that name, or an item, variant, field or re-export in a `.rs` file.
fn defined(files: &[PathBuf], name: &str, prefix: bool) -> bool {
    let matches = |word: &str| {
        if prefix {
            word.starts_with(name)
        } else {
            word == name
        }
    };
    files.iter().any(|f| {
        let stem = f.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if matches(stem) {
            return true;
        }
        if f.extension().is_none_or(|x| x != "rs") {
            return false;
        }
        defines(&std::fs::read_to_string(f).unwrap(), &matches)
    })
}

/// Whether the Rust `text` defines a word that `matches`: after `fn`, `struct`, `enum`, `trait`,
/// `type`, `const`, `static`, `mod`, `union` or `macro_rules!`; first on its line and followed by
/// `,`, `(` (not a call: a line ending in `;`), `{` or `:` (a variant or a field); or inside a `use` statement (a re-export).
fn defines(text: &str, matches: &impl Fn(&str) -> bool) -> bool {
    const KEYWORDS: &[&str] = &[
        "fn",
        "struct",
        "enum",
        "trait",
        "type",
        "const",
        "static",
        "mod",
        "union",
        "macro_rules!",
    ];
    let words = |s: &str| -> Vec<String> {
        s.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '!'))
            .filter(|w| !w.is_empty())
            .map(str::to_string)
            .collect()
    };
    for line in text.lines() {
        let w = words(line);
        for pair in w.windows(2) {
            if KEYWORDS.contains(&pair[0].as_str()) && matches(&pair[1]) {
                return true;
            }
        }
        let t = line.trim_start();
        let t = t
            .strip_prefix("pub(crate) ")
            .or_else(|| t.strip_prefix("pub "))
            .unwrap_or(t);
        let first: String = t
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let next = t[first.len()..].trim_start().chars().next();
        let call = next == Some('(') && line.trim_end().ends_with(';');
        if !first.is_empty()
            && matches(&first)
            && matches!(next, Some(',' | '(' | '{' | ':'))
            && !call
        {
            return true;
        }
    }
    // `use` statements (a line that starts one), to their `;`.
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let t = t
            .strip_prefix("pub(crate) ")
            .or_else(|| t.strip_prefix("pub "))
            .unwrap_or(t);
        if let Some(tail) = t.strip_prefix("use ") {
            let from = offset + line.len() - tail.len();
            let stmt = &text[from..];
            let stmt = &stmt[..stmt.find(';').unwrap_or(stmt.len())];
            if words(stmt).iter().any(|w| matches(w)) {
                return true;
            }
        }
        offset += line.len();
    }
    false
}

/// Whether the Rust `text` defines the type `name` (`struct`, `enum`, `trait`, `type`, `union`).
fn defines_type(text: &str, name: &str) -> bool {
    ["struct", "enum", "trait", "type", "union"]
        .iter()
        .any(|k| {
            text.match_indices(&format!("{k} {name}")).any(|(i, m)| {
                !text[i + m.len()..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
            })
        })
}

/// A part of a reference and whether it is a prefix (it ends in `…`, `...` or `*`).
fn part(p: &str) -> (&str, bool) {
    let q = p.trim_end_matches(['…', '.', '*']);
    (q, q.len() < p.len())
}

/// What is wrong with the item path `parts` in `files` (each part after the first, in turn),
/// or `None`.
fn missing_items(files: &[PathBuf], parts: &[&str]) -> Option<String> {
    for p in parts {
        let (name, prefix) = part(p);
        if name.is_empty() {
            continue;
        }
        if !defined(files, name, prefix) {
            return Some(format!("no `{name}`"));
        }
    }
    None
}

/// The references of one word: (paths checked, items checked, what is broken).
#[derive(Debug, Default)]
struct Tally {
    paths: usize,
    items: usize,
    broken: Vec<String>,
}

/// Check the path `word` (with its `::items`, if any), relative to the root or `src/`.
fn check_path(root: &Path, word: &str, tally: &mut Tally) {
    let word = word.trim_end_matches(['.', ',', ':', ';', ')']);
    if word.is_empty() || word.contains(['*', '?', '{', '<', '$', '…', '=', '\'']) {
        return;
    }
    let (path, items) = match word.split_once("::") {
        Some((p, i)) => (p, i.split("::").collect::<Vec<_>>()),
        None => (word, Vec::new()),
    };
    let first = path.split('/').next().unwrap_or("");
    let base = if NOT_THE_TREE.contains(&first) || first.is_empty() {
        return;
    } else if root.join(first).exists() {
        root.to_path_buf()
    } else if path.contains(".rs") && root.join("src").join(first).exists()
        || root.join("src").join(format!("{first}.rs")).is_file() && path.contains(".rs")
    {
        root.join("src")
    } else {
        return;
    };
    if !path.contains('/') && !root.join(first).is_file() {
        // A bare word that happens to be a folder's name (`src`, `docs`): not a reference.
        return;
    }
    tally.paths += 1;
    let file = base.join(path);
    if !file.exists() {
        tally
            .broken
            .push(format!("`{word}`: no file {}", file.display()));
        return;
    }
    if !items.is_empty() {
        tally.items += 1;
        if let Some(why) = missing_items(&[file], &items) {
            tally.broken.push(format!("`{word}`: {why}"));
        }
    }
}

/// Check every `module::item…` in `word`.
fn check_items(root: &Path, word: &str, tally: &mut Tally) {
    let chars: Vec<char> = word.chars().collect();
    let mut k = 0;
    while k < chars.len() {
        let is_part = |c: char| c.is_alphanumeric() || c == '_' || c == ':';
        if !is_part(chars[k]) {
            k += 1;
            continue;
        }
        let start = k;
        while k < chars.len() && is_part(chars[k]) {
            k += 1;
        }
        // A trailing prefix mark belongs to the last part.
        let mut end = k;
        while end < chars.len() && matches!(chars[end], '…' | '.' | '*') {
            end += 1;
        }
        let after_path = start > 0 && matches!(chars[start - 1], '/' | '.');
        let run: String = chars[start..end].iter().collect();
        k = end.max(k);
        if after_path || !run.contains("::") {
            continue;
        }
        let mut parts: Vec<&str> = run.split("::").filter(|p| !p.is_empty()).collect();
        let rooted = matches!(parts.first(), Some(&"crate" | &"cosim"));
        if rooted {
            parts.remove(0);
        }
        let it = parts.first() == Some(&"it");
        if it {
            parts.remove(0);
        }
        let Some(&module) = parts.first() else {
            continue;
        };
        let module = part(module).0;
        let files = scope(root, module, it);
        let (files, rest) = if !files.is_empty() {
            (files, &parts[1..])
        } else if rooted {
            (vec![root.join("src/lib.rs")], &parts[..])
        } else if module.starts_with(char::is_uppercase) && parts.len() > 1 {
            // `Type::item`: a type of the crate's (defined anywhere in `src/`), else not ours.
            let mut all = Vec::new();
            collect(&root.join("src"), &mut all);
            if !all.iter().any(|f| {
                f.extension().is_some_and(|x| x == "rs")
                    && defines_type(&std::fs::read_to_string(f).unwrap(), module)
            }) {
                continue;
            }
            (all, &parts[1..])
        } else {
            continue;
        };
        if rest.is_empty() {
            continue;
        }
        tally.items += 1;
        if let Some(why) = missing_items(&files, rest) {
            tally.broken.push(format!("`{run}`: {why} in `{module}`"));
        }
    }
}

/// The references of a document's `text` (beside `doc`) checked against the tree at `root`.
fn check(root: &Path, doc: &Path, text: &str) -> Tally {
    let mut tally = Tally::default();
    let (code, links) = spans(text);
    for span in code {
        for word in span.split_whitespace() {
            let word = word.trim_matches(['"', '(', ')', ',', '[', ']']);
            if word.contains('/') || word.contains('.') && !word.contains("::") {
                check_path(root, word, &mut tally);
            } else {
                check_items(root, word, &mut tally);
            }
        }
    }
    for link in links {
        let target = link.split('#').next().unwrap_or("");
        if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        tally.paths += 1;
        let file = doc.parent().unwrap().join(target);
        if !file.exists() {
            tally
                .broken
                .push(format!("link ({target}): no file {}", file.display()));
        }
    }
    tally
}

#[test]
fn every_path_and_module_item_the_docs_name_exists() {
    let root = root();
    let (mut paths, mut items, mut broken) = (0, 0, Vec::new());
    for doc in documents() {
        let t = check(&root, &doc, &std::fs::read_to_string(&doc).unwrap());
        let name = doc.strip_prefix(&root).unwrap().display().to_string();
        eprintln!("{name}: {} paths, {} items", t.paths, t.items);
        paths += t.paths;
        items += t.items;
        broken.extend(t.broken.into_iter().map(|b| format!("{name}: {b}")));
    }
    eprintln!("{paths} paths and {items} module items checked");
    assert!(
        broken.is_empty(),
        "names in the docs that the tree does not hold:\n{}",
        broken.join("\n")
    );
    // The check reads what the docs hold (so that a parser that finds nothing cannot pass).
    assert!(paths > 50 && items > 20, "{paths} paths, {items} items");
}

#[test]
fn a_made_up_path_or_item_is_caught_and_real_ones_are_not() {
    let root = root();
    let doc = root.join("docs/physics.md");
    let real = "`output::OutFile`, `crate::engine::run`, `engine/drive.rs::Sim::step`, \
        `it::engine::a_1000_m_straight_passes_the_default_gates`, \
        `mujoco::with_library::the_mujoco_robot_weighs_...`, `cosim run scenarios/paper.toml`, \
        `engine.spin_turn_per_step_rad`, `rapier::Whatever`, `ContactData::solver_dp1`, \
        `EngineStop::Overturned`, `out/run/x.csv`, [the house](house.md)";
    let t = check(&root, &doc, real);
    assert_eq!((t.paths, t.items, t.broken.len()), (3, 6, 0), "{t:?}");
    let made_up = "`output::NoSuchWriter`, `crate::engine::no_such_run`, `src/no_such_file.rs`, \
        `engine/drive.rs::NoSuchSim`, `it::engine::no_such_test`, `engine/nowhere.rs`, \
        `scenarios/no_such.toml`, `Robot::no_such_method`, [gone](no_such.md)";
    let t = check(&root, &doc, made_up);
    assert_eq!(t.broken.len(), 9, "{t:#?}");
    for name in [
        "NoSuchWriter",
        "no_such_run",
        "no_such_file",
        "NoSuchSim",
        "no_such_test",
    ] {
        assert!(t.broken.iter().any(|b| b.contains(name)), "{name}: {t:#?}");
    }
}
