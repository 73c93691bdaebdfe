//! What the side panes say: the summary, the searches and the schedule, joint angles, the
//! distance table with the margin, and the warnings. Each is a list of logical lines;
//! [`crate::tui::view::scroll_pane`] wraps and scrolls them.

use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};

use crate::collision::PairDistance;
use crate::kernel::format::format_number;
use crate::kernel::geometry::Volume;
use crate::report::text::{self, format_intervals, robot_name, volume_short};
use crate::tui::palette::{COLLISION_COLOR, robot_color};
use crate::tui::state::{App, PaneId, PlanKind};
use crate::tui::text_fit;

const DIM: Style = Style::new().fg(Color::DarkGray);
const WARN: Style = Style::new().fg(Color::Red).add_modifier(Modifier::BOLD);
const GOOD: Style = Style::new().fg(Color::Green);
const BOLD: Style = Style::new().add_modifier(Modifier::BOLD);

/// A pane's title.
#[must_use]
pub fn title(app: &App, id: PaneId) -> String {
    match id {
        PaneId::Summary => format!(" summary at t = {} ", app.sample_text(app.sample)),
        PaneId::Search => {
            if app.schedule_delays().is_some() {
                format!(
                    " search: {} robots, the schedule ",
                    app.scenario.robots.len()
                )
            } else {
                format!(
                    " search: delaying {} ",
                    robot_name(&app.scenario, app.delayed_robot())
                )
            }
        }
        PaneId::Joints => " joint angles, degrees ".to_string(),
        PaneId::Distances => format!(
            " distances at t = {} · margin {} mm ",
            app.sample_text(app.sample),
            format_number(app.scenario.margin_mm)
        ),
        PaneId::Warnings => " warnings ".to_string(),
    }
}

/// A pane's logical lines for an inner width of `width` columns.
#[must_use]
pub fn lines(app: &App, id: PaneId, width: usize, compact: bool) -> Vec<Line<'static>> {
    match id {
        PaneId::Summary => summary(app, compact),
        PaneId::Search => search(app),
        PaneId::Joints => joints(app, width),
        PaneId::Distances => distances(app, width),
        PaneId::Warnings => warnings(app),
    }
}

fn delay_text(d: Option<usize>) -> String {
    d.map_or_else(|| "none".to_string(), |d| d.to_string())
}

/// The volume pairs at the current sample under the delays in use, worst first.
fn pairs_now(app: &App) -> Vec<PairDistance> {
    let Some(analysis) = app.analysis() else {
        return Vec::new();
    };
    let (delays, k) = app.frame_at(app.sample);
    let mut pairs = analysis.tracks().group_pairs_at(delays.as_slice(), k);
    pairs.sort_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()));
    pairs
}

/// "left/L3-4 ↔ right/L5-6": both volumes with their robots' names.
fn pair_label(app: &App, p: &PairDistance) -> String {
    format!(
        "{} ↔ {}",
        volume_short(&app.scenario, p.a),
        volume_short(&app.scenario, p.b)
    )
}

/// A schedule by name: "robot 2 > robot 1 > robot 3, delays robot 2 0, robot 1 5, robot 3 11".
fn schedule_words(app: &App, order: &[usize], delays: &[Option<usize>]) -> String {
    let (order, delays) = text::order_and_delays(&app.scenario, order, delays);
    format!("{order}, delays {delays}")
}

/// Tenths of a millimetre, rounded half away from zero.
fn tenths(mm: f64) -> i64 {
    let t = (mm * 10.0).round();
    if t.is_finite() {
        // Distances in a work cell are far inside i64.
        #[allow(clippy::cast_possible_truncation)]
        let t = t as i64;
        t
    } else {
        0
    }
}

fn show_tenths(t: i64) -> String {
    let sign = if t < 0 { "-" } else { "" };
    let a = t.unsigned_abs();
    format!("{sign}{}.{}", a / 10, a % 10)
}

/// The worst clearance over the run under the delays in use: (sample, clearance, pair).
#[must_use]
pub fn worst_over_run(app: &App) -> Option<(usize, f64, Option<PairDistance>)> {
    let analysis = app.analysis()?;
    let timeline = app.timeline()?;
    let (k, c) = timeline
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, c)| (k, *c))?;
    let (delays, at) = app.frame_at(k);
    let pair = crate::draw::scene::worst_pair(analysis.tracks(), delays.as_slice(), at);
    Some((k, c, pair))
}

