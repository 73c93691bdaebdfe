//! Text, CSV and JSON for the headless commands: formatting only.
//!
//! Every command reads an [`Analysis`] (or, for `distances` and `check`, the tracks and the
//! scenario); JSON comes from the `Serialize` report types here, text from the same values
//! through [`crate::report::text`].

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;

use crate::cli::CliError;
use crate::collision::delays::Delays;
use crate::collision::{PairDistance, Tracks, VolumeId};
use crate::input::scenario::Scenario;
use crate::plan::analysis::{Analysis, ChosenBy};
use crate::plan::certify::Certification;
use crate::plan::schedule::{programme_text, schedule};
use crate::plan::search::NoDelayReason;
use crate::plan::search::heuristic::{FreeShape, HeuristicWarning};
use crate::plan::search::holds::HoldsPlan;
use crate::plan::search::priority::{OrderResult, Schedule};
use crate::plan::search::priority_holds::HoldsSchedule;
use crate::plan::sweep;
use crate::report::text::{self, format_intervals, format_number, robot_name, volume_label};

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

/// A length in mm as JSON: rounded to 1e-6 mm, `null` when not finite, never `-0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mm(pub f64);

impl Mm {
    /// The value as it will be printed.
    #[must_use]
    pub fn rounded(self) -> Option<f64> {
        self.0.is_finite().then(|| {
            let x = (self.0 * 1e6).round() / 1e6;
            if x == 0.0 { 0.0 } else { x }
        })
    }
}

impl Serialize for Mm {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.rounded() {
            Some(x) => s.serialize_f64(x),
            None => s.serialize_none(),
        }
    }
}

impl JsonSchema for Mm {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Mm".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A length in mm, rounded to 1e-6 mm; null when not finite.",
            "type": ["number", "null"]
        })
    }
}

fn pretty<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).unwrap_or_else(|_| "{}".to_string());
    s.push('\n');
    s
}

/// The version of the `plan --json` document; bumped when a key changes meaning or goes away.
pub const PLAN_SCHEMA: &str = "workcell.plan/1";

/// A robot, by 1-based index and name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, JsonSchema)]
pub struct RobotRef {
    /// 1-based, as in scenario files (`delayed_robot = 2`).
    pub index: usize,
    /// Its name.
    pub name: String,
}

impl RobotRef {
    fn of(s: &Scenario, r: usize) -> Self {
        Self {
            index: r + 1,
            name: robot_name(s, r),
        }
    }
}

/// A collision volume of a robot.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, JsonSchema)]
pub struct VolumeRef {
    /// The robot.
    pub robot: RobotRef,
    /// The volume's name in its model ("links 3-4").
    pub volume: String,
}

impl VolumeRef {
    fn of(s: &Scenario, id: VolumeId) -> Self {
        Self {
            robot: RobotRef::of(s, id.robot),
            volume: text::volume_name(s, id),
        }
    }
}

/// A distance against its threshold, rounded so that the printed numbers agree with
/// `collided`: `distance_mm < threshold_mm` exactly when the pair collides, and
/// `clearance_mm = distance_mm − threshold_mm` as printed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Measured {
    /// Distance between the cores (capsule axes, sphere centres), mm.
    pub distance_mm: Mm,
    /// `r_a + r_b + margin`, mm.
    pub threshold_mm: Mm,
    /// `distance_mm − threshold_mm`, mm: negative when colliding.
    pub clearance_mm: Mm,
    /// Whether the pair collides (`distance < threshold`, strictly, as the paper).
    pub collided: bool,
}

impl Measured {
    /// The rounded numbers of a pair (see the type's doc).
    #[must_use]
    pub fn of(p: &PairDistance) -> Self {
        let collided = p.collided();
        let (d, t) = (Mm(p.distance_mm).rounded(), Mm(p.threshold_mm).rounded());
        let (d, t) = match (d, t) {
            (Some(d), Some(t)) => {
                // Rounding can make a colliding pair print as touching; print it one step
                // (1e-6 mm) inside instead, so the numbers say what `collided` says.
                let d = if collided && d >= t {
                    ((t - 1e-6) * 1e6).round() / 1e6
                } else {
                    d
                };
                (d, t)
            }
            _ => {
                return Self {
                    distance_mm: Mm(p.distance_mm),
                    threshold_mm: Mm(p.threshold_mm),
                    clearance_mm: Mm(p.clearance_mm()),
                    collided,
                };
            }
        };
        Self {
            distance_mm: Mm(d),
            threshold_mm: Mm(t),
            clearance_mm: Mm(d - t),
            collided,
        }
    }
}

