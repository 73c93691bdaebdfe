//! A bordered, scrollable pane of wrapped text that says what it hides.
//!
//! Every text pane of the app is drawn here: its lines wrap with a hanging indent
//! ([`crate::tui::text_fit`]); when they do not all fit, the bottom border says `+N more ↓`, the top
//! border `↑ N above`, and a scrollbar runs down the right border. A focused pane has a thick
//! border (visible without colour). Each draw returns a [`PaneReport`] so tests can check that
//! nothing is lost silently.

use crate::tui::layout::scroll::window;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::scrollbar;
use ratatui::text::{Line, Span};
use ratatui::widgets::{
    Block, BorderType, Scrollbar, ScrollbarOrientation, ScrollbarState, StatefulWidget, Widget,
};

use crate::tui::text_fit::{self, Row};
/// What a drawn pane showed, for checks.
#[derive(Debug, Clone, PartialEq)]
pub struct PaneReport {
    /// The pane's name.
    pub name: String,
    /// Where it was drawn, border included.
    pub area: Rect,
    /// Its full title.
    pub title: String,
    /// The logical lines' texts.
    pub sources: Vec<String>,
    /// Every wrapped row.
    pub rows: Vec<Row>,
    /// The first row shown.
    pub first: usize,
    /// How many rows were shown.
    pub shown: usize,
}

impl PaneReport {
    /// Whether some rows are hidden (and the borders say so).
    #[must_use]
    pub fn hides_rows(&self) -> bool {
        self.shown < self.rows.len()
    }
}

/// How to draw a pane's frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Frame {
    /// Thick border and bold title.
    pub focused: bool,
    /// Border colour.
    pub color: Option<Color>,
}

/// A block with a fitted title; focused blocks get a thick border.
#[must_use]
pub fn block(title: &str, width: u16, frame: Frame) -> Block<'static> {
    let room = usize::from(width.saturating_sub(4));
    let title = text_fit::fit_str(title, room);
    let mut style = Style::default();
    if let Some(c) = frame.color {
        style = style.fg(c);
    }
    let mut block = Block::bordered().border_style(style);
    if frame.focused {
        block = block.border_type(BorderType::Thick).title(Span::styled(
            title,
            Style::default().add_modifier(Modifier::BOLD),
        ));
    } else {
        block = block.title(title);
    }
    block
}

/// Draws `lines` (logical lines, wrapped here) in a bordered pane scrolled to `scroll`.
pub fn draw(
    name: &str,
    title: &str,
    lines: &[Line<'_>],
    scroll: usize,
    frame: Frame,
    area: Rect,
    buf: &mut Buffer,
) -> PaneReport {
    let inner_width = usize::from(area.width.saturating_sub(2));
    let rows = text_fit::wrap(lines, inner_width);
    draw_rows(name, title, lines, rows, scroll, frame, area, buf)
}

/// Draws already wrapped rows in a bordered pane.
#[allow(clippy::too_many_arguments)]
pub fn draw_rows(
    name: &str,
    title: &str,
    lines: &[Line<'_>],
    rows: Vec<Row>,
    scroll: usize,
    frame: Frame,
    area: Rect,
    buf: &mut Buffer,
) -> PaneReport {
    let block = block(title, area.width, frame);
    let inner = block.inner(area);
    block.render(area, buf);
    let (first, shown) = window(rows.len(), usize::from(inner.height), scroll);
    for (k, row) in rows.iter().skip(first).take(shown).enumerate() {
        let y = inner.y + u16::try_from(k).unwrap_or(0);
        buf.set_line(inner.x, y, &row.line, inner.width);
    }
    let report = PaneReport {
        name: name.to_string(),
        area,
        title: title.to_string(),
        sources: lines.iter().map(text_fit::line_text).collect(),
        rows,
        first,
        shown,
    };
    mark_hidden(&report, area, buf);
    report
}

/// The "more" markers and the scrollbar of a pane that hides rows.
fn mark_hidden(report: &PaneReport, area: Rect, buf: &mut Buffer) {
    if !report.hides_rows() {
        return;
    }
    let below = report
        .rows
        .len()
        .saturating_sub(report.first + report.shown);
    mark(area, report.first, below, buf);
}

/// Marks a bordered area whose content runs `above` rows above and `below` rows below what it
/// shows: `↑ N above · +M more ↓` on the bottom border and a scrollbar on the right one.
pub fn mark(area: Rect, above: usize, below: usize, buf: &mut Buffer) {
    if (above == 0 && below == 0) || area.height < 3 || area.width < 8 {
        return;
    }
    let style = Style::default()
        .fg(Color::Yellow)
        .add_modifier(Modifier::BOLD);
    let right = area.x + area.width - 1;
    let mut parts = Vec::new();
    if above > 0 {
        parts.push(format!("↑ {above} above"));
    }
    if below > 0 {
        parts.push(format!("+{below} more ↓"));
    }
    let text = format!(" {} ", parts.join(" · "));
    let text = text_fit::fit_str(&text, usize::from(area.width.saturating_sub(2)));
    let w = u16::try_from(text_fit::str_width(&text)).unwrap_or(u16::MAX);
    buf.set_string(
        right.saturating_sub(w),
        area.y + area.height - 1,
        &text,
        style,
    );
    let track = Rect {
        x: area.x,
        y: area.y + 1,
        width: area.width,
        height: area.height - 2,
    };
    let viewport = usize::from(track.height);
    let mut state = ScrollbarState::new(above + below)
        .position(above)
        .viewport_content_length(viewport);
    Scrollbar::new(ScrollbarOrientation::VerticalRight)
        .symbols(scrollbar::VERTICAL)
        .begin_symbol(None)
        .end_symbol(None)
        .thumb_style(Style::default().fg(Color::Yellow))
        .render(track, buf, &mut state);
}
