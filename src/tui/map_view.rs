//! The collision map view: clearance over (sample of robot A, sample of robot B) as a heat map,
//! with the current delays' path, a cursor on it, the free delays along the edge, axis ticks
//! and a legend.
//!
//! A start delay d of robot B is the path (min(k, T_A), clamp(k − d, 0, T_B)) for k = 0, 1, …:
//! along the bottom edge while B waits, then diagonally. So the map answers every delay at once
//! (Lee & Lee's collision map; O'Donnell & Lozano-Pérez's coordination diagram). The view samples
//! the map at its own resolution: the clearance grid ([`MapGrid`]) is computed by the dense
//! SIMD kernel ([`CollisionMap::clearance_grid`]) as a [`Job`] keyed on the analysis, the pair
//! and the grid's size, before the frame is drawn (inline for tests and `workcell render`).

use std::sync::Arc;

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::plan::analysis::{Analysis, Observer};
use crate::plan::retimed::Retiming;
use crate::report::text::{format_intervals, format_number, robot_name};
use crate::tui::app::{App, MainView, PlanKind, Runner};
use crate::tui::fit;
use crate::tui::jobs::{Job, Poll, Progress};
use crate::tui::palette::{ColorMode, HEAT_GLYPHS, HEAT_RAMP_16, heat, heat_level};
use crate::tui::pane;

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

/// What a grid was computed for.
#[derive(Debug, Clone)]
pub struct GridKey {
    /// The analysis.
    pub analysis: Arc<Analysis>,
    /// Robot A (columns) and robot B (rows).
    pub robots: (usize, usize),
    /// Columns and pixel rows.
    pub size: (usize, usize),
}

impl PartialEq for GridKey {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.analysis, &other.analysis)
            && self.robots == other.robots
            && self.size == other.size
    }
}

/// The map's clearance at each drawn pixel, and the free delays along its edge.
#[derive(Debug, Clone)]
pub struct MapGrid {
    /// What it was computed for.
    pub key: GridKey,
    /// Clearance, mm, pixel rows top to bottom, `size.0` per row.
    pub values: Vec<f64>,
    /// The largest finite clearance (at least 1), the top of the colour scale.
    pub top: f64,
    /// B's free start delays against A, closed intervals.
    pub free: Vec<(usize, usize)>,
    /// Whether `free` counts only this pair (not every robot and the substeps).
    pub pair_only: bool,
}

/// The sample of cell `cell` of `cells` over samples `0..=t`.
fn sample_of(cell: usize, cells: usize, t: usize) -> usize {
    (cell * (t + 1) / cells.max(1)).min(t)
}

