//! The help overlay: every key, the mouse and the colours, in as many columns as fit,
//! scrolling (↓↑ PgDn PgUp, the wheel) and searching (`/`).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Widget};

use crate::report::text::robot_name;
use crate::tui::fit::{self, Row};
use crate::tui::keymap::{
    BINDINGS, Binding, EDIT_BINDINGS, HELP_BINDINGS, MOUSE_HELP, PANE_BINDINGS, TYPING_BINDINGS,
};
use crate::tui::palette::{COLLISION_COLOR, robot_color};
use crate::tui::pane::{self, PaneReport};

/// The sections of [`BINDINGS`], in order: (title, how many bindings).
const SECTIONS: &[(&str, usize)] = &[
    ("time", 11),
    ("camera and drawing", 11),
    ("searches", 8),
    ("views and panes", 7),
    ("files", 4),
    ("the app", 4),
];

/// Width of the keys column.
const KEYS_WIDTH: usize = 16;

/// The narrowest column; more columns where the terminal is wider.
const MIN_COLUMN: u16 = 58;

fn header(text: &str) -> Line<'static> {
    Line::from(Span::styled(
        format!(" {text}"),
        Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
    ))
}

fn binding_line(keys: &str, description: &str) -> Line<'static> {
    Line::from(vec![
        Span::styled(
            format!(" {keys:<w$}", w = KEYS_WIDTH - 1),
            Style::default()
                .fg(Color::Yellow)
                .add_modifier(Modifier::BOLD),
        ),
        Span::raw(description.to_string()),
    ])
}

/// The help's logical lines, only those matching the search when there is one.
#[must_use]
pub fn content(app: &crate::tui::app::App) -> Vec<Line<'static>> {
    let query = app.help_query.to_lowercase();
    let matches = |keys: &str, text: &str| {
        query.is_empty()
            || keys.to_lowercase().contains(&query)
            || text.to_lowercase().contains(&query)
    };
    let mut sections: Vec<(String, Vec<Line<'static>>)> = Vec::new();
    let mut rest: &[Binding] = BINDINGS;
    for (title, count) in SECTIONS {
        let (now, later) = rest.split_at((*count).min(rest.len()));
        rest = later;
        let lines = now
            .iter()
            .filter(|b| matches(b.keys, b.description))
            .map(|b| binding_line(b.keys, b.description))
            .collect();
        sections.push(((*title).to_string(), lines));
    }
    if !rest.is_empty() {
        let lines = rest
            .iter()
            .filter(|b| matches(b.keys, b.description))
            .map(|b| binding_line(b.keys, b.description))
            .collect();
        sections.push(("more".to_string(), lines));
    }
    let list = |bindings: &[Binding]| -> Vec<Line<'static>> {
        bindings
            .iter()
            .filter(|b| matches(b.keys, b.description))
            .map(|b| binding_line(b.keys, b.description))
            .collect()
    };
    sections.push(("with a pane focused (Tab)".to_string(), list(PANE_BINDINGS)));
    sections.push(("in the edit form (E)".to_string(), list(EDIT_BINDINGS)));
    sections.push((
        "typing a value or a path (the first key replaces the old one)".to_string(),
        list(TYPING_BINDINGS),
    ));
    sections.push(("in this help".to_string(), list(HELP_BINDINGS)));
    sections.push((
        "the mouse".to_string(),
        MOUSE_HELP
            .iter()
            .filter(|(k, t)| matches(k, t))
            .map(|(k, t)| binding_line(k, t))
            .collect(),
    ));
    let mut colours = Vec::new();
    for r in 0..app.scenario.robots.len() {
        let name = robot_name(&app.scenario, r);
        if matches(&name, "robot colour") {
            colours.push(Line::from(vec![
                Span::styled(" ━━━ ", Style::default().fg(robot_color(r))),
                Span::raw(format!("{name} (named at its base)")),
            ]));
        }
    }
    for (glyph, style, text) in [
        (
            " ┅┅┅ ",
            Style::default().fg(COLLISION_COLOR),
            "a colliding volume: red, dashed",
        ),
        (
            " ┄┄┄ ",
            Style::default().fg(Color::DarkGray),
            "the ghost (p): the poses as programmed",
        ),
        (
            " ▁▃█ ",
            Style::default().fg(Color::Green),
            "timeline: min clearance; red ━ or × where it collides",
        ),
        (
            " ▀▀▀ ",
            Style::default().fg(Color::Cyan),
            "map: dark to bright teal (or ░▒▓█) = more clearance",
        ),
        (
            " ╳ • ",
            Style::default().fg(Color::Red),
            "map: red or ╳ collides; white or • the path; ◆ now",
        ),
        (
            " ▴ × ",
            Style::default().fg(Color::Green),
            "map edge: ▴ a free delay, × a blocked one, ▲ in use",
        ),
    ] {
        if matches(glyph, text) {
            colours.push(Line::from(vec![
                Span::styled(glyph, style),
                Span::raw(text),
            ]));
        }
    }
    sections.push(("colours and marks".to_string(), colours));
    let mut out = Vec::new();
    for (title, lines) in sections {
        if lines.is_empty() {
            continue;
        }
        if !out.is_empty() {
            out.push(Line::from(""));
        }
        out.push(header(&title));
        out.extend(lines);
    }
    if out.is_empty() {
        out.push(Line::from(format!(" nothing matches '{}'", app.help_query)));
    }
    out
}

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

    fn column_width(&self) -> usize {
        usize::from(self.rect.width.saturating_sub(2)) / self.columns.max(1)
    }
}

/// The help's layout over `area`.
#[must_use]
pub fn geometry(app: &crate::tui::app::App, area: Rect) -> HelpGeometry {
    let inner_width = area.width.saturating_sub(2);
    let columns = usize::from((inner_width / MIN_COLUMN).clamp(1, 3));
    let column_width = usize::from(inner_width) / columns;
    let lines = content(app);
    // A column's last cell stays blank, so columns never touch.
    let rows = fit::wrap_hanging(&lines, column_width.saturating_sub(1), Some(KEYS_WIDTH));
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

/// Draws the help over `area`.
pub fn render(app: &crate::tui::app::App, area: Rect, buf: &mut Buffer) -> PaneReport {
    let g = geometry(app, area);
    Clear.render(g.rect, buf);
    let title = if app.help_typing {
        format!(
            " keys · search: {}█ · Enter keeps · Esc clears ",
            app.help_query
        )
    } else if app.help_query.is_empty() {
        " keys · / search · any key closes this help ".to_string()
    } else {
        format!(
            " keys matching '{}' · Esc clears · any key closes this help ",
            app.help_query
        )
    };
    let block = pane::block(&title, g.rect.width, pane::Frame::default());
    let inner = block.inner(g.rect);
    block.render(g.rect, buf);
    let scroll = app.help_scroll.min(g.max_scroll());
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
    pane::mark(g.rect, scroll, below, buf);
    PaneReport {
        name: "help".to_string(),
        area: g.rect,
        title,
        sources: g.lines.iter().map(fit::line_text).collect(),
        rows: g.rows,
        first: scroll,
        shown,
    }
}

#[cfg(test)]
mod section_tests {
    use super::*;

    #[test]
    fn the_sections_cover_every_binding_exactly() {
        let counted: usize = SECTIONS.iter().map(|(_, n)| n).sum();
        assert_eq!(
            counted,
            BINDINGS.len(),
            "a binding added without its section's count"
        );
    }
}
