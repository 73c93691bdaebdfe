//! The smallest clearance over every robot pair at every global sample of a plan, fast.
//!
//! [`Tracks::clearance_timeline`] is the scalar reference (one `axis_distance` per volume pair
//! per sample); this runs the SIMD kernel over each pair's path instead, eight samples a call,
//! and asks the reference only where a value is within the decision band of zero, so every
//! sign (collides or not) is the reference's and every value is within the band of it.

use crate::collision::Tracks;
use crate::collision::delays;
use crate::collision::path::PairPath;

/// The minimum clearance over robot pairs at each global sample `0..=horizon` under `delays`
/// (by robot; missing ones are 0), mm; +∞ with fewer than two robots.
#[must_use]
pub fn clearance_timeline(tracks: &Tracks, delays: &[usize]) -> Vec<f64> {
    let n = tracks.robots();
    let horizon = tracks.horizon(delays);
    let mut out = vec![f64::INFINITY; horizon.saturating_add(1)];
    for ra in 0..n {
        for rb in ra + 1..n {
            let path = PairPath::new(
                tracks,
                ra,
                delays::of(delays, ra),
                rb,
                delays::of(delays, rb),
            );
            let pair = path.clearances(tracks);
            // Past this pair's own horizon both rest: its last value holds.
            let last = pair.last().copied().unwrap_or(f64::INFINITY);
            for (k, slot) in out.iter_mut().enumerate() {
                let c = pair.get(k).copied().unwrap_or(last);
                *slot = slot.min(c);
            }
        }
    }
    out
}
