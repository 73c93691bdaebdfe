//! Errors for everything read from disk: scenario files, robot model files and motion CSVs.
//!
//! Every message names the file, and where it can the line and column, the key and the bad value,
//! so that the user knows what to fix without reading the source.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::input::limits::MAX_FILE_BYTES;
pub use crate::kernel::format::{escape_text, fmt_number, fmt_numbers, is_hidden_char};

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
    #[error("{}{}: '{}' = {}: {}", show_path(file), At(*location), escape_text(key), escape_text(value), escape_text(message))]
    Invalid {
        file: PathBuf,
        location: Option<Location>,
        key: String,
        value: String,
        message: String,
    },
}

/// `text` in single quotes, hidden characters escaped: how messages quote a value.
#[must_use]
pub fn quoted(text: &str) -> String {
    format!("'{}'", escape_text(text))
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

/// The display path of the key, value or table header whose span is exactly `span`, if any.
fn key_path_of_span(source: &str, span: std::ops::Range<usize>) -> Option<String> {
    let doc = lenient_document(source)?;
    // A number too large for `toml_edit` was replaced by a `0` where it starts.
    for span in [span.clone(), span.start..span.start + 1] {
        let mut path = Vec::new();
        if span_in_table(doc.as_table(), None, &span, &mut path) && !path.is_empty() {
            return Some(key_path_display(&path));
        }
    }
    None
}

/// The document, for locating keys: when `toml_edit` refuses it only for a number it cannot
/// hold (a whole number beyond 64 bits, which `toml` reads, or a float that overflows), such
/// numbers are replaced by a `0` padded with spaces to the same length, so every other span
/// stays where it was.
fn lenient_document(source: &str) -> Option<toml_edit::Document<String>> {
    if let Ok(doc) = toml_edit::Document::parse(source.to_owned()) {
        return Some(doc);
    }
    toml_edit::Document::parse(neutralise_big_numbers(source)).ok()
}

fn neutralise_big_numbers(source: &str) -> String {
    let bytes = source.as_bytes();
    let mut out = bytes.to_vec();
    let joined = |b: u8| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b':');
    let mut i = 0;
    while i < bytes.len() {
        let at_start = i == 0 || !(joined(bytes[i - 1]) || matches!(bytes[i - 1], b'-' | b'+'));
        let sign = usize::from(matches!(bytes[i], b'+' | b'-'));
        if !(at_start && bytes.get(i + sign).is_some_and(u8::is_ascii_digit)) {
            i += 1;
            continue;
        }
        // The number-like token: digits, '_', '.', and an exponent with its sign.
        let mut end = i + sign;
        while end < bytes.len() {
            let b = bytes[end];
            let exponent_sign =
                matches!(b, b'+' | b'-') && matches!(bytes.get(end - 1), Some(b'e' | b'E'));
            if b.is_ascii_digit() || matches!(b, b'_' | b'.' | b'e' | b'E') || exponent_sign {
                end += 1;
            } else {
                break;
            }
        }
        let alone =
            end >= bytes.len() || !(joined(bytes[end]) || matches!(bytes[end], b'-' | b'+'));
        let token: String = source
            .get(i..end)
            .unwrap_or("")
            .chars()
            .filter(|c| *c != '_')
            .collect();
        let is_float = token.contains(['.', 'e', 'E']);
        let too_big = if is_float {
            token.parse::<f64>().is_ok_and(f64::is_infinite)
        } else {
            token.parse::<i64>().is_err()
        };
        if alone && too_big {
            out[i] = b'0';
            for b in out.iter_mut().take(end).skip(i + 1) {
                *b = b' ';
            }
        }
        i = end.max(i + 1);
    }
    String::from_utf8(out).unwrap_or_else(|_| source.to_string())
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

/// What is wrong with `file` as something to read, if anything: missing, a broken symbolic
/// link, a directory, a FIFO, a device or a socket (only regular files are read, after
/// following symbolic links), or larger than [`MAX_FILE_BYTES`]. Never opens the file, so a
/// FIFO cannot block.
#[must_use]
pub fn file_problem(file: &Path) -> Option<String> {
    match std::fs::metadata(file) {
        Ok(meta) => kind_problem(&meta).or_else(|| size_problem(meta.len())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(file).is_ok() {
                Some("is a symbolic link to a file that does not exist".into())
            } else {
                Some("does not exist".into())
            }
        }
        Err(e) => Some(e.to_string()),
    }
}

/// Why a file of this type is not read, or None for a regular file.
fn kind_problem(meta: &std::fs::Metadata) -> Option<String> {
    let kind = meta.file_type();
    if kind.is_file() {
        return None;
    }
    if kind.is_dir() {
        return Some("is a directory, not a file".into());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        let what = if kind.is_fifo() {
            "a FIFO (named pipe)"
        } else if kind.is_char_device() {
            "a character device"
        } else if kind.is_block_device() {
            "a block device"
        } else if kind.is_socket() {
            "a socket"
        } else {
            "not a regular file"
        };
        if what != "not a regular file" {
            return Some(format!("is {what}, not a regular file"));
        }
    }
    Some("is not a regular file".into())
}

fn size_problem(len: u64) -> Option<String> {
    (len > MAX_FILE_BYTES).then(|| {
        format!(
            "is {len} bytes; files larger than {} MiB are not read",
            MAX_FILE_BYTES / (1024 * 1024)
        )
    })
}

/// Reads a whole text file, mapping failure to [`InputError::Unreadable`].
///
/// Only a regular file is read (after following symbolic links), and at most
/// [`MAX_FILE_BYTES`] of it: a FIFO, a directory or a device is refused before it is opened,
/// the file is opened without blocking and checked again once open (in case it was swapped), and
/// reading stops past the limit.
///
/// # Errors
/// When the file is missing, not a regular file, too large, unreadable or not UTF-8.
pub fn read_text(file: &Path) -> Result<String, InputError> {
    let fail = |reason: String| InputError::Unreadable {
        file: file.to_path_buf(),
        reason,
    };
    let bytes = read_bytes(file)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(bytes.get(..at).unwrap_or_default());
        let l = Location::of_offset(&before, before.len());
        fail(format!(
            "not UTF-8 text: byte 0x{:02x} at line {}, column {} is not valid UTF-8",
            bytes.get(at).copied().unwrap_or(0),
            l.line,
            l.column
        ))
    })
}

