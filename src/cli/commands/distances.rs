//! `workcell distances`: per global sample, the clearance and every pair's distance.

use std::io::Write;

use crate::cli::error::CliError;
use crate::cli::scenario::{delayed_robot, load};
use crate::cli::shared::{Overrides, ScenarioFile, TableFlags, delay_samples};
use crate::collision::Tracks;
use crate::collision::delays::Delays;
use crate::report::distances::{Pairs, end, head, sample};

/// `workcell distances`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    /// Start delay of the delayed robot, samples.
    #[arg(long, default_value_t = 0, value_parser = delay_samples)]
    pub delay: usize,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub format: TableFlags,
}

/// `workcell distances`: the delayed robot delayed by `--delay`, written to `out` one global
/// sample at a time (so a long horizon never sits in memory).
///
/// # Errors
/// A bad file or flag, a scenario the analysis refuses, or a failed write.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let delay = args.delay;
    let s = load(&args.scenario, &args.overrides)?;
    if delay > s.max_delay {
        let _ = writeln!(
            std::io::stderr(),
            "note: --delay {delay} is beyond the scenario's max_delay {}, where the searches do not look",
            s.max_delay
        );
    }
    let robot = delayed_robot(&s)?;
    let format = args.format.format();
    let tracks = Tracks::new(&s);
    let delays = Delays::only(s.robots.len(), robot, delay);
    let horizon = tracks.horizon(delays.as_slice());
    out.write_all(head(&s, robot, delay, format).as_bytes())?;
    for k in 0..=horizon {
        let pairs = match Pairs::for_format(format) {
            Pairs::All => tracks.pairs_at(delays.as_slice(), k),
            Pairs::Groups => tracks.group_pairs_at(delays.as_slice(), k),
        };
        out.write_all(sample(&s, k, &pairs, k == horizon, format).as_bytes())?;
    }
    out.write_all(end(format).as_bytes())?;
    out.flush()?;
    Ok(())
}
