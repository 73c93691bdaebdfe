//! `workcell render`: one frame of the simulator as text.

use crate::cli::CliError;
use crate::draw::projection::{Camera, ViewPreset};
use crate::input::scenario::Scenario;
use crate::tui::app::{Found, MainView, MarkerKind};
use crate::tui::text_render::{buffer_to_ansi, buffer_to_text, render_buffer};
use crate::tui::{App, SearchKind};

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Global sample.
    pub sample: usize,
    /// Delay to apply to the delayed robot, if any.
    pub delay: Option<usize>,
    /// Columns × rows.
    pub size: (u16, u16),
    /// Camera preset.
    pub view: Option<ViewPreset>,
    /// Canvas marker.
    pub marker: MarkerKind,
    /// Plain wireframe.
    pub wireframe: bool,
    /// Outline every volume.
    pub volumes: bool,
    /// Show the help overlay.
    pub help_overlay: bool,
    /// The main area's view.
    pub show: MainView,
    /// ANSI colours.
    pub ansi: bool,
    /// The colour depth (and, without colour, the glyphs that carry the meaning).
    pub color: crate::tui::ColorMode,
}

/// Builds the app state a render shows.
#[must_use]
pub fn app_for(scenario: Scenario, o: &RenderOptions) -> App {
    let mut app = App::new(scenario);
    app.marker = o.marker;
    app.hidden_lines = !o.wireframe;
    app.show_volumes = o.volumes;
    app.show_help = o.help_overlay;
    app.colors = o.color;
    app.size = o.size;
    if let Some(view) = o.view {
        app.camera = Camera {
            zoom: 1.0,
            ..Camera::preset(view)
        };
    }
    if let Some(d) = o.delay {
        app.found = Some(Found {
            kind: SearchKind::Given,
            delay: Some(d),
            checks: 0,
        });
        app.delay_applied = true;
        app.shown_plan = crate::tui::app::PlanKind::StartDelay;
        app.plan_chosen = true;
    }
    app.sample = o.sample.min(app.horizon());
    match o.show {
        MainView::Scene => {}
        MainView::Sweep => app.update(crate::tui::Action::ToggleSweepView),
        MainView::Map => app.update(crate::tui::Action::ToggleMapView),
    }
    app
}

/// The frame as text.
///
/// # Errors
/// A size below the app's smallest, a sample past the plan's last, or a scenario the
/// analysis refuses.
pub fn render(scenario: Scenario, o: &RenderOptions) -> Result<String, CliError> {
    let (min_w, min_h) = crate::tui::ui::MIN_SIZE;
    if o.size.0 < min_w || o.size.1 < min_h {
        return Err(CliError::Flag(format!(
            "--size {}x{}: the app needs at least {min_w}x{min_h}",
            o.size.0, o.size.1
        )));
    }
    let name = scenario.name.clone();
    let app = app_for(scenario, o);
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
    let buf = render_buffer(&app, o.size.0, o.size.1);
    Ok(if o.ansi {
        buffer_to_ansi(&buf)
    } else {
        buffer_to_text(&buf)
    })
}
