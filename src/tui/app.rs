//! The app's model and its one `update`.

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use crate::collision::delays::Delays;
use crate::draw::projection::{Camera, HiddenLineRenderer, ProjectionKind};
use crate::draw::scene::{CellBounds, cell_bounds};
use crate::edit::{EditError, Editor, FieldId, SaveError};
use crate::input::scenario::{DelayedRobot, Scenario};
use crate::plan::analysis::Analysis;
use crate::plan::certify::Certification;
use crate::plan::retimed::Retiming;
use crate::plan::search::holds::{Hold, HoldsPlan};
use crate::plan::search::priority_holds::HoldsSchedule;
use crate::tui::action::{Action, SearchKind};
use crate::tui::jobs::{Job, Poll};
use crate::tui::palette::ColorMode;

mod nav;

pub use nav::{LOG_LIMIT, PaneId};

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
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

/// The result of the last search the user ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// Which search.
    pub kind: SearchKind,
    /// Its delay, or None when it found none.
    pub delay: Option<usize>,
    /// Its check count (for exact: delays checked).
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
    /// The view's fit for the last direction and viewport drawn (orbiting computes it again;
    /// zooming and panning do not).
    pub view_fit: RefCell<Option<(ViewFitKey, Option<crate::draw::scene::ViewFit>)>>,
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
            view_fit: RefCell::new(None),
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

/// What a [`crate::draw::scene::ViewFit`] depends on beside the analysis: the viewing direction and
/// the viewport.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFitKey {
    azimuth_deg: f64,
    elevation_deg: f64,
    width_dots: f64,
    height_dots: f64,
    dot_aspect: f64,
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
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

