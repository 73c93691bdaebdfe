//! From [`RawScenario`] to a checked [`Scenario`]: every rule, every message.
//!
//! Every bound comes from [`crate::input::limits`]: a scenario that validates is safe for every
//! command (no coordinate, angle or count that a renderer or a kernel cannot handle).

mod moves;
mod ros2_motion;

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use unicode_normalization::UnicodeNormalization as _;

use crate::input::error::{InputError, invalid, quoted, show_path};
use crate::input::file_read::{file_problem, read_text};
use crate::input::limits::{
    ANGLE_DEG, COEFFICIENT, COORDINATE_MM, MARGIN_MM, MAX_DELAY, MAX_ROBOT_SAMPLES,
    MOTION_ANGLE_DEG, ROBOTS, RealRange, SAMPLES, SUBSTEPS, fmt_values, name_problem,
    polynomial_peak, to_numbers,
};
use crate::input::model::RobotModel;
use crate::input::model::builtin::{BUILTIN_MODELS, builtin_model};
use crate::input::model::robot_file::parse_robot_model;
use crate::input::motion::{Motion, PoseDeg, to_f64};
use crate::input::scenario::csv::read_motion_csv;
use crate::input::scenario::raw::{RawMotion, RawRobot, RawRobotRef, RawScenario};
use crate::input::scenario::{DelayedRobot, Robot, Scenario};
use crate::input::toml_span::KeySeg;
use crate::kernel::format::format_number;

/// Parses and validates scenario text read from `file` (used for messages and relative paths).
///
/// # Errors
/// TOML syntax and type errors with line and column; semantic errors naming key and value.
pub fn parse_scenario(file: &Path, source: &str) -> Result<Scenario, InputError> {
    parse_scenario_in(file, file, source)
}

/// As [`parse_scenario`], with relative model and CSV paths resolved against `base`'s folder
/// instead of `file`'s (the editor, when the text is relative to another file than the one it
/// will be saved as).
///
/// # Errors
/// As [`parse_scenario`].
pub fn parse_scenario_in(file: &Path, base: &Path, source: &str) -> Result<Scenario, InputError> {
    let raw: RawScenario =
        toml::from_str(source).map_err(|e| InputError::from_toml(file, source, &e))?;
    let dir = base.parent().unwrap_or_else(|| Path::new(""));
    let package_paths = raw
        .package_paths
        .iter()
        .flatten()
        .map(|p| dir.join(p))
        .collect();
    Validator {
        file,
        base,
        source,
        models: std::cell::RefCell::default(),
        timing: std::cell::Cell::default(),
        warnings: std::cell::RefCell::default(),
        joint_names: std::cell::RefCell::default(),
        joint_specs: std::cell::RefCell::default(),
        bags: std::cell::RefCell::default(),
        package_paths,
    }
    .scenario(raw)
}

/// The form in which two robot names are compared: NFC-normalised and case-folded, so that
/// `Robot 1`, `robot 1` and `robot 1` written with a decomposed accent are one name.
#[must_use]
pub fn name_key(name: &str) -> String {
    let nfc: String = name.trim().nfc().collect();
    caseless::default_case_fold_str(&nfc).nfc().collect()
}

/// Whether two robot names are the same name ([`name_key`]).
#[must_use]
pub fn same_name(a: &str, b: &str) -> bool {
    name_key(a) == name_key(b)
}

struct Validator<'a> {
    file: &'a Path,
    base: &'a Path,
    source: &'a str,
    /// Model files already read, by resolved path: robots naming one file share one model
    /// (a hundred robots on one large model file read and hold it once).
    models: std::cell::RefCell<HashMap<std::path::PathBuf, Arc<RobotModel>>>,
    /// Whether the file gives `samples`, and its `period_s`.
    timing: std::cell::Cell<(bool, Option<f64>)>,
    /// Warnings from reading the motions (timed logs).
    warnings: std::cell::RefCell<Vec<String>>,
    /// The joint names of the robot being read (timed logs match their header to them).
    joint_names: std::cell::RefCell<Vec<String>>,
    /// The same joints as ROS 2 files name and measure them.
    joint_specs: std::cell::RefCell<Vec<crate::input::ros2::JointSpec>>,
    /// Bags already read, by file and topic: robots reading one topic read it once.
    bags: std::cell::RefCell<ros2_motion::BagCache>,
    /// The scenario's `package_paths`, resolved against its folder (URDF `package://` names).
    package_paths: Vec<std::path::PathBuf>,
}

