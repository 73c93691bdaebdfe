//! Standard (distal) Denavit–Hartenberg joints; their forward kinematics is
//! [`crate::input::model::Chain`].

/// One revolute joint in the standard DH convention of Fu, Gonzalez and Lee.
///
/// The transform from frame i−1 to frame i is `A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α)`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhJoint {
    /// The joint's name (`joint1`… unless the model file names it), as CSV headers and
    /// messages name it.
    pub name: String,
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
    /// Whether `theta_deg` lies inside the joint range (inclusive).
    #[must_use]
    pub fn in_range(&self, theta_deg: f64) -> bool {
        theta_deg >= self.range_deg[0] && theta_deg <= self.range_deg[1]
    }
}