/// `plan --json`: the whole analysis of one scenario.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PlanReport {
    /// `workcell.plan/1`.
    pub schema: &'static str,
    /// Scenario name.
    pub scenario: String,
    /// T, samples.
    pub samples: usize,
    /// The margin, mm.
    pub margin_mm: f64,
    /// The largest delay tried, samples.
    pub max_delay: usize,
    /// Instants checked between samples.
    pub substeps: usize,
    /// The robot whose start is delayed.
    pub delayed_robot: RobotRef,
    /// Who chose it.
    pub delayed_robot_chosen_by: ChosenBy,
    /// What the exit status says (see the README's exit codes).
    pub verdict: Verdict,
    /// No collision at any sample as programmed (with substeps: at no substep either).
    pub collision_free_at_zero_delay: bool,
    /// The smallest clearance over every pair and sample as programmed, mm.
    pub min_clearance_at_zero_delay_mm: Mm,
    /// Where it is.
    pub worst_at_zero_delay: Option<WorstReport>,
    /// The paper's blind search.
    pub blind: SearchReport,
    /// The paper's heuristic (halving) search.
    pub heuristic: HeuristicReport,
    /// Every free delay.
    pub exact: ExactReport,
    /// Whether the heuristic's delay equals the exact minimum.
    pub heuristic_reliable: bool,
    /// Why the heuristic is not to be trusted.
    pub heuristic_warning: Option<Explained>,
    /// Why no delay of the delayed robot works.
    pub no_delay_reason: Option<Explained>,
    /// Delaying each other robot instead.
    pub other_robots: Vec<OtherRobotReport>,
    /// Joint values outside their ranges.
    pub warnings: Vec<RangeWarningReport>,
    /// What reading the scenario noticed (a timed log resampled, log columns ignored).
    pub load_warnings: Vec<String>,
    /// Whether the plan at the exact minimal delay is certified clear between samples.
    pub certified_clear: bool,
    /// The smallest free delay certified clear between samples.
    pub certified_delay: Option<usize>,
    /// Safety between samples of each proposed plan.
    pub certification: CertificationsReport,
    /// The prioritized schedule, for three or more robots.
    pub schedule: Option<ScheduleReport>,
    /// Holds at via points, for two robots (null for three or more).
    pub holds: Option<crate::cli::holds_report::HoldsReport>,
}

/// What `plan` and `check` conclude, as their exit status says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Exit 0: collision-free as programmed.
    CollisionFree,
    /// Exit 3: collides as programmed; a start delay (or, for three or more robots, the
    /// prioritized schedule) removes every collision.
    DelayFixes,
    /// Exit 4: collides as programmed, and no delay up to `max_delay` (nor any schedule) helps,
    /// nor do holds at via points.
    NothingWorks,
    /// Exit 5: collides as programmed; no start delay (nor start-delay schedule) helps, but
    /// holds at via points past the start do (checked at the samples; never with
    /// `--certified`).
    HoldsFix,
}

