//! The collision map view: clearance over (sample of robot A, sample of robot B) as a heat map,
//! with the current delay's path, a cursor on it, and the free delays along the edge.
//!
//! A start delay d of robot B is the path (min(k, T_A), clamp(k − d, 0, T_B)) for k = 0, 1, …:
//! along the bottom edge while B waits, then diagonally. So the map answers every delay at once
//! (Lee & Lee's collision map; O'Donnell & Lozano-Pérez's coordination diagram). The view samples
//! the map at its own resolution, so it stays cheap for long motions.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::widgets::{Block, Paragraph, Widget};

use crate::tui::app::App;

/// The robots the map shows: (A, not delayed; B, delayed).
#[must_use]
pub fn map_robots(app: &App) -> (usize, usize) {
    let b = app.delayed_robot();
    let a = if b == 0 { 1 } else { 0 };
    (a, b)
}

/// Heat colour: red for collision, then dark to bright teal with clearance.
fn heat(c: f64, top: f64) -> Color {
    if c < 0.0 {
        return Color::Rgb(200, 30, 30);
    }
    let u = (c / top.max(1.0)).clamp(0.0, 1.0);
    // Rounded to whole colour steps so the picture is stable to the last bit.
    let level = |lo: f64, hi: f64| -> u8 {
        let v = (lo + (hi - lo) * u).round().clamp(0.0, 255.0);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let v = v as u8;
        v
    };
    Color::Rgb(level(20.0, 120.0), level(40.0, 230.0), level(60.0, 200.0))
}

/// Draws the map into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let (a, b) = map_robots(app);
    let name = |r: usize| app.scenario.robots.get(r).map_or("?", |x| x.name.as_str());
    let block = Block::bordered().title(format!(
        " collision map: {} samples → × {} samples ↑ │ m: back to the 3-D view ",
        name(a),
        name(b)
    ));
    let inner = block.inner(area);
    block.render(area, buf);
    let Some(planned) = &app.planned else {
        Paragraph::new(app.working_text()).render(inner, buf);
        return;
    };
    let tracks = planned.analysis.tracks();
    if tracks.robots() < 2 || inner.width < 8 || inner.height < 4 {
        return;
    }
    let (ta, tb) = (tracks.duration(a), tracks.duration(b));
    // Columns map to A's samples, half-rows to B's; the bottom row is the free-delay edge.
    let cols = usize::from(inner.width);
    let pixel_rows = usize::from(inner.height - 1) * 2;
    let sample_of = |cell: usize, cells: usize, t: usize| (cell * (t + 1) / cells.max(1)).min(t);
    let mut grid = vec![0.0_f64; cols * pixel_rows];
    for (py, row) in grid.chunks_mut(cols).enumerate() {
        let j = sample_of(pixel_rows - 1 - py, pixel_rows, tb);
        for (px, cell) in row.iter_mut().enumerate() {
            *cell = tracks.cell_clearance(a, sample_of(px, cols, ta), b, j);
        }
    }
    let top = grid
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(1.0_f64, f64::max);
    // The current delay's path and the cursor on it, as pixels.
    let delays = app.delays();
    let d = delays.of(b);
    let pixel_of = |i: usize, j: usize| {
        let px = (i * cols / (ta + 1)).min(cols - 1);
        let py = pixel_rows - 1 - (j * pixel_rows / (tb + 1)).min(pixel_rows - 1);
        (px, py)
    };
    let mut path = vec![false; cols * pixel_rows];
    for k in 0..=tracks.horizon(delays.as_slice()) {
        let (px, py) = pixel_of(
            tracks.local_sample(a, delays.of(a), k),
            tracks.local_sample(b, d, k),
        );
        path[py * cols + px] = true;
    }
    let cursor = pixel_of(
        tracks.local_sample(a, delays.of(a), app.sample),
        tracks.local_sample(b, d, app.sample),
    );
    let colour_at = |px: usize, py: usize| {
        if (px, py) == cursor {
            Color::Yellow
        } else if path[py * cols + px] {
            Color::White
        } else {
            heat(grid[py * cols + px], top)
        }
    };
    for row in 0..pixel_rows / 2 {
        for col in 0..cols {
            let (x, y) = (
                inner.x + u16::try_from(col).unwrap_or(0),
                inner.y + u16::try_from(row).unwrap_or(0),
            );
            if let Some(cell) = buf.cell_mut((x, y)) {
                cell.set_symbol("▀").set_style(
                    Style::default()
                        .fg(colour_at(col, 2 * row))
                        .bg(colour_at(col, 2 * row + 1)),
                );
            }
        }
    }
    // Free delays along the bottom edge: delay d starts its path at A's sample d.
    let free = &planned.analysis.exact.free_delays;
    let is_free = |delay: usize| free.iter().any(|&(lo, hi)| (lo..=hi).contains(&delay));
    let y = inner.y + inner.height - 1;
    for col in 0..cols {
        let delay = sample_of(col, cols, ta);
        let x = inner.x + u16::try_from(col).unwrap_or(0);
        if let Some(cell) = buf.cell_mut((x, y)) {
            if delay == d && app.delay_applied {
                cell.set_symbol("▲")
                    .set_style(Style::default().fg(Color::Yellow));
            } else if is_free(delay) {
                cell.set_symbol("▴")
                    .set_style(Style::default().fg(Color::Green));
            } else {
                cell.set_symbol("·")
                    .set_style(Style::default().fg(Color::Red));
            }
        }
    }
}
