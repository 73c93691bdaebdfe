//! `programme`: the rewritten schedule with the start delay applied (the paper's Fig. 3.7 and
//! Table 4), as text or JSON: for cubic and polynomial motions each joint's polynomial in
//! `(t − d)`, as the paper prints it.

use std::fmt::Write as _;

use serde::Serialize;

use crate::collision::delays::Delays;
use crate::input::motion::Motion;
use crate::input::scenario::Scenario;
use crate::kernel::format::format_number;
use crate::plan::analysis::Analysis;
use crate::plan::schedule::schedule;
use crate::report::json::RobotRef;
use crate::report::output::pretty;
use crate::report::text;

#[derive(Debug, Clone, Serialize)]
struct ProgrammeReport {
    scenario: String,
    from_schedule: bool,
    delayed_robot: RobotRef,
    delay: Option<usize>,
    /// Whether the printed programme is collision-free (at every sample, and at every substep
    /// instant when the scenario asks for them).
    collision_free: bool,
    no_delay_reason: Option<String>,
    robots: Vec<ProgrammeRobot>,
}

#[derive(Debug, Clone, Serialize)]
struct ProgrammeRobot {
    name: String,
    delay: usize,
    from: usize,
    to: usize,
    kind: &'static str,
    coefficients_in_t_minus_delay: Option<Vec<[f64; 4]>>,
}

/// The programme `programme` prints: the delays, and how they were chosen (the command chooses
/// them and checks them).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shown {
    /// Every robot's delay.
    pub delays: Delays,
    /// The delayed robot's delay, or None when no delay works (the programme is then shown
    /// unchanged, and why no delay works is said).
    pub delay: Option<usize>,
    /// Whether the delays are the best prioritized schedule's (three or more robots).
    pub from_schedule: bool,
    /// Whether the programme is collision-free (at every sample, and at every substep instant
    /// when the scenario asks for them).
    pub collision_free: bool,
}

/// `workcell programme`: the rewritten schedule of `shown`, as text or JSON.
#[must_use]
pub fn programme(a: &Analysis, shown: &Shown, json: bool) -> String {
    let s = a.scenario();
    let r = a.delayed_robot();
    let note = shown.delay.is_none().then(|| {
        a.no_delay_reason.as_ref().map_or_else(
            || "no delay works".to_string(),
            |why| text::no_delay_reason(s, why, r, a.max_delay()),
        )
    });
    if json {
        return pretty(&ProgrammeReport {
            scenario: s.name.clone(),
            from_schedule: shown.from_schedule,
            delayed_robot: RobotRef::of(s, r),
            delay: shown.delay,
            collision_free: shown.collision_free,
            no_delay_reason: note,
            robots: schedule(s, shown.delays.as_slice())
                .iter()
                .map(|x| ProgrammeRobot {
                    name: x.name.clone(),
                    delay: x.delay,
                    from: x.from,
                    to: x.to,
                    kind: x.motion.kind_name(),
                    coefficients_in_t_minus_delay: x.motion.coefficients(),
                })
                .collect(),
        });
    }
    let mut o = String::new();
    if let Some(reason) = note {
        let _ = writeln!(
            o,
            "NO DELAY WORKS, so the programme is shown unchanged: {reason}\n"
        );
    }
    if shown.from_schedule {
        let _ = writeln!(
            o,
            "delays from the best prioritized schedule (see `workcell plan`)\n"
        );
    }
    o.push_str(&programme_text(
        s,
        shown.delays.as_slice(),
        shown.collision_free,
    ));
    o
}

/// `c3(t−d)³ + c2(t−d)² + c1(t−d) + c0` in the paper's style, zero terms left out.
#[must_use]
pub fn format_polynomial(c: &[f64; 4], delay: usize) -> String {
    let var = if delay == 0 {
        "t".to_string()
    } else {
        format!("(t-{delay})")
    };
    let mut out = String::new();
    for (power, &coef) in c.iter().enumerate().rev() {
        // A term that 9 decimals would print as 0 is left out (as a zero term).
        if (coef.abs() * 1e9).round() == 0.0 {
            continue;
        }
        let text = format_number(coef.abs());
        let sign = if coef < 0.0 { "-" } else { "+" };
        if out.is_empty() {
            if coef < 0.0 {
                out.push('-');
            }
        } else {
            let _ = write!(out, " {sign} ");
        }
        match power {
            0 => out.push_str(&text),
            1 => {
                let _ = write!(out, "{text}{var}");
            }
            2 => {
                let _ = write!(out, "{text}{var}²");
            }
            _ => {
                let _ = write!(out, "{text}{var}³");
            }
        }
    }
    if out.is_empty() { "0".to_string() } else { out }
}

/// The whole rewritten programme as text, headed by whether it is collision-free (the
/// caller's check of these delays).
#[must_use]
pub fn programme_text(scenario: &Scenario, delays: &[usize], collision_free: bool) -> String {
    let mut out = String::new();
    let title = if delays.iter().all(|&d| d == 0) {
        "programme as written"
    } else {
        "modified programme"
    };
    let verdict = if collision_free {
        "collision-free"
    } else {
        "STILL COLLIDES"
    };
    let _ = writeln!(
        out,
        "{title} for '{}' (T = {}, margin {} mm): {verdict}",
        scenario.name,
        text::samples_with_seconds(scenario, scenario.samples),
        format_number(scenario.margin_mm)
    );
    for robot in schedule(scenario, delays) {
        let _ = writeln!(out, "\n{} ({} ≤ t ≤ {})", robot.name, robot.from, robot.to);
        if robot.delay > 0 {
            let _ = writeln!(out, "  holds its start pose for t < {}", robot.delay);
        }
        match robot.motion.coefficients() {
            Some(coefficients) => {
                for (j, c) in coefficients.iter().enumerate() {
                    let _ = writeln!(
                        out,
                        "  θ{}(t) = {}",
                        j + 1,
                        format_polynomial(c, robot.delay)
                    );
                }
            }
            None => {
                if let Motion::Samples { csv, .. } = &robot.motion {
                    let _ = writeln!(
                        out,
                        "  θ(t) = row (t - {}) of {} ({} rows)",
                        robot.delay,
                        csv.display(),
                        robot.motion.duration() + 1
                    );
                }
            }
        }
        let _ = writeln!(out, "  holds its end pose after t = {}", robot.to);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_table_4_robot_2_theta1() {
        let c = [30.0, 0.0, -0.126, 0.00168];
        assert_eq!(
            format_polynomial(&c, 11),
            "0.00168(t-11)³ - 0.126(t-11)² + 30"
        );
        assert_eq!(format_polynomial(&c, 0), "0.00168t³ - 0.126t² + 30");
        assert_eq!(format_polynomial(&[0.0; 4], 3), "0");
        assert_eq!(
            format_polynomial(&[-90.0, 0.0, 0.108, -0.00144], 0),
            "-0.00144t³ + 0.108t² - 90"
        );
    }
}
