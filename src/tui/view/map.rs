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

use crate::tui::layout::map::{MapGeometry, geometry, grid_key, map_robots};
use crate::tui::state::map_grid::{MapGrid, sample_of};
use crate::tui::view::scroll_pane;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::kernel::format::format_number;
use crate::plan::retimed::Retiming;
use crate::report::text::{format_intervals, robot_name};
use crate::tui::palette::{ColorMode, HEAT_GLYPHS, HEAT_RAMP_16, heat, heat_level};
use crate::tui::state::{App, PlanKind};
use crate::tui::text_fit;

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
    let Some(grid) = app.map_grid(&key) else {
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
        let line = legend(mode, grid.top, grid, holds_shown, start_found);
        let x = g.margin.x;
        let width = g.plot.width + g.margin.width;
        buf.set_line(x, y, &text_fit::truncate(&line, usize::from(width)), width);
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
    if text_fit::str_width(&label) <= gap {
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
    scroll_pane::block(&title, area.width, scroll_pane::Frame::default())
}
