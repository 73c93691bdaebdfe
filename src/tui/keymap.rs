//! The key map: a pure function from key presses to actions, and the table the help shows.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::projection::ViewPreset;
use crate::tui::action::{Action, SearchKind};

/// One key binding as the help overlay lists it.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// The keys, as shown.
    pub keys: &'static str,
    /// A key press that triggers it (the first of `keys`).
    pub example: KeyEvent,
    /// What it does.
    pub description: &'static str,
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
    Binding {
        keys: "space",
        example: key(KeyCode::Char(' ')),
        description: "play / pause",
    },
    Binding {
        keys: ". →",
        example: key(KeyCode::Char('.')),
        description: "one sample forward",
    },
    Binding {
        keys: ", ←",
        example: key(KeyCode::Char(',')),
        description: "one sample back",
    },
    Binding {
        keys: "PgDn PgUp",
        example: key(KeyCode::PageDown),
        description: "a tenth of the run forward / back",
    },
    Binding {
        keys: "g Home",
        example: key(KeyCode::Char('g')),
        description: "jump to start",
    },
    Binding {
        keys: "G End",
        example: key(KeyCode::Char('G')),
        description: "jump to end",
    },
    Binding {
        keys: "} {",
        example: key(KeyCode::Char('}')),
        description: "next / previous collision",
    },
    Binding {
        keys: "W",
        example: key(KeyCode::Char('W')),
        description: "jump to the worst sample (least clearance)",
    },
    Binding {
        keys: "]",
        example: key(KeyCode::Char(']')),
        description: "play faster",
    },
    Binding {
        keys: "[",
        example: key(KeyCode::Char('[')),
        description: "play slower",
    },
    Binding {
        keys: "L",
        example: key(KeyCode::Char('L')),
        description: "loop on / off",
    },
    Binding {
        keys: "h l",
        example: key(KeyCode::Char('h')),
        description: "orbit left / right",
    },
    Binding {
        keys: "k j",
        example: key(KeyCode::Char('k')),
        description: "raise / lower the view (φ)",
    },
    Binding {
        keys: "z Z",
        example: key(KeyCode::Char('z')),
        description: "zoom in / out",
    },
    Binding {
        keys: "w a s d",
        example: key(KeyCode::Char('w')),
        description: "pan",
    },
    Binding {
        keys: "0",
        example: key(KeyCode::Char('0')),
        description: "reset the camera",
    },
    Binding {
        keys: "o",
        example: key(KeyCode::Char('o')),
        description: "orthographic / perspective",
    },
    Binding {
        keys: "1 2 3",
        example: key(KeyCode::Char('1')),
        description: "front, side, top view",
    },
    Binding {
        keys: "4 5",
        example: key(KeyCode::Char('4')),
        description: "the paper's φ = 30° and φ = 60° views",
    },
    Binding {
        keys: "x",
        example: key(KeyCode::Char('x')),
        description: "hidden-line removal on / off",
    },
    Binding {
        keys: "v",
        example: key(KeyCode::Char('v')),
        description: "show all collision volumes",
    },
    Binding {
        keys: "p",
        example: key(KeyCode::Char('p')),
        description: "ghost: as-programmed poses behind delayed ones",
    },
    Binding {
        keys: "r",
        example: key(KeyCode::Char('r')),
        description: "rerun the heuristic search",
    },
    Binding {
        keys: "b",
        example: key(KeyCode::Char('b')),
        description: "rerun the blind search",
    },
    Binding {
        keys: "e",
        example: key(KeyCode::Char('e')),
        description: "rerun the exact search",
    },
    Binding {
        keys: "t",
        example: key(KeyCode::Char('t')),
        description: "apply / remove the shown plan (delay or holds)",
    },
    Binding {
        keys: "H",
        example: key(KeyCode::Char('H')),
        description: "show the holds at via points / the start delay",
    },
    Binding {
        keys: "I",
        example: key(KeyCode::Char('I')),
        description: "insert the holds into the scenario as waits",
    },
    Binding {
        keys: "n",
        example: key(KeyCode::Char('n')),
        description: "delay the next robot instead",
    },
    Binding {
        keys: "+ -",
        example: key(KeyCode::Char('+')),
        description: "margin up / down 10 mm",
    },
    Binding {
        keys: "m",
        example: key(KeyCode::Char('m')),
        description: "collision map: every delay at once",
    },
    Binding {
        keys: "M",
        example: key(KeyCode::Char('M')),
        description: "the map's next robot pair",
    },
    Binding {
        keys: "c",
        example: key(KeyCode::Char('c')),
        description: "chart: delay against base distance (Fig. 4.3)",
    },
    Binding {
        keys: "Tab ⇧Tab",
        example: key(KeyCode::Tab),
        description: "focus the next / previous side pane",
    },
    Binding {
        keys: "↓ ↑",
        example: key(KeyCode::Down),
        description: "scroll the focused pane",
    },
    Binding {
        keys: "R",
        example: key(KeyCode::Char('R')),
        description: "select the next robot (its joint angles)",
    },
    Binding {
        keys: ":",
        example: key(KeyCode::Char(':')),
        description: "message log: every message in full",
    },
    Binding {
        keys: "E",
        example: key(KeyCode::Char('E')),
        description: "edit the scenario (Esc leaves)",
    },
    Binding {
        keys: "u ^R",
        example: key(KeyCode::Char('u')),
        description: "undo / redo a change",
    },
    Binding {
        keys: "^S S",
        example: ctrl('s'),
        description: "save / save as",
    },
    Binding {
        keys: "N",
        example: key(KeyCode::Char('N')),
        description: "new scenario from the template",
    },
    Binding {
        keys: "?",
        example: key(KeyCode::Char('?')),
        description: "this help",
    },
    Binding {
        keys: "Esc",
        example: key(KeyCode::Esc),
        description: "close help, log, map, chart or pane focus",
    },
    Binding {
        keys: "^Z",
        example: ctrl('z'),
        description: "suspend (fg in the shell resumes)",
    },
    Binding {
        keys: "q ^C",
        example: key(KeyCode::Char('q')),
        description: "quit (asks if there are unsaved changes)",
    },
];

