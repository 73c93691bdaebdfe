//! The app's model and its one `update`.

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use crate::draw::projection::{Camera, HiddenLineRenderer, ProjectionKind};
use crate::draw::scene::{CellBounds, cell_bounds};
use crate::edit::{Editor, FieldId};
use crate::input::scenario::Scenario;
use crate::plan::analysis::Analysis;
use crate::plan::search::SearchKind;
use crate::tui::jobs::Job;
use crate::tui::palette::ColorMode;

pub mod map_grid;
pub mod overlay;
mod plan_queries;
pub mod results;

pub use crate::tui::pane_id::{Drag, LOG_LIMIT, PaneId};
pub use overlay::{HelpOverlay, Overlay};
pub use results::{Results, ViewFitKey};

/// Playback speeds, samples per second. Above the frame rate the event loop advances several
/// samples per frame.
pub const SPEEDS: &[u32] = &[1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];

/// How long the event loop waits for a new analysis before drawing the "working…" state: an
/// analysis that finishes within a frame is shown at once, without a flash of "planning…".
pub const SETTLE: Duration = Duration::from_millis(12);

/// Where an app's long work runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Runner {
    /// On the calling thread, before `update` returns (tests, `workcell render`).
    Inline,
    /// Off the UI thread, as [`Job`]s polled by the event loop (the interactive app).
    Background,
}

/// Whether the animation runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlayState {
    /// Advancing one sample per tick.
    Playing,
    /// Holding the current sample.
    Paused,
}

/// The canvas marker, for fonts with or without braille.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// 2×4 braille dots per cell.
    Braille,
    /// 1×2 half blocks per cell.
    HalfBlock,
    /// One dot per cell.
    Dot,
}

impl MarkerKind {
    /// Dots per cell, across and down.
    #[must_use]
    pub fn dots_per_cell(self) -> (u16, u16) {
        match self {
            Self::Braille => (2, 4),
            Self::HalfBlock => (1, 2),
            Self::Dot => (1, 1),
        }
    }
}

/// Where the start delay shown came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DelaySource {
    /// A search the analysis or a key ran.
    Search(SearchKind),
    /// A delay given on the command line (`render --delay`).
    Given,
    /// A delay chosen by clicking the collision map.
    MapClick,
}

impl DelaySource {
    /// Name for display.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Search(kind) => kind.name(),
            Self::Given => "--delay",
            Self::MapClick => "map click",
        }
    }
}

/// The start delay shown, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// Which search, or the command line, or a click on the map.
    pub source: DelaySource,
    /// Its delay, or None when it found none.
    pub delay: Option<usize>,
    /// Its check count (for exact: delays checked; 0 for a given or clicked delay).
    pub checks: usize,
}

/// An analysis with the box the view is fitted to.
#[derive(Debug, Clone)]
pub struct Planned {
    /// Everything the scenario's check produced.
    pub analysis: Arc<Analysis>,
    /// The robots' box over their motion: the view's target, and the floor grid's extent.
    pub bounds: CellBounds,
    /// Points around the robots over their motion, which the view fits at zoom 1.
    pub fit_points: Arc<Vec<nalgebra::Point3<f64>>>,
}

impl Planned {
    /// Analyses a scenario.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        Self::of(Analysis::new(scenario))
    }

    /// The planned state of a finished analysis.
    #[must_use]
    pub fn of(analysis: Analysis) -> Self {
        let bounds = cell_bounds(analysis.scenario(), analysis.tracks());
        let fit_points = Arc::new(crate::draw::scene::fit_points(
            analysis.scenario(),
            analysis.tracks(),
        ));
        Self {
            analysis: Arc::new(analysis),
            bounds,
            fit_points,
        }
    }
}

/// The camera a new app starts with: the default 3/4 view at zoom 1 (the robots over their
/// whole motion fill the view).
#[must_use]
pub fn start_camera() -> Camera {
    Camera {
        zoom: 1.0,
        ..Camera::default()
    }
}

/// Which plan the keys show and apply: the start delay (the paper's) or holds at via points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanKind {
    /// The found start delay (or the N-robot schedule's delays).
    StartDelay,
    /// The holds at via points of two robots ([`crate::plan::search::holds::HoldsPlan`]).
    Holds,
}

impl PlanKind {
    /// Name for display.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::StartDelay => "start delay",
            Self::Holds => "holds",
        }
    }
}

