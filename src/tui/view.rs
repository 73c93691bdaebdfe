//! The views: `impl Widget for &App` ([`screen`]) and one file per part of the screen. They
//! read the state and the content and draw; they compute nothing the state does not hold.

pub mod bars;
pub mod form;
pub mod help;
pub mod map;
pub mod overlay;
pub mod screen;
pub mod scroll_pane;
pub mod sweep;
pub mod text_render;
pub mod timeline;
pub mod view3d;
