//! The house drawing (`docs/house.md`): every `crate::…` reference in `src/**/*.rs` names a
//! top-level module; each module is declared in one floor of [`FLOORS`], and a module may use
//! only modules on its own floor or below, with no cycle among them. At file level too: the
//! paths each file names (`use` trees, `crate::`, `super::`, `self::`), resolved to the files
//! that define them through the modules' `pub use` doors, have no circle, within a module
//! included.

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
        "profile", "inspect", "suite", "cache", "sweep", "findings", "bench", "confirm",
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
    if let Some(cycle) = find_cycle(&import_graph()) {
        panic!("an import cycle: {}", cycle.join(" → "));
    }
}

/// A file's module path: `model/robot.rs` → `model::robot`, `model/mod.rs` → `model`, the
/// crate roots → the crate.
fn module_of(rel: &str) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    let last = parts.last().map(String::as_str);
    if last == Some("mod") || (parts.len() == 1 && ROOTS.contains(&parts[0].as_str())) {
        parts.pop();
    }
    parts
}

/// How a file names a path: in a `use`, in a `pub use` (a module's door: not a use of the
/// file, but where the names it re-exports come from), or in its code (`crate::`, `super::`,
/// `self::`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Named {
    Use,
    PubUse,
    Code,
}

/// One path a file names: how, how many inline modules (`mod tests { … }`) deep, its segments
/// and the name it is known by (its last segment, or its `as` alias).
#[derive(Debug, Clone)]
struct PathRef {
    named: Named,
    inline_depth: usize,
    segments: Vec<String>,
    name: String,
}

fn ident_at(s: &[char], i: usize) -> Option<(String, usize)> {
    let start = i;
    let mut j = i;
    while j < s.len() && (s[j].is_ascii_alphanumeric() || s[j] == '_') {
        j += 1;
    }
    (j > start && !s[start].is_ascii_digit()).then(|| (s[start..j].iter().collect(), j))
}

fn skip_space(s: &[char], mut i: usize) -> usize {
    while i < s.len() && s[i].is_whitespace() {
        i += 1;
    }
    i
}

/// The paths of the use tree (or plain path) starting at `i`: `a::b::{c, d::{e as f}, *}`
/// gives `a::b::c`, `a::b::d::e` (known as `f`) and `a::b::*`; and where the tree ends.
fn use_tree(s: &[char], mut i: usize, prefix: &[String]) -> (Vec<(Vec<String>, String)>, usize) {
    let mut segments = prefix.to_vec();
    let mut out = Vec::new();
    loop {
        i = skip_space(s, i);
        if s.get(i) == Some(&'{') {
            i += 1;
            loop {
                while i < s.len() && (s[i].is_whitespace() || s[i] == ',') {
                    i += 1;
                }
                if i >= s.len() || s[i] == '}' {
                    return (out, i + 1);
                }
                let (sub, end) = use_tree(s, i, &segments);
                out.extend(sub);
                if end <= i {
                    return (out, i + 1);
                }
                i = end;
            }
        }
        if s.get(i) == Some(&'*') {
            segments.push("*".into());
            out.push((segments, "*".into()));
            return (out, i + 1);
        }
        let Some((word, end)) = ident_at(s, i) else {
            let name = segments.last().cloned().unwrap_or_default();
            out.push((segments, name));
            return (out, i);
        };
        segments.push(word);
        i = skip_space(s, end);
        if s.get(i) == Some(&':') && s.get(i + 1) == Some(&':') {
            i += 2;
            continue;
        }
        let mut name = segments.last().cloned().unwrap_or_default();
        if let Some(("as", end)) = ident_at(s, i).as_ref().map(|(w, e)| (w.as_str(), *e))
            && let Some((alias, end)) = ident_at(s, skip_space(s, end))
        {
            name = alias;
            i = end;
        }
        if name == "self" {
            segments.pop();
            name = segments.last().cloned().unwrap_or_default();
        }
        out.push((segments, name));
        return (out, i);
    }
}