impl Verdict {
    /// The verdict of an analysis; with `certified`, "collision-free" also needs the plan
    /// certified clear between samples, and a fix needs a certified delay.
    #[must_use]
    pub fn of(a: &Analysis, certified: bool) -> Self {
        let clear = a.as_programmed.collision_free
            && (!certified || a.certification.as_programmed.certified_clear);
        if clear {
            return Self::CollisionFree;
        }
        let fixed = if certified {
            a.certified_delay.is_some()
                || a.certification
                    .with_schedule
                    .as_ref()
                    .is_some_and(|c| c.certified_clear)
        } else {
            a.exact.delay.is_some() || a.schedule_delays().is_some()
        };
        // Holds fix it when their plan waits at a via point past the start (holds only at the
        // start are start delays, which the verdict above already weighed).
        let past_start = |h: &crate::plan::search::holds::Hold| h.via_point > 0;
        let holds_fix = a
            .holds
            .as_ref()
            .is_some_and(|h| h.makespan().is_some() && h.holds.iter().any(past_start))
            || a.holds_schedule.as_ref().is_some_and(|h| {
                h.makespan().is_some() && h.best.iter().flat_map(|b| b.holds.iter()).any(past_start)
            });
        if fixed {
            Self::DelayFixes
        } else if holds_fix && !certified {
            Self::HoldsFix
        } else {
            Self::NothingWorks
        }
    }

    /// The process exit status for this verdict.
    #[must_use]
    pub fn exit_code(self) -> u8 {
        match self {
            Self::CollisionFree => 0,
            Self::DelayFixes => 3,
            Self::NothingWorks => 4,
            Self::HoldsFix => 5,
        }
    }
}

/// A typed reason with its words.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Explained {
    /// What kind of reason, for scripts.
    pub kind: &'static str,
    /// The reason in words.
    pub text: String,
}

/// Where the smallest clearance at delay 0 is.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct WorstReport {
    /// Global sample.
    pub k: usize,
    /// The first volume (lower robot index).
    pub a: VolumeRef,
    /// The second volume.
    pub b: VolumeRef,
    /// Its numbers.
    #[serde(flatten)]
    pub measured: Measured,
}

/// The blind search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SearchReport {
    /// The minimal free delay it found, or null.
    pub delay: Option<usize>,
    /// Checks after the initial d = 0 check.
    pub checks: usize,
}

/// One check of the heuristic search.
#[derive(Debug, Clone, Copy, Serialize, JsonSchema)]
pub struct TraceEntry {
    /// The delay checked.
    pub delay: usize,
    /// Whether it was free (the same sense as `free_delays`).
    pub free: bool,
}

/// The heuristic search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HeuristicReport {
    /// Its delay, or null.
    pub delay: Option<usize>,
    /// Step-4 checks.
    pub checks: usize,
    /// Each step-4 check, in order.
    pub trace: Vec<TraceEntry>,
}

/// A closed interval of delays.
#[derive(Debug, Clone, Copy, Serialize, JsonSchema)]
pub struct Interval {
    /// First delay.
    pub from: usize,
    /// Last delay (included).
    pub to: usize,
}

/// The exact search.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ExactReport {
    /// The minimal free delay, or null.
    pub delay: Option<usize>,
    /// Every free delay in `0..=max_delay`, as closed ascending intervals.
    pub free_delays: Vec<Interval>,
}

/// Delaying another robot instead.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OtherRobotReport {
    /// The robot.
    pub robot: RobotRef,
    /// Its minimal free delay, or null.
    pub delay: Option<usize>,
}

/// A joint value outside its range.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RangeWarningReport {
    /// The robot.
    pub robot: RobotRef,
    /// 1-based joint number.
    pub joint: usize,
    /// The first local sample outside the range.
    pub sample: usize,
    /// The value there, degrees.
    pub value_deg: f64,
    /// The joint's range, degrees.
    pub range_deg: [f64; 2],
    /// More than a full turn beyond the range somewhere: the motion has run away.
    pub runaway: bool,
    /// The warning in words.
    pub text: String,
}

/// The certifications of the proposed plans.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CertificationsReport {
    /// As programmed.
    pub at_zero_delay: CertificationReport,
    /// At the exact minimal delay.
    pub at_minimal_delay: Option<CertificationReport>,
    /// With the prioritized schedule.
    pub with_schedule: Option<CertificationReport>,
}

/// One robot's largest step between samples.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct StepReport {
    /// The robot.
    pub robot: RobotRef,
    /// The farthest any point of its volumes' cores can move in one sample, mm.
    pub max_step_mm: Mm,
}

