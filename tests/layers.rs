//! The folders are the layers (see `src/lib.rs`): each imports only from the layers below it,
//! only `tui/` names ratatui or crossterm, and only `cli/` names clap.
//!
//! Every file under `src/` is read with its comments stripped; a layer is the folder (or the
//! folder's own `<layer>.rs`) a file lives in, and an import is any `crate::<layer>` path in
//! its code. The order, from the ground up: kernel < input (and ros2, input from ROS 2) <
//! collision < plan < draw < report < edit < tui < cli (the command line opens the app and
//! prints its frames; the app never calls the command line).

use std::path::{Path, PathBuf};

/// Each layer's floor; a layer may import only from lower floors (and itself).
const FLOORS: [(&str, usize); 10] = [
    ("kernel", 0),
    ("input", 1),
    ("ros2", 1),
    ("collision", 2),
    ("plan", 3),
    ("draw", 4),
    ("report", 5),
    ("edit", 6),
    ("tui", 7),
    ("cli", 8),
];

fn floor(layer: &str) -> Option<usize> {
    FLOORS.iter().find(|(l, _)| *l == layer).map(|&(_, f)| f)
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `source` without its comments (line, doc and block comments); string and character
/// literals are kept, so that a `//` inside a string does not cut the line.
fn strip_comments(source: &str) -> String {
    let chars: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut i = 0;
    let mut depth = 0_usize;
    let mut in_string = false;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if depth > 0 {
            if c == '*' && next == Some('/') {
                depth -= 1;
                i += 2;
            } else if c == '/' && next == Some('*') {
                depth += 1;
                i += 2;
            } else {
                if c == '\n' {
                    out.push('\n');
                }
                i += 1;
            }
            continue;
        }
        if in_string {
            out.push(c);
            if c == '\\' {
                if let Some(n) = next {
                    out.push(n);
                }
                i += 2;
                continue;
            }
            if c == '"' {
                in_string = false;
            }
            i += 1;
            continue;
        }
        match (c, next) {
            ('/', Some('/')) => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            }
            ('/', Some('*')) => {
                depth = 1;
                i += 2;
            }
            ('"', _) => {
                in_string = true;
                out.push(c);
                i += 1;
            }
            // A character literal ('"', '\'', '\n'), kept whole; a lifetime is kept as it is.
            ('\'', Some(n)) if n == '\\' || chars.get(i + 2) == Some(&'\'') => {
                let end = (i + 2..chars.len())
                    .find(|&j| chars[j] == '\'' && (n != '\\' || j > i + 2))
                    .unwrap_or(chars.len() - 1);
                out.extend(&chars[i..=end]);
                i = end + 1;
            }
            // A raw string, r"…" or r#"…"#, kept whole.
            ('r', Some('"' | '#'))
                if !out
                    .chars()
                    .next_back()
                    .is_some_and(|p| p.is_alphanumeric() || p == '_') =>
            {
                let hashes = chars[i + 1..].iter().take_while(|&&h| h == '#').count();
                if chars.get(i + 1 + hashes) != Some(&'"') {
                    out.push(c);
                    i += 1;
                    continue;
                }
                let close: Vec<char> = std::iter::once('"')
                    .chain(std::iter::repeat_n('#', hashes))
                    .collect();
                let start = i + 2 + hashes;
                let end = (start..chars.len())
                    .find(|&j| chars[j..].starts_with(&close))
                    .map_or(chars.len(), |j| j + close.len());
                out.extend(&chars[i..end]);
                i = end;
            }
            _ => {
                out.push(c);
                i += 1;
            }
        }
    }
    out
}

/// Whether `code` names `word` as a whole identifier.
fn names(code: &str, word: &str) -> bool {
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    code.match_indices(word).any(|(at, _)| {
        let before = code[..at].chars().next_back();
        let after = code[at + word.len()..].chars().next();
        !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
    })
}

/// The layer of a file under `src/`: its first folder, or its own name for `src/<layer>.rs`;
/// `None` for `lib.rs` and `main.rs`, which stand above every layer.
fn layer_of(relative: &Path) -> Option<String> {
    let first = relative.components().next()?.as_os_str().to_str()?;
    let layer = first.strip_suffix(".rs").unwrap_or(first);
    (layer != "lib" && layer != "main").then(|| layer.to_string())
}

/// The layers `code` names as `crate::<layer>`.
fn imported_layers(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &code[at + "crate::".len()..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() && !found.contains(&name) {
            found.push(name);
        }
    }
    found
}

struct SourceFile {
    relative: PathBuf,
    layer: Option<String>,
    code: String,
}

fn sources() -> Vec<SourceFile> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    assert!(
        files.len() > 50,
        "expected the crate's sources under {root:?}"
    );
    files
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            let relative = path.strip_prefix(&root).unwrap_or(&path).to_path_buf();
            SourceFile {
                layer: layer_of(&relative),
                code: strip_comments(&text),
                relative,
            }
        })
        .collect()
}

#[test]
fn comments_are_stripped_and_strings_kept() {
    let code = strip_comments("a // clap\n/* ratatui /* nested */ */ b \"// kept\" /// doc\nc");
    assert_eq!(code, "a \n b \"// kept\" \nc");
    let code = strip_comments("x('\"', '\\'', r#\"a \" // b\"#, 'a) // clap");
    assert_eq!(code, "x('\"', '\\'', r#\"a \" // b\"#, 'a) ");
    assert!(names("use clap::Parser;", "clap"));
    assert!(!names("clapper", "clap"));
    assert_eq!(
        imported_layers("use crate::plan::x; crate::kernel::y(); mycrate::tui"),
        ["plan", "kernel"]
    );
}

#[test]
fn only_the_app_names_ratatui_or_crossterm_and_only_the_command_line_names_clap() {
    let mut wrong = Vec::new();
    for f in sources() {
        let layer = f.layer.as_deref();
        for (word, home) in [("ratatui", "tui"), ("crossterm", "tui"), ("clap", "cli")] {
            if layer != Some(home) && names(&f.code, word) {
                wrong.push(format!(
                    "{} names {word} (only {home}/ may)",
                    f.relative.display()
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn every_layer_imports_only_from_the_layers_below_it() {
    let mut wrong = Vec::new();
    for f in sources() {
        let Some(layer) = f.layer.as_deref() else {
            continue;
        };
        let Some(own) = floor(layer) else {
            wrong.push(format!(
                "{}: '{layer}' is no layer; add it to FLOORS and src/lib.rs",
                f.relative.display()
            ));
            continue;
        };
        for other in imported_layers(&f.code) {
            match floor(&other) {
                Some(theirs) if other == layer || theirs < own => {}
                Some(_) => wrong.push(format!(
                    "{} ({layer}) imports crate::{other}, which is not below it",
                    f.relative.display()
                )),
                None => wrong.push(format!(
                    "{} ({layer}) imports crate::{other}, which is no layer",
                    f.relative.display()
                )),
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
