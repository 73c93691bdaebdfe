//! Text, CSV and JSON for the headless commands.

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::certify::{Certification, certify};
use crate::cli::CliError;
use crate::collision::{PairDistance, Tracks, VolumeId};
use crate::plan::Plan;
use crate::programme::{format_intervals, format_number, programme_text, schedule};
use crate::scenario::Scenario;
use crate::schedule::{OrderResult, Schedule, best_order};
use crate::sweep;

/// Output format of commands that offer several.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Readable text.
    Text,
    /// One JSON document.
    Json,
    /// CSV with a header row.
    Csv,
}

impl Format {
    /// From the `--json` and `--csv` flags.
    #[must_use]
    pub fn pick(json: bool, csv: bool) -> Self {
        if json {
            Self::Json
        } else if csv {
            Self::Csv
        } else {
            Self::Text
        }
    }
}

fn robot_name(s: &Scenario, r: usize) -> String {
    s.robots
        .get(r)
        .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
}

/// "robot 1 links 3-4".
#[must_use]
pub fn volume_label(s: &Scenario, id: VolumeId) -> String {
    let vol = s
        .robots
        .get(id.robot)
        .and_then(|r| r.model.volumes.get(id.volume))
        .map_or_else(|| format!("volume {}", id.volume + 1), |v| v.name.clone());
    format!("{} {vol}", robot_name(s, id.robot))
}

fn delay_text(d: Option<usize>) -> String {
    d.map_or_else(|| "none found".to_string(), |d| d.to_string())
}

fn pretty(value: &Value) -> String {
    let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| "{}".to_string());
    s.push('\n');
    s
}

fn mm(x: f64) -> Value {
    if x.is_finite() {
        json!((x * 1e6).round() / 1e6)
    } else {
        Value::Null
    }
}

/// The plan as a JSON value (keys documented in the README).
#[must_use]
pub fn plan_json(s: &Scenario, p: &Plan, extras: &PlanExtras) -> Value {
    json!({
        "scenario": s.name,
        "samples": s.samples,
        "margin_mm": s.margin_mm,
        "delayed_robot": p.delayed_robot + 1,
        "delayed_robot_chosen_by": if s.choose_waiting_robot { "planner: the shorter wait" } else { "scenario" },
        "max_delay": p.max_delay,
        "collision_free_at_zero_delay": p.collision_free_at_zero_delay,
        "min_clearance_mm": mm(p.min_clearance_mm),
        "worst_at_zero_delay": p.worst_at_zero.map(|(k, pair)| json!({
            "k": k,
            "a": volume_label(s, pair.a),
            "b": volume_label(s, pair.b),
            "distance_mm": mm(pair.distance_mm),
            "threshold_mm": mm(pair.threshold_mm),
        })),
        "blind": { "delay": p.blind.delay, "checks": p.blind.checks },
        "heuristic": {
            "delay": p.heuristic.delay,
            "checks": p.heuristic.checks,
            "trace": p.heuristic.trace.iter().map(|&(d, c)| json!([d, c])).collect::<Vec<_>>(),
        },
        "exact": {
            "delay": p.exact.delay,
            "free_delays": p.exact.free_delays.iter().map(|&(a, b)| json!([a, b])).collect::<Vec<_>>(),
        },
        "heuristic_reliable": p.heuristic_reliable,
        "heuristic_warning": p.heuristic_warning,
        "no_delay_reason": p.no_delay_reason,
        "other_robots": p.other_robots.iter().map(|o| json!({
            "delayed_robot": o.delayed_robot + 1,
            "name": robot_name(s, o.delayed_robot),
            "delay": o.delay,
        })).collect::<Vec<_>>(),
        "warnings": s.range_warnings().iter().map(|w| w.describe(s)).collect::<Vec<_>>(),
        "certified_clear": extras.at_delay.as_ref().is_some_and(|c| c.certified_clear),
        "certified_delay": extras.certified_delay,
        "certification": {
            "at_zero_delay": certification_json(s, &extras.at_zero),
            "at_minimal_delay": extras.at_delay.as_ref().map(|c| certification_json(s, c)),
            "with_schedule": extras.at_schedule.as_ref().map(|c| certification_json(s, c)),
        },
        "schedule": extras.schedule.as_ref().map(|sch| schedule_json(s, sch)),
    })
}

