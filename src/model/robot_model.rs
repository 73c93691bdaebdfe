//! A whole arm: DH joints, the wireframe solids of its links, and its collision volumes.

use nalgebra::Isometry3;

use crate::geometry::Volume;
use crate::model::dh::{DhJoint, JOINTS, forward_kinematics};
use crate::model::solid::Solid;

/// A wireframe solid rigidly attached to one DH frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSolid {
    /// What the solid depicts ("upper arm").
    pub name: String,
    /// The DH frame it moves with: 0 is the base, i is frame i.
    pub frame: usize,
    /// Vertices in that frame and faces.
    pub solid: Solid,
}

/// A collision volume rigidly attached to one DH frame (the paper's link approximation, §3.1).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkVolume {
    /// What it approximates ("links 3-4").
    pub name: String,
    /// The DH frame it moves with.
    pub frame: usize,
    /// The shape in that frame.
    pub shape: Volume,
}

/// A serial six-joint arm.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Model name ("puma560").
    pub name: String,
    /// The six joints, base to tool.
    pub joints: [DhJoint; JOINTS],
    /// Wireframe solids for drawing.
    pub links: Vec<LinkSolid>,
    /// Volumes for collision checks.
    pub volumes: Vec<LinkVolume>,
}

impl RobotModel {
    /// `base_from_frame[i]` for i = 0..=6 at joint angles in degrees.
    #[must_use]
    pub fn frames_deg(&self, q_deg: &[f64; JOINTS]) -> [Isometry3<f64>; JOINTS + 1] {
        forward_kinematics(&self.joints, &q_deg.map(f64::to_radians))
    }

    /// Collision volumes in the world at joint angles `q_deg` with the base at `world_from_base`.
    #[must_use]
    pub fn world_volumes(
        &self,
        world_from_base: &Isometry3<f64>,
        q_deg: &[f64; JOINTS],
    ) -> Vec<Volume> {
        let frames = self.frames_deg(q_deg);
        self.volumes
            .iter()
            .map(|v| {
                let world_from_frame = world_from_base
                    * frames
                        .get(v.frame)
                        .copied()
                        .unwrap_or_else(Isometry3::identity);
                v.shape.transformed(&world_from_frame)
            })
            .collect()
    }
}