/// Computes the grid for `key` (None when cancelled or the pair does not exist).
#[must_use]
pub fn compute_grid(key: &GridKey, progress: &Progress) -> Option<MapGrid> {
    let analysis = key.analysis.as_ref();
    let tracks = analysis.tracks();
    let (a, b) = key.robots;
    let (cols, pixel_rows) = key.size;
    // Rows are B's samples, columns A's: consecutive columns take the dense kernel.
    // The analysis keeps its maps: the view's pair is usually one the searches built.
    let map = analysis.map(b, a).ok()?;
    let (ta, tb) = (tracks.duration(a), tracks.duration(b));
    let mut rows: Vec<usize> = (0..pixel_rows)
        .map(|py| sample_of(pixel_rows - 1 - py, pixel_rows, tb))
        .collect();
    let col_samples: Vec<usize> = (0..cols).map(|px| sample_of(px, cols, ta)).collect();
    rows.dedup();
    let mut unique_rows = rows.clone();
    unique_rows.sort_unstable();
    unique_rows.dedup();
    progress.progress(0.1);
    if progress.cancelled() {
        return None;
    }
    // Every column of A when that is not much more work than the drawn ones (the dense
    // kernel is about five times faster per cell than gathering).
    let dense = ta < 5 * cols;
    let columns: Vec<usize> = if dense {
        (0..=ta).collect()
    } else {
        col_samples.clone()
    };
    let grid = map.clearance_grid(&unique_rows, &columns);
    let width = columns.len();
    let mut values = Vec::with_capacity(cols * pixel_rows);
    for py in 0..pixel_rows {
        let j = sample_of(pixel_rows - 1 - py, pixel_rows, tb);
        let r = unique_rows.binary_search(&j).unwrap_or(0);
        for (px, &i) in col_samples.iter().enumerate() {
            let c = if dense { i } else { px };
            values.push(grid.get(r * width + c).copied().unwrap_or(f64::INFINITY));
        }
    }
    progress.progress(0.9);
    let top = values
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(1.0_f64, f64::max);
    let whole = tracks.robots() == 2 && b == analysis.delayed_robot();
    let free = if whole {
        analysis.exact.free_delays.clone()
    } else {
        analysis
            .map(a, b)
            .map(|m| m.free_delays(analysis.max_delay()))
            .unwrap_or_default()
    };
    Some(MapGrid {
        key: key.clone(),
        values,
        top,
        free,
        pair_only: !whole,
    })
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

fn block(app: &App, area: Rect) -> ratatui::widgets::Block<'static> {
    let (a, b) = map_robots(app);
    let title = format!(
        " collision map: {} samples → × {} samples ↑ │ m: back to the 3-D view{} ",
        robot_name(&app.scenario, a),
        robot_name(&app.scenario, b),
        if app.scenario.robots.len() > 2 {
            " · M: next pair"
        } else {
            ""
        }
    );
    pane::block(&title, area.width, pane::Frame::default())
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
    let inner = block(app, area).inner(area);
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

impl App {
    /// Makes sure the map's grid for the next frame is computed or being computed: inline
    /// with [`Runner::Inline`], as a job otherwise. Called before each draw.
    pub fn prepare(&mut self) {
        if self.main_view != MainView::Map {
            self.pending_map = None;
            return;
        }
        let Some(layout) = crate::tui::ui::screen_layout(self.area()) else {
            return;
        };
        let Some(key) = grid_key(self, layout.view) else {
            return;
        };
        if self
            .map_grid
            .borrow()
            .as_ref()
            .is_some_and(|g| g.key == key)
        {
            self.pending_map = None;
            return;
        }
        if self.pending_map.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        match self.runner {
            Runner::Inline => {
                self.pending_map = None;
                let grid = compute_grid(&key, &Progress::default());
                self.map_grid.replace(grid.map(Arc::new));
            }
            Runner::Background => {
                let job_key = key.clone();
                self.pending_map = Some((
                    key,
                    Job::spawn(move |progress| compute_grid(&job_key, progress)),
                ));
            }
        }
    }

    /// Picks up a finished map grid. Returns whether one arrived.
    pub(crate) fn poll_map(&mut self) -> bool {
        let Some((_, job)) = &self.pending_map else {
            return false;
        };
        match job.poll() {
            Poll::Pending => false,
            Poll::Done(grid) => {
                self.map_grid.replace(Some(Arc::new(grid)));
                self.pending_map = None;
                true
            }
            Poll::Failed => {
                self.pending_map = None;
                false
            }
        }
    }

    /// How far the map's grid is, in percent, while it is computed.
    #[must_use]
    pub fn map_percent(&self) -> Option<u32> {
        self.pending_map.as_ref().map(|(_, j)| j.percent())
    }

    /// The grid for `key`: the cached one, or (inline runner) computed now.
    fn grid_for(&self, key: &GridKey) -> Option<Arc<MapGrid>> {
        if let Some(g) = self.map_grid.borrow().as_ref()
            && g.key == *key
        {
            return Some(Arc::clone(g));
        }
        if self.runner == Runner::Background {
            return None;
        }
        let grid = Arc::new(compute_grid(key, &Progress::default())?);
        self.map_grid.replace(Some(Arc::clone(&grid)));
        Some(grid)
    }
}

/// Draws the map into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let block = block(app, area);
    let inner = block.inner(area);
    block.render(area, buf);
    if app.planned.is_none() {
        Paragraph::new(app.working_text()).render(inner, buf);
        return;
    }
    let (Some(g), Some(key)) = (geometry(app, area), grid_key(app, area)) else {
        return;
    };
    let Some(grid) = app.grid_for(&key) else {
        let text = app.map_percent().map_or_else(
            || "computing the map…".to_string(),
            |p| format!("computing the map… {p} %"),
        );
        Paragraph::new(text).render(inner, buf);
        return;
    };
    let Some(planned) = &app.planned else { return };
    let tracks = planned.analysis.tracks();
    let (a, b) = g.robots;
    let (ta, tb) = g.durations;
    let (cols, pixel_rows) = g.grid_size();
    // The path of the plan in use and the cursor on it, as pixels; with the holds shown,
    // the holds' path and the start delay's beside it.
    let delays = app.delays();
    let pixel_of = |i: usize, j: usize| {
        let px = (i * cols / (ta + 1)).min(cols - 1);
        let py = pixel_rows - 1 - (j * pixel_rows / (tb + 1)).min(pixel_rows - 1);
        (px, py)
    };
    let durations = Retiming::durations(tracks);
    let in_use = app.retiming();
    let mut path = vec![Layer::None; cols * pixel_rows];
    let mut trace = |plan: &Retiming, layer: Layer| {
        for k in 0..=plan.horizon(&durations) {
            let (px, py) = pixel_of(plan.own_sample(a, k, ta), plan.own_sample(b, k, tb));
            if let Some(slot) = path.get_mut(py * cols + px) {
                *slot = (*slot).max(layer);
            }
        }
    };
    let holds_shown = app.shown_plan == PlanKind::Holds;
    // The start delay found, when one works (else there is no diagonal to compare with).
    let start_found = app.found.is_some_and(|f| f.delay.is_some());
    if holds_shown && start_found {
        trace(&Retiming::Delays(app.start_delays()), Layer::StartDelay);
    }
    trace(&in_use, Layer::InUse);
    if holds_shown && let Some(holds) = app.holds_retiming() {
        trace(&holds, Layer::Holds);
    }
    let cursor = pixel_of(
        in_use.own_sample(a, app.sample, ta),
        in_use.own_sample(b, app.sample, tb),
    );
    let value = |px: usize, py: usize| grid.values.get(py * cols + px).copied();
    let mode = app.colors;
    for row in 0..usize::from(g.plot.height) {
        let y = g.plot.y + u16::try_from(row).unwrap_or(0);
        for col in 0..cols {
            let x = g.plot.x + u16::try_from(col).unwrap_or(0);
            let Some(cell) = buf.cell_mut((x, y)) else {
                continue;
            };
            if mode.glyphs() {
                let layer = path.get(row * cols + col).copied().unwrap_or(Layer::None);
                let (symbol, style) = if (col, row) == cursor {
                    ("◆", Style::default())
                } else if let Some(glyph) = layer.glyph() {
                    (glyph, Style::default())
                } else {
                    match value(col, row) {
                        Some(c) if c < 0.0 => ("╳", Style::default()),
                        Some(c) => (HEAT_GLYPHS[mono_level(c, grid.top)], Style::default()),
                        None => (" ", Style::default()),
                    }
                };
                cell.set_symbol(symbol).set_style(style);
            } else {
                let colour_at = |py: usize| {
                    let layer = path.get(py * cols + col).copied().unwrap_or(Layer::None);
                    if (col, py) == cursor {
                        Color::Yellow
                    } else if let Some(c) = layer.color() {
                        c
                    } else {
                        value(col, py).map_or(Color::Reset, |c| heat_color(c, grid.top, mode))
                    }
                };
                cell.set_symbol("▀").set_style(
                    Style::default()
                        .fg(colour_at(2 * row))
                        .bg(colour_at(2 * row + 1)),
                );
            }
        }
    }
    // B's ticks down the left margin: its last sample at the top, 0 at the bottom.
    let tick = Style::default().fg(Color::DarkGray);
    let mw = usize::from(g.margin.width.saturating_sub(1));
    let last_row = g.plot.y + g.plot.height - 1;
    let mid_row = g.plot.y + (g.plot.height - 1) / 2;
    for (y, label) in [
        (g.plot.y, tb.to_string()),
        (mid_row, (tb / 2).to_string()),
        (last_row, "0".to_string()),
    ] {
        buf.set_string(g.margin.x, y, format!("{label:>mw$}┤"), tick);
    }
    for y in g.plot.y..=last_row {
        if let Some(cell) = buf.cell_mut((g.margin.x + g.margin.width - 1, y))
            && cell.symbol() == " "
        {
            cell.set_symbol("│").set_style(tick);
        }
    }
    buf.set_string(g.margin.x, g.edge_y, format!("{:>mw$} ", "d"), tick);
    // Free delays along the bottom edge: delay d starts its path at A's sample d.
    let is_free = |delay: usize| grid.free.iter().any(|&(lo, hi)| (lo..=hi).contains(&delay));
    let d = delays.of(b).saturating_sub(delays.of(a));
    for col in 0..cols {
        let delay = sample_of(col, cols, ta);
        let x = g.plot.x + u16::try_from(col).unwrap_or(0);
        if let Some(cell) = buf.cell_mut((x, g.edge_y)) {
            if delay == d && app.delay_applied && !app.holds_applied() {
                cell.set_symbol("▲")
                    .set_style(Style::default().fg(Color::Yellow));
            } else if is_free(delay) {
                cell.set_symbol("▴")
                    .set_style(Style::default().fg(Color::Green));
            } else {
                cell.set_symbol("×")
                    .set_style(Style::default().fg(Color::Red));
            }
        }
    }
    if let Some(y) = g.ticks_y {
        render_a_ticks(app, &g, y, buf);
    }
    if let Some(y) = g.legend_y {
        let line = legend(mode, grid.top, &grid, holds_shown, start_found);
        let x = g.margin.x;
        let width = g.plot.width + g.margin.width;
        buf.set_line(x, y, &fit::truncate(&line, usize::from(width)), width);
    }
}

