//! The app's state on its own: the results a frame reads are made for the state as it is
//! (never stale, never computed while drawing), the overlays are one at a time, and the
//! state changes only through `update` (the fields are private outside the app).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::time::{Duration, Instant};

use ratatui::layout::Position;
use workcell::edit::Editor;
use workcell::plan::retimed::Retiming;
use workcell::tui::layout::map::cell_at;
use workcell::tui::layout::screen::screen_layout;
use workcell::tui::state::{DelaySource, PlanKind, Runner};
use workcell::tui::still::{RenderOptions, app_for};
use workcell::tui::view::text_render::{buffer_to_text, render_buffer, render_frame};
use workcell::tui::{Action, App, ColorMode, MarkerKind};
use workcell::tui::{MouseInput, MouseKind};

fn sim1() -> App {
    App::with_editor(Editor::builtin().unwrap())
}

fn holds_cell() -> App {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/holds-beat-delay.toml");
    App::with_editor(Editor::open(&path).unwrap())
}

#[test]
fn the_timeline_is_made_for_the_plan_in_use_after_every_action() {
    let mut app = sim1();
    let analysis = app.analysis().unwrap();
    let as_programmed = analysis.timeline(&app.delays());
    assert_eq!(*app.timeline().unwrap(), *as_programmed);
    app.update(Action::ToggleDelay);
    assert!(app.delay_applied());
    let delays = app.delays();
    assert!(!delays.is_zero());
    // Independently: the kernel's timeline for those delays, and the retiming's own one.
    let expected = app.analysis().unwrap().timeline(&delays);
    assert_eq!(*app.timeline().unwrap(), *expected);
    let by_retiming = Retiming::Delays(delays).clearances(app.analysis().unwrap().tracks());
    assert_eq!(*app.timeline().unwrap(), by_retiming);
    assert_ne!(*app.timeline().unwrap(), *as_programmed);
}

#[test]
fn the_holds_timeline_follows_the_holds_when_they_are_applied() {
    let mut app = holds_cell();
    app.update(Action::ToggleDelay);
    assert!(app.holds_applied(), "{:?}", app.message());
    assert_eq!(app.shown_plan(), PlanKind::Holds);
    let retiming = app.retiming();
    let expected = retiming.clearances(app.analysis().unwrap().tracks());
    assert_eq!(*app.timeline().unwrap(), expected);
    assert!(
        app.timeline().unwrap().iter().all(|c| *c >= 0.0),
        "the holds are clear"
    );
}

#[test]
fn a_delay_the_analysis_did_not_store_is_certified_before_the_frame() {
    // `render --delay 7`: a delay no search proposed, so the analysis stored no certificate.
    let scenario = workcell::input::scenario::builtin::default_scenario().unwrap();
    let options = RenderOptions {
        sample: 0,
        delay: Some(7),
        size: (120, 40),
        view: None,
        marker: MarkerKind::Braille,
        wireframe: false,
        volumes: false,
        help_overlay: false,
        show: workcell::tui::state::MainView::Scene,
        ansi: false,
        color: ColorMode::TrueColor,
    };
    let app = app_for(scenario, &options);
    let delays = app.delays();
    let analysis = app.analysis().unwrap();
    assert!(analysis.stored_certification(&delays).is_none());
    let expected = analysis.certification_of(&delays);
    assert_eq!(app.certification(), Some(&expected));
}

