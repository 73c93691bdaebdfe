//! What `plan` and `check` conclude: the verdict, its exit status, and its words.

use schemars::JsonSchema;
use serde::Serialize;

use crate::plan::analysis::Analysis;
use crate::plan::search::holds::HoldsPlan;
use crate::plan::search::priority_holds::HoldsSchedule;
use crate::report::text::{self, robot_name};

/// What `plan` and `check` conclude, as their exit status says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Exit 0: collision-free as programmed.
    CollisionFree,
    /// Exit 3: collides as programmed; a start delay (or, for three or more robots, the
    /// prioritized schedule) removes every collision.
    DelayFixes,
    /// Exit 4: collides as programmed, and no delay up to `max_delay` (nor any schedule) helps,
    /// nor do holds at via points.
    NothingWorks,
    /// Exit 5: collides as programmed; no start delay (nor start-delay schedule) helps, but
    /// holds at via points past the start do (checked at the samples; never with
    /// `--certified`).
    HoldsFix,
}

impl Verdict {
    /// The verdict of an analysis; with `certified`, "collision-free" also needs the plan
    /// certified clear between samples, and a fix needs a certified delay.
    #[must_use]
    pub fn of(a: &Analysis, certified: bool) -> Self {
        let clear = a.as_programmed.collision_free
            && (!certified || a.certification.as_programmed.certified_clear);
        if clear {
            return Self::CollisionFree;
        }
        let fixed = if certified {
            a.certified_delay.is_some()
                || a.certification
                    .with_schedule
                    .as_ref()
                    .is_some_and(|c| c.certified_clear)
        } else {
            a.exact.delay.is_some() || a.schedule_delays().is_some()
        };
        // Holds fix it when their plan waits at a via point past the start (holds only at the
        // start are start delays, which the verdict above already weighed).
        let past_start = |h: &crate::plan::search::holds::Hold| h.via_point > 0;
        let holds_fix = a
            .holds
            .as_ref()
            .is_some_and(|h| h.makespan().is_some() && h.holds.iter().any(past_start))
            || a.holds_schedule.as_ref().is_some_and(|h| {
                h.makespan().is_some() && h.best.iter().flat_map(|b| b.holds.iter()).any(past_start)
            });
        if fixed {
            Self::DelayFixes
        } else if holds_fix && !certified {
            Self::HoldsFix
        } else {
            Self::NothingWorks
        }
    }

    /// The process exit status for this verdict.
    #[must_use]
    pub fn exit_code(self) -> u8 {
        match self {
            Self::CollisionFree => 0,
            Self::DelayFixes => 3,
            Self::NothingWorks => 4,
            Self::HoldsFix => 5,
        }
    }
}

/// The verdict in words, with the delay that fixes it.
#[must_use]
pub fn verdict_text(a: &Analysis, v: Verdict) -> String {
    match v {
        Verdict::CollisionFree => "collision-free as programmed".to_string(),
        Verdict::DelayFixes => match (a.schedule_delays(), a.exact.delay) {
            (Some(d), _) if a.scenario().robots.len() >= 3 => format!(
                "collides as programmed; the prioritized schedule fixes it (delays {})",
                d.as_slice()
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("/")
            ),
            (_, Some(d)) => format!(
                "collides as programmed; delaying {} by {} fixes it",
                robot_name(a.scenario(), a.delayed_robot()),
                text::samples_with_seconds(a.scenario(), d)
            ),
            _ => "collides as programmed; a delay fixes it".to_string(),
        },
        Verdict::NothingWorks => format!(
            "collides as programmed, and no delay up to {}{} works",
            a.max_delay(),
            text::seconds(a.scenario(), a.max_delay())
        ),
        Verdict::HoldsFix => {
            let m = a
                .holds
                .as_ref()
                .and_then(HoldsPlan::makespan)
                .or_else(|| a.holds_schedule.as_ref().and_then(HoldsSchedule::makespan))
                .unwrap_or(0);
            format!(
                "collides as programmed; no delay up to {}{} works, but holds at via points do \
                 (makespan {})",
                a.max_delay(),
                crate::report::text::seconds(a.scenario(), a.max_delay()),
                crate::report::text::samples_with_seconds(a.scenario(), m)
            )
        }
    }
}
