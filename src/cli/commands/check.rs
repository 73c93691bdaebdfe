//! `workcell check`: validate a scenario, print its warnings and its verdict.

use crate::cli::error::CliError;
use crate::cli::scenario::{analyse, load_scenario};
use crate::cli::shared::{JsonFlag, ScenarioFile, VerdictFlags};
use crate::report::check::check;

/// `workcell check`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    #[command(flatten)]
    pub verdict: VerdictFlags,
    #[command(flatten)]
    pub json: JsonFlag,
}

/// `workcell check`: the report, and the exit status of its verdict.
///
/// # Errors
/// A bad file, or a scenario the analysis refuses.
pub fn run(args: &Args) -> Result<(String, u8), CliError> {
    let analysis = analyse(&load_scenario(args.scenario.file.as_deref())?)?;
    let text = check(&analysis, args.json.json, args.verdict.certified);
    Ok((text, args.verdict.exit_code(&analysis)))
}
