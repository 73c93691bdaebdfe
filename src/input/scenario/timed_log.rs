//! Timed logs: motion CSVs with a time column and joints named in the header.
//!
//! `time_column = "t"` names the column of times (seconds); the other columns are matched to
//! the model's joint names ([`RobotModel::joint_names`]) in any order, and columns that are
//! neither are ignored, with a warning. Times must increase strictly (a repeated or earlier
//! time is an error naming its line). The log is resampled to the scenario's `period_s` by
//! linear interpolation between rows, with a warning, unless its rows already fall on that
//! period. `rest_speed_deg_s` marks the samples where every joint moves slower than that (over
//! the periods on both sides) as rest points, where the robot may be held.

use std::path::Path;

use crate::input::error::{InputError, quoted};
use crate::input::file_read::read_text;
use crate::input::limits::{MAX_CSV_ROWS, MOTION_ANGLE_DEG};
use crate::input::model::RobotModel;
use crate::input::motion::{PoseDeg, to_f64};
use crate::input::scenario::csv::{field_location, is_blank_or_comment, record_start};
use crate::input::toml_span::Location;

impl RobotModel {
    /// The joints' names as logs and exports write them (the model's own: `joint1..jointN`
    /// for DH models unless the file names them, the URDF's names otherwise).
    #[must_use]
    pub fn joint_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| j.name.clone()).collect()
    }
}

/// A log read and resampled.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedLog {
    /// One pose per sample of `period_s`.
    pub rows: Vec<PoseDeg>,
    /// What was done to it (ignored columns, resampling), in words.
    pub warnings: Vec<String>,
}

/// Reads a timed log: `names` are the joint names, `time_column` the time column's name.
///
/// # Errors
/// A missing joint column, a bad number, a time that does not increase (with its line).
pub fn read_timed_log(
    file: &Path,
    names: &[String],
    time_column: &str,
    period_s: f64,
) -> Result<TimedLog, InputError> {
    let text = read_text(file)?;
    parse_timed_log(file, &text, names, time_column, period_s)
}

/// As [`read_timed_log`], from text.
///
/// The work is linear in the log's size: a row's line is worked out only for a message.
///
/// # Errors
/// As [`read_timed_log`].
pub fn parse_timed_log(
    file: &Path,
    text: &str,
    names: &[String],
    time_column: &str,
    period_s: f64,
) -> Result<TimedLog, InputError> {
    let cx = LogCx {
        file,
        text,
        names,
        time_column,
    };
    let mut reader = crate::input::scenario::csv::motion_csv_reader(text);
    let mut header: Option<Header> = None;
    let mut warnings = Vec::new();
    // Each row's time and the byte where its record starts (its line, for messages).
    let mut times: Vec<(f64, usize)> = Vec::new();
    let mut poses: Vec<PoseDeg> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| cx.syntax(None, e.to_string()))?;
        let start = record_start(&record);
        if is_blank_or_comment(&record) {
            continue;
        }
        let Some(columns) = &header else {
            let (columns, warning) = cx.header(&record, start)?;
            warnings.extend(warning);
            header = Some(columns);
            continue;
        };
        let (t, pose) = cx.row(&record, start, columns, times.last().copied())?;
        if poses.len() == MAX_CSV_ROWS {
            return Err(cx.syntax(
                Some(cx.at(start, 0)),
                format!("more than {MAX_CSV_ROWS} rows"),
            ));
        }
        times.push((t, start));
        poses.push(pose);
    }
    cx.resample(&times, poses, period_s, warnings)
}

/// The joint columns (in the order of the model's joints) and the time column.
type Header = (Vec<usize>, usize);

/// What a timed log's messages need.
struct LogCx<'a> {
    file: &'a Path,
    text: &'a str,
    names: &'a [String],
    time_column: &'a str,
}

