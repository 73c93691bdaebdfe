//! Every word the user reads, in the app and on the command line alike.
//!
//! - [`text`]: every typed result turned into words.

pub mod text;
