//! workcell: a terminal simulator for robot arms sharing a work cell.
//!
//! It checks whether planned motions collide and finds the smallest start delay that makes
//! them safe, after Lee & Lee, "Multi-Robot Simulator for Collision Avoidance".
//!
//! - [`model`]: DH chains, wireframe solids and collision volumes of an arm.
//! - [`pose`]: a joint pose, up to twelve joints, copied like a number.
//! - [`motion`]: joint angles at each sample.
//! - [`scenario`]: scenario files, validated.
//! - [`geometry`]: segments, capsules, spheres and exact distances.
//! - [`collision`]: volumes of every robot at every sample, pair tests, and the collision map
//!   of two robots (the clearance of every sample pair; it answers every delay).
//! - [`delays`]: per-robot start delays, local samples and the horizon.
//! - [`retimed`]: a plan as each robot's own sample at every global sample (start delays, or
//!   holds at via points).
//! - [`search`]: blind, heuristic and exact start-delay searches, the waiting robot, and the
//!   prioritized schedule of three or more robots.
//! - [`analysis`]: everything one scenario's check produces, made in one place: the searches,
//!   the waiting robot, the N-robot schedule, certification.
//! - [`certify`]: safety between samples: bounds on motion within a sampling period.
//! - [`substeps`]: the tracks at a finer time step, for checks between samples.
//! - [`text`]: every typed result turned into words, in one place.
//! - [`programme`]: the rewritten schedule (the paper's Table 4).
//! - [`sweep`]: delay against base distance (the paper's Fig. 4.3).
//! - [`projection`]: cameras, and wireframe solids to 2-D strokes with hidden-line removal.
//! - [`scene`]: what one frame shows, as strokes.
//! - [`simd`]: eight-lane f64 vectors for the hot kernels, one build per instruction set,
//!   chosen at run time.
//! - [`error`]: input errors with file, line and key.
//! - [`format`]: numbers as text.
//! - [`limits`]: every bound on what files, the edit form and the flags accept.
//! - [`cli`]: the command-line front end.
//! - [`tui`]: the terminal simulator (the only module that names ratatui or crossterm).

pub mod analysis;
pub mod certify;
pub mod cli;
pub mod collision;
pub mod delays;
pub mod edit;
pub mod error;
pub mod export;
pub mod format;
pub mod geometry;
pub mod limits;
pub mod model;
pub mod motion;
pub mod pose;
pub mod programme;
pub mod projection;
pub mod retimed;
pub mod scenario;
pub mod scene;
pub mod search;
pub mod simd;
pub mod substeps;
pub mod sweep;
pub mod text;
pub mod tui;
