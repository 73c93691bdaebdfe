//! A whole arm: its joints, the frames of its links, the wireframe solids and meshes of its
//! links, and its collision volumes.

use nalgebra::{Isometry3, Point3};

use crate::input::model::chain::{Chain, JointKind};
use crate::input::model::collision_shape::CollisionShape;
use crate::input::model::dh::DhJoint;
use crate::input::model::solid::Solid;
use crate::kernel::geometry::Volume;
use crate::kernel::pose::MAX_JOINTS;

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
    /// budget ([`crate::input::model::occluder`]).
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

/// How a URDF arm's collision volumes hold its collision shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitMode {
    /// Several capsules and spheres per shape, each holding one part of it
    /// ([`crate::input::model::piece_fit`]): the default.
    #[default]
    Tight,
    /// One capsule (or sphere) per shape ([`crate::input::model::fit`]).
    Single,
}

impl FitMode {
    /// The name used in files (`tight`, `single`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Tight => "tight",
            Self::Single => "single",
        }
    }

    /// The mode a file names, if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "tight" => Some(Self::Tight),
            "single" => Some(Self::Single),
            _ => None,
        }
    }
}

/// The outer level of the volumes of one link: one volume, in their chain frame, that holds
/// a run of consecutive volumes of the model (a link's tight pieces). The collision kernels
/// test it first and descend to its members only where it comes within the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeGroup {
    /// The chain frame its members move with.
    pub frame: usize,
    /// A volume holding every member.
    pub shape: Volume,
    /// The members: indices into [`RobotModel::volumes`].
    pub members: std::ops::Range<usize>,
}

/// The least capsule found holding every volume of `members`: fitted to their cores' end points
/// and centres, its radius grown to hold each member whole (a capsule holds another when it
/// holds both its end balls, being convex).
fn outer_volume(members: &[LinkVolume]) -> Option<Volume> {
    if let [one] = members {
        return Some(one.shape);
    }
    let points: Vec<Point3<f64>> = members
        .iter()
        .flat_map(|v| match v.shape {
            Volume::Capsule(c) => vec![c.axis.start, c.axis.end],
            Volume::Sphere(s) => vec![s.centre],
        })
        .collect();
    let fit = crate::input::model::fit::fit_points(&points, 0.0)?;
    let Volume::Capsule(mut outer) = fit.shape else {
        return Some(fit.shape);
    };
    let mut radius = outer.radius;
    for v in members {
        let (ends, r) = match v.shape {
            Volume::Capsule(c) => ([c.axis.start, c.axis.end], c.radius),
            Volume::Sphere(s) => ([s.centre, s.centre], s.radius),
        };
        for e in ends {
            let d = crate::kernel::geometry::distance_point_segment(&e, &outer.axis).distance;
            radius = radius.max(d + r);
        }
    }
    outer.radius = radius * (1.0 + 1e-12) + 1e-9;
    Some(Volume::Capsule(outer))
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
    /// Volumes for collision checks: those of [`Self::fit`].
    pub volumes: Vec<LinkVolume>,
    /// How the volumes fitted from URDF shapes were made (empty for DH models).
    pub fits: Vec<Fit>,
    /// Which fit [`Self::volumes`] are.
    pub fit: FitMode,
    /// The volumes of each fit: `(single, tight)`; the same for DH models, whose volumes are
    /// written by hand.
    pub fitted: (Vec<LinkVolume>, Vec<LinkVolume>),
    /// The URDF's collision shapes, per link, in their chain frames (empty for DH models):
    /// what the volumes contain.
    pub collision_shapes: Vec<CollisionShape>,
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
            fitted: (volumes.clone(), volumes.clone()),
            volumes,
            fits: Vec::new(),
            fit: FitMode::Tight,
            collision_shapes: Vec::new(),
            chain,
        }
    }

    /// A model of a prepared chain (URDF models): `joints` must match the chain's joints.
    #[must_use]
    #[allow(clippy::too_many_arguments)]
    pub fn from_chain(
        name: String,
        joints: Vec<Joint>,
        chain: Chain,
        link_frames: Vec<LinkFrame>,
        meshes: Vec<LinkMesh>,
        fitted: (Vec<LinkVolume>, Vec<LinkVolume>),
        fits: Vec<Fit>,
        collision_shapes: Vec<CollisionShape>,
    ) -> Self {
        Self {
            name,
            joints,
            dh: Vec::new(),
            link_frames,
            links: Vec::new(),
            meshes,
            volumes: fitted.1.clone(),
            fitted,
            fits,
            fit: FitMode::Tight,
            collision_shapes,
            chain,
        }
    }

    /// The same model with the volumes of `fit`.
    #[must_use]
    pub fn with_fit(mut self, fit: FitMode) -> Self {
        self.volumes = match fit {
            FitMode::Single => self.fitted.0.clone(),
            FitMode::Tight => self.fitted.1.clone(),
        };
        self.fit = fit;
        self
    }

    /// The volumes in groups, one per run of consecutive volumes on the same link and frame
    /// (a link's tight pieces; a single volume is a group of its own).
    #[must_use]
    pub fn volume_groups(&self) -> Vec<VolumeGroup> {
        let mut out = Vec::new();
        let mut start = 0;
        while start < self.volumes.len() {
            let Some(first) = self.volumes.get(start) else {
                break;
            };
            let end = self
                .volumes
                .iter()
                .skip(start)
                .position(|v| v.link != first.link || v.frame != first.frame)
                .map_or(self.volumes.len(), |k| start + k);
            let members = self.volumes.get(start..end).unwrap_or_default();
            if let Some(shape) = outer_volume(members) {
                out.push(VolumeGroup {
                    frame: first.frame,
                    shape,
                    members: start..end,
                });
            } else {
                out.extend(members.iter().enumerate().map(|(k, v)| VolumeGroup {
                    frame: v.frame,
                    shape: v.shape,
                    members: start + k..start + k + 1,
                }));
            }
            start = end.max(start + 1);
        }
        out
    }

    /// Replaces the volumes of the links that `own` names, in both fits.
    pub fn replace_volumes(&mut self, own: &[LinkVolume]) {
        let replaced: Vec<&str> = own.iter().map(|v| v.link.as_str()).collect();
        for list in [&mut self.fitted.0, &mut self.fitted.1, &mut self.volumes] {
            list.retain(|v| !replaced.contains(&v.link.as_str()));
            list.extend(own.iter().cloned());
        }
        self.fits.retain(|f| !replaced.contains(&f.link.as_str()));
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
    fn chain_values(&self, q_deg: &[f64]) -> crate::kernel::pose::Pose {
        crate::kernel::pose::Pose::from_fn(q_deg.len(), |j| {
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
