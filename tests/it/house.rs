//! The house drawing (`docs/house.md`): every `crate::…` reference in `src/**/*.rs` names a
//! top-level module; each module is declared in one floor of [`FLOORS`], and a module may use
//! only modules on its own floor or below, with no cycle among them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The floors of `src/`, lowest first. A module may use the modules of its own floor and of the
/// floors below it. `docs/house.md` draws them and gives the reason for each placement.
const FLOORS: &[&[&str]] = &[
    // Foundations: errors and bounded reads, units and number formatting, the OS calls, series
    // helpers, the TOML reader, the finiteness check, output safety (which paths a command
    // may write, writing them whole or not at all), and the escaping of input text on its way
    // out (every print).
    &[
        "error", "units", "os", "series", "config", "finite", "output", "text",
    ],
    // File formats read as input: ROS 2 bags (their writer uses `output`).
    &["bag"],
    &["model"],
    &["friction"],
    &["trajectory"],
    &["dynamics"],
    // The engines: rapier3d's world, MuJoCo's (behind its feature) and the one dispatch point.
    &["engine", "mujoco", "backend"],
    &["compare"],
    &["scenario"],
    &["pipeline"],
    &["record"],
    &["report"],
    &[
        "profile", "inspect", "suite", "cache", "sweep", "findings", "bench",
    ],
    &["cli"],
];

/// The files not in a module: the crate roots.
const ROOTS: [&str; 2] = ["lib", "main"];

fn floor_of(module: &str) -> Option<usize> {
    FLOORS.iter().position(|f| f.contains(&module))
}

/// `text` without its `//` comments (doc comments link modules without importing them) and
/// without the contents of string literals.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_str = false;
        let mut prev = ' ';
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if !in_str && c == '/' && chars.get(i + 1) == Some(&'/') {
                break;
            }
            if c == '"' && prev != '\\' {
                in_str = !in_str;
                out.push(c);
            } else if !in_str {
                out.push(c);
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
            i += 1;
        }
        out.push('\n');
    }
    out
}

/// The top-level modules that `code` names after `crate::`, braces included
/// (`crate::{a::b, c::{d, e}}` names `a` and `c`).
fn crate_references(code: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        // `crate` as a whole word (not `cosim_crate::`).
        let before = rest[..at].chars().last();
        rest = &rest[at + "crate::".len()..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        let tail = rest.trim_start();
        if let Some(group) = tail.strip_prefix('{') {
            // The items of the group at depth 1, each named by its first identifier.
            let mut depth = 1;
            let mut item_start = true;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => item_start = true,
                    c if item_start && !c.is_whitespace() => {
                        let name = ident(&group[i..]);
                        if !name.is_empty() && name != "self" {
                            found.insert(name);
                        }
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            let name = ident(tail);
            if !name.is_empty() {
                found.insert(name);
            }
        }
    }
    found
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a readable entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The crate root's re-exports (`pub use error::{Error, Result};` in `lib.rs`): item → the
/// module it comes from, so that `crate::Result` counts as a use of `error`.
fn root_reexports(src: &Path) -> BTreeMap<String, String> {
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("src/lib.rs is readable");
    let mut out = BTreeMap::new();
    for line in code_only(&lib).lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else {
            continue;
        };
        let Some((module, items)) = rest.trim_end_matches(';').split_once("::") else {
            continue;
        };
        for item in items.trim_matches(|c| c == '{' || c == '}').split(',') {
            let item = item.trim();
            if !item.is_empty() {
                out.insert(item.to_string(), module.to_string());
            }
        }
    }
    out
}

/// Module → the other top-level modules it references.
fn import_graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let reexports = root_reexports(&src);
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(&src).expect("under src/");
        let first = rel
            .components()
            .next()
            .expect("a file name")
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        if ROOTS.contains(&module.as_str()) {
            continue;
        }
        let text = std::fs::read_to_string(&file).expect("a readable source file");
        let uses = graph.entry(module.clone()).or_default();
        uses.extend(
            crate_references(&code_only(&text))
                .into_iter()
                .map(|m| reexports.get(&m).cloned().unwrap_or(m))
                .filter(|m| *m != module),
        );
    }
    graph
}

#[test]
fn the_reference_parser_reads_paths_groups_and_skips_comments() {
    let code = code_only(
        "use crate::a::b;\nuse crate::{c::{d, e}, f, self};\n// crate::g\nlet s = \"crate::h\";\n\
         x(crate::i::j); my_crate::k;\n",
    );
    let names: Vec<String> = crate_references(&code).into_iter().collect();
    assert_eq!(names, ["a", "c", "f", "i"]);
}

#[test]
fn every_module_has_a_floor_and_uses_none_above_it() {
    let graph = import_graph();
    let mut problems = Vec::new();
    for (module, uses) in &graph {
        let Some(floor) = floor_of(module) else {
            problems.push(format!(
                "src/{module}: not in any floor of tests/it/house.rs FLOORS (and docs/house.md)"
            ));
            continue;
        };
        for used in uses {
            match floor_of(used) {
                Some(f) if f <= floor => {}
                Some(f) => problems.push(format!(
                    "{module} (floor {floor}) uses {used} (floor {f}), a floor above it"
                )),
                None if graph.contains_key(used) => {}
                None => problems.push(format!("{module} names crate::{used}, not a module")),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_modules_import_one_another_without_a_cycle() {
    let graph = import_graph();
    // Depth-first search; a module met again while on the stack closes a cycle.
    fn visit<'a>(
        m: &'a str,
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|s| *s == m) {
            let mut cycle: Vec<String> = stack[at..].iter().map(|s| s.to_string()).collect();
            cycle.push(m.to_string());
            return Some(cycle);
        }
        if !done.insert(m) {
            return None;
        }
        stack.push(m);
        for next in graph.get(m).into_iter().flatten() {
            if let Some(c) = visit(next, graph, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    for m in graph.keys() {
        if let Some(cycle) = visit(m, &graph, &mut Vec::new(), &mut done) {
            panic!("an import cycle: {}", cycle.join(" → "));
        }
    }
}