/// What `plan` reports beyond the searches: safety between samples and the N-robot schedule.
#[derive(Debug, Clone)]
pub struct PlanExtras {
    /// Certification of the plan as programmed.
    pub at_zero: Certification,
    /// Certification with the exact minimal delay applied, when there is one.
    pub at_delay: Option<Certification>,
    /// Prioritized schedule, for three or more robots.
    pub schedule: Option<Schedule>,
    /// Certification with the best schedule's delays applied.
    pub at_schedule: Option<Certification>,
    /// The smallest free delay that is also certified clear between samples.
    pub certified_delay: Option<usize>,
}

impl PlanExtras {
    /// Computes them.
    #[must_use]
    pub fn new(s: &Scenario, p: &Plan, tracks: &Tracks) -> Self {
        let zero = vec![0; s.robots.len()];
        let at_delay = p.exact.delay.map(|d| {
            let mut delays = zero.clone();
            if let Some(slot) = delays.get_mut(p.delayed_robot) {
                *slot = d;
            }
            certify(s, tracks, &delays)
        });
        let schedule = (s.robots.len() >= 3).then(|| best_order(s, tracks));
        let at_schedule = schedule
            .as_ref()
            .and_then(|sch| sch.best.as_ref())
            .and_then(OrderResult::full_delays)
            .map(|delays| certify(s, tracks, &delays));
        let certified_delay = p
            .exact
            .free_delays
            .iter()
            .flat_map(|&(lo, hi)| lo..=hi)
            .find(|&d| {
                let mut delays = zero.clone();
                if let Some(slot) = delays.get_mut(p.delayed_robot) {
                    *slot = d;
                }
                certify(s, tracks, &delays).certified_clear
            });
        Self {
            at_zero: certify(s, tracks, &zero),
            at_delay,
            schedule,
            at_schedule,
            certified_delay,
        }
    }
}

fn certification_json(s: &Scenario, c: &Certification) -> Value {
    json!({
        "certified_clear": c.certified_clear,
        "clear_at_samples": c.clear_at_samples,
        "worst_bound_mm": mm(c.worst_bound_mm),
        "max_step_mm": c.max_step_mm.iter().map(|&x| mm(x)).collect::<Vec<_>>(),
        "verdict": c.describe(s),
    })
}

fn schedule_json(s: &Scenario, sch: &Schedule) -> Value {
    let order = |o: &OrderResult| {
        json!({
            "order": o.order.iter().map(|r| r + 1).collect::<Vec<_>>(),
            "delays": o.delays,
            "makespan": o.makespan,
            "blocked": o.blocked,
        })
    };
    json!({
        "best": sch.best.as_ref().map(order),
        "best_text": sch.best.as_ref().map(|b| b.describe(s)),
        "exhaustive": sch.exhaustive,
        "note": sch.note,
        "orders": sch.orders.iter().map(order).collect::<Vec<_>>(),
    })
}

