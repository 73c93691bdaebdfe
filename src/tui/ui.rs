//! Drawing the app: `impl Widget for &App`. Reads only the app and the area; no clock, no I/O.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::tui::app::{App, MainView, Mode, PlayState, Question, Typing};
use crate::tui::keymap::{BINDINGS, EDIT_BINDINGS};
use crate::tui::{form, map_view, panes, sweep_view, timeline, view3d};

/// Smallest usable terminal, columns × rows.
pub const MIN_SIZE: (u16, u16) = (80, 24);

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            render_too_small(area, buf);
            return;
        }
        let [main, strip, status] = Layout::vertical([
            Constraint::Min(10),
            Constraint::Length(5),
            Constraint::Length(1),
        ])
        .areas(area);
        let side_width = if area.width >= 140 { 58 } else { 46 };
        let [view, side] =
            Layout::horizontal([Constraint::Min(30), Constraint::Length(side_width)]).areas(main);
        match self.main_view {
            MainView::Scene => view3d::render(self, view, buf),
            MainView::Sweep => sweep_view::render(self, view, buf),
            MainView::Map => map_view::render(self, view, buf),
        }
        if self.form_open {
            form::render(self, side, buf);
        } else {
            panes::render(self, side, buf);
        }
        timeline::render(self, strip, buf);
        render_status(self, status, buf);
        render_prompt(self, area, buf);
        if self.show_help {
            render_help(area, buf);
        }
    }
}

fn render_too_small(area: Rect, buf: &mut Buffer) {
    let text = vec![
        Line::from("terminal too small"),
        Line::from(format!(
            "{}×{} here; workcell needs {}×{}",
            area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
        )),
        Line::from("resize, or press q to quit"),
    ];
    let height = u16::try_from(text.len()).unwrap_or(3).min(area.height);
    let y = area.y + area.height.saturating_sub(height) / 2;
    Paragraph::new(text)
        .alignment(ratatui::layout::Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(
            Rect {
                x: area.x,
                y,
                width: area.width,
                height,
            },
            buf,
        );
}

fn render_status(app: &App, area: Rect, buf: &mut Buffer) {
    let delay = app.delay_in_use();
    let t = app.scenario.samples;
    let play = match app.play {
        PlayState::Playing => format!("▶ playing {}/s", app.speed()),
        PlayState::Paused => format!("⏸ paused ({}/s)", app.speed()),
    };
    let figure = if app.delay_applied {
        "delay applied (Fig. 4.2)"
    } else {
        "as programmed (Fig. 4.1)"
    };
    let mut spans = Vec::new();
    if app.dirty() {
        spans.push(Span::styled(
            " ● unsaved ",
            Style::default().fg(Color::Black).bg(Color::Yellow),
        ));
    }
    let delays = app.delays();
    let timing = if delays.as_slice().iter().filter(|d| **d > 0).count() > 1 {
        let list: Vec<String> = delays.as_slice().iter().map(ToString::to_string).collect();
        format!("(delays {})", list.join("/"))
    } else {
        format!("(T {t} + d {delay})")
    };
    spans.extend([
        Span::styled(
            format!(" t = {} of {} ", app.sample, app.horizon()),
            Style::default().add_modifier(Modifier::BOLD),
        ),
        Span::raw(format!("{timing} │ {figure} │ {play}")),
    ]);
    if app.looping {
        spans.push(Span::raw(" loop"));
    }
    spans.push(Span::raw(format!(
        " │ {} {}",
        if app.hidden_lines {
            "hidden-line"
        } else {
            "wireframe"
        },
        if app.perspective() { "persp" } else { "ortho" }
    )));
    if app.busy() {
        spans.push(Span::styled(
            " │ PLANNING…",
            Style::default().fg(Color::Black).bg(Color::Yellow),
        ));
    }
    if let Some(msg) = &app.message {
        spans.push(Span::styled(
            format!(" │ {msg}"),
            Style::default().fg(Color::LightCyan),
        ));
    }
    spans.push(Span::styled(
        " │ ? help",
        Style::default().fg(Color::DarkGray),
    ));
    Paragraph::new(Line::from(spans))
        .style(Style::default().bg(Color::Black))
        .render(area, buf);
}

/// The prompt box for a question or a path being typed.
fn render_prompt(app: &App, area: Rect, buf: &mut Buffer) {
    let (title, lines): (&str, Vec<Line>) = match &app.mode {
        Mode::Typing {
            purpose: Typing::SavePath,
            buffer,
        } => (
            " save as ",
            vec![
                Line::from(" path to save to (Enter saves, Esc cancels):"),
                Line::from(vec![
                    Span::raw(format!(" {buffer}")),
                    Span::styled("█", Style::default().fg(Color::Cyan)),
                ]),
            ],
        ),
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
        _ => return,
    };
    let width = 70.min(area.width);
    let height = 4.min(area.height);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(
            Block::bordered()
                .title(title)
                .border_style(Style::default().fg(Color::Yellow)),
        )
        .render(rect, buf);
}

fn render_help(area: Rect, buf: &mut Buffer) {
    let line = |b: &crate::tui::keymap::Binding| {
        Line::from(vec![
            Span::styled(
                format!(" {:<14}", b.keys),
                Style::default()
                    .fg(Color::Yellow)
                    .add_modifier(Modifier::BOLD),
            ),
            Span::raw(b.description),
        ])
    };
    let view: Vec<Line> = BINDINGS.iter().map(line).collect();
    let mut edit: Vec<Line> = vec![Line::from(Span::styled(
        " in the edit form (E):",
        Style::default().add_modifier(Modifier::BOLD),
    ))];
    edit.extend(EDIT_BINDINGS.iter().map(line));
    edit.push(Line::from(""));
    edit.push(Line::from(Span::styled(
        " any key closes this help",
        Style::default().fg(Color::DarkGray),
    )));
    // Two columns where they fit, so the whole list shows on a 40-row terminal.
    let two_columns = area.width >= 124;
    let (width, rows) = if two_columns {
        (124, view.len().max(edit.len()))
    } else {
        (66, view.len() + edit.len())
    };
    let height = u16::try_from(rows + 2).unwrap_or(u16::MAX).min(area.height);
    let width = width.min(area.width);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    Clear.render(rect, buf);
    let block = Block::bordered().title(" keys ");
    let inner = block.inner(rect);
    block.render(rect, buf);
    if two_columns {
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
                .areas(inner);
        Paragraph::new(view).render(left, buf);
        Paragraph::new(edit).render(right, buf);
    } else {
        let mut all = view;
        all.extend(edit);
        Paragraph::new(all).render(inner, buf);
    }
}
