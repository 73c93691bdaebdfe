//! Every editable field of a scenario, with its unit, steps and place in the file.

use crate::input::limits::{
    COEFFICIENT, COORDINATE_MM, MARGIN_MM, MAX_DELAY, MOTION_ANGLE_DEG, SAMPLES,
};
use crate::input::motion::Motion;
use crate::input::motion::programme::Move;
use crate::input::scenario::Scenario;

/// Which field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FieldId {
    /// Scenario name.
    Name,
    /// T, samples.
    Samples,
    /// Margin, mm.
    Margin,
    /// The delayed robot, 1-based, a robot name, or `auto`.
    DelayedRobot,
    /// Largest delay searched.
    MaxDelay,
    /// Extra instants checked inside each sampling period.
    Substeps,
    /// Robot `r`'s name.
    RobotName(usize),
    /// Robot `r`'s model.
    RobotModel(usize),
    /// Robot `r`'s base coordinate (0 = x, 1 = y, 2 = z), mm.
    Base(usize, usize),
    /// Robot `r`'s base yaw, degrees.
    Yaw(usize),
    /// Robot `r`'s motion kind.
    MotionKind(usize),
    /// Robot `r`'s start angle of joint `j`, degrees.
    From(usize, usize),
    /// Robot `r`'s end angle of joint `j`, degrees.
    To(usize, usize),
    /// Robot `r`'s polynomial coefficient `c` (0..=3) of joint `j`.
    Coefficient(usize, usize, usize),
    /// Robot `r`'s CSV path.
    Csv(usize),
    /// Robot `r`'s move `k` (0-based): its duration, samples (`samples`, or `wait` of a wait).
    MoveSamples(usize, usize),
    /// Robot `r`'s move `k`: its target angle of joint `j`, degrees.
    MoveTarget(usize, usize, usize),
}

impl FieldId {
    /// The robot and move this field belongs to, when it is a move's.
    #[must_use]
    pub fn move_of(self) -> Option<(usize, usize)> {
        match self {
            Self::MoveSamples(r, k) | Self::MoveTarget(r, k, _) => Some((r, k)),
            _ => None,
        }
    }
}

/// What kind of value a field holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldKind {
    /// Free text.
    Text,
    /// A whole number with steps and bounds.
    Integer {
        /// Small step.
        step: i64,
        /// Large step.
        large: i64,
        /// Smallest value.
        min: i64,
        /// Largest value.
        max: i64,
    },
    /// A real number with steps and bounds.
    Number {
        /// Small step.
        step: f64,
        /// Large step.
        large: f64,
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
    },
    /// One of a few words; stepping cycles through them.
    Choice,
    /// A robot model: a built-in model's name (in any case) or a model file's path; stepping
    /// cycles through the built-in models.
    Model,
}

/// One row of the edit form.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Which field.
    pub id: FieldId,
    /// Its label, with unit.
    pub label: String,
    /// Its current value, as shown.
    pub value: String,
    /// Its kind.
    pub kind: FieldKind,
    /// Robot it belongs to, for grouping.
    pub robot: Option<usize>,
}

// Every bound is the file's own (`crate::input::limits`): what the form accepts, the file accepts,
// and the other way round.
const ANGLE: FieldKind = FieldKind::Number {
    step: 1.0,
    large: 10.0,
    min: MOTION_ANGLE_DEG.min,
    max: MOTION_ANGLE_DEG.max,
};
const POSITION: FieldKind = FieldKind::Number {
    step: 10.0,
    large: 100.0,
    min: COORDINATE_MM.min,
    max: COORDINATE_MM.max,
};
const COEFFICIENT_STEPS: [(f64, f64); 4] =
    [(1.0, 10.0), (0.1, 1.0), (0.001, 0.01), (0.000_01, 0.000_1)];

/// Formats a value for the form.
fn num(x: f64) -> String {
    crate::kernel::format::format_number(x)
}

/// `R1 `: the label prefix of robot `r`'s fields.
fn p_label(r: usize) -> String {
    format!("R{} ", r + 1)
}

