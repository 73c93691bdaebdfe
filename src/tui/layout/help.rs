//! Where the help overlay sits and how far it scrolls.

use crate::tui::content::help::{KEYS_WIDTH, MIN_COLUMN, content};
use ratatui::layout::Rect;
use ratatui::text::Line;

use crate::tui::text_fit::{self, Row};

/// Where the help goes and how its rows fall into columns.
#[derive(Debug, Clone)]
pub struct HelpGeometry {
    /// The box, border included.
    pub rect: Rect,
    /// Columns of text.
    pub columns: usize,
    /// Rows in each column.
    pub rows_per_column: usize,
    /// Rows the box shows at once.
    pub inner_height: usize,
    /// Every wrapped row, column after column.
    pub rows: Vec<Row>,
    /// The logical lines.
    pub lines: Vec<Line<'static>>,
}

impl HelpGeometry {
    /// The largest scroll offset.
    #[must_use]
    pub fn max_scroll(&self) -> usize {
        self.rows_per_column.saturating_sub(self.inner_height)
    }

    pub(in crate::tui) fn column_width(&self) -> usize {
        usize::from(self.rect.width.saturating_sub(2)) / self.columns.max(1)
    }
}

/// The help's layout over `area`.
#[must_use]
pub fn geometry(app: &crate::tui::state::App, area: Rect) -> HelpGeometry {
    let inner_width = area.width.saturating_sub(2);
    let columns = usize::from((inner_width / MIN_COLUMN).clamp(1, 3));
    let column_width = usize::from(inner_width) / columns;
    let lines = content(app);
    // A column's last cell stays blank, so columns never touch.
    let rows = text_fit::wrap_hanging(&lines, column_width.saturating_sub(1), Some(KEYS_WIDTH));
    let rows_per_column = rows.len().div_ceil(columns).max(1);
    let height = u16::try_from(rows_per_column + 2)
        .unwrap_or(u16::MAX)
        .min(area.height);
    let width = u16::try_from(column_width * columns + 2)
        .unwrap_or(u16::MAX)
        .min(area.width);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    HelpGeometry {
        rect,
        columns,
        rows_per_column,
        inner_height: usize::from(height.saturating_sub(2)),
        rows,
        lines,
    }
}
