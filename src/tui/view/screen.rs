//! Drawing the app: `impl Widget for &App` and the layout. Reads only the app and the area; no
//! clock, no I/O.
//!
//! The screen: the main view (3-D, map or chart) with the side column beside it, the timeline
//! strip, the status line and the key hint bar. The side column stacks the panes, each given
//! its rows or a visible "+N more" ([`crate::tui::view::scroll_pane`]); below 100 columns or 34 rows it is
//! compact: the summary (collision now, the answer, the worst pair, the selected robot's joint
//! angles) over one pane at a time, chosen with Tab.

use crate::tui::layout::screen::ScreenLayout;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use crate::tui::layout::screen::{MIN_SIZE, screen_layout, side_panes};
use crate::tui::palette;
use crate::tui::state::{App, MainView};
use crate::tui::view::scroll_pane::{self, PaneReport};
use crate::tui::view::{bars, form, help, map, overlay, sweep, timeline, view3d};

/// What one frame drew: every text pane's report, for checks.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The layout, unless the terminal was too small.
    pub layout: Option<ScreenLayout>,
    /// Every text pane drawn, overlays last.
    pub panes: Vec<PaneReport>,
}

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let _ = render_report(self, area, buf);
    }
}

/// Draws the app into `area` and says what each pane showed.
pub fn render_report(app: &App, area: Rect, buf: &mut Buffer) -> Report {
    let mut report = Report::default();
    let Some(layout) = screen_layout(area) else {
        render_too_small(area, buf);
        palette::adapt(buf, app.colors);
        return report;
    };
    report.layout = Some(layout);
    match app.main_view {
        MainView::Scene => view3d::render(app, layout.view, buf),
        MainView::Sweep => sweep::render(app, layout.view, buf),
        MainView::Map => map::render(app, layout.view, buf),
    }
    if app.form_open {
        report.panes.extend(form::render(app, layout.side, buf));
    } else {
        for p in side_panes(app, layout.side, layout.compact) {
            let frame = scroll_pane::Frame {
                focused: app.focus == Some(p.id),
                color: None,
            };
            report.panes.push(scroll_pane::draw_rows(
                p.id.name(),
                &p.title,
                &p.lines,
                p.rows,
                app.pane_scroll[p.id.index()],
                frame,
                p.area,
                buf,
            ));
        }
    }
    timeline::render(app, layout.strip, buf);
    bars::render_status(app, layout.status, buf);
    bars::render_hints(app, layout.hints, buf);
    report.panes.extend(overlay::render_prompt(app, area, buf));
    if app.log_open() {
        report.panes.push(overlay::render_log(app, area, buf));
    }
    if app.help().is_some() {
        report.panes.push(help::render(app, area, buf));
    }
    palette::adapt(buf, app.colors);
    report
}

fn render_too_small(area: Rect, buf: &mut Buffer) {
    let text = vec![
        Line::from("terminal too small"),
        Line::from(format!(
            "{}×{} here; workcell needs {}×{}",
            area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
        )),
        Line::from("resize, or press q to quit"),
    ];
    let height = u16::try_from(text.len()).unwrap_or(3).min(area.height);
    let y = area.y + area.height.saturating_sub(height) / 2;
    Paragraph::new(text)
        .alignment(ratatui::layout::Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(
            Rect {
                x: area.x,
                y,
                width: area.width,
                height,
            },
            buf,
        );
}
