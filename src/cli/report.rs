//! Text, CSV and JSON for the headless commands: formatting only.
//!
//! Every command reads an [`Analysis`] (or, for `distances` and `check`, the tracks and the
//! scenario); JSON comes from the `Serialize` report types here, text from the same values
//! through [`crate::text`].

use std::fmt::Write as _;

use serde::Serialize;

use crate::analysis::{Analysis, ChosenBy};
use crate::certify::Certification;
use crate::cli::CliError;
use crate::collision::{PairDistance, Tracks};
use crate::delays::Delays;
use crate::programme::{programme_text, schedule};
use crate::scenario::Scenario;
use crate::search::priority::{OrderResult, Schedule};
use crate::sweep;
use crate::text::{self, delay_or_none, format_intervals, format_number, robot_name, volume_label};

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

/// A length in mm as JSON: rounded to 1e-6 mm, `null` when not finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mm(pub f64);

impl Serialize for Mm {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0.is_finite() {
            let x = (self.0 * 1e6).round() / 1e6;
            // Never -0.
            s.serialize_f64(if x == 0.0 { 0.0 } else { x })
        } else {
            s.serialize_none()
        }
    }
}

fn pretty<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| "{}".to_string());
    s.push('\n');
    s
}

/// `plan --json`.
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// Scenario name.
    pub scenario: String,
    /// T.
    pub samples: usize,
    /// The margin, mm.
    pub margin_mm: f64,
    /// The delayed robot, 1-based.
    pub delayed_robot: usize,
    /// Who chose it.
    pub delayed_robot_chosen_by: &'static str,
    /// The largest delay tried.
    pub max_delay: usize,
    /// Instants checked between samples.
    pub substeps: usize,
    /// No collision at any sample as programmed.
    pub collision_free_at_zero_delay: bool,
    /// The smallest clearance at delay 0.
    pub min_clearance_mm: Mm,
    /// Where it is.
    pub worst_at_zero_delay: Option<WorstReport>,
    /// The blind search.
    pub blind: SearchReport,
    /// The heuristic search.
    pub heuristic: HeuristicReport,
    /// The exact search.
    pub exact: ExactReport,
    /// Whether the heuristic's delay equals the exact minimum.
    pub heuristic_reliable: bool,
    /// Why not, in words.
    pub heuristic_warning: Option<String>,
    /// Why no delay works, in words.
    pub no_delay_reason: Option<String>,
    /// Delaying each other robot instead.
    pub other_robots: Vec<OtherRobotReport>,
    /// Range warnings, in words.
    pub warnings: Vec<String>,
    /// Whether the plan at the exact minimal delay is certified clear between samples.
    pub certified_clear: bool,
    /// The smallest free delay certified clear between samples.
    pub certified_delay: Option<usize>,
    /// The certifications.
    pub certification: CertificationsReport,
    /// The prioritized schedule, for three or more robots.
    pub schedule: Option<ScheduleReport>,
}

/// Where the smallest clearance at delay 0 is.
#[derive(Debug, Clone, Serialize)]
pub struct WorstReport {
    /// Global sample.
    pub k: usize,
    /// First volume ("robot 1 links 3-4").
    pub a: String,
    /// Second volume.
    pub b: String,
    /// Distance between the cores, mm.
    pub distance_mm: Mm,
    /// Threshold, mm.
    pub threshold_mm: Mm,
}

/// The blind search.
#[derive(Debug, Clone, Serialize)]
pub struct SearchReport {
    /// Its delay.
    pub delay: Option<usize>,
    /// Its checks.
    pub checks: usize,
}

/// The heuristic search.
#[derive(Debug, Clone, Serialize)]
pub struct HeuristicReport {
    /// Its delay.
    pub delay: Option<usize>,
    /// Its checks.
    pub checks: usize,
    /// Each check: `[delay, collided]`.
    pub trace: Vec<(usize, bool)>,
}

/// The exact search.
#[derive(Debug, Clone, Serialize)]
pub struct ExactReport {
    /// The minimal free delay.
    pub delay: Option<usize>,
    /// Every free delay, `[from, to]`.
    pub free_delays: Vec<(usize, usize)>,
}

