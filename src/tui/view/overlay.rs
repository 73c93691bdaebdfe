//! Boxes over the screen: the message log (`:`) and the prompts for questions and paths.

use crate::tui::layout::log::log_geometry;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Widget};

use crate::tui::state::{App, Mode, Question, Typing};
use crate::tui::text_fit::{self};
use crate::tui::view::scroll_pane::{self, PaneReport};

/// Draws the log over `area`.
pub fn render_log(app: &App, area: Rect, buf: &mut Buffer) -> PaneReport {
    let g = log_geometry(app, area);
    Clear.render(g.rect, buf);
    let max = g.max_scroll();
    let scroll = app.log_scroll().unwrap_or(max).min(max);
    scroll_pane::draw_rows(
        "log",
        &format!(
            " messages, newest last ({}) · ↓↑ scroll · Esc closes ",
            app.log.len()
        ),
        &g.lines,
        g.rows,
        scroll,
        scroll_pane::Frame {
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
    let rows = text_fit::wrap(&lines, usize::from(width.saturating_sub(2)));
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
    Some(scroll_pane::draw_rows(
        "prompt",
        title,
        &lines,
        rows,
        0,
        scroll_pane::Frame {
            focused: false,
            color: Some(Color::Yellow),
        },
        rect,
        buf,
    ))
}
