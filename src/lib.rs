//! workcell: a terminal simulator for robot arms sharing a work cell.
//!
//! It checks whether planned motions collide and finds the smallest start delay that makes
//! them safe, after Lee & Lee, "Multi-Robot Simulator for Collision Avoidance".
//!
//! The folders are the layers, from the ground up; each imports only from those below it
//! (`tests/layers.rs` holds them to that):
//!
//! - [`kernel`]: exact geometry, eight-lane vectors, joint poses, numbers as text.
//! - [`input`]: what files say, validated: models, motions, scenarios, limits, input errors.
//! - [`collision`]: volumes of every robot at every sample, pair tests, the collision map.
//! - [`plan`]: the searches, holds, schedules, certification, sweeps and exports of one
//!   scenario, made in one place ([`plan::analysis`]).
//! - [`draw`]: cameras and what one frame shows, as 2-D strokes.
//! - [`report`]: every word the user reads, in the app and the command line alike.
//! - [`edit`]: the scenario editor (typed fields over the file's own text).
//! - [`cli`]: the command-line front end (the only module that names clap).
//! - [`tui`]: the terminal simulator (the only module that names ratatui or crossterm).

pub mod cli;
pub mod collision;
pub mod draw;
pub mod edit;
pub mod input;
pub mod kernel;
pub mod plan;
pub mod report;
pub mod tui;