/// What would work when nothing does for the delayed robot: another robot's delay (with the
/// presses of `n` it takes), else holds at via points when they work, or a hint at the limits.
#[must_use]
pub fn what_might_work(app: &App) -> Option<String> {
    let analysis = app.analysis()?;
    if analysis.exact.delay.is_some() || app.schedule_delays().is_some() {
        return None;
    }
    let delayed = app.delayed_robot();
    let n = app.scenario.robots.len().max(1);
    let name = |r: usize| robot_name(&app.scenario, r);
    let best = analysis
        .other_robots
        .iter()
        .filter_map(|alt| alt.delay.map(|d| (alt.delayed_robot, d)))
        .min_by_key(|&(r, d)| (d, (r + n - delayed) % n));
    Some(match best {
        Some((r, d)) => {
            let presses = (r + n - delayed) % n;
            let press = if presses == 1 {
                "press n".to_string()
            } else {
                format!("press n {presses}×")
            };
            format!(
                "no delay of {} works — {press} to delay {} (needs {d})",
                name(delayed),
                name(r)
            )
        }
        None => match app.holds_makespan() {
            Some(m) => format!(
                "no start delay works, holds at via points do (makespan {}): H shows them, t \
                 applies them",
                app.sample_text(m)
            ),
            None => format!(
                "no delay of any robot up to {} works — try a larger max delay (E) or the \
                 bases further apart (c: the sweep)",
                analysis.max_delay()
            ),
        },
    })
}

/// How a plan in the summary is marked: the plan shown gets `· applied` or `· t applies` (or
/// nothing when `t` would change nothing), the other `· H shows`.
fn plan_mark(app: &App, shown: bool) -> String {
    if !shown {
        return " · H shows".to_string();
    }
    match app.plan_mark() {
        "" => String::new(),
        mark => format!(" · {mark}"),
    }
}

/// The holds at via points as an answer: the makespan beside the start delay's, then which
/// robot is held at which via point for how long, one hold a line.
fn holds_answer(app: &App, shown: bool, compact: bool) -> Vec<Line<'static>> {
    let style = Style::default()
        .fg(Color::Magenta)
        .add_modifier(Modifier::BOLD);
    let s = &app.scenario;
    let makespan = app
        .holds_makespan()
        .map_or_else(|| "?".to_string(), |m| app.sample_text(m));
    let schedule = app.holds_schedule().is_some();
    let start = match (app.holds_start_makespan(), schedule) {
        (Some(m), false) => format!("a start delay: {}", app.sample_text(m)),
        (Some(m), true) => format!("the start-delay schedule: {}", app.sample_text(m)),
        (None, false) => "no start delay works".to_string(),
        (None, true) => "no start-delay schedule works".to_string(),
    };
    let order = app
        .holds_schedule()
        .and_then(|h| h.best.as_ref())
        .map_or_else(String::new, |b| {
            let names: Vec<String> = b.order.iter().map(|&r| robot_name(s, r)).collect();
            format!(" (priority {})", names.join(" > "))
        });
    let head = if compact {
        // The compact layout's summary is all most screens show: one row where it can be.
        let vs = app.holds_start_makespan().map_or_else(
            || " (no delay works)".to_string(),
            |m| format!(" vs {}", app.sample_text(m)),
        );
        format!(
            " answer: holds, makespan {makespan}{vs}{}",
            plan_mark(app, shown)
        )
    } else {
        format!(
            " answer: holds at via points{order}, makespan {makespan} ({start}){}",
            plan_mark(app, shown)
        )
    };
    let mut lines = vec![Line::from(Span::styled(head, style))];
    let holds = app.holds_list();
    if holds.is_empty() {
        lines.push(Line::from("   no robot is held"));
    }
    for h in holds {
        let text = if compact {
            let place = if h.via_point == 0 {
                "at its start".to_string()
            } else {
                format!(
                    "at via point {} (its sample {})",
                    h.via_point,
                    app.sample_text(h.after_sample)
                )
            };
            format!(
                "   {} {} {place}",
                robot_name(s, h.robot),
                app.sample_text(h.samples)
            )
        } else {
            format!("   {}", text::hold(s, h))
        };
        lines.push(Line::from(Span::styled(
            text,
            Style::default().fg(Color::Magenta),
        )));
    }
    lines
}

