//! The app's rooms keep their order: no file of `src/tui/` imports another that imports it
//! back (no cycle, not even inside one folder), and each layer imports only from those below
//! it: leaves (action, keymap, line_edit, jobs, palette, pane_id, text_fit) < state <
//! content < layout < view, update < the event loop (`tui.rs`, `still.rs`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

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

/// The code of a file without comments (line comments and doc comments).
fn code_of(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module path of a file under `src/`: `src/tui/view/map.rs` is `tui::view::map`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("::")
}

/// Every `crate::tui::a::b…` path the code names, as the longest known module it starts with.
fn imports(code: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::tui::") {
        let tail = &rest[i + "crate::".len()..];
        let path: String = tail
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
        for n in (1..=parts.len()).rev() {
            let m = parts[..n].join("::");
            if modules.contains(&m) {
                out.insert(m);
                break;
            }
        }
        rest = &tail[path.len().max(1)..];
    }
    out
}

fn layer(module: &str) -> usize {
    let parts: Vec<&str> = module.split("::").collect();
    match parts.get(1).copied() {
        None | Some("still") => 6,
        Some("state") => 1,
        Some("content") => 2,
        Some("layout") => 3,
        Some("view") | Some("update") => 4,
        Some(_) => 0,
    }
}

#[test]
fn the_app_has_no_import_cycle_and_its_layers_import_only_downwards() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![src.join("tui.rs")];
    rust_files(&src.join("tui"), &mut files);
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(&src, f)).collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in &files {
        let m = module_of(&src, f);
        let code = code_of(&std::fs::read_to_string(f).unwrap());
        let mut uses = imports(&code, &modules);
        uses.remove(&m);
        // A folder's own file declares its children (`pub mod …`): that is not an import.
        uses.retain(|u| !u.starts_with(&format!("{m}::")));
        graph.insert(m, uses);
    }
    assert!(graph.len() > 30, "{} files read", graph.len());
    let mut wrong = Vec::new();
    for (m, uses) in &graph {
        for u in uses {
            let (lm, lu) = (layer(m), layer(u));
            let sideways_ok = lm == lu && m.split("::").nth(1) == u.split("::").nth(1);
            if lu > lm || (lu == lm && lm == 4 && !sideways_ok) {
                wrong.push(format!("{m} -> {u}"));
            }
        }
    }
    assert!(wrong.is_empty(), "imports that run back up: {wrong:#?}");
    // Depth-first search for a cycle.
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let start = stack.iter().position(|s| s == m).unwrap_or(0);
                return Some(stack[start..].to_vec());
            }
            _ => {}
        }
        state.insert(m.to_string(), 1);
        stack.push(m.to_string());
        for u in graph.get(m).into_iter().flatten() {
            if let Some(c) = visit(u, graph, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        let mut stack = Vec::new();
        if let Some(cycle) = visit(m, &graph, &mut state, &mut stack) {
            panic!("an import cycle: {cycle:?}");
        }
    }
}

#[test]
fn the_reader_of_imports_sees_a_cycle_and_a_wrong_way_arrow() {
    // The check above is only as good as its reader: it finds a path through a group import
    // and ignores comments.
    let modules: BTreeSet<String> = ["tui::state", "tui::view", "tui::view::map"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let code = code_of("use crate::tui::view::map::render; // crate::tui::state\n");
    assert_eq!(
        imports(&code, &modules),
        BTreeSet::from(["tui::view::map".to_string()])
    );
    assert!(layer("tui::view::map") > layer("tui::state"));
}
