//! Reading a `samples` motion: one row of joint angles (degrees, one per joint of the model) per sample.
//!
//! Read with the `csv` crate: fields may be quoted, lines may end in CRLF, a UTF-8 byte-order
//! mark at the start is skipped. Lines starting with `#` (after any spaces) and blank lines are
//! skipped. The first row is a header when none of its cells is a number (`theta1,theta2,…`);
//! a first row that mixes numbers and text is refused, since it is more likely a sample with a
//! typo than a header. Every other row must hold exactly six finite angles within
//! [`MOTION_ANGLE_DEG`], and there are at most [`MAX_CSV_ROWS`] rows (a motion of at most
//! [`crate::input::limits::SAMPLES`] samples).

use std::path::Path;

use crate::input::error::{InputError, quoted};
use crate::input::file_read::read_text;
use crate::input::limits::{MAX_CSV_ROWS, MOTION_ANGLE_DEG, SAMPLES};
use crate::input::motion::PoseDeg;
use crate::input::toml_span::Location;

/// Reads and checks a motion CSV.
///
/// # Errors
/// The file, line and column of the first bad field, or of a row with the wrong column count.
pub fn read_motion_csv(file: &Path, joints: usize) -> Result<Vec<PoseDeg>, InputError> {
    let text = read_text(file)?;
    parse_motion_csv(file, &text, joints)
}

/// The reader every motion CSV goes through: no header assumed, rows of any length, `#`
/// comments, cells trimmed.
pub(crate) fn motion_csv_reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes())
}

/// Parses motion CSV text; `file` is used for messages.
///
/// # Errors
/// As [`read_motion_csv`].
pub fn parse_motion_csv(
    file: &Path,
    text: &str,
    joints: usize,
) -> Result<Vec<PoseDeg>, InputError> {
    let syntax = |location: Option<Location>, message: String| InputError::Syntax {
        file: file.to_path_buf(),
        location,
        message,
    };
    let mut reader = motion_csv_reader(text);
    let mut rows = Vec::new();
    let mut first = true;
    for record in reader.records() {
        let record = record.map_err(|e| {
            let location = e
                .position()
                .map(|p| field_location(text, usize::try_from(p.byte()).unwrap_or(usize::MAX), 0));
            syntax(location, e.to_string())
        })?;
        // The reader's own line numbers miscount CRLF files; lines are counted from the
        // byte offset instead, when a message needs one.
        let start = record_start(&record);
        // Blank lines, and comment lines indented by spaces.
        if is_blank_or_comment(&record) {
            continue;
        }
        let numbers: Vec<Option<f64>> = record.iter().map(|f| f.parse::<f64>().ok()).collect();
        let at = |field: usize| Some(field_location(text, start, field));
        let first_data_row = first;
        if first {
            first = false;
            if numbers.iter().all(Option::is_none) {
                continue; // a header
            }
        }
        if record.len() != joints {
            return Err(syntax(
                at(0),
                format!(
                    "row has {} columns; each row needs {joints} joint angles θ1..θ{joints} in degrees",
                    record.len()
                ),
            ));
        }
        let mut pose = PoseDeg::zeros(joints);
        for (j, (cell, value)) in record.iter().zip(&numbers).enumerate() {
            match *value {
                Some(v) if MOTION_ANGLE_DEG.contains(v) => pose[j] = v,
                Some(v) if v.is_finite() => {
                    return Err(syntax(
                        at(j),
                        format!(
                            "θ{} = {} must be {}",
                            j + 1,
                            quoted(cell),
                            MOTION_ANGLE_DEG.describe()
                        ),
                    ));
                }
                Some(_) => {
                    return Err(syntax(
                        at(j),
                        format!("θ{} = {} must be a finite number", j + 1, quoted(cell)),
                    ));
                }
                None => {
                    let hint = if rows.is_empty() && first_data_row {
                        " (a first row is a header only when none of its cells is a number)"
                    } else {
                        ""
                    };
                    return Err(syntax(
                        at(j),
                        format!("θ{} = {} is not a number{hint}", j + 1, quoted(cell)),
                    ));
                }
            }
        }
        if rows.len() == MAX_CSV_ROWS {
            return Err(syntax(
                at(0),
                format!(
                    "more than {MAX_CSV_ROWS} sample rows; a motion has at most {} samples \
                     (T), so at most {MAX_CSV_ROWS} rows",
                    SAMPLES.max
                ),
            ));
        }
        rows.push(pose);
    }
    if rows.is_empty() {
        return Err(syntax(
            None,
            "no sample rows; a motion CSV needs at least one row of 6 joint angles".into(),
        ));
    }
    Ok(rows)
}

/// Line and column (in characters) where field `field` of the record the reader placed at byte
/// `start` begins, counting the spaces before it as the field's, and following quoted fields
/// across commas and line breaks.
pub(crate) fn field_location(text: &str, start: usize, field: usize) -> Location {
    let start = start.min(text.len());
    let line = text
        .as_bytes()
        .get(..start)
        .map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
        + 1;
    let rest = text.get(start..).unwrap_or("");
    let rest = if start == 0 {
        rest.strip_prefix('\u{feff}').unwrap_or(rest)
    } else {
        rest
    };
    // The reader's position can be that of comment or blank lines it skipped before the
    // record: step over them.
    let mut line = line;
    let mut rest = rest;
    loop {
        let trimmed = rest.trim_start_matches([' ', '\t']);
        let skip =
            trimmed.starts_with('#') || trimmed.starts_with('\n') || trimmed.starts_with("\r\n");
        match rest.find('\n') {
            Some(end) if skip => {
                rest = rest.get(end + 1..).unwrap_or("");
                line += 1;
            }
            _ => break,
        }
    }
    let mut column = 1;
    let mut index = 0;
    let mut in_quotes = false;
    for c in rest.chars() {
        if index == field {
            break;
        }
        match c {
            '"' => in_quotes = !in_quotes,
            ',' if !in_quotes => index += 1,
            '\n' if !in_quotes => break,
            _ => {}
        }
        if c == '\n' {
            line += 1;
            column = 1;
        } else {
            column += 1;
        }
    }
    Location { line, column }
}

/// A record's byte offset in its file (the reader's own line numbers miscount CRLF files).
pub(crate) fn record_start(record: &csv::StringRecord) -> usize {
    record
        .position()
        .map_or(0, |p| usize::try_from(p.byte()).unwrap_or(usize::MAX))
}

/// Whether a record is a blank line or a comment line (indented by spaces or not).
pub(crate) fn is_blank_or_comment(record: &csv::StringRecord) -> bool {
    record.len() == 1
        && record
            .get(0)
            .is_some_and(|f| f.is_empty() || f.starts_with('#'))
}
