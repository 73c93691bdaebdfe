//! Numbers as text: compact, exact to 9 decimals, never `-0`.
//!
//! The ground floor's one formatter, for messages of the file readers and the limits as well as
//! for [`crate::text`], which re-exports it.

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
