//! Getting around: pane focus and scrolling, the help and the log, jumps in time, the mouse,
//! and the message log.

use crate::tui::state::{Drag, LOG_LIMIT, Overlay};
use ratatui::layout::{Position, Rect};

use crate::plan::search::exact::intervals;
use crate::tui::action::{Action, MouseInput, MouseKind};
use crate::tui::keymap::{ORBIT_STEP_DEG, ZOOM_STEP};
use crate::tui::layout::{help, log, map, screen, timeline};
use crate::tui::state::{App, Found, MainView, Mode, PlayState};

/// Rows the mouse wheel scrolls.
const WHEEL_ROWS: i32 = 3;

/// Degrees of orbit per cell dragged.
const DRAG_DEG_PER_CELL: f64 = ORBIT_STEP_DEG / 2.5;

fn add_clamped(value: usize, delta: i32, max: usize) -> usize {
    let magnitude = usize::try_from(delta.unsigned_abs()).unwrap_or(usize::MAX);
    if delta < 0 {
        value.saturating_sub(magnitude)
    } else {
        value.saturating_add(magnitude).min(max)
    }
}

fn page(rows: usize) -> i32 {
    i32::try_from(rows.saturating_sub(1).max(1)).unwrap_or(i32::MAX)
}

impl App {
    /// The terminal's area as last reported.
    #[must_use]
    pub fn area(&self) -> Rect {
        Rect::new(0, 0, self.size.0, self.size.1)
    }

    /// Adds a message to the log.
    pub(crate) fn log_message(&mut self, message: String) {
        self.log.push(message);
        if self.log.len() > LOG_LIMIT {
            let extra = self.log.len() - LOG_LIMIT;
            self.log.drain(..extra);
        }
    }

    /// Picks up finished background work (the analysis, the sweep, the map grid, the
    /// certification), logs any message it set, and makes the results the next frame reads
    /// for what arrived. Returns whether the state changed.
    pub fn poll(&mut self) -> bool {
        let before = self.message.clone();
        let mut changed = self.poll_jobs();
        changed |= self.settle(crate::tui::state::SETTLE);
        changed |= self.poll_results();
        if self.message != before
            && let Some(m) = self.message.clone()
        {
            self.message_fresh = true;
            self.log_message(m);
        }
        if changed {
            // A new analysis clears the results made for the old one.
            self.prepare();
        }
        changed
    }

    /// The robot whose joint angles the compact layout shows.
    #[must_use]
    pub fn shown_robot(&self) -> usize {
        let n = self.scenario.robots.len().max(1);
        self.selected_robot.unwrap_or_else(|| self.delayed_robot()) % n
    }

    /// Handles the keys of the open help; false when the action closes it.
    pub(crate) fn help_action(&mut self, action: Action) -> bool {
        let geometry = help::geometry(self, self.area());
        let max = geometry.max_scroll();
        let Some(Overlay::Help(h)) = &mut self.overlay else {
            return false;
        };
        if h.typing {
            match action {
                Action::TypeChar(c) if h.query.chars().count() < 64 => h.query.push(c),
                Action::Backspace => {
                    h.query.pop();
                }
                Action::Confirm => h.typing = false,
                Action::Cancel => {
                    h.typing = false;
                    h.query.clear();
                }
                _ => {}
            }
            h.scroll = 0;
            return true;
        }
        match action {
            Action::Scroll(n) => h.scroll = add_clamped(h.scroll, n, max),
            Action::ScrollPage { down } => {
                let p = page(geometry.inner_height);
                h.scroll = add_clamped(h.scroll, if down { p } else { -p }, max);
            }
            Action::ScrollEdge { end } => h.scroll = if end { max } else { 0 },
            Action::HelpSearch => {
                h.typing = true;
                h.query.clear();
                h.scroll = 0;
            }
            Action::Cancel if !h.query.is_empty() => h.query.clear(),
            Action::Mouse(m) => match m.kind {
                MouseKind::WheelUp => h.scroll = add_clamped(h.scroll, -WHEEL_ROWS, max),
                MouseKind::WheelDown => h.scroll = add_clamped(h.scroll, WHEEL_ROWS, max),
                MouseKind::Drag | MouseKind::Release => {}
                MouseKind::Press => return false,
            },
            _ => return false,
        }
        true
    }

