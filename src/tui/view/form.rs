//! The edit form: a strip with the current result on top (so an edit's effect shows at once),
//! every field of the scenario with the selection and changed marks, and a box for the value
//! being typed and the last message, wrapped in full.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};

use crate::tui::content::panes;
use crate::tui::palette::robot_color;
use crate::tui::state::{App, Mode, PaneId, Typing};
use crate::tui::text_fit::{self, Row};
use crate::tui::view::scroll_pane::{self, PaneReport};

/// Width of the label column.
const LABEL_WIDTH: usize = 15;

/// Draws the form into `area` (the side column).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) -> Vec<PaneReport> {
    let mut reports = Vec::new();
    let width = usize::from(area.width.saturating_sub(2));
    // The result strip: now, the answer, the worst clearance.
    let result = panes::lines(app, PaneId::Summary, width, false);
    let result_rows = text_fit::wrap(&result, width);
    let strip_h = u16::try_from(result_rows.len() + 2)
        .unwrap_or(5)
        .min(area.height / 3)
        .max(3);
    let strip = Rect {
        height: strip_h,
        ..area
    };
    reports.push(scroll_pane::draw_rows(
        "result",
        " while editing: the result ",
        &result,
        result_rows,
        0,
        scroll_pane::Frame::default(),
        strip,
        buf,
    ));
    let Some(editor) = &app.editor else {
        let rest = Rect {
            y: area.y + strip_h,
            height: area.height - strip_h,
            ..area
        };
        reports.push(scroll_pane::draw(
            "form",
            " edit ",
            &[Line::from(" read-only scenario")],
            0,
            scroll_pane::Frame::default(),
            rest,
            buf,
        ));
        return reports;
    };
    // The box for typing and messages, as tall as its text (up to a third of the column).
    let mut input: Vec<Line<'static>> = Vec::new();
    if let Mode::Typing {
        purpose: Typing::Field(_),
        line,
    } = &app.mode
    {
        let mut spans = vec![Span::styled(
            " new value: ",
            Style::default().fg(Color::Cyan),
        )];
        spans.extend(line.spans());
        input.push(Line::from(spans));
        if line.is_selected() {
            input.push(Line::from(Span::styled(
                " typing replaces it · ←→ Home End edit it",
                Style::default().fg(Color::DarkGray),
            )));
        }
    }
    // Refusals and results are said here, next to the field, as well as in the status line.
    if let Some(m) = &app.message {
        input.push(Line::from(Span::styled(
            format!(" {m}"),
            Style::default().fg(Color::Yellow),
        )));
    }
    let input_rows = text_fit::wrap(&input, width);
    let rest_h = area.height - strip_h;
    let input_h = if input_rows.is_empty() {
        0
    } else {
        u16::try_from(input_rows.len() + 2)
            .unwrap_or(u16::MAX)
            .min(rest_h / 2)
            .max(3)
    };
    let form = Rect {
        y: area.y + strip_h,
        height: rest_h - input_h,
        ..area
    };
    let file = editor
        .path()
        .map_or_else(|| "no file yet".to_string(), |p| p.display().to_string());
    let (undo, redo) = editor.history();
    let title = format!(
        " edit: {file}{} · undo {undo} · redo {redo} ",
        if editor.dirty() { " ●" } else { "" }
    );
    let fields = editor.fields();
    let mut lines = Vec::with_capacity(fields.len());
    let mut rows = Vec::with_capacity(fields.len());
    for (i, field) in fields.iter().enumerate() {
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
            Span::styled(
                format!(
                    "{:<LABEL_WIDTH$}",
                    text_fit::fit_str(&field.label, LABEL_WIDTH)
                ),
                label_style,
            ),
            Span::styled(format!(" {}", field.value), value_style),
        ]);
        if i == app.selected {
            line = line.style(Style::default().add_modifier(Modifier::REVERSED));
        }
        // A field is one row; a long value ends in `…` (Enter shows it in full to edit).
        let full = text_fit::line_text(&line);
        let cut = text_fit::str_width(&full) > width;
        let shown = text_fit::truncate(&line, width);
        let kept = if cut {
            text_fit::line_text(&shown)
                .chars()
                .count()
                .saturating_sub(1)
        } else {
            full.chars().count()
        };
        rows.push(Row {
            line: shown,
            source: i,
            start: 0,
            end: kept,
            cut,
        });
        lines.push(line);
    }
    // Keep the selection in view, a third of the way down where possible.
    let visible = usize::from(form.height.saturating_sub(2));
    let first =
        app.selected
            .saturating_sub(visible / 3)
            .min(crate::tui::layout::scroll::max_scroll(
                fields.len(),
                visible,
            ));
    reports.push(scroll_pane::draw_rows(
        "form",
        &title,
        &lines,
        rows,
        first,
        scroll_pane::Frame {
            focused: app.mode == Mode::Edit,
            color: None,
        },
        form,
        buf,
    ));
    if input_h > 0 {
        let input_area = Rect {
            y: form.y + form.height,
            height: input_h,
            ..area
        };
        let max =
            crate::tui::layout::scroll::max_scroll(input_rows.len(), usize::from(input_h - 2));
        reports.push(scroll_pane::draw_rows(
            "input",
            if matches!(app.mode, Mode::Typing { .. }) {
                " typing (Enter accepts, Esc cancels) "
            } else {
                " message "
            },
            &input,
            input_rows,
            // The end of a long message is where the typed value and the reason are.
            max,
            scroll_pane::Frame::default(),
            input_area,
            buf,
        ));
    }
    reports
}
