//! The building blocks of the JSON documents: lengths, robots, volumes and measured pairs.

use schemars::JsonSchema;
use serde::Serialize;

use crate::collision::{PairDistance, VolumeId};
use crate::input::scenario::Scenario;
use crate::report::text::{self, robot_name};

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

/// A robot, by 1-based index and name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, JsonSchema)]
pub struct RobotRef {
    /// 1-based, as in scenario files (`delayed_robot = 2`).
    pub index: usize,
    /// Its name.
    pub name: String,
}

impl RobotRef {
    /// Robot `r` (0-based) of the scenario.
    #[must_use]
    pub fn of(s: &Scenario, r: usize) -> Self {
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
    /// The volume `id` of the scenario.
    #[must_use]
    pub fn of(s: &Scenario, id: VolumeId) -> Self {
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
