//! The crate's layering, checked from the source: every top-level module imports only modules of
//! lower layers (libraries below applications, clap only in `main.rs` and `commands/`), and no two
//! source files import each other, directly or through others. `docs/architecture.md` explains
//! the layers; a new module gets its layer here.
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Top-level modules by layer, lowest first: a module may use only modules of lower layers.
const LAYERS: [&[&str]; 12] = [
    &["error"],
    &["util"],
    &["robot", "stats", "paper2d"],
    &["kinematics"],
    &["datasets"],
    &["nets"],
    &["solvers"],
    &["evaluation", "sim", "xai"],
    &["figures"],
    // Applications: the result schema, then the applications that write it, then the CLI.
    &["schema"],
    &["explain", "train"],
    &["bench"],
];
/// Above every layer: only `main.rs` and these use clap.
const CLI: &str = "commands";

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The file's code without comments, string literals and its `#[cfg(test)]` tail.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => &text[..],
    };
    let mut out = String::new();
    for line in text.lines() {
        let line = line.split("//").next().unwrap_or("");
        let mut in_string = false;
        for c in line.chars() {
            if c == '"' {
                in_string = !in_string;
            } else if !in_string {
                out.push(c);
            }
        }
        out.push('\n');
    }
    out
}

/// The module path of a source file: `src/sim/scenes/scene.rs` → `sim::scenes::scene`.
fn module_of(path: &Path) -> Vec<String> {
    let rel = path.strip_prefix(src()).unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts
        .last()
        .is_some_and(|p| p == "mod" || p == "lib" || p == "main")
    {
        parts.pop();
    }
    parts
}

/// The lowercase segments of a path at the start of `tail` (`scenes::scene::Scene` → scenes,
/// scene), the paths of a group that follows them (`{scene::Scene, certificate}`), and the text
/// after the path.
fn path_at(tail: &str) -> (Vec<Vec<String>>, &str) {
    let mut segments = Vec::new();
    let mut tail = tail;
    loop {
        let end = tail
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(tail.len());
        // `self` in a group names the module before it.
        if end == 0 || !tail.starts_with(|c: char| c.is_lowercase()) || &tail[..end] == "self" {
            break;
        }
        segments.push(tail[..end].to_string());
        tail = &tail[end..];
        match tail.strip_prefix("::") {
            Some(t) if t.starts_with('{') => {
                let group = &t[1..];
                let mut paths = Vec::new();
                let mut rest = group;
                loop {
                    rest = rest.trim_start_matches(|c: char| c.is_whitespace() || c == ',');
                    if rest.starts_with('}') || rest.is_empty() {
                        break;
                    }
                    let (inner, after) = path_at(rest);
                    paths.extend(inner.into_iter().map(|p| [segments.clone(), p].concat()));
                    // Skip to the item's end (a type name, `self`, a nested group).
                    let mut depth = 0;
                    let end = after
                        .find(|c: char| {
                            if c == '{' {
                                depth += 1;
                            } else if c == '}' {
                                depth -= 1;
                            }
                            depth < 0 || (depth == 0 && c == ',')
                        })
                        .unwrap_or(after.len());
                    rest = &after[end..];
                }
                if paths.is_empty() {
                    paths.push(segments);
                }
                return (paths, rest);
            }
            Some(t) => tail = t,
            None => break,
        }
    }
    let paths = if segments.is_empty() {
        vec![]
    } else {
        vec![segments]
    };
    (paths, tail)
}

/// Every path `code` uses through `crate::` or `super::`, as absolute module segments.
fn crate_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut paths = Vec::new();
    for (prefix, base) in [
        ("crate::", &[][..]),
        (
            "super::",
            module.get(..module.len().saturating_sub(1)).unwrap_or(&[]),
        ),
    ] {
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            let before = rest[..i].chars().last();
            rest = &rest[i + prefix.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$' || c == ':') {
                continue;
            }
            let (found, _) = path_at(rest);
            paths.extend(found.into_iter().map(|p| [base.to_vec(), p].concat()));
        }
    }
    paths
}

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

