//! The terminal app driven through its key map and `App::update`, and its screens as snapshots.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use workcell::draw::projection::{Camera, ViewPreset};
use workcell::edit::Editor;
use workcell::input::scenario::Scenario;
use workcell::input::scenario::builtin::default_scenario;
use workcell::plan::search::SearchKind;
use workcell::tui::keymap::{BINDINGS, EDIT_BINDINGS, KeyContext, action_for};
use workcell::tui::state::DelaySource;
use workcell::tui::view::text_render::{buffer_to_text, render_frame};
use workcell::tui::{Action, App, PlayState};

fn default_app() -> App {
    App::with_editor(Editor::builtin().unwrap())
}

fn view(key: KeyEvent) -> Option<Action> {
    action_for(KeyContext::View, key)
}

fn paper(name: &str) -> Scenario {
    Scenario::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs/paper")
            .join(name),
    )
    .unwrap()
}

fn press(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

/// Every pane's logical lines (before wrapping), one a line: what a pane says, whatever its
/// width wraps.
fn pane_lines(app: &mut App, w: u16, h: u16) -> String {
    let mut buf = ratatui::buffer::Buffer::empty(ratatui::layout::Rect::new(0, 0, w, h));
    let report = workcell::tui::view::screen::render_report(
        app,
        ratatui::layout::Rect::new(0, 0, w, h),
        &mut buf,
    );
    report
        .panes
        .iter()
        .flat_map(|p| p.sources.iter().cloned())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The parts of the state a key can change, for before/after comparisons.
fn fingerprint(app: &App) -> String {
    format!(
        "{:?} {:?} {:?} {:?}",
        (
            app.sample(),
            app.delay_applied(),
            app.found(),
            app.play(),
            app.speed_index(),
            app.looping()
        ),
        (
            app.camera(),
            app.hidden_lines(),
            app.show_volumes(),
            app.help().is_some(),
            &app.message(),
            app.should_quit()
        ),
        (
            app.scenario().margin_mm,
            app.scenario().delayed_robot,
            &app.mode(),
            app.selected(),
            app.dirty(),
            app.scenario().robots.len()
        ),
        (app.editor().map(Editor::text), app.main_view()),
    ) + &format!(
        " {:?}",
        (
            app.focus(),
            app.pane_scroll(),
            app.ghost(),
            app.log_open(),
            app.map_pair(),
            app.shown_robot(),
            app.suspend_requested(),
            (
                app.help().map_or(0, |h| h.scroll),
                &app.help().map_or(String::new(), |h| h.query.clone()),
                app.help().is_some_and(|h| h.typing)
            )
        )
    )
}

#[test]
fn key_map_table() {
    let cases: &[(KeyEvent, Option<Action>)] = &[
        (press(KeyCode::Char('q')), Some(Action::Quit)),
        (press(KeyCode::Esc), Some(Action::Cancel)),
        (
            KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL),
            Some(Action::Quit),
        ),
        (press(KeyCode::Char('c')), Some(Action::ToggleSweepView)),
        (press(KeyCode::Char('y')), None),
        (press(KeyCode::Char(' ')), Some(Action::TogglePlay)),
        (press(KeyCode::Right), Some(Action::StepForward)),
        (press(KeyCode::Char('.')), Some(Action::StepForward)),
        (press(KeyCode::Left), Some(Action::StepBack)),
        (press(KeyCode::Home), Some(Action::JumpStart)),
        (press(KeyCode::End), Some(Action::JumpEnd)),
        (press(KeyCode::Char('l')), Some(Action::Orbit(10.0, 0.0))),
        (press(KeyCode::Char('j')), Some(Action::Orbit(0.0, -10.0))),
        (press(KeyCode::Char('Z')), Some(Action::Zoom(0.8))),
        (press(KeyCode::Char('d')), Some(Action::Pan(0.1, 0.0))),
        (
            press(KeyCode::Char('3')),
            Some(Action::View(ViewPreset::Top)),
        ),
        (
            press(KeyCode::Char('5')),
            Some(Action::View(ViewPreset::Phi60)),
        ),
        (
            press(KeyCode::Char('r')),
            Some(Action::RunSearch(SearchKind::Heuristic)),
        ),
        (
            press(KeyCode::Char('b')),
            Some(Action::RunSearch(SearchKind::Blind)),
        ),
        (
            press(KeyCode::Char('e')),
            Some(Action::RunSearch(SearchKind::Exact)),
        ),
        (press(KeyCode::Char('-')), Some(Action::AdjustMargin(-10.0))),
        (press(KeyCode::Char('?')), Some(Action::ToggleHelp)),
        (press(KeyCode::F(5)), None),
        (press(KeyCode::Char('Q')), None),
    ];
    for (key, expected) in cases {
        assert_eq!(view(*key), *expected, "{key:?}");
    }
    let edit_cases: &[(KeyEvent, Option<Action>)] = &[
        (press(KeyCode::Down), Some(Action::FieldDown)),
        (press(KeyCode::Char('k')), Some(Action::FieldUp)),
        (
            press(KeyCode::Left),
            Some(Action::Step {
                up: false,
                large: false,
            }),
        ),
        (
            press(KeyCode::PageUp),
            Some(Action::Step {
                up: true,
                large: true,
            }),
        ),
        (press(KeyCode::Enter), Some(Action::StartTyping)),
        (press(KeyCode::Char('u')), Some(Action::Undo)),
        (
            KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL),
            Some(Action::Redo),
        ),
        (press(KeyCode::Esc), Some(Action::Cancel)),
    ];
    for (key, expected) in edit_cases {
        assert_eq!(action_for(KeyContext::Edit, *key), *expected, "{key:?}");
    }
    assert_eq!(
        action_for(KeyContext::Typing, press(KeyCode::Char('q'))),
        Some(Action::TypeChar('q')),
        "q is text while typing"
    );
    assert_eq!(
        action_for(KeyContext::Question, press(KeyCode::Char('y'))),
        Some(Action::Answer('y'))
    );
    assert_eq!(
        action_for(KeyContext::Question, press(KeyCode::Char('x'))),
        None
    );
}

#[test]
fn every_key_in_the_help_overlay_changes_the_state() {
    let prepared = |edit: bool| {
        let mut app = default_app();
        app.update(workcell::tui::Action::Seek(20));
        app.update(Action::Orbit(33.0, 7.0));
        app.update(Action::Zoom(1.7));
        if edit {
            app.update(Action::EnterEdit);
            app.update(workcell::tui::Action::SelectField(10));
        }
        // One change, so undo has something to undo.
        app.update(Action::AdjustMargin(10.0));
        app
    };
    for (edit, bindings, context) in [
        (false, BINDINGS, KeyContext::View),
        (true, EDIT_BINDINGS, KeyContext::Edit),
    ] {
        for binding in bindings {
            let action = action_for(context, binding.example)
                .unwrap_or_else(|| panic!("help lists '{}' but it maps to nothing", binding.keys));
            let mut app = prepared(edit);
            let before = fingerprint(&app);
            app.update(action);
            assert_ne!(
                fingerprint(&app),
                before,
                "'{}' ({}) did nothing",
                binding.keys,
                binding.description
            );
        }
    }
}

#[test]
fn playback_steps_loops_and_stops() {
    let mut app = default_app();
    assert_eq!(app.horizon(), 50);
    app.update(Action::StepBack);
    assert_eq!(app.sample(), 0, "cannot step before 0");
    app.update(Action::JumpEnd);
    assert_eq!(app.sample(), 50);
    app.update(Action::StepForward);
    assert_eq!(app.sample(), 50, "cannot step past the end");
    app.update(Action::TogglePlay);
    assert_eq!(app.play(), PlayState::Playing);
    app.update(Action::Tick);
    assert_eq!(app.sample(), 0, "looping wraps around");
    app.update(Action::ToggleLoop);
    app.update(Action::JumpEnd);
    app.update(Action::Tick);
    assert_eq!(
        (app.sample(), app.play()),
        (50, PlayState::Paused),
        "without loop it stops at the end"
    );
    for _ in 0..3 {
        app.update(Action::SpeedUp);
    }
    for _ in 0..20 {
        app.update(Action::SpeedUp);
    }
    assert_eq!(app.speed(), 1000, "faster than 100 samples/s");
    for _ in 0..20 {
        app.update(Action::SlowDown);
    }
    assert_eq!(app.speed(), 1);
}

#[test]
fn applying_the_delay_switches_between_fig_4_1_and_fig_4_2() {
    let mut app = default_app();
    assert_eq!(app.delays().as_slice(), &[0, 0]);
    app.update(Action::ToggleDelay);
    assert!(app.delay_applied());
    assert_eq!(
        app.delays().as_slice(),
        &[0, 2],
        "the exact minimum of the literal simulation 1"
    );
    assert_eq!(app.horizon(), 52);
    app.update(Action::JumpEnd);
    app.update(Action::ToggleDelay);
    assert_eq!(app.delays().as_slice(), &[0, 0]);
    assert_eq!(
        app.sample(),
        50,
        "the cursor is clamped to the shorter horizon"
    );
}

#[test]
fn rerunning_the_heuristic_finds_its_own_answer_and_counts_checks() {
    let mut app = default_app();
    app.update(Action::RunSearch(SearchKind::Heuristic));
    let found = app.found().unwrap();
    assert_eq!(
        (found.source, found.delay, found.checks),
        (DelaySource::Search(SearchKind::Heuristic), Some(3), 5)
    );
    app.update(Action::RunSearch(SearchKind::Blind));
    let found = app.found().unwrap();
    assert_eq!(
        (found.source, found.delay, found.checks),
        (DelaySource::Search(SearchKind::Blind), Some(2), 2)
    );
}

#[test]
fn choosing_the_other_robot_replans_and_says_no_delay_works() {
    let mut app = default_app();
    app.update(Action::NextDelayedRobot);
    assert_eq!(app.delayed_robot(), 0);
    let plan = app.analysis().unwrap();
    assert_eq!(plan.exact.delay, None);
    let why = plan.no_delay_reason.as_ref().unwrap();
    assert!(
        workcell::report::text::no_delay_reason(app.scenario(), why, 0, plan.max_delay())
            .contains("end pose lies on")
    );
    app.update(Action::ToggleDelay);
    assert!(!app.delay_applied(), "nothing to apply");
}

#[test]
fn margin_keys_replan_and_never_go_negative() {
    let mut app = default_app();
    app.update(Action::AdjustMargin(-10.0));
    assert_eq!(app.scenario().margin_mm, 90.0);
    let smaller = app.analysis().unwrap().exact.delay;
    for _ in 0..20 {
        app.update(Action::AdjustMargin(-10.0));
    }
    assert_eq!(app.scenario().margin_mm, 0.0);
    assert!(smaller <= Some(2));
}

