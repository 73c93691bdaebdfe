//! A whole arm: its joints, the frames of its links, the wireframe solids and meshes of its
//! links, and its collision volumes.

use nalgebra::{Isometry3, Point3};

use crate::geometry::Volume;
use crate::model::chain::{Chain, JointKind};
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

/// One movable joint of a model, whatever file described it.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name (the URDF's own; `joint1`… for DH models unless the file names them).
    pub name: String,
    /// How it moves: values of turning joints are degrees, of sliding joints mm.
    pub kind: JointKind,
    /// Allowed range `[min, max]`, degrees (mm for a prismatic joint).
    pub range_deg: [f64; 2],
}

impl Joint {
    /// Whether `value_deg` lies inside the joint range (inclusive).
    #[must_use]
    pub fn in_range(&self, value_deg: f64) -> bool {
        value_deg >= self.range_deg[0] && value_deg <= self.range_deg[1]
    }
}

/// A link of the chain (fixed ones included): where it sits relative to a chain frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFrame {
    /// The link's name (the URDF's own; `link0`…`linkN` for DH models).
    pub name: String,
    /// The chain frame it moves with: 0 is the base, i the frame after joint i.
    pub frame: usize,
    /// `frame_from_link`, translation in mm.
    pub frame_from_link: Isometry3<f64>,
}

/// A link's drawing: the feature edges of its mesh, and the triangles that hide lines behind
/// them, in the coordinates of its chain frame, mm.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkMesh {
    /// The link's name.
    pub link: String,
    /// The chain frame it moves with.
    pub frame: usize,
    /// Line segments to draw.
    pub edges: Vec<[Point3<f64>; 2]>,
    /// The surfaces that hide lines (hidden-line removal): the vertices of the mesh's
    /// triangles, welded, and fewer when the robot's meshes were simplified to the occluder
    /// budget ([`crate::model::occluder`]).
    pub vertices: Vec<Point3<f64>>,
    /// The triangles over `vertices`, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// For each of `edges`, its end vertices in `vertices` (on a simplified surface, the
    /// vertices its ends were merged into; such an edge is drawn between them).
    pub edge_vertices: Vec<[usize; 2]>,
    /// For each of `edges`, the faces on either side of it in `faces` (`usize::MAX` for none):
    /// with hidden lines, an edge between two back faces is not drawn.
    pub edge_faces: Vec<[usize; 2]>,
}

/// How a collision volume was fitted to a URDF collision shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The link whose shape it is.
    pub link: String,
    /// What was fitted (`sphere`, `cylinder`, `box`, `mesh NAME`).
    pub source: String,
    /// (volume of the fitted capsule or sphere − volume of the shape) / volume of the shape;
    /// `None` when the shape encloses no volume (an open mesh).
    pub added_volume_fraction: Option<f64>,
}

/// A collision volume rigidly attached to one DH frame (the paper's link approximation, §3.1).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkVolume {
    /// What it approximates ("links 3-4").
    pub name: String,
    /// The link it belongs to (`link3` for DH models: the link of its frame).
    pub link: String,
    /// The DH frame it moves with.
    pub frame: usize,
    /// The shape in that frame.
    pub shape: Volume,
}

/// A serial arm of 1 to [`MAX_JOINTS`] movable joints.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Model name ("puma560").
    pub name: String,
    /// The movable joints, base to tool (1 to [`MAX_JOINTS`]).
    pub joints: Vec<Joint>,
    /// The DH rows, when the model is described by DH (empty for URDF models).
    pub dh: Vec<DhJoint>,
    /// Every link of the chain, base first, fixed ones included.
    pub link_frames: Vec<LinkFrame>,
    /// Wireframe solids for drawing.
    pub links: Vec<LinkSolid>,
    /// Mesh wireframes for drawing (URDF models).
    pub meshes: Vec<LinkMesh>,
    /// Volumes for collision checks.
    pub volumes: Vec<LinkVolume>,
    /// How the volumes fitted from URDF shapes were made (empty for DH models).
    pub fits: Vec<Fit>,
    /// The joints, prepared for forward kinematics.
    chain: Chain,
}

/// The DH links `link0`…`linkN`, each at its own frame.
fn dh_link_frames(n: usize) -> Vec<LinkFrame> {
    (0..=n)
        .map(|i| LinkFrame {
            name: format!("link{i}"),
            frame: i,
            frame_from_link: Isometry3::identity(),
        })
        .collect()
}

impl RobotModel {
    /// A model of these standard DH joints, solids and volumes.
    #[must_use]
    pub fn new(
        name: String,
        joints: Vec<DhJoint>,
        links: Vec<LinkSolid>,
        volumes: Vec<LinkVolume>,
    ) -> Self {
        let chain = Chain::standard_dh(&joints);
        Self::of_dh(name, chain, joints, links, volumes)
    }

    /// A model of these modified (Craig) DH joints, solids and volumes.
    #[must_use]
    pub fn new_modified_dh(
        name: String,
        joints: Vec<DhJoint>,
        links: Vec<LinkSolid>,
        volumes: Vec<LinkVolume>,
    ) -> Self {
        let chain = Chain::modified_dh(&joints);
        Self::of_dh(name, chain, joints, links, volumes)
    }

    fn of_dh(
        name: String,
        chain: Chain,
        dh: Vec<DhJoint>,
        links: Vec<LinkSolid>,
        volumes: Vec<LinkVolume>,
    ) -> Self {
        let joints = dh
            .iter()
            .map(|j| Joint {
                name: j.name.clone(),
                kind: JointKind::Revolute,
                range_deg: j.range_deg,
            })
            .collect();
        Self {
            name,
            joints,
            link_frames: dh_link_frames(dh.len()),
            dh,
            links,
            meshes: Vec::new(),
            volumes,
            fits: Vec::new(),
            chain,
        }
    }

    /// A model of a prepared chain (URDF models): `joints` must match the chain's joints.
    #[must_use]
    pub fn from_chain(
        name: String,
        joints: Vec<Joint>,
        chain: Chain,
        link_frames: Vec<LinkFrame>,
        meshes: Vec<LinkMesh>,
        volumes: Vec<LinkVolume>,
        fits: Vec<Fit>,
    ) -> Self {
        Self {
            name,
            joints,
            dh: Vec::new(),
            link_frames,
            links: Vec::new(),
            meshes,
            volumes,
            fits,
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
        self.chain.frames(&self.chain_values(q_deg))
    }

    /// Every link's frame, `base_from_link`, at joint values in degrees (mm for sliding
    /// joints), in the order of [`Self::link_frames`].
    #[must_use]
    pub fn link_frames_deg(&self, q_deg: &[f64]) -> Vec<Isometry3<f64>> {
        let frames = self.frames_deg(q_deg);
        self.link_frames
            .iter()
            .map(|l| {
                frames
                    .get(l.frame)
                    .copied()
                    .unwrap_or_else(Isometry3::identity)
                    * l.frame_from_link
            })
            .collect()
    }

    /// Joint values as the chain takes them: radians for turning joints, mm for sliding ones.
    fn chain_values(&self, q_deg: &[f64]) -> crate::pose::Pose {
        crate::pose::Pose::from_fn(q_deg.len(), |j| {
            let v = q_deg.get(j).copied().unwrap_or(0.0);
            if self.chain.is_prismatic(j) {
                v
            } else {
                v.to_radians()
            }
        })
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
        self.chain.frames_into(&self.chain_values(q_deg), frames);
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
