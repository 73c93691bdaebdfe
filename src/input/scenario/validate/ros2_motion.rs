//! Validating ROS 2 motions (`kind = "ros2_bag"`, `kind = "joint_trajectory"`) and `.xacro`
//! models (`xacro_args`).
//!
//! Both motion kinds become [`Motion::Samples`]: one pose per sample of `period_s`, read from
//! the file once, as timed logs are. Errors from the files name the file, the topic and what
//! is wrong; errors in the scenario's own keys name the key, as every other kind's do.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::Arc;

use crate::input::error::{InputError, quoted, show_path};
use crate::input::file_read::file_problem;
use crate::input::limits::{MAX_CSV_ROWS, MOTION_ANGLE_DEG};
use crate::input::model::RobotModel;
use crate::input::motion::{Motion, PoseDeg};
use crate::input::ros2::bag::{Bag, read_bag};
use crate::input::ros2::msgs::Kind;
use crate::input::ros2::stream::{StreamOptions, sample_joint_states};
use crate::input::ros2::trajectory::{map_trajectory, sample_bag_trajectories, sample_trajectory};
use crate::input::ros2::trajectory_file::read_trajectory_file;
use crate::input::ros2::xacro::expand_xacro;
use crate::input::ros2::{Ros2Error, Sampled};
use crate::input::scenario::raw::{RawMotion, RawRobot};
use crate::input::toml_span::{KeySeg, Location};
use crate::kernel::format::format_number as fmt_number;

use super::Validator;

/// Bags read, by file and topic.
pub(super) type BagCache = HashMap<(PathBuf, String), Arc<Bag>>;

/// The topic read when a `ros2_bag` motion names none.
pub const DEFAULT_TOPIC: &str = "/joint_states";

/// Whether a motion kind reads a ROS 2 file.
#[must_use]
pub fn is_ros2_kind(kind: &str) -> bool {
    matches!(kind, "ros2_bag" | "joint_trajectory")
}

/// A ROS 2 file's error as an input error (exit 2); a xacro error's `line N: ` becomes its
/// location.
fn input_error(e: Ros2Error) -> InputError {
    let detail = e.detail();
    if let Some(rest) = detail.strip_prefix("line ")
        && let Some((n, message)) = rest.split_once(": ")
        && let Ok(line) = n.parse::<usize>()
    {
        return InputError::Syntax {
            file: e.file,
            location: Some(Location { line, column: 1 }),
            message: message.to_owned(),
        };
    }
    InputError::Syntax {
        file: e.file,
        location: None,
        message: detail,
    }
}

fn motion_at(i: usize, key: &'static str) -> [KeySeg<'static>; 4] {
    [
        KeySeg::Key("robot"),
        KeySeg::Index(i),
        KeySeg::Key("motion"),
        KeySeg::Key(key),
    ]
}

