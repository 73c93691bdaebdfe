//! What the state says about the plan: the delays and holds in use, what `t` offers, the
//! retiming, and the results the analysis and its jobs delivered.

use std::sync::Arc;

use crate::collision::delays::Delays;
use crate::plan::analysis::Analysis;
use crate::plan::certify::Certification;
use crate::plan::retimed::Retiming;
use crate::plan::search::holds::{Hold, HoldsPlan};
use crate::plan::search::priority_holds::HoldsSchedule;
use crate::tui::state::{App, Found, PlanKind};

impl App {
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

    /// The certification of the delays in use now: the analysis's stored one, or the one
    /// made for these delays by [`App::prepare`] (None until it has arrived, and while the
    /// holds are applied: the certifier bounds start delays only).
    #[must_use]
    pub fn certification(&self) -> Option<&Certification> {
        if self.holds_applied() {
            return None;
        }
        let analysis = self.analysis()?;
        let delays = self.delays();
        if let Some(c) = analysis.stored_certification(&delays) {
            return Some(c);
        }
        self.results
            .certification
            .as_ref()
            .filter(|(d, _)| *d == delays)
            .map(|(_, c)| c)
    }

    /// Whether the certification of the delays in use is being computed.
    #[must_use]
    pub fn certifying(&self) -> bool {
        self.results.pending_certification.is_some()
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

    /// The smallest clearance over robot pairs at each global sample of the plan in use, as
    /// made for the retiming in use (None until it has been made).
    #[must_use]
    pub fn timeline(&self) -> Option<Arc<Vec<f64>>> {
        self.analysis()?;
        let retiming = self.retiming();
        self.results
            .timeline
            .as_ref()
            .filter(|(r, _)| *r == retiming)
            .map(|(_, t)| Arc::clone(t))
    }

    /// The smallest clearance at each global sample of the plan as programmed (None until
    /// it has been made).
    #[must_use]
    pub fn programmed_timeline(&self) -> Option<Arc<Vec<f64>>> {
        self.analysis()?;
        self.results.programmed_timeline.clone()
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

    /// Whether the hint bar offers `H` (and the search pane shows the holds): the holds are
    /// shown, they hold a robot somewhere other than at its start (where a start delay would
    /// do), or one of two robots has via points between its start and end.
    #[must_use]
    pub fn holds_worth_a_key(&self) -> bool {
        self.shown_plan == PlanKind::Holds
            || self.holds_list().iter().any(|x| x.via_point > 0)
            || (self.scenario.robots.len() >= 2
                && self
                    .scenario
                    .robots
                    .iter()
                    .any(|r| r.motion.via_points().len() > 2))
    }
}
