//! Every view at 80×24, 120×40 and 200×60 for the two-, three- and four-arm cells: no pane loses
//! rows silently, no line is cut mid-word without `…`, and the screens as snapshots.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use workcell::edit::Editor;
use workcell::tui::layout::screen as ui;
use workcell::tui::state::{MainView, PaneId};
use workcell::tui::text_fit::ELLIPSIS;
use workcell::tui::view::screen::{Report, render_report};
use workcell::tui::view::scroll_pane::PaneReport;
use workcell::tui::view::text_render::buffer_to_text;
use workcell::tui::{Action, App, ColorMode};

const SIZES: [(u16, u16); 3] = [(80, 24), (120, 40), (200, 60)];

/// The three cells: the built-in two-arm scenario, three arms, four arms.
fn configs() -> Vec<(&'static str, App)> {
    // Relative to the package root (where `cargo test` runs), so that the form's title is
    // the same in every checkout.
    let open = |p: &str| App::with_editor(Editor::open(Path::new(p)).unwrap());
    let mut two = App::with_editor(Editor::builtin().unwrap());
    two.update(Action::JumpWorst);
    let mut three = open("configs/three-arms.toml");
    three.update(workcell::tui::Action::Seek(40));
    three.update(Action::ToggleDelay);
    let mut four = open("configs/four-arm-cell.toml");
    four.update(workcell::tui::Action::Seek(23));
    four.update(Action::ToggleDelay);
    vec![
        ("two_arms", two),
        ("three_arms", three),
        ("four_arms", four),
    ]
}

/// The views: the main one, help, map, chart and the edit form.
const VIEWS: [&str; 5] = ["main", "help", "map", "chart", "form"];

fn show(app: &mut App, view: &str) {
    // Back to the plain view, by the keys a user would press.
    if app.help().is_some() || app.form_open() {
        app.update(Action::Cancel);
    }
    match app.main_view() {
        MainView::Map => app.update(Action::ToggleMapView),
        MainView::Sweep => app.update(Action::ToggleSweepView),
        MainView::Scene => {}
    }
    assert!(app.help().is_none() && !app.form_open() && app.main_view() == MainView::Scene);
    match view {
        "help" => app.update(Action::ToggleHelp),
        "map" => app.update(Action::ToggleMapView),
        "chart" => app.update(Action::ToggleSweepView),
        "form" => app.update(Action::EnterEdit),
        _ => {}
    }
}

fn draw(app: &mut App, (w, h): (u16, u16)) -> (Buffer, Report) {
    app.update(Action::Resize(w, h));
    app.prepare();
    let area = Rect::new(0, 0, w, h);
    let mut buf = Buffer::empty(area);
    let report = render_report(app, area, &mut buf);
    (buf, report)
}

fn row_text(buf: &Buffer, y: u16, x0: u16, x1: u16) -> String {
    (x0..x1)
        .filter_map(|x| buf.cell((x, y)).map(|c| c.symbol().to_string()))
        .collect()
}

/// The checks of one pane: hidden rows are announced; every row is a word-aligned piece of its
/// line or ends in `…`; the rows shown are on the screen.
fn check_pane(p: &PaneReport, buf: &Buffer, what: &str) {
    check_pane_under(p, buf, what, &[]);
}