impl LogCx<'_> {
    fn syntax(&self, location: Option<Location>, message: String) -> InputError {
        InputError::Syntax {
            file: self.file.to_path_buf(),
            location,
            message,
        }
    }

    /// Where field `field` of the record starting at byte `start` is (for messages only: it
    /// counts the lines before it).
    fn at(&self, start: usize, field: usize) -> Location {
        field_location(self.text, start, field)
    }

    /// The header: which column holds each joint and which the times, and a warning naming the
    /// columns that are neither. A column name given twice (ignoring case) for a joint or the
    /// time is refused as ambiguous: the log would not say which of them drives the joint.
    fn header(
        &self,
        record: &csv::StringRecord,
        start: usize,
    ) -> Result<(Header, Option<String>), InputError> {
        let cells: Vec<String> = record.iter().map(str::to_lowercase).collect();
        let find = |name: &str| -> Result<Option<usize>, InputError> {
            let name = name.to_lowercase();
            let mut hits = cells.iter().enumerate().filter(|(_, c)| **c == name);
            let first = hits.next().map(|(i, _)| i);
            if let Some((second, _)) = hits.next() {
                return Err(self.syntax(
                    Some(self.at(start, second)),
                    format!(
                        "the header has two columns named {} (columns {} and {}); which one \
                         is meant is ambiguous, so give each column its own name",
                        quoted(record.get(second).unwrap_or("")),
                        first.map_or(0, |f| f + 1),
                        second + 1
                    ),
                ));
            }
            Ok(first)
        };
        let Some(time) = find(self.time_column)? else {
            return Err(self.syntax(
                Some(self.at(start, 0)),
                format!(
                    "the header has no time column {}; columns are [{}]",
                    quoted(self.time_column),
                    quote_all(record.iter())
                ),
            ));
        };
        let mut columns = Vec::with_capacity(self.names.len());
        for name in self.names {
            let Some(c) = find(name)? else {
                return Err(self.syntax(
                    Some(self.at(start, 0)),
                    format!(
                        "the header has no column for joint {}; columns are [{}] and the \
                         model's joints are [{}]",
                        quoted(name),
                        quote_all(record.iter()),
                        quote_all(self.names.iter().map(String::as_str))
                    ),
                ));
            };
            columns.push(c);
        }
        let extra: Vec<&str> = record
            .iter()
            .enumerate()
            .filter(|(c, _)| *c != time && !columns.contains(c))
            .map(|(_, name)| name)
            .collect();
        let warning = (!extra.is_empty()).then(|| {
            format!(
                "{}: columns [{}] are not joints of the model; ignored",
                self.file.display(),
                quote_all(extra.into_iter())
            )
        });
        Ok(((columns, time), warning))
    }

    /// One row's time and pose; `before` is the previous row's time and start.
    fn row(
        &self,
        record: &csv::StringRecord,
        start: usize,
        (columns, time): &Header,
        before: Option<(f64, usize)>,
    ) -> Result<(f64, PoseDeg), InputError> {
        let number = |c: usize, what: &str| -> Result<f64, InputError> {
            let cell = record.get(c).unwrap_or("");
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.syntax(
                    Some(self.at(start, c)),
                    format!("{what} = {} is not a finite number", quoted(cell)),
                )),
            }
        };
        let t = number(*time, self.time_column)?;
        if let Some((before, before_start)) = before
            && t <= before
        {
            let how = if t == before { "repeats" } else { "is before" };
            return Err(self.syntax(
                Some(self.at(start, *time)),
                format!(
                    "time {} {how} the time {} of line {}; times must increase from row to row",
                    crate::kernel::format::format_number(t),
                    crate::kernel::format::format_number(before),
                    self.at(before_start, 0).line
                ),
            ));
        }
        let mut pose = PoseDeg::zeros(self.names.len());
        for (j, (&c, name)) in columns.iter().zip(self.names).enumerate() {
            let v = number(c, name)?;
            if !MOTION_ANGLE_DEG.contains(v) {
                return Err(self.syntax(
                    Some(self.at(start, c)),
                    format!(
                        "{name} = {} must be {}",
                        crate::kernel::format::format_number(v),
                        MOTION_ANGLE_DEG.describe()
                    ),
                ));
            }
            pose[j] = v;
        }
        Ok((t, pose))
    }

    /// The rows at `period_s`: as they are when they already fall on it, else interpolated
    /// linearly between rows (with a warning).
    fn resample(
        &self,
        times: &[(f64, usize)],
        poses: Vec<PoseDeg>,
        period_s: f64,
        mut warnings: Vec<String>,
    ) -> Result<TimedLog, InputError> {
        let (Some(&(t0, _)), Some(&(t_end, _))) = (times.first(), times.last()) else {
            return Err(self.syntax(
                None,
                "no sample rows; a timed log needs a header and at least one row".into(),
            ));
        };
        let on_period = times.iter().enumerate().all(|(k, (t, _))| {
            (t - (t0 + to_f64(k) * period_s)).abs() <= 1e-9 * period_s.max(t.abs())
        });
        if on_period {
            return Ok(TimedLog {
                rows: poses,
                warnings,
            });
        }
        let span = (t_end - t0) / period_s;
        let last = (span + 1e-9).floor();
        if !(0.0..=to_f64(MAX_CSV_ROWS - 1)).contains(&last) {
            return Err(self.syntax(
                None,
                format!(
                    "the log spans {} s, more than {} samples of period_s",
                    crate::kernel::format::format_number(t_end - t0),
                    MAX_CSV_ROWS - 1
                ),
            ));
        }
        let count = float_to_count(last) + 1;
        let mut rows = Vec::with_capacity(count);
        let mut row = 0;
        for k in 0..count {
            let t = t0 + to_f64(k) * period_s;
            while row + 2 < times.len() && times.get(row + 1).is_some_and(|(u, _)| *u <= t) {
                row += 1;
            }
            let (Some(&(ta, _)), Some(a)) = (times.get(row), poses.get(row)) else {
                break;
            };
            let pose = match (times.get(row + 1), poses.get(row + 1)) {
                (Some(&(tb, _)), Some(b)) if t > ta => {
                    let f = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
                    PoseDeg::from_fn(a.len(), |j| a[j] + (b[j] - a[j]) * f)
                }
                _ => *a,
            };
            rows.push(pose);
        }
        warnings.push(format!(
            "{}: resampled from {} rows over {} s to {} samples of period_s = {} s (linear \
             between rows)",
            self.file.display(),
            poses.len(),
            crate::kernel::format::format_number(t_end - t0),
            rows.len(),
            crate::kernel::format::format_number(period_s)
        ));
        Ok(TimedLog { rows, warnings })
    }
}