/// The start delay (or the schedule) as an answer, after `prefix`; None when none works.
fn start_answer(
    app: &App,
    prefix: &str,
    shown: bool,
    second: bool,
    compact: bool,
) -> Option<Line<'static>> {
    let analysis = app.analysis()?;
    let style = Style::default()
        .fg(Color::Cyan)
        .add_modifier(Modifier::BOLD);
    let style = if second {
        Style::default().fg(Color::Cyan)
    } else {
        style
    };
    let makespan = || {
        let delays = app.start_delays();
        let m = app
            .scenario
            .robots
            .iter()
            .enumerate()
            .map(|(r, x)| x.motion.duration() + delays.of(r))
            .max()
            .unwrap_or(0);
        if second {
            format!(" (makespan {})", app.sample_text(m))
        } else {
            String::new()
        }
    };
    if let Some(best) = analysis.schedule.as_ref().and_then(|s| s.best.as_ref()) {
        return Some(Line::from(Span::styled(
            format!(
                "{prefix} schedule {}{}{}",
                schedule_words(app, &best.order, &best.delays),
                makespan(),
                plan_mark(app, shown)
            ),
            style,
        )));
    }
    let by = if compact && second { "" } else { " by" };
    match app.found {
        Some(found) if found.delay.is_some() => Some(Line::from(Span::styled(
            format!(
                "{prefix} delay {}{by} {}{}{}",
                robot_name(&app.scenario, app.delayed_robot()),
                seconds_text(app, found.delay),
                makespan(),
                plan_mark(app, shown)
            ),
            style,
        ))),
        _ => None,
    }
}

/// The answer: the best plan first (the holds, when they fix what no start delay does or
/// finish sooner; else the schedule or the found delay), the other after it, or what might
/// work.
fn answer(app: &App, compact: bool) -> Vec<Line<'static>> {
    let Some(analysis) = app.analysis() else {
        return vec![Line::from(Span::styled(
            app.working_text(),
            Style::default().fg(Color::Yellow),
        ))];
    };
    if analysis.as_programmed.collision_free {
        return vec![Line::from(Span::styled(
            " answer: no delay needed, collision-free as programmed",
            GOOD,
        ))];
    }
    let holds_shown = app.shown_plan == PlanKind::Holds;
    if app.holds_best() || holds_shown {
        let mut lines = holds_answer(app, holds_shown, compact);
        lines.extend(start_answer(app, " or:", !holds_shown, true, compact));
        return lines;
    }
    if let Some(line) = start_answer(app, " answer:", true, false, compact) {
        return vec![line];
    }
    vec![Line::from(Span::styled(
        format!(
            " {}",
            what_might_work(app).unwrap_or_else(|| "no delay found".to_string())
        ),
        Style::default().fg(Color::Yellow),
    ))]
}