#[test]
fn every_top_level_module_imports_only_lower_layers() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut violations = Vec::new();
    for path in &files {
        let module = module_of(path);
        let Some(top) = module.first() else { continue };
        if top == CLI || top == "lib" || top == "main" {
            continue;
        }
        let own = layer_of(top).unwrap_or_else(|| {
            panic!("src/{top}: a top-level module without a layer (add it to LAYERS)")
        });
        for used in crate_paths(&code(path), &module_of(path)) {
            let target = &used[0];
            if target == top {
                continue;
            }
            match layer_of(target) {
                Some(l) if l < own => {}
                Some(_) => violations.push(format!("{}: uses crate::{target}", path.display())),
                // Macros exported at the crate root (`crate::flat_csv_row!`) and crate-root items.
                None if target != CLI => {}
                None => violations.push(format!("{}: uses the CLI", path.display())),
            }
        }
    }
    assert!(
        violations.is_empty(),
        "upward imports:\n{}",
        violations.join("\n")
    );
}

#[test]
fn clap_stays_in_main_and_commands() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let users: Vec<String> = files
        .iter()
        .filter(|p| code(p).contains("clap::") || code(p).contains("use clap"))
        .map(|p| module_of(p).join("::"))
        .filter(|m| !(m.is_empty() || m == CLI || m.starts_with("commands::")))
        .collect();
    // `main.rs` maps to the empty module path (as `lib.rs` does).
    assert!(
        users.is_empty(),
        "clap used outside main.rs and commands/: {users:?}"
    );
}

/// The file (module) a `crate::` path points into: its longest prefix that is a module file.
fn target_module(path: &[String], modules: &BTreeSet<Vec<String>>) -> Option<Vec<String>> {
    (1..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|p| modules.contains(p))
}

/// A cycle in `graph` (as the modules along it), if there is one.
fn find_cycle(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<String>> {
    fn visit(
        node: &Vec<String>,
        graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<String>> {
        state.insert(node.clone(), 1);
        stack.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|n| n == next).unwrap();
                    let mut cycle: Vec<String> =
                        stack[start..].iter().map(|m| m.join("::")).collect();
                    cycle.push(next.join("::"));
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(node.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if state.get(node).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(node, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

/// A folder's `mod.rs` may re-export its children; the check is between the files that hold code.
#[test]
fn no_two_source_files_import_each_other() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|p| module_of(p)).collect();
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for path in &files {
        let from = module_of(path);
        if path
            .file_name()
            .is_some_and(|n| n == "mod.rs" || n == "lib.rs")
        {
            continue;
        }
        for used in crate_paths(&code(path), &module_of(path)) {
            let Some(to) = target_module(&used, &modules) else {
                continue;
            };
            // A path through a folder's `mod.rs` (a re-export) is not an edge between files.
            let is_folder = src().join(to.join("/")).join("mod.rs").exists();
            if to != from && !is_folder && !from.starts_with(&to) {
                graph.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    // Every cycle, one edge of each removed to find the next (a readable failure message).
    let mut cycles = Vec::new();
    while let Some(cycle) = find_cycle(&graph) {
        let n = cycle.len();
        let split = |m: &String| m.split("::").map(String::from).collect::<Vec<_>>();
        if let Some(edges) = graph.get_mut(&split(&cycle[n - 2])) {
            edges.remove(&split(&cycle[n - 1]));
        }
        cycles.push(cycle.join(" → "));
    }
    assert!(
        cycles.is_empty(),
        "source files that import each other:\n{}",
        cycles.join("\n")
    );
}

/// The cycle finder finds a cycle through three files and none in a chain (the check above can
/// fail).
#[test]
fn the_cycle_finder_finds_cycles() {
    let m = |s: &str| vec![s.to_string()];
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    graph.entry(m("a")).or_default().insert(m("b"));
    graph.entry(m("b")).or_default().insert(m("c"));
    assert_eq!(find_cycle(&graph), None);
    graph.entry(m("c")).or_default().insert(m("a"));
    assert_eq!(
        find_cycle(&graph),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    let s = |p: &str| p.split("::").map(String::from).collect::<Vec<_>>();
    assert_eq!(
        crate_paths(
            "use crate::sim::scenes::{scene::Scene, certify::{self, X}}; y = crate::stats::median(&v);",
            &s("bench::run")
        ),
        vec![s("sim::scenes::scene"), s("sim::scenes::certify"), s("stats::median")]
    );
    assert_eq!(
        crate_paths("use super::scene::Scene;", &s("sim::scenes::certify")),
        vec![s("sim::scenes::scene")]
    );
}
