//! `workcell map FILE [--robots A,B] --csv|--json|--pgm`: the collision map of two robots.
//!
//! Rows are robot A's samples `i = 0..=T_A` (A is not delayed), columns robot B's samples
//! `j = 0..=T_B` (B is the delayed robot); each cell is the clearance of A at `i` against B at
//! `j` (the minimum over volume pairs of distance − threshold, mm), from the dense clearance
//! kernel (within 1e-6 of the scene's size of the scalar reference), streamed a block of rows
//! at a time.
//!
//! - CSV: a header `i\j,0,1,…`, then one line per row `i`, clearances with 3 decimals.
//! - JSON: `rows`, `cols`, `robots`, `margin_mm`, `clearance_mm` (the matrix, full precision),
//!   `max_delay` and `free_delays` (B's free delays against A as `[from, to]` intervals).
//! - PGM: a binary P5 greyscale image `cols` wide and `rows` high, row `i` = 0 at the top:
//!   colliding cells black (0), free cells from 1 (touching) to 255 (the map's largest clearance).

use std::fmt::Write as _;
use std::io::Write;

use serde_json::json;

use crate::cli::CliError;
use crate::cli::args::resolve_robot;
use crate::collision::Tracks;
use crate::collision::map::CollisionMap;
use crate::input::scenario::Scenario;
use crate::kernel::simd::Isa;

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

/// Writes the map of `scenario`'s robots A and B in `format` to `out`, a block of rows at a
/// time (clearances from the dense kernel, within 1e-6 of the scene's size of the reference).
///
/// # Errors
/// Bad `--robots`, or a failed write.
pub fn map(
    scenario: &Scenario,
    delayed: usize,
    robots: Option<&str>,
    format: MapFormat,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let (a, b) = pick_robots(scenario, delayed, robots)?;
    let tracks = Tracks::new(scenario);
    let map =
        CollisionMap::new(&tracks, a, b).map_err(|e| CliError::Flag(format!("--robots: {e}")))?;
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
            let mut header = String::from("i\\j");
            for j in 0..cols {
                let _ = write!(header, ",{j}");
            }
            writeln!(out, "{header}")?;
            blocks(&mut |first, grid| {
                let mut line = String::new();
                for (r, row) in grid.chunks(cols.max(1)).enumerate() {
                    line.clear();
                    let _ = write!(line, "{}", first + r);
                    for c in row {
                        let _ = write!(line, ",{c:.3}");
                    }
                    writeln!(out, "{line}")?;
                }
                Ok(())
            })?;
        }
        MapFormat::Json => {
            let robot = |r: usize| {
                json!({
                    "index": r + 1,
                    "name": scenario.robots.get(r).map_or("", |x| x.name.as_str()),
                })
            };
            let (ra, rb) = map.robots();
            let head = json!({
                "scenario": scenario.name,
                "rows": rows,
                "cols": cols,
                "robots": { "a": robot(ra), "b": robot(rb) },
                "margin_mm": scenario.margin_mm,
                "max_delay": scenario.max_delay,
                "free_delays": map.free_delays(scenario.max_delay),
            })
            .to_string();
            // The head's object without its closing brace, then the matrix streamed into it.
            let open = head.strip_suffix('}').unwrap_or(&head);
            write!(out, "{open},\"clearance_mm\":[")?;
            blocks(&mut |first, grid| {
                let mut line = String::new();
                for (r, row) in grid.chunks(cols.max(1)).enumerate() {
                    line.clear();
                    if first + r > 0 {
                        line.push(',');
                    }
                    line.push('[');
                    for (j, c) in row.iter().enumerate() {
                        if j > 0 {
                            line.push(',');
                        }
                        // JSON has no infinity or NaN: those cells are null.
                        if c.is_finite() {
                            let _ = write!(line, "{}", serde_json::Value::from(*c));
                        } else {
                            line.push_str("null");
                        }
                    }
                    line.push(']');
                    out.write_all(line.as_bytes())?;
                }
                Ok(())
            })?;
            writeln!(out, "]}}")?;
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
            write!(out, "P5\n{cols} {rows}\n255\n")?;
            blocks(&mut |_, grid| {
                let pixels: Vec<u8> = grid.iter().map(|&c| grey(c, top)).collect();
                out.write_all(&pixels)
            })?;
        }
    }
    out.flush()?;
    Ok(())
}

/// A cell's grey level: collisions (and undefined clearances) black, then 1 (touching) to 255
/// (the map's largest clearance).
fn grey(c: f64, top: f64) -> u8 {
    if c.is_nan() || c < 0.0 {
        return 0;
    }
    let u = if top > 0.0 {
        (c / top).clamp(0.0, 1.0)
    } else {
        1.0
    };
    // 1 + 254·u is in [1, 255], so the cast neither truncates nor wraps.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let g = (1.0 + 254.0 * u).round() as u8;
    g
}
