//! `check`: the file is valid, its warnings, and the verdict.

use std::fmt::Write as _;

use serde::Serialize;

use crate::plan::analysis::Analysis;
use crate::report::output::pretty;
use crate::report::text;
use crate::report::verdict::{Verdict, verdict_text};

#[derive(Debug, Clone, Serialize)]
struct CheckReport {
    scenario: String,
    valid: bool,
    robots: usize,
    samples: usize,
    verdict: Verdict,
    warnings: Vec<String>,
}

/// `workcell check`: the file is valid (else the caller never gets here), its warnings, and
/// the verdict its exit status gives.
#[must_use]
pub fn check(a: &Analysis, json: bool, certified: bool) -> String {
    let s = a.scenario();
    let warnings: Vec<String> = a
        .range_warnings
        .iter()
        .map(|w| text::range_warning(s, w))
        .chain(s.load_warnings.iter().cloned())
        .collect();
    let verdict = Verdict::of(a, certified);
    if json {
        return pretty(&CheckReport {
            scenario: s.name.clone(),
            valid: true,
            robots: s.robots.len(),
            samples: s.samples,
            verdict,
            warnings,
        });
    }
    let mut o = format!(
        "{}: valid ({} robots, T = {}); {}\n",
        s.name,
        s.robots.len(),
        text::samples_with_seconds(s, s.samples),
        verdict_text(a, verdict)
    );
    for w in warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}
