//! The two bottom lines: the status line (time, whether the sample collides, the delays, play
//! state, the view preset and the toggles on, the last message) and the key hint bar, which
//! shows the keys of what is open now, as many as fit, `? help` always last.
//!
//! Both fit any width: each part has a long and a short form and a priority; parts shorten,
//! then give way, least important first. A message cut short ends in `…`; the log (`:`) has it
//! in full.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::projection::{Camera, ViewPreset};
use crate::tui::app::{App, MainView, Mode, PlanKind, PlayState, Question, Typing};
use crate::tui::fit;

/// One part of the status line.
#[derive(Debug, Clone)]
struct Part {
    text: String,
    short: Option<String>,
    style: Style,
    /// 0 is the most important.
    priority: u8,
    /// A message: may be cut with `…`.
    message: bool,
}

impl Part {
    fn new(text: impl Into<String>, style: Style, priority: u8) -> Self {
        Self {
            text: text.into(),
            short: None,
            style,
            priority,
            message: false,
        }
    }

    fn short(mut self, short: impl Into<String>) -> Self {
        self.short = Some(short.into());
        self
    }
}

const SEPARATOR: &str = " │ ";

fn total(parts: &[Part]) -> usize {
    let text: usize = parts.iter().map(|p| fit::str_width(&p.text)).sum();
    text + fit::str_width(SEPARATOR) * parts.len().saturating_sub(1)
}

/// One way to make the status line shorter.
#[derive(Clone, Copy)]
enum Step {
    /// Use the short form of the parts of this priority.
    Shorten(u8),
    /// Cut the messages of this priority with `…`, keeping at least this many columns.
    Cut(u8, usize),
    /// Leave out the parts of this priority.
    Drop(u8),
}

/// The order of giving way: the least important first; a fresh message is cut before the
/// time and the collision state shorten, and dropped only after the play state.
const STEPS: &[Step] = &[
    Step::Shorten(4),
    Step::Cut(5, 16),
    Step::Drop(5),
    Step::Shorten(3),
    Step::Cut(2, 30),
    Step::Shorten(1),
    Step::Shorten(0),
    Step::Cut(2, 24),
    // A fresh message may push the view and toggles out until the next key.
    Step::Drop(4),
    Step::Cut(2, 16),
    Step::Drop(3),
    Step::Cut(2, 12),
    Step::Drop(2),
    Step::Drop(1),
];

/// Fits parts to `width` by [`STEPS`].
fn fit_parts(mut parts: Vec<Part>, width: usize) -> Vec<Part> {
    for step in STEPS {
        // Latest first within a priority, so the line keeps its left end.
        let mut i = parts.len();
        while i > 0 && total(&parts) > width {
            i -= 1;
            let p = &mut parts[i];
            match *step {
                Step::Shorten(q) if p.priority == q => {
                    if let Some(short) = p.short.take() {
                        p.text = short;
                    }
                }
                Step::Cut(q, keep) if p.priority == q && p.message => {
                    let over = total(&parts) - width;
                    let w = fit::str_width(&parts[i].text);
                    if w >= over + keep {
                        parts[i].text = fit::fit_str(&parts[i].text, w - over);
                    }
                }
                Step::Drop(q) if p.priority == q => {
                    parts.remove(i);
                }
                _ => {}
            }
        }
        if total(&parts) <= width {
            break;
        }
    }
    parts
}

fn line_of(parts: &[Part]) -> Line<'static> {
    let mut spans = Vec::new();
    for (k, p) in parts.iter().enumerate() {
        if k > 0 {
            spans.push(Span::styled(
                SEPARATOR,
                Style::default().fg(Color::DarkGray),
            ));
        }
        spans.push(Span::styled(p.text.clone(), p.style));
    }
    Line::from(spans)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6
}

