//! The side panes: joint angles, margin and thresholds, the distance table, search results
//! and warnings.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use crate::collision::{PairDistance, VolumeId};
use crate::geometry::Volume;
use crate::text::{self, format_intervals, format_number};
use crate::tui::app::App;
use crate::tui::palette::{COLLISION_COLOR, robot_color};

const DIM: Style = Style::new().fg(Color::DarkGray);
const WARN: Style = Style::new().fg(Color::Red).add_modifier(Modifier::BOLD);

/// Draws every side pane into `area`, top to bottom.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let robots = u16::try_from(app.scenario.robots.len()).unwrap_or(2);
    let joints_h = 9;
    let margin_h = 3 + u16::from(robots > 0);
    let distances_h = (app.planned.as_ref().map_or(4, |p| {
        let delays = app.delays();
        u16::try_from(
            p.analysis
                .tracks()
                .pairs_at(delays.as_slice(), app.sample)
                .len(),
        )
        .unwrap_or(8)
    }) + 3)
        .min(10);
    let [joints, margin, distances, search, warnings] = Layout::vertical([
        Constraint::Length(joints_h),
        Constraint::Length(margin_h),
        Constraint::Length(distances_h),
        Constraint::Min(12),
        Constraint::Length(5),
    ])
    .areas(area);
    render_joints(app, joints, buf);
    render_margin(app, margin, buf);
    render_distances(app, distances, buf);
    render_search(app, search, buf);
    render_warnings(app, warnings, buf);
}

fn short_robot(app: &App, r: usize) -> String {
    app.scenario
        .robots
        .get(r)
        .map_or_else(|| format!("R{}", r + 1), |x| x.name.clone())
}

fn render_joints(app: &App, area: Rect, buf: &mut Buffer) {
    let delays = app.delays();
    let n = app.scenario.robots.len();
    let col = usize::from(area.width.saturating_sub(6)) / n.max(1);
    let mut header = vec![Span::styled(" θ  ", DIM)];
    for (r, robot) in app.scenario.robots.iter().enumerate() {
        let name: String = robot.name.chars().take(col.saturating_sub(1)).collect();
        header.push(Span::styled(
            format!("{name:<col$}"),
            Style::default()
                .fg(robot_color(r))
                .add_modifier(Modifier::BOLD),
        ));
    }
    let mut lines = vec![Line::from(header)];
    for j in 0..crate::model::JOINTS {
        let mut spans = vec![Span::styled(format!(" θ{} ", j + 1), DIM)];
        for (r, robot) in app.scenario.robots.iter().enumerate() {
            let now = app.scenario.pose_at(r, delays.of(r), app.sample)[j];
            let start = robot.motion.start_deg()[j];
            let end = robot.motion.end_deg()[j];
            let in_range = robot
                .model
                .joints
                .get(j)
                .is_none_or(|joint| joint.in_range(now));
            let text = format!(
                "{now:>7.1} {:>4}→{:<4}",
                format_number(start.round()),
                format_number(end.round())
            );
            let text: String = text.chars().take(col).collect();
            let style = if in_range { Style::default() } else { WARN };
            spans.push(Span::styled(format!("{text:<col$}"), style));
        }
        lines.push(Line::from(spans));
    }
    lines.push(Line::from(Span::styled(
        " now, start→end, degrees; red = out of range",
        DIM,
    )));
    Paragraph::new(lines)
        .block(Block::bordered().title(" joint angles "))
        .render(area, buf);
}