fn summary(app: &App, compact: bool) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    if app.analysis().is_none() {
        lines.push(Line::from(Span::styled(
            format!(" {}", app.working_text()),
            Style::default().fg(Color::Yellow),
        )));
    } else {
        let pairs = pairs_now(app);
        lines.push(match pairs.first() {
            Some(p) if p.collided() => Line::from(vec![
                Span::styled(" now: COLLISION ", WARN),
                Span::raw(format!(
                    "{} {} mm",
                    pair_label(app, p),
                    format_number(p.clearance_mm().round())
                )),
            ]),
            Some(p) => Line::from(vec![
                Span::styled(" now: clear", GOOD),
                Span::raw(format!(
                    ", closest {} +{} mm",
                    pair_label(app, p),
                    format_number(p.clearance_mm().round())
                )),
            ]),
            None => Line::from(" now: no volume pairs"),
        });
        lines.extend(answer(app, compact));
        if let Some((k, c, pair)) = worst_over_run(app) {
            let label = pair.map_or_else(String::new, |p| format!(", {}", pair_label(app, &p)));
            let style = if c < 0.0 { WARN } else { Style::default() };
            let mut spans = vec![
                Span::raw(" worst: "),
                Span::styled(format!("{} mm", format_number(c.round())), style),
                Span::raw(format!(" at t = {}{label}", app.sample_text(k))),
            ];
            if c < 0.0
                && let Some(timeline) = app.timeline()
            {
                let hits = crate::plan::search::exact::intervals(timeline.iter().map(|c| *c < 0.0));
                spans.push(Span::raw(format!(
                    "; collides at t = {}",
                    format_intervals(&hits)
                )));
            }
            lines.push(Line::from(spans));
        }
    }
    if compact {
        let r = app.shown_robot();
        let (delays, at) = app.frame_at(app.sample);
        let mut spans = vec![Span::styled(
            format!(" {} θ:", robot_name(&app.scenario, r)),
            Style::default()
                .fg(robot_color(r))
                .add_modifier(Modifier::BOLD),
        )];
        if let Some(robot) = app.scenario.robots.get(r) {
            let pose = app.scenario.pose_at(r, delays.of(r), at);
            for (j, now) in pose.iter().enumerate() {
                let in_range = robot.model.joints.get(j).is_none_or(|jt| jt.in_range(*now));
                spans.push(Span::styled(
                    format!(" {now:.1}{}", if in_range { "" } else { "!" }),
                    if in_range { Style::default() } else { WARN },
                ));
            }
        }
        lines.push(Line::from(spans));
    }
    lines
}

fn search(app: &App) -> Vec<Line<'static>> {
    let Some(plan) = app.analysis() else {
        return vec![Line::from(Span::styled(
            format!(" {}", app.working_text()),
            Style::default().fg(Color::Yellow),
        ))];
    };
    let mut lines = Vec::new();
    lines.push(as_programmed_line(app, plan));
    let has_schedule = schedule_lines(app, plan, &mut lines);
    lines.extend(certification_line(app));
    // The single-robot searches: primary for two robots, secondary beside a schedule.
    let secondary = has_schedule;
    single_robot_lines(app, plan, secondary, &mut lines);
    lines.extend(found_line(app, secondary));
    lines.extend(holds_line(app));
    lines
}

/// The plan as programmed, in the words the command line uses, and where it collides.
fn as_programmed_line(app: &App, plan: &crate::plan::analysis::Analysis) -> Line<'static> {
    let words = text::as_programmed(&app.scenario, &plan.as_programmed);
    if plan.as_programmed.collision_free {
        return Line::from(Span::styled(format!(" {words}"), GOOD));
    }
    let hits = app.programmed_timeline().map_or_else(Vec::new, |t| {
        crate::plan::search::exact::intervals(t.iter().map(|c| *c < 0.0))
    });
    Line::from(Span::styled(
        format!(" {words}; collides at t = {}", format_intervals(&hits)),
        WARN,
    ))
}

/// The schedule of three or more robots, right under the verdict; whether it has one.
fn schedule_lines(
    app: &App,
    plan: &crate::plan::analysis::Analysis,
    lines: &mut Vec<Line<'static>>,
) -> bool {
    let schedule = plan.schedule.as_ref();
    let has_schedule = schedule.is_some_and(|s| s.best.is_some());
    // For three or more robots the schedule is the answer: it goes right under the verdict,
    // and the single-robot searches follow as what delaying one robot alone would do.
    if let Some(schedule) = schedule {
        match &schedule.best {
            Some(best) => {
                lines.push(Line::from(Span::styled(
                    format!(
                        " schedule {} · makespan {}{}",
                        schedule_words(app, &best.order, &best.delays),
                        best.makespan
                            .map_or_else(|| "?".to_string(), |m| app.sample_text(m)),
                        match (app.shown_plan, app.plan_mark()) {
                            (PlanKind::Holds, _) => " (H shows)".to_string(),
                            (_, "") => String::new(),
                            (_, mark) => format!(" ({mark})"),
                        }
                    ),
                    Style::default()
                        .fg(Color::Cyan)
                        .add_modifier(Modifier::BOLD),
                )));
                if !schedule.exhaustive {
                    lines.push(Line::from(Span::styled(
                        "   only the index order was tried",
                        DIM,
                    )));
                }
            }
            None => lines.push(Line::from(Span::styled(
                " schedule: no priority order works",
                WARN,
            ))),
        }
    }
    has_schedule
}

