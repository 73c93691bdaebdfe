//! Standard (distal) Denavit–Hartenberg joints and forward kinematics.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Number of joints of every arm this crate models (the paper's θ1..θ6).
pub const JOINTS: usize = 6;

/// One revolute joint in the standard DH convention of Fu, Gonzalez and Lee.
///
/// The transform from frame i−1 to frame i is `A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α)`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhJoint {
    /// Link twist α, in radians.
    pub alpha_rad: f64,
    /// Link length a, in mm.
    pub a_mm: f64,
    /// Link offset d, in mm.
    pub d_mm: f64,
    /// Allowed joint range in degrees, `[min, max]`.
    pub range_deg: [f64; 2],
}

impl DhJoint {
    /// The transform `previous_from_this` for joint angle `theta_rad`.
    #[must_use]
    pub fn transform(&self, theta_rad: f64) -> Isometry3<f64> {
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta_rad);
        let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha_rad);
        // Rz(θ)·Tz(d)·Tx(a)·Rx(α): the translation (a, 0, d) is expressed after Rz.
        let translation = rz * Vector3::new(self.a_mm, 0.0, self.d_mm);
        Isometry3::from_parts(Translation3::from(translation), rz * rx)
    }

    /// Whether `theta_deg` lies inside the joint range (inclusive).
    #[must_use]
    pub fn in_range(&self, theta_deg: f64) -> bool {
        theta_deg >= self.range_deg[0] && theta_deg <= self.range_deg[1]
    }
}

/// `base_from_frame[i]` for i = 0..=6 (index 0 is the identity) at joint angles `q_rad`.
#[must_use]
pub fn forward_kinematics(
    joints: &[DhJoint; JOINTS],
    q_rad: &[f64; JOINTS],
) -> [Isometry3<f64>; JOINTS + 1] {
    let mut frames = [Isometry3::identity(); JOINTS + 1];
    for (i, (joint, theta)) in joints.iter().zip(q_rad).enumerate() {
        frames[i + 1] = frames[i] * joint.transform(*theta);
    }
    frames
}
