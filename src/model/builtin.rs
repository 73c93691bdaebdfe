//! Robot models embedded in the binary, so nothing is needed on disk to run.

use std::path::Path;

use crate::error::InputError;
use crate::model::robot_file::parse_robot_model;
use crate::model::robot_model::RobotModel;

/// The PUMA560 model file, as shipped in `configs/robots/puma560.toml`.
pub const PUMA560_TOML: &str = include_str!("../../configs/robots/puma560.toml");

/// Names of the built-in models.
pub const BUILTIN_MODELS: &[&str] = &["puma560"];

/// The built-in model called `name`, if there is one.
///
/// # Errors
/// Only if the embedded file itself were broken, which a test rules out.
pub fn builtin_model(name: &str) -> Option<Result<RobotModel, InputError>> {
    match name {
        "puma560" => Some(parse_robot_model(
            Path::new("<built-in>/configs/robots/puma560.toml"),
            PUMA560_TOML,
        )),
        _ => None,
    }
}
