//! Errors for everything read from disk: scenario files, robot model files and motion CSVs.
//!
//! Every message names the file, and where it can the line and column, the key and the bad value,
//! so that the user knows what to fix without reading the source. Reading files (with their
//! size limits) is [`crate::input::file_read`]'s; finding a key in a TOML document is
//! [`crate::input::toml_span`]'s.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::input::toml_span::{KeySeg, Location, key_path_display, key_path_of_span, locate};
use crate::kernel::format::{escape_text, is_hidden_char};

/// Something wrong with an input file.
///
/// Every message is one line: paths with control or invisible characters are quoted with those
/// characters escaped ([`show_path`]), and so is every other piece of text taken from a file
/// ([`escape_text`]), so no input can break a message over lines or reach the terminal as an
/// escape sequence.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// The file could not be read.
    #[error("{}: cannot read file: {}", show_path(file), escape_text(reason))]
    Unreadable { file: PathBuf, reason: String },
    /// TOML syntax or a value of the wrong type.
    #[error("{}{}: {}", show_path(file), At(*location), escape_text(message))]
    Syntax {
        file: PathBuf,
        location: Option<Location>,
        message: String,
    },
    /// A well-formed value that makes no sense (a negative radius, an unknown model).
    #[error("{}{}: '{}' = {}: {}", show_path(file), At(*location), escape_text(key), shown_value(value), escape_text(message))]
    Invalid {
        file: PathBuf,
        location: Option<Location>,
        key: String,
        value: String,
        message: String,
    },
}

/// Most characters of input a message quotes (a name's limit and then some): a 60 MB cell is
/// not echoed in full, but cut, with its length said.
pub const MAX_QUOTED_CHARS: usize = 300;

/// `text` as a message quotes it: hidden characters escaped, and cut after
/// [`MAX_QUOTED_CHARS`] characters with how long it was (`abc… (70000000 characters)`).
#[must_use]
pub fn cut_to_a_line(text: &str) -> String {
    cut_after(text, MAX_QUOTED_CHARS)
}

/// A value as an [`InputError::Invalid`] shows it: often quoted already, so cut only past
/// twice the quoting limit (a list of ten thousand numbers, say).
fn shown_value(text: &str) -> String {
    cut_after(text, 2 * MAX_QUOTED_CHARS)
}

fn cut_after(text: &str, most: usize) -> String {
    let escaped = escape_text(text);
    match escaped.char_indices().nth(most) {
        None => escaped,
        Some((end, _)) => format!(
            "{}… ({} characters)",
            escaped.get(..end).unwrap_or(""),
            text.chars().count()
        ),
    }
}

/// `text` in single quotes, hidden characters escaped, cut to a line ([`cut_to_a_line`]): how
/// messages quote a value.
#[must_use]
pub fn quoted(text: &str) -> String {
    format!("'{}'", cut_to_a_line(text))
}

/// A path for messages: as it is when it shows as itself, else in double quotes with its hidden
/// characters escaped (a path with a newline stays on one line).
#[must_use]
pub fn show_path(path: &Path) -> String {
    let text = path.to_string_lossy();
    if text.chars().any(is_hidden_char) || text.contains('\u{fffd}') {
        format!("\"{}\"", escape_text(&text))
    } else {
        text.into_owned()
    }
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
        .replace("expected i128", "expected an integer")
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_input_is_cut_to_a_line_with_its_length() {
        let cell = "x".repeat(1_000_000);
        let q = quoted(&cell);
        assert_eq!(q, format!("'{}… (1000000 characters)'", "x".repeat(300)));
        assert_eq!(quoted(&"y".repeat(300)), format!("'{}'", "y".repeat(300)));
        let e = InputError::Invalid {
            file: PathBuf::from("a.toml"),
            location: None,
            key: "name".into(),
            value: q.clone(),
            message: "bad".into(),
        };
        assert_eq!(e.to_string(), format!("a.toml: 'name' = {q}: bad"));
    }

    #[test]
    fn hidden_characters_are_escaped_and_the_rest_is_kept() {
        for c in [
            '\u{1b}', '\n', '\u{7f}', '\u{9b}', '\u{feff}', '\u{200b}', '\u{202e}', '\u{a0}',
        ] {
            assert!(is_hidden_char(c), "{c:?}");
        }
        for c in ['a', ' ', 'é', 'θ', '→', '🤖', '\'', '"', '\\', '\u{301}'] {
            assert!(!is_hidden_char(c), "{c:?}");
        }
        assert_eq!(escape_text("a\u{1b}[2Jb\n"), "a\\u{1b}[2Jb\\n");
        assert_eq!(escape_text("Re\u{301}ne"), "Re\u{301}ne");
        assert_eq!(quoted("x\ty"), "'x\\ty'");
    }

    #[test]
    fn paths_are_quoted_only_when_they_hold_hidden_characters() {
        assert_eq!(show_path(Path::new("tests/a b.toml")), "tests/a b.toml");
        assert_eq!(show_path(Path::new("a\nb.toml")), "\"a\\nb.toml\"");
    }
}
