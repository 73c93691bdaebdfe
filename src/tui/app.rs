//! The app's model and its one `update`.

use std::cell::RefCell;
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::collision::Tracks;
use crate::plan::Plan;
use crate::projection::{Camera, HiddenLineRenderer, ProjectionKind};
use crate::scenario::Scenario;
use crate::scene::{CellBounds, cell_bounds};
use crate::search::{DelayProblem, blind_search, exact_search, heuristic_search};
use crate::tui::action::{Action, SearchKind};

/// Playback speeds, samples per second.
pub const SPEEDS: &[u32] = &[1, 2, 5, 10, 20, 50, 100];

/// Plans estimated to cost more distance evaluations than this run off the UI thread.
pub const BACKGROUND_PLAN_COST: usize = 4_000_000;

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

/// A plan with the tracks it was computed from.
#[derive(Debug, Clone)]
pub struct Planned {
    /// Per-sample volumes.
    pub tracks: Tracks,
    /// All search results.
    pub plan: Plan,
    /// The box the view is fitted to.
    pub bounds: CellBounds,
}

impl Planned {
    /// Plans a scenario.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let tracks = Tracks::new(scenario);
        let plan = Plan::with_tracks(scenario, &tracks);
        let bounds = cell_bounds(scenario, &tracks);
        Self { tracks, plan, bounds }
    }
}

/// The camera a new app starts with: the default 3/4 view at zoom 1 (the whole cell).
#[must_use]
pub fn start_camera() -> Camera {
    Camera { zoom: 1.0, ..Camera::default() }
}

/// Rough count of pair distance evaluations a full plan costs.
#[must_use]
pub fn plan_cost(scenario: &Scenario) -> usize {
    let n = scenario.robots.len();
    let pairs: usize = scenario.robots.iter().map(|r| r.model.volumes.len()).sum::<usize>().pow(2) / 2;
    let horizon = scenario.longest_motion() + scenario.max_delay;
    horizon.saturating_mul(scenario.max_delay + 1).saturating_mul(pairs).saturating_mul(n)
}

/// The app's whole state.
#[derive(Debug)]
pub struct App {
    /// The scenario being simulated.
    pub scenario: Scenario,
    /// The current plan; None while one is computed in the background.
    pub planned: Option<Planned>,
    /// A plan being computed off the UI thread.
    pending: Option<Receiver<Planned>>,
    /// The global sample shown.
    pub sample: usize,
    /// Whether the found delay is applied (Fig. 4.2) or not (Fig. 4.1).
    pub delay_applied: bool,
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
}

impl App {
    /// A new app on `scenario`, planned at once.
    #[must_use]
    pub fn new(scenario: Scenario) -> Self {
        let mut app = Self {
            scenario,
            planned: None,
            pending: None,
            sample: 0,
            delay_applied: false,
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
        };
        app.replan();
        app
    }

    /// Whether a plan is being computed.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }

    /// The per-robot delays in use now.
    #[must_use]
    pub fn delays(&self) -> Vec<usize> {
        let mut delays = vec![0; self.scenario.robots.len()];
        if self.delay_applied
            && let Some(Found { delay: Some(d), .. }) = self.found
            && let Some(slot) = delays.get_mut(self.scenario.delayed_robot)
        {
            *slot = d;
        }
        delays
    }

    /// The delay in use now.
    #[must_use]
    pub fn delay_in_use(&self) -> usize {
        self.delays().get(self.scenario.delayed_robot).copied().unwrap_or(0)
    }

    /// The last global sample.
    #[must_use]
    pub fn horizon(&self) -> usize {
        self.planned
            .as_ref()
            .map_or_else(|| self.scenario.longest_motion(), |p| p.tracks.horizon(&self.delays()))
    }

    /// Playback speed, samples per second.
    #[must_use]
    pub fn speed(&self) -> u32 {
        SPEEDS.get(self.speed_index).copied().unwrap_or(10)
    }

    /// Recomputes tracks and plan after a scenario change; off the UI thread when it is costly.
    pub fn replan(&mut self) {
        if plan_cost(&self.scenario) > BACKGROUND_PLAN_COST {
            let (tx, rx) = channel();
            let scenario = self.scenario.clone();
            std::thread::spawn(move || {
                let _ = tx.send(Planned::new(&scenario));
            });
            self.pending = Some(rx);
            self.planned = None;
            self.message = Some("planning…".to_string());
        } else {
            self.pending = None;
            self.install(Planned::new(&self.scenario));
        }
    }