/// The camera's preset, by name: a preset's, "3/4" for the start view, else the angles.
#[must_use]
pub fn view_name(camera: &Camera) -> String {
    let (az, el) = (camera.azimuth_deg, camera.elevation_deg);
    for p in ViewPreset::ALL {
        let (paz, pel) = p.angles_deg();
        if close(az, paz) && close(el, pel) {
            return match p {
                ViewPreset::Phi30 => "φ30".to_string(),
                ViewPreset::Phi60 => "φ60".to_string(),
                _ => p.name().to_string(),
            };
        }
    }
    let start = Camera::default();
    if close(az, start.azimuth_deg) && close(el, start.elevation_deg) {
        "3/4".to_string()
    } else {
        format!("az {az:.0}° el {el:.0}°")
    }
}

/// Whether the current sample collides under the delays in use.
#[must_use]
pub fn collides_now(app: &App) -> Option<bool> {
    let analysis = app.analysis()?;
    let (delays, k) = app.frame_at(app.sample);
    let pairs = analysis.tracks().pairs_at(delays.as_slice(), k);
    Some(pairs.iter().any(crate::collision::PairDistance::collided))
}

/// Draws the status line.
pub fn render_status(app: &App, area: Rect, buf: &mut Buffer) {
    let mut parts = Vec::new();
    if app.dirty() {
        parts.push(
            Part::new(
                " ● unsaved ",
                Style::default().fg(Color::Black).bg(Color::Yellow),
                0,
            )
            .short("● unsaved"),
        );
    }
    let delays = app.delays();
    let horizon = app.horizon();
    let timing = if app.holds_applied() {
        let holds = app.holds_list().len();
        format!("(holds: {holds} hold{})", if holds == 1 { "" } else { "s" })
    } else if delays.as_slice().iter().filter(|d| **d > 0).count() > 1 {
        let list: Vec<String> = delays.as_slice().iter().map(ToString::to_string).collect();
        format!("(delays {})", list.join("/"))
    } else {
        format!("(T {} + d {})", app.scenario.samples, app.delay_in_use())
    };
    parts.push(
        Part::new(
            format!(
                "t = {} of {} {timing}",
                app.sample_text(app.sample),
                app.sample_text(horizon)
            ),
            Style::default().add_modifier(Modifier::BOLD),
            0,
        )
        .short(format!("t = {} of {horizon}", app.sample_text(app.sample))),
    );
    match collides_now(app) {
        Some(true) => parts.push(
            Part::new(
                "COLLISION now",
                Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
                1,
            )
            .short("COLLIDES"),
        ),
        Some(false) => {
            parts.push(Part::new("clear now", Style::default().fg(Color::Green), 1).short("clear"));
        }
        None => parts.push(Part::new(
            "PLANNING…",
            Style::default().fg(Color::Black).bg(Color::Yellow),
            1,
        )),
    }
    if let Some(msg) = &app.message
        && app.message_fresh
    {
        parts.push(Part {
            message: true,
            ..Part::new(msg.clone(), Style::default().fg(Color::LightCyan), 2)
        });
    }
    let figure = if app.holds_applied() {
        let m = app.holds_makespan().unwrap_or(horizon);
        let start = app
            .holds_start_makespan()
            .map_or_else(|| "none works".to_string(), |m| m.to_string());
        let ideal = match app.holds_plan() {
            Some(h) => format!(
                " · ideal {} (not executable)",
                h.ideal_makespan()
                    .map_or_else(|| "none".to_string(), |m| m.to_string())
            ),
            None => String::new(),
        };
        Part::new(
            format!("HOLDS applied: makespan {m} · start delay {start}{ideal}"),
            Style::default().add_modifier(Modifier::BOLD),
            1,
        )
        .short(format!("HOLDS {m}"))
    } else if app.delay_applied {
        Part::new("delay applied (Fig. 4.2)", Style::default(), 3).short("delayed")
    } else if app.shown_plan == PlanKind::Holds {
        Part::new(
            "as programmed · holds shown (t applies)",
            Style::default(),
            3,
        )
        .short("programmed")
    } else {
        Part::new("as programmed (Fig. 4.1)", Style::default(), 3).short("programmed")
    };
    parts.push(figure);
    let looping = if app.looping { " loop" } else { "" };
    parts.push(match app.play {
        PlayState::Playing => Part::new(
            format!("▶ playing {}/s{looping}", app.speed()),
            Style::default(),
            3,
        )
        .short(format!("▶ {}/s{looping}", app.speed())),
        PlayState::Paused => Part::new(
            format!("⏸ paused ({}/s){looping}", app.speed()),
            Style::default(),
            3,
        )
        .short(format!("⏸ {}/s{looping}", app.speed())),
    });
    let view = view_name(&app.camera);
    let projection = if app.perspective() { "persp" } else { "ortho" };
    let mut toggles = vec![if app.hidden_lines {
        "hidden-line"
    } else {
        "wireframe"
    }];
    let mut short = vec![if app.hidden_lines { "hl" } else { "wire" }];
    if app.show_volumes {
        toggles.push("volumes");
        short.push("vol");
    }
    if app.ghost {
        toggles.push("ghost");
        short.push("ghost");
    }
    parts.push(
        Part::new(
            format!("view {view} · {projection} · {}", toggles.join(" · ")),
            Style::default(),
            4,
        )
        .short(format!("{view} {projection} {}", short.join(" "))),
    );
    if let Some(msg) = &app.message
        && !app.message_fresh
    {
        parts.push(Part {
            message: true,
            ..Part::new(msg.clone(), Style::default().fg(Color::Cyan), 5)
        });
    }
    let parts = fit_parts(parts, usize::from(area.width).saturating_sub(1));
    let mut line = line_of(&parts);
    line.spans.insert(0, Span::raw(" "));
    Paragraph::new(line)
        .style(Style::default().bg(Color::Black))
        .render(area, buf);
}

