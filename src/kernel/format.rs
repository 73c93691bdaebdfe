//! Numbers and raw text made printable: compact numbers (never `-0`), numbers for messages,
//! and text with every character a terminal would not show escaped.
//!
//! The ground floor's formatters, for the file readers' messages and the limits as well as for
//! [`crate::report::text`], which re-exports [`format_number`].

/// Formats a number compactly: at most 9 decimals, trailing zeros trimmed, never `-0`.
#[must_use]
pub fn format_number(x: f64) -> String {
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Whether `c` would not show as itself in a terminal line: a control character (C0, DEL, C1,
/// so every escape sequence), any space but the plain one (a tab, a no-break space, a line or
/// paragraph separator), or an invisible format character
/// (a byte-order mark, a zero-width space, a bidirectional override). Decided by the standard
/// library's own tables (`str::escape_debug` for what prints, `char::is_whitespace` for spaces
/// other than the plain one, such as a no-break space).
#[must_use]
pub fn is_hidden_char(c: char) -> bool {
    match c {
        ' ' | '\'' | '"' | '\\' => false,
        _ => {
            // `str::escape_debug` escapes what does not print, but leaves combining marks
            // after a base character alone (a name in NFD is not hidden text).
            let mut pair = String::with_capacity(8);
            pair.push('a');
            pair.push(c);
            c.is_control() || c.is_whitespace() || pair.escape_debug().nth(2).is_some()
        }
    }
}

/// `text` with every hidden character ([`is_hidden_char`]) written as a visible escape
/// (`\n`, `\u{1b}`, `\u{feff}`); other text unchanged.
#[must_use]
pub fn escape_text(text: &str) -> String {
    if !text.chars().any(is_hidden_char) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if is_hidden_char(c) {
            match c {
                '\n' => out.push_str("\\n"),
                '\r' => out.push_str("\\r"),
                '\t' => out.push_str("\\t"),
                _ => out.push_str(&format!("\\u{{{:x}}}", u32::from(c))),
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// A number for messages: as written for everyday sizes, in exponent form for huge or tiny
/// ones (`1e308`, not 309 digits).
#[must_use]
pub fn fmt_number(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-6..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A list of numbers for messages: `[1, 2.5, 1e308]`.
#[must_use]
pub fn fmt_numbers(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&x| fmt_number(x)).collect();
    format!("[{}]", items.join(", "))
}
