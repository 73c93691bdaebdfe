//! The scenario a command reads: loaded (or the built-in one), overridden by its flags, and
//! analysed, with the analysis's refusal named after the file.

use std::path::Path;

use crate::cli::error::CliError;
use crate::cli::shared::{Overrides, ScenarioFile};
use crate::input::error::InputError;
use crate::input::scenario::Scenario;
use crate::input::scenario::builtin::default_scenario;
use crate::plan::analysis::Analysis;

/// Loads the scenario at `file`, or the built-in default when there is none.
///
/// # Errors
/// The file's [`InputError`].
pub fn load_scenario(file: Option<&Path>) -> Result<Scenario, InputError> {
    match file {
        Some(path) => Scenario::load(path),
        None => default_scenario(),
    }
}

/// Applies the flags to the scenario.
///
/// # Errors
/// Bad flag values.
pub fn prepare(scenario: Scenario, overrides: &Overrides) -> Result<Scenario, CliError> {
    overrides.apply(scenario)
}

/// The scenario of `file` (or the built-in one) with the flags applied.
///
/// # Errors
/// A bad file or bad flag values.
pub fn load(file: &ScenarioFile, overrides: &Overrides) -> Result<Scenario, CliError> {
    prepare(load_scenario(file.file.as_deref())?, overrides)
}

/// The delayed robot (0-based): the scenario's, or the analysis's choice where it leaves it
/// open.
///
/// # Errors
/// The analysis refuses the scenario.
pub fn delayed_robot(scenario: &Scenario) -> Result<usize, CliError> {
    match scenario.delayed_robot.fixed() {
        Some(r) => Ok(r),
        None => analyse(scenario).map(|a| a.delayed_robot()),
    }
}

/// The scenario's analysis, or why it is refused (the file, then the reason).
///
/// # Errors
/// [`CliError::Refused`].
pub fn analyse(scenario: &Scenario) -> Result<Analysis, CliError> {
    let analysis = Analysis::new(scenario);
    match analysis.refusal {
        Some(r) => Err(refused(
            scenario,
            &crate::report::text::refusal(scenario, &r),
        )),
        None => Ok(analysis),
    }
}

/// A refusal naming the scenario's file.
fn refused(scenario: &Scenario, reason: &str) -> CliError {
    let file = scenario.source.as_ref().map_or_else(
        || "the built-in scenario".to_string(),
        |p| p.display().to_string(),
    );
    CliError::Refused(format!("{file}: {reason}"))
}
