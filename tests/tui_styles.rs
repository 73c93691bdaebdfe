//! Snapshots that keep styles where colour or emphasis carries meaning: the collision red,
//! the collision map's heat, the selected field. A change of colour shows in the style rows
//! or the legend of these files (`buffer_to_styled`), where a plain-text snapshot misses it.
//! Review changes with `cargo insta review`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use workcell::edit::Editor;
use workcell::tui::view::text_render::{buffer_to_styled, render_frame};
use workcell::tui::{Action, App, ColorMode};

/// The paper's simulation 1 in 16 colours (named colours read better than RGB triples).
fn sim1() -> App {
    let mut app = App::with_editor(Editor::builtin().unwrap());
    app.set_colors(ColorMode::Ansi16);
    app
}

fn styled(app: &mut App) -> String {
    buffer_to_styled(&render_frame(app, 80, 24))
}

#[test]
fn the_worst_sample_is_drawn_in_the_collision_red() {
    let mut app = sim1();
    app.update(Action::JumpWorst);
    let s = styled(&mut app);
    // Independently of the snapshot: the status line's verdict is red.
    let rows: Vec<&str> = s.lines().collect();
    let status = rows.iter().position(|r| r.contains("COLLI")).unwrap();
    let legend = &s[s.find("styles:").unwrap()..];
    let red_letters: Vec<char> = legend
        .lines()
        .filter(|l| l.contains("fg Red") || l.contains("fg LightRed") || l.contains("bg Red"))
        .filter_map(|l| l.trim().chars().next())
        .collect();
    assert!(!red_letters.is_empty(), "{legend}");
    let at = rows[status].find("COLLI").unwrap();
    let column = rows[status][..at].chars().count();
    let style_row: Vec<char> = rows[status + 1].chars().collect();
    assert!(
        style_row
            .get(column)
            .is_some_and(|c| red_letters.contains(c)),
        "the verdict is red: {}\n{}",
        rows[status],
        rows[status + 1]
    );
    insta::assert_snapshot!(s);
}

#[test]
fn the_collision_map_keeps_its_heat_colours() {
    let mut app = sim1();
    app.update(Action::ToggleMapView);
    insta::assert_snapshot!(styled(&mut app));
}

#[test]
fn the_selected_field_of_the_form_is_marked() {
    let mut app = sim1();
    app.update(Action::EnterEdit);
    app.update(Action::FieldDown);
    app.update(Action::FieldDown);
    insta::assert_snapshot!(styled(&mut app));
}

#[test]
fn a_change_of_colour_alone_changes_the_styled_text() {
    // The property the styled snapshots rest on: same symbols, other colours, other text.
    let mut a = sim1();
    let mut b = sim1();
    b.set_colors(ColorMode::Mono);
    let (fa, fb) = (render_frame(&mut a, 80, 24), render_frame(&mut b, 80, 24));
    assert_ne!(buffer_to_styled(&fa), buffer_to_styled(&fb));
}