impl Validator<'_> {
    /// The ROS 2 keys, refused on the kinds that do not use them.
    pub(super) fn ros2_keys_unused(&self, i: usize, m: &RawMotion) -> Result<(), InputError> {
        let bag = m.kind == "ros2_bag";
        let any = is_ros2_kind(&m.kind);
        let given: [(&'static str, Option<String>, bool); 5] = [
            ("file", m.file.as_deref().map(quoted), any),
            ("joint_prefix", m.joint_prefix.as_deref().map(quoted), any),
            ("topic", m.topic.as_deref().map(quoted), bag),
            ("from_s", m.from_s.map(fmt_number), bag),
            ("to_s", m.to_s.map(fmt_number), bag),
        ];
        for (key, value, used) in given {
            if let Some(v) = value
                && !used
            {
                return Err(self.bad(
                    &motion_at(i, key),
                    v,
                    format!(
                        "is not used by a {} motion; remove it or change 'kind'",
                        quoted(&m.kind)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// A `ros2_bag` or `joint_trajectory` motion, sampled at `period_s`.
    pub(super) fn ros2_motion(
        &self,
        i: usize,
        m: &RawMotion,
        period_s: Option<f64>,
    ) -> Result<Motion, InputError> {
        let at = |key: &'static str| motion_at(i, key);
        let Some(period_s) = period_s else {
            return Err(self.bad(
                &at("kind"),
                quoted(&m.kind),
                "needs the scenario's period_s (seconds per sample, e.g. 0.02): the file's \
                 times are resampled to it",
            ));
        };
        let Some(name) = &m.file else {
            return Err(self.bad(
                &at("kind"),
                quoted(&m.kind),
                format!("a {} motion needs file = \"path\"", quoted(&m.kind)),
            ));
        };
        self.path_text(&at("file"), name)?;
        let file = self.relative(name);
        let prefix = m.joint_prefix.clone().unwrap_or_default();
        self.path_text(&at("joint_prefix"), &prefix)?;
        let joints = self.joint_specs.borrow().clone();
        let sampled: Sampled = if m.kind == "ros2_bag" {
            if !file.exists() {
                return Err(self.bad(
                    &at("file"),
                    quoted(name),
                    format!(
                        "bag {} does not exist (a rosbag2 folder, a .mcap or a .db3 file)",
                        show_path(&file)
                    ),
                ));
            }
            let window = |key: &'static str, v: Option<f64>| match v {
                Some(x) if !(x.is_finite() && x >= 0.0) => Err(self.bad(
                    &at(key),
                    fmt_number(x),
                    "must be a finite number >= 0 (seconds from the bag's first message)",
                )),
                _ => Ok(v),
            };
            let from_s = window("from_s", m.from_s)?;
            let to_s = window("to_s", m.to_s)?;
            if let (Some(a), Some(b)) = (from_s, to_s)
                && b <= a
            {
                return Err(self.bad(
                    &at("to_s"),
                    fmt_number(b),
                    format!("must be after from_s = {}", fmt_number(a)),
                ));
            }
            let topic = m.topic.clone().unwrap_or_else(|| DEFAULT_TOPIC.to_owned());
            let bag = self.bag(&file, &topic).map_err(input_error)?;
            let options = StreamOptions {
                joints: &joints,
                prefix: &prefix,
                period_s,
                from_s,
                to_s,
                max_samples: MAX_CSV_ROWS,
            };
            let info = bag.topic(&topic).map_err(input_error)?;
            if Kind::of(&info.type_name) == Some(Kind::JointTrajectory) {
                sample_bag_trajectories(&bag, &topic, &options)
            } else {
                sample_joint_states(&bag, &topic, &options)
            }
            .map_err(input_error)?
        } else {
            if let Some(problem) = file_problem(&file) {
                return Err(self.bad(
                    &at("file"),
                    quoted(name),
                    format!("trajectory file {} {problem}", show_path(&file)),
                ));
            }
            let t = read_trajectory_file(&file).map_err(input_error)?;
            let fail = |m: String| input_error(Ros2Error::file(&file, m));
            let mut warnings = Vec::new();
            let mapped = map_trajectory(&t, &joints, &prefix, &mut warnings).map_err(fail)?;
            let warnings = warnings
                .into_iter()
                .map(|w| format!("{}: {w}", file.display()))
                .collect();
            sample_trajectory(&mapped, &joints, period_s, MAX_CSV_ROWS, warnings).map_err(fail)?
        };
        if sampled.rows.len() < 2 {
            return Err(input_error(Ros2Error::file(
                &file,
                format!(
                    "{} sample of period_s; a motion needs two at least",
                    sampled.rows.len()
                ),
            )));
        }
        let mut rows = Vec::with_capacity(sampled.rows.len());
        for (k, row) in sampled.rows.iter().enumerate() {
            for (v, j) in row.iter().zip(&joints) {
                if !MOTION_ANGLE_DEG.contains(*v) {
                    return Err(input_error(Ros2Error::file(
                        &file,
                        format!(
                            "joint '{prefix}{}' is {} at sample {k}; it must be {}",
                            j.name,
                            fmt_number(*v),
                            MOTION_ANGLE_DEG.describe()
                        ),
                    )));
                }
            }
            rows.push(PoseDeg::from_fn(row.len(), |j| {
                row.get(j).copied().unwrap_or(0.0)
            }));
        }
        self.warnings.borrow_mut().extend(sampled.warnings);
        Ok(Motion::Samples {
            csv: name.into(),
            rows,
            rest_samples: Vec::new(),
        })
    }

    fn bag(&self, file: &std::path::Path, topic: &str) -> Result<Arc<Bag>, Ros2Error> {
        let key = (file.to_path_buf(), topic.to_owned());
        if let Some(b) = self.bags.borrow().get(&key) {
            return Ok(Arc::clone(b));
        }
        let bag = Arc::new(read_bag(file, &|t, _| t == topic)?);
        self.bags.borrow_mut().insert(key, Arc::clone(&bag));
        Ok(bag)
    }

    /// The robot's model: a `.xacro` expanded with its `xacro_args`, or any other model.
    pub(super) fn model_with_args(
        &self,
        i: usize,
        r: &RawRobot,
    ) -> Result<Arc<RobotModel>, InputError> {
        let at = |key: &'static str| [KeySeg::Key("robot"), KeySeg::Index(i), KeySeg::Key(key)];
        let xacro = r.model.to_ascii_lowercase().ends_with(".xacro");
        if !xacro {
            if let Some(args) = &r.xacro_args {
                return Err(self.bad(
                    &at("xacro_args"),
                    format!("{} args", args.len()),
                    "only a .xacro model takes xacro_args",
                ));
            }
            return self.model(&at("model"), &r.model);
        }
        self.path_text(&at("model"), &r.model)?;
        let file = self.relative(&r.model);
        if let Some(problem) = file_problem(&file) {
            return Err(self.bad(
                &at("model"),
                quoted(&r.model),
                format!("model file {} {problem}", show_path(&file)),
            ));
        }
        let mut args = BTreeMap::new();
        for (k, v) in r.xacro_args.iter().flatten() {
            let text = match v {
                toml::Value::String(s) => s.clone(),
                toml::Value::Integer(n) => n.to_string(),
                toml::Value::Float(x) => x.to_string(),
                toml::Value::Boolean(b) => b.to_string(),
                other => {
                    return Err(self.bad(
                        &[
                            KeySeg::Key("robot"),
                            KeySeg::Index(i),
                            KeySeg::Key("xacro_args"),
                            KeySeg::Key(k),
                        ],
                        other.to_string(),
                        "a xacro argument is a string, a number or a boolean",
                    ));
                }
            };
            args.insert(k.clone(), text);
        }
        // One model per file and arguments (the same file with other arguments is another arm).
        let mut key = file.clone().into_os_string();
        key.push(format!("\u{0}{args:?}"));
        let key = PathBuf::from(key);
        if let Some(model) = self.models.borrow().get(&key) {
            return Ok(Arc::clone(model));
        }
        let resolver = crate::input::model::urdf::Resolver::disk(self.package_paths.clone());
        let text = expand_xacro(&file, &args, &resolver.package_paths).map_err(input_error)?;
        let model = Arc::new(crate::input::model::urdf::parse_urdf(
            &file, &text, &resolver, None,
        )?);
        self.models.borrow_mut().insert(key, Arc::clone(&model));
        Ok(model)
    }
}
