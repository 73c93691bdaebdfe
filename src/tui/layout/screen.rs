//! The screen's layout: the main area, the side column and its panes, the bars; and which pane
//! lies under a point. Shared by the views that draw and the mouse that hits.

use crate::tui::layout::scroll;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::text::Line;

use crate::tui::content::panes;
use crate::tui::state::{App, PaneId};
use crate::tui::text_fit::{self, Row};

/// Smallest usable terminal, columns × rows.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// Below this many rows or columns the side column is compact.
pub const COMPACT_BELOW: (u16, u16) = (100, 34);

/// The side column's width: two fifths of the terminal, at least [`SIDE_MIN`] columns (the
/// compact layout's, below 100 columns) and at most [`SIDE_MAX`], so that it grows with the
/// terminal beside a 3-D view that keeps three fifths.
#[must_use]
pub fn side_width(columns: u16) -> u16 {
    let share = u16::try_from(u32::from(columns) * 2 / 5).unwrap_or(u16::MAX);
    share.clamp(SIDE_MIN, SIDE_MAX)
}

/// The narrowest side column.
pub const SIDE_MIN: u16 = 46;

/// The widest side column: past this the panes' rows have all the room they use.
pub const SIDE_MAX: u16 = 110;

/// Where the parts of the screen go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScreenLayout {
    /// The main view: 3-D, map or chart.
    pub view: Rect,
    /// The side column.
    pub side: Rect,
    /// The timeline strip.
    pub strip: Rect,
    /// The status line.
    pub status: Rect,
    /// The key hint bar.
    pub hints: Rect,
    /// One pane at a time under the summary.
    pub compact: bool,
}

