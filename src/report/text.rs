//! Words for the user: every typed result of the core turned into a sentence, in one place.
//!
//! The core returns values ([`NoDelayReason`], [`HeuristicWarning`], [`Blocked`],
//! [`Certification`], [`RangeWarning`], …); the terminal app and the commands show them
//! through these functions, so a message reads the same everywhere. Numbers are formatted by
//! [`format_number`] and intervals by [`format_intervals`], with one range syntax, `a..=b`
//! (both ends included), everywhere.

use crate::collision::{PairDistance, VolumeId};
use crate::input::scenario::{RangeWarning, Scenario};
use crate::kernel::format::format_number;
use crate::plan::analysis::AsProgrammed;
use crate::plan::certify::Certification;
use crate::plan::search::NoDelayReason;
use crate::plan::search::heuristic::{FreeShape, HeuristicWarning};
use crate::plan::search::priority::{BlockCause, Blocked, OrderResult, ScheduleNote};

/// The one range syntax: both ends included.
pub const RANGE: &str = "..=";

/// Closed intervals as text, `2, 5..=9` style.
#[must_use]
pub fn format_intervals(intervals: &[(usize, usize)]) -> String {
    let parts: Vec<String> = intervals
        .iter()
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}{RANGE}{b}")
            }
        })
        .collect();
    parts.join(", ")
}

/// A delay, or "none found".
#[must_use]
pub fn delay_or_none(d: Option<usize>) -> String {
    d.map_or_else(|| "none found".to_string(), |d| d.to_string())
}

/// " (0.38 s)" after a sample count or index when the scenario has a sampling period, else
/// nothing.
#[must_use]
pub fn seconds(s: &Scenario, n: usize) -> String {
    s.period_s.map_or_else(String::new, |p| {
        format!(
            " ({} s)",
            format_number((crate::input::motion::to_f64(n) * p * 1e6).round() / 1e6)
        )
    })
}

/// A delay found, with its seconds when the scenario has a sampling period, or "none found".
#[must_use]
pub fn delay_or_none_in(s: &Scenario, d: Option<usize>) -> String {
    d.map_or_else(
        || "none found".to_string(),
        |d| format!("{d}{}", seconds(s, d)),
    )
}

/// A robot's name, or "robot N" (1-based) when the scenario has no such robot.
#[must_use]
pub fn robot_name(s: &Scenario, r: usize) -> String {
    s.robots
        .get(r)
        .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
}

/// A volume's own name ("links 3-4"), or "volume N".
#[must_use]
pub fn volume_name(s: &Scenario, id: VolumeId) -> String {
    s.robots
        .get(id.robot)
        .and_then(|r| r.model.volumes.get(id.volume))
        .map_or_else(|| format!("volume {}", id.volume + 1), |v| v.name.clone())
}

/// "robot 1 links 3-4".
#[must_use]
pub fn volume_label(s: &Scenario, id: VolumeId) -> String {
    format!("{} {}", robot_name(s, id.robot), volume_name(s, id))
}

/// A volume's short name: "L3-4" for "links 3-4", else its own name.
#[must_use]
pub fn volume_abbrev(s: &Scenario, id: VolumeId) -> String {
    s.robots
        .get(id.robot)
        .and_then(|r| r.model.volumes.get(id.volume))
        .map_or_else(
            || format!("v{}", id.volume + 1),
            |v| v.name.replace("links ", "L"),
        )
}

/// "left/L3-4": the robot's name and the volume's short name, for tables (the robot by name,
/// so that no number can be read as a robot's and a volume's at once).
#[must_use]
pub fn volume_short(s: &Scenario, id: VolumeId) -> String {
    format!("{}/{}", robot_name(s, id.robot), volume_abbrev(s, id))
}

