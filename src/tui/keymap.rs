//! The key map: a pure function from key presses to actions, and the table the help shows.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::draw::projection::ViewPreset;
use crate::plan::search::SearchKind;
use crate::tui::action::Action;
use crate::tui::line_edit::LineKey;

/// One key binding as the help overlay lists it, and as the hint bar offers it.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// The keys, as shown.
    pub keys: &'static str,
    /// A key press that triggers it (the first of `keys`).
    pub example: KeyEvent,
    /// What it does.
    pub description: &'static str,
    /// How the key hint bar offers it, when it does (and only while it would act: see
    /// [`crate::tui::bars::offered`]).
    pub hint: Option<Hint>,
}

/// A binding's entry in the key hint bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hint {
    /// The keys, as short as the bar shows them.
    pub keys: &'static str,
    /// What they do, in a word or two (the state may say it more exactly).
    pub what: &'static str,
    /// 0 is the most important; the least important give way first in a narrow bar.
    pub priority: u8,
}

/// A binding without a hint.
const fn bind(keys: &'static str, example: KeyEvent, description: &'static str) -> Binding {
    Binding {
        keys,
        example,
        description,
        hint: None,
    }
}

impl Binding {
    /// The binding, offered in the hint bar as `keys what`.
    const fn hint(self, keys: &'static str, what: &'static str, priority: u8) -> Self {
        Self {
            hint: Some(Hint {
                keys,
                what,
                priority,
            }),
            ..self
        }
    }
}

const fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

const fn ctrl(c: char) -> KeyEvent {
    KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL)
}

/// Which set of keys applies: the app's mode, as far as keys care.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyContext {
    /// Watching the simulation.
    View,
    /// Watching, with a side pane focused: PgDn PgUp scroll it.
    Pane,
    /// The edit form.
    Edit,
    /// Typing a value or a path.
    Typing,
    /// A yes/no or save/discard question.
    Question,
    /// The help overlay.
    Help,
    /// Typing a search in the help overlay.
    HelpSearch,
    /// The message log.
    Log,
}

/// Every binding, in help order.
pub const BINDINGS: &[Binding] = &[
    bind("space", key(KeyCode::Char(' ')), "play / pause").hint("space", "play", 1),
    bind(". →", key(KeyCode::Char('.')), "one sample forward").hint("←→", "step", 1),
    bind(", ←", key(KeyCode::Char(',')), "one sample back"),
    bind(
        "PgDn PgUp",
        key(KeyCode::PageDown),
        "a tenth of the run forward / back",
    )
    .hint("PgDn", "+10%", 4),
    bind("g Home", key(KeyCode::Char('g')), "jump to start"),
    bind("G End", key(KeyCode::Char('G')), "jump to end"),
    bind("} {", key(KeyCode::Char('}')), "next / previous collision").hint("} {", "collision", 2),
    bind(
        "W",
        key(KeyCode::Char('W')),
        "jump to the worst sample (least clearance)",
    )
    .hint("W", "worst", 3),
    bind("]", key(KeyCode::Char(']')), "play faster"),
    bind("[", key(KeyCode::Char('[')), "play slower"),
    bind("L", key(KeyCode::Char('L')), "loop on / off"),
    bind("h l", key(KeyCode::Char('h')), "orbit left / right"),
    bind("k j", key(KeyCode::Char('k')), "raise / lower the view (φ)"),
    bind("z Z", key(KeyCode::Char('z')), "zoom in / out"),
    bind("w a s d", key(KeyCode::Char('w')), "pan"),
    bind("0", key(KeyCode::Char('0')), "reset the camera"),
    bind("o", key(KeyCode::Char('o')), "orthographic / perspective"),
    bind("1 2 3", key(KeyCode::Char('1')), "front, side, top view"),
    bind(
        "4 5",
        key(KeyCode::Char('4')),
        "the paper's φ = 30° and φ = 60° views",
    ),
    bind("x", key(KeyCode::Char('x')), "hidden-line removal on / off"),
    bind("v", key(KeyCode::Char('v')), "show all collision volumes"),
    bind(
        "p",
        key(KeyCode::Char('p')),
        "ghost: as-programmed poses behind delayed ones",
    ),
    bind("r", key(KeyCode::Char('r')), "rerun the heuristic search"),
    bind("b", key(KeyCode::Char('b')), "rerun the blind search"),
    bind("e", key(KeyCode::Char('e')), "rerun the exact search"),
    bind(
        "t",
        key(KeyCode::Char('t')),
        "apply / remove the shown plan (delay or holds)",
    )
    .hint("t", "apply", 1),
    bind(
        "H",
        key(KeyCode::Char('H')),
        "show the holds at via points / the start delay",
    )
    .hint("H", "holds", 2),
    bind(
        "I",
        key(KeyCode::Char('I')),
        "insert the holds into the scenario as waits",
    )
    .hint("I", "holds as waits", 3),
    bind("n", key(KeyCode::Char('n')), "delay the next robot instead").hint("n", "next robot", 1),
    bind("+ -", key(KeyCode::Char('+')), "margin up / down 10 mm"),
    bind(
        "m",
        key(KeyCode::Char('m')),
        "collision map: every delay at once",
    )
    .hint("m", "map", 3),
    bind("M", key(KeyCode::Char('M')), "the map's next robot pair").hint("M", "next pair", 1),
    bind(
        "c",
        key(KeyCode::Char('c')),
        "chart: delay against base distance (Fig. 4.3)",
    )
    .hint("c", "chart", 4),
    bind(
        "Tab ⇧Tab",
        key(KeyCode::Tab),
        "focus the next / previous side pane",
    )
    .hint("Tab", "panes", 4),
    bind("↓ ↑", key(KeyCode::Down), "scroll the focused pane").hint("↓↑", "scroll", 0),
    bind(
        "R",
        key(KeyCode::Char('R')),
        "select the next robot (its joint angles)",
    ),
    bind(
        ":",
        key(KeyCode::Char(':')),
        "message log: every message in full",
    )
    .hint(":", "log", 4),
    bind(
        "E",
        key(KeyCode::Char('E')),
        "edit the scenario (Esc leaves)",
    )
    .hint("E", "edit", 3),
    bind("u ^R", key(KeyCode::Char('u')), "undo / redo a change").hint("u", "undo", 3),
    bind("^S S", ctrl('s'), "save / save as").hint("^S", "save", 3),
    bind(
        "N",
        key(KeyCode::Char('N')),
        "new scenario from the template",
    ),
    bind("?", key(KeyCode::Char('?')), "this help"),
    bind(
        "Esc",
        key(KeyCode::Esc),
        "close help, log, map, chart or pane focus",
    )
    .hint("Esc", "close", 1),
    bind("^Z", ctrl('z'), "suspend (fg in the shell resumes)"),
    bind(
        "q ^C",
        key(KeyCode::Char('q')),
        "quit (asks if there are unsaved changes)",
    )
    .hint("q", "quit", 2),
];

