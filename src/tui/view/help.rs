//! The help overlay: every key, the mouse and the colours, in as many columns as fit,
//! scrolling (↓↑ PgDn PgUp, the wheel) and searching (`/`).

use crate::tui::layout::help::geometry;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::{Clear, Widget};

use crate::tui::text_fit::{self};
use crate::tui::view::scroll_pane::{self, PaneReport};

/// Draws the help over `area`.
pub fn render(app: &crate::tui::state::App, area: Rect, buf: &mut Buffer) -> PaneReport {
    let g = geometry(app, area);
    Clear.render(g.rect, buf);
    let help = app.help().cloned().unwrap_or_default();
    let title = if help.typing {
        format!(
            " keys · search: {}█ · Enter keeps · Esc clears ",
            help.query
        )
    } else if help.query.is_empty() {
        " keys · / search · any key closes this help ".to_string()
    } else {
        format!(
            " keys matching '{}' · Esc clears · any key closes this help ",
            help.query
        )
    };
    let block = scroll_pane::block(&title, g.rect.width, scroll_pane::Frame::default());
    let inner = block.inner(g.rect);
    block.render(g.rect, buf);
    let scroll = help.scroll.min(g.max_scroll());
    let cw = g.column_width();
    let mut shown = 0;
    for c in 0..g.columns {
        let start = c * g.rows_per_column;
        let end = (start + g.rows_per_column).min(g.rows.len());
        let x = inner.x + u16::try_from(c * cw).unwrap_or(0);
        for (k, row) in g
            .rows
            .iter()
            .take(end)
            .skip(start + scroll)
            .take(g.inner_height)
            .enumerate()
        {
            let y = inner.y + u16::try_from(k).unwrap_or(0);
            buf.set_line(x, y, &row.line, u16::try_from(cw).unwrap_or(0));
            shown += 1;
        }
    }
    let below = g.rows_per_column.saturating_sub(scroll + g.inner_height);
    scroll_pane::mark(g.rect, scroll, below, buf);
    PaneReport {
        name: "help".to_string(),
        area: g.rect,
        title,
        sources: g.lines.iter().map(text_fit::line_text).collect(),
        rows: g.rows,
        first: scroll,
        shown,
    }
}