/// Every path `code` (comments and strings left out) names: its `use` and `pub use` trees, and
/// in its code each `crate::`, `super::` and `self::` path.
fn path_refs(code: &str) -> Vec<PathRef> {
    let s: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut depth = 0usize;
    // The brace depth at which each open inline module began.
    let mut inline: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        if c == '{' {
            depth += 1;
            i += 1;
            continue;
        }
        if c == '}' {
            depth = depth.saturating_sub(1);
            if inline.last() == Some(&depth) {
                inline.pop();
            }
            i += 1;
            continue;
        }
        let boundary = i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == '_');
        let Some((word, end)) = ident_at(&s, i).filter(|_| boundary) else {
            i += 1;
            continue;
        };
        let after = skip_space(&s, end);
        let tree = match word.as_str() {
            "mod" => {
                if let Some((_, e)) = ident_at(&s, after)
                    && s.get(skip_space(&s, e)) == Some(&'{')
                {
                    inline.push(depth);
                    depth += 1;
                    i = skip_space(&s, e) + 1;
                } else {
                    i = end;
                }
                continue;
            }
            "pub" => {
                // `pub`, `pub(crate)`, `pub(super)`, then `use`.
                let mut j = after;
                if s.get(j) == Some(&'(') {
                    while j < s.len() && s[j] != ')' {
                        j += 1;
                    }
                    j = skip_space(&s, j + 1);
                }
                match ident_at(&s, j) {
                    Some((w, e)) if w == "use" => Some((Named::PubUse, use_tree(&s, e, &[]))),
                    _ => None,
                }
            }
            "use" => Some((Named::Use, use_tree(&s, end, &[]))),
            "crate" | "super" | "self"
                if s.get(end) == Some(&':')
                    && s.get(end + 1) == Some(&':')
                    && !(i >= 2 && s[i - 1] == ':' && s[i - 2] == ':') =>
            {
                Some((Named::Code, use_tree(&s, i, &[])))
            }
            _ => None,
        };
        match tree {
            Some((named, (paths, tree_end))) => {
                out.extend(paths.into_iter().map(|(segments, name)| PathRef {
                    named,
                    inline_depth: inline.len(),
                    segments,
                    name,
                }));
                i = tree_end.max(end);
            }
            None => i = end,
        }
    }
    out
}

/// The absolute module path that `r`, named in the file of module `module`, stands for; `None`
/// for an outside crate's path or a name in scope.
fn absolute(
    module: &[String],
    r: &PathRef,
    modules: &BTreeSet<Vec<String>>,
) -> Option<Vec<String>> {
    let first = r.segments.first()?.as_str();
    let rest = |k: usize| r.segments[k..].to_vec();
    match first {
        "crate" => Some(rest(1)),
        // Inside an inline module, `self` and `super` stay in the file for as many levels.
        "self" => Some([module.to_vec(), rest(1)].concat()),
        "super" => {
            let mut base = module.to_vec();
            let mut inline = r.inline_depth;
            let mut k = 0;
            while r.segments.get(k).map(String::as_str) == Some("super") {
                if inline > 0 {
                    inline -= 1;
                } else {
                    base.pop();
                }
                k += 1;
            }
            Some([base, rest(k)].concat())
        }
        // A `use` of a child module by its bare name (`use tree::Tree;` in `urdf/mod.rs`).
        _ if r.named != Named::Code
            && r.inline_depth == 0
            && modules.contains(&[module.to_vec(), vec![first.to_string()]].concat()) =>
        {
            Some([module.to_vec(), rest(0)].concat())
        }
        _ => None,
    }
}

