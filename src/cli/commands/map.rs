//! `workcell map FILE [--robots A,B] --csv|--json|--pgm`: the collision map of two robots.
//!
//! Rows are robot A's samples `i = 0..=T_A` (A is not delayed), columns robot B's samples
//! `j = 0..=T_B` (B is the delayed robot); each cell is the clearance of A at `i` against B at
//! `j` (the minimum over volume pairs of distance − threshold, mm), from the dense clearance
//! kernel (within 1e-6 of the scene's size of the scalar reference), streamed a block of rows
//! at a time. The map is the analysis's own ([`Analysis::map`]); the formats are
//! [`crate::report::map`]'s.

use std::io::Write;

use crate::cli::error::CliError;
use crate::cli::scenario::{analyse, load};
use crate::cli::shared::{Overrides, ScenarioFile, resolve_robot};
use crate::input::scenario::Scenario;
use crate::kernel::simd::Isa;
use crate::plan::analysis::Analysis;
use crate::report::map::{
    JSON_END, csv_header, csv_rows, json_head, json_rows, pgm_header, pgm_pixels,
};

/// `workcell map`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    /// Robots A (rows, not delayed) and B (columns, delayed): 1-based numbers or names,
    /// comma-separated (default: the delayed robot's partner, then the delayed robot).
    #[arg(long, value_name = "A,B")]
    pub robots: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// CSV: a row per sample of A, a column per sample of B, clearance in mm (the default).
    #[arg(long, conflicts_with_all = ["json", "pgm"])]
    pub csv: bool,
    /// One JSON document: dims, robots, clearance matrix and B's free delays.
    #[arg(long, conflicts_with = "pgm")]
    pub json: bool,
    /// A binary greyscale PGM (P5) image: collisions black, clearance as grey.
    #[arg(long)]
    pub pgm: bool,
}

/// What to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// Clearance matrix as CSV.
    Csv,
    /// One JSON document.
    Json,
    /// A binary greyscale image.
    Pgm,
}

impl MapFormat {
    /// From the `--json` and `--pgm` flags (CSV otherwise).
    #[must_use]
    pub fn pick(json: bool, pgm: bool) -> Self {
        if json {
            Self::Json
        } else if pgm {
            Self::Pgm
        } else {
            Self::Csv
        }
    }
}

/// Robots A and B (0-based) from `--robots A,B`, or the delayed robot's partner and the delayed
/// robot (`delayed`, 0-based).
///
/// # Errors
/// Not two comma-separated robots, an unknown robot, or the same robot twice.
pub fn pick_robots(
    scenario: &Scenario,
    delayed: usize,
    robots: Option<&str>,
) -> Result<(usize, usize), CliError> {
    let n = scenario.robots.len();
    let Some(text) = robots else {
        let b = delayed.min(n.saturating_sub(1));
        let a = if b == 0 { 1 } else { 0 };
        return Ok((a, b));
    };
    let names: Vec<&str> = scenario.robots.iter().map(|r| r.name.as_str()).collect();
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [a, b] = parts.as_slice() else {
        return Err(CliError::Flag(format!(
            "--robots '{text}': expected two robots A,B (A not delayed, B delayed), e.g. --robots 1,2"
        )));
    };
    let find = |r: &str| {
        resolve_robot(scenario, r).ok_or_else(|| {
            CliError::Flag(format!(
                "--robots '{text}': no robot '{r}'; give 1 to {n} or one of {names:?}"
            ))
        })
    };
    let (a, b) = (find(a)?, find(b)?);
    if a == b {
        return Err(CliError::Flag(format!(
            "--robots '{text}': the two robots must differ"
        )));
    }
    Ok((a, b))
}

/// Rows of the map computed at a time: the output streams block by block, so memory stays
/// at a block whatever the map's size.
const BLOCK_ROWS: usize = 64;

/// `workcell map`: the scenario's analysis, then its map of robots A and B written to `out`.
///
/// # Errors
/// A bad file or flag, a scenario the analysis refuses, or a failed write.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let scenario = load(&args.scenario, &args.overrides)?;
    let analysis = analyse(&scenario)?;
    map(
        &analysis,
        args.robots.as_deref(),
        MapFormat::pick(args.json, args.pgm),
        out,
    )
}

/// Writes the analysis's map of robots A and B (`--robots`, or the delayed robot's partner and
/// the delayed robot) in `format` to `out`, a block of rows at a time.
///
/// # Errors
/// Bad `--robots`, a map too irregular to decide, or a failed write.
pub fn map(
    analysis: &Analysis,
    robots: Option<&str>,
    format: MapFormat,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let scenario = analysis.scenario();
    let (a, b) = pick_robots(scenario, analysis.delayed_robot(), robots)?;
    let map = analysis
        .map(a, b)
        .map_err(|e| CliError::Flag(format!("--robots: {e}")))?;
    if !map.complete() {
        return Err(CliError::Refused(format!(
            "{}: robots {} and {}: the motions move the arms so far between samples that the \
             exact map would have to decide more than {} sample pairs one by one",
            scenario.name,
            a + 1,
            b + 1,
            crate::input::limits::MAX_KERNEL_CELLS
        )));
    }
    let (rows, cols) = map.dims();
    let all_cols: Vec<usize> = (0..cols).collect();
    let mut grid = Vec::new();
    // Each block of rows in turn, handed to `emit` with its first row.
    let mut blocks = |emit: &mut dyn FnMut(usize, &[f64]) -> std::io::Result<()>| {
        for first in (0..rows).step_by(BLOCK_ROWS) {
            let block: Vec<usize> = (first..(first + BLOCK_ROWS).min(rows)).collect();
            map.clearance_grid_into(Isa::best(), &block, &all_cols, &mut grid);
            emit(first, &grid)?;
        }
        Ok::<(), std::io::Error>(())
    };
    match format {
        MapFormat::Csv => {
            out.write_all(csv_header(cols).as_bytes())?;
            blocks(&mut |first, grid| out.write_all(csv_rows(first, grid, cols).as_bytes()))?;
        }
        MapFormat::Json => {
            let head = json_head(
                scenario,
                (rows, cols),
                map.robots(),
                &map.free_delays(scenario.max_delay),
            );
            out.write_all(head.as_bytes())?;
            blocks(&mut |first, grid| out.write_all(json_rows(first, grid, cols).as_bytes()))?;
            out.write_all(JSON_END.as_bytes())?;
        }
        MapFormat::Pgm => {
            // Two passes: the grey scale needs the largest clearance before the first pixel.
            let mut top = 0.0_f64;
            blocks(&mut |_, grid| {
                top = grid
                    .iter()
                    .copied()
                    .filter(|c| c.is_finite())
                    .fold(top, f64::max);
                Ok(())
            })?;
            out.write_all(pgm_header(cols, rows).as_bytes())?;
            blocks(&mut |_, grid| out.write_all(&pgm_pixels(grid, top)))?;
        }
    }
    out.flush()?;
    Ok(())
}