/// The help overlay's own keys.
pub const HELP_BINDINGS: &[Binding] = &[
    Binding {
        keys: "↓ ↑ j k",
        example: key(KeyCode::Down),
        description: "scroll",
    },
    Binding {
        keys: "PgDn PgUp",
        example: key(KeyCode::PageDown),
        description: "scroll a page",
    },
    Binding {
        keys: "/",
        example: key(KeyCode::Char('/')),
        description: "search (Enter keeps it, Esc clears it)",
    },
    Binding {
        keys: "Esc",
        example: key(KeyCode::Esc),
        description: "close (any other key closes too)",
    },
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
    Binding {
        keys: "↑ ↓ k j",
        example: key(KeyCode::Down),
        description: "select a field",
    },
    Binding {
        keys: "← → - +",
        example: key(KeyCode::Right),
        description: "small step (1°, 10 mm, 1 sample)",
    },
    Binding {
        keys: "H L PgDn PgUp",
        example: key(KeyCode::Char('L')),
        description: "large step (10°, 100 mm, 10 samples)",
    },
    Binding {
        keys: "Enter",
        example: key(KeyCode::Enter),
        description: "type a value (Enter accepts, Esc cancels)",
    },
    Binding {
        keys: "A D",
        example: key(KeyCode::Char('A')),
        description: "add a copy of this robot / remove it",
    },
    Binding {
        keys: "a w x",
        example: key(KeyCode::Char('a')),
        description: "on a move: copy it after / wait before / remove",
    },
    Binding {
        keys: "K J",
        example: key(KeyCode::Char('K')),
        description: "on a move: move it earlier / later",
    },
    Binding {
        keys: "u ^R",
        example: key(KeyCode::Char('u')),
        description: "undo / redo",
    },
    Binding {
        keys: "s S",
        example: key(KeyCode::Char('s')),
        description: "save / save as",
    },
    Binding {
        keys: "N",
        example: key(KeyCode::Char('N')),
        description: "new scenario from the template",
    },
    Binding {
        keys: "Esc",
        example: key(KeyCode::Esc),
        description: "leave the edit form",
    },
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
            (KeyContext::View | KeyContext::Edit, KeyCode::Char('z')) => Some(Action::Suspend),
            (KeyContext::View | KeyContext::Edit, KeyCode::Char('r')) => Some(Action::Redo),
            (KeyContext::View | KeyContext::Edit, KeyCode::Char('s')) => Some(Action::Save),
            _ => None,
        };
    }
    match context {
        KeyContext::View => view_action(key),
        KeyContext::Edit => edit_action(key),
        KeyContext::Typing | KeyContext::HelpSearch => match key.code {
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