    /// Handles the keys of the open log; false when the action closes it.
    pub(crate) fn log_action(&mut self, action: Action) -> bool {
        let geometry = log::log_geometry(self, self.area());
        let max = geometry.max_scroll();
        let current = self.log_scroll().unwrap_or(max).min(max);
        let next = match action {
            Action::Scroll(n) => add_clamped(current, n, max),
            Action::ScrollPage { down } => {
                let p = page(geometry.inner_height);
                add_clamped(current, if down { p } else { -p }, max)
            }
            Action::ScrollEdge { end } => {
                if end {
                    max
                } else {
                    0
                }
            }
            Action::Mouse(m) => match m.kind {
                MouseKind::WheelUp => add_clamped(current, -WHEEL_ROWS, max),
                MouseKind::WheelDown => add_clamped(current, WHEEL_ROWS, max),
                MouseKind::Drag | MouseKind::Release => current,
                MouseKind::Press => return false,
            },
            _ => return false,
        };
        // Back at the end, the log follows new messages again.
        self.overlay = Some(Overlay::Log {
            scroll: if next >= max { None } else { Some(next) },
        });
        true
    }

    /// Handles navigation; returns whether the action was one.
    pub(crate) fn update_nav(&mut self, action: Action) -> bool {
        match action {
            Action::Suspend => self.suspend_requested = true,
            Action::Seek(k) => self.sample = k.min(self.horizon()),
            Action::Focus(id) => self.focus = id,
            Action::ShowMapPair(a, b) => {
                let n = self.scenario.robots.len();
                if a < n && b < n && a != b {
                    self.map_pair = Some((a, b));
                }
            }
            Action::SetCamera(camera) => self.camera = camera,
            Action::FocusNext => self.cycle_focus(true),
            Action::FocusPrev => self.cycle_focus(false),
            Action::Scroll(n) => self.scroll_focused(n),
            Action::ScrollPage { down } => {
                if let Some(id) = self.focus {
                    let rows = screen::pane_inner_height(self, id);
                    self.scroll_focused(if down { page(rows) } else { -page(rows) });
                }
            }
            Action::ScrollEdge { end } => {
                if let Some(id) = self.focus {
                    self.pane_scroll[id.index()] = if end {
                        screen::pane_max_scroll(self, id)
                    } else {
                        0
                    };
                }
            }
            Action::ToggleLog => self.overlay = Some(Overlay::Log { scroll: None }),
            Action::BigStep { forward } => {
                let horizon = self.horizon();
                let step = (horizon / 10).max(1);
                self.play = PlayState::Paused;
                self.sample = if forward {
                    (self.sample + step).min(horizon)
                } else {
                    self.sample.saturating_sub(step)
                };
            }
            Action::NextCollision | Action::PrevCollision => {
                self.jump_to_collision(action == Action::NextCollision);
            }
            Action::JumpWorst => self.jump_to_worst(),
            Action::ToggleGhost => {
                self.ghost = !self.ghost;
                self.message = Some(if !self.ghost {
                    "ghost off".to_string()
                } else if self.retimed() {
                    "ghost on: the as-programmed poses, faint, behind the delayed ones".to_string()
                } else {
                    "ghost on: it shows once a delay is applied (t); now both poses coincide"
                        .to_string()
                });
            }
            Action::NextMapPair => self.next_map_pair(),
            Action::NextRobot => {
                let n = self.scenario.robots.len().max(1);
                let next = (self.shown_robot() + 1) % n;
                self.selected_robot = Some(next);
                self.message = Some(format!(
                    "{} selected: its joint angles are shown",
                    crate::report::text::robot_name(&self.scenario, next)
                ));
            }
            Action::Mouse(m) => self.mouse(m),
            Action::Cancel if self.mode == Mode::View => self.close_top(),
            _ => return false,
        }
        true
    }

    /// Esc at the top level: closes the map or chart, then releases the pane focus; never quits.
    fn close_top(&mut self) {
        if self.main_view != MainView::Scene {
            self.main_view = MainView::Scene;
        } else if let Some(id) = self.focus.take() {
            self.message = Some(format!("{} released", id.name()));
        } else {
            self.message = Some("nothing to close; q quits".to_string());
        }
    }

