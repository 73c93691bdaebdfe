//! The prepared kinematic chain: link frames from joint values, computed one way for every
//! caller (the world volumes of a model, the collision tracks, the drawing).
//!
//! What does not depend on the joint values is prepared once. A chain is a list of movable
//! joints, each of one of two shapes:
//!
//! - a standard DH joint `A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α)`: the twist `Rx(α)` as a quaternion and
//!   the offsets `a`, `d`, so a pose costs one `sin_cos` per joint and the products (this is the
//!   PUMA560's arithmetic, kept exactly);
//! - a joint about an axis after a fixed origin (URDF joints, modified DH):
//!   `frame_i = frame_{i−1} · origin · R(axis, q)` for revolute and continuous joints,
//!   `frame_{i−1} · origin · T(axis · q)` for prismatic ones. Fixed joints between movable ones
//!   are folded into the next origin when the chain is built (see [`crate::input::model::urdf`]).
//!
//! (The idea of k's `Chain`: prepared joints, frames `origin · joint_transform` down the chain.)
//!
//! ```
//! use workcell::input::model::builtin::builtin_model;
//!
//! let model = builtin_model("puma560").unwrap().unwrap();
//! // The paper's PUMA560 (Lee & Lee, §3.1): the wrist centre (origin of frame 5) at q = 0.
//! let frames = model.chain().frames(&[0.0; 6]);
//! let wrist = frames[5].translation.vector;
//! assert!((wrist.x - 411.48).abs() < 0.01 && (wrist.y - 149.09).abs() < 0.01);
//! assert!((wrist.z - 433.07).abs() < 0.01);
//! ```

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::input::model::dh::DhJoint;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Turns about its axis within a range, degrees.
    Revolute,
    /// Turns about its axis without end stops, degrees.
    Continuous,
    /// Slides along its axis, mm.
    Prismatic,
}

impl JointKind {
    /// The name used in files and reports (`revolute`, `continuous`, `prismatic`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Prismatic => "prismatic",
        }
    }
}

/// A joint about an axis, after a fixed origin: the input of [`Chain::from_axes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisJoint {
    /// `previous_frame_from_joint_frame` at joint value 0, translation in mm.
    pub origin: Isometry3<f64>,
    /// The axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// How it moves.
    pub kind: JointKind,
}

/// One prepared joint.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Step {
    /// Standard DH.
    Dh {
        /// `Rx(α)`.
        twist: UnitQuaternion<f64>,
        /// `a`, mm.
        a_mm: f64,
        /// `d`, mm.
        d_mm: f64,
    },
    /// A fixed origin, then a motion about or along an axis.
    Axis(AxisJoint),
}

/// A serial chain of movable joints, prepared: `frames[0]` is the base, `frames[i]` the frame
/// after joint `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    steps: Vec<Step>,
}

