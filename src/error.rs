//! Errors for everything read from disk: scenario files, robot model files and motion CSVs.
//!
//! Every message names the file, and where it can the line and column, the key and the bad value,
//! so that the user knows what to fix without reading the source.

use std::fmt;
use std::path::{Path, PathBuf};

/// A position in a text file, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line number, from 1.
    pub line: usize,
    /// Column number in characters, from 1.
    pub column: usize,
}

impl Location {
    /// The line and column of byte offset `offset` in `source`.
    #[must_use]
    pub fn of_offset(source: &str, offset: usize) -> Self {
        let before = source.get(..offset.min(source.len())).unwrap_or(source);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
        Self { line, column }
    }
}

/// Something wrong with an input file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// The file could not be read.
    #[error("{}: cannot read file: {reason}", file.display())]
    Unreadable { file: PathBuf, reason: String },
    /// TOML syntax or a value of the wrong type.
    #[error("{}{}: {message}", file.display(), At(*location))]
    Syntax {
        file: PathBuf,
        location: Option<Location>,
        message: String,
    },
    /// A well-formed value that makes no sense (a negative radius, an unknown model).
    #[error("{}{}: '{key}' = {value}: {message}", file.display(), At(*location))]
    Invalid {
        file: PathBuf,
        location: Option<Location>,
        key: String,
        value: String,
        message: String,
    },
}

/// Formats an optional location as `:line:column`.
struct At(Option<Location>);

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(l) => write!(f, ":{}:{}", l.line, l.column),
            None => Ok(()),
        }
    }
}

impl InputError {
    /// The file the error is about.
    #[must_use]
    pub fn file(&self) -> &Path {
        match self {
            Self::Unreadable { file, .. }
            | Self::Syntax { file, .. }
            | Self::Invalid { file, .. } => file,
        }
    }

    /// A TOML deserialisation error, with the line and column of its span.
    ///
    /// When the span is exactly a key, a value or a table header of the document, the message
    /// starts with that key's path (`'samples': invalid type: ...`), and Rust type names in
    /// serde's wording are replaced by TOML's (`expected an integer`, not `expected i64`).
    #[must_use]
    pub fn from_toml(file: &Path, source: &str, err: &toml::de::Error) -> Self {
        let span = err.span();
        let message = plain_type_names(err.message().trim());
        let message = match span.clone().and_then(|s| key_path_of_span(source, s)) {
            Some(key) => format!("'{key}': {message}"),
            None => message,
        };
        Self::Syntax {
            file: file.to_path_buf(),
            location: span.map(|s| Location::of_offset(source, s.start)),
            message,
        }
    }
}

/// Rewrites serde's Rust type names in a message into the names TOML users know.
fn plain_type_names(message: &str) -> String {
    let mut out = message
        .replace("expected i64", "expected an integer")
        .replace("expected f64", "expected a number")
        .replace("expected a sequence", "expected an array");
    // `expected struct RawMotion` and the like: a table was wanted.
    while let Some(at) = out.find("expected struct ") {
        let rest = &out[at + "expected struct ".len()..];
        let name_len = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let end = at + "expected struct ".len() + name_len;
        out.replace_range(at..end, "expected a table");
    }
    out
}

/// The display path of the key, value or table header whose span is exactly `span`, if any.
fn key_path_of_span(source: &str, span: std::ops::Range<usize>) -> Option<String> {
    let doc = toml_edit::Document::parse(source).ok()?;
    let mut path = Vec::new();
    let found = span_in_table(doc.as_table(), None, &span, &mut path);
    (found && !path.is_empty()).then(|| key_path_display(&path))
}

fn span_in_table<'a>(
    table: &'a dyn toml_edit::TableLike,
    own: Option<std::ops::Range<usize>>,
    span: &std::ops::Range<usize>,
    path: &mut Vec<KeySeg<'a>>,
) -> bool {
    for (k, child) in table.iter() {
        path.push(KeySeg::Key(k));
        let key_hit = table
            .get_key_value(k)
            .is_some_and(|(key, _)| key.span().as_ref() == Some(span));
        if key_hit || span_in_item(child, span, path) {
            return true;
        }
        path.pop();
    }
    own.as_ref() == Some(span)
}

fn span_in_item<'a>(
    item: &'a toml_edit::Item,
    span: &std::ops::Range<usize>,
    path: &mut Vec<KeySeg<'a>>,
) -> bool {
    match item {
        toml_edit::Item::None => false,
        toml_edit::Item::Value(v) => span_in_value(v, span, path),
        toml_edit::Item::Table(t) => span_in_table(t, t.span(), span, path),
        toml_edit::Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                path.push(KeySeg::Index(i));
                if span_in_table(t, t.span(), span, path) {
                    return true;
                }
                path.pop();
            }
            a.span().as_ref() == Some(span)
        }
    }
}

fn span_in_value<'a>(
    value: &'a toml_edit::Value,
    span: &std::ops::Range<usize>,
    path: &mut Vec<KeySeg<'a>>,
) -> bool {
    match value {
        toml_edit::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                path.push(KeySeg::Index(i));
                if span_in_value(v, span, path) {
                    return true;
                }
                path.pop();
            }
            a.span().as_ref() == Some(span)
        }
        toml_edit::Value::InlineTable(t) => span_in_table(t, t.span(), span, path),
        other => other.span().as_ref() == Some(span),
    }
}

/// Reads a whole text file, mapping failure to [`InputError::Unreadable`].
///
/// # Errors
/// When the file is missing, unreadable or not UTF-8.
pub fn read_text(file: &Path) -> Result<String, InputError> {
    std::fs::read_to_string(file).map_err(|e| InputError::Unreadable {
        file: file.to_path_buf(),
        reason: e.to_string(),
    })
}

/// One step of a key path inside a TOML document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeySeg<'a> {
    /// A table key.
    Key(&'a str),
    /// A 0-based index into an array or array of tables.
    Index(usize),
}

/// Formats a key path for messages: arrays of tables count from 1 (`robot[2].motion.from_deg`).
#[must_use]
pub fn key_path_display(path: &[KeySeg<'_>]) -> String {
    let mut out = String::new();
    for seg in path {
        match seg {
            KeySeg::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            KeySeg::Index(i) => out.push_str(&format!("[{}]", i + 1)),
        }
    }
    out
}

/// The line and column where the value at `path` starts in `source`, if it can be found.
#[must_use]
pub fn locate(source: &str, path: &[KeySeg<'_>]) -> Option<Location> {
    let doc = toml_edit::Document::parse(source).ok()?;
    let mut item = doc.as_item();
    let mut span = None;
    for seg in path {
        let next = match seg {
            KeySeg::Key(k) => {
                if let Some((key, _)) = item.as_table_like().and_then(|t| t.get_key_value(k)) {
                    span = key.span().or(span);
                }
                item.get(*k)?
            }
            KeySeg::Index(i) => item.get(*i)?,
        };
        span = next.span().or(span);
        item = next;
    }
    span.map(|s| Location::of_offset(source, s.start))
}

/// Builds [`InputError::Invalid`] for the value at `path`, locating it in `source`.
#[must_use]
pub fn invalid(
    file: &Path,
    source: &str,
    path: &[KeySeg<'_>],
    value: impl fmt::Display,
    message: impl Into<String>,
) -> InputError {
    InputError::Invalid {
        file: file.to_path_buf(),
        location: locate(source, path),
        key: key_path_display(path),
        value: value.to_string(),
        message: message.into(),
    }
}
