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

use crate::search::DelayProblem;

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
