#!/usr/bin/env bash
# The terminal app in the terminals people have: 80×24, NO_COLOR=1, TERM=screen, and Ctrl-Z
# in a shell with job control. Usage: tests/tmux_terminals.sh PATH_TO_WORKCELL_BINARY
# Exits 0 and says "skipped" where tmux is missing.
set -u
export LC_ALL=C.UTF-8
bin=${1:?usage: tmux_terminals.sh PATH_TO_WORKCELL}
if ! command -v tmux >/dev/null 2>&1; then
  echo "tmux_terminals: skipped (tmux not installed)"
  exit 0
fi
here=$(cd "$(dirname "$0")/.." && pwd)
session="workcell-terminals-$$"
socket="workcell-terminals-$$"
t() { tmux -L "$socket" "$@"; }
# A server left exiting by the last kill-session can refuse the next client ("server
# exited unexpectedly"): try again a few times before giving up.
start_session() { local i; for i in 1 2 3 4 5; do t new-session "$@" && return 0; sleep 0.3; done; return 1; }
cleanup() { t kill-server >/dev/null 2>&1 || true; }
trap cleanup EXIT
screen() { t capture-pane -p -t "$session"; }
fail() { echo "tmux_terminals: FAIL ($case): $1"; echo "--- screen ---"; screen 2>/dev/null | head -70; exit 1; }
# Waits up to 30 s for the screen to contain a text (a loaded machine is slow).
wait_for() {
  for _ in $(seq 1 300); do
    if screen | grep -qF -- "$1"; then return 0; fi
    sleep 0.1
  done
  fail "screen never showed '$1'"
}
# Waits up to 15 s for a text to leave the screen.
wait_gone() {
  for _ in $(seq 1 150); do
    if ! screen | grep -qF -- "$1"; then return 0; fi
    sleep 0.1
  done
  fail "screen still shows '$1'"
}
keys() { t send-keys -t "$session" "$@"; sleep 0.15; }
start() {
  t kill-session -t "$session" >/dev/null 2>&1 || true
  start_session -d -s "$session" -x "$1" -y "$2" "$3; echo \"exit status \$?\"; sleep 30" \
    || fail "cannot start tmux"
}
# No line of the screen is wider than the terminal, and the hint bar ends in "? help".
check_fits() {
  local width=$1
  local line
  while IFS= read -r line; do
    [ "${#line}" -le "$width" ] || fail "a line is wider than $width columns: $line"
  done < <(screen)
  screen | tail -1 | grep -q '? help *$' || fail "the hint bar does not end in '? help'"
}

# --- 80×24: the compact layout says what matters, every pane is a Tab away. ---
case="80x24"
start 80 24 "$bin"
wait_for "summary at t = 0"
wait_for "answer: delay robot 2 by 2"
wait_for "worst: -49 mm at t = 36"
wait_for "robot 2 θ:"
check_fits 80
keys '}'
wait_for "t = 34 of 50"
wait_for "now: COLLISION"
keys PageDown
wait_for "t = 39 of 50"
keys W
wait_for "t = 36 of 50"
keys t
wait_for "answer: delay robot 2 by 2 · applied"
keys Tab
wait_for "search: delaying robot 2 · 1/4 Tab"
keys Tab
wait_for "joint angles, degrees · 2/4 Tab"
keys Tab
wait_for "distances at t = 36"
keys Escape
sleep 0.3
wait_for "distances released"
keys '?'
wait_for "any key closes this help"
wait_for "more ↓"
keys PageDown
wait_for "above"
keys '/' g h o s t Enter
wait_for "ghost: as-programmed poses"
keys Escape
sleep 0.3
keys Escape
sleep 0.3
wait_gone "any key closes this help"
keys ':'
wait_for "messages, newest last"
wait_for "delay 2 applied: the avoiding motion (Fig. 4.2)"
keys Escape
sleep 0.3
wait_gone "messages, newest last"
keys E
wait_for "while editing: the result"
keys Escape
sleep 0.3
wait_gone "while editing"
keys Escape
sleep 0.3
wait_for "nothing to close; q quits"
screen | grep -qF "exit status" && fail "Esc quit the app"
keys q
wait_for "exit status 0"

# --- NO_COLOR=1: no colour is sent; the map and the collisions are glyphs and words. ---
case="NO_COLOR"
start 80 24 "env NO_COLOR=1 COLORTERM=truecolor $bin"
wait_for "summary at t = 0"
keys W
wait_for "now: COLLISION"
keys m
wait_for "collision map"
wait_for "╳"
wait_for "◆"
colours=$(t capture-pane -e -p -t "$session" | grep -cE $'\e\\[[0-9;]*(3[0-7]|9[0-7]|4[0-7]|10[0-7]|38;|48;)[0-9;]*m')
[ "$colours" -eq 0 ] || fail "colour escapes sent with NO_COLOR ($colours lines)"
check_fits 80
keys q
wait_for "exit status 0"

# --- TERM=screen: 16 colours, never 24-bit or 256-colour escapes. ---
case="TERM=screen"
start 120 40 "env -u COLORTERM TERM=screen $bin $here/configs/paper/sim1-theta2-plus45.toml"
wait_for "summary at t = 0"
keys m
wait_for "collision map"
wait_for "clearance 0"
# crossterm writes the 16 colours as 38;5;0 to 38;5;15: any index must be one of those.
escapes=$(t capture-pane -e -p -t "$session")
printf '%s' "$escapes" | grep -qE '(38|48);2;' && fail "24-bit escapes on TERM=screen"
big=$(printf '%s' "$escapes" | grep -oE '(38|48);5;[0-9]+' | awk -F';' '$3 > 15' | head -1)
[ -z "$big" ] || fail "a 256-colour index on TERM=screen: $big"
printf '%s' "$escapes" | grep -qE '(38;5;[0-9]+|3[0-7]|9[0-7])m' || fail "no colour at all on TERM=screen"
check_fits 120
keys q
wait_for "exit status 0"

# --- Ctrl-Z in a shell with job control: the shell comes back, fg brings the app back. ---
case="Ctrl-Z"
t kill-session -t "$session" >/dev/null 2>&1 || true
start_session -d -s "$session" -x 100 -y 30 "env PS1='shell$ ' bash --norc --noprofile -i" \
  || fail "cannot start tmux"
wait_for "shell\$"
keys "$bin" Enter
wait_for "summary at t = 0"
keys C-z
wait_for "Stopped"
wait_gone "summary at t = 0"
keys "fg" Enter
wait_for "summary at t = 0"
keys '.'
wait_for "t = 1 of 50"
keys q
sleep 0.5
keys "echo \"exit status \$?\"" Enter
wait_for "exit status 0"
echo "tmux_terminals: ok"