/// Delaying another robot instead.
#[derive(Debug, Clone, Serialize)]
pub struct OtherRobotReport {
    /// The robot, 1-based.
    pub delayed_robot: usize,
    /// Its name.
    pub name: String,
    /// Its minimal free delay.
    pub delay: Option<usize>,
}

/// The certifications of the proposed plans.
#[derive(Debug, Clone, Serialize)]
pub struct CertificationsReport {
    /// As programmed.
    pub at_zero_delay: CertificationReport,
    /// At the exact minimal delay.
    pub at_minimal_delay: Option<CertificationReport>,
    /// With the schedule.
    pub with_schedule: Option<CertificationReport>,
}

/// One certification.
#[derive(Debug, Clone, Serialize)]
pub struct CertificationReport {
    /// No collision at any instant.
    pub certified_clear: bool,
    /// No collision at any sample.
    pub clear_at_samples: bool,
    /// The smallest lower bound on any clearance between samples, mm.
    pub worst_bound_mm: Mm,
    /// Per robot, the farthest a volume's core can move in one sample, mm.
    pub max_step_mm: Vec<Mm>,
    /// The verdict in words.
    pub verdict: String,
}

/// The prioritized schedule.
#[derive(Debug, Clone, Serialize)]
pub struct ScheduleReport {
    /// The best order.
    pub best: Option<OrderReport>,
    /// The best order in words.
    pub best_text: Option<String>,
    /// Whether every order was tried.
    pub exhaustive: bool,
    /// Notes, in words.
    pub note: Option<String>,
    /// Every order tried.
    pub orders: Vec<OrderReport>,
}

/// One priority order.
#[derive(Debug, Clone, Serialize)]
pub struct OrderReport {
    /// The order, 1-based.
    pub order: Vec<usize>,
    /// Each robot's delay, by robot.
    pub delays: Vec<Option<usize>>,
    /// The makespan.
    pub makespan: Option<usize>,
    /// Why it is infeasible, in words.
    pub blocked: Option<String>,
}

fn certification_report(s: &Scenario, c: &Certification) -> CertificationReport {
    CertificationReport {
        certified_clear: c.certified_clear,
        clear_at_samples: c.clear_at_samples,
        worst_bound_mm: Mm(c.worst_bound_mm),
        max_step_mm: c.max_step_mm.iter().map(|&x| Mm(x)).collect(),
        verdict: text::certification(s, c),
    }
}

fn order_report(s: &Scenario, o: &OrderResult) -> OrderReport {
    OrderReport {
        order: o.order.iter().map(|r| r + 1).collect(),
        delays: o.delays.clone(),
        makespan: o.makespan,
        blocked: o.blocked.as_ref().map(|b| text::blocked(s, b)),
    }
}

fn schedule_report(s: &Scenario, sch: &Schedule) -> ScheduleReport {
    let notes: Vec<String> = sch.notes.iter().map(text::schedule_note).collect();
    ScheduleReport {
        best: sch.best.as_ref().map(|b| order_report(s, b)),
        best_text: sch.best.as_ref().map(|b| text::order_result(s, b)),
        exhaustive: sch.exhaustive,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
        orders: sch.orders.iter().map(|o| order_report(s, o)).collect(),
    }
}

