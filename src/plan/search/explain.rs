//! Why no start delay removes the collisions, in words that name the sample and the pair.

use crate::collision::path::PairPath;
use crate::collision::{PairDistance, Tracks};
use crate::plan::search::DelayProblem;

/// The cause of a plan that no delay up to `max_delay` repairs.
#[derive(Debug, Clone, PartialEq)]
pub enum NoDelayReason {
    /// Two robots that are not delayed collide with each other; delaying a third cannot help.
    OthersCollide {
        /// Global sample of the first collision.
        k: usize,
        /// The pair.
        pair: PairDistance,
    },
    /// A resting robot's end pose lies on the delayed robot's path (the paper's stated limitation).
    EndPoseOnPath {
        /// The robot resting at its end pose.
        resting: usize,
        /// The delayed robot's local sample where it hits that pose.
        sample: usize,
        /// The pair.
        pair: PairDistance,
    },
    /// The delayed robot's start pose lies on another robot's path, so waiting there collides.
    StartPoseOnPath {
        /// The moving robot.
        moving: usize,
        /// Its local sample where it hits the waiting robot.
        sample: usize,
        /// The pair.
        pair: PairDistance,
    },
    /// Every delay is clear at the samples, but not at the instants between them that the
    /// scenario's substeps check.
    BetweenSamples {
        /// The real global time of the first collision at `max_delay`, in samples.
        time: f64,
        /// The pair.
        pair: PairDistance,
    },
    /// Even a delay of `max_delay` collides, for a reason not classified above.
    Other {
        /// Global sample of the first collision at `max_delay`.
        k: usize,
        /// The pair.
        pair: PairDistance,
    },
}

/// Examines the collision at `max_delay` to say why no delay works.
#[must_use]
pub fn explain_no_delay(problem: &DelayProblem<'_>, max_delay: usize) -> Option<NoDelayReason> {
    let tracks = problem.tracks;
    let delayed = problem.delayed_robot;
    let delays = problem.delays(max_delay);
    let (k, pair) = first_collision(tracks, &delays)?;
    let other = if pair.a.robot == delayed {
        pair.b.robot
    } else {
        pair.a.robot
    };
    if pair.a.robot != delayed && pair.b.robot != delayed {
        return Some(NoDelayReason::OthersCollide { k, pair });
    }
    let delayed_sample = tracks.local_sample(delayed, max_delay, k);
    if k >= tracks.duration(other) {
        return Some(NoDelayReason::EndPoseOnPath {
            resting: other,
            sample: delayed_sample,
            pair,
        });
    }
    if k < max_delay {
        return Some(NoDelayReason::StartPoseOnPath {
            moving: other,
            sample: tracks.local_sample(other, 0, k),
            pair,
        });
    }
    Some(NoDelayReason::Other { k, pair })
}

/// [`Tracks::first_collision`] with each pair's path scanned by the SIMD kernel: the same
/// global sample (decisions are exact) and the same pair (measured there by the reference).
pub(crate) fn first_collision(tracks: &Tracks, delays: &[usize]) -> Option<(usize, PairDistance)> {
    let data = tracks;
    let n = tracks.robots();
    let k = (0..n)
        .flat_map(|ra| (ra + 1..n).map(move |rb| (ra, rb)))
        .filter_map(|(ra, rb)| {
            let (da, db) = (
                crate::collision::delays::of(delays, ra),
                crate::collision::delays::of(delays, rb),
            );
            PairPath::new(data, ra, da, rb, db).first_collision(data)
        })
        .min()?;
    tracks.worst_collided_at(delays, k)
}
