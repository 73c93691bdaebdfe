//! Where the message log overlay sits and how far it scrolls.

use crate::tui::layout::scroll;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};

use crate::tui::state::App;
use crate::tui::text_fit::{self, Row};

/// Where the log goes and its rows.
#[derive(Debug, Clone)]
pub struct LogGeometry {
    /// The box, border included.
    pub rect: Rect,
    /// Rows shown at once.
    pub inner_height: usize,
    /// Every wrapped row.
    pub rows: Vec<Row>,
    /// The logical lines.
    pub lines: Vec<Line<'static>>,
}

impl LogGeometry {
    /// The largest scroll offset.
    #[must_use]
    pub fn max_scroll(&self) -> usize {
        scroll::max_scroll(self.rows.len(), self.inner_height)
    }
}

/// The log's layout over `area`: every message in full, oldest first.
#[must_use]
pub fn log_geometry(app: &App, area: Rect) -> LogGeometry {
    let width = area.width.saturating_sub(4).min(110);
    let height = area.height.saturating_sub(4).max(3).min(area.height);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    let mut lines: Vec<Line<'static>> = app
        .log
        .iter()
        .enumerate()
        .map(|(i, m)| {
            Line::from(vec![
                Span::styled(
                    format!(" {:>3} ", i + 1),
                    Style::default().fg(Color::DarkGray),
                ),
                Span::raw(m.clone()),
            ])
        })
        .collect();
    if lines.is_empty() {
        lines.push(Line::from(" no messages yet"));
    }
    let rows = text_fit::wrap_hanging(&lines, usize::from(width.saturating_sub(2)), Some(5));
    LogGeometry {
        rect,
        inner_height: usize::from(height.saturating_sub(2)),
        rows,
        lines,
    }
}
