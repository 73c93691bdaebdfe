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

/// Every binding, in help order.
pub const BINDINGS: &[Binding] = &[
    Binding { keys: "space", example: key(KeyCode::Char(' ')), description: "play / pause" },
    Binding { keys: ". →", example: key(KeyCode::Char('.')), description: "one sample forward" },
    Binding { keys: ", ←", example: key(KeyCode::Char(',')), description: "one sample back" },
    Binding { keys: "g Home", example: key(KeyCode::Char('g')), description: "jump to start" },
    Binding { keys: "G End", example: key(KeyCode::Char('G')), description: "jump to end" },
    Binding { keys: "]", example: key(KeyCode::Char(']')), description: "play faster" },
    Binding { keys: "[", example: key(KeyCode::Char('[')), description: "play slower" },
    Binding { keys: "L", example: key(KeyCode::Char('L')), description: "loop on / off" },
    Binding { keys: "h l", example: key(KeyCode::Char('h')), description: "orbit left / right" },
    Binding { keys: "k j", example: key(KeyCode::Char('k')), description: "raise / lower the view (φ)" },
    Binding { keys: "z Z", example: key(KeyCode::Char('z')), description: "zoom in / out" },
    Binding { keys: "w a s d", example: key(KeyCode::Char('w')), description: "pan" },
    Binding { keys: "0", example: key(KeyCode::Char('0')), description: "reset the camera" },
    Binding { keys: "o", example: key(KeyCode::Char('o')), description: "orthographic / perspective" },
    Binding { keys: "1 2 3", example: key(KeyCode::Char('1')), description: "front, side, top view" },
    Binding { keys: "4 5", example: key(KeyCode::Char('4')), description: "the paper's φ = 30° and φ = 60° views" },
    Binding { keys: "x", example: key(KeyCode::Char('x')), description: "hidden-line removal on / off" },
    Binding { keys: "v", example: key(KeyCode::Char('v')), description: "show all collision volumes" },
    Binding { keys: "r", example: key(KeyCode::Char('r')), description: "rerun the heuristic search" },
    Binding { keys: "b", example: key(KeyCode::Char('b')), description: "rerun the blind search" },
    Binding { keys: "e", example: key(KeyCode::Char('e')), description: "rerun the exact search" },
    Binding { keys: "t", example: key(KeyCode::Char('t')), description: "apply / remove the found delay" },
    Binding { keys: "n", example: key(KeyCode::Char('n')), description: "delay the next robot instead" },
    Binding { keys: "+ -", example: key(KeyCode::Char('+')), description: "margin up / down 10 mm" },
    Binding { keys: "?", example: key(KeyCode::Char('?')), description: "this help" },
    Binding { keys: "q Esc ^C", example: key(KeyCode::Char('q')), description: "quit (Esc closes help)" },
];

/// Degrees per orbit key press.
pub const ORBIT_STEP_DEG: f64 = 10.0;
/// Zoom factor per key press.
pub const ZOOM_STEP: f64 = 1.25;
/// Fraction of the view per pan key press.
pub const PAN_STEP: f64 = 0.1;
/// Margin change per key press, mm.
pub const MARGIN_STEP_MM: f64 = 10.0;

/// The action for a key press, if any.
#[must_use]
pub fn action_for(key: KeyEvent) -> Option<Action> {
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return match key.code {
            KeyCode::Char('c') => Some(Action::Quit),
            _ => None,
        };
    }
    let action = match key.code {
        KeyCode::Char('q') | KeyCode::Esc => Action::Quit,
        KeyCode::Char(' ') => Action::TogglePlay,
        KeyCode::Char('.') | KeyCode::Right => Action::StepForward,
        KeyCode::Char(',') | KeyCode::Left => Action::StepBack,
        KeyCode::Char('g') | KeyCode::Home => Action::JumpStart,
        KeyCode::Char('G') | KeyCode::End => Action::JumpEnd,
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
        KeyCode::Char('n') => Action::NextDelayedRobot,
        KeyCode::Char('+' | '=') => Action::AdjustMargin(MARGIN_STEP_MM),
        KeyCode::Char('-' | '_') => Action::AdjustMargin(-MARGIN_STEP_MM),
        KeyCode::Char('?') => Action::ToggleHelp,
        _ => return None,
    };
    Some(action)
}