/// Where a certification's bound is tightest.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TightestReport {
    /// The interval's first global sample (the interval is `[k, k + 1]`).
    pub k: usize,
    /// The first volume.
    pub a: VolumeRef,
    /// The second volume.
    pub b: VolumeRef,
}

/// One certification between samples.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct CertificationReport {
    /// No collision at any instant.
    pub certified_clear: bool,
    /// No collision at any sample.
    pub clear_at_samples: bool,
    /// The smallest lower bound on any pair's clearance between samples, mm.
    pub worst_bound_mm: Mm,
    /// Where it is.
    pub tightest: Option<TightestReport>,
    /// The smallest clearance at any sample, mm.
    pub min_clearance_at_samples_mm: Mm,
    /// Per robot, the farthest a volume's core can move in one sample.
    pub steps: Vec<StepReport>,
    /// The verdict in words.
    pub text: String,
}

/// The prioritized schedule.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScheduleReport {
    /// The best order, or null when none works.
    pub best: Option<OrderReport>,
    /// Whether every order was tried.
    pub exhaustive: bool,
    /// Notes on how the orders were chosen, in words.
    pub notes: Vec<String>,
    /// Every order tried, in lexicographic order.
    pub orders: Vec<OrderReport>,
}

/// One robot's delay in a schedule.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct ScheduledDelay {
    /// The robot.
    pub robot: RobotRef,
    /// Its delay, or null when it could not be scheduled.
    pub delay: Option<usize>,
}

/// One priority order.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct OrderReport {
    /// The order, highest priority first.
    pub order: Vec<RobotRef>,
    /// Each robot's delay, in robot order.
    pub delays: Vec<ScheduledDelay>,
    /// The end of the last motion, or null when infeasible.
    pub makespan: Option<usize>,
    /// Why it is infeasible, or null.
    pub blocked: Option<String>,
    /// The order in words.
    pub text: String,
}

fn certification_report(s: &Scenario, c: &Certification) -> CertificationReport {
    CertificationReport {
        certified_clear: c.certified_clear,
        clear_at_samples: c.clear_at_samples,
        worst_bound_mm: Mm(c.worst_bound_mm),
        tightest: c.worst.map(|(k, a, b)| TightestReport {
            k,
            a: VolumeRef::of(s, a),
            b: VolumeRef::of(s, b),
        }),
        min_clearance_at_samples_mm: Mm(c.min_clearance_at_samples_mm),
        steps: c
            .max_step_mm
            .iter()
            .enumerate()
            .map(|(r, &x)| StepReport {
                robot: RobotRef::of(s, r),
                max_step_mm: Mm(x),
            })
            .collect(),
        text: text::certification(s, c),
    }
}

fn order_report(s: &Scenario, o: &OrderResult) -> OrderReport {
    OrderReport {
        order: o.order.iter().map(|&r| RobotRef::of(s, r)).collect(),
        delays: o
            .delays
            .iter()
            .enumerate()
            .map(|(r, &d)| ScheduledDelay {
                robot: RobotRef::of(s, r),
                delay: d,
            })
            .collect(),
        makespan: o.makespan,
        blocked: o.blocked.as_ref().map(|b| text::blocked(s, b)),
        text: text::order_result(s, o),
    }
}

fn schedule_report(s: &Scenario, sch: &Schedule) -> ScheduleReport {
    ScheduleReport {
        best: sch.best.as_ref().map(|b| order_report(s, b)),
        exhaustive: sch.exhaustive,
        notes: sch.notes.iter().map(text::schedule_note).collect(),
        orders: sch.orders.iter().map(|o| order_report(s, o)).collect(),
    }
}

fn no_delay_kind(r: &NoDelayReason) -> &'static str {
    match r {
        NoDelayReason::OthersCollide { .. } => "others_collide",
        NoDelayReason::EndPoseOnPath { .. } => "end_pose_on_path",
        NoDelayReason::StartPoseOnPath { .. } => "start_pose_on_path",
        NoDelayReason::BetweenSamples { .. } => "between_samples",
        NoDelayReason::Other { .. } => "other",
    }
}

