//! From 3-D wireframe solids to plain 2-D strokes for a y-up canvas, with hidden-line removal.
//!
//! - [`camera`]: [`Camera`] (turntable orbit, zoom, pan, orthographic or perspective),
//!   [`ViewPreset`] (front, side, top and the paper's φ = 30° / 60° views), [`Viewport`] (canvas
//!   size in dots and a dot's aspect) and [`Camera::project`].
//! - [`strokes`]: [`Mesh`] and [`Stroke`], the plain wireframe ([`wireframe_strokes`]) and free
//!   polylines ([`polyline_strokes`]), clipped to the viewport.
//! - [`hidden_line`]: back-face culling plus a per-dot depth test ([`hidden_line_strokes`],
//!   [`HiddenLineRenderer`]), and the [`DepthBuffer`] for depth-testing the caller's own
//!   polylines ([`depth_tested_polyline_strokes`]).
//!
//! Nothing here knows about terminals: the UI turns each [`Stroke`] into a canvas line, with
//! x in `0..width_dots` to the right and y in `0..height_dots` upwards.

pub mod camera;
pub mod hidden_line;
pub mod strokes;

pub use camera::{Camera, ProjectedPoint, ProjectionKind, ViewPreset, Viewport};
pub use hidden_line::{
    DEPTH_BIAS_MM, DepthBuffer, EdgeSpan, HiddenLineRenderer, MAX_DEPTH_BUFFER_DOTS, depth_buffer,
    depth_tested_polyline_strokes, hidden_line_spans, hidden_line_strokes,
};
pub use strokes::{Mesh, NO_EDGE_FACE, Stroke, polyline_strokes, wireframe_strokes};