#[test]
fn help_closes_on_any_key_without_acting() {
    let mut app = default_app();
    app.update(Action::ToggleHelp);
    assert!(app.help().is_some());
    app.update(Action::Quit);
    assert!(app.help().is_none());
    assert!(
        !app.should_quit(),
        "the key that closes help does not also quit"
    );
    app.update(Action::Quit);
    assert!(app.should_quit());
}

#[test]
fn random_key_sequences_never_panic() {
    // A fixed pseudo-random walk over every key the map knows, at several sizes.
    let keys: Vec<KeyEvent> = BINDINGS
        .iter()
        .chain(EDIT_BINDINGS)
        .map(|b| b.example)
        .chain([
            press(KeyCode::Right),
            press(KeyCode::End),
            press(KeyCode::Char('Z')),
            press(KeyCode::Char('7')),
            press(KeyCode::Backspace),
        ])
        .filter(|k| !matches!(k.code, KeyCode::Char('s' | 'S')) && k.modifiers.is_empty())
        .collect();
    let mut app = default_app();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    for step in 0..400 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let key = keys[(state % keys.len() as u64) as usize];
        if let Some(action) = action_for(app.key_context(), key).filter(|a| *a != Action::Quit) {
            app.update(action);
        }
        app.update(Action::Tick);
        if step % 25 == 0 {
            let w = 1 + (state % 200) as u16;
            let h = 1 + ((state >> 8) % 70) as u16;
            let _ = render_frame(&mut app, w, h);
        }
    }
}

mod snapshots {
    use super::*;
    use workcell::tui::MarkerKind;
    use workcell::tui::still::{RenderOptions, app_for};

    fn options() -> RenderOptions {
        RenderOptions {
            sample: 0,
            delay: None,
            size: (120, 40),
            view: None,
            marker: MarkerKind::Braille,
            wireframe: false,
            volumes: false,
            help_overlay: false,
            show: workcell::tui::state::MainView::Scene,
            ansi: false,
            color: workcell::tui::ColorMode::TrueColor,
        }
    }

    fn text(app: &mut App, w: u16, h: u16) -> String {
        buffer_to_text(&render_frame(app, w, h))
    }

    #[test]
    fn default_scenario_at_sample_0() {
        insta::assert_snapshot!(text(&mut default_app(), 120, 40));
    }