/// `workcell plan`.
#[must_use]
pub fn plan(s: &Scenario, json: bool) -> String {
    let tracks = Tracks::new(s);
    let p = Plan::with_tracks(s, &tracks);
    let extras = PlanExtras::new(s, &p, &tracks);
    if json {
        return pretty(&plan_json(s, &p, &extras));
    }
    let mut o = String::new();
    let _ = writeln!(o, "scenario: {}", s.name);
    let _ = writeln!(
        o,
        "T = {} samples, margin {} mm, delayed robot: {} ({}{}), max delay {}",
        s.samples,
        format_number(s.margin_mm),
        robot_name(s, p.delayed_robot),
        p.delayed_robot + 1,
        if s.choose_waiting_robot {
            ", chosen for the shorter wait"
        } else {
            ""
        },
        p.max_delay
    );
    match p.worst_at_zero {
        Some((k, pair)) => {
            let state = if p.collision_free_at_zero_delay {
                "collision-free"
            } else {
                "COLLIDES"
            };
            let _ = writeln!(
                o,
                "as programmed: {state}; min clearance {:.1} mm at sample {k} ({} vs {})",
                p.min_clearance_mm,
                volume_label(s, pair.a),
                volume_label(s, pair.b)
            );
        }
        None => {
            let _ = writeln!(o, "as programmed: collision-free (no volume pairs)");
        }
    }
    let _ = writeln!(
        o,
        "blind search:     delay {} ({} checks)",
        delay_text(p.blind.delay),
        p.blind.checks
    );
    let trace: Vec<String> = p
        .heuristic
        .trace
        .iter()
        .map(|&(d, c)| format!("{d} {}", if c { "collides" } else { "free" }))
        .collect();
    let _ = writeln!(
        o,
        "heuristic search: delay {} ({} checks){}",
        delay_text(p.heuristic.delay),
        p.heuristic.checks,
        if trace.is_empty() {
            String::new()
        } else {
            format!(": {}", trace.join(", "))
        }
    );
    let free = format_intervals(&p.exact.free_delays, "..=");
    let _ = writeln!(
        o,
        "exact search:     delay {}; free delays {}",
        delay_text(p.exact.delay),
        if free.is_empty() {
            "none".to_string()
        } else {
            free
        }
    );
    if let Some(w) = &p.heuristic_warning {
        let _ = writeln!(o, "heuristic WARNING: {w}");
    }
    for alt in &p.other_robots {
        let _ = writeln!(
            o,
            "delaying {} instead: delay {}",
            robot_name(s, alt.delayed_robot),
            delay_text(alt.delay)
        );
    }
    if let Some(reason) = &p.no_delay_reason {
        let _ = writeln!(o, "NO DELAY WORKS: {reason}");
    }
    let _ = writeln!(
        o,
        "between samples, as programmed: {}",
        extras.at_zero.describe(s)
    );
    if let (Some(c), Some(d)) = (&extras.at_delay, p.exact.delay) {
        let _ = writeln!(o, "between samples, with delay {d}: {}", c.describe(s));
        if !c.certified_clear {
            let _ = match extras.certified_delay {
                Some(cd) => writeln!(o, "smallest delay certified clear between samples: {cd}"),
                None => writeln!(
                    o,
                    "no free delay up to {} is certified clear between samples",
                    p.max_delay
                ),
            };
        }
    }
    if let Some(sch) = &extras.schedule {
        match &sch.best {
            Some(best) => {
                let _ = writeln!(o, "prioritized schedule, best order: {}", best.describe(s));
            }
            None => {
                let _ = writeln!(o, "prioritized schedule: no priority order works");
            }
        }
        for other in sch.orders.iter().filter(|x| Some(*x) != sch.best.as_ref()) {
            let _ = writeln!(o, "  order {}", other.describe(s));
        }
        if let Some(note) = &sch.note {
            let _ = writeln!(o, "  {note}");
        }
        if let Some(c) = &extras.at_schedule {
            let _ = writeln!(o, "between samples, with the schedule: {}", c.describe(s));
        }
    }
    for w in s.range_warnings() {
        let _ = writeln!(o, "warning: {}", w.describe(s));
    }
    o
}

fn pair_json(s: &Scenario, p: &PairDistance) -> Value {
    json!({
        "a": volume_label(s, p.a),
        "b": volume_label(s, p.b),
        "distance_mm": mm(p.distance_mm),
        "threshold_mm": mm(p.threshold_mm),
        "clearance_mm": mm(p.clearance_mm()),
        "collided": p.collided(),
        "closest_a_mm": [mm(p.closest.on_first.x), mm(p.closest.on_first.y), mm(p.closest.on_first.z)],
        "closest_b_mm": [mm(p.closest.on_second.x), mm(p.closest.on_second.y), mm(p.closest.on_second.z)],
    })
}

