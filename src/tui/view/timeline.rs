//! The timeline strip: minimum clearance over time, collision intervals, the cursor, and on
//! its axis each robot's via points (`┴`, its rest samples between start and end: via points
//! and waits) and, under applied holds, its holds (`═`), in the robot's colour.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::widgets::Widget;

use crate::plan::search::exact::intervals;
use crate::report::text::format_intervals;
use crate::tui::palette::{COLLISION_COLOR, robot_color};
use crate::tui::state::{App, PlanKind};
use crate::tui::view::scroll_pane;

const LEVELS: [&str; 9] = [" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"];

/// What the axis marks at one global sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// The robot is held there (the applied holds plan keeps it at its own sample).
    Hold(usize),
    /// The robot is at rest at one of its via points or in one of its waits.
    Via(usize),
}

/// The axis mark of every global sample `0..=horizon` under the plan in use: a robot held
/// there (first robot first), else a robot at a via point other than its start and end. With
/// the holds shown but not applied, each hold is marked once, where its robot reaches the
/// sample it would be held at.
#[must_use]
pub fn marks(app: &App) -> Vec<Option<Mark>> {
    let horizon = app.horizon();
    let plan = app.retiming();
    let holds = app.holds_applied();
    let shown = app.shown_plan == PlanKind::Holds && !holds;
    let mut out = vec![None; horizon + 1];
    for (r, robot) in app.scenario.robots.iter().enumerate() {
        let t = robot.motion.duration();
        let mut rest = vec![false; t + 1];
        for s in robot.motion.rest_samples() {
            if s > 0
                && s < t
                && let Some(slot) = rest.get_mut(s)
            {
                *slot = true;
            }
        }
        let mut before = None;
        for (k, slot) in out.iter_mut().enumerate() {
            let own = plan.own_sample(r, k, t);
            let held = holds && before == Some(own) && own < t;
            before = Some(own);
            let mark = if held {
                Some(Mark::Hold(r))
            } else if rest.get(own).copied().unwrap_or(false) {
                Some(Mark::Via(r))
            } else {
                None
            };
            let mark = if shown
                && before_hold(app, r, own)
                && (k == 0 || plan.own_sample(r, k - 1, t) != own)
            {
                Some(Mark::Hold(r))
            } else {
                mark
            };
            *slot = match (*slot, mark) {
                (Some(Mark::Hold(x)), _) => Some(Mark::Hold(x)),
                (_, Some(Mark::Hold(x))) => Some(Mark::Hold(x)),
                (None, m) => m,
                (m, _) => m,
            };
        }
    }
    out
}

/// Draws the strip into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let clearance = app.planned.as_ref().and(app.timeline());
    let Some(clearance) = clearance else {
        scroll_pane::block(
            &format!(" clearance over time: {} ", app.working_text()),
            area.width,
            scroll_pane::Frame::default(),
        )
        .render(area, buf);
        return;
    };
    let collisions = intervals(clearance.iter().map(|c| *c < 0.0));
    let worst = clearance
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, c)| (k, *c));
    let mut title = String::from(" min clearance over time");
    if let Some((k, c)) = worst {
        title.push_str(&format!(": worst {c:.0} mm at t = {}", app.sample_text(k)));
    }
    if collisions.is_empty() {
        title.push_str("; no collision ");
    } else {
        let list = format_intervals(&collisions);
        title.push_str(&format!("; collides at t = {} ", list));
    }
    let block = scroll_pane::block(&title, area.width, scroll_pane::Frame::default());
    let inner = block.inner(area);
    block.render(area, buf);
    let width = usize::from(inner.width);
    if width == 0 || inner.height < 2 || clearance.is_empty() {
        return;
    }
    let n = clearance.len();
    let top = clearance
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .max(1.0);
    let bottom = clearance
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(0.0);
    let span = (top - bottom).max(1.0);
    let bar_rows = usize::from(inner.height - 1);
    let cursor_col = app.sample.min(n - 1) * width / n;
    let marks = marks(app);
    let glyphs = app.colors.glyphs();
    for col in 0..width {
        let from = col * n / width;
        let to = ((col + 1) * n / width).max(from + 1).min(n);
        let Some(value) = clearance
            .get(from..to)
            .map(|s| s.iter().copied().fold(f64::INFINITY, f64::min))
        else {
            continue;
        };
        let collided = value < 0.0;
        // A hold anywhere under the column wins over a via point.
        let mark = marks.get(from..to).and_then(|m| {
            m.iter()
                .flatten()
                .copied()
                .find(|x| matches!(x, Mark::Hold(_)))
                .or_else(|| m.iter().flatten().copied().next())
        });
        let color = if collided {
            COLLISION_COLOR
        } else {
            Color::Green
        };
        // Eighths of a cell, from the bottom row up.
        let eighths =
            (((value - bottom) / span) * crate::input::motion::to_f64(bar_rows * 8)).round();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let mut eighths = eighths.max(1.0) as usize;
        let x = inner.x + u16::try_from(col).unwrap_or(0);
        for row in (0..bar_rows).rev() {
            let level = eighths.min(8);
            eighths -= level;
            let y = inner.y + u16::try_from(row).unwrap_or(0);
            if let Some(cell) = buf.cell_mut((x, y)) {
                cell.set_symbol(LEVELS[level])
                    .set_style(Style::default().fg(color));
            }
        }
        let y = inner.y + inner.height - 1;
        if let Some(cell) = buf.cell_mut((x, y)) {
            if col == cursor_col {
                cell.set_symbol("▲")
                    .set_style(Style::default().fg(Color::White));
            } else if collided {
                cell.set_symbol(if glyphs { "×" } else { "━" })
                    .set_style(Style::default().fg(COLLISION_COLOR));
            } else if let Some(Mark::Hold(r)) = mark {
                // Without colour the robot shows as its number.
                let symbol = if glyphs { hold_digit(r) } else { "═" };
                cell.set_symbol(symbol)
                    .set_style(Style::default().fg(robot_color(r)));
            } else if let Some(Mark::Via(r)) = mark {
                cell.set_symbol("┴")
                    .set_style(Style::default().fg(robot_color(r)));
            } else {
                cell.set_symbol("─")
                    .set_style(Style::default().fg(Color::DarkGray));
            }
        }
    }
}

/// Whether the holds plan holds robot `r` at its own sample `own`.
fn before_hold(app: &App, r: usize, own: usize) -> bool {
    app.holds_list()
        .iter()
        .any(|x| x.robot == r && x.after_sample == own)
}

/// A robot's number as a one-cell symbol, for holds drawn without colour.
fn hold_digit(r: usize) -> &'static str {
    const DIGITS: [&str; 9] = ["1", "2", "3", "4", "5", "6", "7", "8", "9"];
    DIGITS.get(r).copied().unwrap_or("═")
}