    #[test]
    fn arms_collide_at_sample_36_forearms_highlighted_in_red() {
        let mut app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 36,
                ..options()
            },
        );
        // Buffer's Debug output carries the colours, so the warning colour is checked too.
        insta::assert_debug_snapshot!(render_frame(&mut app, 100, 32));
    }

    #[test]
    fn delay_2_applied_at_sample_36_is_clear() {
        let mut app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 36,
                delay: Some(2),
                ..options()
            },
        );
        insta::assert_snapshot!(text(&mut app, 120, 40));
    }

    #[test]
    fn camera_presets() {
        for view in ViewPreset::ALL {
            let mut app = app_for(
                default_scenario().unwrap(),
                &RenderOptions {
                    sample: 25,
                    view: Some(view),
                    ..options()
                },
            );
            insta::assert_snapshot!(
                format!("camera_preset_{}_at_sample_25", view.name()),
                text(&mut app, 120, 40)
            );
        }
    }

    #[test]
    fn hidden_line_mode_against_plain_wireframe() {
        let mut hidden = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 25,
                ..options()
            },
        );
        let mut plain = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 25,
                wireframe: true,
                ..options()
            },
        );
        let (hidden, plain) = (text(&mut hidden, 120, 40), text(&mut plain, 120, 40));
        assert_ne!(hidden, plain);
        insta::assert_snapshot!("hidden_line_mode_at_sample_25", hidden);
        insta::assert_snapshot!("plain_wireframe_at_sample_25", plain);
    }

    #[test]
    fn help_overlay_lists_every_key() {
        let mut app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                help_overlay: true,
                ..options()
            },
        );
        // Tall enough for every binding at once (smaller screens scroll the help).
        let screen = text(&mut app, 140, 50);
        for b in BINDINGS.iter().chain(EDIT_BINDINGS) {
            assert!(
                screen.contains(b.description),
                "help is missing '{}'",
                b.description
            );
        }
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn tiny_terminal_says_it_is_too_small() {
        let screen = text(&mut default_app(), 40, 10);
        assert!(screen.contains("terminal too small"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn no_delay_works_when_robot_1_waits_in_simulation_1() {
        let mut scenario = default_scenario().unwrap();
        scenario.delayed_robot = workcell::input::scenario::DelayedRobot::Fixed(0);
        let mut app = App::new(scenario);
        let screen = text(&mut app, 140, 45);
        assert!(screen.contains("NO DELAY WORKS"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn three_camera_moves_from_the_phi_30_view() {
        let mut app = default_app();
        app.update(Action::View(ViewPreset::Phi30));
        app.update(Action::Orbit(20.0, 0.0));
        app.update(Action::Zoom(1.5));
        app.update(Action::ToggleProjection);
        assert_eq!(
            app.camera().azimuth_deg,
            Camera::preset(ViewPreset::Phi30).azimuth_deg + 20.0
        );
        insta::assert_snapshot!(text(&mut app, 120, 40));
    }

    #[test]
    fn sweep_chart_of_simulation_1_with_the_plus_45_reading() {
        let mut app = app_for(
            paper("sim1-theta2-plus45.toml"),
            &RenderOptions {
                show: workcell::tui::state::MainView::Sweep,
                ..options()
            },
        );
        let screen = text(&mut app, 120, 40);
        assert!(
            screen.contains("collision-free without delay from 1800 mm"),
            "{screen}"
        );
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn three_arms_with_the_prioritized_schedule_applied_at_sample_40() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/three-arms.toml");
        let mut app = App::new(Scenario::load(&path).unwrap());
        app.update(workcell::tui::Action::Seek(40));
        app.update(Action::ToggleDelay);
        assert_eq!(
            app.delays().as_slice(),
            &[5, 0, 11],
            "the best order 2 > 1 > 3"
        );
        let screen = text(&mut app, 140, 45);
        // The order by priority and each robot's delay, by name (2 > 1 > 3: robot 2 first).
        let lines = pane_lines(&mut app, 140, 45);
        assert!(
            lines.contains(
                "schedule robot 2 > robot 1 > robot 3, delays robot 2 0, robot 1 5, robot 3 11 \
                 · makespan 61 (applied)"
            ),
            "{lines}"
        );
        // The status line keeps the delays (its time part's short form too).
        let status = screen.lines().nth(43).unwrap();
        assert!(status.contains("5/0/11)"), "{status}");
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn collision_map_of_the_plus_45_reading_with_delay_11_and_its_colours() {
        let mut app = app_for(
            paper("sim1-theta2-plus45.toml"),
            &RenderOptions {
                show: workcell::tui::state::MainView::Map,
                delay: Some(11),
                sample: 30,
                ..options()
            },
        );
        let buf = render_frame(&mut app, 100, 32);
        let screen = buffer_to_text(&buf);
        assert!(
            screen.contains("collision map: robot 1 samples"),
            "{screen}"
        );
        // Buffer's Debug output carries the heat colours, the path and the cursor.
        insta::assert_debug_snapshot!(buf);
    }

    #[test]
    fn heuristic_warning_on_the_literal_simulation_1() {
        let screen = text(&mut default_app(), 140, 45);
        assert!(
            screen.contains("heuristic answered 3 but the minimum is 2"),
            "{screen}"
        );
        assert!(screen.contains("≠ exact!"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn table_1_with_bases_1700_apart_shows_the_heuristic_trace() {
        let mut app = App::new(paper("table1-bases-1700.toml"));
        let screen = text(&mut app, 140, 45);
        assert!(screen.contains("25✓ 13✗ 19✓ 16✗ 17✓"));
        insta::assert_snapshot!(screen);
    }
}

/// Robot 1 turns θ1 by 360° every sample, sweeping through robot 2 between samples only.
fn spinner(substeps: usize) -> Scenario {
    let text = format!(
        "name = \"spinner\"\nsamples = 4\nmargin_mm = 100.0\ndelayed_robot = 2\nsubsteps = {substeps}\n\n\
         [[robot]]\nname = \"spinner\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"polynomial\"\ncoefficients = [[180.0, 360.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0], [90.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0]]\n\n\
         [[robot]]\nname = \"bystander\"\nmodel = \"puma560\"\nbase_mm = [1300.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n\
         to_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n"
    );
    workcell::input::scenario::parse_scenario(std::path::Path::new("spinner.toml"), &text).unwrap()
}

/// Regression: the rerun keys used to search again without the substeps, so `e` replaced the
/// plan's substep-aware answer with a delay the plan had rejected, and `t` applied it.
#[test]
fn rerun_keys_keep_the_substep_aware_answer_and_t_never_applies_a_rejected_delay() {
    let plain = App::new(spinner(0));
    assert_eq!(
        plain.found().unwrap().delay,
        Some(0),
        "clear at every sample"
    );
    let mut app = App::new(spinner(3));
    assert_eq!(app.found().unwrap().delay, None, "collides between samples");
    for kind in [SearchKind::Exact, SearchKind::Blind, SearchKind::Heuristic] {
        app.update(Action::RunSearch(kind));
        assert_eq!(app.found().unwrap().delay, None, "{kind:?}");
        app.update(Action::ToggleDelay);
        assert!(!app.delay_applied(), "{kind:?}: nothing free to apply");
        assert_eq!(app.delays().as_slice(), &[0, 0]);
    }
}

mod navigation {
    use super::*;
    use workcell::tui::layout::screen as ui;
    use workcell::tui::state::{MainView, PaneId};
    use workcell::tui::{MouseInput, MouseKind};

    fn config(name: &str) -> App {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        App::with_editor(Editor::open(&path).unwrap())
    }

    fn screen(app: &mut App, w: u16, h: u16) -> String {
        buffer_to_text(&render_frame(app, w, h))
    }

    fn keys(app: &mut App, codes: &[KeyEvent]) {
        for key in codes {
            if let Some(action) = action_for(app.key_context(), *key) {
                app.update(action);
            }
        }
    }

    fn click(app: &mut App, kind: MouseKind, column: u16, row: u16) {
        app.update(Action::Mouse(MouseInput { kind, column, row }));
    }

    #[test]
    fn esc_closes_what_is_open_and_never_quits() {
        let mut app = default_app();
        app.update(Action::ToggleDelay);
        app.update(Action::Orbit(30.0, 0.0));
        let camera = *app.camera();
        keys(&mut app, &[press(KeyCode::Char('E')), press(KeyCode::Esc)]);
        assert!(!app.form_open(), "Esc leaves the form");
        keys(&mut app, &[press(KeyCode::Esc), press(KeyCode::Esc)]);
        assert!(!app.should_quit(), "Esc at the top level does not quit");
        assert_eq!(app.message(), Some("nothing to close; q quits"));
        assert!(
            app.delay_applied() && *app.camera() == camera,
            "nothing lost"
        );
        keys(&mut app, &[press(KeyCode::Char('m')), press(KeyCode::Esc)]);
        assert_eq!(app.main_view(), MainView::Scene, "Esc closes the map");
        keys(&mut app, &[press(KeyCode::Tab), press(KeyCode::Esc)]);
        assert_eq!(app.focus(), None, "Esc releases the pane focus");
        keys(&mut app, &[press(KeyCode::Char('q'))]);
        assert!(app.should_quit(), "q quits");
    }

    #[test]
    fn ctrl_z_asks_the_event_loop_to_suspend() {
        let mut app = default_app();
        keys(
            &mut app,
            &[KeyEvent::new(KeyCode::Char('z'), KeyModifiers::CONTROL)],
        );
        assert!(app.suspend_requested() && !app.should_quit());
    }

    #[test]
    fn tab_focuses_each_pane_and_the_arrows_scroll_it() {
        let mut app = App::with_editor(
            Editor::open(
                &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("configs/four-arm-cell.toml"),
            )
            .unwrap(),
        );
        app.update(Action::Resize(80, 24));
        let order = ui::focus_order(&app);
        assert_eq!(order, ui::TABS.to_vec());
        for id in &order {
            keys(&mut app, &[press(KeyCode::Tab)]);
            assert_eq!(app.focus(), Some(*id));
            assert!(screen(&mut app, 80, 24).contains(id.name()));
            let max = ui::pane_max_scroll(&app, *id);
            if *id == PaneId::Distances {
                assert!(
                    max > 0,
                    "four arms have more distance pairs than 80×24 shows"
                );
            }
            for _ in 0..max + 3 {
                keys(&mut app, &[press(KeyCode::Down)]);
            }
            assert_eq!(
                app.pane_scroll()[id.index()],
                max,
                "{id:?} stops at its end"
            );
            if max > 0 {
                keys(&mut app, &[press(KeyCode::Up)]);
                assert_eq!(app.pane_scroll()[id.index()], max - 1);
            }
        }
        keys(&mut app, &[press(KeyCode::Tab)]);
        assert_eq!(
            app.focus(),
            None,
            "Tab after the last pane leaves the panes"
        );
        keys(
            &mut app,
            &[KeyEvent::new(KeyCode::BackTab, KeyModifiers::SHIFT)],
        );
        assert_eq!(app.focus(), order.last().copied());
    }

    #[test]
    fn page_keys_jump_a_tenth_and_collision_keys_jump_to_collisions() {
        let mut app = default_app();
        keys(
            &mut app,
            &[press(KeyCode::PageDown), press(KeyCode::PageDown)],
        );
        assert_eq!(app.sample(), 10, "a tenth of the 50-sample horizon, twice");
        keys(&mut app, &[press(KeyCode::PageUp)]);
        assert_eq!(app.sample(), 5);
        keys(&mut app, &[press(KeyCode::Char('}'))]);
        assert_eq!(app.sample(), 34, "the collision 34..=38 starts at 34");
        keys(&mut app, &[press(KeyCode::Char('}'))]);
        assert_eq!(app.sample(), 34);
        assert_eq!(app.message(), Some("no collision after t = 34"));
        app.update(workcell::tui::Action::Seek(45));
        keys(&mut app, &[press(KeyCode::Char('{'))]);
        assert_eq!(app.sample(), 34);
        keys(&mut app, &[press(KeyCode::Char('W'))]);
        assert_eq!(app.sample(), 36, "the worst sample");
        assert!(app.message().unwrap().contains("-49 mm"));
    }

    /// The 3-D view's cells only.
    fn view_text(app: &mut App) -> String {
        let view = ui::screen_layout(ratatui::layout::Rect::new(0, 0, 120, 40))
            .unwrap()
            .view;
        let buf = render_frame(app, 120, 40);
        let mut out = String::new();
        for y in view.y + 1..view.y + view.height - 1 {
            for x in view.x..view.x + view.width {
                out.push_str(buf.cell((x, y)).unwrap().symbol());
            }
            out.push('\n');
        }
        out
    }

    #[test]
    fn the_ghost_shows_the_programmed_poses_behind_the_delayed_ones() {
        let mut app = default_app();
        app.update(workcell::tui::Action::Seek(36));
        let plain = view_text(&mut app);
        app.update(Action::ToggleGhost);
        assert_eq!(
            view_text(&mut app),
            plain,
            "no delay applied: nothing behind"
        );
        app.update(Action::ToggleDelay);
        let delayed = view_text(&mut app);
        let legend = screen(&mut app, 120, 40);
        app.update(Action::ToggleGhost);
        let without = view_text(&mut app);
        assert_ne!(delayed, without, "the ghost adds the as-programmed poses");
        assert!(
            legend.contains("┄ as programmed"),
            "and says so in the legend"
        );
    }

    #[test]
    fn the_mouse_seeks_zooms_orbits_scrolls_and_picks_map_cells() {
        let mut app = default_app();
        app.update(Action::Resize(120, 40));
        let layout = ui::screen_layout(app.area()).unwrap();
        let x = layout.strip.x + 1 + layout.strip.width / 2;
        click(&mut app, MouseKind::Press, x, layout.strip.y + 2);
        assert_eq!(app.sample(), 25, "the middle of the timeline");
        click(
            &mut app,
            MouseKind::Drag,
            layout.strip.x + 1,
            layout.strip.y + 2,
        );
        assert_eq!(app.sample(), 0, "dragging along it seeks");
        click(&mut app, MouseKind::Release, 0, 0);
        let zoom = app.camera().zoom;
        let (cx, cy) = (layout.view.x + 10, layout.view.y + 10);
        click(&mut app, MouseKind::WheelUp, cx, cy);
        assert!(app.camera().zoom > zoom, "the wheel zooms the 3-D view");
        let azimuth = app.camera().azimuth_deg;
        click(&mut app, MouseKind::Press, cx, cy);
        click(&mut app, MouseKind::Drag, cx + 5, cy);
        click(&mut app, MouseKind::Release, cx + 5, cy);
        assert_ne!(app.camera().azimuth_deg, azimuth, "dragging orbits");
        let side = layout.side;
        click(
            &mut app,
            MouseKind::Press,
            side.x + 3,
            side.y + side.height - 3,
        );
        let focused = app.focus().expect("a click focuses the pane under it");
        click(
            &mut app,
            MouseKind::WheelDown,
            side.x + 3,
            side.y + side.height - 3,
        );
        assert!(app.pane_scroll()[focused.index()] > 0 || ui::pane_max_scroll(&app, focused) == 0);
        // The map: a click shows that pair of samples, as a trial delay.
        app.update(Action::ToggleMapView);
        let at = ratatui::layout::Position::new(layout.view.x + 40, layout.view.y + 20);
        let (i, j) = workcell::tui::layout::map::cell_at(&app, layout.view, at).unwrap();
        assert!(i >= j, "{i} {j}");
        click(&mut app, MouseKind::Press, at.x, at.y);
        let found = app.found().unwrap();
        assert_eq!(
            (found.source, found.delay),
            (DelaySource::MapClick, Some(i - j))
        );
        assert_eq!(app.sample(), i);
        let delays = app.delays();
        let tracks = app.analysis().unwrap().tracks();
        assert_eq!(
            (
                tracks.local_sample(0, delays.of(0), app.sample()),
                tracks.local_sample(1, delays.of(1), app.sample())
            ),
            (i, j),
            "the 3-D view shows exactly that cell"
        );
        app.update(Action::RunSearch(SearchKind::Exact));
        assert_eq!(
            app.found().unwrap().delay,
            Some(2),
            "e is back to the exact answer"
        );
    }

    #[test]
    fn the_map_shows_any_pair_of_three_arms() {
        let mut app = config("configs/three-arms.toml");
        let start = workcell::tui::layout::map::map_robots(&app);
        assert_eq!(start, (0, 2), "robot 1 × the delayed robot 3 at first");
        let mut seen = vec![start];
        for _ in 0..3 {
            app.update(Action::NextMapPair);
            seen.push(workcell::tui::layout::map::map_robots(&app));
        }
        let unordered: std::collections::BTreeSet<(usize, usize)> =
            seen.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
        assert_eq!(unordered.len(), 3, "every pair: {seen:?}");
        app.update(Action::ToggleMapView);
        app.update(workcell::tui::Action::ShowMapPair(0, 1));
        assert!(
            screen(&mut app, 120, 40)
                .contains("collision map: robot 1 samples → × robot 2 samples")
        );
    }

    #[test]
    fn four_arms_show_the_schedule_as_the_answer_and_nothing_contradicts_it() {
        let mut app = config("configs/four-arm-cell.toml");
        app.update(Action::ToggleDelay);
        assert_eq!(app.delays().as_slice(), &[5, 7, 0, 10]);
        app.update(Action::Resize(200, 60));
        // Focused, the search pane gets all the rows it wants.
        app.update(workcell::tui::Action::Focus(Some(PaneId::Search)));
        let s = screen(&mut app, 200, 60);
        // Delays by robot index 5/7/0/10, listed in the priority order 3 > 1 > 2 > 4.
        let lines = pane_lines(&mut app, 200, 60);
        assert!(
            lines.contains(
                "answer: schedule robot 3 > robot 1 > robot 2 > robot 4, delays robot 3 0, \
                 robot 1 5, robot 2 7, robot 4 10 · applied"
            ),
            "{lines}"
        );
        assert!(
            lines.contains(
                "schedule robot 3 > robot 1 > robot 2 > robot 4, delays robot 3 0, robot 1 5, \
                 robot 2 7, robot 4 10 · makespan 60 (applied)"
            ),
            "{lines}"
        );
        assert!(!s.contains("NO DELAY WORKS"), "{s}");
        assert!(!s.contains("— applied"), "{s}");
        assert!(
            s.contains("found by exact: none (the schedule is what t applies)"),
            "{s}"
        );
        assert!(s.contains("delaying robot 4 alone"), "{s}");
        assert!(
            app.message().unwrap().starts_with(
                "schedule applied: priority robot 3 > robot 1 > robot 2 > robot 4; start \
                     delays robot 3 0, robot 1 5, robot 2 7, robot 4 10"
            ),
            "{:?}",
            app.message()
        );
    }

    #[test]
    fn when_nothing_works_the_app_says_what_might() {
        let mut app = default_app();
        app.update(Action::NextDelayedRobot);
        assert_eq!(app.delayed_robot(), 0);
        assert_eq!(
            workcell::tui::content::panes::what_might_work(&app).as_deref(),
            Some("no delay of robot 1 works — press n to delay robot 2 (needs 2)")
        );
        let s = screen(&mut app, 140, 45);
        assert!(s.contains("press n to delay robot 2"), "{s}");
        app.update(Action::NextDelayedRobot);
        assert_eq!(app.found().unwrap().delay, Some(2), "and n does it");
    }

    #[test]
    fn the_distance_table_adds_up_as_printed() {
        let mut app = default_app();
        app.update(workcell::tui::Action::Seek(36));
        let s = screen(&mut app, 120, 40);
        let mut rows = 0;
        for line in s.lines() {
            let Some(at) = line.find(" − ") else {
                continue;
            };
            let Some(eq) = line.find(" = ") else { continue };
            let number = |t: &str| -> Option<i64> {
                let t = t.trim().trim_matches('│');
                let (a, b) = t.trim().split_once('.')?;
                let sign = if a.starts_with('-') { -1 } else { 1 };
                Some(
                    sign * (a.trim_start_matches('-').parse::<i64>().ok()? * 10
                        + b.parse::<i64>().ok()?),
                )
            };
            let before = &line[..at];
            let dist = number(before.rsplit(' ').next().unwrap());
            let thr = number(&line[at + " − ".len()..eq]);
            let clear = number(line[eq + 3..].split_whitespace().next().unwrap());
            if let (Some(d), Some(t), Some(c)) = (dist, thr, clear) {
                assert_eq!(d - t, c, "{line}");
                rows += 1;
            }
        }
        assert_eq!(rows, 4, "{s}");
        assert!(s.contains("320.3 − 369.7 = -49.4"), "{s}");
        let s = screen(&mut app, 200, 60);
        assert!(
            s.contains("L3-4 = links 3-4; L5-6 = links 5-6"),
            "the labels' legend: {s}"
        );
        // The robots by name, above their volumes: no number is both a robot's and a volume's.
        assert!(s.contains("robot 1 ↔ robot 2"), "{s}");
        assert!(!s.contains("1:L3-4"), "{s}");
    }

    #[test]
    fn a_message_cut_in_the_status_line_is_whole_in_the_log() {
        let mut app = default_app();
        app.update(Action::Resize(80, 24));
        app.update(Action::ToggleDelay);
        let message = app.message().unwrap().to_string();
        let s = screen(&mut app, 80, 24);
        let status = s.lines().nth(22).unwrap();
        let shown = status
            .split(" │ ")
            .find(|part| part.starts_with("delay 2 applied"))
            .unwrap_or_else(|| panic!("the fresh message is shown: {status}"));
        assert!(
            shown == message
                || (shown.ends_with('…') && message.starts_with(shown.trim_end_matches('…'))),
            "{status}"
        );
        keys(&mut app, &[press(KeyCode::Char(':'))]);
        assert!(app.log_open());
        let s = screen(&mut app, 80, 24);
        assert!(
            s.contains("delay 2 applied: the avoiding motion (Fig. 4.2)"),
            "{s}"
        );
        keys(&mut app, &[press(KeyCode::Esc)]);
        assert!(!app.log_open() && !app.should_quit());
        assert_eq!(app.log().last(), Some(&message));
    }

    #[test]
    fn the_status_line_says_collision_view_and_toggles() {
        let mut app = default_app();
        app.update(workcell::tui::Action::Seek(36));
        app.update(Action::View(ViewPreset::Phi30));
        app.update(Action::ToggleVolumes);
        app.update(Action::ToggleGhost);
        app.update(Action::JumpWorst);
        app.update(Action::StepForward);
        for (w, h) in [(80, 24), (120, 40), (200, 60)] {
            let s = screen(&mut app, w, h);
            let status = s.lines().nth(usize::from(h) - 2).unwrap();
            assert!(status.contains("COLLI"), "{w}: {status}");
            assert!(status.contains("φ30"), "{w}: {status}");
            assert!(
                status.contains("vol") && status.contains("ghost"),
                "{w}: {status}"
            );
            let hints = s.lines().nth(usize::from(h) - 1).unwrap();
            assert!(hints.trim_end().ends_with("? help"), "{w}: {hints}");
        }
    }

    #[test]
    fn the_form_takes_auto_a_name_and_substeps_and_keeps_the_result_in_view() {
        use workcell::edit::FieldId;
        use workcell::input::scenario::DelayedRobot;
        let mut app = default_app();
        app.update(Action::EnterEdit);
        let select = |app: &mut App, id: FieldId| {
            app.update(workcell::tui::Action::SelectField(
                app.editor()
                    .unwrap()
                    .fields()
                    .iter()
                    .position(|f| f.id == id)
                    .unwrap(),
            ));
        };
        let type_value = |app: &mut App, text: &str| {
            app.update(Action::StartTyping);
            for _ in 0..16 {
                app.update(Action::Backspace);
            }
            for c in text.chars() {
                app.update(Action::TypeChar(c));
            }
            app.update(Action::Confirm);
        };
        select(&mut app, FieldId::DelayedRobot);
        type_value(&mut app, "auto");
        assert_eq!(
            app.scenario().delayed_robot,
            DelayedRobot::Auto,
            "{:?}",
            app.message()
        );
        type_value(&mut app, "robot 1");
        assert_eq!(app.scenario().delayed_robot, DelayedRobot::Fixed(0));
        type_value(&mut app, "nobody");
        assert!(
            app.message()
                .unwrap()
                .contains("a robot number, a robot name or 'auto'")
        );
        app.update(Action::Cancel);
        app.update(Action::Step {
            up: true,
            large: false,
        });
        assert_eq!(app.scenario().delayed_robot, DelayedRobot::Fixed(1));
        app.update(Action::Step {
            up: true,
            large: false,
        });
        assert_eq!(
            app.scenario().delayed_robot,
            DelayedRobot::Auto,
            "round to auto"
        );
        select(&mut app, FieldId::Substeps);
        type_value(&mut app, "3");
        assert_eq!(app.scenario().substeps, 3);
        assert!(
            app.editor()
                .as_ref()
                .unwrap()
                .text()
                .contains("substeps = 3")
        );
        let s = screen(&mut app, 80, 24);
        assert!(s.contains("while editing: the result"), "{s}");
        assert!(s.contains("answer:") && s.contains("worst:"), "{s}");
    }
}

mod palettes {
    use super::*;
    use ratatui::style::Color;
    use workcell::tui::ColorMode;
    use workcell::tui::palette::{self, COLLISION_COLOR, HEAT_RAMP_16, ROBOT_COLORS};

    fn rgb(c: Color) -> (i32, i32, i32) {
        match c {
            Color::Rgb(r, g, b) => (r.into(), g.into(), b.into()),
            Color::Indexed(i) => {
                // Render the index through the 16-colour table for a comparable value.
                let Some(Color::Rgb(r, g, b)) = Some(index_rgb(i)) else {
                    unreachable!()
                };
                (r.into(), g.into(), b.into())
            }
            other => {
                let table = [
                    (Color::Black, (0, 0, 0)),
                    (Color::Red, (205, 0, 0)),
                    (Color::Green, (0, 205, 0)),
                    (Color::Yellow, (205, 205, 0)),
                    (Color::Blue, (0, 0, 238)),
                    (Color::Magenta, (205, 0, 205)),
                    (Color::Cyan, (0, 205, 205)),
                    (Color::Gray, (229, 229, 229)),
                    (Color::DarkGray, (127, 127, 127)),
                    (Color::LightRed, (255, 0, 0)),
                    (Color::LightGreen, (0, 255, 0)),
                    (Color::LightYellow, (255, 255, 0)),
                    (Color::LightBlue, (92, 92, 255)),
                    (Color::LightMagenta, (255, 0, 255)),
                    (Color::LightCyan, (0, 255, 255)),
                    (Color::White, (255, 255, 255)),
                ];
                table
                    .iter()
                    .find(|(k, _)| *k == other)
                    .map(|(_, v)| *v)
                    .unwrap()
            }
        }
    }

    fn index_rgb(i: u8) -> Color {
        let cube = [0, 95, 135, 175, 215, 255];
        match i {
            16..=231 => {
                let k = i - 16;
                Color::Rgb(
                    cube[usize::from(k / 36)],
                    cube[usize::from((k / 6) % 6)],
                    cube[usize::from(k % 6)],
                )
            }
            232..=255 => {
                let v = 8 + 10 * (i - 232);
                Color::Rgb(v, v, v)
            }
            _ => Color::Rgb(0, 0, 0),
        }
    }

    /// Every role's colour in a mode: robots, collision, the heat map's levels.
    fn roles(mode: ColorMode) -> Vec<(String, Color)> {
        let mut out = Vec::new();
        for (i, c) in ROBOT_COLORS.iter().enumerate() {
            out.push((
                format!("robot {}", i + 1),
                palette::convert(*c, mode).unwrap(),
            ));
        }
        out.push((
            "collision".into(),
            palette::convert(COLLISION_COLOR, mode).unwrap(),
        ));
        let heat: Vec<Color> = if mode.few_colors() {
            HEAT_RAMP_16.to_vec()
        } else {
            (0..5)
                .map(|k| palette::heat(f64::from(k) * 250.0, 1000.0))
                .collect()
        };
        out.push((
            "map collision".into(),
            palette::convert(
                if mode.few_colors() {
                    Color::Red
                } else {
                    palette::HEAT_COLLISION
                },
                mode,
            )
            .unwrap(),
        ));
        for (k, c) in heat.into_iter().enumerate() {
            out.push((format!("map level {k}"), palette::convert(c, mode).unwrap()));
        }
        out
    }

    #[test]
    fn each_palette_keeps_robots_collisions_and_the_heat_map_apart() {
        let mut table = String::new();
        for mode in [ColorMode::TrueColor, ColorMode::Ansi256, ColorMode::Ansi16] {
            let roles = roles(mode);
            table.push_str(&format!("{}\n", mode.name()));
            for (role, c) in &roles {
                table.push_str(&format!("  {role:<14} {c:?}\n"));
            }
            let distance = |a: Color, b: Color| {
                let (a, b) = (rgb(a), rgb(b));
                (a.0 - b.0).pow(2) + (a.1 - b.1).pow(2) + (a.2 - b.2).pow(2)
            };
            let robots: Vec<Color> = roles[..ROBOT_COLORS.len()].iter().map(|r| r.1).collect();
            let collision = roles[ROBOT_COLORS.len()].1;
            for (i, a) in robots.iter().enumerate() {
                assert!(
                    distance(*a, collision) > 60 * 60,
                    "{mode:?}: robot {} vs red",
                    i + 1
                );
                for b in &robots[i + 1..] {
                    assert_ne!(a, b, "{mode:?}: two robots share a colour");
                }
            }
            let map: Vec<Color> = roles[ROBOT_COLORS.len() + 1..]
                .iter()
                .map(|r| r.1)
                .collect();
            for (i, a) in map.iter().enumerate() {
                for b in &map[i + 1..] {
                    assert!(
                        distance(*a, *b) > 20 * 20,
                        "{mode:?}: map colours {a:?} {b:?} too close"
                    );
                }
            }
        }
        insta::assert_snapshot!(table);
    }

    #[test]
    fn a_frame_in_256_or_16_colours_sends_no_24_bit_colour() {
        let mut app = App::new(paper("sim1-theta2-plus45.toml"));
        app.update(Action::ToggleMapView);
        for mode in [ColorMode::Ansi256, ColorMode::Ansi16] {
            app.set_colors(mode);
            let buf = render_frame(&mut app, 120, 40);
            for cell in &buf.content {
                for c in [cell.fg, cell.bg] {
                    assert!(!matches!(c, Color::Rgb(..)), "{mode:?}: {c:?}");
                    if mode == ColorMode::Ansi16 {
                        assert!(!matches!(c, Color::Indexed(_)), "{mode:?}: {c:?}");
                    }
                }
            }
            let ansi = workcell::tui::view::text_render::buffer_to_ansi(&buf);
            assert!(
                !ansi.contains("38;2;") && !ansi.contains("48;2;"),
                "{mode:?}"
            );
        }
        app.set_colors(ColorMode::TrueColor);
        let ansi =
            workcell::tui::view::text_render::buffer_to_ansi(&render_frame(&mut app, 120, 40));
        assert!(ansi.contains("48;2;"), "the heat map in 24-bit");
    }
}

mod holds {
    use super::*;
    use workcell::tui::state::PlanKind;
    use workcell::tui::view::bars::collides_now;
    use workcell::tui::view::timeline::{Mark, marks};

    fn app_on(config: &str) -> App {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(config);
        App::with_editor(Editor::open(&path).unwrap())
    }

    /// Steps the animation through every global sample of the plan in use and checks each
    /// against the collision map of the two robots (the map, not the app's own check).
    fn every_sample_is_free_on_the_map(app: &mut App) {
        app.update(Action::JumpStart);
        let analysis = app.analysis().unwrap();
        let map = analysis.map(0, 1).unwrap();
        let horizon = app.horizon();
        for k in 0..=horizon {
            assert_eq!(app.sample(), k);
            let (i, j) = (app.own_sample(0), app.own_sample(1));
            assert!(
                !map.collides(i, j),
                "t = {k}: cell ({i}, {j}) collides on the map"
            );
            assert_eq!(collides_now(app), Some(false), "t = {k}");
            app.update(Action::StepForward);
        }
        assert_eq!(app.sample(), horizon, "stepping stops at the end");
    }

    #[test]
    fn where_no_start_delay_works_the_holds_are_shown_first_and_t_applies_them() {
        let mut app = app_on("pick-and-place-hold.toml");
        let plan = app.holds_plan().cloned().unwrap();
        assert_eq!(
            plan.start_delay, None,
            "the config's claim: no start delay works"
        );
        let makespan = plan.makespan().unwrap();
        // The only fix is the answer shown, before any key.
        assert!(app.holds_best());
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        assert!(!app.holds_applied());
        // H shows the start delay (none works: t has nothing to apply) and back.
        assert_eq!(view(press(KeyCode::Char('H'))), Some(Action::SwitchPlan));
        app.update(Action::SwitchPlan);
        assert_eq!(app.shown_plan(), PlanKind::StartDelay);
        assert_eq!(app.t_offer(), None);
        app.update(Action::SwitchPlan);
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        assert_eq!(app.t_offer(), Some("apply holds"));
        app.update(Action::ToggleDelay);
        assert!(app.holds_applied());
        assert_eq!(app.horizon(), makespan);
        let msg = app.message().unwrap().to_string();
        assert!(msg.contains("holds applied"), "{msg}");
        // The config's comment: "left" holds 7 samples at its via point 1 (its sample 10).
        assert_eq!(plan.holds.len(), 1);
        assert_eq!(
            (
                plan.holds[0].robot,
                plan.holds[0].via_point,
                plan.holds[0].after_sample
            ),
            (0, 1, 10)
        );
        assert_eq!(plan.holds[0].samples, 7);
        every_sample_is_free_on_the_map(&mut app);
        // As programmed the robots collide somewhere, so holds are what makes it free.
        app.update(Action::ToggleDelay);
        assert!(!app.holds_applied());
        assert!(!app.analysis().unwrap().as_programmed.collision_free);
    }

    #[test]
    fn three_robots_h_and_t_apply_the_schedule_with_holds() {
        let mut app = app_on("three-arm-pick-and-place.toml");
        assert!(app.holds_plan().is_none(), "two-robot holds only for two");
        let makespan = app.holds_makespan().unwrap();
        assert_eq!(
            app.holds_start_makespan(),
            None,
            "no start-delay schedule works"
        );
        // The holds are the only fix: shown first.
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        app.update(Action::ToggleDelay);
        assert!(app.holds_applied());
        assert_eq!(app.horizon(), makespan);
        let msg = app.message().unwrap().to_string();
        assert!(msg.contains("left holds 7 samples"), "{msg}");
        // Every global sample, every pair, checked on the tracks directly.
        app.update(Action::JumpStart);
        let tracks = app.analysis().unwrap().tracks().clone();
        for k in 0..=makespan {
            assert_eq!(app.sample(), k);
            let own: Vec<usize> = (0..3).map(|r| app.own_sample(r)).collect();
            for r in 0..3 {
                for q in r + 1..3 {
                    assert!(
                        !tracks.robots_collide(r, own[r], q, own[q]),
                        "t = {k}: robots {r} and {q} collide"
                    );
                }
            }
            assert_eq!(collides_now(&app), Some(false), "t = {k}");
            app.update(Action::StepForward);
        }
        // I writes both holds as waits: the scenario is then collision-free as programmed.
        app.update(Action::HoldsToWaits);
        let msg = app.message().unwrap().to_string();
        assert!(msg.contains("inserted as waits"), "{msg}");
        assert!(app.analysis().unwrap().as_programmed.collision_free);
    }

    #[test]
    fn holds_beat_the_start_delay_and_both_plans_switch_back_and_forth() {
        let mut app = app_on("holds-beat-delay.toml");
        let plan = app.holds_plan().cloned().unwrap();
        let (_, _, delay_makespan) = plan.start_delay.unwrap();
        let makespan = plan.makespan().unwrap();
        assert!(makespan < delay_makespan, "{makespan} vs {delay_makespan}");
        // The config's numbers: holds finish at 40, the best start delay (right waits 29)
        // at 49; so the holds are shown first, and t applies them.
        assert_eq!((makespan, delay_makespan), (40, 49));
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        app.update(Action::ToggleDelay);
        assert!(app.holds_applied());
        assert_eq!(app.horizon(), makespan);
        every_sample_is_free_on_the_map(&mut app);
        // H while applied: the start delay is applied in its place.
        app.update(Action::SwitchPlan);
        assert!(app.delay_applied() && !app.holds_applied());
        assert_eq!(app.shown_plan(), PlanKind::StartDelay);
        assert_eq!(app.delays().as_slice(), &[0, 29]);
        assert_eq!(app.horizon(), delay_makespan);
        every_sample_is_free_on_the_map(&mut app);
        app.update(Action::SwitchPlan);
        assert!(app.holds_applied());
        assert_eq!(app.horizon(), makespan);
    }

    #[test]
    fn the_summary_leads_with_the_holds_when_they_beat_the_start_delay() {
        let mut app = app_on("holds-beat-delay.toml");
        // The plan's holds, from the plan (which tests/holds.rs checks by brute force).
        let holds: Vec<(usize, usize, usize, usize)> = app
            .holds_list()
            .iter()
            .map(|h| (h.robot, h.via_point, h.after_sample, h.samples))
            .collect();
        assert_eq!(holds, vec![(1, 0, 0, 8), (1, 1, 10, 9)]);
        let lines = pane_lines(&mut app, 160, 50);
        let summary: Vec<&str> = lines
            .lines()
            .skip_while(|l| !l.starts_with(" now:"))
            .take(5)
            .collect();
        assert_eq!(
            summary[1..],
            [
                " answer: holds at via points, makespan 40 (a start delay: 49) · t applies",
                "   right holds 8 samples at via point 0 (its sample 0)",
                "   right holds 9 samples at via point 1 (its sample 10)",
                " or: delay right by 29 (makespan 49) · H shows",
            ],
            "{lines}"
        );
        // The compact layout says it in one row a line.
        let lines = pane_lines(&mut app, 80, 24);
        for needle in [
            " answer: holds, makespan 40 vs 49 · t applies",
            "   right 8 at its start",
            "   right 9 at via point 1 (its sample 10)",
            " or: delay right 29 (makespan 49) · H shows",
        ] {
            assert!(lines.contains(needle), "{needle:?} in\n{lines}");
        }
        let screen = screen(&mut app, 80, 24);
        assert!(
            screen.contains("right 9 at via point 1 (its sample 10)"),
            "{screen}"
        );
        let mut buf = ratatui::buffer::Buffer::empty(ratatui::layout::Rect::new(0, 0, 80, 24));
        let report = workcell::tui::view::screen::render_report(
            &app,
            ratatui::layout::Rect::new(0, 0, 80, 24),
            &mut buf,
        );
        let summary = report.panes.iter().find(|p| p.name == "summary").unwrap();
        assert!(
            !summary.hides_rows(),
            "the compact summary is whole:\n{screen}"
        );
    }

    #[test]
    fn the_timeline_marks_each_held_sample_and_the_via_points() {
        let mut app = app_on("holds-beat-delay.toml");
        // The start delay shown (H), as programmed: no holds; robot 0 is at rest at its two
        // inner via points (samples 10
        // and 30 of 40), robot 1 at one (10 of 20); as programmed own sample = global sample.
        app.update(Action::SwitchPlan);
        assert_eq!(app.shown_plan(), PlanKind::StartDelay);
        let m = marks(&app);
        let vias = |r: usize| -> Vec<usize> {
            m.iter()
                .enumerate()
                .filter(|(_, x)| **x == Some(Mark::Via(r)))
                .map(|(k, _)| k)
                .collect()
        };
        assert!(m.iter().all(|x| !matches!(x, Some(Mark::Hold(_)))));
        assert_eq!(vias(0), vec![10, 30]);
        // Robot 1's only one is at sample 10 too, where the first robot's mark is drawn.
        assert_eq!(vias(1), Vec::<usize>::new());
        app.update(Action::SwitchPlan);
        app.update(Action::ToggleDelay);
        let plan = app.holds_plan().cloned().unwrap();
        let m = marks(&app);
        for r in 0..2 {
            let held = m.iter().filter(|x| **x == Some(Mark::Hold(r))).count();
            let planned: usize = plan.holds_of(r).map(|h| h.samples).sum();
            assert_eq!(held, planned, "robot {r}");
        }
    }

    #[test]
    fn shown_but_not_applied_the_timeline_marks_where_each_hold_would_begin() {
        let app = app_on("pick-and-place-hold.toml");
        // Shown first (no start delay works), not applied.
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        assert!(!app.holds_applied());
        let m = marks(&app);
        // As programmed, own sample = global sample: "left" would be held at its sample 10.
        let held: Vec<usize> = (0..m.len())
            .filter(|&k| matches!(m[k], Some(Mark::Hold(_))))
            .collect();
        assert_eq!(held, vec![10]);
        assert_eq!(m[10], Some(Mark::Hold(0)));
    }

    #[test]
    fn seconds_follow_samples_when_the_scenario_has_a_period() {
        let mut app = app_on("pick-and-place-hold.toml");
        // period_s = 0.02: 12 samples are 0.24 s; the run as programmed is 25 samples, 0.5 s.
        assert_eq!(app.sample_text(12), "12 (0.24 s)");
        let status = screen(&mut app, 160, 50);
        assert!(status.contains("t = 0 (0 s) of 25 (0.5 s)"), "{status}");
        let mut plain = app_on("holds-beat-delay.toml");
        assert_eq!(plain.sample_text(12), "12");
        assert!(screen(&mut plain, 160, 50).contains("t = 0 of 40 "));
    }

    #[test]
    fn random_keys_on_a_holds_scenario_never_panic() {
        let mut app = app_on("pick-and-place-hold.toml");
        let keys: Vec<KeyEvent> = "HtIuUm.,}{WgGEawxKJjkhl\x1b"
            .chars()
            .map(|c| press(KeyCode::Char(c)))
            .chain([
                press(KeyCode::Esc),
                press(KeyCode::Right),
                press(KeyCode::Down),
            ])
            .collect();
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        for step in 0..600 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let key = keys[(state % keys.len() as u64) as usize];
            if let Some(action) = action_for(app.key_context(), key)
                .filter(|a| !matches!(a, Action::Quit | Action::Save | Action::SaveAs))
            {
                app.update(action);
            }
            if step % 20 == 0 {
                let w = 60 + (state % 120) as u16;
                let h = 20 + ((state >> 8) % 40) as u16;
                let _ = render_frame(&mut app, w, h);
            }
        }
    }

    #[test]
    fn i_writes_the_holds_as_waits_in_one_undoable_edit() {
        let mut app = app_on("pick-and-place-hold.toml");
        let before = app.editor().as_ref().unwrap().text().to_string();
        assert_eq!(view(press(KeyCode::Char('I'))), Some(Action::HoldsToWaits));
        app.update(Action::HoldsToWaits);
        let after = app.editor().as_ref().unwrap().text().to_string();
        assert!(
            after.contains("{ wait = 7 }"),
            "a wait of 7 samples in the file:\n{after}"
        );
        // The programme as written now is the plan with holds: free as programmed.
        let analysis = app.analysis().unwrap();
        assert!(analysis.as_programmed.collision_free, "{:?}", app.message());
        assert_eq!(
            app.scenario().robots[0].motion.duration(),
            20 + 7,
            "two moves of 10 and the wait"
        );
        assert!(!app.delay_applied());
        app.update(Action::Undo);
        assert_eq!(app.editor().as_ref().unwrap().text(), before);
        app.update(Action::Redo);
        assert_eq!(app.editor().as_ref().unwrap().text(), after);
    }

    #[test]
    fn when_no_holds_work_h_and_i_say_why_and_change_nothing() {
        // The pick-and-place programmes with the bases 100 mm apart: the arms overlap at
        // their start poses, so no plan of any kind works.
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs/pick-and-place-hold.toml");
        let text = std::fs::read_to_string(src)
            .unwrap()
            .replace("[0.0, -600.0, 0.0]", "[0.0, -50.0, 0.0]")
            .replace("[0.0, 600.0, 0.0]", "[0.0, 50.0, 0.0]");
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("no-holds-{}.toml", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let mut app = App::with_editor(Editor::open(&path).unwrap());
        let _ = std::fs::remove_file(&path);
        assert!(app.holds_plan().is_none_or(|h| h.path.is_none()));
        app.update(Action::SwitchPlan);
        assert_eq!(app.shown_plan(), PlanKind::StartDelay);
        let msg = app.message().unwrap().to_string();
        assert!(msg.starts_with("no holds plan"), "{msg}");
        app.update(Action::ToggleDelay);
        assert!(!app.holds_applied());
        app.update(Action::HoldsToWaits);
        assert!(app.message().unwrap().starts_with("no holds to insert"));
        assert!(!app.dirty());
        let _ = render_frame(&mut app, 80, 24);
    }

    #[test]
    fn three_robots_without_via_points_hold_only_at_their_starts() {
        // No via points: the schedule with holds is the start-delay schedule (delays 5/0/11,
        // makespan 61, the config's comment), each delay a hold at the start.
        let mut app = app_on("three-arms.toml");
        assert_eq!(app.holds_start_makespan(), Some(61));
        assert_eq!(app.holds_makespan(), Some(61));
        assert!(app.holds_list().iter().all(|h| h.via_point == 0));
        let held: Vec<(usize, usize)> = app
            .holds_list()
            .iter()
            .map(|h| (h.robot, h.samples))
            .collect();
        assert_eq!(held, vec![(0, 5), (2, 11)]);
        app.update(Action::SwitchPlan);
        assert_eq!(app.shown_plan(), PlanKind::Holds);
        app.update(Action::ToggleDelay);
        assert!(app.holds_applied());
        assert_eq!(app.horizon(), 61);
        assert!(!app.dirty());
    }

    fn screen(app: &mut App, w: u16, h: u16) -> String {
        buffer_to_text(&render_frame(app, w, h))
    }

    #[test]
    fn holds_applied_screens() {
        for config in ["pick-and-place-hold.toml", "holds-beat-delay.toml"] {
            let mut app = app_on(config);
            app.update(Action::Resize(140, 44));
            // Both configs' holds beat (or are the only fix): shown first.
            assert_eq!(app.shown_plan(), PlanKind::Holds, "{config}");
            app.update(Action::ToggleDelay);
            assert!(app.holds_applied(), "{config}");
            app.update(Action::JumpStart);
            for _ in 0..12 {
                app.update(Action::StepForward);
            }
            let name = config.trim_end_matches(".toml");
            insta::assert_snapshot!(format!("{name}_holds_scene"), screen(&mut app, 140, 44));
            app.update(Action::ToggleMapView);
            // Without colour the paths are glyphs, which the text snapshot shows.
            app.set_colors(workcell::tui::ColorMode::Mono);
            app.prepare();
            insta::assert_snapshot!(format!("{name}_holds_map"), screen(&mut app, 140, 44));
        }
    }
}

/// The hint bar is built from the key map with each key's availability now: a key it offers
/// acts, and one that would not act (or only refuse) is not offered.
mod hints {
    use super::*;
    use workcell::edit::FieldId;
    use workcell::tui::keymap::{
        Binding, EDIT_BINDINGS, HELP_BINDINGS, LOG_BINDINGS, PANE_BINDINGS, QUESTION_BINDINGS,
        TYPING_BINDINGS,
    };
    use workcell::tui::state::{MainView, PaneId, PlanKind};
    use workcell::tui::view::bars::{Offer, hints};

    /// The config, opened from a fresh copy (a key offered may save it).
    fn config(name: &str) -> App {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static COPIES: AtomicUsize = AtomicUsize::new(0);
        let from = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let n = COPIES.fetch_add(1, Ordering::Relaxed);
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "hints-{}-{n}-{}",
            std::process::id(),
            from.file_name().unwrap().to_string_lossy()
        ));
        std::fs::copy(&from, &path).unwrap();
        App::with_editor(Editor::open(&path).unwrap())
    }

    fn keys_of(app: &App) -> Vec<(String, String)> {
        hints(app).into_iter().map(|o| (o.keys, o.what)).collect()
    }

    fn has(app: &App, keys: &str) -> bool {
        hints(app).iter().any(|o| o.keys == keys)
    }

    /// The binding an offer came from, in the tables of the app's context.
    fn binding(app: &App, offer: &Offer) -> Binding {
        let tables: [&[Binding]; 7] = [
            PANE_BINDINGS,
            BINDINGS,
            EDIT_BINDINGS,
            TYPING_BINDINGS,
            QUESTION_BINDINGS,
            HELP_BINDINGS,
            LOG_BINDINGS,
        ];
        tables
            .iter()
            .flat_map(|t| t.iter())
            .find(|b| {
                b.keys == offer.binding
                    && b.hint.is_some_and(|h| h.keys == offer.keys)
                    && action_for(app.key_context(), b.example).is_some()
            })
            .or_else(|| {
                tables
                    .iter()
                    .flat_map(|t| t.iter())
                    .find(|b| b.keys == offer.binding)
            })
            .copied()
            .unwrap_or_else(|| panic!("no binding {:?}", offer.binding))
    }

    /// Every key the bar offers in the state `make` builds changes the state, and says no
    /// refusal.
    fn every_offer_acts(name: &str, make: &dyn Fn() -> App) {
        let app = make();
        let offers = hints(&app);
        assert!(!offers.is_empty(), "{name}: no hints at all");
        for offer in offers.iter().filter(|o| !o.binding.is_empty()) {
            let b = binding(&app, offer);
            let action = action_for(app.key_context(), b.example)
                .unwrap_or_else(|| panic!("{name}: {} maps to nothing", offer.keys));
            let mut fresh = make();
            let before = fingerprint(&fresh);
            fresh.update(action);
            assert_ne!(
                fingerprint(&fresh),
                before,
                "{name}: '{} {}' is offered but does nothing",
                offer.keys,
                offer.what
            );
            let said = fresh.message().unwrap_or_default();
            for refusal in [
                "nothing to apply",
                "no delay to apply",
                "no holds to",
                "read-only",
                "select a move",
                "Tab picks a pane",
                "still planning",
                "refused",
                "cannot edit",
            ] {
                assert!(
                    !said.starts_with(refusal) && !said.contains("is no programme"),
                    "{name}: '{} {}' is offered but refuses: {said}",
                    offer.keys,
                    offer.what
                );
            }
        }
    }

    #[test]
    fn every_key_the_bar_offers_acts_in_every_state() {
        type Make = Box<dyn Fn() -> App>;
        let states: Vec<(&str, Make)> = vec![
            ("default", Box::new(default_app)),
            (
                "delay applied",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::ToggleDelay);
                    a
                }),
            ),
            (
                "no delay of robot 1 works",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::NextDelayedRobot);
                    a
                }),
            ),
            (
                "holds beat the delay",
                Box::new(|| config("configs/holds-beat-delay.toml")),
            ),
            (
                "holds inserted",
                Box::new(|| {
                    let mut a = config("configs/pick-and-place-hold.toml");
                    a.update(Action::HoldsToWaits);
                    a
                }),
            ),
            ("three arms", Box::new(|| config("configs/three-arms.toml"))),
            (
                "three arms, holds shown",
                Box::new(|| {
                    let mut a = config("configs/three-arms.toml");
                    a.update(Action::SwitchPlan);
                    a
                }),
            ),
            (
                "map",
                Box::new(|| {
                    let mut a = config("configs/three-arms.toml");
                    a.update(Action::ToggleMapView);
                    a
                }),
            ),
            (
                "pane focused",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::Resize(120, 40));
                    a.update(Action::FocusNext);
                    a.update(Action::FocusNext);
                    a
                }),
            ),
            (
                "form on a number",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::EnterEdit);
                    a.update(Action::AdjustMargin(10.0));
                    a.update(workcell::tui::Action::SelectField(2));
                    a
                }),
            ),
            (
                "form on a name",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::EnterEdit);
                    a.update(workcell::tui::Action::SelectField(0));
                    a
                }),
            ),
            (
                "form on a move",
                Box::new(|| {
                    let mut a = config("configs/holds-beat-delay.toml");
                    a.update(Action::EnterEdit);
                    let fields = a.editor().as_ref().unwrap().fields();
                    a.update(workcell::tui::Action::SelectField(
                        fields
                            .iter()
                            .position(|f| f.id == FieldId::MoveSamples(0, 1))
                            .unwrap(),
                    ));
                    a
                }),
            ),
            (
                "typing",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::EnterEdit);
                    a.update(workcell::tui::Action::SelectField(2));
                    a.update(Action::StartTyping);
                    a
                }),
            ),
            (
                "typing, edited",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::EnterEdit);
                    a.update(workcell::tui::Action::SelectField(2));
                    a.update(Action::StartTyping);
                    a.update(Action::TypeChar('7'));
                    a
                }),
            ),
            (
                "quit question",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::AdjustMargin(10.0));
                    a.update(Action::Quit);
                    a
                }),
            ),
            (
                "help",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::ToggleHelp);
                    a
                }),
            ),
            (
                "log",
                Box::new(|| {
                    let mut a = default_app();
                    a.update(Action::AdjustMargin(10.0));
                    a.update(Action::AdjustMargin(10.0));
                    a.update(Action::ToggleLog);
                    a
                }),
            ),
        ];
        for (name, make) in &states {
            every_offer_acts(name, make.as_ref());
        }
    }

    #[test]
    fn where_no_start_delay_works_t_is_not_offered_but_n_is() {
        let mut app = default_app();
        assert!(keys_of(&app).contains(&("t".into(), "apply delay".into())));
        app.update(Action::NextDelayedRobot);
        assert_eq!(
            app.found().unwrap().delay,
            None,
            "no delay of robot 1 works"
        );
        assert!(!has(&app, "t"), "{:?}", keys_of(&app));
        assert!(
            keys_of(&app).contains(&("n".into(), "delay robot 2".into())),
            "{:?}",
            keys_of(&app)
        );
        // And t, pressed anyway, applies nothing.
        app.update(Action::ToggleDelay);
        assert!(!app.delay_applied());
    }

    #[test]
    fn after_i_a_collision_free_cell_offers_no_t_and_says_no_t_applies() {
        for config_name in [
            "configs/pick-and-place-hold.toml",
            "configs/three-arm-pick-and-place.toml",
        ] {
            let mut app = config(config_name);
            app.update(Action::HoldsToWaits);
            assert!(
                app.analysis().unwrap().as_programmed.collision_free,
                "{config_name}"
            );
            assert_eq!(app.t_offer(), None, "{config_name}");
            assert!(!has(&app, "t"), "{config_name}: {:?}", keys_of(&app));
            for (w, h) in [(80, 24), (120, 40), (200, 60)] {
                let s = buffer_to_text(&render_frame(&mut app, w, h));
                assert!(!s.contains("t applies"), "{config_name} {w}×{h}:\n{s}");
            }
            let lines = pane_lines(&mut app, 200, 60);
            assert!(
                lines.contains("answer: no delay needed, collision-free as programmed"),
                "{lines}"
            );
            app.update(Action::ToggleDelay);
            assert!(!app.delay_applied());
            assert_eq!(
                app.message(),
                Some("nothing to apply: the plan as programmed is collision-free already")
            );
        }
    }

    #[test]
    fn the_offers_follow_the_state() {
        let mut app = config("configs/holds-beat-delay.toml");
        let k = keys_of(&app);
        assert!(k.contains(&("t".into(), "apply holds".into())), "{k:?}");
        assert!(k.contains(&("H".into(), "start delay".into())), "{k:?}");
        assert!(k.contains(&("I".into(), "holds as waits".into())), "{k:?}");
        app.update(Action::SwitchPlan);
        let k = keys_of(&app);
        assert!(k.contains(&("t".into(), "apply delay".into())), "{k:?}");
        assert!(k.contains(&("H".into(), "holds".into())), "{k:?}");
        assert!(!has(&app, "I"), "I writes the holds shown only: {k:?}");
        app.update(Action::ToggleDelay);
        assert!(keys_of(&app).contains(&("t".into(), "remove delay".into())));
        // Three robots: no chart (it sweeps the distance of two bases).
        let mut three = config("configs/three-arms.toml");
        assert!(!has(&three, "c"), "{:?}", keys_of(&three));
        // Their holds (at the starts of cubic motions) shown: t applies them, but I cannot
        // write waits into cubics, so it is not offered.
        three.update(Action::SwitchPlan);
        assert_eq!(three.shown_plan(), PlanKind::Holds);
        assert!(
            has(&three, "t") && !has(&three, "I"),
            "{:?}",
            keys_of(&three)
        );
        three.update(Action::HoldsToWaits);
        assert!(
            three.message().unwrap_or("").contains("no programme"),
            "{:?}",
            three.message()
        );
        assert!(has(&default_app(), "c"));
        // In the map, M and m back; Esc only with a pane focused.
        let mut map = config("configs/three-arms.toml");
        map.update(Action::ToggleMapView);
        assert_eq!(map.main_view(), MainView::Map);
        let k = keys_of(&map);
        assert!(k.contains(&("M".into(), "next pair".into())), "{k:?}");
        assert!(k.contains(&("m".into(), "back".into())), "{k:?}");
        assert!(!has(&map, "Esc"), "m says it: {k:?}");
        // With a pane focused over the map, Esc closes the map first (then the focus).
        map.update(Action::Resize(120, 40));
        map.update(Action::FocusNext);
        assert!(keys_of(&map).contains(&("Esc".into(), "back".into())));
        map.update(Action::Cancel);
        assert_eq!(map.main_view(), MainView::Scene);
        assert!(map.focus().is_some());
        assert!(keys_of(&map).contains(&("Esc".into(), "release".into())));
        // A focused pane: scrolling keys; PgDn pages the pane instead of stepping in time.
        let mut focused = config("configs/four-arm-cell.toml");
        focused.update(Action::Resize(80, 24));
        focused.update(Action::FocusNext);
        assert_eq!(focused.focus(), Some(PaneId::Search));
        let k = keys_of(&focused);
        for want in [("↓↑", "scroll"), ("PgDn PgUp", "page"), ("Esc", "release")] {
            assert!(k.contains(&(want.0.into(), want.1.into())), "{k:?}");
        }
        assert!(
            !k.iter()
                .any(|(keys, what)| keys == "PgDn" && what == "+10%")
        );
        // Collisions: only where the plan in use has one.
        let mut clear = default_app();
        assert!(has(&clear, "} {"));
        clear.update(Action::ToggleDelay);
        assert!(!has(&clear, "} {"), "delay 2 is collision-free");
        // The edit form: stepping only where a field steps.
        let mut form = default_app();
        form.update(Action::EnterEdit);
        form.update(Action::SelectField(0)); // the name: text
        assert!(
            !has(&form, "←→") && !has(&form, "H L"),
            "{:?}",
            keys_of(&form)
        );
        form.update(Action::SelectField(2)); // the margin
        assert!(has(&form, "←→") && has(&form, "H L"));
        assert!(!has(&form, "a w x"), "no move selected");
        assert_eq!(form.scenario().robots.len(), 2);
        assert!(keys_of(&form).contains(&("A".into(), "add robot".into())));
    }
}

