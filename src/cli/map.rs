//! `workcell map FILE [--robots A,B] --csv|--json|--pgm`: the collision map of two robots.
//!
//! Rows are robot A's samples `i = 0..=T_A` (A is not delayed), columns robot B's samples
//! `j = 0..=T_B` (B is the delayed robot); each cell is the clearance of A at `i` against B at
//! `j` (the minimum over volume pairs of distance − threshold, mm), exactly as the reference
//! measures it.
//!
//! - CSV: a header `i\j,0,1,…`, then one line per row `i`, clearances with 3 decimals.
//! - JSON: `rows`, `cols`, `robots`, `margin_mm`, `clearance_mm` (the matrix, full precision),
//!   `max_delay` and `free_delays` (B's free delays against A as `[from, to]` intervals).
//! - PGM: a binary P5 greyscale image `cols` wide and `rows` high, row `i` = 0 at the top:
//!   colliding cells black (0), free cells from 1 (touching) to 255 (the map's largest clearance).

use std::fmt::Write as _;

use rayon::prelude::*;
use serde_json::json;

use crate::cli::CliError;
use crate::cli::args::resolve_robot;
use crate::collision::Tracks;
use crate::collision_map::CollisionMap;
use crate::scenario::Scenario;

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

/// The map of `scenario`'s robots A and B in `format`, as bytes.
///
/// # Errors
/// Bad `--robots`.
pub fn map(
    scenario: &Scenario,
    delayed: usize,
    robots: Option<&str>,
    format: MapFormat,
) -> Result<Vec<u8>, CliError> {
    let (a, b) = pick_robots(scenario, delayed, robots)?;
    let tracks = Tracks::new(scenario);
    let map =
        CollisionMap::new(&tracks, a, b).map_err(|e| CliError::Flag(format!("--robots: {e}")))?;
    let (rows, cols) = map.dims();
    // Exact per cell (the reference's numbers); rows in parallel.
    let matrix: Vec<Vec<f64>> = (0..rows)
        .into_par_iter()
        .map(|i| (0..cols).map(|j| map.clearance(i, j)).collect())
        .collect();
    Ok(match format {
        MapFormat::Csv => csv(&matrix, cols).into_bytes(),
        MapFormat::Json => json_text(scenario, &map, &matrix).into_bytes(),
        MapFormat::Pgm => pgm(&matrix, rows, cols),
    })
}

fn csv(matrix: &[Vec<f64>], cols: usize) -> String {
    let mut out = String::from("i\\j");
    for j in 0..cols {
        let _ = write!(out, ",{j}");
    }
    out.push('\n');
    for (i, row) in matrix.iter().enumerate() {
        let _ = write!(out, "{i}");
        for c in row {
            let _ = write!(out, ",{c:.3}");
        }
        out.push('\n');
    }
    out
}

fn json_text(scenario: &Scenario, map: &CollisionMap, matrix: &[Vec<f64>]) -> String {
    let (a, b) = map.robots();
    let robot = |r: usize| {
        json!({
            "index": r + 1,
            "name": scenario.robots.get(r).map_or("", |x| x.name.as_str()),
        })
    };
    let doc = json!({
        "scenario": scenario.name,
        "rows": map.rows(),
        "cols": map.cols(),
        "robots": { "a": robot(a), "b": robot(b) },
        "margin_mm": scenario.margin_mm,
        "clearance_mm": matrix,
        "max_delay": scenario.max_delay,
        "free_delays": map.free_delays(scenario.max_delay),
    });
    let mut text = doc.to_string();
    text.push('\n');
    text
}

fn pgm(matrix: &[Vec<f64>], rows: usize, cols: usize) -> Vec<u8> {
    let top = matrix
        .iter()
        .flatten()
        .copied()
        .filter(|c| c.is_finite())
        .fold(0.0_f64, f64::max);
    let mut out = format!("P5\n{cols} {rows}\n255\n").into_bytes();
    out.reserve(rows * cols);
    for c in matrix.iter().flatten() {
        let grey = if *c < 0.0 {
            0
        } else {
            let u = if top > 0.0 {
                (c / top).clamp(0.0, 1.0)
            } else {
                1.0
            };
            // 1 + 254·u is in [1, 255], so the cast neither truncates nor wraps.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let g = (1.0 + 254.0 * u).round() as u8;
            g
        };
        out.push(grey);
    }
    out
}