    /// Installs a finished plan; the found delay becomes the exact minimum.
    fn install(&mut self, planned: Planned) {
        let exact = &planned.plan.exact;
        self.found = Some(Found {
            kind: SearchKind::Exact,
            delay: exact.delay,
            checks: planned.plan.max_delay + 1,
        });
        self.planned = Some(planned);
        self.sample = self.sample.min(self.horizon());
    }

    /// Picks up a background plan if it has finished. Returns whether the state changed.
    pub fn poll_planner(&mut self) -> bool {
        let Some(rx) = &self.pending else { return false };
        match rx.try_recv() {
            Ok(planned) => {
                self.pending = None;
                self.message = None;
                self.install(planned);
                true
            }
            Err(TryRecvError::Empty) => false,
            Err(TryRecvError::Disconnected) => {
                self.pending = None;
                self.message = Some("planning failed".to_string());
                true
            }
        }
    }

    /// The one place the state changes.
    pub fn update(&mut self, action: Action) {
        if self.show_help && !matches!(action, Action::Tick) {
            // Any key closes the help and does nothing else, so a stray key cannot act unseen.
            self.show_help = false;
            return;
        }
        let horizon = self.horizon();
        match action {
            Action::Quit => self.should_quit = true,
            Action::Tick => {
                if self.play == PlayState::Playing {
                    if self.sample < horizon {
                        self.sample += 1;
                    } else if self.looping {
                        self.sample = 0;
                    } else {
                        self.play = PlayState::Paused;
                    }
                }
            }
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
            Action::NextDelayedRobot => {
                let n = self.scenario.robots.len().max(1);
                self.scenario.delayed_robot = (self.scenario.delayed_robot + 1) % n;
                self.delay_applied = false;
                self.replan();
                self.message = Some(format!("delaying {} now", self.robot_name(self.scenario.delayed_robot)));
            }
            Action::AdjustMargin(step) => {
                let margin = (self.scenario.margin_mm + step).max(0.0);
                if (margin - self.scenario.margin_mm).abs() > f64::EPSILON {
                    self.scenario.margin_mm = margin;
                    self.replan();
                    self.message = Some(format!("margin {margin} mm"));
                }
            }
            Action::ToggleHelp => self.show_help = true,
        }
    }

    fn robot_name(&self, r: usize) -> String {
        self.scenario.robots.get(r).map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
    }

    fn run_search(&mut self, kind: SearchKind) {
        let Some(planned) = &self.planned else {
            self.message = Some("still planning; try again in a moment".to_string());
            return;
        };
        let problem = DelayProblem { tracks: &planned.tracks, delayed_robot: self.scenario.delayed_robot };
        let found = match kind {
            SearchKind::Heuristic => {
                let h = heuristic_search(&problem, self.scenario.samples);
                Found { kind, delay: h.delay, checks: h.checks }
            }
            SearchKind::Blind => {
                let b = blind_search(&problem, self.scenario.max_delay);
                Found { kind, delay: b.delay, checks: b.checks }
            }
            SearchKind::Exact | SearchKind::Given => {
                let e = exact_search(&problem, self.scenario.max_delay);
                Found { kind: SearchKind::Exact, delay: e.delay, checks: self.scenario.max_delay + 1 }
            }
        };
        self.message = Some(match found.delay {
            Some(d) => format!("{} search: delay {d} in {} checks", found.kind.name(), found.checks),
            None => format!("{} search: no delay found in {} checks", found.kind.name(), found.checks),
        });
        self.found = Some(found);
        self.sample = self.sample.min(self.horizon());
    }

    fn toggle_delay(&mut self) {
        match self.found {
            Some(Found { delay: Some(_), .. }) => {
                self.delay_applied = !self.delay_applied;
                self.message = Some(if self.delay_applied {
                    format!("delay {} applied: the avoiding motion (Fig. 4.2)", self.delay_in_use())
                } else {
                    "delay removed: the plan as programmed (Fig. 4.1)".to_string()
                });
                self.sample = self.sample.min(self.horizon());
            }
            _ => self.message = Some("no delay to apply: none was found".to_string()),
        }
    }

    /// Whether the camera is in perspective.
    #[must_use]
    pub fn perspective(&self) -> bool {
        self.camera.kind == ProjectionKind::Perspective
    }
}
