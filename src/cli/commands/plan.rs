//! `workcell plan`: the collision check and the searches for the smallest start delay.

use crate::cli::error::CliError;
use crate::cli::scenario::{analyse, load};
use crate::cli::shared::{JsonFlag, Overrides, ScenarioFile, VerdictFlags};
use crate::report::output::pretty;
use crate::report::plan_json::{plan_report, plan_schema};
use crate::report::plan_text::plan_text;

/// `workcell plan`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub verdict: VerdictFlags,
    #[command(flatten)]
    pub json: JsonFlag,
    /// Print the JSON Schema of `plan --json` and exit.
    #[arg(long, conflicts_with_all = ["json", "file"])]
    pub print_schema: bool,
}

/// `workcell plan`: the report, and the exit status of its verdict.
///
/// # Errors
/// A bad file or flag, or a scenario the analysis refuses.
pub fn run(args: &Args) -> Result<(String, u8), CliError> {
    if args.print_schema {
        return Ok((plan_schema(), 0));
    }
    let analysis = analyse(&load(&args.scenario, &args.overrides)?)?;
    let certified = args.verdict.certified;
    let text = if args.json.json {
        pretty(&plan_report(&analysis, certified))
    } else {
        plan_text(&analysis)
    };
    Ok((text, args.verdict.exit_code(&analysis)))
}
