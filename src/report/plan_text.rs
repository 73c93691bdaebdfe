//! `plan`'s text: the analysis of one scenario, a line a result, section by section.

use std::fmt::Write as _;

use crate::kernel::format::format_number;
use crate::plan::analysis::{Analysis, ChosenBy};
use crate::report::holds::holds_text;
use crate::report::text::{self, format_intervals, robot_name};

/// `workcell plan` as text.
#[must_use]
pub fn plan_text(a: &Analysis) -> String {
    let s = a.scenario();
    let r = a.delayed_robot();
    let mut o = String::new();
    let _ = writeln!(o, "scenario: {}", s.name);
    let _ = writeln!(
        o,
        "T = {}, margin {} mm, delayed robot: {} ({}{}), max delay {}{}",
        text::samples_with_seconds(s, s.samples),
        format_number(s.margin_mm),
        robot_name(s, r),
        r + 1,
        if a.waiting.chosen_by == ChosenBy::Planner {
            ", chosen for the shorter wait"
        } else {
            ""
        },
        a.max_delay(),
        text::seconds(s, a.max_delay())
    );
    let _ = writeln!(o, "{}", text::as_programmed(s, &a.as_programmed));
    searches(&mut o, a);
    certification(&mut o, a);
    schedule(&mut o, a);
    o.push_str(&holds_text(a));
    for w in &a.range_warnings {
        let _ = writeln!(o, "warning: {}", text::range_warning(s, w));
    }
    for w in &s.load_warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

/// The three searches, the heuristic's warning, the other robots' delays, and why no delay
/// works.
fn searches(o: &mut String, a: &Analysis) {
    let s = a.scenario();
    let r = a.delayed_robot();
    let _ = writeln!(
        o,
        "blind search:     delay {} ({} checks)",
        text::delay_or_none_in(s, a.blind.delay),
        a.blind.checks
    );
    let trace: Vec<String> = a
        .heuristic
        .trace
        .iter()
        .map(|&(d, c)| format!("{d} {}", if c { "collides" } else { "free" }))
        .collect();
    let _ = writeln!(
        o,
        "heuristic search: delay {} ({} checks){}",
        text::delay_or_none_in(s, a.heuristic.delay),
        a.heuristic.checks,
        if trace.is_empty() {
            String::new()
        } else {
            format!(": {}", trace.join(", "))
        }
    );
    let free = format_intervals(&a.exact.free_delays);
    let _ = writeln!(
        o,
        "exact search:     delay {}; free delays {}",
        text::delay_or_none_in(s, a.exact.delay),
        if free.is_empty() {
            "none".to_string()
        } else {
            free
        }
    );
    if let Some(w) = &a.heuristic_warning {
        let _ = writeln!(o, "heuristic WARNING: {}", text::heuristic_warning(w));
    }
    for alt in &a.other_robots {
        let _ = writeln!(
            o,
            "delaying {} instead: delay {}",
            robot_name(s, alt.delayed_robot),
            text::delay_or_none_in(s, alt.delay)
        );
    }
    if let Some(reason) = &a.no_delay_reason {
        let _ = writeln!(
            o,
            "NO DELAY WORKS: {}",
            text::no_delay_reason(s, reason, r, a.max_delay())
        );
    }
}

/// Safety between samples, as programmed and at the minimal delay.
fn certification(o: &mut String, a: &Analysis) {
    let s = a.scenario();
    let c = &a.certification;
    let _ = writeln!(
        o,
        "between samples, as programmed: {}",
        text::certification(s, &c.as_programmed)
    );
    if let (Some(cert), Some(d)) = (&c.at_delay, a.exact.delay) {
        let _ = writeln!(
            o,
            "between samples, with delay {d}: {}",
            text::certification(s, cert)
        );
        if !cert.certified_clear {
            let _ = match a.certified_delay {
                Some(cd) => writeln!(o, "smallest delay certified clear between samples: {cd}"),
                None => writeln!(
                    o,
                    "no free delay up to {} is certified clear between samples",
                    a.max_delay()
                ),
            };
        }
    }
}

/// The prioritized schedule (three or more robots), its orders, notes and certification.
fn schedule(o: &mut String, a: &Analysis) {
    let s = a.scenario();
    let c = &a.certification;
    if let Some(sch) = &a.schedule {
        match &sch.best {
            Some(best) => {
                let _ = writeln!(
                    o,
                    "prioritized schedule, best order: {}",
                    text::order_result(s, best)
                );
            }
            None => {
                let _ = writeln!(o, "prioritized schedule: no priority order works");
            }
        }
        for other in sch.orders.iter().filter(|x| Some(*x) != sch.best.as_ref()) {
            let _ = writeln!(o, "  order {}", text::order_result(s, other));
        }
        for note in &sch.notes {
            let _ = writeln!(o, "  {}", text::schedule_note(note));
        }
        if let Some(cert) = &c.with_schedule {
            let _ = writeln!(
                o,
                "between samples, with the schedule: {}",
                text::certification(s, cert)
            );
        }
    }
}
