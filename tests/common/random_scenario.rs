//! Random two-PUMA560 scenarios for property tests: `tests/collision_map.rs` and the map's
//! unit tests (`src/collision/map/tests.rs`) draw from the same strategy.
//!
//! [`cell`] draws the durations, margin, base distance and yaws, and each robot's start and
//! goal poses within the PUMA560's joint ranges; [`toml`] writes the scenario file, which the
//! includer parses (and retimes to [`Cell::samples`]) with its own paths to the crate.

use proptest::prelude::*;

/// The PUMA560's joint ranges, degrees.
const RANGES: [(f64, f64); 6] = [
    (-160.0, 160.0),
    (-225.0, 45.0),
    (-45.0, 225.0),
    (-110.0, 170.0),
    (-100.0, 100.0),
    (-266.0, 266.0),
];

fn pose() -> impl Strategy<Value = [f64; 6]> {
    RANGES.map(|(lo, hi)| lo..=hi)
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// One random scenario's parameters.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Each robot's motion duration, samples.
    pub samples: [usize; 2],
    pub margin_mm: f64,
    pub distance_mm: f64,
    pub yaw_deg: [f64; 2],
    pub from: [[f64; 6]; 2],
    pub to: [[f64; 6]; 2],
    pub delayed_robot: usize,
}

/// The strategy: durations 2..=24, margins below 150 mm, bases 500..1600 mm apart.
pub fn cell() -> impl Strategy<Value = Cell> {
    (
        [2_usize..=24, 2_usize..=24],
        0.0..150.0_f64,
        500.0..1600.0_f64,
        [-180.0..180.0_f64, -180.0..180.0_f64],
        [pose(), pose()],
        [pose(), pose()],
        1_usize..=2,
    )
        .prop_map(
            |(samples, margin_mm, distance_mm, yaw_deg, from, to, delayed_robot)| Cell {
                samples,
                margin_mm,
                distance_mm,
                yaw_deg,
                from,
                to,
                delayed_robot,
            },
        )
}

/// The scenario file of `c` (cubic motions over `c.samples[0]`; retime each robot after
/// parsing).
pub fn toml(c: &Cell) -> String {
    let mut text = format!(
        "name = \"random\"\nsamples = {}\nmargin_mm = {:?}\ndelayed_robot = {}\n",
        c.samples[0], c.margin_mm, c.delayed_robot
    );
    for r in 0..2 {
        let base = [0.0, if r == 0 { 0.0 } else { c.distance_mm }, 0.0];
        text.push_str(&format!(
            "\n[[robot]]\nname = \"robot {}\"\nmodel = \"puma560\"\nbase_mm = {}\n\
             base_yaw_deg = {:?}\n[robot.motion]\nkind = \"cubic\"\nfrom_deg = {}\nto_deg = {}\n",
            r + 1,
            list(&base),
            c.yaw_deg[r],
            list(&c.from[r]),
            list(&c.to[r]),
        ));
    }
    text
}
