#!/usr/bin/env bash
# Smoke test of the terminal app as a person uses it: start it in tmux, press keys, read the
# screen, resize, quit. Usage: tests/tmux_smoke.sh PATH_TO_WORKCELL_BINARY
# Exits 0 and says "skipped" where tmux is missing.
set -u
bin=${1:?usage: tmux_smoke.sh PATH_TO_WORKCELL}
if ! command -v tmux >/dev/null 2>&1; then
  echo "tmux_smoke: skipped (tmux not installed)"
  exit 0
fi
session="workcell-smoke-$$"
socket="workcell-smoke-$$"
t() { tmux -L "$socket" "$@"; }
# A server left exiting by the last kill-session can refuse the next client ("server
# exited unexpectedly"): try again a few times before giving up.
start_session() { local i; for i in 1 2 3 4 5; do t new-session "$@" && return 0; sleep 0.3; done; return 1; }
cleanup() { t kill-server >/dev/null 2>&1 || true; }
trap cleanup EXIT
fail() { echo "tmux_smoke: FAIL: $1"; echo "--- screen ---"; t capture-pane -p -t "$session" 2>/dev/null | head -60; exit 1; }
screen() { t capture-pane -p -t "$session"; }
# Waits up to 30 s for the screen to contain a text (a loaded machine is slow).
wait_for() {
  for _ in $(seq 1 300); do
    if screen | grep -qF -- "$1"; then return 0; fi
    sleep 0.1
  done
  fail "screen never showed '$1'"
}

start_session -d -s "$session" -x 160 -y 50 "$bin; echo \"exit status \$?\"; sleep 5" || fail "cannot start tmux"
wait_for "paper simulation 1 (literal reading)"
wait_for "t = 0 of 50"
wait_for "COLLIDES"

# Step forward five samples and back one.
for _ in 1 2 3 4 5; do t send-keys -t "$session" '.'; done
t send-keys -t "$session" ','
wait_for "t = 4 of 50"

# Apply the found delay: Fig. 4.2.
t send-keys -t "$session" 't'
wait_for "delay applied (Fig. 4.2)"
wait_for "of 52 (T 50 + d 2)"

# Rerun the heuristic search.
t send-keys -t "$session" 'r'
wait_for "heuristic search: delay 3 in 5 checks"

# Help overlay, then any key closes it.
t send-keys -t "$session" '?'
wait_for "any key closes this help"
t send-keys -t "$session" 'x'
for _ in $(seq 1 50); do screen | grep -qF "any key closes this help" || break; sleep 0.1; done
screen | grep -qF "any key closes this help" && fail "help did not close"

# Play for a moment: the sample advances.
t send-keys -t "$session" ' '
wait_for "playing"
sleep 0.6
t send-keys -t "$session" ' '
wait_for "paused"

# The collision map and the sweep chart, and back.
t send-keys -t "$session" 'm'
wait_for "collision map: robot 1 samples"
t send-keys -t "$session" 'c'
wait_for "delay against base distance (Fig. 4.3)"
wait_for "collision-free without delay from 1600 mm"
t send-keys -t "$session" 'c'
wait_for "as programmed"

# Too small, then big again.
t resize-window -t "$session" -x 50 -y 12
wait_for "terminal too small"
t resize-window -t "$session" -x 140 -y 45
wait_for "joint angles"

# Margin up: the status line says so, the margin pane shows it.
t send-keys -t "$session" '+'
wait_for "margin 110 mm"

t send-keys -t "$session" 'q'
wait_for "unsaved changes"
t send-keys -t "$session" 'd'
wait_for "exit status 0"
t kill-session -t "$session" 2>/dev/null || true

# An edit-and-save session on a copy of a scenario file.
dir=$(mktemp -d)
trap 'cleanup; rm -rf "$dir"' EXIT
here=$(cd "$(dirname "$0")/.." && pwd)
cp "$here/configs/paper/table1.toml" "$dir/cell.toml"
start_session -d -s "$session" -x 160 -y 50 "$bin $dir/cell.toml; echo \"exit status \$?\"; sleep 5" || fail "cannot start tmux"
wait_for "paper table 1"
t send-keys -t "$session" 'E'
wait_for "edit: $dir/cell.toml"
t send-keys -t "$session" 'j' 'j'
t send-keys -t "$session" 'l'
wait_for "● unsaved"
t send-keys -t "$session" 'Enter'
wait_for "new value:"
t send-keys -t "$session" 'BSpace' 'BSpace' 'BSpace' 'BSpace' 'BSpace' 'x' 'Enter'
wait_for "'x' is not a number"
t send-keys -t "$session" 'Escape'
t send-keys -t "$session" 's'
wait_for "saved $dir/cell.toml"
grep -q '^margin_mm = 110.0' "$dir/cell.toml" || fail "the saved file does not hold the new margin"
grep -q '^# The paper' "$dir/cell.toml" || fail "the saved file lost its header comment"
t send-keys -t "$session" 'Escape' 'q'
wait_for "exit status 0"
t kill-session -t "$session" 2>/dev/null || true

# Killed by a signal, the app restores the terminal (cooked mode, echo, signals) and exits with
# 128 + the signal's number. The wrapper records the app's own pid, so exactly that process is
# signalled, and prints the terminal's modes once the app is gone.
cat >"$dir/after.sh" <<'SH'
sh -c 'echo $$ > "$0"; exec "$@"' "$@"
echo "exit status $?"
printf 'modes:'
for f in $(stty -a); do
  case "$f" in icanon|-icanon|echo|-echo|isig|-isig) printf ' %s' "$f" ;; esac
done
echo " end"
sleep 30
SH
for signal in TERM HUP INT QUIT; do
  rm -f "$dir/app.pid"
  start_session -d -s "$session" -x 160 -y 50 "sh $dir/after.sh $dir/app.pid $bin $dir/cell.toml" || fail "cannot start tmux"
  wait_for "paper table 1"
  [ -s "$dir/app.pid" ] || fail "no pid recorded"
  # Raw mode while it runs, so the check after the kill means something.
  tty=$(t display-message -p -t "$session" '#{pane_tty}')
  stty -a -F "$tty" | grep -q -- '-icanon' || fail "the app is not in raw mode"
  kill "-$signal" "$(cat "$dir/app.pid")" || fail "cannot signal the app"
  case $signal in TERM) n=15 ;; HUP) n=1 ;; INT) n=2 ;; QUIT) n=3 ;; esac
  wait_for "exit status $((128 + n))"
  wait_for " end"
  modes=$(screen | grep -F 'modes:')
  case "$modes" in
    *"modes: isig icanon echo end"*) ;;
    *) fail "after SIG$signal the terminal is not restored: $modes" ;;
  esac
  t kill-session -t "$session" 2>/dev/null || true
done
echo "tmux_smoke: ok"
