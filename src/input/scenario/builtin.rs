//! The built-in default scenario: the paper's simulation 1, literal reading.

use std::path::Path;

use crate::input::error::InputError;
use crate::input::scenario::{Scenario, parse_scenario};

/// The text of `configs/paper/sim1.toml`, embedded.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../../../configs/paper/sim1.toml");

/// The label used for the built-in scenario in messages.
pub const DEFAULT_SCENARIO_LABEL: &str = "<built-in>/configs/paper/sim1.toml";

/// The built-in default scenario. It has no source file (`source` is None).
///
/// # Errors
/// Only if the embedded file were broken, which a test rules out.
pub fn default_scenario() -> Result<Scenario, InputError> {
    let mut scenario = parse_scenario(Path::new(DEFAULT_SCENARIO_LABEL), DEFAULT_SCENARIO_TOML)?;
    scenario.source = None;
    Ok(scenario)
}