/// The samples (other than the start and end) where every joint moves slower than
/// `rest_speed_deg_s` over the sampling periods on both sides.
#[must_use]
pub fn rest_samples(rows: &[PoseDeg], period_s: f64, rest_speed_deg_s: f64) -> Vec<usize> {
    let slow = |a: &PoseDeg, b: &PoseDeg| {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| (y - x).abs() / period_s < rest_speed_deg_s)
    };
    (1..rows.len().saturating_sub(1))
        .filter(|&s| match (rows.get(s - 1), rows.get(s), rows.get(s + 1)) {
            (Some(a), Some(b), Some(c)) => slow(a, b) && slow(b, c),
            _ => false,
        })
        .collect()
}

fn quote_all<'a>(cells: impl Iterator<Item = &'a str>) -> String {
    cells.map(quoted).collect::<Vec<_>>().join(", ")
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn float_to_count(x: f64) -> usize {
    x as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        vec!["joint1".into(), "joint2".into()]
    }

    #[test]
    fn columns_in_any_order_and_an_extra_one_warned() {
        let text = "t,joint2,extra,joint1\n0,1,9,10\n0.1,2,9,20\n0.2,3,9,30\n";
        let log = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.1).unwrap();
        assert_eq!(log.rows.len(), 3);
        assert_eq!(log.rows[2].as_slice(), &[30.0, 3.0]);
        assert_eq!(log.warnings.len(), 1);
        assert!(log.warnings[0].contains("'extra'"));
    }

    #[test]
    fn a_log_at_another_rate_is_resampled_linearly() {
        // 0.1 s rows read at 0.05 s: the midpoints are the means of their neighbours.
        let text = "t,joint1,joint2\n0,0,0\n0.1,10,-10\n0.2,30,0\n";
        let log = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.05).unwrap();
        assert_eq!(log.rows.len(), 5);
        assert!((log.rows[1][0] - 5.0).abs() < 1e-9);
        assert!((log.rows[3][0] - 20.0).abs() < 1e-9);
        assert!((log.rows[3][1] + 5.0).abs() < 1e-9);
        assert!(log.warnings.iter().any(|w| w.contains("resampled")));
    }

    #[test]
    fn a_repeated_time_names_its_line() {
        let text = "t,joint1,joint2\n0,0,0\n0.1,1,1\n0.1,2,2\n";
        let e = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.1).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains(":4:") && m.contains("repeats") && m.contains("line 3"),
            "{m}"
        );
        let text = "t,joint1,joint2\n0,0,0\n0.2,1,1\n0.1,2,2\n";
        let m = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.1)
            .unwrap_err()
            .to_string();
        assert!(m.contains(":4:") && m.contains("is before"), "{m}");
    }

    #[test]
    fn two_columns_of_one_name_are_refused_as_ambiguous() {
        let text = "t,joint1,joint2,JOINT1\n0,0,0,5\n0.1,1,1,6\n";
        let m = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.1)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("log.csv:1:")
                && m.contains("two columns named 'JOINT1'")
                && m.contains("columns 2 and 4")
                && m.contains("ambiguous"),
            "{m}"
        );
        let text = "t,joint1,t,joint2\n0,0,0,5\n";
        let m = parse_timed_log(Path::new("log.csv"), text, &names(), "t", 0.1)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("two columns named 't'") && m.contains("columns 1 and 3"),
            "{m}"
        );
    }

    #[test]
    fn a_huge_bad_cell_is_quoted_cut_to_a_line() {
        let cell = "9".repeat(400) + "x";
        let text = format!("t,joint1,joint2\n0,{cell},0\n");
        let m = parse_timed_log(Path::new("log.csv"), &text, &names(), "t", 0.1)
            .unwrap_err()
            .to_string();
        assert_eq!(
            m,
            format!(
                "log.csv:2:3: joint1 = '{}… (401 characters)' is not a finite number",
                "9".repeat(300)
            )
        );
    }

    #[test]
    fn rest_points_are_where_every_joint_is_slow() {
        let rows: Vec<PoseDeg> = [0.0, 10.0, 10.0, 10.05, 20.0]
            .iter()
            .map(|&v| PoseDeg::from([v, 0.0]))
            .collect();
        // Speeds 100, 0, 0.5, 99.5 deg/s at 0.1 s: sample 2 is slow on both sides.
        assert_eq!(rest_samples(&rows, 0.1, 1.0), vec![2]);
    }
}
