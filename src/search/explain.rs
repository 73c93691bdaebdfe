//! Why no start delay removes the collisions, in words that name the sample and the pair.

use crate::collision::path::PairPath;
use crate::collision::{PairDistance, Tracks};
use crate::scenario::Scenario;
use crate::search::DelayProblem;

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
fn first_collision(tracks: &Tracks, delays: &[usize]) -> Option<(usize, PairDistance)> {
    let data = tracks.data();
    let n = tracks.robots();
    let k = (0..n)
        .flat_map(|ra| (ra + 1..n).map(move |rb| (ra, rb)))
        .filter_map(|(ra, rb)| {
            let da = delays.get(ra).copied().unwrap_or(0);
            let db = delays.get(rb).copied().unwrap_or(0);
            PairPath::new(data, ra, da, rb, db).first_collision(data)
        })
        .min()?;
    tracks.worst_collided_at(delays, k)
}

impl NoDelayReason {
    /// A plain sentence for the user, with 1-based robot names from `scenario`.
    #[must_use]
    pub fn describe(&self, scenario: &Scenario, delayed_robot: usize, max_delay: usize) -> String {
        let name = |r: usize| {
            scenario
                .robots
                .get(r)
                .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
        };
        let vol = |id: crate::collision::VolumeId| {
            scenario
                .robots
                .get(id.robot)
                .and_then(|r| r.model.volumes.get(id.volume))
                .map_or_else(|| format!("volume {}", id.volume + 1), |v| v.name.clone())
        };
        let pair_text = |p: &PairDistance| {
            format!(
                "{} {} vs {} {} ({:.1} mm apart, threshold {:.1} mm)",
                name(p.a.robot),
                vol(p.a),
                name(p.b.robot),
                vol(p.b),
                p.distance_mm,
                p.threshold_mm
            )
        };
        let delayed = name(delayed_robot);
        match self {
            Self::OthersCollide { k, pair } => format!(
                "no delay of {delayed} works: robots that are not delayed collide with each other at sample {k}: {}",
                pair_text(pair)
            ),
            Self::EndPoseOnPath {
                resting,
                sample,
                pair,
            } => format!(
                "no delay of {delayed} up to {max_delay} works: {}'s end pose lies on {delayed}'s path \
                 (at {delayed}'s sample {sample}): {}",
                name(*resting),
                pair_text(pair)
            ),
            Self::StartPoseOnPath {
                moving,
                sample,
                pair,
            } => format!(
                "no delay of {delayed} up to {max_delay} works: {delayed}'s start pose lies on {}'s path \
                 (at its sample {sample}), so waiting there collides: {}",
                name(*moving),
                pair_text(pair)
            ),
            Self::Other { k, pair } => format!(
                "no delay of {delayed} up to {max_delay} works: at that delay it still collides at sample {k}: {}",
                pair_text(pair)
            ),
        }
    }
}
