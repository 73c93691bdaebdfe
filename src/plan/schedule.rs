//! The rewritten schedule (the paper's Fig. 3.7 and Table 4).
//!
//! The delayed robot runs over `d ≤ t ≤ T + d`; for cubic and polynomial motions each joint's
//! polynomial is printed in `(t − d)`, as the paper does.

use std::fmt::Write as _;

use crate::input::motion::Motion;
use crate::input::scenario::Scenario;
use crate::report::text::format_number;

/// One robot's line in the rewritten schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledRobot {
    /// Robot name.
    pub name: String,
    /// Start delay, samples.
    pub delay: usize,
    /// First global sample of its motion (= delay).
    pub from: usize,
    /// Last global sample of its motion (= delay + its T).
    pub to: usize,
    /// The motion, unchanged (its time is shifted by `delay`).
    pub motion: Motion,
}

/// The schedule of every robot with the given per-robot delays.
#[must_use]
pub fn schedule(scenario: &Scenario, delays: &[usize]) -> Vec<ScheduledRobot> {
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let delay = delays.get(r).copied().unwrap_or(0);
            ScheduledRobot {
                name: robot.name.clone(),
                delay,
                from: delay,
                to: delay.saturating_add(robot.motion.duration()),
                motion: robot.motion.clone(),
            }
        })
        .collect()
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
        let text = format_number(coef.abs());
        if text == "0" {
            continue;
        }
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
        crate::report::text::samples_with_seconds(scenario, scenario.samples),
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
