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

use crate::draw::projection::{Camera, ViewPreset};
use crate::edit::FieldKind;
use crate::report::text::robot_name;
use crate::tui::action::Action;
use crate::tui::keymap::{
    BINDINGS, Binding, EDIT_BINDINGS, HELP_BINDINGS, Hint, KeyContext, LOG_BINDINGS, PANE_BINDINGS,
    QUESTION_BINDINGS, TYPING_BINDINGS, action_for,
};
use crate::tui::state::{App, MainView, Mode, PlanKind, PlayState, Question, Typing};
use crate::tui::text_fit;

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
    let text: usize = parts.iter().map(|p| text_fit::str_width(&p.text)).sum();
    text + text_fit::str_width(SEPARATOR) * parts.len().saturating_sub(1)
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

/// The order of giving way, the least important first, while a fresh message (a result, a
/// refusal) is shown: it comes first, so the mode texts (the plan shown, the play state, the
/// view and toggles) shorten and then give way before the time and the collision state
/// shorten, and it is cut only after all of them. A stale message gives way first of all.
const STEPS: &[Step] = &[
    Step::Shorten(4),
    Step::Cut(5, 16),
    Step::Drop(5),
    Step::Shorten(3),
    Step::Drop(4),
    Step::Shorten(1),
    Step::Drop(3),
    Step::Shorten(0),
    Step::Cut(2, 12),
    Step::Drop(2),
    Step::Drop(1),
];

/// The order of giving way without a fresh message: every part shortens before any gives
/// way, so the view and toggles stay as long as their short forms fit.
const QUIET_STEPS: &[Step] = &[
    Step::Shorten(4),
    Step::Cut(5, 16),
    Step::Drop(5),
    Step::Shorten(3),
    Step::Shorten(1),
    Step::Shorten(0),
    Step::Drop(4),
    Step::Drop(3),
    Step::Drop(1),
];

