//! `distances`: per global sample, the clearance and every pair's distance and threshold, as
//! text, CSV or JSON. The command queries the pairs of each sample and hands them here one
//! sample at a time, so a long horizon never sits in memory.

use std::fmt::Write as _;

use serde::Serialize;

use crate::collision::PairDistance;
use crate::input::scenario::Scenario;
use crate::kernel::format::format_number;
use crate::report::json::{Measured, Mm, RobotRef, VolumeRef};
use crate::report::output::Format;
use crate::report::text::{robot_name, volume_label};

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

/// Which pairs a sample's lines show: the text shows the worst of every volume pair, CSV and
/// JSON one pair per pair of volume groups (the distance table's view).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pairs {
    /// Every volume pair between different robots.
    All,
    /// One pair per pair of volume groups.
    Groups,
}

impl Pairs {
    /// The pairs `format` prints.
    #[must_use]
    pub fn for_format(format: Format) -> Self {
        match format {
            Format::Text => Self::All,
            Format::Json | Format::Csv => Self::Groups,
        }
    }
}

/// What comes before the first sample: the JSON document's head up to its `samples` array, the
/// CSV header, or the text's title and column heads.
#[must_use]
pub fn head(s: &Scenario, robot: usize, delay: usize, format: Format) -> String {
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
            format!("{open},\"samples\":[\n")
        }
        Format::Csv => "k,a,b,distance_mm,threshold_mm,clearance_mm,collided\n".to_string(),
        Format::Text => format!(
            "'{}': {} delayed by {delay}, margin {} mm\n   k  clearance_mm  worst pair\n",
            s.name,
            robot_name(s, robot),
            format_number(s.margin_mm)
        ),
    }
}

/// Global sample `k`'s lines, from its pairs ([`Pairs::for_format`]); `last` for the horizon.
#[must_use]
pub fn sample(
    s: &Scenario,
    k: usize,
    pairs: &[PairDistance],
    last: bool,
    format: Format,
) -> String {
    let mut out = String::new();
    match format {
        Format::Json => {
            let pairs: Vec<PairReport> = pairs.iter().map(|p| pair_report(s, p)).collect();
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
            let sep = if last { "" } else { "," };
            let _ = writeln!(out, "{text}{sep}");
        }
        Format::Csv => {
            for p in pairs {
                let m = Measured::of(p);
                let num = |x: Mm| x.rounded().map_or_else(String::new, |v| format!("{v:.6}"));
                let _ = writeln!(
                    out,
                    "{k},{},{},{},{},{},{}",
                    volume_label(s, p.a),
                    volume_label(s, p.b),
                    num(m.distance_mm),
                    num(m.threshold_mm),
                    num(m.clearance_mm),
                    m.collided
                );
            }
        }
        Format::Text => {
            let worst = pairs
                .iter()
                .min_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()));
            let _ = match worst {
                Some(w) => writeln!(
                    out,
                    "{k:>4}  {:>12.1}  {} vs {}{}",
                    w.clearance_mm(),
                    volume_label(s, w.a),
                    volume_label(s, w.b),
                    if w.collided() { "  COLLISION" } else { "" }
                ),
                None => writeln!(out, "{k:>4}  (no pairs)"),
            };
        }
    }
    out
}

/// What comes after the last sample: the JSON document's close.
#[must_use]
pub fn end(format: Format) -> &'static str {
    match format {
        Format::Json => "]}\n",
        Format::Csv | Format::Text => "",
    }
}
