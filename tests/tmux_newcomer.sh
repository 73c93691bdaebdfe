#!/usr/bin/env bash
# What a newcomer meets first (issue 24), at the keyboard in tmux: typing replaces a value,
# ^U and ^W edit it, a cubic becomes a programme, the hint bar offers only keys that act, the
# best answer comes first, results keep the status line, the side column grows, a focused pane
# grows and PgDn pages it. Usage: tests/tmux_newcomer.sh PATH_TO_WORKCELL_BINARY
# Exits 0 and says "skipped" where tmux is missing.
set -u
export LC_ALL=C.UTF-8
bin=${1:?usage: tmux_newcomer.sh PATH_TO_WORKCELL}
if ! command -v tmux >/dev/null 2>&1; then
  echo "tmux_newcomer: skipped (tmux not installed)"
  exit 0
fi
here=$(cd "$(dirname "$0")/.." && pwd)
session="workcell-newcomer-$$"
socket="workcell-newcomer-$$"
dir=$(mktemp -d)
t() { tmux -L "$socket" "$@"; }
# A server left exiting by the last kill-session can refuse the next client ("server
# exited unexpectedly"): try again a few times before giving up.
start_session() { local i; for i in 1 2 3 4 5; do t new-session "$@" && return 0; sleep 0.3; done; return 1; }
cleanup() { t kill-server >/dev/null 2>&1 || true; rm -rf "$dir"; }
trap cleanup EXIT
screen() { t capture-pane -p -t "$session"; }
fail() { echo "tmux_newcomer: FAIL ($case): $1"; echo "--- screen ---"; screen 2>/dev/null | head -70; exit 1; }
# Waits up to 30 s for the screen to contain a text (a loaded machine is slow).
wait_for() {
  for _ in $(seq 1 300); do
    if screen | grep -qF -- "$1"; then return 0; fi
    sleep 0.1
  done
  fail "screen never showed '$1'"
}
# Waits up to 30 s for the screen to match an extended regular expression.
wait_re() {
  for _ in $(seq 1 300); do
    if screen | grep -qE -- "$1"; then return 0; fi
    sleep 0.1
  done
  fail "screen never matched /$1/"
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
hints() { screen | tail -1; }
status() { screen | tail -2 | head -1; }

# --- Typing replaces the value; ^U clears, ^W deletes a word; Home and End work. ---
case="typing"
cp "$here/configs/paper/table1.toml" "$dir/cell.toml"
start 120 40 "$bin $dir/cell.toml"
wait_for "paper table 1"
keys E
wait_for "edit: $dir/cell.toml"
keys j j
keys Enter
wait_for "new value:"
wait_for "typing replaces it"
keys 1 5 0 Enter
wait_re "margin mm +150 "
# The margin 150, Enter, 80: 80 mm, not 15080.
keys Enter 8 0 Enter
wait_re "margin mm +80 "
screen | grep -qF "15080" && fail "typing appended to the old value"
# End keeps the value and types after it: 80, then 5, is 805.
keys Enter End 5 Enter
wait_re "margin mm +805 "
# Home, Right, Delete: 805 loses its 0.
keys Enter Home Right Delete Enter
wait_re "margin mm +85 "
# ^U clears what is before the cursor: the whole value, the cursor at its end.
keys Enter End C-u 9 0 Enter
wait_re "margin mm +90 "
# A robot's name: ^W takes its last word.
keys j j j j
wait_re "R1 name +robot 1"
keys Enter End C-w A Enter
wait_re "R1 name +robot A"
keys Escape

# --- Save as: the path is selected; End, ^W drops the file name, one new name, Enter. ---
case="save as"
keys S
wait_for "path to save to"
keys End C-w
wait_for " $dir/"
t send-keys -t "$session" -l "renamed.toml"
keys Enter
wait_for "saved $dir/renamed.toml"
grep -q '^margin_mm = 90.0' "$dir/renamed.toml" || fail "the renamed file lacks the margin"
grep -q 'name = "robot A"' "$dir/renamed.toml" || fail "the renamed file lacks the name"

# --- A cubic becomes a programme (→ twice) and back (→), in the form. ---
case="programme"
keys E
for _ in $(seq 1 6); do keys j; done
wait_re "R1 motion +cubic"
keys Right
wait_re "R1 motion +polynomial"
keys Right
wait_re "R1 motion +programme"
wait_for "R1 move 1 samp"
wait_for "motion polynomial → programme"
# A wait before its move (w on the move's row), then back to a cubic: refused, with why.
for _ in $(seq 1 7); do keys j; done
keys w
wait_for "a wait of 5 samples added as move 1"
wait_for "lasts 55 samples"
for _ in $(seq 1 7); do keys k; done
wait_re "R1 motion +programme"
keys Right
wait_for "stays a programme"
wait_for "(one of them a wait)"
keys u
keys Right
wait_re "R1 motion +cubic"
# Round to the cubic it was: the file's text as saved, nothing unsaved.
wait_gone "● unsaved"
keys Escape
keys q
wait_for "exit status 0"

# --- Honest hints: no "t apply delay" where no delay works; n says what helps. ---
case="hints"
start 120 40 "$bin"
wait_for "answer: delay robot 2 by 2 · t applies"
hints | grep -qF "t apply delay" || fail "t is offered where a delay works"
keys n
wait_for "no delay of robot 1 works"
hints | grep -qF "t apply" && fail "t is offered where no delay works"
hints | grep -qF "n delay robot 2" || fail "n is not offered"
keys t
wait_for "no delay to apply"
keys q
wait_for "unsaved changes"
keys d
wait_for "exit status 0"

# --- The best answer first: the holds beat the start delay; t applies them; the result keeps
# the status line; after I the cell is collision-free and t is offered nowhere. ---
case="holds first"
cp "$here/configs/holds-beat-delay.toml" "$dir/holds.toml"
start 120 40 "$bin $dir/holds.toml"
wait_for "answer: holds at via points, makespan 40 (a"
wait_for "right holds 8 samples at via point 0 (its"
wait_for "or: delay right by 29 (makespan 49) · H shows"
hints | grep -qF "t apply holds" || fail "t does not offer the holds"
keys t
wait_for "holds applied, makespan 40 (a start delay: 49): right holds 8"
status | grep -qF "paused" && fail "the play state kept its room before the result"
keys H
wait_for "showing the start delay (applied)"
keys H t
keys I
wait_for "inserted as waits"
wait_for "answer: no delay needed, collision-free as"
hints | grep -qF " t " && fail "t is offered on a collision-free cell"
screen | grep -qF "t applies" && fail "a pane says t applies on a collision-free cell"
keys q
wait_for "unsaved changes"
keys d
wait_for "exit status 0"

# --- Space: at 200×60 the side column is two fifths wide and the distance rows fit; robots
# and volumes by name. ---
case="200x60"
start 200 60 "$bin"
wait_for "summary at t = 0"
keys W
wait_re "robot 1 ↔ robot 2 +dist − +thr = +clear"
wait_re "L3-4 ↔ L3-4 +320.3 − 369.7 = +-49.4 COLLISION"
# The view and the side column meet after 120 of 200 columns: the side is 80 wide.
top=$(screen | head -1)
view=${top%%┐┌*}
[ "${#view}" -eq 119 ] || fail "the view is ${#view} + 1 columns wide, not 120"
screen | grep -qF "1:L3-4" && fail "a volume label still numbers its robot"
keys q
wait_for "exit status 0"

# --- 80×24: a focused pane grows, PgDn pages it, Esc gives PgDn back to time. ---
case="80x24"
start 80 24 "$bin $here/configs/four-arm-cell.toml"
wait_for "summary at t = 0"
keys Tab
wait_for "1/4 Tab"
hints | grep -qF "PgDn PgUp page" || fail "PgDn is not offered for the pane"
keys PageDown
wait_for "above"
wait_for "t = 0 of"
keys Escape
wait_for "search released"
keys PageDown
wait_for "t = 5 of 50"
keys q
wait_for "exit status 0"
echo "tmux_newcomer: ok"
