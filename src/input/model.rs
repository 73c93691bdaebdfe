//! Robot models: what an arm is made of.
//!
//! - [`dh`]: one joint's standard Denavit–Hartenberg parameters and range.
//! - [`chain`]: the prepared kinematic chain: frames from joint values, one way for every caller.
//! - [`solid`]: a link's wireframe solid (the paper's vertex and face tables, Fig. 2.1) and its checks.
//! - [`robot_model`]: a whole arm: joints, link solids and collision volumes.
//! - [`robot_file`]: reading a robot model from TOML (raw serde structs, then validated types).
//! - [`builtin`]: the models embedded in the binary (the PUMA560, UR5, Franka Panda).
//! - [`urdf`]: reading a model from a URDF file; [`mesh`] its meshes, [`fit`] the collision
//!   volumes fitted to its shapes, [`feature_edges`] the wireframes drawn of its meshes,
//!   [`occluder`] the triangles that hide lines behind them.
//! - [`collision_shape`]: a link's URDF collision shapes, what its volumes must contain;
//!   [`piece_fit`] the tight volumes (pieces) fitted to them; [`containment`] the check that
//!   volumes contain their shapes and the measures of how far they stick out.

pub mod builtin;
pub mod chain;
pub mod collision_shape;
pub mod containment;
pub mod dh;
pub mod feature_edges;
pub mod fit;
pub mod mesh;
pub mod occluder;
pub mod piece_fit;
pub mod robot_file;
pub mod robot_model;
pub mod solid;
pub mod urdf;

pub use crate::kernel::pose::MAX_JOINTS;
pub use chain::{AxisJoint, Chain, JointKind};
pub use dh::DhJoint;
pub use robot_model::{
    Fit, FitMode, Joint, LinkFrame, LinkMesh, LinkSolid, LinkVolume, RobotModel, VolumeGroup,
};
pub use solid::{Solid, SolidDefect};