/// What the main area shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MainView {
    /// The 3-D view of the cell.
    Scene,
    /// Delay against base distance.
    Sweep,
    /// The collision map of the delayed robot against its partner.
    Map,
}

/// Base distances the sweep chart covers, mm: the paper's Fig. 4.3 range.
pub const SWEEP_RANGE_MM: (f64, f64, f64) = (1000.0, 2200.0, 100.0);

/// What the user is doing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mode {
    /// Watching the simulation.
    View,
    /// The edit form is open.
    Edit,
    /// Typing text.
    Typing {
        /// What the text is for.
        purpose: Typing,
        /// The text so far, with its cursor; it opens with the old value selected.
        line: crate::tui::line_edit::LineEdit,
    },
    /// Waiting for an answer.
    Question(Question),
}

/// What typed text is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Typing {
    /// A new value for a field.
    Field(FieldId),
    /// A path to save to.
    SavePath,
}

/// A question the app is waiting on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Question {
    /// Overwrite a file that changed on disk (own file) or already exists (save as).
    Overwrite {
        /// None for the scenario's own file.
        path: Option<PathBuf>,
        /// Why it asks.
        reason: String,
    },
    /// Quit with unsaved changes?
    QuitUnsaved,
    /// Discard unsaved changes for a new scenario?
    NewUnsaved,
}

/// The app's whole state. Its fields are private outside the app: the front ends and the
/// tests read it through queries and change it through [`App::update`].
///
/// ```compile_fail
/// let scenario = workcell::input::scenario::builtin::default_scenario().unwrap();
/// let mut app = workcell::tui::App::new(scenario);
/// app.sample = 3; // private: use `app.update(Action::Seek(3))`
/// ```
#[derive(Debug)]
pub struct App {
    /// The scenario being simulated (the editor's, when there is one).
    pub(in crate::tui) scenario: Scenario,
    /// The editable document, when the scenario came from text.
    pub(in crate::tui) editor: Option<Editor>,
    /// What the user is doing.
    pub(in crate::tui) mode: Mode,
    /// Where typing and questions return to: the edit form or the view.
    pub(in crate::tui) form_open: bool,
    /// The selected form field.
    pub(in crate::tui) selected: usize,
    /// What the main area shows.
    pub(in crate::tui) main_view: MainView,
    /// The sweep for the chart, computed when the chart is shown (None until then).
    pub(in crate::tui) sweep: Option<Result<Vec<crate::plan::sweep::SweepRow>, String>>,
    /// Quit once the pending save succeeds.
    pub(in crate::tui) quit_after_save: bool,
    /// The current analysis; None while one is computed in the background.
    pub(in crate::tui) planned: Option<Planned>,
    /// Where long work runs.
    pub(in crate::tui) runner: Runner,
    /// An analysis being computed off the UI thread.
    pub(in crate::tui) pending: Option<Job<Planned>>,
    /// The last analysis installed, kept while a new one runs so that its tracks can be reused.
    pub(in crate::tui) last_analysis: Option<Arc<Analysis>>,
    /// A sweep chart being computed off the UI thread.
    pub(in crate::tui) pending_sweep:
        Option<Job<Result<Vec<crate::plan::sweep::SweepRow>, String>>>,
    /// The global sample shown.
    pub(in crate::tui) sample: usize,
    /// Whether the shown plan (the found delay, Fig. 4.2, or the holds) is applied, or the
    /// plan as programmed (Fig. 4.1).
    pub(in crate::tui) delay_applied: bool,
    /// Which plan is shown and applied: the start delay or the holds. Until the user picks one
    /// (`H`, a search key, a map click), each new analysis shows the best: the holds when they
    /// fix what no start delay does or finish sooner, else the start delay.
    pub(in crate::tui) shown_plan: PlanKind,
    /// Whether the user picked the plan shown (then a new analysis keeps it).
    pub(in crate::tui) plan_chosen: bool,
    /// The last search's result.
    pub(in crate::tui) found: Option<Found>,
    /// Playing or paused.
    pub(in crate::tui) play: PlayState,
    /// Index into [`SPEEDS`].
    pub(in crate::tui) speed_index: usize,
    /// Start over at the end.
    pub(in crate::tui) looping: bool,
    /// The camera.
    pub(in crate::tui) camera: Camera,
    /// Hidden-line removal.
    pub(in crate::tui) hidden_lines: bool,
    /// Outline all collision volumes.
    pub(in crate::tui) show_volumes: bool,
    /// Canvas marker.
    pub(in crate::tui) marker: MarkerKind,
    /// A one-line message for the status bar.
    pub(in crate::tui) message: Option<String>,
    /// Set when the user quits.
    pub(in crate::tui) should_quit: bool,
    /// Buffers for hidden-line removal, reused between frames (not state: output never depends on them).
    pub(in crate::tui) renderer: RefCell<HiddenLineRenderer>,
    /// Whether the message was set by the latest action (a stale one may give way to others
    /// in a narrow status line; the log keeps every message).
    pub(in crate::tui) message_fresh: bool,
    /// Every message shown, oldest first (at most [`LOG_LIMIT`]).
    pub(in crate::tui) log: Vec<String>,
    /// The side pane keys scroll, if any.
    pub(in crate::tui) focus: Option<PaneId>,
    /// The pane the compact layout shows under the summary.
    pub(in crate::tui) tab_pane: PaneId,
    /// Each side pane's first row shown.
    pub(in crate::tui) pane_scroll: [usize; PaneId::COUNT],
    /// Draw the as-programmed poses faintly behind the delayed ones.
    pub(in crate::tui) ghost: bool,
    /// The robot pair the collision map shows (A, B), when the user chose one.
    pub(in crate::tui) map_pair: Option<(usize, usize)>,
    /// The robot whose joint angles the compact layout shows (None: the delayed robot).
    pub(in crate::tui) selected_robot: Option<usize>,
    /// The colour depth drawn in.
    pub(in crate::tui) colors: ColorMode,
    /// The terminal's size, columns × rows (for the mouse and scrolling).
    pub(in crate::tui) size: (u16, u16),
    /// Set by Ctrl-Z; the event loop suspends and clears it.
    pub(in crate::tui) suspend_requested: bool,
    /// Where a left-button drag last was.
    pub(in crate::tui) drag: Option<Drag>,
    /// The results the views read beside the analysis (timeline, certification, map grid,
    /// view fit), made before a frame is drawn.
    pub(in crate::tui) results: Results,
    /// The help or the message log, when one is open.
    pub(in crate::tui) overlay: Option<Overlay>,
}

