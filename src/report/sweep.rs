//! `sweep`: the delay against the distance between the two bases (the paper's Fig. 4.3), and
//! against the margin too, as text, CSV or JSON. The command runs the sweep; these are its words.

use std::fmt::Write as _;

use serde::Serialize;

use crate::input::scenario::Scenario;
use crate::kernel::format::format_number;
use crate::plan::sweep::{SweepRow, collision_free_from_mm};
use crate::report::json::RobotRef;
use crate::report::output::{Format, pretty};
use crate::report::text::robot_name;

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

/// `sweep`'s output: robot `robot`'s (0-based) minimal free delay at each base distance.
#[must_use]
pub fn sweep(s: &Scenario, robot: usize, rows: &[SweepRow], format: Format) -> String {
    let free_from = collision_free_from_mm(rows);
    match format {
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
            for r in rows {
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
            for r in rows {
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
    }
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

/// `sweep --margin-from … --margin-to … --margin-step …`'s output: the rows of each margin.
#[must_use]
pub fn sweep_with_margin(
    s: &Scenario,
    robot: usize,
    grid: &[(f64, Vec<SweepRow>)],
    format: Format,
) -> String {
    match format {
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
                    from_mm: collision_free_from_mm(rows),
                })
                .collect(),
        }),
        _ => {
            let mut o = String::from("base_distance_mm,margin_mm,delay\n");
            for (m, rows) in grid {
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
    }
}