/// Which path a map pixel is on, the later drawn over the earlier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Layer {
    /// On no path.
    None,
    /// The start delay's path, drawn beside the holds'.
    StartDelay,
    /// The path of the plan in use.
    InUse,
    /// The holds' path: along the axes where a robot is held at a via point.
    Holds,
}

impl Layer {
    fn glyph(self) -> Option<&'static str> {
        match self {
            Self::None => None,
            Self::StartDelay => Some("·"),
            Self::InUse => Some("•"),
            Self::Holds => Some("○"),
        }
    }

    fn color(self) -> Option<Color> {
        match self {
            Self::None => None,
            Self::StartDelay => Some(Color::Cyan),
            Self::InUse => Some(Color::White),
            Self::Holds => Some(Color::Magenta),
        }
    }
}

/// The 5-glyph level of a clearance without colour.
fn mono_level(c: f64, top: f64) -> usize {
    let u = (c / top.max(1.0)).clamp(0.0, 1.0);
    // u in [0, 1] times 5 fits a usize.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let level = (u * 5.0).floor() as usize;
    level.min(HEAT_GLYPHS.len() - 1)
}

/// A clearance's colour in `mode` (red for collision).
fn heat_color(c: f64, top: f64, mode: ColorMode) -> Color {
    if mode.few_colors() {
        if c < 0.0 {
            Color::Red
        } else {
            HEAT_RAMP_16[heat_level(c, top)]
        }
    } else {
        heat(c, top)
    }
}