    fn cycle_focus(&mut self, forward: bool) {
        let order = screen::focus_order(self);
        if order.is_empty() {
            return;
        }
        let position = self.focus.and_then(|f| order.iter().position(|p| *p == f));
        let next = match (position, forward) {
            (None, true) => order.first().copied(),
            (None, false) => order.last().copied(),
            (Some(i), true) => order.get(i + 1).copied(),
            (Some(0), false) => None,
            (Some(i), false) => order.get(i - 1).copied(),
        };
        self.focus = next;
        if let Some(id) = next {
            if id != crate::tui::state::PaneId::Summary {
                self.tab_pane = id;
            }
            self.message = Some(format!(
                "{}: ↓↑ scroll · Tab next · Esc releases",
                id.name()
            ));
        } else {
            self.message = Some("no pane focused".to_string());
        }
    }

    fn scroll_focused(&mut self, rows: i32) {
        let Some(id) = self.focus else {
            self.message = Some("Tab picks a pane to scroll".to_string());
            return;
        };
        self.scroll_pane(id, rows);
    }

    fn scroll_pane(&mut self, id: crate::tui::state::PaneId, rows: i32) {
        let max = screen::pane_max_scroll(self, id);
        let current = self.pane_scroll[id.index()].min(max);
        let next = add_clamped(current, rows, max);
        if next == current {
            self.message = Some(if max == 0 {
                format!("all of {} is shown", id.name())
            } else if rows > 0 {
                format!("at the end of {}", id.name())
            } else {
                format!("at the top of {}", id.name())
            });
        }
        self.pane_scroll[id.index()] = next;
    }

    fn jump_to_collision(&mut self, forward: bool) {
        let Some(clearance) = self.timeline() else {
            self.message = Some("still planning; try again in a moment".to_string());
            return;
        };
        let starts: Vec<usize> = intervals(clearance.iter().map(|c| *c < 0.0))
            .into_iter()
            .map(|(a, _)| a)
            .collect();
        let target = if forward {
            starts.iter().copied().find(|&a| a > self.sample)
        } else {
            starts.iter().rev().copied().find(|&a| a < self.sample)
        };
        match target {
            Some(k) => {
                self.play = PlayState::Paused;
                self.sample = k;
            }
            None => {
                self.message = Some(format!(
                    "no collision {} t = {}",
                    if forward { "after" } else { "before" },
                    self.sample_text(self.sample)
                ));
            }
        }
    }

    fn jump_to_worst(&mut self) {
        let Some(clearance) = self.timeline() else {
            self.message = Some("still planning; try again in a moment".to_string());
            return;
        };
        if let Some((k, c)) = clearance
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
        {
            self.play = PlayState::Paused;
            self.sample = k;
            self.message = Some(format!(
                "worst sample: t = {}, clearance {} mm",
                self.sample_text(k),
                crate::kernel::format::format_number(c.round())
            ));
        }
    }

    fn next_map_pair(&mut self) {
        let n = self.scenario.robots.len();
        if n < 3 {
            self.message = Some(format!(
                "the only pair: {} × {}",
                crate::report::text::robot_name(&self.scenario, 0),
                crate::report::text::robot_name(&self.scenario, 1)
            ));
            return;
        }
        let (a, b) = map::map_robots(self);
        let current = (a.min(b), a.max(b));
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect();
        let at = pairs.iter().position(|p| *p == current).unwrap_or(0);
        let (i, j) = pairs[(at + 1) % pairs.len()];
        // B, the delayed axis, is the robot that starts later under the delays in use.
        let delays = self.delays();
        let pair = if delays.of(i) > delays.of(j) || self.delayed_robot() == i {
            (j, i)
        } else {
            (i, j)
        };
        self.map_pair = Some(pair);
        self.message = Some(format!(
            "map: {} × {} (M: next pair)",
            crate::report::text::robot_name(&self.scenario, pair.0),
            crate::report::text::robot_name(&self.scenario, pair.1)
        ));
    }