/// The key path of robot `i`'s motion key `key`: `robot[i].motion.key`.
fn motion_key(i: usize, key: &'static str) -> [KeySeg<'static>; 4] {
    [
        KeySeg::Key("robot"),
        KeySeg::Index(i),
        KeySeg::Key("motion"),
        KeySeg::Key(key),
    ]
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

    fn name(&self, path: &[KeySeg<'_>], name: &str, what: &str) -> Result<(), InputError> {
        match name_problem(name) {
            None => Ok(()),
            Some(_) if name.trim().is_empty() => {
                Err(self.bad(path, "''", format!("a {what} needs a name")))
            }
            Some(problem) => Err(self.bad(path, quoted(name), format!("a {what} name {problem}"))),
        }
    }

    /// A path written in the file: plain text only.
    fn path_text(&self, path: &[KeySeg<'_>], text: &str) -> Result<(), InputError> {
        match text
            .chars()
            .find(|&c| crate::kernel::format::is_hidden_char(c))
        {
            None => Ok(()),
            Some(c) => Err(self.bad(
                path,
                quoted(text),
                format!(
                    "holds U+{:04X}, a control or invisible character; paths must be plain text",
                    u32::from(c)
                ),
            )),
        }
    }

    fn scenario(&self, raw: RawScenario) -> Result<Scenario, InputError> {
        self.name(&[KeySeg::Key("name")], &raw.name, "scenario")?;
        let period_s = self.period(raw.period_s)?;
        let given = raw.samples.map(|samples| {
            SAMPLES.to_usize(samples).ok_or_else(|| {
                self.bad(
                    &[KeySeg::Key("samples")],
                    samples,
                    format!(
                        "must be a whole number of samples from {} to {}",
                        SAMPLES.min, SAMPLES.max
                    ),
                )
            })
        });
        let samples = given.transpose()?.unwrap_or(0);
        self.timing.set((raw.samples.is_some(), period_s));
        if !MARGIN_MM.contains(raw.margin_mm) {
            return Err(self.bad(
                &[KeySeg::Key("margin_mm")],
                format_number(raw.margin_mm),
                format!("must be {}", MARGIN_MM.describe()),
            ));
        }
        let max_delay = match raw.max_delay {
            // Without `samples`, three times the longest motion (set once the robots are read).
            None if raw.samples.is_none() => usize::MAX,
            None => samples.saturating_mul(3),
            Some(d) => MAX_DELAY.to_usize(d).ok_or_else(|| {
                self.bad(
                    &[KeySeg::Key("max_delay")],
                    d,
                    format!(
                        "must be a whole number of samples from {} to {}",
                        MAX_DELAY.min, MAX_DELAY.max
                    ),
                )
            })?,
        };
        let count = raw.robot.len();
        if count < ROBOTS.min_usize() {
            let count = match count {
                1 => "1 [[robot]] table".to_string(),
                n => format!("{n} [[robot]] tables"),
            };
            return Err(self.bad(
                &[KeySeg::Key("robot")],
                count,
                "a scenario needs at least two robots",
            ));
        }
        if count > ROBOTS.max_usize() {
            return Err(self.bad(
                &[KeySeg::Key("robot")],
                format!("{count} [[robot]] tables"),
                format!("a scenario has at most {} robots", ROBOTS.max),
            ));
        }
        // Names are compared NFC-normalised and case-folded.
        let mut names: HashMap<String, usize> = HashMap::new();
        let mut robots = Vec::with_capacity(count);
        let mut robot_samples = 0_usize;
        for (i, r) in raw.robot.iter().enumerate() {
            let at_name = [KeySeg::Key("robot"), KeySeg::Index(i), KeySeg::Key("name")];
            self.name(&at_name, &r.name, "robot")?;
            if let Some(&first) = names.get(&name_key(&r.name)) {
                let other = raw.robot.get(first).map_or("", |x| x.name.as_str());
                let how = if other == r.name {
                    String::new()
                } else {
                    format!(
                        " (robot[{}] is {}: names that differ only in case or Unicode \
                         normalisation are the same name)",
                        first + 1,
                        quoted(other)
                    )
                };
                return Err(self.bad(
                    &at_name,
                    quoted(&r.name),
                    format!("duplicate robot name; every robot needs its own{how}"),
                ));
            }
            names.insert(name_key(&r.name), i);
            let robot = self.robot(i, r, samples)?;
            // Counted as the robots are read, so that a hundred long CSVs are refused before
            // they are all held.
            robot_samples += robot.motion.duration() + 1;
            if robot_samples > MAX_ROBOT_SAMPLES {
                return Err(self.bad(
                    &[KeySeg::Key("robot"), KeySeg::Index(i)],
                    format!("robot {} of {count}", i + 1),
                    format!(
                        "the robots' motions may have at most {MAX_ROBOT_SAMPLES} samples \
                         together (four arms at the longest motion), and robots 1 to {} have \
                         {robot_samples}; use fewer robots or shorter motions",
                        i + 1
                    ),
                ));
            }
            robots.push(robot);
        }
        let auto = |name: &str| {
            name == "auto" && !robots.iter().any(|r: &Robot| same_name(&r.name, "auto"))
        };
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
                .position(|r: &Robot| same_name(&r.name, name))
                .map(DelayedRobot::Fixed)
                .ok_or_else(|| {
                    let known: Vec<String> = robots.iter().map(|r| quoted(&r.name)).collect();
                    self.bad(
                        &[KeySeg::Key("delayed_robot")],
                        quoted(name),
                        format!("no robot has that name; robots are [{}]", known.join(", ")),
                    )
                })?,
        };
        let substeps = match raw.substeps {
            None => 0,
            Some(n) => SUBSTEPS.to_usize(n).ok_or_else(|| {
                self.bad(
                    &[KeySeg::Key("substeps")],
                    n,
                    format!(
                        "must be a whole number of extra instants per sampling period, from {} to {}",
                        SUBSTEPS.min, SUBSTEPS.max
                    ),
                )
            })?,
        };
        self.substep_memory(&robots, substeps, raw.substeps.unwrap_or(0))?;
        let longest = robots
            .iter()
            .map(|r| r.motion.duration())
            .max()
            .unwrap_or(0);
        let samples = if raw.samples.is_none() {
            longest.max(1)
        } else {
            samples
        };
        let max_delay = if max_delay == usize::MAX {
            samples.saturating_mul(3)
        } else {
            max_delay
        };
        let ignore_pairs =
            self.ignore_pairs(raw.ignore_pairs.as_deref().unwrap_or_default(), &robots)?;
        if raw.samples.is_some()
            && let Some(w) = samples_mismatch(&robots, samples, raw.max_delay.is_none())
        {
            self.warnings.borrow_mut().push(w);
        }
        Ok(Scenario {
            ignore_pairs,
            name: raw.name,
            samples,
            period_s,
            load_warnings: self.warnings.take(),
            margin_mm: raw.margin_mm,
            delayed_robot,
            substeps,
            max_delay,
            robots,
            source: Some(self.file.to_path_buf()),
        })
    }

    /// `ignore_pairs`: each entry two `"ROBOT/PART"` names, PART a volume's name or link.
    fn ignore_pairs(
        &self,
        raw: &[Vec<String>],
        robots: &[Robot],
    ) -> Result<Vec<(usize, usize, usize, usize)>, InputError> {
        let mut out = Vec::new();
        for (i, entry) in raw.iter().enumerate() {
            let at = [KeySeg::Key("ignore_pairs"), KeySeg::Index(i)];
            let shown = format!(
                "[{}]",
                entry
                    .iter()
                    .map(|e| quoted(e))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            let [a, b] = entry.as_slice() else {
                return Err(self.bad(
                    &at,
                    shown,
                    "needs two names, \"ROBOT/PART\" each (PART a volume's name or link)",
                ));
            };
            let side = |text: &str| -> Result<(usize, Vec<usize>), InputError> {
                let Some((robot, part)) = text.rsplit_once('/') else {
                    return Err(self.bad(
                        &at,
                        shown.clone(),
                        format!("{} is not \"ROBOT/PART\"", quoted(text)),
                    ));
                };
                let r = robots
                    .iter()
                    .position(|x| same_name(&x.name, robot))
                    .ok_or_else(|| {
                        self.bad(
                            &at,
                            shown.clone(),
                            format!("no robot is named {}", quoted(robot)),
                        )
                    })?;
                let volumes: Vec<usize> = robots
                    .get(r)
                    .map(|x| {
                        x.model
                            .volumes
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| v.name == part || v.link == part)
                            .map(|(k, _)| k)
                            .collect()
                    })
                    .unwrap_or_default();
                if volumes.is_empty() {
                    return Err(self.bad(
                        &at,
                        shown.clone(),
                        format!(
                            "robot {} has no volume or link named {}",
                            quoted(robot),
                            quoted(part)
                        ),
                    ));
                }
                Ok((r, volumes))
            };
            let (ra, va) = side(a)?;
            let (rb, vb) = side(b)?;
            if ra == rb {
                return Err(self.bad(
                    &at,
                    shown,
                    "both sides name the same robot; only pairs of two robots are checked",
                ));
            }
            for &x in &va {
                for &y in &vb {
                    out.push(if ra < rb {
                        (ra, x, rb, y)
                    } else {
                        (rb, y, ra, x)
                    });
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }

    /// A fixed-length list of numbers within `range`: exactly `N` values, all numbers, all
    /// finite, all in range, checked in that order.
    fn numbers<const N: usize>(
        &self,
        path: &[KeySeg<'_>],
        values: &[toml::Value],
        what: &str,
        noun: &str,
        range: RealRange,
    ) -> Result<[f64; N], InputError> {
        let numbers = self.numbers_n(path, values, N, what, noun, range)?;
        let mut out = [0.0; N];
        out.copy_from_slice(&numbers);
        Ok(out)
    }

    /// [`Self::numbers`] for a length known only at run time.
    fn numbers_n(
        &self,
        path: &[KeySeg<'_>],
        values: &[toml::Value],
        n: usize,
        what: &str,
        noun: &str,
        range: RealRange,
    ) -> Result<Vec<f64>, InputError> {
        let shown = fmt_values(values);
        if values.len() != n {
            return Err(self.bad(
                path,
                shown,
                format!("needs {n} values ({what}), found {}", values.len()),
            ));
        }
        let numbers = to_numbers(values).map_err(|m| self.bad(path, &shown, m))?;
        if numbers.iter().any(|v| !v.is_finite()) {
            return Err(self.bad(path, shown, format!("{noun} must be finite numbers")));
        }
        if let Some(&v) = numbers.iter().find(|&&v| !range.contains(v)) {
            return Err(self.bad(
                path,
                shown,
                format!(
                    "{noun} must each be {}; {} is not",
                    range.describe(),
                    format_number(v)
                ),
            ));
        }
        Ok(numbers)
    }

    fn robot(&self, i: usize, r: &RawRobot, samples: usize) -> Result<Robot, InputError> {
        let at = |key: &'static str| [KeySeg::Key("robot"), KeySeg::Index(i), KeySeg::Key(key)];
        let mut model = self.model_with_args(i, r)?;
        if let Some(fit) = &r.fit {
            let Some(mode) = crate::input::model::FitMode::from_name(fit) else {
                return Err(self.bad(
                    &at("fit"),
                    quoted(fit),
                    "use 'tight' (several volumes per collision shape, the default) or \
                     'single' (one capsule per shape)"
                        .to_owned(),
                ));
            };
            if model.fit != mode {
                model = Arc::new((*model).clone().with_fit(mode));
            }
        }
        let [x, y, z] = self.numbers::<3>(
            &at("base_mm"),
            &r.base_mm,
            "x, y, z",
            "coordinates",
            COORDINATE_MM,
        )?;
        let base_yaw_deg = r.base_yaw_deg.unwrap_or(0.0);
        if !ANGLE_DEG.contains(base_yaw_deg) {
            return Err(self.bad(
                &at("base_yaw_deg"),
                format_number(base_yaw_deg),
                format!("must be {}", ANGLE_DEG.describe()),
            ));
        }
        self.joint_names.replace(model.joint_names());
        self.joint_specs
            .replace(crate::input::ros2::joint_specs(&model));
        let motion = self.motion(i, &r.motion, samples, model.joints.len())?;
        Ok(Robot {
            name: r.name.clone(),
            model_ref: r.model.clone(),
            model,
            base_mm: Vector3::new(x, y, z),
            base_yaw_deg,
            motion,
            joint_prefix: if ros2_motion::is_ros2_kind(&r.motion.kind) {
                r.motion.joint_prefix.clone().unwrap_or_default()
            } else {
                String::new()
            },
        })
    }

    fn model(&self, path: &[KeySeg<'_>], name: &str) -> Result<Arc<RobotModel>, InputError> {
        if let Some(model) = self.models.borrow().get(Path::new(name)) {
            return Ok(Arc::clone(model));
        }
        if let Some(model) = builtin_model(name) {
            let model = Arc::new(model?);
            // Keyed by its name, which no path resolved against the scenario's folder equals.
            self.models
                .borrow_mut()
                .insert(std::path::PathBuf::from(name), Arc::clone(&model));
            return Ok(model);
        }
        self.path_text(path, name)?;
        let urdf = Path::new(name)
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
        let looks_like_path =
            urdf || name.ends_with(".toml") || name.contains('/') || name.contains('\\');
        if !looks_like_path {
            return Err(self.bad(path, quoted(name), format!(
                "unknown model; built-in models are {BUILTIN_MODELS:?}, or give a path to a model file (relative to this scenario)"
            )));
        }
        let file = self.relative(name);
        if let Some(problem) = file_problem(&file) {
            return Err(self.bad(
                path,
                quoted(name),
                format!("model file {} {problem}", show_path(&file)),
            ));
        }
        if let Some(model) = self.models.borrow().get(&file) {
            return Ok(Arc::clone(model));
        }
        let text = read_text(&file)?;
        let model = Arc::new(if urdf {
            let resolver = crate::input::model::urdf::Resolver::disk(self.package_paths.clone());
            crate::input::model::urdf::parse_urdf(&file, &text, &resolver, None)?
        } else {
            parse_robot_model(&file, &text)?
        });
        self.models.borrow_mut().insert(file, Arc::clone(&model));
        Ok(model)
    }

    fn relative(&self, p: &str) -> std::path::PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        self.base
            .parent()
            .map_or_else(|| p.to_path_buf(), |dir| dir.join(p))
    }

    /// Substeps hold every robot's volumes at `substeps + 1` instants per sampling period
    /// besides the samples' own, so the samples and the fine instants together are held to
    /// [`MAX_ROBOT_SAMPLES`], estimated before any is computed (`samples = 100000` with
    /// `substeps = 100` would need about 50 GB). The message names the knob: the most
    /// substeps these motions allow.
    fn substep_memory(
        &self,
        robots: &[Robot],
        substeps: usize,
        given: i128,
    ) -> Result<(), InputError> {
        if substeps == 0 {
            return Ok(());
        }
        let durations: usize = robots.iter().map(|r| r.motion.duration()).sum();
        let at_samples = durations + robots.len();
        let parts = substeps + 1;
        let fine = durations.saturating_mul(parts).saturating_add(robots.len());
        let total = at_samples.saturating_add(fine);
        if total <= MAX_ROBOT_SAMPLES {
            return Ok(());
        }
        let room = MAX_ROBOT_SAMPLES.saturating_sub(at_samples + robots.len());
        let most_parts = room.checked_div(durations).unwrap_or(0);
        let advice = if most_parts >= 2 {
            format!("lower substeps to at most {}", most_parts - 1)
        } else {
            "the motions are too long for any substeps; use substeps = 0".to_string()
        };
        Err(self.bad(
            &[KeySeg::Key("substeps")],
            given,
            format!(
                "the robots' volumes at the samples and at {parts} instants per sampling period \
                 would be {total} sets, more than the {MAX_ROBOT_SAMPLES} planning holds in \
                 memory; {advice}, or use shorter motions"
            ),
        ))
    }

    fn pose(
        &self,
        path: &[KeySeg<'_>],
        values: Option<&Vec<toml::Value>>,
        kind: &str,
        n: usize,
    ) -> Result<PoseDeg, InputError> {
        let Some(values) = values else {
            return Err(self.bad(path, "(missing)", format!("a {kind} motion needs this key")));
        };
        if values.len() != n {
            return Err(self.bad(
                path,
                fmt_values(values),
                format!(
                    "needs {n} joint angles (θ1..θ{n}, one per joint of the model), found {}",
                    values.len()
                ),
            ));
        }
        let what = format!("θ1..θ{n}");
        // A pose the file writes (a cubic's ends, a programme's start, a move's target) is
        // within the ten turns of `ANGLE_DEG`, like a joint's range; only values a motion
        // reaches between them may run wider (`MOTION_ANGLE_DEG`).
        self.numbers_n(path, values, n, &what, "joint angles", ANGLE_DEG)
            .map(|v| PoseDeg::from_slice(&v))
    }

    fn motion(
        &self,
        i: usize,
        m: &RawMotion,
        samples: usize,
        n: usize,
    ) -> Result<Motion, InputError> {
        let at = |key: &'static str| motion_key(i, key);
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
                        "is not used by a {} motion; remove it or change 'kind'",
                        quoted(&m.kind)
                    ),
                )),
                None => Ok(()),
            }
        };
        let from_given = m.from_deg.as_deref().map(fmt_values);
        let to_given = m.to_deg.as_deref().map(fmt_values);
        let coefficients_given = m.coefficients.as_ref().map(|rows| {
            let rows: Vec<String> = rows.iter().map(|r| fmt_values(r)).collect();
            format!("[{}]", rows.join(", "))
        });
        let csv_given = m.csv.as_deref().map(quoted);
        self.new_keys_unused(i, m)?;
        self.ros2_keys_unused(i, m)?;
        let (samples_given, period_s) = self.timing.get();
        if !samples_given && matches!(m.kind.as_str(), "cubic" | "polynomial") {
            return Err(self.bad(
                &[KeySeg::Key("samples")],
                "(missing)",
                format!(
                    "robot[{}] has a {} motion, which takes its duration from the scenario's \
                     samples; add samples = N",
                    i + 1,
                    quoted(&m.kind)
                ),
            ));
        }
        match m.kind.as_str() {
            "programme" => self.programme(i, m, n, period_s),
            kind if ros2_motion::is_ros2_kind(kind) => {
                unused(&[
                    ("from_deg", from_given),
                    ("to_deg", to_given),
                    ("coefficients", coefficients_given),
                    ("csv", csv_given),
                ])?;
                self.ros2_motion(i, m, period_s)
            }
            "cubic" => {
                unused(&[("coefficients", coefficients_given), ("csv", csv_given)])?;
                Ok(Motion::Cubic {
                    from_deg: self.pose(&at("from_deg"), m.from_deg.as_ref(), "cubic", n)?,
                    to_deg: self.pose(&at("to_deg"), m.to_deg.as_ref(), "cubic", n)?,
                    samples,
                })
            }
            "polynomial" => {
                unused(&[
                    ("from_deg", from_given),
                    ("to_deg", to_given),
                    ("csv", csv_given),
                ])?;
                self.polynomial_motion(i, m, samples, n)
            }
            "samples" => {
                unused(&[
                    ("from_deg", from_given),
                    ("to_deg", to_given),
                    ("coefficients", coefficients_given),
                ])?;
                self.samples_motion(i, m, n, period_s)
            }
            other => Err(self.bad(
                &at("kind"),
                quoted(other),
                "unknown motion kind; use 'cubic', 'polynomial', 'samples', 'programme', 'ros2_bag' or \
                 'joint_trajectory'",
            )),
        }
    }

    /// A polynomial motion's coefficients, checked row by row and over the whole motion.
    fn polynomial_motion(
        &self,
        i: usize,
        m: &RawMotion,
        samples: usize,
        n: usize,
    ) -> Result<Motion, InputError> {
        let at = |key: &'static str| motion_key(i, key);
        let Some(rows) = &m.coefficients else {
            return Err(self.bad(
                &at("coefficients"),
                "(missing)",
                format!("a polynomial motion needs [[c0, c1, c2, c3], ...] for {n} joints"),
            ));
        };
        if rows.len() != n {
            return Err(self.bad(
                &at("coefficients"),
                format!("{} rows", rows.len()),
                format!("needs {n} rows of [c0, c1, c2, c3], one per joint"),
            ));
        }
        let mut coefficients = vec![[0.0; 4]; n];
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
                    fmt_values(row),
                    format!(
                        "joint {} needs 4 coefficients [c0, c1, c2, c3], found {}",
                        j + 1,
                        row.len()
                    ),
                ));
            }
            let c = self.numbers::<4>(&path, row, "c0, c1, c2, c3", "coefficients", COEFFICIENT)?;
            // The angles themselves, over the whole motion (between samples too).
            let peak = polynomial_peak(c, to_f64(samples));
            match peak {
                Some((_, v)) if MOTION_ANGLE_DEG.contains(v) => {}
                Some((t, v)) => {
                    return Err(self.bad(
                        &path,
                        fmt_values(row),
                        format!(
                            "θ{} reaches {} degrees at t = {}; joint angles must stay \
                             from {} to {} degrees over the whole motion (t = 0..{samples})",
                            j + 1,
                            format_number(v),
                            crate::kernel::format::format_number((t * 1000.0).round() / 1000.0),
                            MOTION_ANGLE_DEG.min,
                            MOTION_ANGLE_DEG.max,
                        ),
                    ));
                }
                None => {
                    return Err(self.bad(
                        &path,
                        fmt_values(row),
                        format!(
                            "θ{} overflows over t = 0..{samples}; joint angles must stay \
                             from {} to {} degrees over the whole motion",
                            j + 1,
                            MOTION_ANGLE_DEG.min,
                            MOTION_ANGLE_DEG.max,
                        ),
                    ));
                }
            }
            coefficients[j] = c;
        }
        Ok(Motion::Polynomial {
            coefficients,
            samples,
        })
    }

    /// A samples motion: a CSV of joint angles, or a timed log resampled to the period.
    fn samples_motion(
        &self,
        i: usize,
        m: &RawMotion,
        n: usize,
        period_s: Option<f64>,
    ) -> Result<Motion, InputError> {
        let at = |key: &'static str| motion_key(i, key);
        let Some(csv) = &m.csv else {
            return Err(self.bad(
                &at("kind"),
                "'samples'",
                "a samples motion needs csv = \"path\"",
            ));
        };
        self.path_text(&at("csv"), csv)?;
        let file = self.relative(csv);
        if let Some(problem) = file_problem(&file) {
            return Err(self.bad(
                &at("csv"),
                quoted(csv),
                format!("CSV file {} {problem}", show_path(&file)),
            ));
        }
        if m.time_column.is_some() || m.rest_speed_deg_s.is_some() {
            let names = self.joint_names.take();
            let (motion, warnings) = self.timed_samples(i, m, csv, &file, &names, period_s)?;
            self.warnings.borrow_mut().extend(warnings);
            return Ok(motion);
        }
        let rows = read_motion_csv(&file, n)?;
        Ok(Motion::Samples {
            csv: csv.into(),
            rows,
            rest_samples: Vec::new(),
        })
    }
}

