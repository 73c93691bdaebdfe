//! Holds at via points: the `holds` section of `plan --json` and its lines in `plan`'s text.

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;

use crate::plan::analysis::Analysis;
use crate::plan::search::holds::HoldsPlan;
use crate::plan::search::priority_holds::HoldsSchedule;
use crate::report::text;

/// Holds at via points: the best plan (for three or more robots, the prioritized schedule
/// with holds), beside the best start delay (schedule) and, for two robots, the idealized
/// bound. Every makespan is in global samples; null means nothing works.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HoldsReport {
    /// The smallest makespan with holds at rest samples.
    pub makespan: Option<usize>,
    /// The smallest makespan with one start delay (either robot), at samples.
    pub start_delay_makespan: Option<usize>,
    /// The idealized optimum (holds at any sample; not executable without deceleration): a
    /// lower bound.
    pub ideal_makespan: Option<usize>,
    /// Each robot's holds and rest samples.
    pub robots: Vec<HoldsRobotReport>,
    /// When nothing works: where the robots block each other, in words.
    pub blocked: Option<String>,
    /// False when the collision map had more cells than the holds search takes (64 M): then
    /// nothing was searched, and a null makespan does not mean that nothing works.
    pub computed: bool,
    /// False when the idealized bound was not computed (the map was too large, or neither
    /// robot has via points and the map has more than 512 × 512 cells: the bound alone would
    /// read every cell); then a null `ideal_makespan` does not mean that nothing works.
    pub ideal_computed: bool,
    /// For three or more robots: the priority order of the schedule with holds (names,
    /// highest first); null for two robots.
    pub order: Option<Vec<String>>,
}

/// One robot in [`HoldsReport`].
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HoldsRobotReport {
    /// Robot name.
    pub name: String,
    /// Its holds, in order.
    pub holds: Vec<HoldReport>,
    /// Every own sample at which it is at rest.
    pub rest_samples: Vec<usize>,
}

/// One hold.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HoldReport {
    /// The via point, from 0 (0 = the start).
    pub via_point: usize,
    /// The robot's own sample at which it is held.
    pub after_sample: usize,
    /// How many samples it is held.
    pub samples: usize,
}

impl HoldReport {
    fn of(h: &crate::plan::search::holds::Hold) -> Self {
        Self {
            via_point: h.via_point,
            after_sample: h.after_sample,
            samples: h.samples,
        }
    }
}

/// The holds of a two-robot analysis (None for three or more robots).
#[must_use]
pub fn holds_of(a: &Analysis) -> Option<&HoldsPlan> {
    a.holds.as_ref()
}

/// The JSON section.
#[must_use]
pub fn holds_report(a: &Analysis) -> Option<HoldsReport> {
    if let Some(h) = &a.holds_schedule {
        return Some(schedule_report(a, h));
    }
    let s = a.scenario();
    let h = holds_of(a)?;
    let rest = [&h.rest_samples.0, &h.rest_samples.1];
    let robots = [h.robots.0, h.robots.1]
        .iter()
        .zip(rest)
        .map(|(&r, rest)| HoldsRobotReport {
            name: text::robot_name(s, r),
            holds: h.holds_of(r).map(HoldReport::of).collect(),
            rest_samples: rest.clone(),
        })
        .collect();
    Some(HoldsReport {
        makespan: h.makespan(),
        start_delay_makespan: h.start_delay.map(|x| x.2),
        ideal_makespan: h.ideal_makespan(),
        robots,
        blocked: h.blocked.as_ref().map(|b| text::holds_blocked(s, b)),
        computed: !h.too_large,
        ideal_computed: h.ideal_computed,
        order: None,
    })
}

/// The JSON section of three or more robots.
fn schedule_report(a: &Analysis, h: &HoldsSchedule) -> HoldsReport {
    let s = a.scenario();
    let robots = h
        .rest_samples
        .iter()
        .enumerate()
        .map(|(r, rest)| HoldsRobotReport {
            name: text::robot_name(s, r),
            holds: h.holds_of(r).map(HoldReport::of).collect(),
            rest_samples: rest.clone(),
        })
        .collect();
    let blocked = h
        .first_blocked
        .as_ref()
        .and_then(|o| o.blocked.as_ref())
        .map(|b| text::holds_schedule_blocked(s, b));
    HoldsReport {
        makespan: h.makespan(),
        start_delay_makespan: schedule_makespan(a),
        ideal_makespan: None,
        robots,
        blocked,
        computed: !h.too_large,
        ideal_computed: false,
        order: h
            .best
            .as_ref()
            .map(|b| b.order.iter().map(|&r| text::robot_name(s, r)).collect()),
    }
}

/// The start-delay schedule's makespan (three or more robots).
fn schedule_makespan(a: &Analysis) -> Option<usize> {
    a.schedule
        .as_ref()
        .and_then(|x| x.best.as_ref())
        .and_then(|b| b.makespan)
}

/// Whether any robot can be held somewhere other than its start and end (the text shows the
/// holds only then: otherwise they are the start delays above).
#[must_use]
pub fn has_via_points(a: &Analysis) -> bool {
    a.scenario()
        .robots
        .iter()
        .any(|r| r.motion.via_points().len() > 2)
}

/// `plan`'s lines on holds.
#[must_use]
pub fn holds_text(a: &Analysis) -> String {
    let mut o = String::new();
    let s = a.scenario();
    if !has_via_points(a) {
        return o;
    }
    if let Some(h) = &a.holds_schedule {
        let _ = writeln!(
            o,
            "{}",
            text::holds_schedule_summary(s, h, schedule_makespan(a))
        );
        for hold in h.best.iter().flat_map(|b| b.holds.iter()) {
            let _ = writeln!(o, "  {}", text::hold(s, hold));
        }
        return o;
    }
    let Some(h) = holds_of(a) else {
        return o;
    };
    let _ = writeln!(o, "{}", text::holds_summary(s, h));
    for hold in &h.holds {
        let _ = writeln!(o, "  {}", text::hold(s, hold));
    }
    o
}