/// Reads a whole file's bytes (a mesh), with the checks of [`read_text`].
///
/// # Errors
/// When the file is missing, not a regular file, too large or unreadable.
pub fn read_bytes(file: &Path) -> Result<Vec<u8>, InputError> {
    let fail = |reason: String| InputError::Unreadable {
        file: file.to_path_buf(),
        reason,
    };
    match std::fs::metadata(file) {
        Ok(meta) => {
            if let Some(problem) = kind_problem(&meta).or_else(|| size_problem(meta.len())) {
                return Err(fail(problem));
            }
        }
        Err(e) => {
            let dangling =
                e.kind() == std::io::ErrorKind::NotFound && std::fs::symlink_metadata(file).is_ok();
            return Err(fail(if dangling {
                "is a symbolic link to a file that does not exist".into()
            } else {
                e.to_string()
            }));
        }
    }
    let bytes = read_limited(file).map_err(|e| fail(e.to_string()))?;
    let bytes = match bytes {
        Ok(bytes) => bytes,
        Err(problem) => return Err(fail(problem)),
    };
    Ok(bytes)
}

/// Opens without blocking (a FIFO swapped in after the check cannot hang), re-checks the type
/// of what was opened, and reads at most [`MAX_FILE_BYTES`].
fn read_limited(file: &Path) -> std::io::Result<Result<Vec<u8>, String>> {
    use std::io::Read as _;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let f = options.open(file)?;
    let meta = f.metadata()?;
    if let Some(problem) = kind_problem(&meta).or_else(|| size_problem(meta.len())) {
        return Ok(Err(problem));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if u64::try_from(bytes.len()).unwrap_or(u64::MAX) > MAX_FILE_BYTES {
        return Ok(Err(format!(
            "grew past {} MiB while it was read; files larger than that are not read",
            MAX_FILE_BYTES / (1024 * 1024)
        )));
    }
    Ok(Ok(bytes))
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
    let doc = lenient_document(source)?;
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

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn numbers_beyond_64_bits_are_neutralised_for_locating_keys() {
        let source = "a = 99999999999999999999\nb = [1.0, 1e999]\nc = 1979-05-27\nd = \"12345678901234567890\"\n";
        let patched = neutralise_big_numbers(source);
        assert_eq!(patched.len(), source.len());
        assert!(patched.starts_with("a = 0                   \n"));
        assert!(patched.contains("b = [1.0, 0    ]"));
        assert!(patched.contains("c = 1979-05-27"));
        assert_eq!(
            locate(source, &[KeySeg::Key("b"), KeySeg::Index(1)]),
            Some(Location {
                line: 2,
                column: 11
            })
        );
    }

    #[test]
    fn huge_and_tiny_numbers_print_in_exponent_form() {
        assert_eq!(fmt_number(1e308), "1e308");
        assert_eq!(fmt_number(-1.797e308), "-1.797e308");
        assert_eq!(fmt_number(100_000.0), "100000");
        assert_eq!(fmt_number(-0.5), "-0.5");
        assert_eq!(fmt_number(1e-9), "1e-9");
        assert_eq!(fmt_numbers(&[0.0, f64::NEG_INFINITY]), "[0, -inf]");
    }
}