impl App {
    /// A new app on `scenario`, analysed at once on this thread.
    #[must_use]
    pub fn new(scenario: Scenario) -> Self {
        Self::new_on(scenario, Runner::Inline)
    }

    /// A new app on `scenario` whose long work runs as `runner` says (analysed at once, or
    /// with the first analysis started in the background).
    #[must_use]
    pub fn new_on(scenario: Scenario, runner: Runner) -> Self {
        let mut app = Self {
            scenario,
            editor: None,
            mode: Mode::View,
            form_open: false,
            selected: 0,
            main_view: MainView::Scene,
            sweep: None,
            quit_after_save: false,
            planned: None,
            runner,
            pending: None,
            last_analysis: None,
            pending_sweep: None,
            sample: 0,
            delay_applied: false,
            shown_plan: PlanKind::StartDelay,
            plan_chosen: false,
            found: None,
            play: PlayState::Paused,
            speed_index: 3,
            looping: true,
            camera: start_camera(),
            hidden_lines: true,
            show_volumes: false,
            marker: MarkerKind::Braille,
            message: None,
            should_quit: false,
            renderer: RefCell::new(HiddenLineRenderer::new()),
            message_fresh: false,
            log: Vec::new(),
            focus: None,
            tab_pane: PaneId::Search,
            pane_scroll: [0; PaneId::COUNT],
            ghost: false,
            map_pair: None,
            selected_robot: None,
            colors: ColorMode::TrueColor,
            size: (120, 40),
            suspend_requested: false,
            drag: None,
            results: Results::default(),
            overlay: None,
        };
        app.replan();
        app.prepare();
        app
    }

    /// An app on an editable scenario.
    #[must_use]
    pub fn with_editor(editor: Editor) -> Self {
        Self::with_editor_on(editor, Runner::Inline)
    }

    /// An app on an editable scenario whose long work runs as `runner` says.
    #[must_use]
    pub fn with_editor_on(editor: Editor, runner: Runner) -> Self {
        let mut app = Self::new_on(editor.scenario().clone(), runner);
        app.editor = Some(editor);
        app
    }