/// The form's fields for a scenario, in order.
#[must_use]
pub fn fields(s: &Scenario) -> Vec<Field> {
    let n = i64::try_from(s.robots.len()).unwrap_or(i64::MAX);
    let mut out = vec![
        Field {
            id: FieldId::Name,
            label: "name".into(),
            value: s.name.clone(),
            kind: FieldKind::Text,
            robot: None,
        },
        Field {
            id: FieldId::Samples,
            label: "samples T".into(),
            value: s.samples.to_string(),
            kind: FieldKind::Integer {
                step: 1,
                large: 10,
                min: SAMPLES.min,
                max: SAMPLES.max,
            },
            robot: None,
        },
        Field {
            id: FieldId::Margin,
            label: "margin mm".into(),
            value: num(s.margin_mm),
            kind: FieldKind::Number {
                step: 10.0,
                large: 100.0,
                min: MARGIN_MM.min,
                max: MARGIN_MM.max,
            },
            robot: None,
        },
        Field {
            id: FieldId::DelayedRobot,
            label: "delayed robot".into(),
            value: s
                .delayed_robot
                .fixed()
                .map_or_else(|| "auto".to_string(), |r| (r + 1).to_string()),
            kind: FieldKind::Integer {
                step: 1,
                large: 1,
                min: 1,
                max: n,
            },
            robot: None,
        },
        Field {
            id: FieldId::MaxDelay,
            label: "max delay".into(),
            value: s.max_delay.to_string(),
            kind: FieldKind::Integer {
                step: 1,
                large: 10,
                min: MAX_DELAY.min,
                max: MAX_DELAY.max,
            },
            robot: None,
        },
        Field {
            id: FieldId::Substeps,
            label: "substeps".into(),
            value: s.substeps.to_string(),
            kind: FieldKind::Integer {
                step: 1,
                large: 10,
                min: 0,
                max: 100,
            },
            robot: None,
        },
    ];
    for (r, robot) in s.robots.iter().enumerate() {
        let p = format!("R{} ", r + 1);
        let row = |id, label: String, value: String, kind| Field {
            id,
            label,
            value,
            kind,
            robot: Some(r),
        };
        out.push(row(
            FieldId::RobotName(r),
            format!("{p}name"),
            robot.name.clone(),
            FieldKind::Text,
        ));
        out.push(row(
            FieldId::RobotModel(r),
            format!("{p}model"),
            robot.model_ref.clone(),
            FieldKind::Model,
        ));
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            out.push(row(
                FieldId::Base(r, axis),
                format!("{p}base {name} mm"),
                num(robot.base_mm[axis]),
                POSITION,
            ));
        }
        out.push(row(
            FieldId::Yaw(r),
            format!("{p}yaw deg"),
            num(robot.base_yaw_deg),
            ANGLE,
        ));
        out.push(row(
            FieldId::MotionKind(r),
            format!("{p}motion"),
            robot.motion.kind_name().into(),
            FieldKind::Choice,
        ));
        match &robot.motion {
            Motion::Cubic {
                from_deg, to_deg, ..
            } => {
                for (j, v) in from_deg.iter().enumerate() {
                    out.push(row(
                        FieldId::From(r, j),
                        format!("{p}from θ{}", j + 1),
                        num(*v),
                        ANGLE,
                    ));
                }
                for (j, v) in to_deg.iter().enumerate() {
                    out.push(row(
                        FieldId::To(r, j),
                        format!("{p}to θ{}", j + 1),
                        num(*v),
                        ANGLE,
                    ));
                }
            }
            Motion::Polynomial { coefficients, .. } => {
                for (j, c) in coefficients.iter().enumerate() {
                    for (k, value) in c.iter().enumerate() {
                        let (step, large) = COEFFICIENT_STEPS[k];
                        out.push(row(
                            FieldId::Coefficient(r, j, k),
                            format!("{p}θ{} c{k}", j + 1),
                            num(*value),
                            FieldKind::Number {
                                step,
                                large,
                                min: COEFFICIENT.min,
                                max: COEFFICIENT.max,
                            },
                        ));
                    }
                }
            }
            Motion::Samples { csv, .. } => {
                out.push(row(
                    FieldId::Csv(r),
                    format!("{p}csv"),
                    csv.display().to_string(),
                    FieldKind::Text,
                ));
            }
            // A programme: its start pose, then each move's duration and target.
            Motion::Programme(p) => {
                for (j, v) in p.from_deg().as_slice().iter().enumerate() {
                    out.push(row(
                        FieldId::From(r, j),
                        format!("{p}from θ{}", j + 1, p = p_label(r)),
                        num(*v),
                        ANGLE,
                    ));
                }
                for (k, m) in p.moves().iter().enumerate() {
                    let name = format!("{}move {}", p_label(r), k + 1);
                    let duration = |samples: usize, what: &str| {
                        row(
                            FieldId::MoveSamples(r, k),
                            format!("{name} {what}"),
                            samples.to_string(),
                            FieldKind::Integer {
                                step: 1,
                                large: 10,
                                min: 1,
                                max: SAMPLES.max,
                            },
                        )
                    };
                    let target = match m {
                        Move::To {
                            to_deg, samples, ..
                        } => {
                            out.push(duration(*samples, "samples"));
                            Some(to_deg)
                        }
                        Move::Wait { samples } => {
                            out.push(duration(*samples, "wait"));
                            None
                        }
                        // Timed by its limits: only the target is a field here.
                        Move::Trapezoidal { to_deg, .. } => Some(to_deg),
                    };
                    for (j, v) in target.iter().flat_map(|t| t.as_slice().iter().enumerate()) {
                        out.push(row(
                            FieldId::MoveTarget(r, k, j),
                            format!("{name} to θ{}", j + 1),
                            num(*v),
                            ANGLE,
                        ));
                    }
                }
            }
        }
    }
    out
}
