//! Runs `tests/tmux_newcomer.sh` against the built binary: what a newcomer meets first (issue
//! 24), as a person at the keyboard meets it (it skips itself where tmux is missing).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn a_newcomer_types_values_makes_a_programme_and_reads_honest_hints_in_tmux() {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tmux_newcomer.sh");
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
        stdout.contains("tmux_newcomer: ok") || stdout.contains("skipped"),
        "{stdout}"
    );
}
