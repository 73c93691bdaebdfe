//! Where things are in a TOML document: key paths (`robot[2].motion.from_deg`), the line and
//! column of the value at a path, and the key path of a span that the TOML parser names; and
//! [`Location`], a line and column in any text file.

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

/// The display path of the key, value or table header whose span is exactly `span`, if any.
pub(crate) fn key_path_of_span(source: &str, span: std::ops::Range<usize>) -> Option<String> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