#[test]
fn in_the_background_the_certification_arrives_as_a_job_and_the_frame_says_so_meanwhile() {
    let scenario = workcell::input::scenario::builtin::default_scenario().unwrap();
    let mut app = App::new_on(scenario, Runner::Background);
    let deadline = Instant::now() + Duration::from_secs(60);
    while app.analysis().is_none() {
        assert!(Instant::now() < deadline, "the analysis arrives");
        app.poll();
        std::thread::sleep(Duration::from_millis(5));
    }
    // A delay by a click on the map is one the analysis did not certify: find a cell of the
    // map whose delay (i - j) no search proposed, and click it.
    app.update(Action::Resize(120, 40));
    app.update(Action::ToggleMapView);
    while app.map_percent().is_some() {
        assert!(Instant::now() < deadline, "the map arrives");
        app.poll();
        std::thread::sleep(Duration::from_millis(5));
    }
    let view = screen_layout(app.area()).unwrap().view;
    let analysis = app.analysis().unwrap();
    let proposed = [analysis.exact.delay, analysis.heuristic.delay];
    let at = (view.y..view.y + view.height)
        .flat_map(|y| (view.x..view.x + view.width).map(move |x| Position::new(x, y)))
        .find(|&p| {
            cell_at(&app, view, p).is_some_and(|(i, j)| i > j && !proposed.contains(&Some(i - j)))
        })
        .expect("a cell of an unproposed delay");
    app.update(Action::Mouse(MouseInput {
        kind: MouseKind::Press,
        column: at.x,
        row: at.y,
    }));
    assert_eq!(app.found().unwrap().source, DelaySource::MapClick);
    if !app.delay_applied() {
        app.update(Action::ToggleDelay);
    }
    let delays = app.delays();
    assert!(!delays.is_zero());
    assert!(
        app.analysis()
            .unwrap()
            .stored_certification(&delays)
            .is_none()
    );
    while app.certification().is_none() {
        assert!(app.certifying(), "a job runs until it arrives");
        assert!(Instant::now() < deadline, "the certification arrives");
        // Drawing meanwhile computes nothing and does not wait.
        let _ = render_buffer(&app, 120, 40);
        app.poll();
        std::thread::sleep(Duration::from_millis(5));
    }
    let expected = app.analysis().unwrap().certification_of(&delays);
    assert_eq!(app.certification(), Some(&expected));
}

#[test]
fn drawing_reads_the_state_and_changes_nothing() {
    let mut app = sim1();
    app.update(Action::JumpWorst);
    let first = buffer_to_text(&render_frame(&mut app, 120, 40));
    let before = (
        app.sample(),
        app.delays(),
        app.message().map(str::to_string),
    );
    for _ in 0..3 {
        assert_eq!(buffer_to_text(&render_buffer(&app, 120, 40)), first);
    }
    assert_eq!(
        (
            app.sample(),
            app.delays(),
            app.message().map(str::to_string)
        ),
        before
    );
}

#[test]
fn one_overlay_at_a_time_and_any_other_key_closes_it() {
    let mut app = sim1();
    app.update(Action::ToggleHelp);
    assert!(app.help().is_some() && !app.log_open());
    app.update(Action::HelpSearch);
    app.update(Action::TypeChar('z'));
    assert_eq!(app.help().unwrap().query, "z");
    assert!(app.help().unwrap().typing);
    app.update(Action::Confirm);
    // A key the help does not take closes it and does nothing else.
    let sample = app.sample();
    app.update(Action::StepForward);
    assert!(app.help().is_none());
    assert_eq!(app.sample(), sample, "the closing key did not act unseen");
    app.update(Action::ToggleLog);
    assert!(app.log_open() && app.help().is_none());
    app.update(Action::ToggleHelp);
    assert!(!app.log_open(), "the log closed");
    assert!(app.help().is_none(), "and that key did nothing else");
}

#[test]
fn seek_focus_and_select_are_clamped_to_what_exists() {
    let mut app = sim1();
    app.update(Action::Seek(10_000));
    assert_eq!(app.sample(), app.horizon());
    app.update(Action::ShowMapPair(0, 0));
    assert_eq!(app.map_pair(), None, "a robot against itself is no pair");
    app.update(Action::ShowMapPair(1, 0));
    assert_eq!(app.map_pair(), Some((1, 0)));
    app.update(Action::EnterEdit);
    app.update(Action::SelectField(usize::MAX));
    let fields = app.editor().unwrap().fields().len();
    assert_eq!(app.selected(), fields - 1);
}