/// [`check_pane`] for a pane that boxes drawn after it (`covered`) may hide.
fn check_pane_under(p: &PaneReport, buf: &Buffer, what: &str, covered: &[Rect]) {
    let hidden = |r: Rect| covered.iter().any(|c| c.intersects(r));
    let area = p.area;
    if p.hides_rows()
        && !hidden(Rect {
            y: area.y + area.height - 1,
            height: 1,
            ..area
        })
    {
        let bottom = row_text(buf, area.y + area.height - 1, area.x, area.x + area.width);
        assert!(
            bottom.contains("more ↓") || bottom.contains("above"),
            "{what}: pane '{}' hides rows without saying so: {bottom:?}",
            p.name
        );
    }
    for (i, row) in p.rows.iter().enumerate() {
        let source: Vec<char> = p.sources[row.source].chars().collect();
        let text = row.text();
        let after_cut = i > 0 && p.rows[i - 1].source == row.source && p.rows[i - 1].cut;
        if row.cut {
            assert!(
                text.ends_with(ELLIPSIS),
                "{what}: '{}' cut without …: {text:?}",
                p.name
            );
            continue;
        }
        let piece: String = source[row.start..row.end].iter().collect();
        assert!(
            text.trim_start().ends_with(piece.trim_start()),
            "{what}: '{}' row {text:?} is not its source piece {piece:?}",
            p.name
        );
        let next = source.get(row.end).copied();
        let prev_ok = row.start == 0 || after_cut || source[row.start - 1] == ' ';
        assert!(
            next.is_none_or(|c| c == ' ') && prev_ok,
            "{what}: '{}' row {text:?} ends mid-word (next {next:?}) in {:?}",
            p.name,
            p.sources[row.source]
        );
    }
    if p.name == "help" {
        return;
    }
    let inner_x = area.x + 1;
    for (k, row) in p.rows.iter().skip(p.first).take(p.shown).enumerate() {
        let y = area.y + 1 + u16::try_from(k).unwrap();
        if hidden(Rect {
            y,
            height: 1,
            ..area
        }) {
            continue;
        }
        let on_screen = row_text(buf, y, inner_x, area.x + area.width - 1);
        let drawn = row.text();
        assert_eq!(
            on_screen.trim_end(),
            drawn.trim_end(),
            "{what}: '{}' row {k} is not on the screen as reported",
            p.name
        );
    }
}

#[test]
fn every_view_at_every_size_shows_all_rows_or_says_what_it_hides() {
    let mut checked = 0;
    for (name, mut app) in configs() {
        for view in VIEWS {
            show(&mut app, view);
            for colors in [ColorMode::TrueColor, ColorMode::Mono] {
                app.set_colors(colors);
                for size in SIZES {
                    let what = format!("{name} {view} {}x{} {colors:?}", size.0, size.1);
                    let (buf, report) = draw(&mut app, size);
                    assert!(report.layout.is_some(), "{what}");
                    assert!(!report.panes.is_empty(), "{what}: no panes reported");
                    for (k, p) in report.panes.iter().enumerate() {
                        let covered: Vec<Rect> = report.panes[k + 1..]
                            .iter()
                            .filter(|o| matches!(o.name.as_str(), "help" | "log" | "prompt"))
                            .map(|o| o.area)
                            .collect();
                        check_pane_under(p, &buf, &what, &covered);
                        checked += 1;
                    }
                    // The compact layout's other panes, one Tab at a time.
                    if view == "main" && report.layout.is_some_and(|l| l.compact) {
                        for id in ui::TABS {
                            app.update(workcell::tui::Action::Focus(Some(id)));
                            let (buf, report) = draw(&mut app, size);
                            let shown: Vec<&str> =
                                report.panes.iter().map(|p| p.name.as_str()).collect();
                            assert!(shown.contains(&id.name()), "{what}: Tab to {id:?}");
                            for p in &report.panes {
                                check_pane(p, &buf, &format!("{what} tab {id:?}"));
                            }
                        }
                        app.update(workcell::tui::Action::Focus(None));
                    }
                }
            }
            app.set_colors(ColorMode::TrueColor);
        }
    }
    assert!(checked > 200, "{checked}");
}

#[test]
fn the_compact_layout_still_says_collision_delay_worst_pair_and_joint_angles() {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(workcell::tui::Action::Seek(36));
    let (buf, report) = draw(&mut app, (80, 24));
    let screen = buffer_to_text(&buf);
    assert!(report.layout.unwrap().compact);
    for needle in [
        "now: COLLISION",
        "answer: delay robot 2 by 2",
        "worst: -49 mm at t = 36, robot 1/L3-4 ↔",
        "robot 2 θ: -54.9 -8.6 62.2",
    ] {
        assert!(screen.contains(needle), "missing {needle:?}\n{screen}");
    }
    // The worst pair in full, by robot name, as the summary says it (wrapped on screen).
    let summary = report.panes.iter().find(|p| p.name == "summary").unwrap();
    assert!(
        summary
            .sources
            .iter()
            .any(|l| l.contains("worst: -49 mm at t = 36, robot 1/L3-4 ↔ robot 2/L3-4")),
        "{:?}",
        summary.sources
    );
    assert!(!summary.hides_rows(), "the compact summary is whole");
}