/// The layout of a terminal of `area`, or None when it is too small.
#[must_use]
pub fn screen_layout(area: Rect) -> Option<ScreenLayout> {
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        return None;
    }
    let compact = area.width < COMPACT_BELOW.0 || area.height < COMPACT_BELOW.1;
    let strip_h = if compact { 4 } else { 5 };
    let [main, strip, status, hints] = Layout::vertical([
        Constraint::Min(10),
        Constraint::Length(strip_h),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let side_width = side_width(area.width);
    let [view, side] =
        Layout::horizontal([Constraint::Min(30), Constraint::Length(side_width)]).areas(main);
    Some(ScreenLayout {
        view,
        side,
        strip,
        status,
        hints,
        compact,
    })
}

/// One side pane as laid out: where, its title, its lines and their rows.
#[derive(Debug, Clone)]
pub struct SidePane {
    /// Which pane.
    pub id: PaneId,
    /// Where, border included.
    pub area: Rect,
    /// Its title.
    pub title: String,
    /// Its logical lines.
    pub lines: Vec<Line<'static>>,
    /// Its wrapped rows.
    pub rows: Vec<Row>,
}

/// The panes the compact layout shows one at a time under the summary.
pub const TABS: [PaneId; 4] = [
    PaneId::Search,
    PaneId::Joints,
    PaneId::Distances,
    PaneId::Warnings,
];

/// The panes Tab moves through.
#[must_use]
pub fn focus_order(app: &App) -> Vec<PaneId> {
    let compact = screen_layout(app.area()).is_none_or(|l| l.compact);
    if compact {
        TABS.to_vec()
    } else {
        TABS.iter()
            .copied()
            .filter(|id| panes::has_content(app, *id))
            .collect()
    }
}

fn pane_content(
    app: &App,
    id: PaneId,
    width: u16,
    compact: bool,
) -> (Vec<Line<'static>>, Vec<Row>) {
    let inner = usize::from(width.saturating_sub(2));
    let lines = if id == PaneId::Warnings {
        panes::warnings_or_none(app)
    } else {
        panes::lines(app, id, inner, compact)
    };
    let rows = text_fit::wrap(&lines, inner);
    (lines, rows)
}

/// Lays the side panes out in `side`.
#[must_use]
pub fn side_panes(app: &App, side: Rect, compact: bool) -> Vec<SidePane> {
    let make =
        |id: PaneId, area: Rect, title: String, content: (Vec<Line<'static>>, Vec<Row>)| SidePane {
            id,
            area,
            title,
            lines: content.0,
            rows: content.1,
        };
    let summary = pane_content(app, PaneId::Summary, side.width, compact);
    if !compact {
        let ids: Vec<PaneId> = PaneId::ALL
            .iter()
            .copied()
            .filter(|id| panes::has_content(app, *id))
            .collect();
        let contents: Vec<(Vec<Line<'static>>, Vec<Row>)> = ids
            .iter()
            .map(|&id| {
                if id == PaneId::Summary {
                    summary.clone()
                } else {
                    pane_content(app, id, side.width, false)
                }
            })
            .collect();
        let desired: Vec<u16> = contents
            .iter()
            .map(|c| u16::try_from(c.1.len() + 2).unwrap_or(u16::MAX))
            .collect();
        if let Some(heights) = allocate(app, &ids, &desired, side.height) {
            let mut y = side.y;
            let mut out = Vec::new();
            for ((id, h), content) in ids.iter().zip(heights).zip(contents) {
                let area = Rect {
                    x: side.x,
                    y,
                    width: side.width,
                    height: h,
                };
                y += h;
                out.push(make(*id, area, panes::title(app, *id), content));
            }
            return out;
        }
    }
    // Compact: the summary in full, then the pane Tab chose; a focused pane (Tab) gets the
    // rows it wants first, the summary keeping at least one row of text.
    let summary = pane_content(app, PaneId::Summary, side.width, true);
    let want = u16::try_from(summary.1.len() + 2).unwrap_or(u16::MAX);
    let tab = app
        .focus
        .filter(|f| *f != PaneId::Summary)
        .unwrap_or(app.tab_pane);
    let tab_content = pane_content(app, tab, side.width, true);
    let summary_h = if app.focus.is_some_and(|f| f != PaneId::Summary) {
        let tab_want = u16::try_from(tab_content.1.len() + 2).unwrap_or(u16::MAX);
        want.min(side.height.saturating_sub(tab_want)).max(3)
    } else {
        want.min(side.height.saturating_sub(4)).max(3)
    };
    let index = TABS.iter().position(|t| *t == tab).unwrap_or(0);
    let title = format!(
        "{}· {}/{} Tab ",
        panes::title(app, tab),
        index + 1,
        TABS.len()
    );
    vec![
        make(
            PaneId::Summary,
            Rect {
                height: summary_h,
                ..side
            },
            panes::title(app, PaneId::Summary),
            summary,
        ),
        make(
            tab,
            Rect {
                y: side.y + summary_h,
                height: side.height - summary_h,
                ..side
            },
            title,
            tab_content,
        ),
    ]
}

/// Heights for the stacked panes: the summary in full, then the focused pane, then the rest in
/// order, each at least three rows (one of text) until all have what they want; the column's
/// spare rows go to the last pane. None when not even three rows each fit.
fn allocate(app: &App, ids: &[PaneId], desired: &[u16], height: u16) -> Option<Vec<u16>> {
    const MIN: u16 = 3;
    let n = u16::try_from(ids.len()).ok()?;
    let summary_want = ids
        .iter()
        .position(|id| *id == PaneId::Summary)
        .and_then(|i| desired.get(i).copied())
        .unwrap_or(MIN);
    if MIN * n + summary_want.saturating_sub(MIN) > height {
        return None;
    }
    let mut heights: Vec<u16> = ids
        .iter()
        .zip(desired)
        .map(|(id, d)| {
            if *id == PaneId::Summary {
                *d
            } else {
                MIN.min(*d)
            }
        })
        .collect();
    let mut spare = height - heights.iter().sum::<u16>();
    let mut order: Vec<usize> = (0..ids.len()).collect();
    order.sort_by_key(|&i| (app.focus != Some(ids[i]), i));
    // The focused pane first gets all it wants; then the others grow a row at a time in turn,
    // so each shows a useful part rather than one showing all and the next only a line.
    if let Some(&i) = order.first()
        && app.focus == Some(ids[i])
    {
        let grow = desired[i].saturating_sub(heights[i]).min(spare);
        heights[i] += grow;
        spare -= grow;
    }
    while spare > 0 {
        let mut grew = false;
        for &i in &order {
            if spare > 0 && heights[i] < desired[i] {
                heights[i] += 1;
                spare -= 1;
                grew = true;
            }
        }
        if !grew {
            break;
        }
    }
    if let Some(last) = heights.last_mut() {
        *last += spare;
    }
    Some(heights)
}

fn current_side_panes(app: &App) -> Vec<SidePane> {
    screen_layout(app.area()).map_or_else(Vec::new, |l| side_panes(app, l.side, l.compact))
}

/// The side pane under a screen position.
#[must_use]
pub fn pane_at(app: &App, at: Position) -> Option<PaneId> {
    current_side_panes(app)
        .into_iter()
        .find(|p| p.area.contains(at))
        .map(|p| p.id)
}

/// The largest scroll offset of a pane as the terminal shows it now (0 when it is not shown).
#[must_use]
pub fn pane_max_scroll(app: &App, id: PaneId) -> usize {
    current_side_panes(app)
        .into_iter()
        .find(|p| p.id == id)
        .map_or(0, |p| {
            scroll::max_scroll(p.rows.len(), usize::from(p.area.height.saturating_sub(2)))
        })
}

/// The rows a pane shows at once now.
#[must_use]
pub fn pane_inner_height(app: &App, id: PaneId) -> usize {
    current_side_panes(app)
        .into_iter()
        .find(|p| p.id == id)
        .map_or(1, |p| usize::from(p.area.height.saturating_sub(2)))
}

/// The 3-D view's drawing area inside its border.
#[must_use]
pub fn scene_inner(view: Rect) -> Rect {
    ratatui::widgets::Block::bordered().inner(view)
}