/// The certification of the delays in use, when it has been made.
fn certification_line(app: &App) -> Option<Line<'static>> {
    let c = app.certification()?;
    let (text, style) = if c.certified_clear {
        (
            format!(
                " between samples: CERTIFIED clear (≥ {:.0} mm)",
                c.worst_bound_mm
            ),
            GOOD,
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
    Some(Line::from(Span::styled(text, style)))
}

/// The single-robot searches (blind, heuristic, exact, other robots), and why none works.
fn single_robot_lines(
    app: &App,
    plan: &crate::plan::analysis::Analysis,
    secondary: bool,
    lines: &mut Vec<Line<'static>>,
) {
    let delayed = app.delayed_robot();
    let plain = if secondary { DIM } else { Style::default() };
    if secondary {
        lines.push(Line::from(Span::styled(
            format!(
                " delaying {} alone (the others start at once):",
                robot_name(&app.scenario, delayed)
            ),
            DIM,
        )));
    }
    if let Some(reason) = &plan.no_delay_reason {
        let reason = text::no_delay_reason(&app.scenario, reason, delayed, plan.max_delay());
        lines.push(if secondary {
            Line::from(Span::styled(format!("   {reason}"), DIM))
        } else {
            Line::from(Span::styled(
                format!(" NO DELAY WORKS: {reason}"),
                Style::default().fg(COLLISION_COLOR),
            ))
        });
        if let Some(hint) = what_might_work(app) {
            lines.push(Line::from(Span::styled(
                format!(" {hint}"),
                Style::default().fg(Color::Yellow),
            )));
        }
    }
    let indent = if secondary { "   " } else { " " };
    lines.push(Line::from(Span::styled(
        format!(
            "{indent}blind     delay {:>4}  {:>3} checks",
            delay_text(plan.blind.delay),
            plan.blind.checks
        ),
        plain,
    )));
    let mark = if plan.heuristic_reliable() {
        Span::raw("")
    } else {
        Span::styled("  ≠ exact!", WARN)
    };
    lines.push(Line::from(vec![
        Span::styled(
            format!(
                "{indent}heuristic delay {:>4}  {:>3} checks",
                delay_text(plan.heuristic.delay),
                plan.heuristic.checks
            ),
            plain,
        ),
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
            format!("{indent}  trace {}", trace.join(" ")),
            DIM,
        )));
    }
    let free = format_intervals(&plan.exact.free_delays);
    lines.push(Line::from(Span::styled(
        format!(
            "{indent}exact     delay {:>4}  free {}",
            seconds_text(app, plan.exact.delay),
            if free.is_empty() {
                "none".to_string()
            } else {
                free
            }
        ),
        plain,
    )));
    for alt in &plan.other_robots {
        lines.push(Line::from(Span::styled(
            format!(
                "{indent}delaying {} instead: {}",
                robot_name(&app.scenario, alt.delayed_robot),
                seconds_text(app, alt.delay)
            ),
            DIM,
        )));
    }
}

/// The delay shown and where it came from.
fn found_line(app: &App, secondary: bool) -> Option<Line<'static>> {
    let found = app.found?;
    let text = if secondary {
        format!(
            "   found by {}: {} (the schedule is {})",
            found.source.name(),
            delay_text(found.delay),
            if app.t_offer().is_some() {
                "what t applies"
            } else {
                "the answer"
            }
        )
    } else {
        let applied = if app.holds_applied() {
            "not applied (the holds are)"
        } else if app.delay_applied {
            "applied"
        } else if app.shown_plan == PlanKind::Holds {
            "not applied (H shows it)"
        } else if app.t_offer().is_some() {
            "not applied (t)"
        } else {
            "not applied"
        };
        format!(
            " found by {}: {} — {applied}",
            found.source.name(),
            seconds_text(app, found.delay)
        )
    };
    Some(Line::from(Span::styled(
        text,
        if secondary { DIM } else { BOLD },
    )))
}