/// Fits parts to `width` by [`STEPS`] (with a fresh message, priority 2) or [`QUIET_STEPS`].
fn fit_parts(mut parts: Vec<Part>, width: usize) -> Vec<Part> {
    let fresh = parts.iter().any(|p| p.message && p.priority == 2);
    for step in if fresh { STEPS } else { QUIET_STEPS } {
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
                    let w = text_fit::str_width(&parts[i].text);
                    if w >= over + keep {
                        parts[i].text = text_fit::fit_str(&parts[i].text, w - over);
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
    // The delays of a schedule stay in the short form too: they are what the run shows.
    let (timing, short_timing) = if app.holds_applied() {
        let holds = app.holds_list().len();
        (
            format!("(holds: {holds} hold{})", if holds == 1 { "" } else { "s" }),
            String::new(),
        )
    } else if delays.as_slice().iter().filter(|d| **d > 0).count() > 1 {
        let list: Vec<String> = delays.as_slice().iter().map(ToString::to_string).collect();
        (
            format!("(delays {})", list.join("/")),
            format!(" ({})", list.join("/")),
        )
    } else {
        (
            format!("(T {} + d {})", app.scenario.samples, app.delay_in_use()),
            String::new(),
        )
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
        .short(format!(
            "t = {} of {horizon}{short_timing}",
            app.sample_text(app.sample)
        )),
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
            if app.t_offer().is_some() {
                "as programmed · holds shown (t applies)"
            } else {
                "as programmed · holds shown"
            },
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

/// One entry of the key hint bar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Offer {
    /// The keys, as shown.
    pub keys: String,
    /// What they do now.
    pub what: String,
    /// 0 is the most important.
    pub priority: u8,
    /// The binding's keys in the key map (`Binding::keys`), to find what it does.
    pub binding: &'static str,
}

/// The key tables of a context, in the order the hint bar reads them.
fn tables(context: KeyContext) -> &'static [&'static [Binding]] {
    match context {
        KeyContext::View => &[BINDINGS],
        KeyContext::Pane => &[PANE_BINDINGS, BINDINGS],
        KeyContext::Edit => &[EDIT_BINDINGS],
        KeyContext::Typing => &[TYPING_BINDINGS],
        KeyContext::Question => &[QUESTION_BINDINGS],
        KeyContext::Help => &[HELP_BINDINGS],
        KeyContext::HelpSearch => &[],
        KeyContext::Log => &[LOG_BINDINGS],
    }
}

/// The hint bar's entries now, most important first (`? help` not included): every binding of
/// the key map that has a hint and that would act in the current state, with what it would
/// do. Built from the key map, so a key is offered exactly where the map has it.
#[must_use]
pub fn hints(app: &App) -> Vec<Offer> {
    let context = app.key_context();
    let mut out: Vec<Offer> = Vec::new();
    let mut actions: Vec<Action> = Vec::new();
    if context == KeyContext::HelpSearch {
        return vec![
            offer("type", "to search", 0, ""),
            offer("Enter", "keep", 0, ""),
            offer("Esc", "clear", 0, ""),
        ];
    }
    for table in tables(context) {
        for b in *table {
            let Some(hint) = b.hint else { continue };
            let Some(action) = action_for(context, b.example) else {
                continue;
            };
            let Some(o) = offered(app, action, hint, b.keys) else {
                continue;
            };
            // What the context's own table already offers (PgDn with a pane focused).
            if out.iter().any(|x| x.keys == o.keys) || actions.contains(&action) {
                continue;
            }
            actions.push(action);
            out.push(o);
        }
    }
    if context == KeyContext::View && app.main_view == MainView::Map {
        out.push(offer("click", "show cell", 1, ""));
    }
    // Most important first; within a priority, in the key map's order; quit last of all.
    out.sort_by_key(|o| (o.binding == "q ^C", o.priority));
    out
}

fn offer(keys: &str, what: &str, priority: u8, binding: &'static str) -> Offer {
    Offer {
        keys: keys.to_string(),
        what: what.to_string(),
        priority,
        binding,
    }
}

/// Whether a hinted binding would act now, and what it would do: the state's availability of
/// each action. None hides the key (it would do nothing, or only say that it cannot).
#[must_use]
pub fn offered(app: &App, action: Action, hint: Hint, binding: &'static str) -> Option<Offer> {
    let same = |what: &str| Some(offer(hint.keys, what, hint.priority, binding));
    match &app.mode {
        Mode::Typing { purpose, line } => {
            return match action {
                Action::Confirm => same(match purpose {
                    Typing::Field(_) => "accept",
                    Typing::SavePath => "save",
                }),
                Action::Line(_) | Action::Backspace if line.text().is_empty() => None,
                _ => same(hint.what),
            };
        }
        Mode::Question(q) => {
            let what = match (q, action) {
                (Question::QuitUnsaved, Action::Answer('s')) => "save and quit",
                (Question::QuitUnsaved, Action::Answer('d')) => "discard and quit",
                (Question::QuitUnsaved, Action::Cancel) => "stay",
                (Question::Overwrite { .. }, Action::Answer('y')) => "overwrite",
                (Question::Overwrite { .. }, Action::Answer('n')) => "keep",
                (Question::NewUnsaved, Action::Answer('y')) => "discard",
                (Question::NewUnsaved, Action::Answer('n')) => "keep",
                (Question::Overwrite { .. } | Question::NewUnsaved, Action::Cancel) => "keep",
                _ => return None,
            };
            return same(what);
        }
        Mode::Edit if app.overlay.is_none() => {
            return offered_in_form(app, action, hint, binding);
        }
        _ => {}
    }
    if app.overlay.is_some() {
        let can_scroll = if app.help().is_some() {
            crate::tui::layout::help::geometry(app, app.area()).max_scroll() > 0
        } else {
            crate::tui::layout::log::log_geometry(app, app.area()).max_scroll() > 0
        };
        return match action {
            Action::Scroll(_) | Action::ScrollPage { .. } if !can_scroll => None,
            _ => same(hint.what),
        };
    }
    match action {
        Action::TogglePlay => same(if app.play == PlayState::Playing {
            "pause"
        } else {
            "play"
        }),
        Action::NextCollision => app
            .timeline()
            .is_some_and(|t| t.iter().any(|c| *c < 0.0))
            .then(|| same(hint.what))
            .flatten(),
        Action::ToggleDelay => app.t_offer().and_then(&same),
        Action::SwitchPlan => {
            let worth = app.holds_worth_a_key()
                && (app.shown_plan == PlanKind::Holds
                    || (app.holds_retiming().is_some() && !app.holds_list().is_empty()));
            worth
                .then(|| {
                    same(match app.shown_plan {
                        PlanKind::Holds => "start delay",
                        PlanKind::StartDelay => "holds",
                    })
                })
                .flatten()
        }
        // Waits are written into programmes only.
        Action::HoldsToWaits => (app.editor.is_some()
            && app.shown_plan == PlanKind::Holds
            && !app.holds_list().is_empty()
            && app.holds_retiming().is_some()
            && app.holds_list().iter().all(|h| {
                app.scenario
                    .robots
                    .get(h.robot)
                    .is_some_and(|r| matches!(r.motion, crate::input::motion::Motion::Programme(_)))
            }))
        .then(|| same(hint.what))
        .flatten(),
        Action::NextDelayedRobot => {
            // Offered where it helps: no delay of this robot works, another's does.
            let analysis = app.analysis()?;
            if analysis.exact.delay.is_some() || app.schedule_delays().is_some() {
                return None;
            }
            let n = app.scenario.robots.len().max(1);
            let next = (app.delayed_robot() + 1) % n;
            analysis
                .other_robots
                .iter()
                .any(|alt| alt.delay.is_some())
                .then(|| same(&format!("delay {}", robot_name(&app.scenario, next))))
                .flatten()
        }
        Action::ToggleMapView => match app.main_view {
            MainView::Map => Some(offer(hint.keys, "back", 0, binding)),
            MainView::Scene => same(hint.what),
            MainView::Sweep => None,
        },
        Action::ToggleSweepView => match app.main_view {
            MainView::Sweep => Some(offer(hint.keys, "back", 0, binding)),
            MainView::Scene if app.scenario.robots.len() == 2 => same(hint.what),
            _ => None,
        },
        Action::NextMapPair => (app.main_view == MainView::Map && app.scenario.robots.len() > 2)
            .then(|| same(hint.what))
            .flatten(),
        Action::FocusNext => same(if app.focus.is_some() {
            "next pane"
        } else {
            hint.what
        }),
        Action::Scroll(_) | Action::ScrollPage { .. } => app
            .focus
            .is_some_and(|id| crate::tui::layout::screen::pane_max_scroll(app, id) > 0)
            .then(|| same(hint.what))
            .flatten(),
        // Esc closes the map or the chart first, then releases the pane.
        Action::Cancel => app
            .focus
            .is_some()
            .then(|| {
                same(if app.main_view == MainView::Scene {
                    "release"
                } else {
                    "back"
                })
            })
            .flatten(),
        Action::EnterEdit => app.editor.is_some().then(|| same(hint.what)).flatten(),
        Action::Undo => app
            .editor
            .as_ref()
            .is_some_and(|e| e.history().0 > 0)
            .then(|| same(hint.what))
            .flatten(),
        Action::Save => app.dirty().then(|| same(hint.what)).flatten(),
        _ => same(hint.what),
    }
}

/// [`offered`] in the edit form: the keys that act on the selected field.
fn offered_in_form(app: &App, action: Action, hint: Hint, binding: &'static str) -> Option<Offer> {
    let same = |what: &str| Some(offer(hint.keys, what, hint.priority, binding));
    let editor = app.editor.as_ref()?;
    let field = editor.fields().get(app.selected).cloned();
    let kind = field.as_ref().map(|f| f.kind);
    let on_move = field.as_ref().and_then(|f| f.id.move_of());
    match action {
        Action::Step { large: false, .. } => match kind? {
            FieldKind::Text => None,
            FieldKind::Choice => same("kind"),
            FieldKind::Model => same("model"),
            FieldKind::Integer { .. } | FieldKind::Number { .. } => same(hint.what),
        },
        Action::Step { large: true, .. } => match kind? {
            FieldKind::Integer { step, large, .. } if large != step => same(hint.what),
            FieldKind::Number { .. } => same(hint.what),
            _ => None,
        },
        Action::AddRobot => same(if app.scenario.robots.len() > 2 {
            "add/remove robot"
        } else {
            "add robot"
        })
        .map(|o| Offer {
            keys: if app.scenario.robots.len() > 2 {
                o.keys
            } else {
                "A".to_string()
            },
            ..o
        }),
        Action::AddMove => on_move.and_then(|_| same(hint.what)),
        Action::ReorderMove { .. } => on_move
            .filter(|(r, _)| editor.move_count(*r) > 1)
            .and_then(|_| same(hint.what)),
        Action::Undo => (editor.history().0 > 0).then(|| same(hint.what)).flatten(),
        Action::Save => (editor.dirty() || editor.path().is_none())
            .then(|| same(hint.what))
            .flatten(),
        _ => same(hint.what),
    }
}

/// Draws the key hint bar.
pub fn render_hints(app: &App, area: Rect, buf: &mut Buffer) {
    let key = Style::default()
        .fg(Color::Yellow)
        .add_modifier(Modifier::BOLD);
    let what = Style::default().fg(Color::Gray);
    let width = usize::from(area.width);
    let mut items = hints(app);
    let item_width = |o: &Offer| text_fit::str_width(&o.keys) + 1 + text_fit::str_width(&o.what);
    let help_width = " ? help".len();
    loop {
        let used: usize = items.iter().map(|i| item_width(i) + 2).sum::<usize>() + 1;
        if used + help_width <= width || items.is_empty() {
            break;
        }
        if let Some(i) = items
            .iter()
            .enumerate()
            .max_by_key(|(i, o)| (o.priority, *i))
            .map(|(i, _)| i)
        {
            items.remove(i);
        }
    }
    let mut spans = vec![Span::raw(" ")];
    for o in &items {
        spans.push(Span::styled(o.keys.clone(), key));
        spans.push(Span::styled(format!(" {}  ", o.what), what));
    }
    spans.push(Span::styled("?", key));
    spans.push(Span::styled(" help", what));
    let line = text_fit::truncate(&Line::from(spans), width);
    Paragraph::new(line).render(area, buf);
}