/// The plan report of an analysis.
#[must_use]
pub fn plan_report(a: &Analysis) -> PlanReport {
    let s = a.scenario();
    let r = a.delayed_robot();
    let c = &a.certification;
    PlanReport {
        scenario: s.name.clone(),
        samples: s.samples,
        margin_mm: s.margin_mm,
        delayed_robot: r + 1,
        delayed_robot_chosen_by: match a.waiting.chosen_by {
            ChosenBy::Planner => "planner: the shorter wait",
            ChosenBy::Scenario => "scenario",
        },
        max_delay: a.max_delay(),
        substeps: s.substeps,
        collision_free_at_zero_delay: a.as_programmed.collision_free,
        min_clearance_mm: Mm(a.as_programmed.min_clearance_mm()),
        worst_at_zero_delay: a.as_programmed.worst.map(|(k, p)| WorstReport {
            k,
            a: volume_label(s, p.a),
            b: volume_label(s, p.b),
            distance_mm: Mm(p.distance_mm),
            threshold_mm: Mm(p.threshold_mm),
        }),
        blind: SearchReport {
            delay: a.blind.delay,
            checks: a.blind.checks,
        },
        heuristic: HeuristicReport {
            delay: a.heuristic.delay,
            checks: a.heuristic.checks,
            trace: a.heuristic.trace.clone(),
        },
        exact: ExactReport {
            delay: a.exact.delay,
            free_delays: a.exact.free_delays.clone(),
        },
        heuristic_reliable: a.heuristic_reliable(),
        heuristic_warning: a.heuristic_warning.as_ref().map(text::heuristic_warning),
        no_delay_reason: a
            .no_delay_reason
            .as_ref()
            .map(|why| text::no_delay_reason(s, why, r, a.max_delay())),
        other_robots: a
            .other_robots
            .iter()
            .map(|o| OtherRobotReport {
                delayed_robot: o.delayed_robot + 1,
                name: robot_name(s, o.delayed_robot),
                delay: o.delay,
            })
            .collect(),
        warnings: a
            .range_warnings
            .iter()
            .map(|w| text::range_warning(s, w))
            .collect(),
        certified_clear: c.at_delay.as_ref().is_some_and(|c| c.certified_clear),
        certified_delay: a.certified_delay,
        certification: CertificationsReport {
            at_zero_delay: certification_report(s, &c.as_programmed),
            at_minimal_delay: c.at_delay.as_ref().map(|c| certification_report(s, c)),
            with_schedule: c.with_schedule.as_ref().map(|c| certification_report(s, c)),
        },
        schedule: a.schedule.as_ref().map(|sch| schedule_report(s, sch)),
    }
}

/// `workcell plan`.
#[must_use]
pub fn plan(a: &Analysis, json: bool) -> String {
    if json {
        return pretty(&plan_report(a));
    }
    plan_text(a)
}

