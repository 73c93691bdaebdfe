//! The timeline's columns as samples, for the mouse.

use ratatui::layout::Rect;
use ratatui::widgets::Block;

use crate::tui::state::App;

/// The sample under a column of the strip drawn in `area`, if the column is on the strip.
#[must_use]
pub fn sample_at(app: &App, area: Rect, column: u16) -> Option<usize> {
    let inner = Block::bordered().inner(area);
    if column < inner.x || column >= inner.x + inner.width {
        return None;
    }
    let n = app.horizon() + 1;
    let width = usize::from(inner.width).max(1);
    Some((usize::from(column - inner.x) * n / width).min(n - 1))
}
