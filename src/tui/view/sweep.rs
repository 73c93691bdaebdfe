//! The sweep chart: delay against base distance (the paper's Fig. 4.3), for the current scenario.

use crate::tui::text_fit;
use crate::tui::view::scroll_pane;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::layout::Rect as Area;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Widget, Wrap};

use crate::input::motion::to_f64;
use crate::kernel::format::format_number;
use crate::plan::sweep::collision_free_from_mm;
use crate::tui::state::App;

/// Draws the chart into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let block = scroll_pane::block(
        " delay against base distance (Fig. 4.3) │ c: back to the 3-D view ",
        area.width,
        scroll_pane::Frame::default(),
    );
    let rows = match &app.sweep {
        None => {
            let text = app.sweep_percent().map_or_else(
                || "computing the sweep…".to_string(),
                |p| format!("computing the sweep… {p} %"),
            );
            Paragraph::new(text).block(block).render(area, buf);
            return;
        }
        Some(Err(reason)) => {
            Paragraph::new(format!("no sweep: {reason}"))
                .wrap(Wrap { trim: true })
                .block(block)
                .render(area, buf);
            return;
        }
        Some(Ok(rows)) => rows,
    };
    let found: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| r.delay.map(|d| (r.base_distance_mm, to_f64(d))))
        .collect();
    let top = found.iter().map(|p| p.1).fold(1.0_f64, f64::max).ceil() + 2.0;
    // Distances where no delay works sit on the top edge, in red.
    let none: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.delay.is_none())
        .map(|r| (r.base_distance_mm, top))
        .collect();
    let (x_min, x_max) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r.base_distance_mm), hi.max(r.base_distance_mm))
        });
    let free_from = collision_free_from_mm(rows);
    let current = app
        .scenario
        .robots
        .get(1)
        .zip(app.scenario.robots.first())
        .map(|(b, a)| (b.base_mm - a.base_mm).norm());
    let mut datasets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::default().fg(Color::Cyan))
            .data(&found),
        Dataset::default()
            .marker(Marker::Dot)
            .graph_type(GraphType::Scatter)
            .style(Style::default().fg(Color::Red))
            .data(&none),
    ];
    let here: Vec<(f64, f64)> = current
        .map(|d| vec![(d, 0.0), (d, top)])
        .unwrap_or_default();
    if !here.is_empty() {
        datasets.push(
            Dataset::default()
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(Color::Yellow))
                .data(&here),
        );
    }
    let title = match free_from {
        Some(d) => format!("collision-free without delay from {} mm", format_number(d)),
        None => "collisions remain at the largest distance".to_string(),
    };
    let x_labels: Vec<Line> = [x_min, (x_min + x_max) / 2.0, x_max]
        .iter()
        .map(|v| Line::from(format_number(v.round())))
        .collect();
    let y_labels: Vec<Line> = [0.0, top / 2.0, top]
        .iter()
        .map(|v| Line::from(format_number(v.round())))
        .collect();
    let block = block.title_bottom(Span::styled(
        text_fit::fit_str(
            &format!(" {title} "),
            usize::from(area.width.saturating_sub(4)),
        ),
        Style::default().fg(Color::Green),
    ));
    let inner = block.inner(area);
    block.render(area, buf);
    if inner.height < 6 || inner.width < 20 {
        return;
    }
    // The axis names and the legend sit outside the plot, so they never cover the data.
    let dim = Style::default().fg(Color::DarkGray);
    let names = |r: usize| {
        app.scenario
            .robots
            .get(r)
            .map_or_else(|| format!("robot {}", r + 1), |x| x.name.clone())
    };
    buf.set_line(
        inner.x,
        inner.y,
        &text_fit::truncate(
            &Line::from(Span::styled(" ↑ delay, samples", dim)),
            usize::from(inner.width),
        ),
        inner.width,
    );
    let chart_area = Area {
        y: inner.y + 1,
        height: inner.height - 3,
        ..inner
    };
    let x_name = format!("base distance {} to {}, mm →", names(0), names(1));
    let x_name = text_fit::fit_str(&x_name, usize::from(inner.width));
    let x_w = u16::try_from(text_fit::str_width(&x_name)).unwrap_or(0);
    buf.set_string(
        inner.x + inner.width.saturating_sub(x_w),
        inner.y + inner.height - 2,
        &x_name,
        dim,
    );
    let mut legend = vec![
        Span::styled(" ━ ", Style::default().fg(Color::Cyan)),
        Span::raw("minimal delay  "),
        Span::styled("• ", Style::default().fg(Color::Red)),
        Span::raw("no delay works (drawn at the top)  "),
    ];
    if let Some(d) = current {
        legend.push(Span::styled("│ ", Style::default().fg(Color::Yellow)));
        legend.push(Span::raw(format!(
            "this cell, {} mm",
            format_number(d.round())
        )));
    }
    buf.set_line(
        inner.x,
        inner.y + inner.height - 1,
        &text_fit::truncate(&Line::from(legend), usize::from(inner.width)),
        inner.width,
    );
    Chart::new(datasets)
        .x_axis(
            Axis::default()
                .bounds([x_min, x_max.max(x_min + 1.0)])
                .labels(x_labels),
        )
        .y_axis(Axis::default().bounds([0.0, top]).labels(y_labels))
        .legend_position(None)
        .render(chart_area, buf);
}
