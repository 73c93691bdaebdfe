//! Where the collision map's parts sit on screen: the plot, the ticks, the cell under the mouse.

use crate::tui::state::map_grid::{GridKey, sample_of};
use std::sync::Arc;

use ratatui::layout::{Position, Rect};

use crate::tui::state::App;
/// The robots the map shows: (A, not delayed; B, delayed), the user's pair when chosen.
#[must_use]
pub fn map_robots(app: &App) -> (usize, usize) {
    let n = app.scenario.robots.len();
    if let Some((a, b)) = app.map_pair
        && a < n
        && b < n
        && a != b
    {
        return (a, b);
    }
    let b = app.delayed_robot();
    let a = if b == 0 { 1 } else { 0 };
    (a, b)
}

/// Where the parts of the map are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGeometry {
    /// The heat map's cells.
    pub plot: Rect,
    /// The row of free-delay marks, under the plot.
    pub edge_y: u16,
    /// The row of A's tick labels.
    pub ticks_y: Option<u16>,
    /// The legend row.
    pub legend_y: Option<u16>,
    /// The left margin with B's ticks.
    pub margin: Rect,
    /// A and B.
    pub robots: (usize, usize),
    /// A's and B's last samples.
    pub durations: (usize, usize),
    /// Pixels per cell, vertically (2 with half blocks, 1 with glyphs).
    pub per_cell: usize,
}

impl MapGeometry {
    /// Columns and pixel rows of the grid.
    #[must_use]
    pub fn grid_size(&self) -> (usize, usize) {
        (
            usize::from(self.plot.width),
            usize::from(self.plot.height) * self.per_cell,
        )
    }
}

/// The map's layout in `area` (the whole main view), once the analysis is ready.
#[must_use]
pub fn geometry(app: &App, area: Rect) -> Option<MapGeometry> {
    let planned = app.planned.as_ref()?;
    let tracks = planned.analysis.tracks();
    let (a, b) = map_robots(app);
    if tracks.robots() < 2 || a >= tracks.robots() || b >= tracks.robots() {
        return None;
    }
    // Inside the view's border (the view draws the block with its title).
    let inner = ratatui::widgets::Block::bordered().inner(area);
    let (ta, tb) = (tracks.duration(a), tracks.duration(b));
    let margin_w = u16::try_from(tb.to_string().len() + 1).unwrap_or(4);
    // Under the plot: the free-delay edge, A's ticks, the legend, as rows allow.
    let below: u16 = if inner.height >= 10 {
        3
    } else if inner.height >= 6 {
        2
    } else {
        1
    };
    if inner.width < margin_w + 8 || inner.height < below + 3 {
        return None;
    }
    let plot = Rect {
        x: inner.x + margin_w,
        y: inner.y,
        width: inner.width - margin_w,
        height: inner.height - below,
    };
    let edge_y = plot.y + plot.height;
    Some(MapGeometry {
        plot,
        edge_y,
        ticks_y: (below >= 2).then_some(edge_y + 1),
        legend_y: (below >= 3).then_some(edge_y + 2),
        margin: Rect {
            x: inner.x,
            y: inner.y,
            width: margin_w,
            height: plot.height + 1,
        },
        robots: (a, b),
        durations: (ta, tb),
        per_cell: if app.colors.glyphs() { 1 } else { 2 },
    })
}

/// The key of the grid the map needs in `area`.
#[must_use]
pub fn grid_key(app: &App, area: Rect) -> Option<GridKey> {
    let g = geometry(app, area)?;
    Some(GridKey {
        analysis: Arc::clone(&app.planned.as_ref()?.analysis),
        robots: g.robots,
        size: g.grid_size(),
    })
}

/// The map cell (A's sample, B's sample) under a screen position, if it is on the plot or the
/// free-delay edge (the edge is B's sample 0).
#[must_use]
pub fn cell_at(app: &App, area: Rect, at: Position) -> Option<(usize, usize)> {
    let g = geometry(app, area)?;
    let (cols, pixel_rows) = g.grid_size();
    if at.x < g.plot.x || at.x >= g.plot.x + g.plot.width {
        return None;
    }
    let px = usize::from(at.x - g.plot.x);
    let i = sample_of(px, cols, g.durations.0);
    if at.y == g.edge_y {
        return Some((i, 0));
    }
    if !g.plot.contains(at) {
        return None;
    }
    let py = usize::from(at.y - g.plot.y) * g.per_cell;
    let j = sample_of(pixel_rows - 1 - py, pixel_rows, g.durations.1);
    Some((i, j))
}
