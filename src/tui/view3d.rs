//! The 3-D view: the scene's strokes on a canvas.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine};
use ratatui::widgets::{Block, Widget};

use crate::projection::Viewport;
use crate::scene::{SceneOptions, StrokeKind, fitted_camera, frame_strokes};
use crate::tui::app::{App, MarkerKind};
use crate::tui::palette::{COLLISION_COLOR, robot_color};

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
    let block = Block::bordered().title(title);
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
    let camera = fitted_camera(&app.camera, &vp, &planned.bounds);
    let frame = {
        let mut renderer = app.renderer.borrow_mut();
        frame_strokes(
            &app.scenario,
            planned.analysis.tracks(),
            app.delays().as_slice(),
            app.sample,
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
            for stroke in &frame.strokes {
                let color = frame.kind_of(stroke).map_or(Color::White, stroke_color);
                ctx.draw(&CanvasLine::new(
                    stroke.from.x,
                    stroke.from.y,
                    stroke.to.x,
                    stroke.to.y,
                    color,
                ));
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
