//! What the files say, validated: every value that enters the program passes through here.
//!
//! - [`model`]: DH chains, URDF arms, wireframe solids and collision volumes of an arm.
//! - [`motion`]: joint angles at each sample (moves, programmes, logs).
//! - [`scenario`]: scenario files, read raw and then validated.
//! - [`ros2`]: ROS 2 files read and written directly: rosbag2 bags (MCAP, SQLite), joint
//!   trajectories (YAML, JSON), xacro models.
//! - [`limits`]: every bound on what files, the edit form and the flags accept.
//! - [`error`]: input errors with file, line and key.
//! - [`file_read`]: reading files, regular ones only and within the size limit.
//! - [`toml_span`]: key paths in a TOML document, and where their values are.
//! - [`xml_depth`]: how deep an XML document nests, before it is parsed.

pub mod error;
pub mod file_read;
pub mod limits;
pub mod model;
pub mod motion;
pub mod ros2;
pub mod scenario;
pub mod toml_span;
pub mod xml_depth;