    /// Whether there are unsaved changes.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.editor.as_ref().is_some_and(Editor::dirty)
    }

    /// Which keys apply now.
    #[must_use]
    pub fn key_context(&self) -> crate::tui::keymap::KeyContext {
        use crate::tui::keymap::KeyContext;
        match &self.overlay {
            Some(Overlay::Help(h)) if h.typing => return KeyContext::HelpSearch,
            Some(Overlay::Help(_)) => return KeyContext::Help,
            Some(Overlay::Log { .. }) => return KeyContext::Log,
            None => {}
        }
        match self.mode {
            Mode::View if self.focus.is_some() && !self.form_open => KeyContext::Pane,
            Mode::View => KeyContext::View,
            Mode::Edit => KeyContext::Edit,
            Mode::Typing { .. } => KeyContext::Typing,
            Mode::Question(_) => KeyContext::Question,
        }
    }

    /// Whether an analysis is being computed.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }

    /// How far the running analysis is, in whole percent, while one runs.
    #[must_use]
    pub fn working_percent(&self) -> Option<u32> {
        self.pending.as_ref().map(Job::percent)
    }

    /// What a pane shows while the analysis runs: "working… n %".
    #[must_use]
    pub fn working_text(&self) -> String {
        match self.working_percent() {
            Some(p) => format!("working… {p} %"),
            None => "working…".to_string(),
        }
    }

    /// How far the running sweep chart is, in whole percent, while one runs.
    #[must_use]
    pub fn sweep_percent(&self) -> Option<u32> {
        self.pending_sweep.as_ref().map(Job::percent)
    }

    /// A global or own sample as shown: `27`, or `27 (0.54 s)` when the scenario has a
    /// sampling period.
    #[must_use]
    pub fn sample_text(&self, k: usize) -> String {
        match self.scenario.period_s {
            Some(p) => format!(
                "{k} ({} s)",
                crate::kernel::format::format_number(
                    (crate::input::motion::to_f64(k) * p * 1e6).round() / 1e6
                )
            ),
            None => k.to_string(),
        }
    }

    /// Playback speed, samples per second.
    #[must_use]
    pub fn speed(&self) -> u32 {
        SPEEDS.get(self.speed_index).copied().unwrap_or(10)
    }

    /// The selected field's id.
    #[must_use]
    pub fn selected_field(&self) -> Option<FieldId> {
        self.editor
            .as_ref()
            .and_then(|e| e.fields().get(self.selected).map(|f| f.id))
    }

    /// The camera as the 3-D view draws it in `vp`: fitted to the robots over their motion
    /// ([`crate::draw::scene::view_fit`], made by [`App::prepare`] and kept while only the
    /// zoom, the pan or the projection change), the user's zoom and pan on top. None until the
    /// fit for this direction and viewport has been made.
    #[must_use]
    pub fn drawn_camera(
        &self,
        planned: &Planned,
        vp: &crate::draw::projection::Viewport,
    ) -> Option<Camera> {
        let key = self.view_fit_key(vp);
        let (_, fit) = self.results.view_fit.as_ref().filter(|(k, _)| *k == key)?;
        Some(crate::draw::scene::apply_fit(
            &self.camera,
            vp,
            &planned.bounds,
            *fit,
        ))
    }

    /// What the view fit for `vp` depends on now.
    #[must_use]
    pub fn view_fit_key(&self, vp: &crate::draw::projection::Viewport) -> ViewFitKey {
        ViewFitKey {
            azimuth_deg: self.camera.azimuth_deg,
            elevation_deg: self.camera.elevation_deg,
            width_dots: vp.width_dots,
            height_dots: vp.height_dots,
            dot_aspect: vp.dot_aspect,
        }
    }

    /// Whether the camera is in perspective.
    #[must_use]
    pub fn perspective(&self) -> bool {
        self.camera.kind == ProjectionKind::Perspective
    }

    /// How far the map's grid is, in percent, while it is computed.
    #[must_use]
    pub fn map_percent(&self) -> Option<u32> {
        self.results.pending_map.as_ref().map(|(_, j)| j.percent())
    }

    /// The collision map's grid for `key`, when it has been made.
    #[must_use]
    pub fn map_grid(
        &self,
        key: &crate::tui::state::map_grid::GridKey,
    ) -> Option<&crate::tui::state::map_grid::MapGrid> {
        self.results.map_grid.as_deref().filter(|g| g.key == *key)
    }

    /// The help overlay, when it is open.
    #[must_use]
    pub fn help(&self) -> Option<&HelpOverlay> {
        match &self.overlay {
            Some(Overlay::Help(h)) => Some(h),
            _ => None,
        }
    }

    /// Whether the message log is open.
    #[must_use]
    pub fn log_open(&self) -> bool {
        matches!(self.overlay, Some(Overlay::Log { .. }))
    }

    /// The log's first row shown; None follows the newest message.
    #[must_use]
    pub fn log_scroll(&self) -> Option<usize> {
        match self.overlay {
            Some(Overlay::Log { scroll }) => scroll,
            _ => None,
        }
    }
}

