//! Reading a `samples` motion: one row of six joint angles (degrees) per sample.
//!
//! Blank lines and lines starting with `#` are skipped. A first row whose fields are all
//! non-numeric is a header. Every other row must hold exactly six finite numbers.

use std::path::Path;

use crate::error::{InputError, Location, read_text};
use crate::model::JOINTS;
use crate::motion::PoseDeg;

/// Reads and checks a motion CSV.
///
/// # Errors
/// The file, line and column of the first bad field, or of a row with the wrong column count.
pub fn read_motion_csv(file: &Path) -> Result<Vec<PoseDeg>, InputError> {
    let text = read_text(file)?;
    parse_motion_csv(file, &text)
}

/// Parses motion CSV text; `file` is used for messages.
///
/// # Errors
/// As [`read_motion_csv`].
pub fn parse_motion_csv(file: &Path, text: &str) -> Result<Vec<PoseDeg>, InputError> {
    let mut rows = Vec::new();
    let mut header_allowed = true;
    for (n, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        let all_text = fields.iter().all(|f| f.trim().parse::<f64>().is_err());
        if header_allowed && all_text {
            header_allowed = false;
            continue;
        }
        header_allowed = false;
        let err = |column: usize, message: String| InputError::Syntax {
            file: file.to_path_buf(),
            location: Some(Location {
                line: n + 1,
                column,
            }),
            message,
        };
        if fields.len() != JOINTS {
            return Err(err(
                1,
                format!(
                    "row has {} columns; each row needs {JOINTS} joint angles θ1..θ6 in degrees",
                    fields.len()
                ),
            ));
        }
        let mut pose = [0.0; JOINTS];
        let mut column = 1;
        for (j, field) in fields.iter().enumerate() {
            let value = field.trim();
            match value.parse::<f64>() {
                Ok(v) if v.is_finite() => pose[j] = v,
                Ok(_) => {
                    return Err(err(
                        column,
                        format!("θ{} = '{value}' must be a finite number", j + 1),
                    ));
                }
                Err(_) => {
                    return Err(err(
                        column,
                        format!("θ{} = '{value}' is not a number", j + 1),
                    ));
                }
            }
            column += field.chars().count() + 1;
        }
        rows.push(pose);
    }
    if rows.is_empty() {
        return Err(InputError::Syntax {
            file: file.to_path_buf(),
            location: None,
            message: "no sample rows; a motion CSV needs at least one row of 6 joint angles".into(),
        });
    }
    Ok(rows)
}
