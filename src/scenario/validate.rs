//! From [`RawScenario`] to a checked [`Scenario`]: every rule, every message.

use std::collections::HashSet;
use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;

use crate::error::{InputError, KeySeg, invalid, read_text};
use crate::model::builtin::{BUILTIN_MODELS, builtin_model};
use crate::model::robot_file::parse_robot_model;
use crate::model::{JOINTS, RobotModel};
use crate::motion::{Motion, PoseDeg};
use crate::scenario::csv::read_motion_csv;
use crate::scenario::raw::{RawMotion, RawRobot, RawRobotRef, RawScenario};
use crate::scenario::{DelayedRobot, Robot, Scenario};

/// Parses and validates scenario text read from `file` (used for messages and relative paths).
///
/// # Errors
/// TOML syntax and type errors with line and column; semantic errors naming key and value.
pub fn parse_scenario(file: &Path, source: &str) -> Result<Scenario, InputError> {
    let raw: RawScenario =
        toml::from_str(source).map_err(|e| InputError::from_toml(file, source, &e))?;
    Validator { file, source }.scenario(raw)
}

struct Validator<'a> {
    file: &'a Path,
    source: &'a str,
}

fn fmt_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", items.join(", "))
}

impl Validator<'_> {
    fn bad(
        &self,
        path: &[KeySeg<'_>],
        value: impl std::fmt::Display,
        message: impl Into<String>,
    ) -> InputError {
        invalid(self.file, self.source, path, value, message)
    }

    fn scenario(&self, raw: RawScenario) -> Result<Scenario, InputError> {
        if raw.name.trim().is_empty() {
            return Err(self.bad(&[KeySeg::Key("name")], "''", "a scenario needs a name"));
        }
        let samples = usize::try_from(raw.samples)
            .ok()
            .filter(|&s| (1..=1_000_000).contains(&s))
            .ok_or_else(|| {
                self.bad(
                    &[KeySeg::Key("samples")],
                    raw.samples,
                    "must be a whole number of samples from 1 to 1000000",
                )
            })?;
        if !raw.margin_mm.is_finite() || raw.margin_mm < 0.0 {
            return Err(self.bad(
                &[KeySeg::Key("margin_mm")],
                raw.margin_mm,
                "must be a finite number >= 0",
            ));
        }
        let max_delay = match raw.max_delay {
            None => samples.saturating_mul(3),
            Some(d) => usize::try_from(d)
                .ok()
                .filter(|&d| d <= 10_000_000)
                .ok_or_else(|| {
                    self.bad(
                        &[KeySeg::Key("max_delay")],
                        d,
                        "must be a whole number of samples from 0 to 10000000",
                    )
                })?,
        };
        if raw.robot.len() < 2 {
            let count = match raw.robot.len() {
                1 => "1 [[robot]] table".to_string(),
                n => format!("{n} [[robot]] tables"),
            };
            return Err(self.bad(
                &[KeySeg::Key("robot")],
                count,
                "a scenario needs at least two robots",
            ));
        }
        let mut names = HashSet::new();
        let mut robots = Vec::with_capacity(raw.robot.len());
        for (i, r) in raw.robot.iter().enumerate() {
            if !names.insert(r.name.trim().to_string()) {
                return Err(self.bad(
                    &[KeySeg::Key("robot"), KeySeg::Index(i), KeySeg::Key("name")],
                    format!("'{}'", r.name),
                    "duplicate robot name; every robot needs its own",
                ));
            }
            robots.push(self.robot(i, r, samples)?);
        }
        let auto = |name: &str| name == "auto" && !robots.iter().any(|r: &Robot| r.name == "auto");
        let delayed_robot = match &raw.delayed_robot {
            None => DelayedRobot::Auto,
            Some(RawRobotRef::Name(name)) if auto(name) => DelayedRobot::Auto,
            Some(RawRobotRef::Index(n)) => usize::try_from(*n)
                .ok()
                .filter(|&n| (1..=robots.len()).contains(&n))
                .map(|n| DelayedRobot::Fixed(n - 1))
                .ok_or_else(|| {
                    self.bad(
                        &[KeySeg::Key("delayed_robot")],
                        n,
                        format!(
                            "must be a robot number from 1 to {} or a robot name",
                            robots.len()
                        ),
                    )
                })?,
            Some(RawRobotRef::Name(name)) => robots
                .iter()
                .position(|r: &Robot| r.name == *name)
                .map(DelayedRobot::Fixed)
                .ok_or_else(|| {
                    let known: Vec<&str> = robots.iter().map(|r| r.name.as_str()).collect();
                    self.bad(
                        &[KeySeg::Key("delayed_robot")],
                        format!("'{name}'"),
                        format!("no robot has that name; robots are {known:?}"),
                    )
                })?,
        };
        let substeps = match raw.substeps {
            None => 0,
            Some(n) => usize::try_from(n).ok().filter(|&n| n <= 100).ok_or_else(|| {
                self.bad(&[KeySeg::Key("substeps")], n, "must be a whole number of extra instants per sampling period, from 0 to 100")
            })?,
        };
        Ok(Scenario {
            name: raw.name,
            samples,
            margin_mm: raw.margin_mm,
            delayed_robot,
            substeps,
            max_delay,
            robots,
            source: Some(self.file.to_path_buf()),
        })
    }

    fn robot(&self, i: usize, r: &RawRobot, samples: usize) -> Result<Robot, InputError> {
        let at = |key: &'static str| [KeySeg::Key("robot"), KeySeg::Index(i), KeySeg::Key(key)];
        if r.name.trim().is_empty() {
            return Err(self.bad(&at("name"), "''", "a robot needs a name"));
        }
        let model = self.model(&at("model"), &r.model)?;
        if r.base_mm.len() != 3 {
            return Err(self.bad(
                &at("base_mm"),
                fmt_list(&r.base_mm),
                format!("needs 3 values (x, y, z), found {}", r.base_mm.len()),
            ));
        }
        if r.base_mm.iter().any(|v| !v.is_finite()) {
            return Err(self.bad(
                &at("base_mm"),
                fmt_list(&r.base_mm),
                "coordinates must be finite numbers",
            ));
        }
        let base_yaw_deg = r.base_yaw_deg.unwrap_or(0.0);
        if !base_yaw_deg.is_finite() {
            return Err(self.bad(&at("base_yaw_deg"), base_yaw_deg, "must be a finite number"));
        }
        let motion = self.motion(i, &r.motion, samples)?;
        Ok(Robot {
            name: r.name.clone(),
            model_ref: r.model.clone(),
            model,
            base_mm: Vector3::new(r.base_mm[0], r.base_mm[1], r.base_mm[2]),
            base_yaw_deg,
            motion,
        })
    }

    fn model(&self, path: &[KeySeg<'_>], name: &str) -> Result<Arc<RobotModel>, InputError> {
        if let Some(model) = builtin_model(name) {
            return model.map(Arc::new);
        }
        let looks_like_path = name.ends_with(".toml") || name.contains('/') || name.contains('\\');
        if !looks_like_path {
            return Err(self.bad(path, format!("'{name}'"), format!(
                "unknown model; built-in models are {BUILTIN_MODELS:?}, or give a path to a model file (relative to this scenario)"
            )));
        }
        let file = self.relative(name);
        if !file.is_file() {
            return Err(self.bad(
                path,
                format!("'{name}'"),
                format!("model file {} does not exist", file.display()),
            ));
        }
        let text = read_text(&file)?;
        parse_robot_model(&file, &text).map(Arc::new)
    }

    fn relative(&self, p: &str) -> std::path::PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        self.file
            .parent()
            .map_or_else(|| p.to_path_buf(), |dir| dir.join(p))
    }

    fn pose(
        &self,
        path: &[KeySeg<'_>],
        values: Option<&Vec<f64>>,
        kind: &str,
    ) -> Result<PoseDeg, InputError> {
        let Some(values) = values else {
            return Err(self.bad(path, "(missing)", format!("a {kind} motion needs this key")));
        };
        if values.len() != JOINTS {
            return Err(self.bad(
                path,
                fmt_list(values),
                format!(
                    "needs {JOINTS} joint angles (θ1..θ6), found {}",
                    values.len()
                ),
            ));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(self.bad(
                path,
                fmt_list(values),
                "joint angles must be finite numbers",
            ));
        }
        let mut pose = [0.0; JOINTS];
        pose.copy_from_slice(values);
        Ok(pose)
    }

    fn motion(&self, i: usize, m: &RawMotion, samples: usize) -> Result<Motion, InputError> {
        let at = |key: &'static str| {
            [
                KeySeg::Key("robot"),
                KeySeg::Index(i),
                KeySeg::Key("motion"),
                KeySeg::Key(key),
            ]
        };
        // The keys a kind does not use, with their values as given (for the message).
        let unused = |keys: &[(&'static str, Option<String>)]| -> Result<(), InputError> {
            match keys
                .iter()
                .find_map(|(key, value)| value.as_ref().map(|v| (key, v)))
            {
                Some((key, value)) => Err(self.bad(
                    &at(key),
                    value,
                    format!(
                        "is not used by a '{}' motion; remove it or change 'kind'",
                        m.kind
                    ),
                )),
                None => Ok(()),
            }
        };
        let from_given = m.from_deg.as_deref().map(fmt_list);
        let to_given = m.to_deg.as_deref().map(fmt_list);
        let coefficients_given = m.coefficients.as_ref().map(|rows| {
            let rows: Vec<String> = rows.iter().map(|r| fmt_list(r)).collect();
            format!("[{}]", rows.join(", "))
        });
        let csv_given = m.csv.as_ref().map(|c| format!("'{c}'"));
        match m.kind.as_str() {
            "cubic" => {
                unused(&[("coefficients", coefficients_given), ("csv", csv_given)])?;
                Ok(Motion::Cubic {
                    from_deg: self.pose(&at("from_deg"), m.from_deg.as_ref(), "cubic")?,
                    to_deg: self.pose(&at("to_deg"), m.to_deg.as_ref(), "cubic")?,
                    samples,
                })
            }
            "polynomial" => {
                unused(&[
                    ("from_deg", from_given),
                    ("to_deg", to_given),
                    ("csv", csv_given),
                ])?;
                let Some(rows) = &m.coefficients else {
                    return Err(self.bad(
                        &at("coefficients"),
                        "(missing)",
                        "a polynomial motion needs [[c0, c1, c2, c3], ...] for 6 joints",
                    ));
                };
                if rows.len() != JOINTS {
                    return Err(self.bad(
                        &at("coefficients"),
                        format!("{} rows", rows.len()),
                        format!("needs {JOINTS} rows of [c0, c1, c2, c3], one per joint"),
                    ));
                }
                let mut coefficients = [[0.0; 4]; JOINTS];
                for (j, row) in rows.iter().enumerate() {
                    let path = [
                        KeySeg::Key("robot"),
                        KeySeg::Index(i),
                        KeySeg::Key("motion"),
                        KeySeg::Key("coefficients"),
                        KeySeg::Index(j),
                    ];
                    if row.len() != 4 {
                        return Err(self.bad(
                            &path,
                            fmt_list(row),
                            format!(
                                "joint {} needs 4 coefficients [c0, c1, c2, c3], found {}",
                                j + 1,
                                row.len()
                            ),
                        ));
                    }
                    if row.iter().any(|v| !v.is_finite()) {
                        return Err(self.bad(
                            &path,
                            fmt_list(row),
                            "coefficients must be finite numbers",
                        ));
                    }
                    coefficients[j].copy_from_slice(row);
                }
                Ok(Motion::Polynomial {
                    coefficients,
                    samples,
                })
            }
            "samples" => {
                unused(&[
                    ("from_deg", from_given),
                    ("to_deg", to_given),
                    ("coefficients", coefficients_given),
                ])?;
                let Some(csv) = &m.csv else {
                    return Err(self.bad(
                        &at("kind"),
                        "'samples'",
                        "a samples motion needs csv = \"path\"",
                    ));
                };
                let file = self.relative(csv);
                if !file.is_file() {
                    return Err(self.bad(
                        &at("csv"),
                        format!("'{csv}'"),
                        format!("CSV file {} does not exist", file.display()),
                    ));
                }
                let rows = read_motion_csv(&file)?;
                Ok(Motion::Samples {
                    csv: csv.into(),
                    rows,
                })
            }
            other => Err(self.bad(
                &at("kind"),
                format!("'{other}'"),
                "unknown motion kind; use 'cubic', 'polynomial' or 'samples'",
            )),
        }
    }
}