/// Holds at via points (two robots) when they hold a robot past its start: beside the
/// start delay, or why there are none.
fn holds_line(app: &App) -> Option<Line<'static>> {
    if !app.holds_worth_a_key() {
        return None;
    }
    let shown = app.shown_plan == PlanKind::Holds;
    Some(Line::from(Span::styled(
        format!(
            " {}{}",
            app.holds_text(),
            if shown { "" } else { " (H shows)" }
        ),
        if shown {
            Style::default().fg(Color::Magenta)
        } else {
            DIM
        },
    )))
}

/// A delay as shown where there is room: `7`, `7 (0.14 s)` with a sampling period, `none`.
fn seconds_text(app: &App, d: Option<usize>) -> String {
    d.map_or_else(|| "none".to_string(), |d| app.sample_text(d))
}

fn joints(app: &App, width: usize) -> Vec<Line<'static>> {
    let (delays, at) = app.frame_at(app.sample);
    let robots = &app.scenario.robots;
    let n = robots.len().max(1);
    let selected = app.shown_robot();
    let name_style = |r: usize| {
        let mut s = Style::default()
            .fg(robot_color(r))
            .add_modifier(Modifier::BOLD);
        if r == selected {
            s = s.add_modifier(Modifier::UNDERLINED);
        }
        s
    };
    let value = |r: usize, j: usize| -> (f64, bool) {
        let now = app.scenario.pose_at(r, delays.of(r), at)[j];
        let ok = robots
            .get(r)
            .and_then(|robot| robot.model.joints.get(j))
            .is_none_or(|joint| joint.in_range(now));
        (now, ok)
    };
    let mut lines = Vec::new();
    // Now, start→end for every robot where that fits; else now for every robot and the
    // selected robot's start→end underneath.
    let full = 4 + n * 18 <= width;
    let col = if full { 18 } else { 9 };
    let now_only = !full && 4 + n * col <= width;
    if full || now_only {
        let mut header = vec![Span::styled(" θ  ", DIM)];
        for (r, robot) in robots.iter().enumerate() {
            let name = text_fit::fit_str(&robot.name, col - 1);
            header.push(Span::styled(
                format!("{name:<w$} ", w = col - 1),
                name_style(r),
            ));
        }
        lines.push(Line::from(header));
        let joints = robots
            .iter()
            .map(|r| r.model.joints.len())
            .max()
            .unwrap_or(0);
        for j in 0..joints {
            let mut spans = vec![Span::styled(format!(" θ{} ", j + 1), DIM)];
            for (r, robot) in robots.iter().enumerate() {
                if j >= robot.model.joints.len() {
                    spans.push(Span::raw(format!("{:<col$}", "")));
                    continue;
                }
                let (now, ok) = value(r, j);
                let flag = if ok { " " } else { "!" };
                let text = if full {
                    format!(
                        "{now:>7.1}{flag}{:>4}→{:<5}",
                        format_number(
                            robot
                                .motion
                                .start_deg()
                                .get(j)
                                .copied()
                                .unwrap_or(0.0)
                                .round()
                        ),
                        format_number(
                            robot
                                .motion
                                .end_deg()
                                .get(j)
                                .copied()
                                .unwrap_or(0.0)
                                .round()
                        )
                    )
                } else {
                    format!("{now:>7.1}{flag}")
                };
                let style = if ok { Style::default() } else { WARN };
                spans.push(Span::styled(format!("{text:<col$}"), style));
            }
            lines.push(Line::from(spans));
        }
        lines.push(Line::from(Span::styled(
            if full {
                " now start→end; ! and red: out of range"
            } else {
                " now; ! and red: out of range"
            },
            DIM,
        )));
        if now_only && let Some(robot) = robots.get(selected) {
            let (start, end) = (robot.motion.start_deg(), robot.motion.end_deg());
            let ends: Vec<String> = start
                .iter()
                .zip(end.iter())
                .enumerate()
                .map(|(j, (a, b))| {
                    format!(
                        "θ{} {}→{}",
                        j + 1,
                        format_number(a.round()),
                        format_number(b.round())
                    )
                })
                .collect();
            lines.push(Line::from(vec![
                Span::styled(format!(" {} start→end: ", robot.name), name_style(selected)),
                Span::raw(ends.join(", ")),
                Span::styled(" (R: next robot)", DIM),
            ]));
        }
    } else {
        for (r, robot) in robots.iter().enumerate() {
            let mut spans = vec![Span::styled(format!(" {}:", robot.name), name_style(r))];
            for j in 0..robot.model.joints.len() {
                let (now, ok) = value(r, j);
                spans.push(Span::styled(
                    format!(" θ{} {now:.1}{}", j + 1, if ok { "" } else { "!" }),
                    if ok { Style::default() } else { WARN },
                ));
            }
            lines.push(Line::from(spans));
        }
        lines.push(Line::from(Span::styled(
            " now; ! and red: out of range",
            DIM,
        )));
    }
    lines
}