fn render_margin(app: &App, area: Rect, buf: &mut Buffer) {
    let margin = app.scenario.margin_mm;
    let mut radii: Vec<(&str, f64)> = Vec::new();
    if let Some(robot) = app.scenario.robots.first() {
        for v in &robot.model.volumes {
            let kind = match v.shape {
                Volume::Capsule(_) => "capsule",
                Volume::Sphere(_) => "sphere",
            };
            if !radii.iter().any(|(k, _)| *k == kind) {
                radii.push((kind, v.shape.radius()));
            }
        }
    }
    let mut thresholds = Vec::new();
    for (i, (ka, ra)) in radii.iter().enumerate() {
        for (kb, rb) in radii.iter().skip(i) {
            thresholds.push(format!("{}-{} {:.1}", &ka[..3], &kb[..3], ra + rb + margin));
        }
    }
    let lines = vec![
        Line::from(vec![
            Span::styled(
                format!(" margin {} mm", format_number(margin)),
                Style::default().add_modifier(Modifier::BOLD),
            ),
            Span::styled("  (+/- to change)", DIM),
        ]),
        Line::from(format!(" thresholds: {}", thresholds.join(", "))),
    ];
    Paragraph::new(lines)
        .block(Block::bordered().title(" margin "))
        .render(area, buf);
}

fn volume_short(app: &App, id: VolumeId) -> String {
    let vol = app
        .scenario
        .robots
        .get(id.robot)
        .and_then(|r| r.model.volumes.get(id.volume))
        .map_or_else(
            || format!("v{}", id.volume + 1),
            |v| v.name.replace("links ", "L"),
        );
    format!("{}:{vol}", id.robot + 1)
}

fn render_distances(app: &App, area: Rect, buf: &mut Buffer) {
    let block = Block::bordered().title(format!(" distances at t = {} ", app.sample));
    let Some(planned) = &app.planned else {
        Paragraph::new(app.working_text())
            .block(block)
            .render(area, buf);
        return;
    };
    let mut pairs: Vec<PairDistance> = planned
        .analysis
        .tracks()
        .pairs_at(app.delays().as_slice(), app.sample);
    pairs.sort_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()));
    let mut lines = vec![Line::from(Span::styled(
        " pair           dist   thr  clear",
        DIM,
    ))];
    for p in &pairs {
        let label = format!("{}↔{}", volume_short(app, p.a), volume_short(app, p.b));
        let label: String = label.chars().take(13).collect();
        let state = if p.collided() {
            Span::styled(" COLLISION", WARN)
        } else {
            Span::styled(" SAFE", Style::default().fg(Color::Green))
        };
        lines.push(Line::from(vec![
            Span::raw(format!(
                " {label:<13}{:>6.0}{:>6.0}{:>7.0}",
                p.distance_mm,
                p.threshold_mm,
                p.clearance_mm()
            )),
            state,
        ]));
    }
    Paragraph::new(lines).block(block).render(area, buf);
}

fn delay_text(d: Option<usize>) -> String {
    d.map_or_else(|| "none".to_string(), |d| d.to_string())
}