fn heuristic_kind(w: &HeuristicWarning) -> &'static str {
    match w {
        HeuristicWarning::BeyondMaxDelay { .. } => "beyond_max_delay",
        HeuristicWarning::Disagrees { shape, .. } => match shape {
            FreeShape::NoneFree => "none_free",
            FreeShape::SteppedOverStart => "stepped_over_start",
            FreeShape::EndsEarly { .. } => "interval_ends_early",
            FreeShape::Separate { .. } => "separate_intervals",
        },
    }
}

/// The plan report of an analysis.
#[must_use]
pub fn plan_report(a: &Analysis, certified: bool) -> PlanReport {
    let s = a.scenario();
    let r = a.delayed_robot();
    let c = &a.certification;
    PlanReport {
        schema: PLAN_SCHEMA,
        scenario: s.name.clone(),
        samples: s.samples,
        margin_mm: s.margin_mm,
        max_delay: a.max_delay(),
        substeps: s.substeps,
        delayed_robot: RobotRef::of(s, r),
        delayed_robot_chosen_by: a.waiting.chosen_by,
        verdict: Verdict::of(a, certified),
        collision_free_at_zero_delay: a.as_programmed.collision_free,
        min_clearance_at_zero_delay_mm: Mm(a.as_programmed.min_clearance_mm()),
        worst_at_zero_delay: a.as_programmed.worst.map(|(k, p)| WorstReport {
            k,
            a: VolumeRef::of(s, p.a),
            b: VolumeRef::of(s, p.b),
            measured: Measured::of(&p),
        }),
        blind: SearchReport {
            delay: a.blind.delay,
            checks: a.blind.checks,
        },
        heuristic: HeuristicReport {
            delay: a.heuristic.delay,
            checks: a.heuristic.checks,
            trace: a
                .heuristic
                .trace
                .iter()
                .map(|&(delay, collided)| TraceEntry {
                    delay,
                    free: !collided,
                })
                .collect(),
        },
        exact: ExactReport {
            delay: a.exact.delay,
            free_delays: a
                .exact
                .free_delays
                .iter()
                .map(|&(from, to)| Interval { from, to })
                .collect(),
        },
        heuristic_reliable: a.heuristic_reliable(),
        heuristic_warning: a.heuristic_warning.as_ref().map(|w| Explained {
            kind: heuristic_kind(w),
            text: text::heuristic_warning(w),
        }),
        no_delay_reason: a.no_delay_reason.as_ref().map(|why| Explained {
            kind: no_delay_kind(why),
            text: text::no_delay_reason(s, why, r, a.max_delay()),
        }),
        other_robots: a
            .other_robots
            .iter()
            .map(|o| OtherRobotReport {
                robot: RobotRef::of(s, o.delayed_robot),
                delay: o.delay,
            })
            .collect(),
        warnings: a
            .range_warnings
            .iter()
            .map(|w| RangeWarningReport {
                robot: RobotRef::of(s, w.robot),
                joint: w.joint + 1,
                sample: w.sample,
                value_deg: w.value_deg,
                range_deg: w.range_deg,
                runaway: w.runaway(),
                text: text::range_warning(s, w),
            })
            .collect(),
        load_warnings: s.load_warnings.clone(),
        certified_clear: c.at_delay.as_ref().is_some_and(|c| c.certified_clear),
        certified_delay: a.certified_delay,
        certification: CertificationsReport {
            at_zero_delay: certification_report(s, &c.as_programmed),
            at_minimal_delay: c.at_delay.as_ref().map(|c| certification_report(s, c)),
            with_schedule: c.with_schedule.as_ref().map(|c| certification_report(s, c)),
        },
        schedule: a.schedule.as_ref().map(|sch| schedule_report(s, sch)),
        holds: crate::cli::holds_report::holds_report(a),
    }
}

/// The JSON Schema of `plan --json`, as the types above derive it.
#[must_use]
pub fn plan_schema() -> String {
    let schema = schemars::schema_for!(PlanReport);
    pretty(&schema)
}

