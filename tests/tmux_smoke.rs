//! Runs `tests/tmux_smoke.sh` against the built binary (it skips itself where tmux is missing).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn the_app_starts_reacts_to_keys_resizes_and_quits_in_tmux() {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tmux_smoke.sh");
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
        stdout.contains("tmux_smoke: ok") || stdout.contains("skipped"),
        "{stdout}"
    );
}
