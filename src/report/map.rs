//! `map`: the collision map of two robots as CSV, JSON or a PGM image, a block of rows at a
//! time (the command computes each block's clearances and hands them here).
//!
//! - CSV: a header `i\j,0,1,…`, then one line per row `i`, clearances with 3 decimals.
//! - JSON: `rows`, `cols`, `robots`, `margin_mm`, `clearance_mm` (the matrix, full precision),
//!   `max_delay` and `free_delays` (B's free delays against A as `[from, to]` intervals).
//! - PGM: a binary P5 greyscale image `cols` wide and `rows` high, row `i` = 0 at the top:
//!   colliding cells black (0), free cells from 1 (touching) to 255 (the map's largest clearance).

use std::fmt::Write as _;

use serde_json::json;

use crate::input::scenario::Scenario;

/// The CSV header line: `i\j,0,1,…`.
#[must_use]
pub fn csv_header(cols: usize) -> String {
    let mut header = String::from("i\\j");
    for j in 0..cols {
        let _ = write!(header, ",{j}");
    }
    header.push('\n');
    header
}

/// The CSV lines of a block of rows, the first of which is row `first`.
#[must_use]
pub fn csv_rows(first: usize, grid: &[f64], cols: usize) -> String {
    let mut out = String::new();
    for (r, row) in grid.chunks(cols.max(1)).enumerate() {
        let _ = write!(out, "{}", first + r);
        for c in row {
            let _ = write!(out, ",{c:.3}");
        }
        out.push('\n');
    }
    out
}

/// The JSON document up to its `clearance_mm` matrix: the map's size, its robots A and B
/// (0-based), the margin, and B's free delays up to the scenario's `max_delay`.
#[must_use]
pub fn json_head(
    s: &Scenario,
    (rows, cols): (usize, usize),
    (a, b): (usize, usize),
    free_delays: &[(usize, usize)],
) -> String {
    let robot = |r: usize| {
        json!({
            "index": r + 1,
            "name": s.robots.get(r).map_or("", |x| x.name.as_str()),
        })
    };
    let head = json!({
        "scenario": s.name,
        "rows": rows,
        "cols": cols,
        "robots": { "a": robot(a), "b": robot(b) },
        "margin_mm": s.margin_mm,
        "max_delay": s.max_delay,
        "free_delays": free_delays,
    })
    .to_string();
    // The head's object without its closing brace, then the matrix streamed into it.
    let open = head.strip_suffix('}').unwrap_or(&head);
    format!("{open},\"clearance_mm\":[")
}

/// The JSON matrix rows of a block of rows, the first of which is row `first`.
#[must_use]
pub fn json_rows(first: usize, grid: &[f64], cols: usize) -> String {
    let mut out = String::new();
    for (r, row) in grid.chunks(cols.max(1)).enumerate() {
        if first + r > 0 {
            out.push(',');
        }
        out.push('[');
        for (j, c) in row.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            // JSON has no infinity or NaN: those cells are null.
            if c.is_finite() {
                let _ = write!(out, "{}", serde_json::Value::from(*c));
            } else {
                out.push_str("null");
            }
        }
        out.push(']');
    }
    out
}

/// The JSON document's close, after the last row.
pub const JSON_END: &str = "]}\n";

/// The PGM header of a `cols` × `rows` image.
#[must_use]
pub fn pgm_header(cols: usize, rows: usize) -> String {
    format!("P5\n{cols} {rows}\n255\n")
}

/// A block's pixels, against the map's largest clearance `top`.
#[must_use]
pub fn pgm_pixels(grid: &[f64], top: f64) -> Vec<u8> {
    grid.iter().map(|&c| grey(c, top)).collect()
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