/// The help overlay's own keys.
pub const HELP_BINDINGS: &[Binding] = &[
    bind("↓ ↑ j k", key(KeyCode::Down), "scroll").hint("↓↑", "scroll", 0),
    bind("PgDn PgUp", key(KeyCode::PageDown), "scroll a page").hint("PgDn PgUp", "page", 1),
    bind(
        "/",
        key(KeyCode::Char('/')),
        "search (Enter keeps it, Esc clears it)",
    )
    .hint("/", "search", 0),
    bind("Esc", key(KeyCode::Esc), "close (any other key closes too)").hint("Esc", "close", 0),
];

/// The keys that change with a side pane focused (Tab): the rest are the view's.
pub const PANE_BINDINGS: &[Binding] = &[
    bind(
        "PgDn PgUp",
        key(KeyCode::PageDown),
        "scroll the focused pane a page",
    )
    .hint("PgDn PgUp", "page", 1),
    bind(
        "Esc",
        key(KeyCode::Esc),
        "release the pane (then PgDn PgUp step in time again)",
    )
    .hint("Esc", "release", 1),
];

/// The keys while typing a value or a path. It opens with the old value selected: the first
/// character typed replaces it, a cursor key keeps it to edit.
pub const TYPING_BINDINGS: &[Binding] = &[
    bind(
        "Enter",
        key(KeyCode::Enter),
        "accept the value (save to the path)",
    )
    .hint("Enter", "accept", 0),
    bind("Esc", key(KeyCode::Esc), "cancel, keep the old value").hint("Esc", "cancel", 0),
    bind(
        "⌫ Del",
        key(KeyCode::Backspace),
        "delete before / under the cursor",
    )
    .hint("⌫", "delete", 2),
    bind(
        "← → Home End",
        key(KeyCode::Left),
        "move the cursor (^A ^E: home, end)",
    )
    .hint("←→ Home End", "cursor", 3),
    bind(
        "^U",
        ctrl('u'),
        "delete before the cursor (all of it at the end)",
    )
    .hint("^U", "clear", 1),
    bind(
        "^W",
        ctrl('w'),
        "delete the word (or folder) before the cursor",
    )
    .hint("^W", "word", 2),
    bind("^K", ctrl('k'), "delete from the cursor to the end"),
];

