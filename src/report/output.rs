//! How a command prints: the choice of format, and JSON as the commands print it.

use serde::Serialize;

/// Output format of commands that offer several.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Readable text.
    Text,
    /// One JSON document.
    Json,
    /// CSV with a header row.
    Csv,
}

impl Format {
    /// From the `--json` and `--csv` flags.
    #[must_use]
    pub fn pick(json: bool, csv: bool) -> Self {
        if json {
            Self::Json
        } else if csv {
            Self::Csv
        } else {
            Self::Text
        }
    }
}

/// `value` as pretty JSON with a final newline (`{}` should it ever fail to serialise).
#[must_use]
pub fn pretty<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| "{}".to_string());
    s.push('\n');
    s
}
