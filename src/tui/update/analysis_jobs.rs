//! Long work started and picked up: the analysis, the sweep chart.

use std::sync::Arc;
use std::time::Duration;

use crate::plan::analysis::Analysis;
use crate::tui::jobs::{Job, Poll};
use crate::tui::state::{App, Found, MainView, PlanKind, Planned, Runner, SWEEP_RANGE_MM};

impl App {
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
    pub(in crate::tui) fn reusable(&self) -> Option<crate::plan::analysis::Reuse> {
        self.last_analysis
            .as_deref()
            .and_then(|a| Analysis::reusable(a, &self.scenario))
    }

    /// Computes the sweep chart's rows for the current scenario (inline, or as a job).
    pub(in crate::tui) fn compute_sweep(&mut self) {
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
    pub(in crate::tui) fn install(&mut self, planned: Planned) {
        self.sweep = None;
        self.pending_sweep = None;
        let (delay, checks) = planned
            .analysis
            .found(crate::plan::search::SearchKind::Exact);
        self.found = Some(Found {
            source: crate::tui::state::DelaySource::Search(crate::plan::search::SearchKind::Exact),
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
        self.results = crate::tui::state::Results::default();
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
}
