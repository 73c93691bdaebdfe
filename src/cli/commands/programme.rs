//! `workcell programme`: the rewritten schedule with the start delay applied (the paper's
//! Table 4).

use crate::cli::error::CliError;
use crate::cli::scenario::{analyse, load};
use crate::cli::shared::{JsonFlag, Overrides, ScenarioFile, delay_samples};
use crate::plan::analysis::Analysis;
use crate::report::programme::{Shown, programme};

/// `workcell programme`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    /// Delay to apply (default: the minimal free delay found by the exact search).
    #[arg(long, value_parser = delay_samples)]
    pub delay: Option<usize>,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub json: JsonFlag,
}

/// `workcell programme`.
///
/// # Errors
/// A flag out of range, a bad file, or a scenario the analysis refuses.
pub fn run(args: &Args) -> Result<String, CliError> {
    let analysis = analyse(&load(&args.scenario, &args.overrides)?)?;
    let shown = choose(&analysis, args.delay);
    Ok(programme(&analysis, &shown, args.json.json))
}

/// The programme to show: the given delay, else the exact search's; with three or more robots
/// and no delay that works, the best prioritized schedule; else the programme unchanged. Its
/// delays are checked here.
fn choose(a: &Analysis, delay: Option<usize>) -> Shown {
    let (delay, works) = match delay.or(a.exact.delay) {
        Some(d) => (d, true),
        None => (0, false),
    };
    if a.scenario().robots.len() >= 3
        && !works
        && let Some(full) = a.schedule_delays()
    {
        return Shown {
            collision_free: a.clear_with(&full),
            delays: full,
            delay: Some(delay),
            from_schedule: true,
        };
    }
    let delays = a.delaying(delay);
    Shown {
        collision_free: a.clear_with(&delays),
        delays,
        delay: works.then_some(delay),
        from_schedule: false,
    }
}
