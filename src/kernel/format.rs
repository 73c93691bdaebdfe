//! Numbers and raw text made printable: one number formatter ([`format_number`]: compact,
//! never `-0`, exponent form for huge and tiny numbers), and text with every character a
//! terminal would not show escaped.
//!
//! The ground floor's formatters: every layer above reaches them here, by this one path.

/// A number as people read it, in messages, reports, the app and the files the editor writes:
/// at most 9 decimals, trailing zeros trimmed, never `-0` (`150`, `0.3`, `-0.00144`); in
/// exponent form outside [1e-6, 1e16) in size, with the same at most 9 decimals (`1e308`,
/// `-1.797e308`, `1.5e-7`, not 309 digits or a tiny number rounded to `0`). Not finite: `inf`,
/// `-inf`, `NaN`.
#[must_use]
pub fn format_number(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-6..1e16).contains(&x.abs()) {
        let s = format!("{x:.9e}");
        return match s.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim_decimals(mantissa)),
            None => s,
        };
    }
    let s = format!("{x:.9}");
    match trim_decimals(&s) {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

/// `text` without trailing zeros after its decimal point, nor a bare point.
fn trim_decimals(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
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

/// A list of numbers for messages, each by [`format_number`]: `[1, 2.5, 1e308]`.
#[must_use]
pub fn format_numbers(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&x| format_number(x)).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_compact_and_never_minus_zero() {
        assert_eq!(format_number(150.0), "150");
        assert_eq!(format_number(0.1 + 0.2), "0.3");
        assert_eq!(format_number(-0.00144), "-0.00144");
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(1e-6), "0.000001");
        assert_eq!(format_number(123_456.123_456_789_9), "123456.12345679");
    }

    #[test]
    fn huge_and_tiny_numbers_print_in_exponent_form() {
        assert_eq!(format_number(1e308), "1e308");
        assert_eq!(format_number(-1.797e308), "-1.797e308");
        assert_eq!(format_number(1e16), "1e16");
        assert_eq!(format_number(9_999_999_999_999_998.0), "9999999999999998");
        assert_eq!(format_number(100_000.0), "100000");
        assert_eq!(format_number(-0.5), "-0.5");
        assert_eq!(format_number(1e-9), "1e-9");
        assert_eq!(format_number(-1.5e-7), "-1.5e-7");
        assert_eq!(format_number(1.234_567_890_123e-7), "1.23456789e-7");
        assert_eq!(
            format_numbers(&[0.0, f64::NEG_INFINITY, f64::NAN]),
            "[0, -inf, NaN]"
        );
    }
}
