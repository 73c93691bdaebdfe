//! A whole arm: DH joints, the wireframe solids of its links, and its collision volumes.

use nalgebra::Isometry3;

use crate::geometry::Volume;
use crate::model::chain::Chain;
use crate::model::dh::DhJoint;
use crate::model::solid::Solid;
use crate::pose::MAX_JOINTS;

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
    /// The joints, base to tool (1 to [`MAX_JOINTS`]).
    pub joints: Vec<DhJoint>,
    /// Wireframe solids for drawing.
    pub links: Vec<LinkSolid>,
    /// Volumes for collision checks.
    pub volumes: Vec<LinkVolume>,
    /// The joints, prepared for forward kinematics.
    chain: Chain,
}

impl RobotModel {
    /// A model of these joints, solids and volumes.
    #[must_use]
    pub fn new(
        name: String,
        joints: Vec<DhJoint>,
        links: Vec<LinkSolid>,
        volumes: Vec<LinkVolume>,
    ) -> Self {
        let chain = Chain::standard_dh(&joints);
        Self {
            name,
            joints,
            links,
            volumes,
            chain,
        }
    }

    /// The prepared kinematic chain (the one forward kinematics of the crate).
    #[must_use]
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// `base_from_frame[i]` for i = 0..=n at joint angles in degrees.
    #[must_use]
    pub fn frames_deg(&self, q_deg: &[f64]) -> Vec<Isometry3<f64>> {
        self.chain.frames(&radians(q_deg))
    }

    /// The highest frame any collision volume is attached to: the frames past it are never
    /// needed for collision checks.
    #[must_use]
    pub fn last_volume_frame(&self) -> usize {
        self.volumes.iter().map(|v| v.frame).max().unwrap_or(0)
    }

    /// Writes the collision volumes at `q_deg` (placed by `world_from_base`) into `out`, one
    /// slot per model volume, with the frames computed into `frames` (reused by the caller; at
    /// least [`Self::last_volume_frame`] + 1 long).
    pub fn write_world_volumes(
        &self,
        world_from_base: &Isometry3<f64>,
        q_deg: &[f64],
        frames: &mut [Isometry3<f64>],
        out: &mut [Volume],
    ) {
        self.chain.frames_into(&radians(q_deg), frames);
        for (slot, v) in out.iter_mut().zip(&self.volumes) {
            let world_from_frame = world_from_base
                * frames
                    .get(v.frame)
                    .copied()
                    .unwrap_or_else(Isometry3::identity);
            *slot = v.shape.transformed(&world_from_frame);
        }
    }

    /// Collision volumes in the world at joint angles `q_deg` with the base at `world_from_base`.
    #[must_use]
    pub fn world_volumes(&self, world_from_base: &Isometry3<f64>, q_deg: &[f64]) -> Vec<Volume> {
        let mut frames = [Isometry3::identity(); MAX_JOINTS + 1];
        let mut out: Vec<Volume> = self.volumes.iter().map(|v| v.shape).collect();
        self.write_world_volumes(world_from_base, q_deg, &mut frames, &mut out);
        out
    }
}

/// Degrees to radians, inline (no allocation).
fn radians(q_deg: &[f64]) -> crate::pose::Pose {
    crate::pose::Pose::from_fn(q_deg.len(), |j| {
        q_deg.get(j).copied().unwrap_or(0.0).to_radians()
    })
}