/// Whether the hint bar offers `H` (and the search pane shows the holds): the holds are
/// shown, they hold a robot somewhere other than at its start (where a start delay would
/// do), or one of two robots has via points between its start and end.
#[must_use]
pub fn holds_worth_a_key(app: &App) -> bool {
    app.shown_plan == PlanKind::Holds
        || app.holds_list().iter().any(|x| x.via_point > 0)
        || (app.scenario.robots.len() >= 2
            && app
                .scenario
                .robots
                .iter()
                .any(|r| r.motion.via_points().len() > 2))
}

/// The keys of what is open now: (keys, what, priority), `? help` not included.
fn hints(app: &App) -> Vec<(&'static str, &'static str, u8)> {
    if app.show_help {
        return if app.help_typing {
            vec![
                ("type", "to search", 0),
                ("Enter", "keep", 0),
                ("Esc", "clear", 0),
            ]
        } else {
            vec![
                ("↓↑", "scroll", 0),
                ("PgDn PgUp", "page", 1),
                ("/", "search", 0),
                ("Esc", "close", 0),
            ]
        };
    }
    if app.show_log {
        return vec![
            ("↓↑", "scroll", 0),
            ("PgDn PgUp", "page", 1),
            ("Esc :", "close", 0),
        ];
    }
    match &app.mode {
        Mode::Typing {
            purpose: Typing::Field(_),
            ..
        } => {
            return vec![
                ("Enter", "accept", 0),
                ("Esc", "cancel", 0),
                ("⌫", "delete", 1),
            ];
        }
        Mode::Typing { .. } => {
            return vec![
                ("Enter", "save", 0),
                ("Esc", "cancel", 0),
                ("⌫", "delete", 1),
            ];
        }
        Mode::Question(Question::QuitUnsaved) => {
            return vec![
                ("s", "save and quit", 0),
                ("d", "discard", 0),
                ("Esc", "stay", 0),
            ];
        }
        Mode::Question(Question::Overwrite { .. }) => {
            return vec![("y", "overwrite", 0), ("n Esc", "keep", 0)];
        }
        Mode::Question(Question::NewUnsaved) => {
            return vec![("y", "discard", 0), ("n Esc", "keep", 0)];
        }
        Mode::Edit => {
            return vec![
                ("↓↑", "field", 0),
                ("←→", "step", 0),
                ("H L", "big step", 2),
                ("Enter", "type", 0),
                ("u", "undo", 1),
                ("s", "save", 1),
                ("A D", "add/remove robot", 3),
                ("Esc", "leave", 0),
            ];
        }
        Mode::View => {}
    }
    let mut out = Vec::new();
    if let Some(_focus) = app.focus {
        out.extend([
            ("↓↑", "scroll", 0),
            ("Tab", "next pane", 1),
            ("Esc", "release", 1),
        ]);
    }
    match app.main_view {
        MainView::Map => {
            out.push(("click", "show cell", 1));
            if app.scenario.robots.len() > 2 {
                out.push(("M", "next pair", 1));
            }
            out.push(("m Esc", "back", 0));
        }
        MainView::Sweep => out.push(("c Esc", "back", 0)),
        MainView::Scene => {}
    }
    let play = if app.play == PlayState::Playing {
        "pause"
    } else {
        "play"
    };
    out.extend([
        ("space", play, 1),
        ("←→", "step", 1),
        (
            "t",
            match (app.delay_applied, app.shown_plan) {
                (true, PlanKind::Holds) => "remove holds",
                (false, PlanKind::Holds) => "apply holds",
                (true, PlanKind::StartDelay) => "remove delay",
                (false, PlanKind::StartDelay) => "apply delay",
            },
            1,
        ),
        ("} {", "collision", 2),
        (
            "H",
            match app.shown_plan {
                PlanKind::Holds => "start delay",
                PlanKind::StartDelay => "holds",
            },
            2,
        ),
        ("PgDn", "+10%", 4),
        ("W", "worst", 3),
        ("m", "map", 3),
        ("c", "chart", 4),
        ("E", "edit", 3),
        ("Tab", "panes", 4),
        (":", "log", 4),
        ("q", "quit", 2),
    ]);
    if app.main_view != MainView::Scene {
        out.retain(|(k, _, _)| !matches!(*k, "m" | "c"));
    }
    if !holds_worth_a_key(app) {
        out.retain(|(k, _, _)| *k != "H");
    }
    if app.focus.is_some() {
        out.retain(|(k, w, _)| !(*k == "Tab" && *w == "panes"));
    }
    out
}

