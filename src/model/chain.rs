//! The prepared kinematic chain: link frames from joint values, computed one way for every
//! caller (the world volumes of a model, the collision tracks, the drawing).
//!
//! What does not depend on the joint values is prepared once: for a standard DH joint
//! `A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α)` that is the twist `Rx(α)` as a quaternion and the offsets
//! `a`, `d`, so a pose costs one `sin_cos` per joint and the products. (The idea of k's
//! `Chain`: prepared joints, frames `origin · joint_transform` down the chain.)
//!
//! ```
//! use workcell::model::builtin::builtin_model;
//!
//! let model = builtin_model("puma560").unwrap().unwrap();
//! // PAPER.md §5: the wrist centre (origin of frame 5) at q = 0.
//! let frames = model.chain().frames(&[0.0; 6]);
//! let wrist = frames[5].translation.vector;
//! assert!((wrist.x - 411.48).abs() < 0.01 && (wrist.y - 149.09).abs() < 0.01);
//! assert!((wrist.z - 433.07).abs() < 0.01);
//! ```

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::model::dh::DhJoint;

/// One prepared joint.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Step {
    /// `Rx(α)`.
    twist: UnitQuaternion<f64>,
    /// `a`, mm.
    a_mm: f64,
    /// `d`, mm.
    d_mm: f64,
}

/// A serial chain of revolute joints, prepared: `frames[0]` is the base, `frames[i]` the frame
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
                .map(|j| Step {
                    twist: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha_rad),
                    a_mm: j.a_mm,
                    d_mm: j.d_mm,
                })
                .collect(),
        }
    }

    /// Number of joints.
    #[must_use]
    pub fn joints(&self) -> usize {
        self.steps.len()
    }

    /// Writes `base_from_frame[i]` for `i = 0..out.len()` (at most every joint's frame) at
    /// joint angles `q_rad`; a joint without a value counts as 0.
    pub fn frames_into(&self, q_rad: &[f64], out: &mut [Isometry3<f64>]) {
        let mut frame = Isometry3::identity();
        let mut slots = out.iter_mut();
        if let Some(first) = slots.next() {
            *first = frame;
        }
        for (i, (step, slot)) in self.steps.iter().zip(slots).enumerate() {
            let rz = UnitQuaternion::from_axis_angle(
                &Vector3::z_axis(),
                q_rad.get(i).copied().unwrap_or(0.0),
            );
            // Rz(θ)·Tz(d)·Tx(a)·Rx(α): the translation (a, 0, d) is expressed after Rz.
            let translation = rz * Vector3::new(step.a_mm, 0.0, step.d_mm);
            frame *= Isometry3::from_parts(Translation3::from(translation), rz * step.twist);
            *slot = frame;
        }
    }

    /// Every frame, base first, at joint angles `q_rad`.
    #[must_use]
    pub fn frames(&self, q_rad: &[f64]) -> Vec<Isometry3<f64>> {
        let mut out = vec![Isometry3::identity(); self.steps.len() + 1];
        self.frames_into(q_rad, &mut out);
        out
    }
}
