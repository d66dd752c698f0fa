#!/usr/bin/env bash
# The bridge across processes over udpm:// (issue 6, "Must show"), inside a private network
# namespace so that nothing reaches a real network (TOOLCHAIN.md, network hygiene):
#  1. live: `recoat bridge` listens; the real `lcm-logger` records everything on the bus;
#     `recoat demo-printer` publishes a 6-layer job at 10x pace. Every layer is predicted and
#     committed, the recording holds the bridge's predictions and status, and its printer
#     channels hold exactly what the demo printer sent (shadow mode across processes).
#  2. the real `lcm-logplayer` plays the recording to a second bridge: the same predictions.
#  3. `recoat replay` of the recording: the same predictions again (the model is deterministic).
# Usage: udpm_test.sh RECOAT_BINARY   (needs root or user namespaces for `unshare -n`)
set -euo pipefail
recoat=$(readlink -f "$1")
if [ "${RECOAT_IN_NETNS:-0}" != 1 ]; then
  exec unshare -n env RECOAT_IN_NETNS=1 "$0" "$recoat"
fi
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo

url="udpm://239.255.76.67:7667?ttl=0"
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.out "$work"/*.err; do echo "--- $f" >&2; tail -20 "$f" >&2; done; exit 1; }

# Waits until FILE has at least N lines matching PATTERN, at most SECONDS.
wait_lines() {
  local file=$1 pattern=$2 n=$3 seconds=$4
  for _ in $(seq $((seconds * 10))); do
    [ "$(grep -c "$pattern" "$file" 2>/dev/null || true)" -ge "$n" ] && return 0
    sleep 0.1
  done
  return 1
}
layers_in() { sqlite3 "$1" "select count(*) from predictions"; }
porosities_in() { sqlite3 "$1" "select layer, porosity from predictions order by layer"; }

layers=6
# 1. Live.
"$recoat" bridge --lcm "$url" --db "$work/live.db" --deadline 60 >"$work/bridge.out" 2>"$work/bridge.err" &
pids+=($!); bridge_pid=$!
lcm-logger --lcm-url="$url" -f -q "$work/job.lcmlog" >"$work/logger.out" 2>&1 &
pids+=($!); logger_pid=$!
wait_lines "$work/bridge.err" "listening" 1 20 || fail "the bridge did not start"
sleep 0.5
"$recoat" demo-printer --lcm "$url" --layers $layers --pace 10 --json >"$work/printer.out" 2>"$work/printer.err" \
  || fail "demo-printer failed"
wait_lines "$work/bridge.out" "^committed" $layers 60 || fail "the bridge committed fewer than $layers layers"
sleep 1.5  # a status message after the last prediction, for the recording
kill -INT "$bridge_pid"; wait "$bridge_pid" || fail "the bridge did not stop cleanly on SIGINT"
kill -INT "$logger_pid"; wait "$logger_pid" || true
[ "$(layers_in "$work/live.db")" = $layers ] || fail "live.db holds $(layers_in "$work/live.db") predictions, not $layers"
[ "$(sqlite3 "$work/live.db" "pragma integrity_check")" = ok ] || fail "live.db fails integrity_check"
[ "$(sqlite3 "$work/live.db" "select count(*) from events where reason = 'not_finite'")" = 1 ] \
  || fail "the demo job's one bad message was not rejected as not_finite"

# What the logger recorded, counted by `recoat replay` (it reads the log with lcm::LogFile).
"$recoat" replay "$work/job.lcmlog" --db "$work/replayed.db" --deadline 60 --json >"$work/replay.out" 2>"$work/replay.err" \
  || fail "recoat replay of the recording failed"
sent=$(sed -n 's/.*"events": *\([0-9]*\).*/\1/p' "$work/printer.out" | head -1)
recorded_printer=$(sed -n 's/.*"printer_channel_events": *\([0-9]*\).*/\1/p' "$work/replay.out")
[ -n "$sent" ] && [ "$sent" = "$recorded_printer" ] \
  || fail "printer channels carry $recorded_printer events, the demo printer sent $sent (shadow mode)"
grep -q "\"POROSITY_PREDICTION\": $layers" "$work/replay.out" || fail "the recording lacks $layers predictions"
# Nothing accepted is lost: every message but the one bad is in the live log's commands.
[ "$(sqlite3 "$work/live.db" "select count(*) from commands")" = $((sent - 1)) ] \
  || fail "live.db holds $(sqlite3 "$work/live.db" "select count(*) from commands") commands, expected $((sent - 1))"
grep -q '"RECOAT_BRIDGE_STATUS": [1-9]' "$work/replay.out" || fail "the recording has no bridge status"
[ "$(layers_in "$work/replayed.db")" = $layers ] || fail "recoat replay predicted $(layers_in "$work/replayed.db") layers"

# 2. lcm-logplayer to a second bridge. The messages' utimes are from the recording, so the
# bridge is told to accept stamps up to an hour old (recoat replay judges by the recorded
# receive time instead and needs no such option).
"$recoat" bridge --lcm "$url" --db "$work/played.db" --deadline 60 --stale-after 3600 >"$work/played.out" 2>"$work/played.err" &
pids+=($!); played_pid=$!
wait_lines "$work/played.err" "listening" 1 20 || fail "the second bridge did not start"
sleep 0.5
lcm-logplayer --lcm-url="$url" -s 4 -e '^(RECOATER_SPEED|RECOATER_VIBRATION|LAYER_COMMAND)$' "$work/job.lcmlog" \
  >"$work/player.out" 2>&1 || fail "lcm-logplayer failed"
wait_lines "$work/played.out" "^committed" $layers 60 || fail "the logplayer's bridge committed fewer than $layers layers"
kill -INT "$played_pid"; wait "$played_pid" || fail "the second bridge did not stop cleanly"

# 3. The same commands give the same predictions, whichever way they came. (Each bridge has a
# deadline of 60 s so that no layer is cut short by a busy machine: the window DEM then runs
# to its end and is deterministic.)
[ "$(porosities_in "$work/live.db")" = "$(porosities_in "$work/played.db")" ] \
  || fail "lcm-logplayer's predictions differ from the live ones"
[ "$(porosities_in "$work/live.db")" = "$(porosities_in "$work/replayed.db")" ] \
  || fail "recoat replay's predictions differ from the live ones"
echo "udpm: $layers layers live, via lcm-logplayer and via recoat replay, identical; printer channels: $sent events, all the demo printer's"
