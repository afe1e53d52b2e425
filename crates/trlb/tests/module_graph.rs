//! The import graph between the top-level modules of `trlb` and `trlb-render` is acyclic.
//!
//! Reads every `.rs` file under each crate's `src/`, collects the `crate::NAME` paths it
//! mentions (in code, `use` groups such as `use crate::{a, b::C}` and intra-doc links alike),
//! resolves `NAME` to a top-level module (directly, or through a `pub use module::...`
//! re-export in `lib.rs`) and looks for a cycle. A module layered above another must not be
//! mentioned by it, not even by a doc link, so the map in ARCHITECTURE.md stays a tree of
//! layers.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

type Graph = BTreeMap<String, BTreeSet<String>>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Identifiers at the top level of a brace group starting just after `{` (nested groups
/// are skipped: only the first segment of each path names a module).
fn group_heads(s: &str) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0usize;
    let mut expect_head = true;
    let mut chars = s.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => expect_head = true,
            c if is_ident(c) && depth == 0 && expect_head => {
                let mut end = i + c.len_utf8();
                while let Some(&(j, d)) = chars.peek() {
                    if !is_ident(d) {
                        break;
                    }
                    end = j + d.len_utf8();
                    chars.next();
                }
                heads.push(s[i..end].to_string());
                expect_head = false;
            }
            _ => {}
        }
    }
    heads
}

/// First path segments after every `crate::` in `text`.
fn crate_refs(text: &str) -> Vec<String> {
    let mut refs = Vec::new();
    let mut rest = text;
    while let Some(k) = rest.find("crate::") {
        let before = rest[..k].chars().next_back();
        rest = &rest[k + "crate::".len()..];
        if before.is_some_and(is_ident) {
            continue; // `trlb_crate::`, not ours
        }
        if let Some(group) = rest.strip_prefix('{') {
            refs.extend(group_heads(group));
        } else {
            let end = rest.find(|c: char| !is_ident(c)).unwrap_or(rest.len());
            if end > 0 {
                refs.push(rest[..end].to_string());
            }
        }
    }
    refs
}

/// Names that `lib.rs` re-exports at the crate root, mapped to the module they come from.
fn root_reexports(lib: &str, modules: &BTreeSet<String>) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    for stmt in lib.split(';') {
        let stmt = stmt.trim();
        let Some(path) = stmt.strip_prefix("pub use ") else {
            continue;
        };
        let module: String = path.chars().take_while(|&c| is_ident(c)).collect();
        if !modules.contains(&module) {
            continue;
        }
        for name in path[module.len()..].split(|c: char| !is_ident(c)) {
            if !name.is_empty() {
                map.insert(name.to_string(), module.clone());
            }
        }
    }
    map
}

/// The graph of one crate: top-level module -> modules it mentions.
fn module_graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let module_of = |p: &Path| -> Option<String> {
        let rel = p.strip_prefix(src).expect("under src");
        let first = rel.components().next()?.as_os_str().to_str()?.to_string();
        match first.strip_suffix(".rs") {
            Some("lib") | Some("main") => None,
            Some(m) => Some(m.to_string()),
            None => Some(first),
        }
    };
    let modules: BTreeSet<String> = files.iter().filter_map(|p| module_of(p)).collect();
    let lib = fs::read_to_string(src.join("lib.rs"))
        .or_else(|_| fs::read_to_string(src.join("main.rs")))
        .expect("lib.rs or main.rs");
    let reexports = root_reexports(&lib, &modules);
    let mut graph = Graph::new();
    for f in &files {
        let Some(from) = module_of(f) else { continue };
        // Unit tests may use the whole crate (a search's tests call `solve`): only the code
        // before the first `#[cfg(test)]`, and no `tests.rs` file, counts.
        if f.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let text = fs::read_to_string(f).expect("readable source");
        let text = text.split("#[cfg(test)]").next().unwrap_or_default();
        let deps = graph.entry(from.clone()).or_default();
        for name in crate_refs(text) {
            let to = if modules.contains(&name) {
                Some(name)
            } else {
                reexports.get(&name).cloned()
            };
            if let Some(to) = to.filter(|t| *t != from) {
                deps.insert(to);
            }
        }
    }
    graph
}

/// A cycle of `graph`, as the list of its modules.
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        g: &Graph,
        v: &str,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        stack.push(v.to_string());
        for w in g.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == w).expect("on the stack");
                    let mut cycle = stack[at..].to_vec();
                    cycle.push(w.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(g, w, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in graph.keys() {
        if !state.contains_key(v.as_str()) {
            let mut stack = Vec::new();
            if let Some(c) = visit(graph, v, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

fn crate_src(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
}

fn assert_acyclic(name: &str) {
    let graph = module_graph(&crate_src(name));
    assert!(graph.len() > 2, "{name}: found modules {graph:?}");
    if let Some(cycle) = find_cycle(&graph) {
        panic!("{name}: module cycle {}\ngraph: {graph:#?}", cycle.join(" -> "));
    }
}

#[test]
fn the_library_modules_form_no_cycle() {
    assert_acyclic("trlb");
}

#[test]
fn the_render_modules_form_no_cycle() {
    assert_acyclic("trlb-render");
}

#[test]
fn the_io_cli_and_python_modules_form_no_cycle() {
    for name in ["trlb-io", "trlb-cli", "trlb-py"] {
        assert_acyclic(name);
    }
}

#[test]
fn the_parser_sees_groups_doc_links_and_reexports() {
    let text = "use crate::{geometry::{self, Aabb}, model};\n/// See [`crate::Instance`].\nx = my_crate::search::f();";
    assert_eq!(crate_refs(text), ["geometry", "model", "Instance"]);
    let modules = ["model", "plan"].map(String::from).into_iter().collect();
    let map = root_reexports("pub use model::{Instance, Pose};\npub use plan::Plan;", &modules);
    assert_eq!(map.get("Instance").map(String::as_str), Some("model"));
    assert_eq!(map.get("Plan").map(String::as_str), Some("plan"));
    let mut g = Graph::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("a".into());
    assert_eq!(find_cycle(&g), Some(vec!["a".into(), "b".into(), "a".into()]));
    g.get_mut("b").unwrap().clear();
    assert_eq!(find_cycle(&g), None);
}
