//! Every word the user reads, in the app and on the command line alike: typed results in,
//! sentences, tables and JSON documents out. Nothing here runs a search or a query: the
//! commands (and the app) run the work and hand its results here.
//!
//! - [`text`]: every typed result turned into words (the sentences).
//! - [`output`]: the choice of format (text, CSV, JSON) and JSON as the commands print it.
//! - [`json`]: the JSON documents' building blocks (lengths, robots, volumes, measured pairs).
//! - [`verdict`]: what `plan` and `check` conclude, its exit status and its words.
//! - [`plan_json`]: `plan --json` and its JSON Schema.
//! - [`plan_text`]: `plan`'s text.
//! - [`holds`]: holds at via points, in `plan`'s JSON and text.
//! - [`check`]: `check`'s text and JSON.
//! - [`distances`]: `distances`, one sample at a time.
//! - [`sweep`]: `sweep`, by base distance and by margin.
//! - [`map`]: `map`, the collision map of two robots as CSV, JSON or PGM.
//! - [`programme`]: `programme`, the rewritten schedule.
//! - [`model`]: `model`, a robot model's chain, frames and volumes.

pub mod check;
pub mod distances;
pub mod holds;
pub mod json;
pub mod map;
pub mod model;
pub mod output;
pub mod plan_json;
pub mod plan_text;
pub mod programme;
pub mod sweep;
pub mod text;
pub mod verdict;