/// Draws the key hint bar.
pub fn render_hints(app: &App, area: Rect, buf: &mut Buffer) {
    let key = Style::default()
        .fg(Color::Yellow)
        .add_modifier(Modifier::BOLD);
    let what = Style::default().fg(Color::Gray);
    let width = usize::from(area.width);
    let mut items = hints(app);
    let item_width = |(k, w, _): &(&str, &str, u8)| fit::str_width(k) + 1 + fit::str_width(w);
    let help_width = " ? help".len();
    loop {
        let used: usize = items.iter().map(|i| item_width(i) + 2).sum::<usize>() + 1;
        if used + help_width <= width || items.is_empty() {
            break;
        }
        if let Some(i) = items
            .iter()
            .enumerate()
            .max_by_key(|(i, (_, _, p))| (*p, *i))
            .map(|(i, _)| i)
        {
            items.remove(i);
        }
    }
    let mut spans = vec![Span::raw(" ")];
    for (k, w, _) in &items {
        spans.push(Span::styled(*k, key));
        spans.push(Span::styled(format!(" {w}  "), what));
    }
    spans.push(Span::styled("?", key));
    spans.push(Span::styled(" help", what));
    let line = fit::truncate(&Line::from(spans), width);
    Paragraph::new(line).render(area, buf);
}