/// The status line gives a fresh result its room: the mode texts shorten, then give way.
mod status_line {
    use super::*;

    fn status(app: &mut App, w: u16, h: u16) -> String {
        buffer_to_text(&render_frame(app, w, h))
            .lines()
            .nth(usize::from(h) - 2)
            .unwrap()
            .to_string()
    }

    #[test]
    fn a_fresh_result_comes_before_the_mode_texts() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/holds-beat-delay.toml");
        let mut app = App::with_editor(Editor::open(&path).unwrap());
        app.update(Action::ToggleDelay);
        assert!(app.holds_applied());
        let message = app.message().unwrap().to_string();
        assert!(
            message.starts_with("holds applied, makespan 40 (a start delay: 49): right holds 8"),
            "{message}"
        );
        // Wide: everything, the message whole.
        let wide = status(&mut app, 400, 60);
        assert!(wide.contains(&message), "{wide}");
        assert!(
            wide.contains("paused") && wide.contains("view 3/4"),
            "{wide}"
        );
        // 120 columns: the play state and the view give way, the plan's text shortens, and the
        // message keeps the rest of the line.
        let s = status(&mut app, 120, 40);
        let parts: Vec<&str> = s.trim().split(" │ ").collect();
        assert_eq!(parts[0], "t = 0 of 40", "{s}");
        assert_eq!(parts[1], "clear", "{s}");
        assert!(
            message.starts_with(parts[2].trim_end_matches('…')),
            "the message third: {s}"
        );
        assert!(parts[2].len() > 70, "the message has the room: {s}");
        assert_eq!(parts.get(3), Some(&"HOLDS 40"), "{s}");
        assert_eq!(parts.len(), 4, "no play state, no view: {s}");
        // Once stale, the message gives way to them again.
        app.update(Action::StepForward);
        let s = status(&mut app, 120, 40);
        assert!(s.contains("⏸") && s.contains("3/4"), "{s}");
        assert!(!s.contains("holds applied,"), "{s}");
    }
}

