//! The results a frame shows beside the analysis: made by `update` and [`App::prepare`]
//! before a frame is drawn, inline or as jobs, and only read while it is drawn.
//!
//! Each result keeps what it was made for (the delays, the retiming, the grid's key, the
//! viewport), so that a stale one is never shown as current: a query answers None until the
//! result for the state as it is now has arrived.

use std::sync::Arc;

use crate::collision::delays::Delays;
use crate::draw::scene::ViewFit;
use crate::plan::certify::Certification;
use crate::plan::retimed::Retiming;
use crate::tui::jobs::Job;
use crate::tui::state::map_grid::{GridKey, MapGrid};

/// What a [`ViewFit`] depends on beside the analysis: the viewing direction and the viewport.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFitKey {
    /// Camera azimuth, degrees.
    pub azimuth_deg: f64,
    /// Camera elevation, degrees.
    pub elevation_deg: f64,
    /// Viewport width, dots.
    pub width_dots: f64,
    /// Viewport height, dots.
    pub height_dots: f64,
    /// Height of a dot over its width.
    pub dot_aspect: f64,
}

/// Every result the views read, with what it was made for.
#[derive(Debug, Default)]
pub struct Results {
    /// The smallest clearance at each global sample, for this retiming.
    pub(in crate::tui) timeline: Option<(Retiming, Arc<Vec<f64>>)>,
    /// The smallest clearance at each global sample of the plan as programmed.
    pub(in crate::tui) programmed_timeline: Option<Arc<Vec<f64>>>,
    /// The certification of these start delays.
    pub(in crate::tui) certification: Option<(Delays, Certification)>,
    /// A certification being computed off the UI thread, for these delays.
    pub(in crate::tui) pending_certification: Option<(Delays, Job<Certification>)>,
    /// The collision map's clearance grid.
    pub(in crate::tui) map_grid: Option<Arc<MapGrid>>,
    /// A collision map grid being computed off the UI thread.
    pub(in crate::tui) pending_map: Option<(GridKey, Job<MapGrid>)>,
    /// The 3-D view's fit to the robots, for this direction and viewport.
    pub(in crate::tui) view_fit: Option<(ViewFitKey, Option<ViewFit>)>,
}
