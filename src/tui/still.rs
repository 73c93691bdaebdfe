//! One frame of the app set up from options: what `workcell render` and the snapshot tests
//! draw. The only way outside the app to put it in a given state besides its actions.

use crate::draw::projection::{Camera, ViewPreset};
use crate::input::scenario::Scenario;
use crate::tui::action::Action;
use crate::tui::state::{App, Found, MainView, MarkerKind, PlanKind};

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
    pub color: crate::tui::palette::ColorMode,
}

/// Builds the app state a render shows.
#[must_use]
pub fn app_for(scenario: Scenario, o: &RenderOptions) -> App {
    let mut app = App::new(scenario);
    app.marker = o.marker;
    app.hidden_lines = !o.wireframe;
    app.show_volumes = o.volumes;
    if o.help_overlay {
        app.update(Action::ToggleHelp);
    }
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
            source: crate::tui::state::DelaySource::Given,
            delay: Some(d),
            checks: 0,
        });
        app.delay_applied = true;
        app.shown_plan = PlanKind::StartDelay;
        app.plan_chosen = true;
    }
    app.sample = o.sample.min(app.horizon());
    match o.show {
        MainView::Scene => {}
        MainView::Sweep => app.update(Action::ToggleSweepView),
        MainView::Map => app.update(Action::ToggleMapView),
    }
    // The fields above were set directly: make the frame's results for them.
    app.prepare();
    app
}