/// `workcell distances`.
#[must_use]
pub fn distances(s: &Scenario, delay: usize, format: Format) -> String {
    let tracks = Tracks::new(s);
    let mut delays = vec![0; s.robots.len()];
    if let Some(d) = delays.get_mut(s.delayed_robot) {
        *d = delay;
    }
    let rows: Vec<(usize, Vec<PairDistance>)> = (0..=tracks.horizon(&delays))
        .map(|k| (k, tracks.pairs_at(&delays, k)))
        .collect();
    let clearance = |pairs: &[PairDistance]| {
        pairs
            .iter()
            .map(PairDistance::clearance_mm)
            .fold(f64::INFINITY, f64::min)
    };
    match format {
        Format::Json => pretty(&json!({
            "scenario": s.name,
            "delayed_robot": s.delayed_robot + 1,
            "delay": delay,
            "margin_mm": s.margin_mm,
            "samples": rows.iter().map(|(k, pairs)| json!({
                "k": k,
                "clearance_mm": mm(clearance(pairs)),
                "pairs": pairs.iter().map(|p| pair_json(s, p)).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        })),
        Format::Csv => {
            let mut o = String::from("k,a,b,distance_mm,threshold_mm,clearance_mm,collided\n");
            for (k, pairs) in &rows {
                for p in pairs {
                    let _ = writeln!(
                        o,
                        "{k},{},{},{:.6},{:.6},{:.6},{}",
                        volume_label(s, p.a),
                        volume_label(s, p.b),
                        p.distance_mm,
                        p.threshold_mm,
                        p.clearance_mm(),
                        p.collided()
                    );
                }
            }
            o
        }
        Format::Text => {
            let mut o = format!(
                "'{}': {} delayed by {delay}, margin {} mm\n   k  clearance_mm  worst pair\n",
                s.name,
                robot_name(s, s.delayed_robot),
                format_number(s.margin_mm)
            );
            for (k, pairs) in &rows {
                let worst = pairs
                    .iter()
                    .min_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()));
                let _ = match worst {
                    Some(w) => writeln!(
                        o,
                        "{k:>4}  {:>12.1}  {} vs {}{}",
                        w.clearance_mm(),
                        volume_label(s, w.a),
                        volume_label(s, w.b),
                        if w.collided() { "  COLLISION" } else { "" }
                    ),
                    None => writeln!(o, "{k:>4}  (no pairs)"),
                };
            }
            o
        }
    }
}

/// `workcell sweep`.
///
/// # Errors
/// A bad range or a scenario without exactly two robots.
pub fn sweep(
    s: &Scenario,
    from: f64,
    to: f64,
    step: f64,
    format: Format,
) -> Result<String, CliError> {
    let distances = sweep::distances(from, to, step).map_err(|e| CliError::Flag(e.to_string()))?;
    let rows =
        sweep::sweep(s, &distances).map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
    let free_from = sweep::collision_free_from_mm(&rows);
    Ok(match format {
        Format::Json => pretty(&json!({
            "scenario": s.name,
            "delayed_robot": s.delayed_robot + 1,
            "rows": rows.iter().map(|r| json!({ "base_distance_mm": r.base_distance_mm, "delay": r.delay })).collect::<Vec<_>>(),
            "collision_free_from_mm": free_from,
        })),
        Format::Csv => {
            let mut o = String::from("base_distance_mm,delay\n");
            for r in &rows {
                let _ = writeln!(
                    o,
                    "{},{}",
                    format_number(r.base_distance_mm),
                    r.delay.map_or_else(String::new, |d| d.to_string())
                );
            }
            o
        }
        Format::Text => {
            let mut o = format!(
                "'{}': delay of {} against base distance\n",
                s.name,
                robot_name(s, s.delayed_robot)
            );
            let _ = writeln!(o, "base_distance_mm  delay");
            for r in &rows {
                let _ = writeln!(
                    o,
                    "{:>16}  {}",
                    format_number(r.base_distance_mm),
                    r.delay
                        .map_or_else(|| "none works".to_string(), |d| d.to_string())
                );
            }
            let _ = match free_from {
                Some(d) => writeln!(
                    o,
                    "collision-free without delay from {} mm on",
                    format_number(d)
                ),
                None => writeln!(o, "collisions remain at the largest distance swept"),
            };
            o
        }
    })
}

/// `workcell sweep --margin-from … --margin-to … --margin-step …`: base distance × margin.
///
/// # Errors
/// A bad range or a scenario without exactly two robots.
pub fn sweep_with_margin(
    s: &Scenario,
    (from, to, step): (f64, f64, f64),
    (m_from, m_to, m_step): (f64, f64, f64),
    format: Format,
) -> Result<String, CliError> {
    let distances = sweep::distances(from, to, step).map_err(|e| CliError::Flag(e.to_string()))?;
    let margins = sweep::distances(m_from, m_to, m_step).map_err(|e| {
        CliError::Flag(format!(
            "margin {}",
            e.to_string().replace("--", "--margin-")
        ))
    })?;
    let mut grid = Vec::with_capacity(margins.len());
    for &margin in &margins {
        let mut at = s.clone();
        at.margin_mm = margin;
        let rows = sweep::sweep(&at, &distances)
            .map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
        grid.push((margin, rows));
    }
    Ok(match format {
        Format::Json => pretty(&json!({
            "scenario": s.name,
            "delayed_robot": s.delayed_robot + 1,
            "rows": grid.iter().flat_map(|(m, rows)| rows.iter().map(move |r| json!({
                "base_distance_mm": r.base_distance_mm, "margin_mm": m, "delay": r.delay,
            }))).collect::<Vec<_>>(),
            "collision_free_from_mm": grid.iter().map(|(m, rows)| json!({
                "margin_mm": m, "from_mm": sweep::collision_free_from_mm(rows),
            })).collect::<Vec<_>>(),
        })),
        _ => {
            let mut o = String::from("base_distance_mm,margin_mm,delay\n");
            for (m, rows) in &grid {
                for r in rows {
                    let _ = writeln!(
                        o,
                        "{},{},{}",
                        format_number(r.base_distance_mm),
                        format_number(*m),
                        r.delay.map_or_else(String::new, |d| d.to_string())
                    );
                }
            }
            o
        }
    })
}

/// `workcell check`.
#[must_use]
pub fn check(s: &Scenario, json: bool) -> String {
    let warnings: Vec<String> = s.range_warnings().iter().map(|w| w.describe(s)).collect();
    if json {
        return pretty(&json!({
            "scenario": s.name,
            "valid": true,
            "robots": s.robots.len(),
            "samples": s.samples,
            "warnings": warnings,
        }));
    }
    let mut o = format!(
        "{}: valid ({} robots, T = {} samples)\n",
        s.name,
        s.robots.len(),
        s.samples
    );
    for w in warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

/// `workcell programme`.
#[must_use]
pub fn programme(s: &Scenario, delay: Option<usize>, json: bool) -> String {
    let (delay, note) = match delay {
        Some(d) => (d, None),
        None => {
            let p = Plan::new(s);
            match p.exact.delay {
                Some(d) => (d, None),
                None => (
                    0,
                    p.no_delay_reason
                        .or_else(|| Some("no delay works".to_string())),
                ),
            }
        }
    };
    let mut delays = vec![0; s.robots.len()];
    if let Some(d) = delays.get_mut(s.delayed_robot) {
        *d = delay;
    }
    // With three or more robots and no delay given, the prioritized schedule is the programme.
    let mut note = note;
    let mut from_schedule = false;
    if s.robots.len() >= 3 && note.is_some() {
        let tracks = Tracks::new(s);
        if let Some(full) = best_order(s, &tracks)
            .best
            .as_ref()
            .and_then(OrderResult::full_delays)
        {
            delays = full;
            note = None;
            from_schedule = true;
        }
    }
    if json {
        return pretty(&json!({
            "scenario": s.name,
            "from_schedule": from_schedule,
            "delayed_robot": s.delayed_robot + 1,
            "delay": if note.is_some() { Value::Null } else { json!(delay) },
            "no_delay_reason": note,
            "robots": schedule(s, &delays).iter().map(|r| json!({
                "name": r.name,
                "delay": r.delay,
                "from": r.from,
                "to": r.to,
                "kind": r.motion.kind_name(),
                "coefficients_in_t_minus_delay": r.motion.coefficients(),
            })).collect::<Vec<_>>(),
        }));
    }
    let mut o = String::new();
    if let Some(reason) = note {
        let _ = writeln!(
            o,
            "NO DELAY WORKS, so the programme is shown unchanged: {reason}\n"
        );
    }
    if from_schedule {
        let _ = writeln!(
            o,
            "delays from the best prioritized schedule (see `workcell plan`)\n"
        );
    }
    o.push_str(&programme_text(s, &delays));
    o
}