fn thresholds(app: &App) -> String {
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
    let mut out = Vec::new();
    for (i, (ka, ra)) in radii.iter().enumerate() {
        for (kb, rb) in radii.iter().skip(i) {
            out.push(format!(
                "{}-{} {}",
                &ka[..3],
                &kb[..3],
                show_tenths(tenths(ra + rb + margin))
            ));
        }
    }
    out.join(", ")
}

fn distances(app: &App, width: usize) -> Vec<Line<'static>> {
    let margin = Line::from(vec![
        Span::styled(
            format!(" margin {} mm", format_number(app.scenario.margin_mm)),
            BOLD,
        ),
        Span::styled(" (+/- change) · ", DIM),
        Span::raw(format!("thresholds {}", thresholds(app))),
    ]);
    let mut lines = Vec::new();
    if app.analysis().is_none() {
        lines.push(Line::from(format!(" {}", app.working_text())));
        lines.push(margin);
        return lines;
    }
    // Grouped by robot pair, a header row naming both robots, then each pair of volumes by
    // its short names: no number is ever both a robot's and a volume's. The groups go worst
    // first, as the pairs within each.
    let mut pairs = pairs_now(app);
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for p in &pairs {
        if !groups.contains(&(p.a.robot, p.b.robot)) {
            groups.push((p.a.robot, p.b.robot));
        }
    }
    pairs.sort_by_key(|p| {
        groups
            .iter()
            .position(|g| *g == (p.a.robot, p.b.robot))
            .unwrap_or(usize::MAX)
    });
    let labels: Vec<String> = pairs
        .iter()
        .map(|p| {
            format!(
                "{} ↔ {}",
                text::volume_abbrev(&app.scenario, p.a),
                text::volume_abbrev(&app.scenario, p.b)
            )
        })
        .collect();
    let group_title = |(a, b): (usize, usize)| {
        format!(
            "{} ↔ {}",
            robot_name(&app.scenario, a),
            robot_name(&app.scenario, b)
        )
    };
    // One robot pair (two robots): its names head the label column; several: each group
    // gets its own row.
    let single = match groups.as_slice() {
        [g] => Some(*g),
        _ => None,
    };
    let label_w = labels
        .iter()
        .map(|l| text_fit::str_width(l))
        .chain(single.map(|g| text_fit::str_width(&group_title(g))))
        .max()
        .unwrap_or(7)
        .max(7);
    // Numbers in tenths of a millimetre: clear is dist − thr of the printed values.
    let cells: Vec<(String, String, String, bool)> = pairs
        .iter()
        .map(|p| {
            let (d, t) = (tenths(p.distance_mm), tenths(p.threshold_mm));
            (
                show_tenths(d),
                show_tenths(t),
                show_tenths(d - t),
                p.collided(),
            )
        })
        .collect();
    let num_w = |k: usize| {
        cells
            .iter()
            .map(|c| match k {
                0 => c.0.len(),
                1 => c.1.len(),
                _ => c.2.len(),
            })
            .max()
            .unwrap_or(4)
            .max(4)
    };
    let (dw, tw, cw) = (num_w(0), num_w(1), num_w(2).max(5));
    let numbers_w = dw + 3 + tw + 3 + cw;
    let row_w = 1 + label_w + 1 + numbers_w;
    // A pair and its numbers on one row where they fit (with "HIT" or "ok" after them); else
    // the pair on one row and its numbers indented under it, so that no row wraps mid-sum.
    let two_rows = row_w + 4 > width;
    let room = if two_rows { 3 + numbers_w } else { row_w };
    let (hit, safe) = if room + 10 <= width {
        (" COLLISION", " safe")
    } else {
        (" HIT", " ok")
    };
    let group_line = |(a, b): (usize, usize), rest: String| {
        let pad = label_w.saturating_sub(text_fit::str_width(&group_title((a, b))));
        Line::from(vec![
            Span::raw(" "),
            Span::styled(
                robot_name(&app.scenario, a),
                Style::default()
                    .fg(robot_color(a))
                    .add_modifier(Modifier::BOLD),
            ),
            Span::raw(" ↔ "),
            Span::styled(
                robot_name(&app.scenario, b),
                Style::default()
                    .fg(robot_color(b))
                    .add_modifier(Modifier::BOLD),
            ),
            Span::styled(
                if rest.is_empty() {
                    String::new()
                } else {
                    format!("{:pad$}{rest}", "")
                },
                DIM,
            ),
        ])
    };
    let numbers_head = format!("{:>dw$} − {:>tw$} = {:>cw$}", "dist", "thr", "clear");
    let mut group = single;
    match (single, two_rows) {
        (Some(g), false) => lines.push(group_line(g, format!(" {numbers_head}"))),
        (None, false) => lines.push(Line::from(Span::styled(
            format!(" {:<label_w$} {numbers_head}", "volumes"),
            DIM,
        ))),
        (_, true) => {
            lines.push(Line::from(Span::styled(" volumes", DIM)));
            lines.push(Line::from(Span::styled(format!("   {numbers_head}"), DIM)));
            if let Some(g) = single {
                lines.push(group_line(g, String::new()));
            }
        }
    }
    for ((p, label), (d, t, c, collided)) in pairs.iter().zip(&labels).zip(&cells) {
        if group != Some((p.a.robot, p.b.robot)) {
            group = Some((p.a.robot, p.b.robot));
            lines.push(group_line((p.a.robot, p.b.robot), String::new()));
        }
        let state = if *collided {
            Span::styled(hit, WARN)
        } else {
            Span::styled(safe, GOOD)
        };
        if two_rows {
            lines.push(Line::from(format!(" {label}")));
            lines.push(Line::from(vec![
                Span::raw(format!("   {d:>dw$} − {t:>tw$} = {c:>cw$}")),
                state,
            ]));
        } else {
            lines.push(Line::from(vec![
                Span::raw(format!(" {label:<label_w$} {d:>dw$} − {t:>tw$} = {c:>cw$}")),
                state,
            ]));
        }
    }
    // What the short volume names stand for, where they are short for something.
    let mut legend: Vec<String> = Vec::new();
    for p in &pairs {
        for id in [p.a, p.b] {
            let (short, long) = (
                text::volume_abbrev(&app.scenario, id),
                text::volume_name(&app.scenario, id),
            );
            let item = format!("{short} = {long}");
            if short != long && !legend.contains(&item) {
                legend.push(item);
            }
        }
    }
    legend.push("mm; clear = dist − thr".to_string());
    lines.push(Line::from(Span::styled(
        format!(" {}", legend.join("; ")),
        DIM,
    )));
    lines.push(margin);
    lines
}

fn warnings(app: &App) -> Vec<Line<'static>> {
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
    for w in &app.scenario.load_warnings {
        lines.push(Line::from(format!(" {w}")));
    }
    if let Some(schedule) = app.analysis().and_then(|a| a.schedule.as_ref()) {
        for note in &schedule.notes {
            lines.push(Line::from(Span::styled(
                format!(" {}", text::schedule_note(note)),
                DIM,
            )));
        }
    }
    lines
}

/// Whether a pane has anything to say (the warnings pane hides when there are none).
#[must_use]
pub fn has_content(app: &App, id: PaneId) -> bool {
    id != PaneId::Warnings || !warnings(app).is_empty()
}

/// The warnings pane's lines, or "none".
#[must_use]
pub fn warnings_or_none(app: &App) -> Vec<Line<'static>> {
    let w = warnings(app);
    if w.is_empty() {
        vec![Line::from(Span::styled(" none", DIM))]
    } else {
        w
    }
}
