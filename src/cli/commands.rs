//! One file per command: its clap `Args` (sharing the groups of [`crate::cli::shared`]) and its
//! `run`, which does the command's work and hands the typed results to [`crate::report`].

pub mod bag;
pub mod check;
pub mod distances;
pub mod export;
pub mod map;
pub mod model;
pub mod new;
pub mod plan;
pub mod programme;
pub mod render;
pub mod run;
pub mod sweep;