/// Read access for the front ends and the tests: the state changes only through
/// [`App::update`] (and the two display settings below).
impl App {
    /// The scenario being simulated (the editor's, when there is one).
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The editable document, when the scenario came from text.
    #[must_use]
    pub fn editor(&self) -> Option<&Editor> {
        self.editor.as_ref()
    }

    /// What the user is doing.
    #[must_use]
    pub fn mode(&self) -> &Mode {
        &self.mode
    }

    /// Whether the edit form is open (typing and questions return to it).
    #[must_use]
    pub fn form_open(&self) -> bool {
        self.form_open
    }

    /// The selected form field's index.
    #[must_use]
    pub fn selected(&self) -> usize {
        self.selected
    }

    /// What the main area shows.
    #[must_use]
    pub fn main_view(&self) -> MainView {
        self.main_view
    }

    /// The current analysis with the view's box; None while one is computed.
    #[must_use]
    pub fn planned(&self) -> Option<&Planned> {
        self.planned.as_ref()
    }

    /// The global sample shown.
    #[must_use]
    pub fn sample(&self) -> usize {
        self.sample
    }

    /// Whether the plan shown is applied (else the plan as programmed).
    #[must_use]
    pub fn delay_applied(&self) -> bool {
        self.delay_applied
    }

    /// Which plan is shown and applied: the start delay or the holds.
    #[must_use]
    pub fn shown_plan(&self) -> PlanKind {
        self.shown_plan
    }

    /// The last search's result.
    #[must_use]
    pub fn found(&self) -> Option<Found> {
        self.found
    }

    /// Playing or paused.
    #[must_use]
    pub fn play(&self) -> PlayState {
        self.play
    }

    /// Index into [`SPEEDS`].
    #[must_use]
    pub fn speed_index(&self) -> usize {
        self.speed_index
    }

    /// Whether playback starts over at the end.
    #[must_use]
    pub fn looping(&self) -> bool {
        self.looping
    }

    /// The camera (before the view's fit).
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Whether hidden lines are removed.
    #[must_use]
    pub fn hidden_lines(&self) -> bool {
        self.hidden_lines
    }

    /// Whether every collision volume is outlined.
    #[must_use]
    pub fn show_volumes(&self) -> bool {
        self.show_volumes
    }

    /// The canvas marker.
    #[must_use]
    pub fn marker(&self) -> MarkerKind {
        self.marker
    }

    /// The status line's message.
    #[must_use]
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }

    /// Whether the user has quit.
    #[must_use]
    pub fn should_quit(&self) -> bool {
        self.should_quit
    }

    /// Every message shown, oldest first.
    #[must_use]
    pub fn log(&self) -> &[String] {
        &self.log
    }

    /// The side pane the keys scroll, if any.
    #[must_use]
    pub fn focus(&self) -> Option<PaneId> {
        self.focus
    }

    /// Each side pane's first row shown.
    #[must_use]
    pub fn pane_scroll(&self) -> &[usize; PaneId::COUNT] {
        &self.pane_scroll
    }

    /// Whether the as-programmed poses are drawn faintly behind.
    #[must_use]
    pub fn ghost(&self) -> bool {
        self.ghost
    }

    /// The robot pair the collision map shows, when the user chose one.
    #[must_use]
    pub fn map_pair(&self) -> Option<(usize, usize)> {
        self.map_pair
    }

    /// The colour depth drawn in.
    #[must_use]
    pub fn colors(&self) -> ColorMode {
        self.colors
    }

    /// The terminal's size, columns × rows.
    #[must_use]
    pub fn size(&self) -> (u16, u16) {
        self.size
    }

    /// Whether Ctrl-Z asked the event loop to suspend.
    #[must_use]
    pub fn suspend_requested(&self) -> bool {
        self.suspend_requested
    }

    /// Sets the colour depth (from `--color` and the environment).
    pub fn set_colors(&mut self, colors: ColorMode) {
        self.colors = colors;
    }

    /// Sets the canvas marker (from `--marker`).
    pub fn set_marker(&mut self, marker: MarkerKind) {
        self.marker = marker;
        self.prepare();
    }
}