#[test]
fn the_help_scrolls_at_80x24_and_searches() {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.update(Action::Resize(80, 24));
    app.update(Action::ToggleHelp);
    let (buf, report) = draw(&mut app, (80, 24));
    let help = report.panes.iter().find(|p| p.name == "help").unwrap();
    assert!(help.hides_rows(), "80×24 cannot show every key at once");
    assert!(buffer_to_text(&buf).contains("more ↓"));
    app.update(Action::ScrollEdge { end: true });
    let (buf, _) = draw(&mut app, (80, 24));
    let end = buffer_to_text(&buf);
    assert!(end.contains("the ghost (p)"), "{end}");
    assert!(app.help().is_some(), "scrolling keeps the help open");
    app.update(Action::HelpSearch);
    for c in "ghost".chars() {
        app.update(Action::TypeChar(c));
    }
    app.update(Action::Confirm);
    let (buf, report) = draw(&mut app, (80, 24));
    let found = buffer_to_text(&buf);
    assert!(found.contains("ghost: as-programmed poses"), "{found}");
    assert!(!found.contains("play / pause"), "{found}");
    let help = report.panes.iter().find(|p| p.name == "help").unwrap();
    assert!(!help.hides_rows());
    app.update(Action::Cancel);
    assert!(
        app.help()
            .map_or(String::new(), |h| h.query.clone())
            .is_empty()
            && app.help().is_some(),
        "Esc clears the search first"
    );
    app.update(Action::Cancel);
    assert!(app.help().is_none(), "then closes the help");
}

#[test]
fn every_pane_is_reachable_in_full_by_scrolling() {
    let (_, mut app) = configs().pop().unwrap();
    app.update(Action::Resize(120, 40));
    for id in ui::focus_order(&app) {
        app.update(workcell::tui::Action::Focus(Some(id)));
        let max = ui::pane_max_scroll(&app, id);
        for _ in 0..=max {
            app.update(Action::Scroll(1));
        }
        assert_eq!(app.pane_scroll()[id.index()], max, "{id:?}");
        let (buf, report) = draw(&mut app, (120, 40));
        let p = report.panes.iter().find(|p| p.name == id.name()).unwrap();
        assert_eq!(
            p.first + p.shown,
            p.rows.len(),
            "{id:?}: the last row shows at the end"
        );
        check_pane(p, &buf, &format!("{id:?} scrolled"));
    }
    assert_ne!(app.focus(), Some(PaneId::Summary));
}

mod snapshots {
    use super::*;

    #[test]
    fn every_view_of_every_cell_at_every_size() {
        for (name, mut app) in configs() {
            for view in VIEWS {
                show(&mut app, view);
                for size in SIZES {
                    let (buf, _) = draw(&mut app, size);
                    insta::assert_snapshot!(
                        format!("{name}_{view}_{}x{}", size.0, size.1),
                        buffer_to_text(&buf)
                    );
                }
            }
        }
    }

    #[test]
    fn without_colour_the_map_and_the_collisions_are_glyphs() {
        let mut app = App::with_editor(Editor::builtin().unwrap());
        app.set_colors(ColorMode::Mono);
        app.update(workcell::tui::Action::Seek(36));
        let (buf, _) = draw(&mut app, (80, 24));
        assert!(
            buf.content
                .iter()
                .all(|c| c.fg == ratatui::style::Color::Reset
                    && c.bg == ratatui::style::Color::Reset),
            "no colour at all"
        );
        let scene = buffer_to_text(&buf);
        assert!(scene.contains("COLLISION"), "{scene}");
        insta::assert_snapshot!("no_colour_scene_80x24", scene);
        app.update(Action::ToggleMapView);
        let (buf, _) = draw(&mut app, (80, 24));
        let map = buffer_to_text(&buf);
        for glyph in ["╳", "•", "◆", "▴", "░"] {
            assert!(map.contains(glyph), "the map has no {glyph}\n{map}");
        }
        insta::assert_snapshot!("no_colour_map_80x24", map);
    }
}