/// The warning for a scenario whose `samples` (T) no longer matches its programmes' lengths.
///
/// `samples` is the duration of the cubic and polynomial motions, the delay the heuristic
/// search starts from (the paper halves from T), the default `max_delay` (3 × T) and the T
/// shown; a programme takes its own duration from its moves (and a CSV from its rows, which
/// may differ from T by design, so CSVs are not warned about). So once a programme's moves
/// change (a wait added, a move retimed), T may say one thing and the programme do another.
#[must_use]
pub fn samples_mismatch(
    robots: &[Robot],
    samples: usize,
    default_max_delay: bool,
) -> Option<String> {
    let off: Vec<(String, usize)> = robots
        .iter()
        .filter_map(|r| match &r.motion {
            Motion::Programme(p) if p.duration() != samples => {
                Some((quoted(&r.name), p.duration()))
            }
            _ => None,
        })
        .collect();
    let what = match off.as_slice() {
        [] => return None,
        [(name, n)] => format!("the programme of {name} lasts {n} samples"),
        many => {
            let list: Vec<String> = many.iter().map(|(name, n)| format!("{name} {n}")).collect();
            format!("the programmes last {} samples", list.join(", "))
        }
    };
    let timed_by_t = robots
        .iter()
        .any(|r| matches!(r.motion, Motion::Cubic { .. } | Motion::Polynomial { .. }));
    let longest = robots
        .iter()
        .map(|r| r.motion.duration())
        .max()
        .unwrap_or(samples);
    let uses = if default_max_delay {
        "the T shown, where the heuristic search starts and the default max_delay (3 × T)"
    } else {
        "the T shown and where the heuristic search starts"
    };
    let fix = if timed_by_t {
        format!(
            "make the programmes last {samples} samples (their moves' samples and waits), or change \
             samples, which also times the cubic and polynomial motions"
        )
    } else {
        format!(
            "remove samples (T is then the longest motion, {longest}) or set samples = {longest}"
        )
    };
    Some(format!(
        "samples = {samples}, but {what}: samples sets {uses}, while a programme takes its \
         duration from its moves; {fix}"
    ))
}
