//! The plan keys: run a search, switch between start delay and holds, apply or remove.

use crate::plan::search::SearchKind;
use crate::tui::state::{App, DelaySource, Found, PlanKind};

impl App {
    /// Shows (and makes applicable) the stored result of search `kind`: every search was
    /// run by the analysis through the one freedom predicate, substeps included.
    pub(in crate::tui) fn run_search(&mut self, kind: SearchKind) {
        let Some(analysis) = self.analysis() else {
            self.message = Some("still planning; try again in a moment".to_string());
            return;
        };
        let (delay, checks) = analysis.found(kind);
        self.shown_plan = PlanKind::StartDelay;
        self.plan_chosen = true;
        let found = Found {
            source: DelaySource::Search(kind),
            delay,
            checks,
        };
        self.message = Some(match found.delay {
            Some(d) => format!(
                "{} search: delay {d} in {} checks",
                found.source.name(),
                found.checks
            ),
            None => format!(
                "{} search: no delay found in {} checks",
                found.source.name(),
                found.checks
            ),
        });
        self.found = Some(found);
        self.sample = self.sample.min(self.horizon());
    }

    /// Switches the plan shown (and applied, when one is) between the start delay and holds.
    pub(in crate::tui) fn switch_plan(&mut self) {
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
    pub(in crate::tui) fn holds_to_waits(&mut self) {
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

    pub(in crate::tui) fn toggle_delay(&mut self) {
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
}
