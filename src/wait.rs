//! Which robot should wait: plan with each robot delayed and take the smaller delay.

use crate::collision::Tracks;
use crate::scenario::Scenario;
use crate::search::{DelayProblem, exact_search};

/// Each robot's minimal free delay (exact) when it alone waits, by robot index.
#[must_use]
pub fn minimal_delays(tracks: &Tracks, max_delay: usize) -> Vec<Option<usize>> {
    (0..tracks.robots())
        .map(|r| {
            exact_search(
                &DelayProblem {
                    tracks,
                    delayed_robot: r,
                },
                max_delay,
            )
            .delay
        })
        .collect()
}

/// The robot whose wait is shortest; "no delay works" loses to any delay, and ties go to the
/// later robot (the paper delays robot 2).
#[must_use]
pub fn best_waiting_robot(delays: &[Option<usize>]) -> Option<usize> {
    delays
        .iter()
        .enumerate()
        .filter_map(|(r, d)| d.map(|d| (r, d)))
        .min_by(|(ra, da), (rb, db)| da.cmp(db).then(rb.cmp(ra)))
        .map(|(r, _)| r)
}

/// Sets the delayed robot when the scenario leaves the choice to the planner.
///
/// A scenario that names its delayed robot keeps it. Returns whether the robot was chosen here.
pub fn choose_waiting_robot(scenario: &mut Scenario, tracks: &Tracks) -> bool {
    if !scenario.choose_waiting_robot {
        return false;
    }
    if let Some(r) = best_waiting_robot(&minimal_delays(tracks, scenario.max_delay)) {
        scenario.delayed_robot = r;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shorter_wait_wins_and_ties_go_to_the_later_robot() {
        assert_eq!(best_waiting_robot(&[Some(10), Some(15)]), Some(0));
        assert_eq!(best_waiting_robot(&[Some(7), Some(7)]), Some(1));
        assert_eq!(best_waiting_robot(&[None, Some(40)]), Some(1));
        assert_eq!(best_waiting_robot(&[None, None]), None);
    }
}
