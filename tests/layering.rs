//! The workspace's crates are the pipeline's layers: a crate may depend only on crates of a lower
//! layer (read from `cargo metadata`), and the modules inside each crate form no cycle (read from
//! the `crate::` paths of its sources). Adding a crate means giving it a layer here.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every workspace crate and its layer; a dependency must be on a strictly lower layer.
const LAYERS: &[(&str, u32)] = &[
    ("c3c-replay", 0),
    ("c3c-formats", 0),
    ("c3c-geometry", 0),
    ("c3c-syntax", 1),
    ("c3c-reactive", 1),
    ("c3c-model", 2),
    ("c3c-task", 3),
    ("c3c-providers", 4),
    ("c3c-search", 5),
    ("c3c-execution", 6),
    ("c3c-tools", 7),
    ("c3c-lsp", 7),
    ("c3c", 8),
    // The Python package's native module, on top of the facade.
    ("c3c-python", 9),
];

fn metadata() -> Value {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

#[test]
fn crates_depend_only_on_lower_layers() {
    let layer: BTreeMap<&str, u32> = LAYERS.iter().copied().collect();
    let meta = metadata();
    let packages = meta["packages"].as_array().expect("packages");
    let names: BTreeSet<&str> = packages.iter().filter_map(|p| p["name"].as_str()).collect();
    let mut problems = Vec::new();
    for p in packages {
        let name = p["name"].as_str().unwrap_or_default();
        let Some(&mine) = layer.get(name) else {
            problems.push(format!("crate `{name}` has no layer in tests/layering.rs"));
            continue;
        };
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let dep = d["name"].as_str().unwrap_or_default();
            if !names.contains(dep) {
                continue;
            }
            // Every dependency, dev-dependencies included, points down; the one exception is
            // the replay oracle, which any layer's tests may use (it depends on no c3c crate).
            let theirs = layer.get(dep).copied().unwrap_or(u32::MAX);
            if theirs >= mine && !(d["kind"].as_str() == Some("dev") && dep == "c3c-replay") {
                problems.push(format!(
                    "`{name}` (layer {mine}) depends on `{dep}` (layer {theirs})"
                ));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "layering broken:\n{}",
        problems.join("\n")
    );
}

/// The top-level modules of a crate: `src/x.rs` or `src/x/`.
fn modules(src: &Path) -> BTreeMap<String, Vec<PathBuf>> {
    let mut out: BTreeMap<String, Vec<PathBuf>> = BTreeMap::new();
    for entry in std::fs::read_dir(src).into_iter().flatten().flatten() {
        let path = entry.path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()).map(str::to_owned) else {
            continue;
        };
        if stem == "lib" || stem == "main" {
            continue;
        }
        let files = if path.is_dir() {
            walk(&path)
        } else if path.extension().is_some_and(|e| e == "rs") {
            vec![path.clone()]
        } else {
            continue;
        };
        out.entry(stem).or_default().extend(files);
    }
    out
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            files.extend(walk(&p));
        } else if p.extension().is_some_and(|e| e == "rs") {
            files.push(p);
        }
    }
    files
}

/// Module `m` uses module `n` when its code (tests and comments excluded) names `crate::n`.
fn uses(text: &str, names: &BTreeSet<String>) -> BTreeSet<String> {
    let code: String = text
        .split("#[cfg(test)]")
        .next()
        .unwrap_or(text)
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    let code = code.as_str();
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let ident: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if names.contains(&ident) {
            out.insert(ident);
        }
        // `use crate::{a, b::c}`
        if rest.starts_with('{') {
            let group = &rest[1..rest.find('}').unwrap_or(rest.len())];
            for part in group.split(',') {
                let ident = part.trim().split("::").next().unwrap_or("").to_owned();
                if names.contains(&ident) {
                    out.insert(ident);
                }
            }
        }
    }
    out
}

#[test]
fn no_module_cycles_inside_a_crate() {
    let meta = metadata();
    let mut problems = Vec::new();
    for p in meta["packages"].as_array().into_iter().flatten() {
        let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap_or_default());
        let src = manifest.parent().map(|d| d.join("src")).unwrap_or_default();
        let mods = modules(&src);
        let names: BTreeSet<String> = mods.keys().cloned().collect();
        let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (m, files) in &mods {
            let mut deps = BTreeSet::new();
            for f in files {
                let text = std::fs::read_to_string(f).unwrap_or_default();
                deps.extend(uses(&text, &names));
            }
            deps.remove(m);
            graph.insert(m.clone(), deps);
        }
        if let Some(cycle) = find_cycle(&graph) {
            problems.push(format!(
                "{}: module cycle {}",
                p["name"].as_str().unwrap_or_default(),
                cycle.join(" -> ")
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // Depth-first search with colours; returns the first cycle found.
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_owned(), 1);
        stack.push(n.to_owned());
        for m in graph.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                0 => {
                    if let Some(c) = visit(m, graph, state, stack) {
                        return Some(c);
                    }
                }
                1 => {
                    let start = stack.iter().position(|s| s == m).unwrap_or(0);
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(m.clone());
                    return Some(cycle);
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(n, graph, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}
