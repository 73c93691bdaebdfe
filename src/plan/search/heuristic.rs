//! The paper's heuristic (halving) search, §3.3 steps 1–7, with integer halving.
//!
//! Steps, with Ts = 1 sample:
//! 1. Td = 0, Ttmp = 0, Ts.d = none.
//! 2. Check the plan as given.
//! 3. If it collides, Ttmp ← T/2 and Td ← T/2; otherwise output (delay 0).
//! 4. While Ttmp ≥ 1, check delay Td;
//! 5. Ttmp ← ⌊Ttmp/2⌋; if Td collided, Td ← Td + Ttmp, else Ts.d ← Td and Td ← Td − Ttmp.
//! 7. Output Ts.d. Where the paper would print 0 because no checked delay was free, this
//!    returns `None` instead.
//!
//! It is fast but can be wrong: it assumes the free delays form one interval from the minimum
//! upwards, and integer halving can step over the minimum.

use serde::Serialize;

use crate::plan::search::DelayProblem;

/// What the heuristic search found.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct HeuristicResult {
    /// The sub-optimal delay Ts.d, or None when no checked delay was free.
    pub delay: Option<usize>,
    /// Number of step-4 checks.
    pub checks: usize,
    /// Each step-4 check in order: (delay, collided).
    pub trace: Vec<(usize, bool)>,
}

/// Runs the heuristic search for motion time `samples` (the paper's T).
#[must_use]
pub fn heuristic_search(problem: &DelayProblem<'_>, samples: usize) -> HeuristicResult {
    let checker = problem.checker();
    heuristic_by(samples, |d| checker.is_free(d))
}

/// The halving search over any freedom predicate.
pub(crate) fn heuristic_by(
    samples: usize,
    mut is_free: impl FnMut(usize) -> bool,
) -> HeuristicResult {
    if is_free(0) {
        return HeuristicResult {
            delay: Some(0),
            checks: 0,
            trace: Vec::new(),
        };
    }
    let mut tmp = samples / 2;
    let mut td = samples / 2;
    let mut best = None;
    let mut trace = Vec::new();
    while tmp >= 1 {
        let collided = !is_free(td);
        trace.push((td, collided));
        tmp /= 2;
        if collided {
            td += tmp;
        } else {
            best = Some(td);
            td -= tmp;
        }
    }
    HeuristicResult {
        delay: best,
        checks: trace.len(),
        trace,
    }
}

/// Why the heuristic's answer is not to be trusted, when it differs from the exact minimum.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HeuristicWarning {
    /// The halving landed beyond `max_delay`, where the exact search does not look (the
    /// paper's steps have no `max_delay`).
    BeyondMaxDelay {
        /// The heuristic's delay.
        heuristic: usize,
        /// The largest delay the exact search tried.
        max_delay: usize,
        /// The exact minimum, if any.
        exact: Option<usize>,
    },
    /// The heuristic and the exact search disagree.
    Disagrees {
        /// The heuristic's delay, if it found one.
        heuristic: Option<usize>,
        /// The exact minimum, if any.
        exact: Option<usize>,
        /// What the free delays look like, which is why the halving went wrong.
        shape: FreeShape,
        /// The largest delay the exact search tried.
        max_delay: usize,
    },
}

/// The shape of the free delays, as it explains a wrong halving.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FreeShape {
    /// No delay up to `max_delay` is free.
    NoneFree,
    /// One interval up to `max_delay`, whose start integer halving stepped over.
    SteppedOverStart,
    /// One interval that ends before `max_delay`, so the halving can land beyond it.
    EndsEarly {
        /// First free delay.
        from: usize,
        /// Last free delay.
        to: usize,
    },
    /// Separate intervals, which the halving assumes away.
    Separate {
        /// How many.
        count: usize,
    },
}

/// Compares the heuristic with the exact answer: `None` when they agree.
#[must_use]
pub fn judge(
    h: &HeuristicResult,
    exact: &crate::plan::search::ExactResult,
    max_delay: usize,
) -> Option<HeuristicWarning> {
    if h.delay == exact.delay {
        return None;
    }
    if let Some(heuristic) = h.delay.filter(|&d| d > max_delay) {
        return Some(HeuristicWarning::BeyondMaxDelay {
            heuristic,
            max_delay,
            exact: exact.delay,
        });
    }
    let shape = match exact.free_delays.as_slice() {
        [] => FreeShape::NoneFree,
        [(_, to)] if *to == max_delay => FreeShape::SteppedOverStart,
        [(from, to)] => FreeShape::EndsEarly {
            from: *from,
            to: *to,
        },
        many => FreeShape::Separate { count: many.len() },
    };
    Some(HeuristicWarning::Disagrees {
        heuristic: h.delay,
        exact: exact.delay,
        shape,
        max_delay,
    })
}
