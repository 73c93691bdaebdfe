//! Drawing the app: `impl Widget for &App`. Reads only the app and the area; no clock, no I/O.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::tui::app::{App, PlayState};
use crate::tui::keymap::BINDINGS;
use crate::tui::{panes, timeline, view3d};

/// Smallest usable terminal, columns × rows.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// Colour of robot `i`.
#[must_use]
pub fn robot_color(i: usize) -> Color {
    const PALETTE: [Color; 6] = [Color::Cyan, Color::Yellow, Color::Magenta, Color::Green, Color::LightBlue, Color::LightRed];
    PALETTE[i % PALETTE.len()]
}

/// The warning colour for collisions.
pub const COLLISION_COLOR: Color = Color::Red;

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            render_too_small(area, buf);
            return;
        }
        let [main, strip, status] =
            Layout::vertical([Constraint::Min(10), Constraint::Length(5), Constraint::Length(1)]).areas(area);
        let side_width = if area.width >= 140 { 58 } else { 46 };
        let [view, side] = Layout::horizontal([Constraint::Min(30), Constraint::Length(side_width)]).areas(main);
        view3d::render(self, view, buf);
        panes::render(self, side, buf);
        timeline::render(self, strip, buf);
        render_status(self, status, buf);
        if self.show_help {
            render_help(area, buf);
        }
    }
}

fn render_too_small(area: Rect, buf: &mut Buffer) {
    let text = vec![
        Line::from("terminal too small"),
        Line::from(format!("{}×{} here; workcell needs {}×{}", area.width, area.height, MIN_SIZE.0, MIN_SIZE.1)),
        Line::from("resize, or press q to quit"),
    ];
    let height = u16::try_from(text.len()).unwrap_or(3).min(area.height);
    let y = area.y + area.height.saturating_sub(height) / 2;
    Paragraph::new(text)
        .alignment(ratatui::layout::Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(Rect { x: area.x, y, width: area.width, height }, buf);
}

fn render_status(app: &App, area: Rect, buf: &mut Buffer) {
    let delay = app.delay_in_use();
    let t = app.scenario.samples;
    let play = match app.play {
        PlayState::Playing => format!("▶ playing {}/s", app.speed()),
        PlayState::Paused => format!("⏸ paused ({}/s)", app.speed()),
    };
    let figure = if app.delay_applied { "delay applied (Fig. 4.2)" } else { "as programmed (Fig. 4.1)" };
    let mut spans = vec![
        Span::styled(format!(" t = {} of {} ", app.sample, t + delay), Style::default().add_modifier(Modifier::BOLD)),
        Span::raw(format!("(T {t} + d {delay}) │ {figure} │ {play}")),
    ];
    if app.looping {
        spans.push(Span::raw(" loop"));
    }
    spans.push(Span::raw(format!(
        " │ {} {}",
        if app.hidden_lines { "hidden-line" } else { "wireframe" },
        if app.perspective() { "persp" } else { "ortho" }
    )));
    if app.busy() {
        spans.push(Span::styled(" │ PLANNING…", Style::default().fg(Color::Black).bg(Color::Yellow)));
    }
    if let Some(msg) = &app.message {
        spans.push(Span::styled(format!(" │ {msg}"), Style::default().fg(Color::LightCyan)));
    }
    spans.push(Span::styled(" │ ? help", Style::default().fg(Color::DarkGray)));
    Paragraph::new(Line::from(spans)).style(Style::default().bg(Color::Black)).render(area, buf);
}

fn render_help(area: Rect, buf: &mut Buffer) {
    let height = u16::try_from(BINDINGS.len() + 4).unwrap_or(u16::MAX).min(area.height);
    let width = 62.min(area.width);
    let rect = Rect {
        x: area.x + (area.width - width) / 2,
        y: area.y + (area.height - height) / 2,
        width,
        height,
    };
    Clear.render(rect, buf);
    let mut lines: Vec<Line> = BINDINGS
        .iter()
        .map(|b| {
            Line::from(vec![
                Span::styled(format!(" {:<10}", b.keys), Style::default().fg(Color::Yellow).add_modifier(Modifier::BOLD)),
                Span::raw(b.description),
            ])
        })
        .collect();
    lines.push(Line::from(""));
    lines.push(Line::from(Span::styled(" any key closes this help", Style::default().fg(Color::DarkGray))));
    Paragraph::new(lines).block(Block::bordered().title(" keys ")).render(rect, buf);
}
