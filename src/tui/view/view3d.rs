//! The 3-D view: the scene's strokes on a canvas.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Context, Line as CanvasLine};

use crate::draw::projection::Viewport;
use crate::draw::scene::{SceneOptions, StrokeKind, frame_strokes};
use crate::tui::palette::{COLLISION_COLOR, robot_color};
use crate::tui::state::{App, MarkerKind};
use crate::tui::text_fit;
use crate::tui::view::scroll_pane;

/// A stroke's dash pattern, dots on and off (None: solid).
#[must_use]
pub fn dash_pattern(kind: StrokeKind) -> Option<(f64, f64)> {
    match kind {
        StrokeKind::CollidingVolume | StrokeKind::ClosestPair { colliding: true } => {
            Some((3.0, 2.0))
        }
        _ => None,
    }
}

/// The ghost's pattern: one dot in three.
const GHOST_DASH: (f64, f64) = (1.0, 2.0);

/// Draws a line from `a` to `b`, solid or dashed.
fn stroke(
    ctx: &mut Context<'_>,
    a: (f64, f64),
    b: (f64, f64),
    dash: Option<(f64, f64)>,
    color: Color,
) {
    let Some((on, off)) = dash else {
        ctx.draw(&CanvasLine::new(a.0, a.1, b.0, b.1, color));
        return;
    };
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = dx.hypot(dy);
    if !length.is_finite() || length < 1e-9 {
        ctx.draw(&CanvasLine::new(a.0, a.1, b.0, b.1, color));
        return;
    }
    let at = |t: f64| (a.0 + dx * t / length, a.1 + dy * t / length);
    let mut t = 0.0;
    // A stroke is at most a few thousand dots long, so this ends.
    while t < length {
        let end = (t + on - 1.0).max(t).min(length);
        let (p, q) = (at(t), at(end));
        ctx.draw(&CanvasLine::new(p.0, p.1, q.0, q.1, color));
        t += on + off;
    }
}

/// The 3-D view's legend: each robot's colour, the colliding dash, the ghost.
fn legend(app: &App) -> Line<'static> {
    let mut spans = vec![Span::raw(" ")];
    for (r, robot) in app.scenario.robots.iter().enumerate() {
        spans.push(Span::styled("━ ", Style::default().fg(robot_color(r))));
        spans.push(Span::raw(format!("{} ", robot.name)));
    }
    spans.push(Span::styled("┅ ", Style::default().fg(COLLISION_COLOR)));
    spans.push(Span::raw("colliding "));
    if app.ghost {
        spans.push(Span::styled("┄ ", Style::default().fg(Color::DarkGray)));
        spans.push(Span::raw("as programmed "));
    }
    Line::from(spans)
}

/// The colour of a stroke kind.
#[must_use]
pub fn stroke_color(kind: StrokeKind) -> Color {
    match kind {
        StrokeKind::Robot(i) | StrokeKind::BaseMarker(i) => robot_color(i),
        StrokeKind::Volume(_) => Color::Gray,
        StrokeKind::Grid => Color::DarkGray,
        StrokeKind::AxisX => Color::LightRed,
        StrokeKind::AxisY => Color::LightGreen,
        StrokeKind::AxisZ => Color::LightBlue,
        StrokeKind::CollidingVolume | StrokeKind::ClosestPair { colliding: true } => {
            COLLISION_COLOR
        }
        StrokeKind::ClosestPair { colliding: false } => Color::White,
    }
}

fn ratatui_marker(m: MarkerKind) -> Marker {
    match m {
        MarkerKind::Braille => Marker::Braille,
        MarkerKind::HalfBlock => Marker::HalfBlock,
        MarkerKind::Dot => Marker::Dot,
    }
}

/// Draws the view into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let title = format!(
        " {} │ {} ",
        app.scenario.name,
        if app.delay_applied {
            "avoiding motion"
        } else {
            "as programmed"
        }
    );
    let legend = text_fit::truncate(&legend(app), usize::from(area.width.saturating_sub(4)));
    let block =
        scroll_pane::block(&title, area.width, scroll_pane::Frame::default()).title_bottom(legend);
    let inner = block.inner(area);
    block.render(area, buf);
    let Some(planned) = &app.planned else {
        Span::styled(app.working_text(), Style::default().fg(Color::Yellow)).render(inner, buf);
        return;
    };
    let (dx, dy) = app.marker.dots_per_cell();
    let vp = Viewport::from_cells(inner.width, inner.height, dx, dy);
    let options = SceneOptions {
        hidden_lines: app.hidden_lines,
        show_volumes: app.show_volumes,
        bounds: planned.bounds,
    };
    let Some(camera) = app.drawn_camera(planned, &vp) else {
        Span::styled("fitting the view…", Style::default().fg(Color::Yellow)).render(inner, buf);
        return;
    };
    let (delays, at) = app.frame_at(app.sample);
    let ghost = if app.ghost && app.retimed() {
        let mut renderer = app.renderer.borrow_mut();
        let zero = vec![0; delays.as_slice().len()];
        let mut g = frame_strokes(
            &app.scenario,
            planned.analysis.tracks(),
            &zero,
            app.sample,
            &camera,
            &vp,
            SceneOptions {
                show_volumes: false,
                ..options
            },
            &mut renderer,
        );
        let kinds = g.kinds.clone();
        g.strokes
            .retain(|s| matches!(kinds.get(s.style), Some(StrokeKind::Robot(_))));
        g.labels.clear();
        Some(g)
    } else {
        None
    };
    let frame = {
        let mut renderer = app.renderer.borrow_mut();
        frame_strokes(
            &app.scenario,
            planned.analysis.tracks(),
            delays.as_slice(),
            at,
            &camera,
            &vp,
            options,
            &mut renderer,
        )
    };
    // Canvas points map by (resolution − 1) / width, so bounds of one dot less keep dots aligned.
    let x_max = (vp.width_dots - 1.0).max(1.0);
    let y_max = (vp.height_dots - 1.0).max(1.0);
    Canvas::default()
        .marker(ratatui_marker(app.marker))
        .x_bounds([0.0, x_max])
        .y_bounds([0.0, y_max])
        .paint(|ctx| {
            if let Some(g) = &ghost {
                for s in &g.strokes {
                    stroke(
                        ctx,
                        (s.from.x, s.from.y),
                        (s.to.x, s.to.y),
                        Some(GHOST_DASH),
                        Color::DarkGray,
                    );
                }
                ctx.layer();
            }
            for s in &frame.strokes {
                let kind = frame.kind_of(s);
                let color = kind.map_or(Color::White, stroke_color);
                stroke(
                    ctx,
                    (s.from.x, s.from.y),
                    (s.to.x, s.to.y),
                    kind.and_then(dash_pattern),
                    color,
                );
            }
            for label in &frame.labels {
                if label.at.x >= 0.0
                    && label.at.x <= x_max
                    && label.at.y >= 0.0
                    && label.at.y <= y_max
                {
                    ctx.print(
                        label.at.x,
                        label.at.y,
                        Span::styled(
                            label.text.clone(),
                            Style::default().fg(stroke_color(label.kind)),
                        ),
                    );
                }
            }
        })
        .render(inner, buf);
}
