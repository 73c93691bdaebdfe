//! `workcell sweep`: the delay against the distance between the two bases (the paper's Fig. 4.3),
//! and against the margin too.

use crate::cli::error::CliError;
use crate::cli::scenario::{delayed_robot, load};
use crate::cli::shared::{Overrides, ScenarioFile, TableFlags};
use crate::input::limits::{COORDINATE_MM, MARGIN_MM};
use crate::input::scenario::Scenario;
use crate::kernel::format::format_number;
use crate::plan::sweep::{self, SweepRow};
use crate::report::output::Format;

/// `workcell sweep`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    /// Smallest base distance, mm.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub from: f64,
    /// Largest base distance, mm.
    #[arg(long, default_value_t = 2200.0, allow_negative_numbers = true)]
    pub to: f64,
    /// Step, mm.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub step: f64,
    /// Also sweep the margin: smallest margin, mm (with --margin-to and --margin-step; CSV).
    #[arg(long, requires_all = ["margin_to", "margin_step"], allow_negative_numbers = true)]
    pub margin_from: Option<f64>,
    /// Largest margin, mm.
    #[arg(long, requires_all = ["margin_from", "margin_step"], allow_negative_numbers = true)]
    pub margin_to: Option<f64>,
    /// Margin step, mm.
    #[arg(long, requires_all = ["margin_from", "margin_to"], allow_negative_numbers = true)]
    pub margin_step: Option<f64>,
    #[command(flatten)]
    pub overrides: Overrides,
    #[command(flatten)]
    pub format: TableFlags,
}

/// The most plans one base distance × margin sweep may make.
pub const MAX_SWEEP_PLANS: usize = 10_000;

/// `workcell sweep` of the delayed robot's delay.
///
/// # Errors
/// A flag out of range, a bad file, a bad range, or a scenario without exactly two robots.
pub fn run(args: &Args) -> Result<String, CliError> {
    check_limits(args)?;
    let s = load(&args.scenario, &args.overrides)?;
    let robot = delayed_robot(&s)?;
    let distances = sweep::distances(args.from, args.to, args.step)
        .map_err(|e| range_error(&e, ("from", "to", "step")))?;
    match (args.margin_from, args.margin_to, args.margin_step) {
        (Some(m0), Some(m1), Some(dm)) => {
            let grid = margin_grid(&s, robot, &distances, (m0, m1, dm))?;
            Ok(crate::report::sweep::sweep_with_margin(
                &s,
                robot,
                &grid,
                Format::pick(args.format.json, true),
            ))
        }
        _ => {
            let rows = sweep::sweep(&s, robot, &distances)
                .map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
            Ok(crate::report::sweep::sweep(
                &s,
                robot,
                &rows,
                args.format.format(),
            ))
        }
    }
}

/// Checks the base distances and margins against [`crate::input::limits`], so that no flag
/// takes the command where no file can: a base distance wider than the cell, a margin beyond
/// the margin's limit.
fn check_limits(args: &Args) -> Result<(), CliError> {
    // Two bases at opposite edges of the cell are at most this far apart.
    let widest = 2.0 * COORDINATE_MM.max;
    for (flag, v) in [("--from", args.from), ("--to", args.to)] {
        if v.is_finite() && v.abs() > widest {
            return Err(CliError::Flag(format!(
                "{flag} '{}': base distances are at most {widest} mm",
                format_number(v)
            )));
        }
    }
    for (flag, v) in [
        ("--margin-from", args.margin_from),
        ("--margin-to", args.margin_to),
    ] {
        if let Some(v) = v
            && v.is_finite()
            && v > MARGIN_MM.max
        {
            return Err(CliError::Flag(format!(
                "{flag} '{}': must be {}",
                format_number(v),
                MARGIN_MM.describe()
            )));
        }
    }
    Ok(())
}

/// The sweep at each margin of the range (at most [`MAX_SWEEP_PLANS`] plans in all).
fn margin_grid(
    s: &Scenario,
    robot: usize,
    distances: &[f64],
    (m_from, m_to, m_step): (f64, f64, f64),
) -> Result<Vec<(f64, Vec<SweepRow>)>, CliError> {
    let margins = sweep::distances(m_from, m_to, m_step)
        .map_err(|e| range_error(&e, ("margin-from", "margin-to", "margin-step")))?;
    let plans = distances.len().saturating_mul(margins.len());
    if plans > MAX_SWEEP_PLANS {
        return Err(CliError::Flag(format!(
            "{} base distances × {} margins = {plans} plans: at most {MAX_SWEEP_PLANS}; widen a step",
            distances.len(),
            margins.len()
        )));
    }
    let mut grid = Vec::with_capacity(margins.len());
    for &margin in &margins {
        let mut at = s.clone();
        at.margin_mm = margin;
        let rows = sweep::sweep(&at, robot, distances)
            .map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
        grid.push((margin, rows));
    }
    Ok(grid)
}

/// The CLI's words for a bad sweep range: the flags by name.
fn range_error(e: &sweep::SweepError, flags: (&str, &str, &str)) -> CliError {
    match e {
        sweep::SweepError::BadRange {
            from,
            to,
            step,
            problem,
        } => CliError::Flag(format!(
            "--{} {from} --{} {to} --{} {step}: {problem}",
            flags.0, flags.1, flags.2
        )),
        other => CliError::Flag(other.to_string()),
    }
}
