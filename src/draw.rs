//! What the screen shows, as geometry: cameras, hidden lines, and one frame's strokes.
//!
//! - [`projection`]: cameras, and wireframe solids to 2-D strokes with hidden-line removal.
//! - [`scene`]: what one frame shows, as strokes.

pub mod projection;
pub mod scene;
