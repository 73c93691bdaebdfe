//! Runs `tests/tmux_terminals.sh` against the built binary: the app at 80×24, with
//! `NO_COLOR=1`, with `TERM=screen`, and suspended with Ctrl-Z (it skips itself where tmux is
//! missing).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn the_app_in_small_colourless_and_old_terminals_and_suspended() {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tmux_terminals.sh");
    let out = std::process::Command::new("bash")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_workcell"))
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("tmux_terminals: ok") || stdout.contains("skipped"),
        "{stdout}"
    );
}
