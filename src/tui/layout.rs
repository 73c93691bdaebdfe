//! Where everything sits on screen: one answer for the views that draw and for the mouse and
//! scroll keys that hit what was drawn.

pub mod help;
pub mod log;
pub mod map;
pub mod screen;
pub mod scroll;
pub mod timeline;
