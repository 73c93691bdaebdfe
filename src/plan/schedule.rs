//! The rewritten schedule (the paper's Fig. 3.7 and Table 4): every robot's motion shifted by
//! its start delay. The delayed robot runs over `d ≤ t ≤ T + d`; its words (each joint's
//! polynomial in `(t − d)`, as the paper prints it) are the report layer's (`report::programme`).

use crate::input::motion::Motion;
use crate::input::scenario::Scenario;

/// One robot's line in the rewritten schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledRobot {
    /// Robot name.
    pub name: String,
    /// Start delay, samples.
    pub delay: usize,
    /// First global sample of its motion (= delay).
    pub from: usize,
    /// Last global sample of its motion (= delay + its T).
    pub to: usize,
    /// The motion, unchanged (its time is shifted by `delay`).
    pub motion: Motion,
}

/// The schedule of every robot with the given per-robot delays.
#[must_use]
pub fn schedule(scenario: &Scenario, delays: &[usize]) -> Vec<ScheduledRobot> {
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let delay = delays.get(r).copied().unwrap_or(0);
            ScheduledRobot {
                name: robot.name.clone(),
                delay,
                from: delay,
                to: delay.saturating_add(robot.motion.duration()),
                motion: robot.motion.clone(),
            }
        })
        .collect()
}
