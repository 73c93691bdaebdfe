//! Which robot should wait, when the scenario leaves it open: the one whose minimal free
//! delay is smallest.

/// The robot whose wait is shortest, from each robot's minimal free delay (by index); "no
/// delay works" loses to any delay, and ties go to the later robot (the paper delays robot 2).
#[must_use]
pub fn best_waiting_robot(delays: &[Option<usize>]) -> Option<usize> {
    delays
        .iter()
        .enumerate()
        .filter_map(|(r, d)| d.map(|d| (r, d)))
        .min_by(|(ra, da), (rb, db)| da.cmp(db).then(rb.cmp(ra)))
        .map(|(r, _)| r)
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
