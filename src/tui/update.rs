//! The one place the state changes: [`App::update`] takes each [`Action`].
//!
//! - `analysis_jobs`: the analysis and the sweep chart, inline or as jobs.
//! - `prepare`: the results the next frame reads (timeline, certification, map grid, view
//!   fit), made before it is drawn.
//! - `editing`: the form, typed values, moves, saving and quitting.
//! - `plan_actions`: searches, the plan shown, apply and remove.
//! - `nav`: focus, scrolling, the help and the log, jumps in time, the mouse.

mod analysis_jobs;
mod editing;
mod nav;
mod plan_actions;
mod prepare;

use crate::tui::state::{HelpOverlay, Overlay, SPEEDS, start_camera};

use crate::edit::FieldId;
use crate::input::scenario::DelayedRobot;
use crate::tui::action::Action;
use crate::tui::state::{App, MainView, Mode, PlayState, Question};

impl App {
    /// The mode typing and questions return to.
    pub(in crate::tui) fn base_mode(&self) -> Mode {
        if self.form_open {
            Mode::Edit
        } else {
            Mode::View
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
            self.prepare();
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
        self.prepare();
    }

    pub(in crate::tui) fn update_state(&mut self, action: Action) {
        if let Action::Resize(w, h) = action {
            self.size = (w, h);
            return;
        }
        if self.overlay.is_some() && !matches!(action, Action::Tick) {
            // Scrolling and searching stay in the overlay; any other key closes it and does
            // nothing else, so a stray key cannot act unseen.
            let kept = match self.overlay {
                Some(Overlay::Help(_)) => self.help_action(action),
                _ => self.log_action(action),
            };
            if !kept {
                self.overlay = None;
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
                            e.set_text(
                                FieldId::Margin,
                                &crate::kernel::format::format_number(margin),
                            )
                        });
                    } else {
                        self.scenario.margin_mm = margin;
                        self.replan();
                    }
                    self.message = Some(format!(
                        "margin {} mm",
                        crate::kernel::format::format_number(self.scenario.margin_mm)
                    ));
                }
            }
            Action::ToggleHelp => self.overlay = Some(Overlay::Help(HelpOverlay::default())),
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
}
