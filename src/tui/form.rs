//! The edit form: every field of the scenario, the selection, changed marks and the typing line.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget};

use crate::tui::app::{App, Mode, Typing};
use crate::tui::palette::robot_color;

/// Draws the form into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(editor) = &app.editor else {
        Paragraph::new("read-only scenario")
            .block(Block::bordered().title(" edit "))
            .render(area, buf);
        return;
    };
    let file = editor
        .path()
        .map_or_else(|| "no file yet".to_string(), |p| p.display().to_string());
    let (undo, redo) = editor.history();
    let title = format!(" edit: {file}{} ", if editor.dirty() { " ●" } else { "" });
    let block = Block::bordered()
        .title(title)
        .title_bottom(format!(" undo {undo} · redo {redo} "));
    let inner = block.inner(area);
    block.render(area, buf);
    let fields = editor.fields();
    let rows = usize::from(inner.height.saturating_sub(3));
    if rows == 0 {
        return;
    }
    // Keep the selection in view, a third of the way down where possible.
    let first = app
        .selected
        .saturating_sub(rows / 3)
        .min(fields.len().saturating_sub(rows));
    let label_width = 15;
    let mut lines = Vec::with_capacity(rows + 2);
    for (i, field) in fields.iter().enumerate().skip(first).take(rows) {
        let changed = editor.changed(field);
        let mark = if changed {
            Span::styled("*", Style::default().fg(Color::Yellow))
        } else {
            Span::raw(" ")
        };
        let label_style = field
            .robot
            .map_or(Style::default(), |r| Style::default().fg(robot_color(r)));
        let mut value_style = Style::default();
        if changed {
            value_style = value_style.fg(Color::Yellow);
        }
        let mut line = Line::from(vec![
            mark,
            Span::styled(format!("{:<label_width$}", field.label), label_style),
            Span::styled(format!(" {}", field.value), value_style),
        ]);
        if i == app.selected {
            line = line.style(Style::default().add_modifier(Modifier::REVERSED));
        }
        lines.push(line);
    }
    while lines.len() < rows {
        lines.push(Line::from(""));
    }
    lines.push(Line::from(""));
    lines.push(match &app.mode {
        Mode::Typing {
            purpose: Typing::Field(_),
            buffer,
        } => Line::from(vec![
            Span::styled(" new value: ", Style::default().fg(Color::Cyan)),
            Span::raw(buffer.clone()),
            Span::styled("█", Style::default().fg(Color::Cyan)),
        ]),
        _ => Line::from(Span::styled(
            " Enter type · ←→ step · u undo · s save · Esc leave",
            Style::default().fg(Color::DarkGray),
        )),
    });
    // Refusals and results are said here, next to the field, as well as in the status line.
    lines.push(Line::from(Span::styled(
        format!(" {}", app.message.as_deref().unwrap_or("")),
        Style::default().fg(Color::Yellow),
    )));
    Paragraph::new(lines).render(inner, buf);
}
