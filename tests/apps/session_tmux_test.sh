#!/bin/bash
# The terminal dashboard of `nanoteleop session` in a detached 80×24 tmux pane (docs/live.md "Dashboard"): keys move
# the hand down, the gap and the tip force on the screen respond, the E-stop shows and zeroes the felt force, q quits
# and leaves a complete run directory that `nanoteleop replay` accepts, and the terminal is given back.
# Usage: session_tmux_test.sh NANOTELEOP
set -euo pipefail
cli=$1
if ! command -v tmux >/dev/null; then
  echo "SKIP: tmux is not installed"
  exit 77
fi
work=$(mktemp -d)
socket="nanoteleop-session-test-$$"
cleanup() {
  tmux -L "$socket" kill-server 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  echo "--- pane:"
  tmux -L "$socket" capture-pane -p -t test 2>/dev/null || true
  exit 1
}
screen() { tmux -L "$socket" capture-pane -p -t test; }
# Polls the pane until it matches the extended regex $1 (at most $2 s).
wait_for() {
  local deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    if screen | grep -Eq "$1"; then return 0; fi
    sleep 0.1
  done
  return 1
}
field() { screen | sed -nE "s/^$1 +(-?[0-9.]+) .*/\1/p" | head -1; }

tmux -L "$socket" new-session -d -s test -x 80 -y 24 \
  "$cli session --device sim --out $work/run; echo \"exit \$?\" > $work/exit; stty -a > $work/stty; sleep 30"
wait_for '^safety|safety +engaged' 10 || fail "the dashboard never showed the gate engaged (the safe start)"
wait_for 'contact +FREE|contact +ATTRACTIVE' 5 || fail "no contact state shown"
gap_before=$(field gap)
tip_before=$(field 'tip force')
[[ -n $gap_before && -n $tip_before ]] || fail "no gap or tip force on the dashboard"
# 7 mm down (7 nm at the tip with alpha_p = 1e-6, from about 5 nm above the sample): f six times, PgDn eight
# times, 0.5 mm each.
tmux -L "$socket" send-keys -t test f f f f f f NPage NPage NPage NPage NPage NPage NPage NPage
wait_for 'contact +(CONTACT|JUMPED)' 10 || fail "the tip never reached the sample after the keys"
sleep 0.5
gap_after=$(field gap)
tip_after=$(field 'tip force')
awk -v a="$gap_before" -v b="$gap_after" 'BEGIN { exit !(b < a - 3.0) }' ||
  fail "the gap did not close: $gap_before nm -> $gap_after nm"
awk -v a="$tip_before" -v b="$tip_after" 'BEGIN { d = b - a; if (d < 0) d = -d; exit !(d > 0.01) }' ||
  fail "the tip force did not respond: $tip_before nN -> $tip_after nN"
tmux -L "$socket" send-keys -t test e
wait_for 'EMERGENCY STOP' 5 || fail "the E-stop was not shown"
wait_for 'felt force +0\.0000 N' 5 || fail "the felt force is not zero under the E-stop"
tmux -L "$socket" send-keys -t test x
wait_for 'safety +engaged' 10 || fail "the clear did not bring the force back"
# The clutch (indexing): open, the hand goes up 1 mm without the tip and nothing is felt; closed again.
tmux -L "$socket" send-keys -t test i
wait_for 'CLUTCH OPEN' 5 || fail "the open clutch was not shown"
wait_for 'felt force +0\.0000 N' 5 || fail "the felt force is not zero with the clutch open"
tmux -L "$socket" send-keys -t test r r
sleep 0.3
tmux -L "$socket" send-keys -t test i
for _ in $(seq 50); do screen | grep -q 'CLUTCH OPEN' || break; sleep 0.1; done
screen | grep -q 'CLUTCH OPEN' && fail "the clutch did not close"
tmux -L "$socket" send-keys -t test q
for _ in $(seq 100); do [[ -f $work/exit ]] && break; sleep 0.1; done
[[ -f $work/exit ]] || fail "q did not end the session"
[[ $(cat "$work/exit") == "exit 0" ]] || fail "the session exited with: $(cat "$work/exit")"
grep -q ' icanon ' "$work/stty" && grep -q ' echo ' "$work/stty" || fail "the terminal was not restored: $(cat "$work/stty")"
for file in log.csv operator_input.csv events.csv summary.json scenario.resolved.yaml; do
  [[ -s $work/run/$file ]] || fail "the run directory has no $file"
done
grep -q ',emergency_stop,' "$work/run/events.csv" || fail "events.csv has no emergency_stop"
grep -q ',quit,' "$work/run/events.csv" || fail "events.csv has no quit"
[[ $(grep -c ',clutch_toggle,' "$work/run/events.csv") == 2 ]] || fail "events.csv has not the two clutch presses"
replay=$("$cli" replay "$work/run") || fail "replay: $replay"
[[ $replay == "replay matches: "* ]] || fail "replay: $replay"
echo "ok: gap $gap_before -> $gap_after nm, tip force $tip_before -> $tip_after nN; $replay"
