//! Boxes over the screen: the message log (`:`) and the prompts for questions and paths.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Widget};

use crate::tui::app::{App, Mode, Question, Typing};
use crate::tui::fit::{self, Row};
use crate::tui::pane::{self, PaneReport};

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
        pane::max_scroll(self.rows.len(), self.inner_height)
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
    let rows = fit::wrap_hanging(&lines, usize::from(width.saturating_sub(2)), Some(5));
    LogGeometry {
        rect,
        inner_height: usize::from(height.saturating_sub(2)),
        rows,
        lines,
    }
}

/// Draws the log over `area`.
pub fn render_log(app: &App, area: Rect, buf: &mut Buffer) -> PaneReport {
    let g = log_geometry(app, area);
    Clear.render(g.rect, buf);
    let max = g.max_scroll();
    let scroll = app.log_scroll.unwrap_or(max).min(max);
    pane::draw_rows(
        "log",
        &format!(
            " messages, newest last ({}) · ↓↑ scroll · Esc closes ",
            app.log.len()
        ),
        &g.lines,
        g.rows,
        scroll,
        pane::Frame {
            focused: true,
            color: Some(Color::Cyan),
        },
        g.rect,
        buf,
    )
}

/// The prompt box for a question or a path being typed.
pub fn render_prompt(app: &App, area: Rect, buf: &mut Buffer) -> Option<PaneReport> {
    let (title, lines): (&str, Vec<Line>) = match &app.mode {
        Mode::Typing {
            purpose: Typing::SavePath,
            line,
        } => {
            let mut path = vec![Span::raw(" ")];
            path.extend(line.spans());
            let help = if line.is_selected() {
                " typing replaces it · ←→ Home End edit it · ^W deletes a folder"
            } else {
                " ^U clears before the cursor · ^W deletes a folder"
            };
            (
                " save as ",
                vec![
                    Line::from(" path to save to (Enter saves, Esc cancels):"),
                    Line::from(path),
                    Line::from(Span::styled(help, Style::default().fg(Color::DarkGray))),
                ],
            )
        }
        Mode::Question(Question::Overwrite { reason, .. }) => (
            " overwrite? ",
            vec![
                Line::from(format!(" {reason}")),
                Line::from(" y overwrite · n or Esc keep the file"),
            ],
        ),
        Mode::Question(Question::QuitUnsaved) => (
            " unsaved changes ",
            vec![
                Line::from(" the scenario has unsaved changes."),
                Line::from(" s save and quit · d discard and quit · Esc stay"),
            ],
        ),
        Mode::Question(Question::NewUnsaved) => (
            " unsaved changes ",
            vec![
                Line::from(" start a new scenario and discard the unsaved changes?"),
                Line::from(" y discard · n or Esc keep them"),
            ],
        ),
        _ => return None,
    };
    let width = 70.min(area.width);
    let rows = fit::wrap(&lines, usize::from(width.saturating_sub(2)));
    let height = u16::try_from(rows.len() + 2)
        .unwrap_or(u16::MAX)
        .min(area.height);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    Clear.render(rect, buf);
    Some(pane::draw_rows(
        "prompt",
        title,
        &lines,
        rows,
        0,
        pane::Frame {
            focused: false,
            color: Some(Color::Yellow),
        },
        rect,
        buf,
    ))
}
