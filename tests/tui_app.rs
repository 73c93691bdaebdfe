//! The terminal app driven through its key map and `App::update`, and its screens as snapshots.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use workcell::edit::Editor;
use workcell::projection::{Camera, ViewPreset};
use workcell::scenario::Scenario;
use workcell::scenario::builtin::default_scenario;
use workcell::tui::keymap::{BINDINGS, EDIT_BINDINGS, KeyContext, action_for};
use workcell::tui::text_render::{buffer_to_text, render_buffer};
use workcell::tui::{Action, App, PlayState, SearchKind};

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

/// The parts of the state a key can change, for before/after comparisons.
fn fingerprint(app: &App) -> String {
    format!(
        "{:?} {:?} {:?} {:?}",
        (
            app.sample,
            app.delay_applied,
            app.found,
            app.play,
            app.speed_index,
            app.looping
        ),
        (
            app.camera,
            app.hidden_lines,
            app.show_volumes,
            app.show_help,
            &app.message,
            app.should_quit
        ),
        (
            app.scenario.margin_mm,
            app.scenario.delayed_robot,
            &app.mode,
            app.selected,
            app.dirty(),
            app.scenario.robots.len()
        ),
        (app.editor.as_ref().map(Editor::text), app.main_view),
    ) + &format!(
        " {:?}",
        (
            app.focus,
            app.pane_scroll,
            app.ghost,
            app.show_log,
            app.map_pair,
            app.selected_robot,
            app.suspend_requested,
            (app.help_scroll, &app.help_query, app.help_typing)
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
        app.sample = 20;
        app.camera.orbit(33.0, 7.0);
        app.camera.zoom_by(1.7);
        if edit {
            app.update(Action::EnterEdit);
            app.selected = 10;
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
    assert_eq!(app.sample, 0, "cannot step before 0");
    app.update(Action::JumpEnd);
    assert_eq!(app.sample, 50);
    app.update(Action::StepForward);
    assert_eq!(app.sample, 50, "cannot step past the end");
    app.update(Action::TogglePlay);
    assert_eq!(app.play, PlayState::Playing);
    app.update(Action::Tick);
    assert_eq!(app.sample, 0, "looping wraps around");
    app.update(Action::ToggleLoop);
    app.update(Action::JumpEnd);
    app.update(Action::Tick);
    assert_eq!(
        (app.sample, app.play),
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
    assert!(app.delay_applied);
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
        app.sample, 50,
        "the cursor is clamped to the shorter horizon"
    );
}

#[test]
fn rerunning_the_heuristic_finds_its_own_answer_and_counts_checks() {
    let mut app = default_app();
    app.update(Action::RunSearch(SearchKind::Heuristic));
    let found = app.found.unwrap();
    assert_eq!(
        (found.kind, found.delay, found.checks),
        (SearchKind::Heuristic, Some(3), 5)
    );
    app.update(Action::RunSearch(SearchKind::Blind));
    let found = app.found.unwrap();
    assert_eq!(
        (found.kind, found.delay, found.checks),
        (SearchKind::Blind, Some(2), 2)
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
        workcell::text::no_delay_reason(&app.scenario, why, 0, plan.max_delay())
            .contains("end pose lies on")
    );
    app.update(Action::ToggleDelay);
    assert!(!app.delay_applied, "nothing to apply");
}

#[test]
fn margin_keys_replan_and_never_go_negative() {
    let mut app = default_app();
    app.update(Action::AdjustMargin(-10.0));
    assert_eq!(app.scenario.margin_mm, 90.0);
    let smaller = app.analysis().unwrap().exact.delay;
    for _ in 0..20 {
        app.update(Action::AdjustMargin(-10.0));
    }
    assert_eq!(app.scenario.margin_mm, 0.0);
    assert!(smaller <= Some(2));
}

#[test]
fn help_closes_on_any_key_without_acting() {
    let mut app = default_app();
    app.update(Action::ToggleHelp);
    assert!(app.show_help);
    app.update(Action::Quit);
    assert!(!app.show_help);
    assert!(
        !app.should_quit,
        "the key that closes help does not also quit"
    );
    app.update(Action::Quit);
    assert!(app.should_quit);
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
            let _ = render_buffer(&app, w, h);
        }
    }
}

mod snapshots {
    use super::*;
    use workcell::cli::render::{RenderOptions, app_for};
    use workcell::tui::MarkerKind;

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
            show: workcell::tui::app::MainView::Scene,
            ansi: false,
            color: workcell::tui::ColorMode::TrueColor,
        }
    }

    fn text(app: &App, w: u16, h: u16) -> String {
        buffer_to_text(&render_buffer(app, w, h))
    }

    #[test]
    fn default_scenario_at_sample_0() {
        insta::assert_snapshot!(text(&default_app(), 120, 40));
    }

    #[test]
    fn arms_collide_at_sample_36_forearms_highlighted_in_red() {
        let app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 36,
                ..options()
            },
        );
        // Buffer's Debug output carries the colours, so the warning colour is checked too.
        insta::assert_debug_snapshot!(render_buffer(&app, 100, 32));
    }

    #[test]
    fn delay_2_applied_at_sample_36_is_clear() {
        let app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 36,
                delay: Some(2),
                ..options()
            },
        );
        insta::assert_snapshot!(text(&app, 120, 40));
    }

    #[test]
    fn camera_presets() {
        for view in ViewPreset::ALL {
            let app = app_for(
                default_scenario().unwrap(),
                &RenderOptions {
                    sample: 25,
                    view: Some(view),
                    ..options()
                },
            );
            insta::assert_snapshot!(
                format!("camera_preset_{}_at_sample_25", view.name()),
                text(&app, 120, 40)
            );
        }
    }

    #[test]
    fn hidden_line_mode_against_plain_wireframe() {
        let hidden = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 25,
                ..options()
            },
        );
        let plain = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                sample: 25,
                wireframe: true,
                ..options()
            },
        );
        let (hidden, plain) = (text(&hidden, 120, 40), text(&plain, 120, 40));
        assert_ne!(hidden, plain);
        insta::assert_snapshot!("hidden_line_mode_at_sample_25", hidden);
        insta::assert_snapshot!("plain_wireframe_at_sample_25", plain);
    }

    #[test]
    fn help_overlay_lists_every_key() {
        let app = app_for(
            default_scenario().unwrap(),
            &RenderOptions {
                help_overlay: true,
                ..options()
            },
        );
        let screen = text(&app, 140, 45);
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
        let screen = text(&default_app(), 40, 10);
        assert!(screen.contains("terminal too small"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn no_delay_works_when_robot_1_waits_in_simulation_1() {
        let mut scenario = default_scenario().unwrap();
        scenario.delayed_robot = workcell::scenario::DelayedRobot::Fixed(0);
        let app = App::new(scenario);
        let screen = text(&app, 140, 45);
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
            app.camera.azimuth_deg,
            Camera::preset(ViewPreset::Phi30).azimuth_deg + 20.0
        );
        insta::assert_snapshot!(text(&app, 120, 40));
    }

    #[test]
    fn sweep_chart_of_simulation_1_with_the_plus_45_reading() {
        let app = app_for(
            paper("sim1-theta2-plus45.toml"),
            &RenderOptions {
                show: workcell::tui::app::MainView::Sweep,
                ..options()
            },
        );
        let screen = text(&app, 120, 40);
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
        app.update(Action::ToggleDelay);
        assert_eq!(
            app.delays().as_slice(),
            &[5, 0, 11],
            "the best order 2 > 1 > 3"
        );
        app.sample = 40;
        let screen = text(&app, 140, 45);
        assert!(
            screen.contains("schedule 2>1>3: delays 5/0/11 · makespan 61 (applied)"),
            "{screen}"
        );
        assert!(screen.contains("(delays 5/0/11)"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn collision_map_of_the_plus_45_reading_with_delay_11_and_its_colours() {
        let app = app_for(
            paper("sim1-theta2-plus45.toml"),
            &RenderOptions {
                show: workcell::tui::app::MainView::Map,
                delay: Some(11),
                sample: 30,
                ..options()
            },
        );
        let buf = render_buffer(&app, 100, 32);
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
        let screen = text(&default_app(), 140, 45);
        assert!(
            screen.contains("heuristic answered 3 but the minimum is 2"),
            "{screen}"
        );
        assert!(screen.contains("≠ exact!"));
        insta::assert_snapshot!(screen);
    }

    #[test]
    fn table_1_with_bases_1700_apart_shows_the_heuristic_trace() {
        let app = App::new(paper("table1-bases-1700.toml"));
        let screen = text(&app, 140, 45);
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
    workcell::scenario::parse_scenario(std::path::Path::new("spinner.toml"), &text).unwrap()
}

/// Regression: the rerun keys used to search again without the substeps, so `e` replaced the
/// plan's substep-aware answer with a delay the plan had rejected, and `t` applied it.
#[test]
fn rerun_keys_keep_the_substep_aware_answer_and_t_never_applies_a_rejected_delay() {
    let plain = App::new(spinner(0));
    assert_eq!(plain.found.unwrap().delay, Some(0), "clear at every sample");
    let mut app = App::new(spinner(3));
    assert_eq!(app.found.unwrap().delay, None, "collides between samples");
    for kind in [SearchKind::Exact, SearchKind::Blind, SearchKind::Heuristic] {
        app.update(Action::RunSearch(kind));
        assert_eq!(app.found.unwrap().delay, None, "{kind:?}");
        app.update(Action::ToggleDelay);
        assert!(!app.delay_applied, "{kind:?}: nothing free to apply");
        assert_eq!(app.delays().as_slice(), &[0, 0]);
    }
}
