//! Every message the app understands: the only way its state changes.

use crate::draw::projection::ViewPreset;

/// A mouse button or wheel event, at a cell of the terminal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MouseInput {
    /// What happened.
    pub kind: MouseKind,
    /// Column, from 0 at the left.
    pub column: u16,
    /// Row, from 0 at the top.
    pub row: u16,
}

/// What the mouse did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MouseKind {
    /// The left button went down.
    Press,
    /// The mouse moved with the left button down.
    Drag,
    /// The left button came up.
    Release,
    /// The wheel turned up (away from the user).
    WheelUp,
    /// The wheel turned down.
    WheelDown,
}

/// A message to [`App::update`](crate::tui::state::App::update).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Show global sample k (clamped to the plan's last): a click on the timeline, a script.
    Seek(usize),
    /// Give the keys to a side pane, or to the view (None).
    Focus(Option<crate::tui::pane_id::PaneId>),
    /// Select the edit form's field at this index (clamped to the last).
    SelectField(usize),
    /// Show the collision map of robots (A, B), 0-based.
    ShowMapPair(usize, usize),
    /// Put the camera here (a saved view).
    SetCamera(crate::draw::projection::Camera),
    /// Leave the app (or close the help overlay first).
    Quit,
    /// Suspend the app (Ctrl-Z); the event loop stops the process and redraws on return.
    Suspend,
    /// The terminal's size, columns × rows (sent by the event loop).
    Resize(u16, u16),
    /// A mouse event.
    Mouse(MouseInput),
    /// Focus the next side pane (Tab).
    FocusNext,
    /// Focus the previous side pane (Shift-Tab).
    FocusPrev,
    /// Scroll the focused pane, the help or the log by rows (negative: up).
    Scroll(i32),
    /// Scroll the help or the log by a page.
    ScrollPage {
        /// Down (true) or up.
        down: bool,
    },
    /// Scroll the help or the log to its start or its end.
    ScrollEdge {
        /// The end (true) or the start.
        end: bool,
    },
    /// Start typing a search in the help (`/`).
    HelpSearch,
    /// Show or hide the message log (`:`).
    ToggleLog,
    /// A tenth of the horizon forward or back (PgDn / PgUp).
    BigStep {
        /// Forward (true) or back.
        forward: bool,
    },
    /// Jump to the start of the next collision.
    NextCollision,
    /// Jump to the start of the previous collision.
    PrevCollision,
    /// Jump to the sample with the smallest clearance.
    JumpWorst,
    /// Draw the as-programmed poses faintly behind the delayed ones, or not.
    ToggleGhost,
    /// Show the next robot pair in the collision map.
    NextMapPair,
    /// Select the next robot (its joint angles in the compact layout and the joint pane).
    NextRobot,
    /// Advance time by one animation tick (sent by the event loop while playing).
    Tick,
    /// Play or pause.
    TogglePlay,
    /// One sample forward.
    StepForward,
    /// One sample back.
    StepBack,
    /// Jump to sample 0.
    JumpStart,
    /// Jump to the last sample.
    JumpEnd,
    /// Play faster.
    SpeedUp,
    /// Play slower.
    SlowDown,
    /// Loop at the end, or stop there.
    ToggleLoop,
    /// Turn the camera: azimuth and elevation change, degrees.
    Orbit(f64, f64),
    /// Multiply the zoom.
    Zoom(f64),
    /// Move the view, in fractions of the view's size.
    Pan(f64, f64),
    /// Back to the default camera.
    ResetCamera,
    /// Orthographic or perspective.
    ToggleProjection,
    /// A preset view.
    View(ViewPreset),
    /// Hidden-line removal on or off.
    ToggleHiddenLines,
    /// Outline every collision volume, or only the colliding ones.
    ToggleVolumes,
    /// Rerun a search.
    RunSearch(crate::plan::search::SearchKind),
    /// Apply the found delay or go back to the plan as programmed (Fig. 4.2 / Fig. 4.1).
    ToggleDelay,
    /// Show (and apply, when a plan is applied) the holds at via points instead of the start
    /// delay, or back.
    SwitchPlan,
    /// Write the holds plan into the scenario as waits (one undoable edit).
    HoldsToWaits,
    /// Delay the next robot instead.
    NextDelayedRobot,
    /// Change the margin, mm.
    AdjustMargin(f64),
    /// Show or hide the key list.
    ToggleHelp,
    /// Show the collision map instead of the 3-D view, or go back.
    ToggleMapView,
    /// Show the sweep chart (delay against base distance) instead of the 3-D view, or go back.
    ToggleSweepView,
    /// Open the edit form.
    EnterEdit,
    /// Select the previous field.
    FieldUp,
    /// Select the next field.
    FieldDown,
    /// Step the selected field up or down, by its small or large step.
    Step {
        /// Up (true) or down.
        up: bool,
        /// The large step.
        large: bool,
    },
    /// Start typing a value for the selected field.
    StartTyping,
    /// A typed character.
    TypeChar(char),
    /// Delete the typed character before the cursor (or the selected old value).
    Backspace,
    /// A key that moves the cursor or deletes in the line being typed.
    Line(crate::tui::line_edit::LineKey),
    /// Enter: accept the typed value or the prompt.
    Confirm,
    /// Esc: cancel typing or a prompt, or leave the edit form.
    Cancel,
    /// Undo the last change.
    Undo,
    /// Redo the last undone change.
    Redo,
    /// Add a robot (a copy of the selected one).
    AddRobot,
    /// Remove the selected robot.
    RemoveRobot,
    /// Add a copy of the selected move right after it.
    AddMove,
    /// Add a wait before the selected move.
    AddWait,
    /// Remove the selected move.
    RemoveMove,
    /// Move the selected move one place earlier (true) or later.
    ReorderMove {
        /// Earlier (true) or later.
        earlier: bool,
    },
    /// Save to the scenario's file (asks for a path when it has none).
    Save,
    /// Save to a new path.
    SaveAs,
    /// Start a new scenario from the template.
    NewScenario,
    /// An answer to a yes/no or save/discard prompt.
    Answer(char),
}