fn render_search(app: &App, area: Rect, buf: &mut Buffer) {
    let delayed = app.delayed_robot();
    let block =
        Block::bordered().title(format!(" search: delaying {} ", short_robot(app, delayed)));
    let Some(planned) = &app.planned else {
        Paragraph::new(Span::styled(
            app.working_text(),
            Style::default().fg(Color::Yellow),
        ))
        .block(block)
        .render(area, buf);
        return;
    };
    let plan = planned.analysis.as_ref();
    let mut lines = Vec::new();
    lines.push(if plan.as_programmed.collision_free {
        Line::from(Span::styled(
            " as programmed: collision-free",
            Style::default().fg(Color::Green),
        ))
    } else {
        Line::from(Span::styled(
            format!(
                " as programmed: COLLIDES (min clearance {:.0} mm)",
                plan.as_programmed.min_clearance_mm()
            ),
            WARN,
        ))
    });
    lines.push(Line::from(format!(
        " blind     delay {:>4}  {:>3} checks",
        delay_text(plan.blind.delay),
        plan.blind.checks
    )));
    let mark = if plan.heuristic_reliable() {
        Span::raw("")
    } else {
        Span::styled("  ≠ exact!", WARN)
    };
    lines.push(Line::from(vec![
        Span::raw(format!(
            " heuristic delay {:>4}  {:>3} checks",
            delay_text(plan.heuristic.delay),
            plan.heuristic.checks
        )),
        mark,
    ]));
    let trace: Vec<String> = plan
        .heuristic
        .trace
        .iter()
        .map(|&(d, c)| format!("{d}{}", if c { "✗" } else { "✓" }))
        .collect();
    if !trace.is_empty() {
        lines.push(Line::from(Span::styled(
            format!("   trace {}", trace.join(" ")),
            DIM,
        )));
    }
    let free = format_intervals(&plan.exact.free_delays);
    lines.push(Line::from(format!(
        " exact     delay {:>4}  free {}",
        delay_text(plan.exact.delay),
        if free.is_empty() {
            "none".to_string()
        } else {
            free
        }
    )));
    for alt in &plan.other_robots {
        lines.push(Line::from(Span::styled(
            format!(
                " delaying {} instead: {}",
                short_robot(app, alt.delayed_robot),
                delay_text(alt.delay)
            ),
            DIM,
        )));
    }
    if let Some(found) = app.found {
        let applied = if app.delay_applied {
            "applied"
        } else {
            "not applied (t)"
        };
        lines.push(Line::from(Span::styled(
            format!(
                " found by {}: {} — {applied}",
                found.kind.name(),
                delay_text(found.delay)
            ),
            Style::default().add_modifier(Modifier::BOLD),
        )));
    }
    if let Some(c) = app.certification() {
        let (text, style) = if c.certified_clear {
            (
                format!(
                    " between samples: CERTIFIED clear (≥ {:.0} mm)",
                    c.worst_bound_mm
                ),
                Style::default().fg(Color::Green),
            )
        } else if c.clear_at_samples {
            (
                format!(
                    " between samples: clear at samples only (bound {:.0} mm)",
                    c.worst_bound_mm
                ),
                Style::default().fg(Color::Yellow),
            )
        } else {
            (" between samples: collides at samples".to_string(), DIM)
        };
        lines.push(Line::from(Span::styled(text, style)));
    }
    if let Some(reason) = &plan.no_delay_reason {
        // Right under the verdict, so a short pane still says it.
        let reason = text::no_delay_reason(&app.scenario, reason, delayed, plan.max_delay());
        lines.insert(
            1,
            Line::from(Span::styled(
                format!(" NO DELAY WORKS: {reason}"),
                Style::default().fg(COLLISION_COLOR),
            )),
        );
    }
    // For three or more robots the schedule is the answer: it goes right under the verdict.
    if let Some(schedule) = &plan.schedule {
        match &schedule.best {
            Some(best) => {
                let order: Vec<String> = best.order.iter().map(|r| (r + 1).to_string()).collect();
                let delays: Vec<String> = best.delays.iter().map(|d| delay_text(*d)).collect();
                lines.insert(
                    1,
                    Line::from(Span::styled(
                        format!(
                            " schedule {}: delays {} · makespan {}{}",
                            order.join(">"),
                            delays.join("/"),
                            best.makespan
                                .map_or_else(|| "?".to_string(), |m| m.to_string()),
                            if app.delay_applied {
                                " (applied)"
                            } else {
                                " (t applies)"
                            }
                        ),
                        Style::default().fg(Color::Cyan),
                    )),
                );
            }
            None => lines.insert(
                1,
                Line::from(Span::styled(" schedule: no priority order works", WARN)),
            ),
        }
    }
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(block)
        .render(area, buf);
}

fn render_warnings(app: &App, area: Rect, buf: &mut Buffer) {
    let mut lines = Vec::new();
    if let Some(w) = app.analysis().and_then(|a| a.heuristic_warning.as_ref()) {
        lines.push(Line::from(Span::styled(
            format!(" {}", text::heuristic_warning(w)),
            Style::default().fg(Color::Yellow),
        )));
    }
    let warnings = app.analysis().map_or_else(
        || app.scenario.range_warnings(),
        |a| a.range_warnings.clone(),
    );
    for w in &warnings {
        lines.push(Line::from(format!(
            " {}",
            text::range_warning(&app.scenario, w)
        )));
    }
    if lines.is_empty() {
        lines.push(Line::from(Span::styled(" none", DIM)));
    }
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(Block::bordered().title(" warnings "))
        .render(area, buf);
}
