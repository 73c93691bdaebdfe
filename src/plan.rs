//! What one scenario's check produces: searches, holds, schedules, certification, sweeps and
//! the exported programmes.
//!
//! - [`analysis`]: everything one scenario's check produces, made in one place.
//! - [`search`]: blind, heuristic and exact start-delay searches, holds at via points, the
//!   waiting robot, and the prioritized schedule of three or more robots.
//! - [`certify`]: safety between samples: bounds on motion within a sampling period.
//! - [`retimed`]: a plan as each robot's own sample at every global sample.
//! - [`schedule`]: the rewritten programme (the paper's Table 4).
//! - [`sweep`]: delay against base distance (the paper's Fig. 4.3).
//! - [`export`]: a plan written out as per-robot joint files.

pub mod analysis;
pub mod certify;
pub mod export;
pub mod retimed;
pub mod schedule;
pub mod search;
pub mod sweep;