    fn mouse(&mut self, m: MouseInput) {
        let area = self.area();
        let Some(layout) = screen::screen_layout(area) else {
            return;
        };
        let at = Position::new(m.column, m.row);
        match m.kind {
            MouseKind::Release => self.drag = None,
            MouseKind::Drag => match self.drag {
                Some(Drag::Orbit(x, y)) => {
                    let dx = f64::from(m.column) - f64::from(x);
                    let dy = f64::from(m.row) - f64::from(y);
                    self.camera
                        .orbit(dx * DRAG_DEG_PER_CELL, -dy * DRAG_DEG_PER_CELL * 2.0);
                    self.drag = Some(Drag::Orbit(m.column, m.row));
                }
                Some(Drag::Seek) => {
                    if let Some(k) = timeline::sample_at(self, layout.strip, m.column) {
                        self.sample = k;
                    }
                }
                None => {}
            },
            MouseKind::Press => {
                if layout.strip.contains(at) {
                    if let Some(k) = timeline::sample_at(self, layout.strip, m.column) {
                        self.play = PlayState::Paused;
                        self.sample = k;
                        self.drag = Some(Drag::Seek);
                    }
                } else if layout.view.contains(at) {
                    match self.main_view {
                        MainView::Map => {
                            if let Some((i, j)) = map::cell_at(self, layout.view, at) {
                                self.jump_to_cell(i, j);
                            }
                        }
                        MainView::Scene => self.drag = Some(Drag::Orbit(m.column, m.row)),
                        MainView::Sweep => {}
                    }
                } else if layout.side.contains(at)
                    && !self.form_open
                    && let Some(id) = screen::pane_at(self, at)
                {
                    self.focus = Some(id);
                    if id != crate::tui::state::PaneId::Summary {
                        self.tab_pane = id;
                    }
                }
            }
            MouseKind::WheelUp | MouseKind::WheelDown => {
                let up = m.kind == MouseKind::WheelUp;
                if layout.side.contains(at) {
                    if self.form_open {
                        let action = if up {
                            Action::FieldUp
                        } else {
                            Action::FieldDown
                        };
                        if self.mode == Mode::Edit {
                            self.update_state(action);
                        }
                    } else if let Some(id) = screen::pane_at(self, at) {
                        self.scroll_pane(id, if up { -WHEEL_ROWS } else { WHEEL_ROWS });
                    }
                } else if layout.view.contains(at) && self.main_view == MainView::Scene {
                    self.camera
                        .zoom_by(if up { ZOOM_STEP } else { 1.0 / ZOOM_STEP });
                } else if layout.strip.contains(at) {
                    let horizon = self.horizon();
                    self.play = PlayState::Paused;
                    self.sample = if up {
                        self.sample.saturating_sub(1)
                    } else {
                        (self.sample + 1).min(horizon)
                    };
                }
            }
        }
    }

    /// Shows the map cell (A's sample `i`, B's sample `j`): as a trial delay of B when the
    /// delays are the single delayed robot's, else the nearest sample of the current path.
    fn jump_to_cell(&mut self, i: usize, j: usize) {
        let (a, b) = map::map_robots(self);
        let name = |r: usize| crate::report::text::robot_name(&self.scenario, r);
        let single =
            self.schedule_delays().is_none() && b == self.delayed_robot() && !self.holds_applied();
        if single && i >= j {
            self.shown_plan = crate::tui::state::PlanKind::StartDelay;
            self.plan_chosen = true;
            let d = i - j;
            self.found = Some(Found {
                source: crate::tui::state::DelaySource::MapClick,
                delay: Some(d),
                checks: 0,
            });
            self.delay_applied = true;
            self.play = PlayState::Paused;
            self.sample = i.min(self.horizon());
            self.message = Some(format!(
                "map: {} at sample {i}, {} at {j}: trying delay {d} (e: back to the exact answer)",
                name(a),
                name(b)
            ));
            return;
        }
        let Some(analysis) = self.analysis() else {
            return;
        };
        let tracks = analysis.tracks();
        let plan = self.retiming();
        let durations = crate::plan::retimed::Retiming::durations(tracks);
        let (ta, tb) = (tracks.duration(a), tracks.duration(b));
        let best = (0..=plan.horizon(&durations)).min_by_key(|&k| {
            let la = plan.own_sample(a, k, ta);
            let lb = plan.own_sample(b, k, tb);
            la.abs_diff(i) + lb.abs_diff(j)
        });
        if let Some(k) = best {
            self.play = PlayState::Paused;
            self.sample = k;
            self.message = Some(format!(
                "map: t = {} is where the plan in use comes nearest to {} at {i}, {} at {j}",
                self.sample_text(k),
                name(a),
                name(b)
            ));
        }
    }
}
