//! `workcell render`: one frame of the simulator as text.

use crate::cli::CliError;
use crate::input::scenario::Scenario;
pub use crate::tui::still::{RenderOptions, app_for};
use crate::tui::view::text_render::{buffer_to_ansi, buffer_to_text, render_frame};

/// The frame as text.
///
/// # Errors
/// A size below the app's smallest, a sample past the plan's last, or a scenario the
/// analysis refuses.
pub fn render(scenario: Scenario, o: &RenderOptions) -> Result<String, CliError> {
    let (min_w, min_h) = crate::tui::layout::screen::MIN_SIZE;
    if o.size.0 < min_w || o.size.1 < min_h {
        return Err(CliError::Flag(format!(
            "--size {}x{}: the app needs at least {min_w}x{min_h}",
            o.size.0, o.size.1
        )));
    }
    let name = scenario.name.clone();
    let mut app = app_for(scenario, o);
    if let Some(a) = app.analysis()
        && let Some(r) = &a.refusal
    {
        return Err(CliError::Refused(format!(
            "{name}: {}",
            crate::report::text::refusal(a.scenario(), r)
        )));
    }
    let last = app.horizon();
    if o.sample > last {
        return Err(CliError::Flag(format!(
            "--sample {}: the plan's last global sample is {last}",
            o.sample
        )));
    }
    let buf = render_frame(&mut app, o.size.0, o.size.1);
    Ok(if o.ansi {
        buffer_to_ansi(&buf)
    } else {
        buffer_to_text(&buf)
    })
}
