//! The terminal simulator: a thin TEA-shaped shell over the simulation core.
//!
//! - [`app`]: the [`App`] model and its one `update`.
//! - [`action`]: the [`Action`] messages.
//! - [`keymap`]: the pure key map and the help table.
//! - [`jobs`]: work that can take longer than a frame, off the UI thread.
//! - [`ui`]: `impl Widget for &App` and the layout.
//! - [`view3d`], [`panes`], [`timeline`], [`form`], [`sweep_view`], [`map_view`]: the parts of the screen.
//! - [`palette`]: the colours.
//! - [`text_render`]: a frame as plain or ANSI text, for `workcell render` and tests.
//!
//! Only this module names ratatui or crossterm.

pub mod action;
pub mod app;
pub mod form;
pub mod jobs;
pub mod keymap;
pub mod map_view;
pub mod palette;
pub mod panes;
pub mod sweep_view;
pub mod text_render;
pub mod timeline;
pub mod ui;
pub mod view3d;

use std::time::{Duration, Instant};

use crossterm::event::{self, Event, KeyEventKind};

pub use action::{Action, SearchKind};
pub use app::{App, MarkerKind, PlayState};

use crate::edit::Editor;

/// Runs the app until the user quits. The terminal is restored on every exit path; ratatui's
/// panic hook restores it after a panic too.
///
/// # Errors
/// Terminal I/O failures.
pub fn run(editor: Editor, marker: MarkerKind) -> std::io::Result<()> {
    let mut app = App::with_editor_on(editor, app::Runner::Background);
    app.marker = marker;
    restore_on_signals()?;
    let result = ratatui::try_init().and_then(|mut terminal| event_loop(&mut terminal, &mut app));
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
                ratatui::restore();
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut App) -> std::io::Result<()> {
    let mut last_tick = Instant::now();
    loop {
        app.poll_jobs();
        app.settle(app::SETTLE);
        {
            let _screen = SCREEN
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            terminal.draw(|frame| frame.render_widget(&*app, frame.area()))?;
        }
        if app.should_quit {
            return Ok(());
        }
        let period = Duration::from_secs_f64(1.0 / f64::from(app.speed().max(1)));
        let timeout = if app.play == PlayState::Playing {
            period.saturating_sub(last_tick.elapsed())
        } else if app.busy() {
            Duration::from_millis(50)
        } else {
            Duration::from_millis(500)
        };
        if event::poll(timeout)? {
            match event::read()? {
                Event::Key(key) if key.kind == KeyEventKind::Press => {
                    if let Some(action) = keymap::action_for(app.key_context(), key) {
                        app.update(action);
                    }
                }
                // A resize only needs the redraw at the top of the loop.
                _ => {}
            }
        }
        if app.play == PlayState::Playing && last_tick.elapsed() >= period {
            app.update(Action::Tick);
            last_tick = Instant::now();
        }
    }
}