/// The app's whole state.
#[derive(Debug)]
pub struct App {
    /// The scenario being simulated (the editor's, when there is one).
    pub scenario: Scenario,
    /// The editable document, when the scenario came from text.
    pub editor: Option<Editor>,
    /// What the user is doing.
    pub mode: Mode,
    /// Where typing and questions return to: the edit form or the view.
    pub form_open: bool,
    /// The selected form field.
    pub selected: usize,
    /// What the main area shows.
    pub main_view: MainView,
    /// The sweep for the chart, computed when the chart is shown (None until then).
    pub sweep: Option<Result<Vec<crate::plan::sweep::SweepRow>, String>>,
    /// Quit once the pending save succeeds.
    pub quit_after_save: bool,
    /// The current analysis; None while one is computed in the background.
    pub planned: Option<Planned>,
    /// Where long work runs.
    pub runner: Runner,
    /// An analysis being computed off the UI thread.
    pending: Option<Job<Planned>>,
    /// The last analysis installed, kept while a new one runs so that its tracks can be reused.
    last_analysis: Option<Arc<Analysis>>,
    /// A sweep chart being computed off the UI thread.
    pending_sweep: Option<Job<Result<Vec<crate::plan::sweep::SweepRow>, String>>>,
    /// The global sample shown.
    pub sample: usize,
    /// Whether the shown plan (the found delay, Fig. 4.2, or the holds) is applied, or the
    /// plan as programmed (Fig. 4.1).
    pub delay_applied: bool,
    /// Which plan is shown and applied: the start delay or the holds. Until the user picks one
    /// (`H`, a search key, a map click), each new analysis shows the best: the holds when they
    /// fix what no start delay does or finish sooner, else the start delay.
    pub shown_plan: PlanKind,
    /// Whether the user picked the plan shown (then a new analysis keeps it).
    pub plan_chosen: bool,
    /// The last search's result.
    pub found: Option<Found>,
    /// Playing or paused.
    pub play: PlayState,
    /// Index into [`SPEEDS`].
    pub speed_index: usize,
    /// Start over at the end.
    pub looping: bool,
    /// The camera.
    pub camera: Camera,
    /// Hidden-line removal.
    pub hidden_lines: bool,
    /// Outline all collision volumes.
    pub show_volumes: bool,
    /// Canvas marker.
    pub marker: MarkerKind,
    /// Help overlay shown.
    pub show_help: bool,
    /// A one-line message for the status bar.
    pub message: Option<String>,
    /// Set when the user quits.
    pub should_quit: bool,
    /// Buffers for hidden-line removal, reused between frames (not state: output never depends on them).
    pub(crate) renderer: RefCell<HiddenLineRenderer>,
    /// The last certification computed for delays the analysis had not stored, and those
    /// delays (only `render --delay` gives such delays).
    certification_cache: RefCell<Option<(Delays, Certification)>>,
    /// The clearance timeline of the holds plan, computed once per analysis.
    holds_timeline: RefCell<Option<Arc<Vec<f64>>>>,
    /// Whether the message was set by the latest action (a stale one may give way to others
    /// in a narrow status line; the log keeps every message).
    pub message_fresh: bool,
    /// Every message shown, oldest first (at most [`LOG_LIMIT`]).
    pub log: Vec<String>,
    /// The message log shown.
    pub show_log: bool,
    /// The log's first row shown; None follows the newest message.
    pub log_scroll: Option<usize>,
    /// The help's first row shown.
    pub help_scroll: usize,
    /// The help's search text.
    pub help_query: String,
    /// Typing the help's search.
    pub help_typing: bool,
    /// The side pane keys scroll, if any.
    pub focus: Option<PaneId>,
    /// The pane the compact layout shows under the summary.
    pub tab_pane: PaneId,
    /// Each side pane's first row shown.
    pub pane_scroll: [usize; PaneId::COUNT],
    /// Draw the as-programmed poses faintly behind the delayed ones.
    pub ghost: bool,
    /// The robot pair the collision map shows (A, B), when the user chose one.
    pub map_pair: Option<(usize, usize)>,
    /// The robot whose joint angles the compact layout shows (None: the delayed robot).
    pub selected_robot: Option<usize>,
    /// The colour depth drawn in.
    pub colors: ColorMode,
    /// The terminal's size, columns × rows (for the mouse and scrolling).
    pub size: (u16, u16),
    /// Set by Ctrl-Z; the event loop suspends and clears it.
    pub suspend_requested: bool,
    /// Where a left-button drag last was.
    pub(crate) drag: Option<nav::Drag>,
    /// The collision map's clearance grid for the last pair and size drawn.
    pub(crate) map_grid: RefCell<Option<Arc<crate::tui::map_view::MapGrid>>>,
    /// A collision map grid being computed off the UI thread.
    pub(crate) pending_map: Option<(
        crate::tui::map_view::GridKey,
        Job<crate::tui::map_view::MapGrid>,
    )>,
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
            show_help: false,
            message: None,
            should_quit: false,
            renderer: RefCell::new(HiddenLineRenderer::new()),
            certification_cache: RefCell::new(None),
            holds_timeline: RefCell::new(None),
            message_fresh: false,
            log: Vec::new(),
            show_log: false,
            log_scroll: None,
            help_scroll: 0,
            help_query: String::new(),
            help_typing: false,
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
            map_grid: RefCell::new(None),
            pending_map: None,
        };
        app.replan();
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
        if self.show_help {
            return if self.help_typing {
                KeyContext::HelpSearch
            } else {
                KeyContext::Help
            };
        }
        if self.show_log {
            return KeyContext::Log;
        }
        match self.mode {
            Mode::View if self.focus.is_some() && !self.form_open => KeyContext::Pane,
            Mode::View => KeyContext::View,
            Mode::Edit => KeyContext::Edit,
            Mode::Typing { .. } => KeyContext::Typing,
            Mode::Question(_) => KeyContext::Question,
        }
    }

    /// The mode typing and questions return to.
    fn base_mode(&self) -> Mode {
        if self.form_open {
            Mode::Edit
        } else {
            Mode::View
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

    /// The current analysis, when one is ready.
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis> {
        self.planned.as_ref().map(|p| p.analysis.as_ref())
    }

    /// The delayed robot (0-based): the analysis's, or the scenario's while it plans.
    #[must_use]
    pub fn delayed_robot(&self) -> usize {
        self.analysis().map_or_else(
            || {
                self.scenario
                    .delayed_robot
                    .fixed()
                    .unwrap_or(self.scenario.robots.len().saturating_sub(1))
            },
            Analysis::delayed_robot,
        )
    }

    /// The best prioritized schedule's delays, for three or more robots, when there is one.
    #[must_use]
    pub fn schedule_delays(&self) -> Option<Delays> {
        self.analysis().and_then(Analysis::schedule_delays)
    }

    /// The certification of the delays in use now: the analysis's stored one, or (for delays
    /// it did not propose) computed once and cached.
    #[must_use]
    pub fn certification(&self) -> Option<Certification> {
        if self.holds_applied() {
            // The certifier bounds start delays only; the holds are checked at samples.
            return None;
        }
        let analysis = self.analysis()?;
        let delays = self.delays();
        if let Some(c) = analysis.stored_certification(&delays) {
            return Some(c.clone());
        }
        let mut cache = self.certification_cache.borrow_mut();
        if let Some((d, c)) = cache.as_ref()
            && *d == delays
        {
            return Some(c.clone());
        }
        let c = analysis.certification_of(&delays);
        *cache = Some((delays, c.clone()));
        Some(c)
    }

    /// The per-robot delays in use now.
    #[must_use]
    pub fn delays(&self) -> Delays {
        if !self.delay_applied || self.holds_applied() {
            return Delays::none(self.scenario.robots.len());
        }
        self.start_delays()
    }

    /// The start delays `t` applies when the start delay is the plan shown: the schedule's,
    /// or the found delay of the delayed robot (none when nothing was found).
    #[must_use]
    pub fn start_delays(&self) -> Delays {
        let n = self.scenario.robots.len();
        if let Some(delays) = self.schedule_delays() {
            return delays;
        }
        match self.found {
            Some(Found { delay: Some(d), .. }) => Delays::only(n, self.delayed_robot(), d),
            _ => Delays::none(n),
        }
    }

    /// The delay in use now.
    #[must_use]
    pub fn delay_in_use(&self) -> usize {
        self.delays().of(self.delayed_robot())
    }

    /// The last global sample.
    #[must_use]
    pub fn horizon(&self) -> usize {
        self.analysis().map_or_else(
            || self.scenario.longest_motion(),
            |a| self.retiming().horizon(&Retiming::durations(a.tracks())),
        )
    }

    /// The analysis's holds plan (two robots), when it made one.
    #[must_use]
    pub fn holds_plan(&self) -> Option<&HoldsPlan> {
        self.analysis().and_then(|a| a.holds.as_ref())
    }

    /// The analysis's prioritized schedule with holds (three or more robots), when it made one.
    #[must_use]
    pub fn holds_schedule(&self) -> Option<&HoldsSchedule> {
        self.analysis().and_then(|a| a.holds_schedule.as_ref())
    }

    /// The holds of the plan with holds (two robots, or the schedule of three or more).
    #[must_use]
    pub fn holds_list(&self) -> &[Hold] {
        if let Some(h) = self.holds_plan() {
            return &h.holds;
        }
        self.holds_schedule()
            .and_then(|h| h.best.as_ref())
            .map_or(&[], |b| b.holds.as_slice())
    }

    /// The makespan with holds, when holds work.
    #[must_use]
    pub fn holds_makespan(&self) -> Option<usize> {
        self.holds_plan().map_or_else(
            || self.holds_schedule().and_then(HoldsSchedule::makespan),
            HoldsPlan::makespan,
        )
    }

    /// The makespan of the best start delay (two robots) or start-delay schedule beside it.
    #[must_use]
    pub fn holds_start_makespan(&self) -> Option<usize> {
        match self.holds_plan() {
            Some(h) => h.start_delay.map(|(_, _, m)| m),
            None => self
                .analysis()
                .and_then(|a| a.schedule.as_ref())
                .and_then(|x| x.best.as_ref())
                .and_then(|b| b.makespan),
        }
    }

    /// The plan with holds as own samples per robot, when there is one that works.
    #[must_use]
    pub fn holds_retiming(&self) -> Option<Retiming> {
        let robots = self.scenario.robots.len();
        if let Some(h) = self.holds_plan() {
            return Retiming::holds(h, robots);
        }
        let h = self.holds_schedule()?;
        let own: Option<Vec<Vec<usize>>> = (0..robots).map(|r| h.own_samples(r)).collect();
        own.filter(|o| !o.is_empty()).map(Retiming::Samples)
    }

    /// Whether the holds plan is the one applied now.
    #[must_use]
    pub fn holds_applied(&self) -> bool {
        self.delay_applied && self.shown_plan == PlanKind::Holds && self.holds_retiming().is_some()
    }

    /// Whether the holds at via points are the best answer: the plan as programmed collides,
    /// the holds work, and no start delay (nor, for three or more robots, start-delay
    /// schedule) works or the holds finish sooner than the best one.
    #[must_use]
    pub fn holds_best(&self) -> bool {
        let Some(analysis) = self.analysis() else {
            return false;
        };
        if analysis.as_programmed.collision_free
            || self.holds_list().is_empty()
            || self.holds_retiming().is_none()
        {
            return false;
        }
        match (self.holds_makespan(), self.holds_start_makespan()) {
            (Some(holds), Some(start)) => holds < start,
            (Some(_), None) => true,
            (None, _) => false,
        }
    }

    /// What `t` would do now, in two words: apply the plan shown, or remove the plan applied.
    /// None when it would change nothing worth a key: no delay (or holds) was found, or the
    /// plan shown is the plan as programmed (a delay of 0, holds that hold no robot).
    #[must_use]
    pub fn t_offer(&self) -> Option<&'static str> {
        if self.delay_applied {
            return Some(if self.holds_applied() {
                "remove holds"
            } else if self.schedule_delays().is_some() {
                "remove schedule"
            } else {
                "remove delay"
            });
        }
        match self.shown_plan {
            PlanKind::Holds => (self.holds_retiming().is_some() && !self.holds_list().is_empty())
                .then_some("apply holds"),
            PlanKind::StartDelay => match self.schedule_delays() {
                Some(d) => (!d.is_zero()).then_some("apply schedule"),
                None => match self.found {
                    Some(Found { delay: Some(d), .. }) if d > 0 => Some("apply delay"),
                    _ => None,
                },
            },
        }
    }

    /// How the panes mark the plan shown: "applied", "t applies", or nothing when `t` would
    /// change nothing.
    #[must_use]
    pub fn plan_mark(&self) -> &'static str {
        if self.delay_applied {
            "applied"
        } else if self.t_offer().is_some() {
            "t applies"
        } else {
            ""
        }
    }

    /// How global samples map to each robot's own samples now: the holds when they are
    /// applied, else the delays in use.
    #[must_use]
    pub fn retiming(&self) -> Retiming {
        if self.holds_applied()
            && let Some(r) = self.holds_retiming()
        {
            return r;
        }
        Retiming::Delays(self.delays())
    }

    /// Whether the plan in use moves any robot off the as-programmed timing.
    #[must_use]
    pub fn retimed(&self) -> bool {
        match self.retiming() {
            Retiming::Delays(d) => !d.is_zero(),
            Retiming::Samples(_) => true,
        }
    }

    /// Robot `r`'s own sample at the global sample shown.
    #[must_use]
    pub fn own_sample(&self, r: usize) -> usize {
        let duration = self
            .scenario
            .robots
            .get(r)
            .map_or(0, |x| x.motion.duration());
        self.retiming().own_sample(r, self.sample, duration)
    }

    /// Start delays and a global sample that put every robot at its own sample of global
    /// sample `k` of the plan in use (see [`Retiming::at`]): what the pose, the distances and
    /// the 3-D view read.
    #[must_use]
    pub fn frame_at(&self, k: usize) -> (Delays, usize) {
        let durations: Vec<usize> = self
            .scenario
            .robots
            .iter()
            .map(|r| r.motion.duration())
            .collect();
        self.retiming().at(k, &durations)
    }

    /// The smallest clearance over robot pairs at each global sample of the plan in use.
    #[must_use]
    pub fn timeline(&self) -> Option<Arc<Vec<f64>>> {
        let analysis = self.analysis()?;
        if !self.holds_applied() {
            return Some(analysis.timeline(&self.delays()));
        }
        if let Some(t) = self.holds_timeline.borrow().as_ref() {
            return Some(Arc::clone(t));
        }
        let t = Arc::new(self.retiming().clearances(analysis.tracks()));
        self.holds_timeline.replace(Some(Arc::clone(&t)));
        Some(t)
    }

    /// A global or own sample as shown: `27`, or `27 (0.54 s)` when the scenario has a
    /// sampling period.
    #[must_use]
    pub fn sample_text(&self, k: usize) -> String {
        match self.scenario.period_s {
            Some(p) => format!(
                "{k} ({} s)",
                crate::report::text::format_number(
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

    /// Analyses the scenario again after a change: inline, or as a background job that
    /// supersedes (and cancels) any analysis still running.
    pub fn replan(&mut self) {
        match self.runner {
            Runner::Inline => {
                self.pending = None;
                let reuse = self.reusable();
                self.install(Planned::of(Analysis::reusing(&self.scenario, reuse)));
            }
            Runner::Background => {
                let scenario = self.scenario.clone();
                let reuse = self.reusable();
                self.pending = Some(Job::spawn(move |progress| {
                    Analysis::observed(&scenario, reuse, progress).map(Planned::of)
                }));
                self.planned = None;
            }
        }
    }

    /// What the last analysis can lend the next: its tracks and maps, when the scenario's
    /// change leaves the robots as they were (a margin change re-runs no kinematics).
    fn reusable(&self) -> Option<crate::plan::analysis::Reuse> {
        self.last_analysis
            .as_deref()
            .and_then(|a| Analysis::reusable(a, &self.scenario))
    }

    /// Computes the sweep chart's rows for the current scenario (inline, or as a job).
    fn compute_sweep(&mut self) {
        let scenario = self.scenario.clone();
        let robot = self.delayed_robot();
        let work = move |progress: &crate::tui::jobs::Progress| {
            let (from, to, step) = SWEEP_RANGE_MM;
            let distances = match crate::plan::sweep::distances(from, to, step) {
                Ok(d) => d,
                Err(e) => return Some(Err(e.to_string())),
            };
            let mut rows = Vec::with_capacity(distances.len());
            for (i, &d) in distances.iter().enumerate() {
                use crate::plan::analysis::Observer as _;
                if progress.cancelled() {
                    return None;
                }
                progress.progress(
                    crate::input::motion::to_f64(i) / crate::input::motion::to_f64(distances.len()),
                );
                match crate::plan::sweep::with_base_distance(&scenario, d) {
                    Ok(moved) => match crate::plan::sweep::delay_at(&moved, robot) {
                        Some(delay) => rows.push(crate::plan::sweep::SweepRow {
                            base_distance_mm: d,
                            delay,
                        }),
                        None => {
                            return Some(Err(crate::plan::sweep::SweepError::TooIrregular {
                                distance_mm: d,
                            }
                            .to_string()));
                        }
                    },
                    Err(e) => return Some(Err(e.to_string())),
                }
            }
            Some(Ok(rows))
        };
        match self.runner {
            Runner::Inline => {
                self.pending_sweep = None;
                self.sweep = work(&crate::tui::jobs::Progress::default());
            }
            Runner::Background => {
                self.sweep = None;
                self.pending_sweep = Some(Job::spawn(work));
            }
        }
    }

    /// Installs a finished analysis; the found delay becomes the exact minimum.
    fn install(&mut self, planned: Planned) {
        self.sweep = None;
        self.pending_sweep = None;
        let (delay, checks) = planned
            .analysis
            .found(crate::plan::search::SearchKind::Exact);
        self.found = Some(Found {
            kind: SearchKind::Exact,
            delay,
            checks,
        });
        if let Some(r) = &planned.analysis.refusal {
            self.message = Some(format!(
                "refused: {}",
                crate::report::text::refusal(planned.analysis.scenario(), r)
            ));
        }
        self.last_analysis = Some(Arc::clone(&planned.analysis));
        self.planned = Some(planned);
        self.certification_cache.replace(None);
        self.holds_timeline.replace(None);
        if !self.plan_chosen && !self.delay_applied {
            self.shown_plan = if self.holds_best() {
                PlanKind::Holds
            } else {
                PlanKind::StartDelay
            };
        }
        if self.main_view == MainView::Sweep {
            self.compute_sweep();
        }
        self.sample = self.sample.min(self.horizon());
    }

    /// Picks up finished background work. Returns whether the state changed.
    pub fn poll_jobs(&mut self) -> bool {
        let mut changed = false;
        if let Some(job) = &self.pending {
            match job.poll() {
                Poll::Pending => {}
                Poll::Done(planned) => {
                    self.pending = None;
                    self.install(planned);
                    changed = true;
                }
                Poll::Failed => {
                    self.pending = None;
                    self.message = Some("planning failed".to_string());
                    changed = true;
                }
            }
        }
        if let Some(job) = &self.pending_sweep {
            match job.poll() {
                Poll::Pending => {}
                Poll::Done(rows) => {
                    self.pending_sweep = None;
                    self.sweep = Some(rows);
                    changed = true;
                }
                Poll::Failed => {
                    self.pending_sweep = None;
                    self.sweep = Some(Err("the sweep failed".to_string()));
                    changed = true;
                }
            }
        }
        changed
    }

    /// Waits up to `timeout` for a running analysis (so that one finishing within a frame is
    /// drawn at once). Returns whether it was installed.
    pub fn settle(&mut self, timeout: Duration) -> bool {
        let Some(job) = &self.pending else {
            return false;
        };
        match job.wait(timeout) {
            Poll::Pending => false,
            Poll::Done(planned) => {
                self.pending = None;
                self.install(planned);
                true
            }
            Poll::Failed => {
                self.pending = None;
                self.message = Some("planning failed".to_string());
                true
            }
        }
    }

    /// The one place the state changes.
    pub fn update(&mut self, action: Action) {
        let quiet = match action {
            Action::Tick | Action::Resize(..) => true,
            Action::Mouse(m) => m.kind == crate::tui::action::MouseKind::Drag,
            _ => false,
        };
        if quiet {
            self.update_state(action);
            return;
        }
        let previous = self.message.take();
        let warnings = self.scenario.load_warnings.clone();
        self.update_state(action);
        // A warning the action brought (a programme no longer as long as samples says) is
        // said at once, after what the action says.
        let new: Vec<String> = self
            .scenario
            .load_warnings
            .iter()
            .filter(|w| !warnings.contains(w))
            .map(|w| format!("warning: {w}"))
            .collect();
        if !new.is_empty() {
            self.message = Some(match self.message.take() {
                Some(m) => format!("{m} · {}", new.join(" · ")),
                None => new.join(" · "),
            });
        }
        match &self.message {
            None => {
                self.message = previous;
                self.message_fresh = false;
            }
            Some(m) => {
                let m = m.clone();
                self.message_fresh = true;
                self.log_message(m);
            }
        }
    }

    fn update_state(&mut self, action: Action) {
        if let Action::Resize(w, h) = action {
            self.size = (w, h);
            return;
        }
        if self.show_help && !matches!(action, Action::Tick) {
            // Scrolling and searching stay in the help; any other key closes it and does
            // nothing else, so a stray key cannot act unseen.
            if !self.help_action(action) {
                self.show_help = false;
                self.help_typing = false;
            }
            return;
        }
        if self.show_log && !matches!(action, Action::Tick) {
            if !self.log_action(action) {
                self.show_log = false;
            }
            return;
        }
        if self.update_editing(action) {
            return;
        }
        if self.update_nav(action) {
            return;
        }
        let horizon = self.horizon();
        match action {
            Action::Quit => {
                if self.dirty() {
                    self.mode = Mode::Question(Question::QuitUnsaved);
                } else {
                    self.should_quit = true;
                }
            }
            Action::Tick if self.play == PlayState::Playing => {
                if self.sample < horizon {
                    self.sample += 1;
                } else if self.looping {
                    self.sample = 0;
                } else {
                    self.play = PlayState::Paused;
                }
            }
            Action::Tick => {}
            Action::TogglePlay => {
                self.play = match self.play {
                    PlayState::Playing => PlayState::Paused,
                    PlayState::Paused => {
                        if self.sample >= horizon && !self.looping {
                            self.sample = 0;
                        }
                        PlayState::Playing
                    }
                };
            }
            Action::StepForward => {
                self.play = PlayState::Paused;
                self.sample = (self.sample + 1).min(horizon);
            }
            Action::StepBack => {
                self.play = PlayState::Paused;
                self.sample = self.sample.saturating_sub(1);
            }
            Action::JumpStart => self.sample = 0,
            Action::JumpEnd => self.sample = horizon,
            Action::SpeedUp => self.speed_index = (self.speed_index + 1).min(SPEEDS.len() - 1),
            Action::SlowDown => self.speed_index = self.speed_index.saturating_sub(1),
            Action::ToggleLoop => self.looping = !self.looping,
            Action::Orbit(az, el) => self.camera.orbit(az, el),
            Action::Zoom(f) => self.camera.zoom_by(f),
            Action::Pan(dx, dy) => {
                // Pan in fractions of a nominal 300-dot view so a key press moves a visible step.
                self.camera.pan_by(dx * 300.0, dy * 300.0);
            }
            Action::ResetCamera => self.camera = start_camera(),
            Action::ToggleProjection => self.camera.toggle_kind(),
            Action::View(preset) => self.camera.set_angles(preset),
            Action::ToggleHiddenLines => self.hidden_lines = !self.hidden_lines,
            Action::ToggleVolumes => self.show_volumes = !self.show_volumes,
            Action::RunSearch(kind) => self.run_search(kind),
            Action::ToggleDelay => self.toggle_delay(),
            Action::SwitchPlan => self.switch_plan(),
            Action::HoldsToWaits => self.holds_to_waits(),
            Action::NextDelayedRobot => {
                let n = self.scenario.robots.len().max(1);
                let next = (self.delayed_robot() + 1) % n;
                self.delay_applied = false;
                if self.editor.is_some() {
                    self.edit(|e| e.set_text(FieldId::DelayedRobot, &(next + 1).to_string()));
                } else {
                    self.scenario.delayed_robot = DelayedRobot::Fixed(next);
                    self.replan();
                }
                self.message = Some(format!("delaying {} now", self.robot_name(next)));
            }
            Action::AdjustMargin(step) => {
                let margin = (self.scenario.margin_mm + step).max(0.0);
                if (margin - self.scenario.margin_mm).abs() > f64::EPSILON {
                    if self.editor.is_some() {
                        self.edit(|e| {
                            e.set_text(FieldId::Margin, &crate::report::text::format_number(margin))
                        });
                    } else {
                        self.scenario.margin_mm = margin;
                        self.replan();
                    }
                    self.message = Some(format!(
                        "margin {} mm",
                        crate::report::text::format_number(self.scenario.margin_mm)
                    ));
                }
            }
            Action::ToggleHelp => {
                self.show_help = true;
                self.help_scroll = 0;
                self.help_query.clear();
                self.help_typing = false;
            }
            Action::ToggleMapView => {
                self.main_view = if self.main_view == MainView::Map {
                    MainView::Scene
                } else {
                    MainView::Map
                };
            }
            Action::ToggleSweepView => {
                if self.main_view == MainView::Sweep {
                    self.main_view = MainView::Scene;
                } else {
                    self.main_view = MainView::Sweep;
                    if self.sweep.is_none() {
                        self.compute_sweep();
                    }
                }
            }
            // Editing actions are handled by `update_editing`; outside their modes they do nothing.
            _ => {}
        }
    }

    /// Runs an edit; on success the scenario follows the editor and is replanned, on refusal the
    /// message says why and nothing changes.
    fn edit(&mut self, change: impl FnOnce(&mut Editor) -> Result<(), EditError>) -> bool {
        let Some(editor) = self.editor.as_mut() else {
            self.message = Some("this scenario is read-only here".to_string());
            return false;
        };
        match change(editor) {
            Ok(()) => {
                let note = editor.take_history_note();
                self.sync_from_editor();
                if let Some(note) = note {
                    self.message = Some(note);
                }
                true
            }
            Err(e) => {
                self.message = Some(e.to_string());
                false
            }
        }
    }

    /// Takes the editor's scenario and replans if it changed.
    fn sync_from_editor(&mut self) {
        let Some(editor) = &self.editor else { return };
        let n = editor.fields().len();
        let changed = *editor.scenario() != self.scenario;
        if changed {
            self.scenario = editor.scenario().clone();
        }
        self.selected = self.selected.min(n.saturating_sub(1));
        if changed {
            self.replan();
        }
    }

    /// The selected field's id.
    #[must_use]
    pub fn selected_field(&self) -> Option<FieldId> {
        self.editor
            .as_ref()
            .and_then(|e| e.fields().get(self.selected).map(|f| f.id))
    }

    fn selected_robot(&self) -> usize {
        self.editor
            .as_ref()
            .and_then(|e| e.fields().get(self.selected).and_then(|f| f.robot))
            .unwrap_or(self.scenario.robots.len().saturating_sub(1))
    }

    /// Handles the editing actions; returns whether the action was consumed.
    fn update_editing(&mut self, action: Action) -> bool {
        match (&self.mode, action) {
            (Mode::Typing { .. }, Action::TypeChar(c)) => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.insert(c);
                }
            }
            (Mode::Typing { .. }, Action::Backspace) => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.backspace();
                }
            }
            (Mode::Typing { .. }, Action::Line(key)) => {
                if let Mode::Typing { line, .. } = &mut self.mode {
                    line.key(key);
                }
            }
            (Mode::Typing { .. }, Action::Cancel) => {
                self.mode = self.base_mode();
                self.quit_after_save = false;
                self.message = Some("cancelled".to_string());
            }
            (Mode::Typing { purpose, line }, Action::Confirm) => {
                let (purpose, buffer) = (*purpose, line.text());
                match purpose {
                    Typing::Field(id) => {
                        let before = self.editor.as_ref().map(Editor::text);
                        let old = self.scenario.clone();
                        if self.edit(|e| e.set_text(id, &buffer)) {
                            self.mode = self.base_mode();
                            let same = self.editor.as_ref().map(Editor::text) == before;
                            if self.message.is_none() {
                                self.message = self.field_note(id, &old);
                            }
                            if self.message.is_none() {
                                self.message =
                                    Some(if same { "unchanged" } else { "changed" }.to_string());
                            }
                        }
                        // A refused value keeps the typed text so it can be corrected.
                    }
                    Typing::SavePath => {
                        self.mode = self.base_mode();
                        if buffer.trim().is_empty() {
                            self.message = Some("no path given; not saved".to_string());
                        } else {
                            self.save_as(PathBuf::from(buffer.trim()), false);
                        }
                    }
                }
            }
            (Mode::Typing { .. }, Action::Quit) => self.update_quit_request(),
            (Mode::Typing { .. }, _) => {}
            (Mode::Question(q), Action::Answer(c)) => {
                let q = q.clone();
                self.mode = self.base_mode();
                match (q, c) {
                    (Question::Overwrite { path: None, .. }, 'y') => self.save_own(true),
                    (Question::Overwrite { path: Some(p), .. }, 'y') => self.save_as(p, true),
                    (Question::QuitUnsaved, 's' | 'y') => {
                        self.quit_after_save = true;
                        self.save_own(false);
                    }
                    (Question::QuitUnsaved, 'd') => self.should_quit = true,
                    (Question::NewUnsaved, 'y' | 'd') => self.new_scenario(),
                    _ => {
                        self.quit_after_save = false;
                        self.message = Some("cancelled".to_string());
                    }
                }
            }
            (Mode::Question(_), Action::Cancel) => {
                self.mode = self.base_mode();
                self.quit_after_save = false;
                self.message = Some("cancelled".to_string());
            }
            (Mode::Question(_), Action::Quit) => self.update_quit_request(),
            (Mode::Question(_), _) => {}
            (_, Action::EnterEdit) => {
                if self.editor.is_some() {
                    self.mode = Mode::Edit;
                    self.form_open = true;
                } else {
                    self.message = Some("this scenario is read-only here".to_string());
                }
            }
            (Mode::Edit, Action::Cancel) => {
                self.mode = Mode::View;
                self.form_open = false;
            }
            (Mode::Edit, Action::FieldUp) => self.selected = self.selected.saturating_sub(1),
            (Mode::Edit, Action::FieldDown) => {
                let n = self.editor.as_ref().map_or(0, |e| e.fields().len());
                self.selected = (self.selected + 1).min(n.saturating_sub(1));
            }
            (Mode::Edit, Action::Step { up, large }) => {
                if let Some(id) = self.selected_field() {
                    let old = self.scenario.clone();
                    if self.edit(|e| e.step(id, up, large)) && self.message.is_none() {
                        self.message = self.field_note(id, &old);
                    }
                }
            }
            (Mode::Edit, Action::StartTyping) => {
                if let Some(field) = self
                    .editor
                    .as_ref()
                    .and_then(|e| e.fields().get(self.selected).cloned())
                {
                    self.mode = Mode::Typing {
                        purpose: Typing::Field(field.id),
                        line: crate::tui::line_edit::LineEdit::selected(&field.value),
                    };
                }
            }
            (Mode::Edit, Action::AddRobot) => {
                let r = self.selected_robot();
                if self.edit(|e| e.add_robot(r).map(|_| ())) {
                    self.message = Some(format!(
                        "added {}",
                        self.robot_name(self.scenario.robots.len() - 1)
                    ));
                }
            }
            (Mode::Edit, Action::RemoveRobot) => {
                let r = self.selected_robot();
                let name = self.robot_name(r);
                if self.edit(|e| e.remove_robot(r)) {
                    self.message = Some(format!("removed {name}"));
                }
            }
            (Mode::Edit, Action::AddMove | Action::AddWait | Action::RemoveMove) => {
                self.edit_move(action);
            }
            (Mode::Edit, Action::ReorderMove { earlier }) => self.reorder_move(earlier),
            (_, Action::Undo) => {
                if self.editor.as_mut().is_some_and(Editor::undo) {
                    self.sync_from_editor();
                    self.message = Some("undone".to_string());
                } else {
                    self.message = Some("nothing to undo".to_string());
                }
            }
            (_, Action::Redo) => {
                if self.editor.as_mut().is_some_and(Editor::redo) {
                    self.sync_from_editor();
                    self.message = Some("redone".to_string());
                } else {
                    self.message = Some("nothing to redo".to_string());
                }
            }
            (_, Action::Save) => self.save_own(false),
            (_, Action::SaveAs) => self.ask_save_path(),
            (_, Action::NewScenario) => {
                if self.dirty() {
                    self.mode = Mode::Question(Question::NewUnsaved);
                } else {
                    self.new_scenario();
                }
            }
            _ => return false,
        }
        true
    }

    /// What a change of a robot's motion kind or model did, beyond its field, in words.
    fn field_note(&self, id: FieldId, old: &Scenario) -> Option<String> {
        let r = match id {
            FieldId::MotionKind(r) | FieldId::RobotModel(r) => r,
            _ => return None,
        };
        let (before, after) = (old.robots.get(r)?, self.scenario.robots.get(r)?);
        let name = &after.name;
        match id {
            FieldId::MotionKind(_) if before.motion.kind_name() != after.motion.kind_name() => {
                let how = match &after.motion {
                    crate::input::motion::Motion::Programme(p) => format!(
                        " of {} move{} (a adds a move, w a wait, on a move's row)",
                        p.moves().len(),
                        if p.moves().len() == 1 { "" } else { "s" }
                    ),
                    _ => String::new(),
                };
                let (a, b) = (&before.motion, &after.motion);
                let same = a.duration() == b.duration()
                    && (0..=a.duration()).all(|k| {
                        let (p, q) = (a.pose_deg(k), b.pose_deg(k));
                        p.len() == q.len()
                            && p.iter().zip(q.iter()).all(|(x, y)| (x - y).abs() <= 1e-9)
                    });
                let kept = if same {
                    "the same poses at every sample"
                } else {
                    "the rest-to-rest move between the same start and end poses (u undoes)"
                };
                Some(format!(
                    "{name}: motion {} → {}{how}; {kept}",
                    a.kind_name(),
                    b.kind_name()
                ))
            }
            FieldId::RobotModel(_) if before.model_ref != after.model_ref => {
                let (was, now) = (before.motion.joints(), after.motion.joints());
                let range = |a: usize, b: usize| {
                    if a == b {
                        format!("θ{a}")
                    } else {
                        format!("θ{a}..θ{b}")
                    }
                };
                let joints = match now.cmp(&was) {
                    std::cmp::Ordering::Greater => format!(
                        "; {now} joints: {} added at 0° (u undoes)",
                        range(was + 1, now)
                    ),
                    std::cmp::Ordering::Less => {
                        format!("; {now} joints: {} dropped (u undoes)", range(now + 1, was))
                    }
                    std::cmp::Ordering::Equal => String::new(),
                };
                Some(format!("{name}: model {}{joints}", after.model_ref))
            }
            _ => None,
        }
    }

    /// The robot and move of the selected form row, or a message saying to select one.
    fn selected_move(&mut self) -> Option<(usize, usize)> {
        let m = self.selected_field().and_then(FieldId::move_of);
        if m.is_none() {
            self.message =
                Some("select a move's row first (a programme's \"R1 move 1 …\" rows)".to_string());
        }
        m
    }

    /// Adds a copy of the selected move after it, a wait before it, or removes it.
    fn edit_move(&mut self, action: Action) {
        let Some((r, k)) = self.selected_move() else {
            return;
        };
        let name = self.robot_name(r);
        let (done, message) = match action {
            Action::AddMove => (
                self.edit(|e| e.duplicate_move(r, k)),
                format!("{name}: move {} added, a copy of move {}", k + 2, k + 1),
            ),
            Action::AddWait => (
                self.edit(|e| e.insert_wait(r, k, 5)),
                format!("{name}: a wait of 5 samples added as move {}", k + 1),
            ),
            _ => (
                self.edit(|e| e.remove_move(r, k)),
                format!("{name}: move {} removed", k + 1),
            ),
        };
        if done {
            self.message = Some(message);
            self.select_move(r, k);
        }
    }

    /// Moves the selected move one place earlier or later; the selection follows it.
    fn reorder_move(&mut self, earlier: bool) {
        let Some((r, k)) = self.selected_move() else {
            return;
        };
        let (first, to) = if earlier {
            if k == 0 {
                self.message = Some("this is the first move already".to_string());
                return;
            }
            (k - 1, k - 1)
        } else {
            (k, k + 1)
        };
        let name = self.robot_name(r);
        if self.edit(|e| e.swap_moves(r, first)) {
            self.message = Some(format!("{name}: move {} is now move {}", k + 1, to + 1));
            self.select_move(r, to);
        }
    }

    /// Selects the first form row of robot `r`'s move `k` (or its last move's).
    fn select_move(&mut self, r: usize, k: usize) {
        let Some(editor) = &self.editor else { return };
        let fields = editor.fields();
        let row = fields
            .iter()
            .position(|f| f.id.move_of() == Some((r, k)))
            .or_else(|| {
                fields
                    .iter()
                    .rposition(|f| f.id.move_of().is_some_and(|m| m.0 == r))
            });
        if let Some(row) = row {
            self.selected = row;
        }
    }

    fn update_quit_request(&mut self) {
        // Ctrl-C while typing or asked: the same unsaved-changes question as a plain quit.
        if self.dirty() {
            self.mode = Mode::Question(Question::QuitUnsaved);
        } else {
            self.should_quit = true;
        }
    }

    fn ask_save_path(&mut self) {
        if self.editor.is_none() {
            self.message = Some("this scenario is read-only here".to_string());
            return;
        }
        let suggestion = self
            .editor
            .as_ref()
            .and_then(|e| e.path().map(|p| p.display().to_string()))
            .unwrap_or_else(|| "scenario.toml".to_string());
        self.mode = Mode::Typing {
            purpose: Typing::SavePath,
            line: crate::tui::line_edit::LineEdit::selected(&suggestion),
        };
    }

    fn save_own(&mut self, force: bool) {
        let Some(editor) = self.editor.as_mut() else {
            self.message = Some("this scenario is read-only here".to_string());
            return;
        };
        let result = editor.save(force);
        self.after_save(result, None);
    }

    fn save_as(&mut self, path: PathBuf, force: bool) {
        let Some(editor) = self.editor.as_mut() else {
            return;
        };
        let result = editor.save_as(&path, force);
        self.after_save(result, Some(path));
    }

    fn after_save(&mut self, result: Result<PathBuf, SaveError>, target: Option<PathBuf>) {
        match result {
            Ok(path) => {
                self.message = Some(format!("saved {}", path.display()));
                if let Some(editor) = &self.editor {
                    self.scenario.source = editor.scenario().source.clone();
                }
                if self.quit_after_save {
                    self.should_quit = true;
                }
            }
            Err(SaveError::NoPath) => self.ask_save_path(),
            Err(
                e @ (SaveError::ChangedOnDisk { .. }
                | SaveError::Exists { .. }
                | SaveError::ReadOnly { .. }
                | SaveError::Deleted { .. }),
            ) => {
                self.mode = Mode::Question(Question::Overwrite {
                    path: target,
                    reason: e.to_string(),
                });
            }
            Err(e) => {
                self.quit_after_save = false;
                self.message = Some(e.to_string());
            }
        }
    }

    fn new_scenario(&mut self) {
        match Editor::from_template() {
            Ok(editor) => {
                self.editor = Some(editor);
                self.delay_applied = false;
                self.sample = 0;
                self.selected = 0;
                self.sync_from_editor();
                self.message = Some("new scenario from the template; save it with ^S".to_string());
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    fn robot_name(&self, r: usize) -> String {
        self.scenario
            .robots
            .get(r)
            .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
    }

    /// Shows (and makes applicable) the stored result of search `kind`: every search was
    /// run by the analysis through the one freedom predicate, substeps included.
    fn run_search(&mut self, kind: SearchKind) {
        let Some(analysis) = self.analysis() else {
            self.message = Some("still planning; try again in a moment".to_string());
            return;
        };
        let core = match kind {
            SearchKind::Heuristic => crate::plan::search::SearchKind::Heuristic,
            SearchKind::Blind => crate::plan::search::SearchKind::Blind,
            SearchKind::Exact | SearchKind::Given | SearchKind::Map => {
                crate::plan::search::SearchKind::Exact
            }
        };
        let (delay, checks) = analysis.found(core);
        self.shown_plan = PlanKind::StartDelay;
        self.plan_chosen = true;
        let found = Found {
            kind: match core {
                crate::plan::search::SearchKind::Heuristic => SearchKind::Heuristic,
                crate::plan::search::SearchKind::Blind => SearchKind::Blind,
                crate::plan::search::SearchKind::Exact => SearchKind::Exact,
            },
            delay,
            checks,
        };
        self.message = Some(match found.delay {
            Some(d) => format!(
                "{} search: delay {d} in {} checks",
                found.kind.name(),
                found.checks
            ),
            None => format!(
                "{} search: no delay found in {} checks",
                found.kind.name(),
                found.checks
            ),
        });
        self.found = Some(found);
        self.sample = self.sample.min(self.horizon());
    }

    /// Words on the holds plan for the status line and the log: its makespan beside the start
    /// delay's and the idealized bound, or plainly why there is none.
    #[must_use]
    pub fn holds_text(&self) -> String {
        let s = &self.scenario;
        if let Some(h) = self.holds_schedule() {
            return crate::report::text::holds_schedule_summary(s, h, self.holds_start_makespan());
        }
        let Some(h) = self.holds_plan() else {
            return if self.analysis().is_none() {
                "holds: still planning".to_string()
            } else if s.robots.len() == 2 {
                "no holds plan: the collision map of the two robots could not be built".to_string()
            } else {
                format!(
                    "no holds plan: holds are found for two robots, and this scenario has {}",
                    s.robots.len()
                )
            };
        };
        let start = h.start_delay.map_or_else(
            || "no start delay works".to_string(),
            |(r, d, m)| {
                format!(
                    "start delay {} {d}: makespan {}",
                    crate::report::text::robot_name(s, r),
                    self.sample_text(m)
                )
            },
        );
        let ideal = h.ideal_makespan().map_or_else(
            || "no idealized bound".to_string(),
            |m| format!("idealized {} (not executable)", self.sample_text(m)),
        );
        if h.too_large {
            return format!(
                "no holds plan: the collision map is too large to search (over {} cells); {start}",
                crate::plan::search::holds::MAX_HOLD_CELLS
            );
        }
        match (h.makespan(), &h.blocked) {
            (Some(m), _) => format!(
                "holds: makespan {}, {} hold{} · {start} · {ideal}",
                self.sample_text(m),
                h.holds.len(),
                if h.holds.len() == 1 { "" } else { "s" }
            ),
            (None, Some(b)) => format!(
                "no holds plan works: {} · {start}",
                crate::report::text::holds_blocked(s, b)
            ),
            (None, None) => format!("no holds plan works · {start}"),
        }
    }

    /// Switches the plan shown (and applied, when one is) between the start delay and holds.
    fn switch_plan(&mut self) {
        if self.shown_plan == PlanKind::StartDelay && self.holds_retiming().is_none() {
            // Nothing to show: say why, and stay with the start delay.
            self.message = Some(self.holds_text());
            return;
        }
        self.shown_plan = match self.shown_plan {
            PlanKind::StartDelay => PlanKind::Holds,
            PlanKind::Holds => PlanKind::StartDelay,
        };
        self.plan_chosen = true;
        let applied = match self.plan_mark() {
            "" => String::new(),
            mark => format!(" ({mark})"),
        };
        self.message = Some(match self.shown_plan {
            PlanKind::Holds if self.holds_retiming().is_some() => {
                format!("showing {}{applied}", self.holds_text())
            }
            PlanKind::Holds => format!("showing holds: {}", self.holds_text()),
            PlanKind::StartDelay => format!("showing the start delay{applied}"),
        });
        self.sample = self.sample.min(self.horizon());
    }

    /// Writes the holds plan into the programmes as waits, one undoable edit; the plan as
    /// programmed then is the plan with holds, so nothing stays applied.
    fn holds_to_waits(&mut self) {
        if self.holds_retiming().is_none() {
            self.message = Some(format!("no holds to insert: {}", self.holds_text()));
            return;
        }
        let holds = self.holds_list().to_vec();
        if holds.is_empty() {
            self.message = Some("the holds plan holds no robot: nothing to insert".to_string());
            return;
        }
        let waits: Vec<(usize, usize, usize)> = holds
            .iter()
            .map(|h| (h.robot, h.after_sample, h.samples))
            .collect();
        let words: Vec<String> = holds
            .iter()
            .map(|h| crate::report::text::hold(&self.scenario, h))
            .collect();
        if self.edit(|e| e.insert_waits(&waits)) {
            self.delay_applied = false;
            self.shown_plan = PlanKind::StartDelay;
            self.plan_chosen = false;
            self.message = Some(format!(
                "inserted as waits: {} (u undoes)",
                words.join(", ")
            ));
        }
    }

    fn toggle_delay(&mut self) {
        if !self.delay_applied
            && self.t_offer().is_none()
            && let Some(analysis) = self.analysis()
            && analysis.as_programmed.collision_free
        {
            self.message = Some(
                "nothing to apply: the plan as programmed is collision-free already".to_string(),
            );
            return;
        }
        if self.shown_plan == PlanKind::Holds {
            if self.holds_retiming().is_some() {
                self.delay_applied = !self.delay_applied;
                self.message = Some(if self.delay_applied {
                    let holds: Vec<String> = self
                        .holds_list()
                        .iter()
                        .map(|x| crate::report::text::hold(&self.scenario, x))
                        .collect();
                    let makespan = self.holds_makespan().map_or_else(String::new, |m| {
                        format!(", makespan {}", self.sample_text(m))
                    });
                    let start = self.holds_start_makespan().map_or_else(
                        || " (no start delay works)".to_string(),
                        |m| format!(" (a start delay: {})", self.sample_text(m)),
                    );
                    format!(
                        "holds applied{makespan}{start}: {}",
                        if holds.is_empty() {
                            "no hold needed".to_string()
                        } else {
                            holds.join(", ")
                        }
                    )
                } else {
                    "holds removed: the plan as programmed".to_string()
                });
                self.sample = self.sample.min(self.horizon());
            } else {
                self.delay_applied = false;
                self.message = Some(format!("no holds to apply: {}", self.holds_text()));
            }
            return;
        }
        if self.schedule_delays().is_some() {
            self.delay_applied = !self.delay_applied;
            let words = self
                .analysis()
                .and_then(|a| a.schedule.as_ref())
                .and_then(|s| s.best.as_ref())
                .map(|b| crate::report::text::order_and_delays(&self.scenario, &b.order, &b.delays))
                .unwrap_or_default();
            self.message = Some(if self.delay_applied {
                format!(
                    "schedule applied: priority {}; start delays {}",
                    words.0, words.1
                )
            } else {
                "delays removed: the plan as programmed".to_string()
            });
            self.sample = self.sample.min(self.horizon());
            return;
        }
        match self.found {
            Some(Found { delay: Some(_), .. }) => {
                self.delay_applied = !self.delay_applied;
                self.message = Some(if self.delay_applied {
                    format!(
                        "delay {} applied: the avoiding motion (Fig. 4.2)",
                        self.delay_in_use()
                    )
                } else {
                    "delay removed: the plan as programmed (Fig. 4.1)".to_string()
                });
                self.sample = self.sample.min(self.horizon());
            }
            _ => self.message = Some("no delay to apply: none was found".to_string()),
        }
    }

    /// The camera as the 3-D view draws it in `vp`: fitted to the robots over their motion
    /// ([`crate::draw::scene::view_fit`], kept while only the zoom, the pan or the projection
    /// change), the user's zoom and pan on top.
    #[must_use]
    pub fn drawn_camera(
        &self,
        planned: &Planned,
        vp: &crate::draw::projection::Viewport,
    ) -> Camera {
        let key = ViewFitKey {
            azimuth_deg: self.camera.azimuth_deg,
            elevation_deg: self.camera.elevation_deg,
            width_dots: vp.width_dots,
            height_dots: vp.height_dots,
            dot_aspect: vp.dot_aspect,
        };
        let cached = planned
            .view_fit
            .borrow()
            .as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, fit)| *fit);
        let fit = cached.unwrap_or_else(|| {
            let fit = crate::draw::scene::view_fit(
                &self.camera,
                vp,
                &planned.bounds,
                &planned.fit_points,
            );
            planned.view_fit.replace(Some((key, fit)));
            fit
        });
        crate::draw::scene::apply_fit(&self.camera, vp, &planned.bounds, fit)
    }

    /// Whether the camera is in perspective.
    #[must_use]
    pub fn perspective(&self) -> bool {
        self.camera.kind == ProjectionKind::Perspective
    }
}