fn render_a_ticks(app: &App, g: &MapGeometry, y: u16, buf: &mut Buffer) {
    let (a, _) = g.robots;
    let ta = g.durations.0;
    let tick = Style::default().fg(Color::DarkGray);
    let width = usize::from(g.plot.width);
    let mut row = vec![' '; width];
    let mut put = |at: usize, text: &str| {
        let start = at.min(width.saturating_sub(text.chars().count()));
        for (k, c) in text.chars().enumerate() {
            if let Some(slot) = row.get_mut(start + k) {
                *slot = c;
            }
        }
    };
    put(0, "0");
    let mid = ta / 2;
    let mid_text = mid.to_string();
    put((width / 2).saturating_sub(mid_text.len() / 2), &mid_text);
    let end_text = ta.to_string();
    put(width.saturating_sub(end_text.len()), &end_text);
    let label = format!(" {} sample →", robot_name(&app.scenario, a));
    // The axis name goes in the widest gap, between 0 and the middle.
    let gap = (width / 2).saturating_sub(mid_text.len() / 2 + 2);
    if fit::str_width(&label) <= gap {
        put(2, &label);
    }
    let text: String = row.into_iter().collect();
    buf.set_string(g.plot.x, y, text, tick);
}

/// The map's legend: the colour (or glyph) scale with its unit, collision, path, cursor and
/// the free-delay marks.
fn legend(
    mode: ColorMode,
    top: f64,
    grid: &MapGrid,
    holds_shown: bool,
    start_found: bool,
) -> Line<'static> {
    let dim = Style::default().fg(Color::DarkGray);
    let mut spans = vec![Span::styled(" clearance 0 ", dim)];
    if mode.glyphs() {
        spans.push(Span::raw(format!("[{}]", HEAT_GLYPHS.concat())));
    } else if mode.few_colors() {
        for c in HEAT_RAMP_16 {
            spans.push(Span::styled("█", Style::default().fg(c)));
        }
    } else {
        for k in 0..8 {
            let c = top * crate::input::motion::to_f64(k) / 7.0;
            spans.push(Span::styled("█", Style::default().fg(heat(c, top))));
        }
    }
    spans.push(Span::styled(
        format!(" {} mm · ", format_number(top.round())),
        dim,
    ));
    let (hit, path, now) = if mode.glyphs() {
        ("╳", "•", "◆")
    } else {
        ("█", "█", "█")
    };
    spans.push(Span::styled(hit, Style::default().fg(Color::Red)));
    spans.push(Span::styled(" collision · ", dim));
    spans.push(Span::styled(path, Style::default().fg(Color::White)));
    spans.push(Span::styled(" path · ", dim));
    if holds_shown {
        let layers: &[Layer] = if start_found {
            &[Layer::Holds, Layer::StartDelay]
        } else {
            &[Layer::Holds]
        };
        for &layer in layers {
            let (glyph, color) = (layer.glyph(), layer.color());
            spans.push(Span::styled(
                if mode.glyphs() {
                    glyph.unwrap_or(" ")
                } else {
                    "█"
                },
                Style::default().fg(color.unwrap_or(Color::Reset)),
            ));
            spans.push(Span::styled(
                if layer == Layer::Holds {
                    " holds · "
                } else {
                    " start delay · "
                },
                dim,
            ));
        }
    }
    spans.push(Span::styled(now, Style::default().fg(Color::Yellow)));
    spans.push(Span::styled(" now · d: ", dim));
    spans.push(Span::styled("▴", Style::default().fg(Color::Green)));
    spans.push(Span::styled(" free ", dim));
    spans.push(Span::styled("×", Style::default().fg(Color::Red)));
    spans.push(Span::styled(" blocked", dim));
    let free = format_intervals(&grid.free);
    spans.push(Span::styled(
        format!(
            " · free delays{}: {}",
            if grid.pair_only { " (this pair)" } else { "" },
            if free.is_empty() { "none" } else { &free }
        ),
        dim,
    ));
    Line::from(spans)
}