/// File → the other files of the crate it uses: each path a file names resolved to the file
/// that defines it, through the doors (`pub use`) of the modules on the way (`crate::model::
/// Robot` is `model/robot.rs`'s, re-exported by `model/mod.rs`). `files`: (path under src/,
/// text).
fn file_graph(files: &[(String, String)]) -> BTreeMap<String, BTreeSet<String>> {
    let file_of: BTreeMap<Vec<String>, String> = files
        .iter()
        .map(|(rel, _)| (module_of(rel), rel.clone()))
        .collect();
    let modules: BTreeSet<Vec<String>> = file_of.keys().cloned().collect();
    let refs: Vec<(Vec<String>, String, Vec<PathRef>)> = files
        .iter()
        .map(|(rel, text)| (module_of(rel), rel.clone(), path_refs(&code_only(text))))
        .collect();
    // (module, name) → the absolute path its door re-exports under that name.
    let mut doors: BTreeMap<(Vec<String>, String), Vec<String>> = BTreeMap::new();
    for (module, _, rs) in &refs {
        for r in rs
            .iter()
            .filter(|r| r.named == Named::PubUse && r.inline_depth == 0)
        {
            if let Some(target) = absolute(module, r, &modules)
                && r.name != "*"
            {
                doors.insert((module.clone(), r.name.clone()), target);
            }
        }
    }
    let resolve = |mut path: Vec<String>| -> Vec<String> {
        for _ in 0..16 {
            let mut k = path.len();
            while k > 0 && !modules.contains(&path[..k]) {
                k -= 1;
            }
            match path
                .get(k)
                .and_then(|n| doors.get(&(path[..k].to_vec(), n.clone())))
            {
                Some(target) if target[..] != path[..=k] => {
                    path = [target.clone(), path[k + 1..].to_vec()].concat();
                }
                _ => return path[..k].to_vec(),
            }
        }
        path
    };
    let mut graph = BTreeMap::new();
    for (module, rel, rs) in &refs {
        let uses: BTreeSet<String> = rs
            .iter()
            .filter(|r| r.named != Named::PubUse)
            .filter_map(|r| absolute(module, r, &modules))
            .map(resolve)
            .filter(|m| m != module && !m.is_empty())
            .filter_map(|m| file_of.get(&m).cloned())
            .collect();
        graph.insert(rel.clone(), uses);
    }
    graph
}

/// A cycle of `graph`, if it has one: the nodes on it, the first repeated at the end.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // Depth-first search; a node met again while on the stack closes a cycle.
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
    graph
        .keys()
        .find_map(|m| visit(m, graph, &mut Vec::new(), &mut done))
}

/// Every `.rs` file under src/ (path under src/, text).
fn src_files() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files
        .into_iter()
        .map(|f| {
            let rel = f.strip_prefix(&src).expect("under src/");
            let rel = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/");
            (
                rel,
                std::fs::read_to_string(&f).expect("a readable source file"),
            )
        })
        .collect()
}

#[test]
fn the_file_graph_resolves_doors_and_inline_modules_and_finds_a_circle() {
    let file = |rel: &str, text: &str| (rel.to_string(), text.to_string());
    let door = file(
        "m/mod.rs",
        "mod a;\nmod b;\npub use a::A;\npub use b::{B, C as D};\n",
    );
    let a = file(
        "m/a.rs",
        "use super::b::B;\npub struct A;\n#[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::m::A;\n}\n",
    );
    // `b` names `A` through the door: a circle a ↔ b.
    let b = file(
        "m/b.rs",
        "pub struct B;\npub struct C;\nfn f() -> crate::m::A { todo!() }\n",
    );
    let graph = file_graph(&[door.clone(), a.clone(), b]);
    assert_eq!(graph["m/a.rs"], BTreeSet::from(["m/b.rs".to_string()]));
    assert_eq!(graph["m/b.rs"], BTreeSet::from(["m/a.rs".to_string()]));
    // The door's re-exports are not uses.
    assert!(graph["m/mod.rs"].is_empty(), "{graph:?}");
    let cycle = find_cycle(&graph).expect("a ↔ b");
    assert_eq!(cycle, ["m/a.rs", "m/b.rs", "m/a.rs"]);
    // Without `b`'s use of `A`, no circle; `D` is `C`'s alias, found in `b`.
    let b = file("m/b.rs", "pub struct B;\npub struct C;\n");
    let user = file("m/user.rs", "use super::D;\nuse self::inner::X;\n");
    let graph = file_graph(&[door, a, b, user]);
    assert_eq!(find_cycle(&graph), None, "{graph:?}");
    assert_eq!(graph["m/user.rs"], BTreeSet::from(["m/b.rs".to_string()]));
}

#[test]
fn the_files_import_one_another_without_a_circle() {
    let mut graph = file_graph(&src_files());
    // Every circle, each named once: one of its edges is cut before looking again.
    let mut circles = Vec::new();
    while let Some(cycle) = find_cycle(&graph) {
        circles.push(cycle.join(" → "));
        graph.get_mut(&cycle[0]).expect("a node").remove(&cycle[1]);
    }
    assert!(
        circles.is_empty(),
        "file-level import circles:\n{}",
        circles.join("\n")
    );
    // The drawing reads through the doors: `assemble.rs` uses `crate::model::Robot`'s file.
    assert!(
        graph["model/urdf/assemble.rs"].contains("model/robot.rs"),
        "{:?}",
        graph["model/urdf/assemble.rs"]
    );
}
