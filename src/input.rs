//! What the files say, validated: every value that enters the program passes through here.
//!
//! - [`model`]: DH chains, URDF arms, wireframe solids and collision volumes of an arm.
//! - [`motion`]: joint angles at each sample (moves, programmes, logs).
//! - [`scenario`]: scenario files, read raw and then validated.
//! - [`limits`]: every bound on what files, the edit form and the flags accept.
//! - [`error`]: input errors with file, line and key.

pub mod error;
pub mod limits;
pub mod model;
pub mod motion;
pub mod scenario;
