//! What the help says: the key map's tables as lines, filtered by the search text.

use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};

use crate::report::text::robot_name;
use crate::tui::keymap::{
    BINDINGS, Binding, EDIT_BINDINGS, HELP_BINDINGS, MOUSE_HELP, PANE_BINDINGS, TYPING_BINDINGS,
};
use crate::tui::palette::{COLLISION_COLOR, robot_color};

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
pub(in crate::tui) const KEYS_WIDTH: usize = 16;

/// The narrowest column; more columns where the terminal is wider.
pub(in crate::tui) const MIN_COLUMN: u16 = 58;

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
pub fn content(app: &crate::tui::state::App) -> Vec<Line<'static>> {
    let query = app
        .help()
        .map(|h| h.query.to_lowercase())
        .unwrap_or_default();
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
        out.push(Line::from(format!(
            " nothing matches '{}'",
            app.help().map_or("", |h| h.query.as_str())
        )));
    }
    out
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
