//! Robot models embedded in the binary, so nothing is needed on disk to run.
//!
//! - `puma560`: the paper's PUMA560 with the paper's two volumes (links 3-4, links 5-6);
//! - `puma560-full`: the same arm with volumes on every link (`configs/robots/puma560-full-volumes.toml`
//!   appended to the paper's model);
//! - `ur5`, `panda`: the Universal Robots UR5 and the Franka Emika Panda, from the URDFs and
//!   collision meshes of `example-robot-data` (`configs/robots/vendor/README.md`).

use std::path::Path;

use crate::input::error::InputError;
use crate::input::model::robot_file::{parse_robot_model, parse_robot_model_in};
use crate::input::model::robot_model::RobotModel;
use crate::input::model::urdf::Files;

/// The PUMA560 model file, as shipped in `configs/robots/puma560.toml`.
pub const PUMA560_TOML: &str = include_str!("../../../configs/robots/puma560.toml");

/// The volumes `puma560-full` adds to the paper's two.
pub const PUMA560_FULL_VOLUMES_TOML: &str =
    include_str!("../../../configs/robots/puma560-full-volumes.toml");

/// The UR5 model file (`configs/robots/ur5.toml`).
pub const UR5_TOML: &str = include_str!("../../../configs/robots/ur5.toml");

/// The Panda model file (`configs/robots/panda.toml`).
pub const PANDA_TOML: &str = include_str!("../../../configs/robots/panda.toml");

/// The vendored URDFs and meshes, by their path under `<built-in>/configs/robots`.
pub static EMBEDDED_FILES: &[(&str, &[u8])] = &[
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/finger.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/finger.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/hand.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/hand.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link0.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link0.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link1.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link1.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link2.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link2.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link3.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link3.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link4.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link4.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link5.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link5.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link6.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link6.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link7.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/meshes/collision/link7.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/panda_description/urdf/panda.urdf",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/panda_description/urdf/panda.urdf"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/forearm.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/forearm.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/upperarm.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/upperarm.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist1.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist1.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist2.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist2.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist3.stl",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist3.stl"
        ),
    ),
    (
        "<built-in>/configs/robots/vendor/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf",
        include_bytes!(
            "../../../configs/robots/vendor/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"
        ),
    ),
];

/// Names of the built-in models.
pub const BUILTIN_MODELS: &[&str] = &["puma560", "puma560-full", "ur5", "panda"];

/// The built-in model called `name`, if there is one.
///
/// # Errors
/// Only if the embedded file itself were broken, which a test rules out.
pub fn builtin_model(name: &str) -> Option<Result<RobotModel, InputError>> {
    // Loaded once per process: fitting the URDF arms' tight volumes takes tens of ms.
    static LOADED: std::sync::OnceLock<
        std::sync::Mutex<std::collections::HashMap<String, RobotModel>>,
    > = std::sync::OnceLock::new();
    let cache = LOADED.get_or_init(Default::default);
    if let Some(model) = cache.lock().ok().and_then(|c| c.get(name).cloned()) {
        return Some(Ok(model));
    }
    let loaded = parse_builtin_model(name)?;
    if let (Ok(model), Ok(mut c)) = (&loaded, cache.lock()) {
        c.insert(name.to_owned(), model.clone());
    }
    Some(loaded)
}

/// Parses the built-in model called `name` from its embedded files, every time (what
/// [`builtin_model`] does once per process).
///
/// # Errors
/// Only if the embedded file itself were broken, which a test rules out.
pub fn parse_builtin_model(name: &str) -> Option<Result<RobotModel, InputError>> {
    match name {
        "puma560" => Some(parse_robot_model(
            Path::new("<built-in>/configs/robots/puma560.toml"),
            PUMA560_TOML,
        )),
        "puma560-full" => {
            let text = format!(
                "{}\n{}",
                PUMA560_TOML.replacen("name = \"puma560\"", "name = \"puma560-full\"", 1),
                PUMA560_FULL_VOLUMES_TOML
            );
            Some(parse_robot_model(
                Path::new("<built-in>/configs/robots/puma560-full.toml"),
                &text,
            ))
        }
        "ur5" => Some(parse_robot_model_in(
            Path::new("<built-in>/configs/robots/ur5.toml"),
            UR5_TOML,
            Files::Embedded(EMBEDDED_FILES),
        )),
        "panda" => Some(parse_robot_model_in(
            Path::new("<built-in>/configs/robots/panda.toml"),
            PANDA_TOML,
            Files::Embedded(EMBEDDED_FILES),
        )),
        _ => None,
    }
}