/// The side column grows with the terminal; the robots fill the 3-D view; at 80×24 a focused
/// pane grows, and PgDn scrolls it.
mod space {
    use super::*;
    use ratatui::layout::Rect;
    use workcell::tui::layout::screen::{screen_layout, side_panes};
    use workcell::tui::state::PaneId;

    #[test]
    fn the_side_column_is_two_fifths_of_the_terminal_with_a_floor() {
        for (w, h, side) in [
            (80, 24, 46),
            (100, 34, 46),
            (120, 40, 48),
            (160, 50, 64),
            (200, 60, 80),
            (300, 80, 110),
        ] {
            let l = screen_layout(Rect::new(0, 0, w, h)).unwrap();
            assert_eq!(l.side.width, side, "{w}×{h}");
            assert_eq!(l.view.width + l.side.width, w, "{w}×{h}");
        }
        // At 200×60 the distance rows of the default scenario fit on one row each.
        let mut app = default_app();
        app.update(Action::Resize(200, 60));
        app.update(Action::JumpWorst);
        let l = screen_layout(app.area()).unwrap();
        let panes = side_panes(&app, l.side, l.compact);
        let distances = panes.iter().find(|p| p.id == PaneId::Distances).unwrap();
        let mut pair_rows = 0;
        for (i, line) in distances.lines.iter().enumerate() {
            let text = workcell::tui::text_fit::line_text(line);
            if text.contains(" − ") && text.contains(" = ") && !text.contains("dist") {
                pair_rows += 1;
                let rows = distances.rows.iter().filter(|r| r.source == i).count();
                assert_eq!(rows, 1, "{text:?} wraps");
            }
        }
        assert_eq!(pair_rows, 4, "two capsule-sphere robots: four pairs");
    }

