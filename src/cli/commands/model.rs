//! `workcell model FILE`: a model's chain, and at one pose every link's frame and every volume.

use std::path::{Path, PathBuf};

use crate::cli::error::CliError;
use crate::input::error::{InputError, quoted};
use crate::input::file_read::read_text;
use crate::input::model::RobotModel;
use crate::input::model::builtin::builtin_model;
use crate::input::model::containment::link_fits;
use crate::input::model::robot_file::parse_robot_model;
use crate::input::model::urdf::{Resolver, parse_urdf};
use crate::kernel::format::escape_text;
use crate::report::model::{model_json, model_text};

/// `workcell model`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A model TOML, a URDF, or a built-in model's name.
    pub file: PathBuf,
    /// Joint values, degrees (mm for prismatic joints), comma-separated (default: all 0).
    #[arg(long, value_name = "A,B,...", allow_hyphen_values = true)]
    pub joints_deg: Option<String>,
    /// Which volumes to list: `tight` (several per shape, the default) or `single` (one
    /// capsule per shape). Default: the model file's `fit`.
    #[arg(long, value_name = "tight|single")]
    pub fit: Option<String>,
    /// JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Reads a model: a URDF (by extension), a model TOML, or a built-in model's name.
///
/// # Errors
/// The file's [`InputError`].
pub fn load_model(file: &Path) -> Result<RobotModel, InputError> {
    let is_urdf = file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    if !is_urdf
        && std::fs::symlink_metadata(file).is_err()
        && let Some(model) = file.to_str().and_then(builtin_model)
    {
        return model;
    }
    if !is_urdf && std::fs::symlink_metadata(file).is_err() {
        return Err(InputError::Syntax {
            file: file.to_path_buf(),
            location: None,
            message: format!(
                "is neither a file nor a built-in model; the built-in models are {}",
                crate::input::model::builtin::BUILTIN_MODELS
                    .iter()
                    .map(|n| quoted(n))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
    }
    let text = read_text(file)?;
    if is_urdf {
        parse_urdf(file, &text, &Resolver::disk(Vec::new()), None)
    } else {
        parse_robot_model(file, &text)
    }
}

/// Parses `--joints-deg a,b,...` for a model of `n` joints (none: all zero).
///
/// # Errors
/// A value that is no finite number, or the wrong count.
pub fn parse_joints(text: Option<&str>, n: usize) -> Result<Vec<f64>, CliError> {
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let values: Vec<f64> = text
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| crate::input::limits::MOTION_ANGLE_DEG.contains(*x))
                .ok_or_else(|| {
                    CliError::Flag(format!(
                        "--joints-deg: '{}' is not a finite joint value",
                        escape_text(v.trim())
                    ))
                })
        })
        .collect::<Result<_, _>>()?;
    if values.len() != n {
        return Err(CliError::Flag(format!(
            "--joints-deg: the model has {n} joints, {} values given",
            values.len()
        )));
    }
    Ok(values)
}

/// `workcell model FILE [--joints-deg ...] [--json]`.
///
/// # Errors
/// A bad file or flag.
pub fn run(args: &Args) -> Result<String, CliError> {
    let mut model = load_model(&args.file)?;
    if let Some(name) = &args.fit {
        let mode = crate::input::model::FitMode::from_name(name).ok_or_else(|| {
            CliError::Flag(format!("--fit {}: use 'tight' or 'single'", quoted(name)))
        })?;
        model = model.with_fit(mode);
    }
    let q = parse_joints(args.joints_deg.as_deref(), model.joints.len())?;
    let per_link = link_fits(&model);
    Ok(if args.json {
        let mut s = serde_json::to_string_pretty(&model_json(&model, &q, &per_link))
            .map_err(|e| CliError::Flag(e.to_string()))?;
        s.push('\n');
        s
    } else {
        model_text(&model, &q, &per_link)
    })
}