/// `workcell plan`.
#[must_use]
pub fn plan(a: &Analysis, json: bool, certified: bool) -> String {
    if json {
        return pretty(&plan_report(a, certified));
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
    match a.as_programmed.worst {
        Some((k, pair)) => {
            let state = if a.as_programmed.collision_free {
                "collision-free"
            } else {
                "COLLIDES"
            };
            let _ = writeln!(
                o,
                "as programmed: {state}; min clearance {:.1} mm at sample {k}{} ({} vs {})",
                a.as_programmed.min_clearance_mm(),
                text::seconds(s, k),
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
    o.push_str(&crate::cli::holds_report::holds_text(a));
    for w in &a.range_warnings {
        let _ = writeln!(o, "warning: {}", text::range_warning(s, w));
    }
    for w in &s.load_warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

/// One volume pair in `distances --json`.
#[derive(Debug, Clone, Serialize)]
pub struct PairReport {
    /// The first volume (lower robot index).
    pub a: VolumeRef,
    /// The second volume.
    pub b: VolumeRef,
    /// Its numbers.
    #[serde(flatten)]
    pub measured: Measured,
    /// Closest point on `a`'s core, mm.
    pub closest_a_mm: [Mm; 3],
    /// Closest point on `b`'s core, mm.
    pub closest_b_mm: [Mm; 3],
}

fn pair_report(s: &Scenario, p: &PairDistance) -> PairReport {
    let point = |q: &nalgebra::Point3<f64>| [Mm(q.x), Mm(q.y), Mm(q.z)];
    PairReport {
        a: VolumeRef::of(s, p.a),
        b: VolumeRef::of(s, p.b),
        measured: Measured::of(p),
        closest_a_mm: point(&p.closest.on_first),
        closest_b_mm: point(&p.closest.on_second),
    }
}

/// `distances --json`'s head; its `samples` array follows, one sample at a time.
#[derive(Debug, Clone, Serialize)]
struct DistancesHead {
    scenario: String,
    delayed_robot: RobotRef,
    delay: usize,
    margin_mm: f64,
}

#[derive(Debug, Clone, Serialize)]
struct SampleReport {
    k: usize,
    clearance_mm: Mm,
    collided: bool,
    pairs: Vec<PairReport>,
}

/// `workcell distances`: robot `robot` (0-based) delayed by `delay`, written to `out` one
/// global sample at a time (so a long horizon never sits in memory).
///
/// # Errors
/// A failed write.
pub fn distances(
    s: &Scenario,
    robot: usize,
    delay: usize,
    format: Format,
    out: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let tracks = Tracks::new(s);
    let delays = Delays::only(s.robots.len(), robot, delay);
    let horizon = tracks.horizon(delays.as_slice());
    let mut line = String::new();
    match format {
        Format::Json => {
            let head = serde_json::to_string(&DistancesHead {
                scenario: s.name.clone(),
                delayed_robot: RobotRef::of(s, robot),
                delay,
                margin_mm: s.margin_mm,
            })
            .unwrap_or_else(|_| "{}".to_string());
            let open = head.strip_suffix('}').unwrap_or(&head);
            writeln!(out, "{open},\"samples\":[")?;
            for k in 0..=horizon {
                let pairs: Vec<PairReport> = tracks
                    .group_pairs_at(delays.as_slice(), k)
                    .iter()
                    .map(|p| pair_report(s, p))
                    .collect();
                // The sample's clearance as its pairs print it.
                let clearance = pairs
                    .iter()
                    .filter_map(|p| p.measured.clearance_mm.rounded())
                    .fold(f64::INFINITY, f64::min);
                let sample = SampleReport {
                    k,
                    clearance_mm: Mm(clearance),
                    collided: pairs.iter().any(|p| p.measured.collided),
                    pairs,
                };
                let text = serde_json::to_string(&sample).unwrap_or_else(|_| "{}".to_string());
                let sep = if k < horizon { "," } else { "" };
                writeln!(out, "{text}{sep}")?;
            }
            writeln!(out, "]}}")?;
        }
        Format::Csv => {
            writeln!(out, "k,a,b,distance_mm,threshold_mm,clearance_mm,collided")?;
            for k in 0..=horizon {
                for p in tracks.group_pairs_at(delays.as_slice(), k) {
                    let m = Measured::of(&p);
                    let num = |x: Mm| x.rounded().map_or_else(String::new, |v| format!("{v:.6}"));
                    line.clear();
                    let _ = write!(
                        line,
                        "{k},{},{},{},{},{},{}",
                        volume_label(s, p.a),
                        volume_label(s, p.b),
                        num(m.distance_mm),
                        num(m.threshold_mm),
                        num(m.clearance_mm),
                        m.collided
                    );
                    writeln!(out, "{line}")?;
                }
            }
        }
        Format::Text => {
            write!(
                out,
                "'{}': {} delayed by {delay}, margin {} mm\n   k  clearance_mm  worst pair\n",
                s.name,
                robot_name(s, robot),
                format_number(s.margin_mm)
            )?;
            for k in 0..=horizon {
                let pairs = tracks.pairs_at(delays.as_slice(), k);
                let worst = pairs
                    .iter()
                    .min_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()));
                match worst {
                    Some(w) => writeln!(
                        out,
                        "{k:>4}  {:>12.1}  {} vs {}{}",
                        w.clearance_mm(),
                        volume_label(s, w.a),
                        volume_label(s, w.b),
                        if w.collided() { "  COLLISION" } else { "" }
                    )?,
                    None => writeln!(out, "{k:>4}  (no pairs)")?,
                }
            }
        }
    }
    out.flush()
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
    delayed_robot: RobotRef,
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
            delayed_robot: RobotRef::of(s, robot),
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
    delayed_robot: RobotRef,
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

/// The most plans one base distance × margin sweep may make.
pub const MAX_SWEEP_PLANS: usize = 10_000;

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
    let plans = distances.len().saturating_mul(margins.len());
    if plans > MAX_SWEEP_PLANS {
        return Err(CliError::Flag(format!(
            "{} base distances × {} margins = {plans} plans: at most {MAX_SWEEP_PLANS}; widen a step",
            distances.len(),
            margins.len()
        )));
    }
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
            delayed_robot: RobotRef::of(s, robot),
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

/// The verdict in words, with the delay that fixes it.
fn verdict_text(a: &Analysis, v: Verdict) -> String {
    match v {
        Verdict::CollisionFree => "collision-free as programmed".to_string(),
        Verdict::DelayFixes => match (a.schedule_delays(), a.exact.delay) {
            (Some(d), _) if a.scenario().robots.len() >= 3 => format!(
                "collides as programmed; the prioritized schedule fixes it (delays {})",
                d.as_slice()
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("/")
            ),
            (_, Some(d)) => format!(
                "collides as programmed; delaying {} by {} fixes it",
                robot_name(a.scenario(), a.delayed_robot()),
                text::samples_with_seconds(a.scenario(), d)
            ),
            _ => "collides as programmed; a delay fixes it".to_string(),
        },
        Verdict::NothingWorks => format!(
            "collides as programmed, and no delay up to {}{} works",
            a.max_delay(),
            text::seconds(a.scenario(), a.max_delay())
        ),
        Verdict::HoldsFix => {
            let m = a
                .holds
                .as_ref()
                .and_then(HoldsPlan::makespan)
                .or_else(|| a.holds_schedule.as_ref().and_then(HoldsSchedule::makespan))
                .unwrap_or(0);
            format!(
                "collides as programmed; no delay up to {}{} works, but holds at via points do \
                 (makespan {})",
                a.max_delay(),
                crate::report::text::seconds(a.scenario(), a.max_delay()),
                crate::report::text::samples_with_seconds(a.scenario(), m)
            )
        }
    }
}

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
    let collision_free = a.clear_with(&delays);
    if json {
        return pretty(&ProgrammeReport {
            scenario: s.name.clone(),
            from_schedule,
            delayed_robot: RobotRef::of(s, r),
            delay: if note.is_some() { None } else { Some(delay) },
            collision_free,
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
    o.push_str(&programme_text(s, delays.as_slice(), collision_free));
    o
}