    #[test]
    fn the_default_zoom_fits_the_robots_over_their_motion_not_the_floor_grid() {
        use workcell::draw::projection::Viewport;
        use workcell::draw::scene::{CellBounds, WorldSolids, fitted_camera, fitted_camera_to};
        use workcell::kernel::geometry::Volume;
        let app = default_app();
        let planned = app.planned().unwrap();
        let bounds = planned.bounds;
        // The robots' box, computed here from every volume and every link solid at every
        // sample (T = 50).
        let tracks = planned.analysis.tracks();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut grow = |p: [f64; 3], r: f64| {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i] - r);
                hi[i] = hi[i].max(p[i] + r);
            }
        };
        for r in 0..tracks.robots() {
            for s in 0..=tracks.duration(r) {
                for v in tracks.volumes_at(r, s) {
                    match v {
                        Volume::Capsule(c) => {
                            grow(c.axis.start.coords.into(), c.radius);
                            grow(c.axis.end.coords.into(), c.radius);
                        }
                        Volume::Sphere(sp) => grow(sp.centre.coords.into(), sp.radius),
                    }
                }
            }
        }
        for k in 0..=50 {
            for solid in WorldSolids::at(app.scenario(), &[0, 0], k).solids {
                for v in solid.vertices {
                    grow(v.coords.into(), 0.0);
                }
            }
        }
        for i in 0..3 {
            assert!(
                (bounds.min[i] - lo[i]).abs() < 1e-9,
                "min {i}: {bounds:?} {lo:?}"
            );
            assert!(
                (bounds.max[i] - hi[i]).abs() < 1e-9,
                "max {i}: {bounds:?} {hi:?}"
            );
        }
        // The floor grid's footprint (snapped out to 500 mm) is larger, and the view zooms in
        // past it: the robots, not the grid, fill the view.
        let snap = |v: f64, up: bool| {
            if up {
                (v / 500.0).ceil() * 500.0
            } else {
                (v / 500.0).floor() * 500.0
            }
        };
        let mut grid = bounds;
        for i in 0..2 {
            grid.min[i] = snap(bounds.min[i], false);
            grid.max[i] = snap(bounds.max[i], true);
        }
        let grid: CellBounds = grid;
        let vp = Viewport::from_cells(72, 30, 2, 4);
        let robots = fitted_camera_to(app.camera(), &vp, &bounds, &planned.fit_points).zoom;
        let floor = fitted_camera(app.camera(), &vp, &grid).zoom;
        assert!(robots > floor * 1.2, "robots {robots} vs grid {floor}");
    }

    #[test]
    fn long_volume_names_put_a_pairs_numbers_under_it_rather_than_wrap() {
        // The Pandas' volumes have long names: at 120 columns a pair and its numbers do not fit
        // one row of the distance table, so the numbers go on the next, whole.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/panda-pair.toml");
        let mut app = App::new(Scenario::load(&path).unwrap());
        app.update(Action::Resize(120, 40));
        app.update(workcell::tui::Action::Seek(25));
        let l = screen_layout(app.area()).unwrap();
        let panes = side_panes(&app, l.side, l.compact);
        let distances = panes.iter().find(|p| p.id == PaneId::Distances).unwrap();
        let texts: Vec<String> = distances
            .lines
            .iter()
            .map(workcell::tui::text_fit::line_text)
            .collect();
        let mut sums = 0;
        for (i, text) in texts.iter().enumerate() {
            if text.contains(" ↔ ") || text.contains(" − ") {
                let rows = distances.rows.iter().filter(|r| r.source == i).count();
                assert_eq!(rows, 1, "{text:?} wraps");
            }
            if text.contains(" − ") && !text.contains("dist") {
                sums += 1;
                // The row above names the pair: two volumes, no robot numbers.
                let above = &texts[i - 1];
                assert!(above.contains(" ↔ "), "{above:?}");
                assert_ne!(above.trim(), "left Panda ↔ right Panda");
                assert!(!above.contains(':'), "{above:?}");
            }
        }
        assert!(sums > 10, "{texts:?}");
        assert!(
            texts.iter().any(|t| t.trim() == "left Panda ↔ right Panda"),
            "{texts:?}"
        );
    }

    /// The first and last columns and rows of the 3-D view's inside that hold a robot's colour.
    fn robot_extent(app: &mut App, w: u16, h: u16) -> (u16, u16, u16, u16) {
        use workcell::tui::palette::robot_color;
        let buf = render_frame(app, w, h);
        let view = screen_layout(Rect::new(0, 0, w, h)).unwrap().view;
        let colours: Vec<_> = (0..app.scenario().robots.len()).map(robot_color).collect();
        let (mut x0, mut x1, mut y0, mut y1) = (u16::MAX, 0, u16::MAX, 0);
        for y in view.y + 1..view.bottom() - 1 {
            for x in view.x + 1..view.right() - 1 {
                let cell = buf.cell((x, y)).unwrap();
                if colours.contains(&cell.fg) && cell.symbol() != " " {
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                }
            }
        }
        (x0, x1, y0, y1)
    }

    #[test]
    fn over_their_motion_the_robots_span_the_view_and_are_centred_in_it() {
        for config in [
            "",
            "configs/holds-beat-delay.toml",
            "configs/three-arms.toml",
            "configs/four-arm-cell.toml",
            "configs/panda-pair.toml",
        ] {
            for (w, h) in [(120, 40), (200, 60)] {
                let mut app = if config.is_empty() {
                    default_app()
                } else {
                    App::with_editor(
                        Editor::open(
                            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(config),
                        )
                        .unwrap(),
                    )
                };
                app.update(Action::Resize(w, h));
                let mut u = (u16::MAX, 0, u16::MAX, 0);
                for k in 0..=app.horizon() {
                    app.update(workcell::tui::Action::Seek(k));
                    let (x0, x1, y0, y1) = robot_extent(&mut app, w, h);
                    u = (u.0.min(x0), u.1.max(x1), u.2.min(y0), u.3.max(y1));
                }
                let view = screen_layout(Rect::new(0, 0, w, h)).unwrap().view;
                let (inner_w, inner_h) = (f64::from(view.width - 2), f64::from(view.height - 2));
                let across = f64::from(u.1 - u.0 + 1) / inner_w;
                let down = f64::from(u.3 - u.2 + 1) / inner_h;
                assert!(
                    across > 0.85 || down > 0.85,
                    "{config} {w}×{h}: the robots span {across:.2} × {down:.2} of the view"
                );
                // Centred: as much room on either side, to a few cells.
                let (left, right) = (u.0 - view.x - 1, view.right() - 2 - u.1);
                let (top, bottom) = (u.2 - view.y - 1, view.bottom() - 2 - u.3);
                assert!(
                    left.abs_diff(right) <= 4,
                    "{config} {w}×{h}: {left} | {right}"
                );
                assert!(
                    top.abs_diff(bottom) <= 4,
                    "{config} {w}×{h}: {top} / {bottom}"
                );
            }
        }
    }

    #[test]
    fn at_80x24_a_focused_pane_grows_and_pgdn_scrolls_it() {
        // Four arms: the search pane (the schedule, the single-robot searches) is long.
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/four-arm-cell.toml");
        let mut app = App::with_editor(Editor::open(&path).unwrap());
        app.update(Action::Resize(80, 24));
        let l = screen_layout(app.area()).unwrap();
        assert!(l.compact);
        let height = |app: &App, id: PaneId| {
            side_panes(app, l.side, true)
                .into_iter()
                .find(|p| p.id == id)
                .map(|p| p.area.height)
                .unwrap()
        };
        let before = height(&app, PaneId::Search);
        keys(&mut app, &[press(KeyCode::Tab)]);
        assert_eq!(app.focus(), Some(PaneId::Search));
        let grown = height(&app, PaneId::Search);
        assert!(grown > before, "{before} → {grown}");
        assert!(
            height(&app, PaneId::Summary) >= 3,
            "the summary keeps a row"
        );
        // PgDn scrolls the focused pane a page, and leaves time alone.
        let sample = app.sample();
        keys(&mut app, &[press(KeyCode::PageDown)]);
        assert_eq!(app.sample(), sample);
        let page = usize::from(grown - 2) - 1;
        assert_eq!(
            app.pane_scroll()[PaneId::Search.index()],
            page.max(1)
                .min(workcell::tui::layout::screen::pane_max_scroll(
                    &app,
                    PaneId::Search
                ))
        );
        assert!(app.pane_scroll()[PaneId::Search.index()] > 0);
        keys(&mut app, &[press(KeyCode::PageUp)]);
        assert_eq!(app.pane_scroll()[PaneId::Search.index()], 0);
        // Released, PgDn steps a tenth of the run again.
        keys(&mut app, &[press(KeyCode::Esc), press(KeyCode::PageDown)]);
        assert_eq!(app.focus(), None);
        assert_eq!(app.sample(), sample + 5);
    }

    fn keys(app: &mut App, codes: &[KeyEvent]) {
        for key in codes {
            if let Some(a) = action_for(app.key_context(), *key) {
                app.update(a);
            }
        }
    }
}