impl Chain {
    /// The chain of standard (distal) DH joints, base to tool.
    #[must_use]
    pub fn standard_dh(joints: &[DhJoint]) -> Self {
        Self {
            steps: joints
                .iter()
                .map(|j| Step::Dh {
                    twist: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha_rad),
                    a_mm: j.a_mm,
                    d_mm: j.d_mm,
                })
                .collect(),
        }
    }

    /// The chain of modified (proximal, Craig) DH joints, base to tool: joint `i`'s row holds
    /// `α_{i−1}`, `a_{i−1}` and `d_i`, and `frame_{i−1}_from_frame_i = Rx(α_{i−1})·Tx(a_{i−1})·Rz(θ_i)·Tz(d_i)`.
    /// `Rz(θ)` and `Tz(d)` commute, so that is the fixed origin `Rx(α)·Tx(a)·Tz(d)` followed by
    /// a turn about z.
    #[must_use]
    pub fn modified_dh(joints: &[DhJoint]) -> Self {
        Self::from_axes(
            &joints
                .iter()
                .map(|j| {
                    let twist = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha_rad);
                    // Rx(α)·Tx(a)·Tz(d): the translation (a, 0, d) rotated by Rx(α).
                    let translation = twist * Vector3::new(j.a_mm, 0.0, j.d_mm);
                    AxisJoint {
                        origin: Isometry3::from_parts(Translation3::from(translation), twist),
                        axis: Vector3::z_axis(),
                        kind: JointKind::Revolute,
                    }
                })
                .collect::<Vec<_>>(),
        )
    }

    /// The chain of joints about axes, base to tool.
    #[must_use]
    pub fn from_axes(joints: &[AxisJoint]) -> Self {
        Self {
            steps: joints.iter().copied().map(Step::Axis).collect(),
        }
    }

    /// Number of joints.
    #[must_use]
    pub fn joints(&self) -> usize {
        self.steps.len()
    }

    /// Whether joint `j` slides (its value is in mm, not radians).
    #[must_use]
    pub fn is_prismatic(&self, j: usize) -> bool {
        matches!(
            self.steps.get(j),
            Some(Step::Axis(AxisJoint {
                kind: JointKind::Prismatic,
                ..
            }))
        )
    }

    /// For each joint `j`: `(own, span)`, where `own` bounds the distance from joint `j`'s axis to
    /// the origin of frame `j + 1`, and `span` bounds the distance between the origins of frames
    /// `j` and `j + 1` for any joint value, given the largest magnitude `reach_mm[j]` a prismatic
    /// joint can take (unused for turning joints). mm.
    #[must_use]
    pub fn offsets(&self, reach_mm: &[f64]) -> Vec<(f64, f64)> {
        self.steps
            .iter()
            .enumerate()
            .map(|(j, step)| match step {
                Step::Dh { a_mm, d_mm, .. } => (a_mm.abs(), a_mm.hypot(*d_mm)),
                Step::Axis(joint) => {
                    let base = joint.origin.translation.vector.norm();
                    match joint.kind {
                        JointKind::Prismatic => {
                            (0.0, base + reach_mm.get(j).copied().unwrap_or(0.0).abs())
                        }
                        JointKind::Revolute | JointKind::Continuous => (0.0, base),
                    }
                }
            })
            .collect()
    }

    /// Writes `base_from_frame[i]` for `i = 0..out.len()` (at most every joint's frame) at
    /// joint values `q` (radians for turning joints, mm for sliding ones); a joint without a
    /// value counts as 0.
    pub fn frames_into(&self, q: &[f64], out: &mut [Isometry3<f64>]) {
        let mut frame = Isometry3::identity();
        let mut slots = out.iter_mut();
        if let Some(first) = slots.next() {
            *first = frame;
        }
        for (i, (step, slot)) in self.steps.iter().zip(slots).enumerate() {
            let value = q.get(i).copied().unwrap_or(0.0);
            match step {
                Step::Dh { twist, a_mm, d_mm } => {
                    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), value);
                    // Rz(θ)·Tz(d)·Tx(a)·Rx(α): the translation (a, 0, d) is expressed after Rz.
                    let translation = rz * Vector3::new(*a_mm, 0.0, *d_mm);
                    frame *= Isometry3::from_parts(Translation3::from(translation), rz * twist);
                }
                Step::Axis(joint) => {
                    frame *= joint.origin;
                    match joint.kind {
                        JointKind::Prismatic => {
                            frame *= Translation3::from(joint.axis.into_inner() * value);
                        }
                        JointKind::Revolute | JointKind::Continuous => {
                            frame *= UnitQuaternion::from_axis_angle(&joint.axis, value);
                        }
                    }
                }
            }
            *slot = frame;
        }
    }

    /// Every frame, base first, at joint values `q` (radians, or mm for sliding joints).
    #[must_use]
    pub fn frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut out = vec![Isometry3::identity(); self.steps.len() + 1];
        self.frames_into(q, &mut out);
        out
    }
}
