//! The results the next frame reads, made before it is drawn: the clearance timeline of the
//! plan in use, the certification of its delays, the collision map's grid, and the 3-D view's
//! fit. Inline with [`Runner::Inline`] (tests, `workcell render`); the certification and the
//! grid as [`Job`]s otherwise, picked up by [`App::poll_results`].

use std::sync::Arc;

use crate::draw::projection::Viewport;
use crate::tui::jobs::{Job, Poll, Progress};
use crate::tui::layout::map::grid_key;
use crate::tui::layout::screen::{scene_inner, screen_layout};
use crate::tui::state::map_grid::compute_grid;
use crate::tui::state::{App, MainView, Runner};

impl App {
    /// Makes every result the next frame reads for the state as it is now. Called after each
    /// action and by the event loop before each draw; cheap when nothing changed.
    pub fn prepare(&mut self) {
        self.prepare_timeline();
        self.prepare_certification();
        self.prepare_map();
        self.prepare_view_fit();
    }

    /// The clearance timeline of the retiming in use.
    fn prepare_timeline(&mut self) {
        let Some(planned) = &self.planned else {
            self.results.timeline = None;
            return;
        };
        if self.results.programmed_timeline.is_none() {
            let none = crate::collision::delays::Delays::none(self.scenario.robots.len());
            self.results.programmed_timeline = Some(planned.analysis.timeline(&none));
        }
        let retiming = self.retiming();
        if self
            .results
            .timeline
            .as_ref()
            .is_some_and(|(r, _)| *r == retiming)
        {
            return;
        }
        let analysis = Arc::clone(&planned.analysis);
        let timeline = if self.holds_applied() {
            Arc::new(retiming.clearances(analysis.tracks()))
        } else {
            analysis.timeline(&self.delays())
        };
        self.results.timeline = Some((retiming, timeline));
    }

    /// The certification of the start delays in use, when the analysis did not store it.
    fn prepare_certification(&mut self) {
        let Some(planned) = &self.planned else {
            self.results.pending_certification = None;
            return;
        };
        let delays = self.delays();
        if self.holds_applied() || planned.analysis.stored_certification(&delays).is_some() {
            self.results.pending_certification = None;
            return;
        }
        if self
            .results
            .certification
            .as_ref()
            .is_some_and(|(d, _)| *d == delays)
        {
            self.results.pending_certification = None;
            return;
        }
        if self
            .results
            .pending_certification
            .as_ref()
            .is_some_and(|(d, _)| *d == delays)
        {
            return;
        }
        let analysis = Arc::clone(&planned.analysis);
        match self.runner {
            Runner::Inline => {
                self.results.pending_certification = None;
                let c = analysis.certification_of(&delays);
                self.results.certification = Some((delays, c));
            }
            Runner::Background => {
                let job_delays = delays.clone();
                self.results.pending_certification = Some((
                    delays,
                    Job::spawn(move |_| Some(analysis.certification_of(&job_delays))),
                ));
            }
        }
    }

    /// The collision map's grid for the pair and size the map view shows.
    fn prepare_map(&mut self) {
        if self.main_view != MainView::Map {
            self.results.pending_map = None;
            return;
        }
        let Some(layout) = screen_layout(self.area()) else {
            return;
        };
        let Some(key) = grid_key(self, layout.view) else {
            return;
        };
        if self.results.map_grid.as_ref().is_some_and(|g| g.key == key) {
            self.results.pending_map = None;
            return;
        }
        if self
            .results
            .pending_map
            .as_ref()
            .is_some_and(|(k, _)| *k == key)
        {
            return;
        }
        match self.runner {
            Runner::Inline => {
                self.results.pending_map = None;
                let grid = compute_grid(&key, &Progress::default());
                self.results.map_grid = grid.map(Arc::new);
            }
            Runner::Background => {
                let job_key = key.clone();
                self.results.pending_map = Some((
                    key,
                    Job::spawn(move |progress| compute_grid(&job_key, progress)),
                ));
            }
        }
    }

    /// The 3-D view's fit to the robots, for the direction and the viewport drawn.
    fn prepare_view_fit(&mut self) {
        if self.main_view != MainView::Scene {
            return;
        }
        let Some(planned) = &self.planned else {
            return;
        };
        let Some(inner) = screen_layout(self.area()).map(|l| scene_inner(l.view)) else {
            return;
        };
        let (dx, dy) = self.marker.dots_per_cell();
        let vp = Viewport::from_cells(inner.width, inner.height, dx, dy);
        let key = self.view_fit_key(&vp);
        if self
            .results
            .view_fit
            .as_ref()
            .is_some_and(|(k, _)| *k == key)
        {
            return;
        }
        let fit =
            crate::draw::scene::view_fit(&self.camera, &vp, &planned.bounds, &planned.fit_points);
        self.results.view_fit = Some((key, fit));
    }

    /// Picks up a finished certification or map grid. Returns whether one arrived.
    pub(in crate::tui) fn poll_results(&mut self) -> bool {
        let mut changed = false;
        if let Some((_, job)) = &self.results.pending_map {
            match job.poll() {
                Poll::Pending => {}
                Poll::Done(grid) => {
                    self.results.map_grid = Some(Arc::new(grid));
                    self.results.pending_map = None;
                    changed = true;
                }
                Poll::Failed => self.results.pending_map = None,
            }
        }
        if let Some((delays, job)) = &self.results.pending_certification {
            match job.poll() {
                Poll::Pending => {}
                Poll::Done(c) => {
                    self.results.certification = Some((delays.clone(), c));
                    self.results.pending_certification = None;
                    changed = true;
                }
                Poll::Failed => self.results.pending_certification = None,
            }
        }
        changed
    }
}