/// The answers to a question (which apply depends on the question).
pub const QUESTION_BINDINGS: &[Binding] = &[
    bind("y", key(KeyCode::Char('y')), "yes").hint("y", "yes", 0),
    bind("s", key(KeyCode::Char('s')), "save first").hint("s", "save", 0),
    bind("d", key(KeyCode::Char('d')), "discard").hint("d", "discard", 0),
    bind("n", key(KeyCode::Char('n')), "no").hint("n", "no", 0),
    bind("Esc", key(KeyCode::Esc), "cancel").hint("Esc", "cancel", 0),
];

/// The message log's keys.
pub const LOG_BINDINGS: &[Binding] = &[
    bind("↓ ↑ j k", key(KeyCode::Down), "scroll").hint("↓↑", "scroll", 0),
    bind("PgDn PgUp", key(KeyCode::PageDown), "scroll a page").hint("PgDn PgUp", "page", 1),
    bind("Esc :", key(KeyCode::Esc), "close").hint("Esc :", "close", 0),
];

/// What the mouse does, for the help.
pub const MOUSE_HELP: &[(&str, &str)] = &[
    ("click timeline", "go to that sample"),
    ("click a pane", "focus it; the wheel scrolls it"),
    ("click the map", "show that pair of samples"),
    ("wheel on 3-D", "zoom"),
    ("drag on 3-D", "orbit"),
];

/// The edit form's bindings, in help order.
pub const EDIT_BINDINGS: &[Binding] = &[
    bind("↑ ↓ k j", key(KeyCode::Down), "select a field").hint("↓↑", "field", 0),
    bind(
        "← → - +",
        key(KeyCode::Right),
        "small step (1°, 10 mm, 1 sample; next kind, model)",
    )
    .hint("←→", "step", 0),
    bind(
        "H L PgDn PgUp",
        key(KeyCode::Char('L')),
        "large step (10°, 100 mm, 10 samples)",
    )
    .hint("H L", "big step", 2),
    bind(
        "Enter",
        key(KeyCode::Enter),
        "type a value (Enter accepts, Esc cancels)",
    )
    .hint("Enter", "type", 0),
    bind(
        "A D",
        key(KeyCode::Char('A')),
        "add a copy of this robot / remove it",
    )
    .hint("A D", "add/remove robot", 3),
    bind(
        "a w x",
        key(KeyCode::Char('a')),
        "on a move: copy it after / wait before / remove",
    )
    .hint("a w x", "copy/wait/remove move", 2),
    bind(
        "K J",
        key(KeyCode::Char('K')),
        "on a move: move it earlier / later",
    )
    .hint("K J", "move earlier/later", 3),
    bind("u ^R", key(KeyCode::Char('u')), "undo / redo").hint("u", "undo", 1),
    bind("s S", key(KeyCode::Char('s')), "save / save as").hint("s", "save", 1),
    bind(
        "N",
        key(KeyCode::Char('N')),
        "new scenario from the template",
    ),
    bind("Esc", key(KeyCode::Esc), "leave the edit form").hint("Esc", "leave", 0),
];

/// Degrees per orbit key press.
pub const ORBIT_STEP_DEG: f64 = 10.0;
/// Zoom factor per key press.
pub const ZOOM_STEP: f64 = 1.25;
/// Fraction of the view per pan key press.
pub const PAN_STEP: f64 = 0.1;
/// Margin change per key press, mm.
pub const MARGIN_STEP_MM: f64 = 10.0;