/// A priority order and its delays by robot name: ("robot 2 > robot 1 > robot 3",
/// "robot 2 0, robot 1 5, robot 3 11"), each robot's delay listed in the order's order;
/// `-` for a robot that could not be scheduled.
#[must_use]
pub fn order_and_delays(
    s: &Scenario,
    order: &[usize],
    delays: &[Option<usize>],
) -> (String, String) {
    let names = order
        .iter()
        .map(|&r| robot_name(s, r))
        .collect::<Vec<_>>()
        .join(" > ");
    let delays = order
        .iter()
        .map(|&r| {
            let d = delays
                .get(r)
                .copied()
                .flatten()
                .map_or_else(|| "-".to_string(), |d| format!("{d}{}", seconds(s, d)));
            format!("{} {d}", robot_name(s, r))
        })
        .collect::<Vec<_>>()
        .join(", ");
    (names, delays)
}

/// Most decimals [`telling`] widens to: enough to tell apart any two distinct doubles within
/// the coordinate limit (±100 m).
const MOST_DECIMALS: usize = 17;

/// `x` with `decimals` decimals, negative zero written as zero (`-0.04` at one decimal is
/// `0.0`, not `-0.0`).
fn fixed(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// `a` and `b` written with one decimal, or with as many more as it takes for them to read
/// differently when they differ: a collision 369.74 mm apart against a threshold of
/// 369.75 mm reads "369.74 mm apart, threshold 369.75 mm", never "369.7 … 369.7". The one
/// rule for numbers printed side by side, so that rounding never hides what they show.
#[must_use]
pub fn telling(a: f64, b: f64) -> (String, String) {
    let decimals = if a == b || !a.is_finite() || !b.is_finite() {
        1
    } else {
        (1..=MOST_DECIMALS)
            .find(|&d| fixed(a, d) != fixed(b, d))
            .unwrap_or(MOST_DECIMALS)
    };
    (fixed(a, decimals), fixed(b, decimals))
}

/// `x` (a clearance) with one decimal, or as many as it takes to show its sign against zero.
fn clearance(x: f64) -> String {
    telling(x, 0.0).0
}

/// "robot 1 links 3-4 vs robot 2 links 5-6 (12.0 mm apart, threshold 292.9 mm)", with the
/// digits that tell the two numbers apart ([`telling`]).
#[must_use]
pub fn pair_text(s: &Scenario, p: &PairDistance) -> String {
    let (distance, threshold) = telling(p.distance_mm, p.threshold_mm);
    format!(
        "{} vs {} ({distance} mm apart, threshold {threshold} mm)",
        volume_label(s, p.a),
        volume_label(s, p.b),
    )
}

/// The plan as programmed (no delay), in one line: "as programmed: collision-free; min
/// clearance 12.3 mm at sample 25 (left links 3-4 vs right links 5-6)", "as programmed:
/// COLLIDES; …", or "as programmed: collision-free (no volume pairs)". The one wording of it,
/// for `plan` and the app alike.
#[must_use]
pub fn as_programmed(s: &Scenario, p: &AsProgrammed) -> String {
    match p.worst {
        Some((k, pair)) => {
            let state = if p.collision_free {
                "collision-free"
            } else {
                "COLLIDES"
            };
            format!(
                "as programmed: {state}; min clearance {} mm at sample {k}{} ({} vs {})",
                clearance(p.min_clearance_mm()),
                seconds(s, k),
                volume_label(s, pair.a),
                volume_label(s, pair.b)
            )
        }
        None => "as programmed: collision-free (no volume pairs)".to_string(),
    }
}

/// A joint value outside its range, with 1-based robot and joint numbers; loud when the
/// joint runs away by more than a turn.
#[must_use]
pub fn range_warning(s: &Scenario, w: &RangeWarning) -> String {
    let name = robot_name(s, w.robot);
    let j = w.joint + 1;
    let first = format!(
        "{name}: θ{j} = {} at sample {} is outside its range {}{RANGE}{}",
        format_number((w.value_deg * 100.0).round() / 100.0),
        w.sample,
        format_number(w.range_deg[0]),
        format_number(w.range_deg[1])
    );
    if w.runaway() {
        format!(
            "{first}; RUNAWAY: it goes {}° beyond the range (more than a full turn) at sample \
             {}; the motion is not what a real arm can do (a polynomial evaluated far past the \
             duration it was fitted for?)",
            format_number(w.worst_excess_deg.round()),
            w.worst_sample
        )
    } else {
        first
    }
}

/// Why no delay of the delayed robot works.
#[must_use]
pub fn no_delay_reason(
    s: &Scenario,
    reason: &NoDelayReason,
    delayed_robot: usize,
    max_delay: usize,
) -> String {
    let delayed = robot_name(s, delayed_robot);
    let max_delay_s = seconds(s, max_delay);
    match reason {
        NoDelayReason::OthersCollide { k, pair } => format!(
            "no delay of {delayed} works: robots that are not delayed collide with each other at sample {k}{}: {}",
            seconds(s, *k),
            pair_text(s, pair)
        ),
        NoDelayReason::EndPoseOnPath {
            resting,
            sample,
            pair,
        } => format!(
            "no delay of {delayed} up to {max_delay}{max_delay_s} works: {}'s end pose lies on {delayed}'s path \
             (at {delayed}'s sample {sample}{}): {}",
            robot_name(s, *resting),
            seconds(s, *sample),
            pair_text(s, pair)
        ),
        NoDelayReason::StartPoseOnPath {
            moving,
            sample,
            pair,
        } => format!(
            "no delay of {delayed} up to {max_delay}{max_delay_s} works: {delayed}'s start pose lies on {}'s path \
             (at its sample {sample}{}), so waiting there collides: {}",
            robot_name(s, *moving),
            seconds(s, *sample),
            pair_text(s, pair)
        ),
        NoDelayReason::BetweenSamples { time, pair } => format!(
            "no delay of {delayed} up to {max_delay}{max_delay_s} works between samples: at that delay it is \
             clear at every sample but collides at t = {}: {}",
            format_number((time * 1000.0).round() / 1000.0),
            pair_text(s, pair)
        ),
        NoDelayReason::Other { k, pair } => format!(
            "no delay of {delayed} up to {max_delay}{max_delay_s} works: at that delay it still collides at sample {k}{}: {}",
            seconds(s, *k),
            pair_text(s, pair)
        ),
    }
}

/// Why an analysis refuses its scenario.
#[must_use]
pub fn refusal(s: &Scenario, r: &crate::plan::analysis::Refusal) -> String {
    match *r {
        crate::plan::analysis::Refusal::TooIrregular { budget } => format!(
            "the motions move the arms so far between samples that the exact check would have \
             to decide more than {budget} sample pairs one by one (T = {} samples{}); use \
             fewer samples, smoother motions, or fewer substeps",
            s.samples,
            if s.substeps > 0 {
                format!(", {} substeps", s.substeps)
            } else {
                String::new()
            }
        ),
    }
}

/// Why the heuristic's answer is not to be trusted.
#[must_use]
pub fn heuristic_warning(w: &HeuristicWarning) -> String {
    match *w {
        HeuristicWarning::BeyondMaxDelay {
            heuristic,
            max_delay,
            exact,
        } => {
            let truth = exact.map_or_else(
                || format!("no delay up to max_delay {max_delay} is free"),
                |d| format!("the minimum is {d}"),
            );
            format!(
                "heuristic answered {heuristic}, beyond max_delay {max_delay} where the exact search does not look; {truth}"
            )
        }
        HeuristicWarning::Disagrees {
            heuristic,
            exact,
            shape,
            max_delay,
        } => {
            let shape = match shape {
                FreeShape::NoneFree => format!("no delay up to max_delay {max_delay} is free"),
                FreeShape::SteppedOverStart => {
                    "the free delays form one interval, but integer halving stepped over its start"
                        .to_string()
                }
                FreeShape::EndsEarly { from, to } => format!(
                    "the free delays form one interval {from}{RANGE}{to} that ends before max_delay, so halving can land beyond it"
                ),
                FreeShape::Separate { count } => format!(
                    "the free delays form {count} separate intervals, which the halving search assumes away"
                ),
            };
            let found = heuristic.map_or_else(|| "no delay".to_string(), |d| format!("{d}"));
            let truth = exact.map_or_else(
                || "no delay works".to_string(),
                |d| format!("the minimum is {d}"),
            );
            format!("heuristic answered {found} but {truth}: {shape}")
        }
    }
}

/// One sentence on a certification: which verdict holds, and where it is tightest.
#[must_use]
pub fn certification(s: &Scenario, c: &Certification) -> String {
    let place = c.worst.map_or_else(String::new, |(k, a, b)| {
        format!(
            " between samples {k} and {} ({} vs {})",
            k + 1,
            volume_label(s, a),
            volume_label(s, b)
        )
    });
    if c.certified_clear {
        format!(
            "certified clear: no collision at any instant; the clearance bound is tightest \
             at {} mm{place}",
            clearance(c.worst_bound_mm)
        )
    } else if c.clear_at_samples {
        format!(
            "clear at samples only: the bound on the clearance drops to {} mm{place}, \
             so a collision between samples is not ruled out",
            clearance(c.worst_bound_mm)
        )
    } else {
        format!(
            "collides at samples (clearance {} mm)",
            clearance(c.min_clearance_at_samples_mm)
        )
    }
}

/// Why a priority order cannot be scheduled.
#[must_use]
pub fn blocked(s: &Scenario, b: &Blocked) -> String {
    match b {
        Blocked::NotAPermutation { order, robots } => format!(
            "the order {order:?} does not list each of the {robots} robots (0-based) exactly once"
        ),
        Blocked::NoDelay {
            robot,
            by,
            at,
            max_delay,
        } => {
            let name_r = robot_name(s, *robot);
            let names = by
                .iter()
                .map(|&r| robot_name(s, r))
                .collect::<Vec<_>>()
                .join(", ");
            let tail = format!(
                "no delay of {name_r} in 0{RANGE}{max_delay} keeps it clear of the robots scheduled before it \
                 (it collides with {names})"
            );
            let Some(at) = at else {
                return tail;
            };
            let name_s = robot_name(s, at.other);
            let reason = match at.cause {
                BlockCause::EndPosesCollide => {
                    format!("the end poses of {name_r} and {name_s} collide, so no delay can help")
                }
                BlockCause::StartMeetsEnd => {
                    format!("{name_r}'s start pose collides with {name_s}'s end pose")
                }
                BlockCause::EndPoseOnPath => format!(
                    "{name_s}'s end pose lies on {name_r}'s path (at {name_r}'s sample {}{})",
                    at.own_sample,
                    seconds(s, at.own_sample)
                ),
                BlockCause::StartPoseOnPath => format!(
                    "{name_r}'s start pose lies on {name_s}'s path (at {name_s}'s sample {}{}), so \
                     waiting there collides",
                    at.other_sample,
                    seconds(s, at.other_sample)
                ),
                BlockCause::BothMoving => format!(
                    "even at delay {}{} it collides with {name_s} at global sample {}{}",
                    at.delay,
                    seconds(s, at.delay),
                    at.sample,
                    seconds(s, at.sample)
                ),
            };
            let pair = at
                .pair
                .map_or_else(String::new, |p| format!(": {}", pair_text(s, &p)));
            format!("{name_r} cannot clear {name_s}: {reason}{pair}; {tail}")
        }
    }
}

/// One line on a priority order: the order by name, the delays and the makespan, or why not.
#[must_use]
pub fn order_result(s: &Scenario, o: &OrderResult) -> String {
    let (order, delays) = order_and_delays(s, &o.order, &o.delays);
    match (&o.blocked, o.makespan) {
        (None, Some(m)) => format!("{order}: delays {delays}; makespan {m}{}", seconds(s, m)),
        (Some(why), _) => format!("{order}: infeasible: {}", blocked(s, why)),
        (None, None) => format!("{order}: infeasible"),
    }
}

/// What the user should know about how the orders were chosen.
#[must_use]
pub fn schedule_note(n: &ScheduleNote) -> String {
    match *n {
        ScheduleNote::OnlyIndexOrder { robots } => format!(
            "{robots} robots: only the index order was tried (every order is tried up to {} robots)",
            crate::plan::search::priority::MAX_EXHAUSTIVE_ROBOTS
        ),
        ScheduleNote::NoneFeasible { max_delay } => {
            format!("no priority order tried is feasible with delays up to {max_delay}")
        }
    }
}

/// `n samples`, with the seconds beside them when the scenario has a `period_s`.
#[must_use]
pub fn samples_with_seconds(s: &Scenario, n: usize) -> String {
    match s.period_s {
        Some(p) => format!(
            "{n} samples ({} s)",
            format_number((crate::input::motion::to_f64(n) * p * 1e6).round() / 1e6)
        ),
        None => format!("{n} samples"),
    }
}

/// "holds: makespan 62 samples; best start delay 70; idealized bound 58 (…)", or why nothing
/// works.
#[must_use]
pub fn holds_summary(s: &Scenario, h: &crate::plan::search::holds::HoldsPlan) -> String {
    let start = h.start_delay.map_or_else(
        || "no start delay works".to_string(),
        |(r, d, m)| {
            format!(
                "best start delay: {} waits {d}, makespan {}",
                robot_name(s, r),
                samples_with_seconds(s, m)
            )
        },
    );
    let ideal = if h.ideal_computed {
        let m = h
            .ideal_makespan()
            .map_or_else(|| "none".to_string(), |m| samples_with_seconds(s, m));
        format!("idealized bound {m} (stops at any sample: not executable without deceleration)")
    } else {
        "idealized bound not computed (no via points and a map of more than 512 × 512 cells)"
            .to_string()
    };
    match (h.makespan(), &h.blocked) {
        _ if h.too_large => format!(
            "holds: not computed, the collision map has more than {} cells; {start}",
            crate::plan::search::holds::MAX_HOLD_CELLS
        ),
        (Some(m), _) => format!(
            "holds at via points: makespan {}, {} hold{}; {start}; {ideal}",
            samples_with_seconds(s, m),
            h.holds.len(),
            if h.holds.len() == 1 { "" } else { "s" }
        ),
        (None, Some(b)) => format!(
            "holds at via points: nothing works: {}; {start}; {ideal}",
            holds_blocked(s, b)
        ),
        (None, None) => format!("holds at via points: nothing works; {start}; {ideal}"),
    }
}

/// "robot 2 holds 12 samples at via point 1 (its sample 20)".
#[must_use]
pub fn hold(s: &Scenario, h: &crate::plan::search::holds::Hold) -> String {
    format!(
        "{} holds {} at via point {} (its sample {}{})",
        robot_name(s, h.robot),
        samples_with_seconds(s, h.samples),
        h.via_point,
        h.after_sample,
        seconds(s, h.after_sample)
    )
}

/// "holds at via points (prioritized, order left, right, top): makespan 62 samples, 2 holds;
/// start-delay schedule makespan 70", or why nothing works.
#[must_use]
pub fn holds_schedule_summary(
    s: &Scenario,
    h: &crate::plan::search::priority_holds::HoldsSchedule,
    start_delay_makespan: Option<usize>,
) -> String {
    let start = start_delay_makespan.map_or_else(
        || "no start-delay schedule works".to_string(),
        |m| {
            format!(
                "start-delay schedule makespan {}",
                samples_with_seconds(s, m)
            )
        },
    );
    let tried = if h.exhaustive {
        format!("every order tried ({})", h.orders_tried)
    } else {
        "one order tried (the programmes of every order would pass the search's cell budget)"
            .to_string()
    };
    if h.too_large {
        return format!(
            "holds: not computed, the search would pass {} cells; {start}",
            crate::plan::search::priority_holds::MAX_SCHEDULE_CELLS
        );
    }
    match &h.best {
        Some(b) => {
            let order: Vec<String> = b.order.iter().map(|&r| robot_name(s, r)).collect();
            let m = b.makespan.unwrap_or(0);
            let how = if b.from_start_delays {
                "; the start-delay schedule is best"
            } else {
                ""
            };
            format!(
                "holds at via points (prioritized, order {}): makespan {}, {} hold{}; {start}{how}; {tried}",
                order.join(", "),
                samples_with_seconds(s, m),
                b.holds.len(),
                if b.holds.len() == 1 { "" } else { "s" }
            )
        }
        None => {
            let why = h
                .first_blocked
                .as_ref()
                .and_then(|o| o.blocked.as_ref())
                .map_or_else(String::new, |b| {
                    format!(": {}", holds_schedule_blocked(s, b))
                });
            format!("holds at via points (prioritized): nothing works{why}; {start}; {tried}")
        }
    }
}

/// Why a robot cannot be scheduled with holds: how far it gets, and who is in its way.
#[must_use]
pub fn holds_schedule_blocked(
    s: &Scenario,
    b: &crate::plan::search::priority_holds::HoldsBlocked,
) -> String {
    let by: Vec<String> = b.by.iter().map(|&r| robot_name(s, r)).collect();
    let end = s.robots.get(b.robot).map_or(0, |x| x.motion.duration());
    let place = if b.reached >= end {
        "its end pose".to_string()
    } else {
        format!("its sample {} (past via point {})", b.reached, b.via_point)
    };
    let who = if by.is_empty() {
        "the robots scheduled before it".to_string()
    } else {
        by.join(", ")
    };
    format!(
        "{} gets no further than {place}, blocked by {who}",
        robot_name(s, b.robot)
    )
}

/// Where two robots block each other when no holds work.
#[must_use]
pub fn holds_blocked(s: &Scenario, b: &crate::plan::search::holds::Blocked) -> String {
    let (ra, va, sa) = b.a;
    let (rb, vb, sb) = b.b;
    let pair = b
        .pair
        .map_or_else(String::new, |p| format!(": {}", pair_text(s, &p)));
    if (sa, sb) == (0, 0) && va == 0 && vb == 0 && b.pair.is_some_and(|p| p.collided()) {
        return format!(
            "{} and {} collide at their start poses{pair}",
            robot_name(s, ra),
            robot_name(s, rb)
        );
    }
    let at = |r: usize, v: usize, own: usize| {
        let end = s.robots.get(r).map_or(0, |x| x.motion.duration());
        if own >= end {
            format!("{} (finished, resting at its end pose)", robot_name(s, r))
        } else {
            format!(
                "{} (past via point {v}, at its sample {own}, where it may not stop)",
                robot_name(s, r)
            )
        }
    };
    format!(
        "{} and {} block each other: neither can go on{pair}",
        at(ra, va, sa),
        at(rb, vb, sb)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_intervals_read_one_way() {
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(0.001_680_000), "0.00168");
        assert_eq!(format_number(150.0), "150");
        assert_eq!(format_intervals(&[(2, 2), (5, 9)]), "2, 5..=9");
        assert_eq!(format_intervals(&[]), "");
    }

    #[test]
    fn numbers_side_by_side_get_the_digits_that_tell_them_apart() {
        // The case: a collision that read "369.7 mm apart, threshold 369.7 mm".
        assert_eq!(
            telling(369.71, 369.74),
            ("369.71".to_string(), "369.74".to_string())
        );
        assert_eq!(
            telling(369.7_f64.next_down(), 369.7),
            (
                "369.6999999999999".to_string(),
                "369.7000000000000".to_string()
            )
        );
        // Far apart, or equal: one decimal, as before.
        assert_eq!(
            telling(12.04, 292.9),
            ("12.0".to_string(), "292.9".to_string())
        );
        assert_eq!(telling(5.0, 5.0), ("5.0".to_string(), "5.0".to_string()));
        // A clearance just below zero shows its sign, never "-0.0".
        assert_eq!(clearance(-0.04), "-0.04");
        assert_eq!(clearance(-0.0), "0.0");
        assert_eq!(clearance(0.0004), "0.0004");
        assert_eq!(clearance(-12.34), "-12.3");
    }
}