/// `workcell plan` as text.
#[must_use]
pub fn plan_text(a: &Analysis) -> String {
    let s = a.scenario();
    let r = a.delayed_robot();
    let mut o = String::new();
    let _ = writeln!(o, "scenario: {}", s.name);
    let _ = writeln!(
        o,
        "T = {} samples, margin {} mm, delayed robot: {} ({}{}), max delay {}",
        s.samples,
        format_number(s.margin_mm),
        robot_name(s, r),
        r + 1,
        if a.waiting.chosen_by == ChosenBy::Planner {
            ", chosen for the shorter wait"
        } else {
            ""
        },
        a.max_delay()
    );
    match a.as_programmed.worst {
        Some((k, pair)) => {
            let state = if a.as_programmed.collision_free {
                "collision-free"
            } else {
                "COLLIDES"
            };
            let _ = writeln!(
                o,
                "as programmed: {state}; min clearance {:.1} mm at sample {k} ({} vs {})",
                a.as_programmed.min_clearance_mm(),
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
        delay_or_none(a.blind.delay),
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
        delay_or_none(a.heuristic.delay),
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
        delay_or_none(a.exact.delay),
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
            delay_or_none(alt.delay)
        );
    }
    if let Some(reason) = &a.no_delay_reason {
        let _ = writeln!(
            o,
            "NO DELAY WORKS: {}",
            text::no_delay_reason(s, reason, r, a.max_delay())
        );
    }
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
    for w in &a.range_warnings {
        let _ = writeln!(o, "warning: {}", text::range_warning(s, w));
    }
    o
}

/// One volume pair in `distances --json`.
#[derive(Debug, Clone, Serialize)]
pub struct PairReport {
    /// First volume.
    pub a: String,
    /// Second volume.
    pub b: String,
    /// Distance, mm.
    pub distance_mm: Mm,
    /// Threshold, mm.
    pub threshold_mm: Mm,
    /// Distance − threshold, mm.
    pub clearance_mm: Mm,
    /// Whether it collides.
    pub collided: bool,
    /// Closest point on `a`'s core, mm.
    pub closest_a_mm: [Mm; 3],
    /// Closest point on `b`'s core, mm.
    pub closest_b_mm: [Mm; 3],
}

fn pair_report(s: &Scenario, p: &PairDistance) -> PairReport {
    let point = |q: &nalgebra::Point3<f64>| [Mm(q.x), Mm(q.y), Mm(q.z)];
    PairReport {
        a: volume_label(s, p.a),
        b: volume_label(s, p.b),
        distance_mm: Mm(p.distance_mm),
        threshold_mm: Mm(p.threshold_mm),
        clearance_mm: Mm(p.clearance_mm()),
        collided: p.collided(),
        closest_a_mm: point(&p.closest.on_first),
        closest_b_mm: point(&p.closest.on_second),
    }
}

/// `distances --json`.
#[derive(Debug, Clone, Serialize)]
struct DistancesReport {
    scenario: String,
    delayed_robot: usize,
    delay: usize,
    margin_mm: f64,
    samples: Vec<SampleReport>,
}

#[derive(Debug, Clone, Serialize)]
struct SampleReport {
    k: usize,
    clearance_mm: Mm,
    pairs: Vec<PairReport>,
}

/// `workcell distances`: robot `robot` (0-based) delayed by `delay`.
#[must_use]
pub fn distances(s: &Scenario, robot: usize, delay: usize, format: Format) -> String {
    let tracks = Tracks::new(s);
    let delays = Delays::only(s.robots.len(), robot, delay);
    let rows: Vec<(usize, Vec<PairDistance>)> = (0..=tracks.horizon(delays.as_slice()))
        .map(|k| (k, tracks.pairs_at(delays.as_slice(), k)))
        .collect();
    let clearance = |pairs: &[PairDistance]| {
        pairs
            .iter()
            .map(PairDistance::clearance_mm)
            .fold(f64::INFINITY, f64::min)
    };
    match format {
        Format::Json => pretty(&DistancesReport {
            scenario: s.name.clone(),
            delayed_robot: robot + 1,
            delay,
            margin_mm: s.margin_mm,
            samples: rows
                .iter()
                .map(|(k, pairs)| SampleReport {
                    k: *k,
                    clearance_mm: Mm(clearance(pairs)),
                    pairs: pairs.iter().map(|p| pair_report(s, p)).collect(),
                })
                .collect(),
        }),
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
                robot_name(s, robot),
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

/// The CLI's words for a bad sweep range: the flags by name.
fn range_error(e: &sweep::SweepError, flags: (&str, &str, &str)) -> CliError {
    match e {
        sweep::SweepError::BadRange {
            from,
            to,
            step,
            problem,
        } => CliError::Flag(format!(
            "--{} {from} --{} {to} --{} {step}: {problem}",
            flags.0, flags.1, flags.2
        )),
        other => CliError::Flag(other.to_string()),
    }
}

#[derive(Debug, Clone, Serialize)]
struct SweepReport {
    scenario: String,
    delayed_robot: usize,
    rows: Vec<SweepRowReport>,
    collision_free_from_mm: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
struct SweepRowReport {
    base_distance_mm: f64,
    delay: Option<usize>,
}

/// `workcell sweep` of robot `robot`'s delay (0-based).
///
/// # Errors
/// A bad range or a scenario without exactly two robots.
pub fn sweep(
    s: &Scenario,
    robot: usize,
    (from, to, step): (f64, f64, f64),
    format: Format,
) -> Result<String, CliError> {
    let distances =
        sweep::distances(from, to, step).map_err(|e| range_error(&e, ("from", "to", "step")))?;
    let rows = sweep::sweep(s, robot, &distances)
        .map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
    let free_from = sweep::collision_free_from_mm(&rows);
    Ok(match format {
        Format::Json => pretty(&SweepReport {
            scenario: s.name.clone(),
            delayed_robot: robot + 1,
            rows: rows
                .iter()
                .map(|r| SweepRowReport {
                    base_distance_mm: r.base_distance_mm,
                    delay: r.delay,
                })
                .collect(),
            collision_free_from_mm: free_from,
        }),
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
                robot_name(s, robot)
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

#[derive(Debug, Clone, Serialize)]
struct MarginSweepReport {
    scenario: String,
    delayed_robot: usize,
    rows: Vec<MarginRowReport>,
    collision_free_from_mm: Vec<MarginFreeFrom>,
}

#[derive(Debug, Clone, Serialize)]
struct MarginRowReport {
    base_distance_mm: f64,
    margin_mm: f64,
    delay: Option<usize>,
}

#[derive(Debug, Clone, Serialize)]
struct MarginFreeFrom {
    margin_mm: f64,
    from_mm: Option<f64>,
}

/// `workcell sweep --margin-from … --margin-to … --margin-step …`: base distance × margin.
///
/// # Errors
/// A bad range or a scenario without exactly two robots.
pub fn sweep_with_margin(
    s: &Scenario,
    robot: usize,
    (from, to, step): (f64, f64, f64),
    (m_from, m_to, m_step): (f64, f64, f64),
    format: Format,
) -> Result<String, CliError> {
    let distances =
        sweep::distances(from, to, step).map_err(|e| range_error(&e, ("from", "to", "step")))?;
    let margins = sweep::distances(m_from, m_to, m_step)
        .map_err(|e| range_error(&e, ("margin-from", "margin-to", "margin-step")))?;
    let mut grid = Vec::with_capacity(margins.len());
    for &margin in &margins {
        let mut at = s.clone();
        at.margin_mm = margin;
        let rows = sweep::sweep(&at, robot, &distances)
            .map_err(|e| CliError::Flag(format!("{}: {e}", s.name)))?;
        grid.push((margin, rows));
    }
    Ok(match format {
        Format::Json => pretty(&MarginSweepReport {
            scenario: s.name.clone(),
            delayed_robot: robot + 1,
            rows: grid
                .iter()
                .flat_map(|(m, rows)| {
                    rows.iter().map(move |r| MarginRowReport {
                        base_distance_mm: r.base_distance_mm,
                        margin_mm: *m,
                        delay: r.delay,
                    })
                })
                .collect(),
            collision_free_from_mm: grid
                .iter()
                .map(|(m, rows)| MarginFreeFrom {
                    margin_mm: *m,
                    from_mm: sweep::collision_free_from_mm(rows),
                })
                .collect(),
        }),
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

#[derive(Debug, Clone, Serialize)]
struct CheckReport {
    scenario: String,
    valid: bool,
    robots: usize,
    samples: usize,
    warnings: Vec<String>,
}

/// `workcell check`.
#[must_use]
pub fn check(s: &Scenario, json: bool) -> String {
    let warnings: Vec<String> = s
        .range_warnings()
        .iter()
        .map(|w| text::range_warning(s, w))
        .collect();
    if json {
        return pretty(&CheckReport {
            scenario: s.name.clone(),
            valid: true,
            robots: s.robots.len(),
            samples: s.samples,
            warnings,
        });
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

#[derive(Debug, Clone, Serialize)]
struct ProgrammeReport {
    scenario: String,
    from_schedule: bool,
    delayed_robot: usize,
    delay: Option<usize>,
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
    coefficients_in_t_minus_delay: Option<[[f64; 4]; crate::model::JOINTS]>,
}

/// `workcell programme`.
#[must_use]
pub fn programme(a: &Analysis, delay: Option<usize>, json: bool) -> String {
    let s = a.scenario();
    let r = a.delayed_robot();
    let (delay, mut note) = match delay {
        Some(d) => (d, None),
        None => match a.exact.delay {
            Some(d) => (d, None),
            None => (
                0,
                Some(a.no_delay_reason.as_ref().map_or_else(
                    || "no delay works".to_string(),
                    |why| text::no_delay_reason(s, why, r, a.max_delay()),
                )),
            ),
        },
    };
    let mut delays = a.delaying(delay);
    // With three or more robots and no delay given, the prioritized schedule is the programme.
    let mut from_schedule = false;
    if s.robots.len() >= 3
        && note.is_some()
        && let Some(full) = a.schedule_delays()
    {
        delays = full;
        note = None;
        from_schedule = true;
    }
    if json {
        return pretty(&ProgrammeReport {
            scenario: s.name.clone(),
            from_schedule,
            delayed_robot: r + 1,
            delay: if note.is_some() { None } else { Some(delay) },
            no_delay_reason: note,
            robots: schedule(s, delays.as_slice())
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
    if from_schedule {
        let _ = writeln!(
            o,
            "delays from the best prioritized schedule (see `workcell plan`)\n"
        );
    }
    o.push_str(&programme_text(s, delays.as_slice()));
    o
}