/// The action for a key press in a context, if any.
#[must_use]
pub fn action_for(context: KeyContext, key: KeyEvent) -> Option<Action> {
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return match (context, key.code) {
            (_, KeyCode::Char('c')) => Some(Action::Quit),
            (KeyContext::View | KeyContext::Pane | KeyContext::Edit, KeyCode::Char('z')) => {
                Some(Action::Suspend)
            }
            (KeyContext::View | KeyContext::Pane | KeyContext::Edit, KeyCode::Char('r')) => {
                Some(Action::Redo)
            }
            (KeyContext::View | KeyContext::Pane | KeyContext::Edit, KeyCode::Char('s')) => {
                Some(Action::Save)
            }
            (KeyContext::Typing, KeyCode::Char('u')) => Some(Action::Line(LineKey::ClearBefore)),
            (KeyContext::Typing, KeyCode::Char('k')) => Some(Action::Line(LineKey::ClearAfter)),
            (KeyContext::Typing, KeyCode::Char('w')) => Some(Action::Line(LineKey::DeleteWord)),
            (KeyContext::Typing, KeyCode::Char('a')) => Some(Action::Line(LineKey::Home)),
            (KeyContext::Typing, KeyCode::Char('e')) => Some(Action::Line(LineKey::End)),
            _ => None,
        };
    }
    match context {
        KeyContext::View => view_action(key),
        KeyContext::Pane => match key.code {
            KeyCode::PageDown => Some(Action::ScrollPage { down: true }),
            KeyCode::PageUp => Some(Action::ScrollPage { down: false }),
            _ => view_action(key),
        },
        KeyContext::Edit => edit_action(key),
        KeyContext::Typing => match key.code {
            KeyCode::Char(c) => Some(Action::TypeChar(c)),
            KeyCode::Backspace => Some(Action::Backspace),
            KeyCode::Enter => Some(Action::Confirm),
            KeyCode::Esc => Some(Action::Cancel),
            KeyCode::Left => Some(Action::Line(LineKey::Left)),
            KeyCode::Right => Some(Action::Line(LineKey::Right)),
            KeyCode::Home => Some(Action::Line(LineKey::Home)),
            KeyCode::End => Some(Action::Line(LineKey::End)),
            KeyCode::Delete => Some(Action::Line(LineKey::Delete)),
            _ => None,
        },
        KeyContext::HelpSearch => match key.code {
            KeyCode::Char(c) => Some(Action::TypeChar(c)),
            KeyCode::Backspace => Some(Action::Backspace),
            KeyCode::Enter => Some(Action::Confirm),
            KeyCode::Esc => Some(Action::Cancel),
            _ => None,
        },
        KeyContext::Question => match key.code {
            KeyCode::Char(c @ ('y' | 'n' | 's' | 'd')) => Some(Action::Answer(c)),
            KeyCode::Esc => Some(Action::Cancel),
            _ => None,
        },
        KeyContext::Help | KeyContext::Log => overlay_action(context, key),
    }
}

/// Keys over the help or the log: scrolling, search, closing; any other key is the view's
/// (which closes the help without acting).
fn overlay_action(context: KeyContext, key: KeyEvent) -> Option<Action> {
    let action = match key.code {
        KeyCode::Down | KeyCode::Char('j') => Action::Scroll(1),
        KeyCode::Up | KeyCode::Char('k') => Action::Scroll(-1),
        KeyCode::PageDown | KeyCode::Char(' ') => Action::ScrollPage { down: true },
        KeyCode::PageUp => Action::ScrollPage { down: false },
        KeyCode::Home | KeyCode::Char('g') => Action::ScrollEdge { end: false },
        KeyCode::End | KeyCode::Char('G') => Action::ScrollEdge { end: true },
        KeyCode::Char('/') if context == KeyContext::Help => Action::HelpSearch,
        KeyCode::Esc => Action::Cancel,
        KeyCode::Char(':') | KeyCode::Char('q') if context == KeyContext::Log => Action::ToggleLog,
        _ => return view_action(key).or(Some(Action::Cancel)),
    };
    Some(action)
}

fn edit_action(key: KeyEvent) -> Option<Action> {
    let action = match key.code {
        KeyCode::Up | KeyCode::Char('k') => Action::FieldUp,
        KeyCode::Down | KeyCode::Char('j') => Action::FieldDown,
        KeyCode::Left | KeyCode::Char('h' | '-') => Action::Step {
            up: false,
            large: false,
        },
        KeyCode::Right | KeyCode::Char('l' | '+' | '=') => Action::Step {
            up: true,
            large: false,
        },
        KeyCode::PageDown | KeyCode::Char('H' | '<') => Action::Step {
            up: false,
            large: true,
        },
        KeyCode::PageUp | KeyCode::Char('L' | '>') => Action::Step {
            up: true,
            large: true,
        },
        KeyCode::Enter => Action::StartTyping,
        KeyCode::Char('A') => Action::AddRobot,
        KeyCode::Char('D') => Action::RemoveRobot,
        KeyCode::Char('a') => Action::AddMove,
        KeyCode::Char('w') => Action::AddWait,
        KeyCode::Char('x') => Action::RemoveMove,
        KeyCode::Char('K') => Action::ReorderMove { earlier: true },
        KeyCode::Char('J') => Action::ReorderMove { earlier: false },
        KeyCode::Char('u') => Action::Undo,
        KeyCode::Char('U') => Action::Redo,
        KeyCode::Char('s') => Action::Save,
        KeyCode::Char('S') => Action::SaveAs,
        KeyCode::Char('N') => Action::NewScenario,
        KeyCode::Esc => Action::Cancel,
        KeyCode::Char('q') => Action::Quit,
        KeyCode::Char('?') => Action::ToggleHelp,
        KeyCode::Char(' ') => Action::TogglePlay,
        KeyCode::Char('.') => Action::StepForward,
        KeyCode::Char(',') => Action::StepBack,
        _ => return None,
    };
    Some(action)
}

