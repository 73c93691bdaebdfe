//! The terminal simulator: a thin TEA-shaped shell over the simulation core.
//!
//! Its rooms, from the ground up (each imports only from those above it in this list):
//!
//! - [`action`], [`keymap`], [`line_edit`], [`jobs`], [`palette`], [`pane_id`], [`text_fit`]:
//!   the messages, the pure key map, the line being typed, work off the UI thread, colours, and
//!   text that wraps or ends in `…`. None of them knows the app.
//! - [`state`]: the [`App`] itself: its data (private to the app) and the queries on it.
//!   Every result of long work (analysis, certification, clearance timeline, map grid, view
//!   fit) is stored here by `update`; nothing is computed while a frame is drawn.
//! - [`content`]: what the side panes and the help say, as styled lines, from the state.
//! - [`layout`]: where everything sits on screen, shared by the views and the mouse.
//! - [`view`]: `impl Widget for &App` and one file per part of the screen.
//! - [`still`]: one frame set up from options (`workcell render`, snapshot tests).
//! - [`update`]: the one `update` (`Action` → state), the jobs it starts and picks up, and
//!   the work a frame needs done before it is drawn ([`App::prepare`]).
//!
//! Only this module names ratatui or crossterm.

pub mod action;
pub mod content;
pub mod jobs;
pub mod keymap;
pub mod layout;
pub mod line_edit;
pub mod palette;
pub mod pane_id;
pub mod state;
pub mod still;
pub mod text_fit;
pub mod update;
pub mod view;

use std::io::Write as _;
use std::time::{Duration, Instant};

use crossterm::event::{
    self, DisableMouseCapture, EnableMouseCapture, Event, KeyEventKind, MouseButton, MouseEventKind,
};

pub use action::{Action, MouseInput, MouseKind};
pub use palette::{ColorChoice, ColorMode};
pub use state::{App, MarkerKind, PlayState};

use crate::edit::Editor;

/// The most frames drawn per second while playing; faster playback advances several samples
/// per frame.
pub const MAX_FPS: f64 = 60.0;

/// Runs the app until the user quits. The terminal is restored on every exit path; a panic
/// hook restores it (mouse capture included) after a panic too.
///
/// # Errors
/// Terminal I/O failures.
pub fn run(editor: Editor, marker: MarkerKind, colors: ColorMode) -> std::io::Result<()> {
    let mut app = App::with_editor_on(editor, state::Runner::Background);
    app.marker = marker;
    app.colors = colors;
    restore_on_signals()?;
    let result = ratatui::try_init().and_then(|mut terminal| {
        install_mouse_restoring_hook();
        crossterm::execute!(std::io::stdout(), EnableMouseCapture)?;
        event_loop(&mut terminal, &mut app)
    });
    let _ = crossterm::execute!(std::io::stdout(), DisableMouseCapture);
    ratatui::restore();
    result
}

/// Held while a frame is drawn, and by the signal thread from restoring the terminal to the
/// exit, so that no frame is drawn over the restored terminal.
static SCREEN: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// On SIGTERM, SIGHUP, SIGINT or SIGQUIT (`kill`, a closed terminal; in raw mode Ctrl-C is a
/// key, not a signal), restores the terminal and exits with status 128 + the signal's number,
/// as a shell reports a process killed by it. A thread waits for the signals (`signal-hook`),
/// so the event loop knows nothing of them.
fn restore_on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGTERM, SIGHUP, SIGINT, SIGQUIT])?;
    std::thread::Builder::new()
        .name("workcell-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let _screen = SCREEN
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                let _ = crossterm::execute!(std::io::stdout(), DisableMouseCapture);
                ratatui::restore();
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Chains a panic hook that turns mouse capture off before ratatui's restores the terminal.
fn install_mouse_restoring_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let _ = crossterm::execute!(std::io::stdout(), DisableMouseCapture);
        previous(info);
    }));
}

/// The mouse event as an action, for the events the app uses.
fn mouse_action(m: event::MouseEvent) -> Option<Action> {
    let kind = match m.kind {
        MouseEventKind::Down(MouseButton::Left) => MouseKind::Press,
        MouseEventKind::Drag(MouseButton::Left) => MouseKind::Drag,
        MouseEventKind::Up(MouseButton::Left) => MouseKind::Release,
        MouseEventKind::ScrollUp => MouseKind::WheelUp,
        MouseEventKind::ScrollDown => MouseKind::WheelDown,
        _ => return None,
    };
    Some(Action::Mouse(MouseInput {
        kind,
        column: m.column,
        row: m.row,
    }))
}

/// Stops the process (Ctrl-Z) with the terminal restored, and takes it back on `fg`.
fn suspend(terminal: &mut ratatui::DefaultTerminal) -> std::io::Result<()> {
    let mut out = std::io::stdout();
    crossterm::execute!(out, DisableMouseCapture)?;
    ratatui::restore();
    out.flush()?;
    #[cfg(unix)]
    signal_hook::low_level::raise(signal_hook::consts::SIGTSTP)?;
    // Running again (after `fg`): the terminal as the app needs it, redrawn from scratch.
    crossterm::terminal::enable_raw_mode()?;
    crossterm::execute!(
        out,
        crossterm::terminal::EnterAlternateScreen,
        EnableMouseCapture
    )?;
    terminal.clear()
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut App) -> std::io::Result<()> {
    let size = terminal.size()?;
    app.update(Action::Resize(size.width, size.height));
    let mut last_tick = Instant::now();
    // Samples owed to playback: at more samples per second than frames, several per frame.
    let mut owed = 0.0_f64;
    loop {
        app.poll();
        {
            let _screen = SCREEN
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            terminal.draw(|frame| frame.render_widget(&*app, frame.area()))?;
        }
        if app.should_quit {
            return Ok(());
        }
        if app.suspend_requested {
            app.suspend_requested = false;
            suspend(terminal)?;
            continue;
        }
        let speed = f64::from(app.speed().max(1));
        let period = Duration::from_secs_f64((1.0 / speed).max(1.0 / MAX_FPS));
        let timeout = if app.play == PlayState::Playing {
            period.saturating_sub(last_tick.elapsed())
        } else if app.busy() || app.map_percent().is_some() {
            Duration::from_millis(50)
        } else {
            Duration::from_millis(500)
        };
        if event::poll(timeout)? {
            // Everything already waiting, then one frame: typing ahead never lags the screen.
            loop {
                match event::read()? {
                    Event::Key(key) if key.kind == KeyEventKind::Press => {
                        if let Some(action) = keymap::action_for(app.key_context(), key) {
                            app.update(action);
                        }
                    }
                    Event::Mouse(m) => {
                        if let Some(action) = mouse_action(m) {
                            app.update(action);
                        }
                    }
                    Event::Resize(w, h) => app.update(Action::Resize(w, h)),
                    _ => {}
                }
                if app.should_quit || app.suspend_requested || !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
        if app.play == PlayState::Playing {
            let elapsed = last_tick.elapsed();
            if elapsed >= period {
                owed += elapsed.as_secs_f64() * speed;
                last_tick = Instant::now();
                // Never more than one pass over the run per frame.
                let steps = owed
                    .floor()
                    .min(crate::input::motion::to_f64(app.horizon() + 1));
                owed -= owed.floor();
                let mut k = 0.0;
                while k < steps && app.play == PlayState::Playing {
                    app.update(Action::Tick);
                    k += 1.0;
                }
            }
        } else {
            owed = 0.0;
            last_tick = Instant::now();
        }
    }
}