fn view_action(key: KeyEvent) -> Option<Action> {
    let action = match key.code {
        KeyCode::Char('q') => Action::Quit,
        KeyCode::Esc => Action::Cancel,
        KeyCode::Char(' ') => Action::TogglePlay,
        KeyCode::Char('.') | KeyCode::Right => Action::StepForward,
        KeyCode::Char(',') | KeyCode::Left => Action::StepBack,
        KeyCode::Char('g') | KeyCode::Home => Action::JumpStart,
        KeyCode::Char('G') | KeyCode::End => Action::JumpEnd,
        KeyCode::PageDown => Action::BigStep { forward: true },
        KeyCode::PageUp => Action::BigStep { forward: false },
        KeyCode::Char('}') => Action::NextCollision,
        KeyCode::Char('{') => Action::PrevCollision,
        KeyCode::Char('W') => Action::JumpWorst,
        KeyCode::Char('p') => Action::ToggleGhost,
        KeyCode::Char('M') => Action::NextMapPair,
        KeyCode::Char('R') => Action::NextRobot,
        KeyCode::Char(':') => Action::ToggleLog,
        KeyCode::Tab => Action::FocusNext,
        KeyCode::BackTab => Action::FocusPrev,
        KeyCode::Down => Action::Scroll(1),
        KeyCode::Up => Action::Scroll(-1),
        KeyCode::Char(']') => Action::SpeedUp,
        KeyCode::Char('[') => Action::SlowDown,
        KeyCode::Char('L') => Action::ToggleLoop,
        KeyCode::Char('h') => Action::Orbit(-ORBIT_STEP_DEG, 0.0),
        KeyCode::Char('l') => Action::Orbit(ORBIT_STEP_DEG, 0.0),
        KeyCode::Char('k') => Action::Orbit(0.0, ORBIT_STEP_DEG),
        KeyCode::Char('j') => Action::Orbit(0.0, -ORBIT_STEP_DEG),
        KeyCode::Char('z') => Action::Zoom(ZOOM_STEP),
        KeyCode::Char('Z') => Action::Zoom(1.0 / ZOOM_STEP),
        KeyCode::Char('w') => Action::Pan(0.0, PAN_STEP),
        KeyCode::Char('s') => Action::Pan(0.0, -PAN_STEP),
        KeyCode::Char('a') => Action::Pan(-PAN_STEP, 0.0),
        KeyCode::Char('d') => Action::Pan(PAN_STEP, 0.0),
        KeyCode::Char('0') => Action::ResetCamera,
        KeyCode::Char('o') => Action::ToggleProjection,
        KeyCode::Char('1') => Action::View(ViewPreset::Front),
        KeyCode::Char('2') => Action::View(ViewPreset::Side),
        KeyCode::Char('3') => Action::View(ViewPreset::Top),
        KeyCode::Char('4') => Action::View(ViewPreset::Phi30),
        KeyCode::Char('5') => Action::View(ViewPreset::Phi60),
        KeyCode::Char('x') => Action::ToggleHiddenLines,
        KeyCode::Char('v') => Action::ToggleVolumes,
        KeyCode::Char('r') => Action::RunSearch(SearchKind::Heuristic),
        KeyCode::Char('b') => Action::RunSearch(SearchKind::Blind),
        KeyCode::Char('e') => Action::RunSearch(SearchKind::Exact),
        KeyCode::Char('t') => Action::ToggleDelay,
        KeyCode::Char('H') => Action::SwitchPlan,
        KeyCode::Char('I') => Action::HoldsToWaits,
        KeyCode::Char('n') => Action::NextDelayedRobot,
        KeyCode::Char('+' | '=') => Action::AdjustMargin(MARGIN_STEP_MM),
        KeyCode::Char('-' | '_') => Action::AdjustMargin(-MARGIN_STEP_MM),
        KeyCode::Char('?') => Action::ToggleHelp,
        KeyCode::Char('E') => Action::EnterEdit,
        KeyCode::Char('c') => Action::ToggleSweepView,
        KeyCode::Char('m') => Action::ToggleMapView,
        KeyCode::Char('u') => Action::Undo,
        KeyCode::Char('S') => Action::SaveAs,
        KeyCode::Char('N') => Action::NewScenario,
        _ => return None,
    };
    Some(action)
}
