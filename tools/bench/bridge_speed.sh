#!/usr/bin/env bash
# The bridge's speed (issue 6, "Speed"): the demo job replayed through the bridge as fast as
# possible, RUNS times into fresh logs, each run's speed-up over the recorded pace, the layers
# that reached the real-time fidelity (window_dem) and the message-handling times apart from
# prediction, as `recoat replay --json` measures them. Run it on a quiet machine: the replay's
# wall time is the model's, one layer after another.
# Usage: tools/bench/bridge_speed.sh [RUNS]   (after tools/build)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build="${RECOAT_BUILD_DIR:-$root/build}"
runs=${1:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.e+]*\).*/\1/p" "$2" | head -1; }
echo "run  layers  window_dem  recorded_s  wall_s  speedup  handling_p50_us  handling_p99_us  handling_max_us"
for run in $(seq 1 "$runs"); do
  "$build/tools/recoat" replay "$build/demo/demo_job.lcmlog" --db "$work/run$run.db" --json >"$work/run$run.json"
  f="$work/run$run.json"
  layers=$(grep -c '"job_id"' "$f")
  window=$(grep -c '"fidelity": "window_dem"' "$f")
  printf "%3d  %6d  %10d  %10.1f  %6.2f  %7.1f  %15.1f  %15.1f  %15.1f\n" "$run" "$layers" "$window" \
    "$(num recorded_s "$f")" "$(num wall_s "$f")" "$(num speedup "$f")" \
    "$(awk "BEGIN{print $(num message_handling_p50_s "$f") * 1e6}")" \
    "$(awk "BEGIN{print $(num message_handling_p99_s "$f") * 1e6}")" \
    "$(awk "BEGIN{print $(num message_handling_max_s "$f") * 1e6}")"
done
# The flood (tests/bridge/flood_test.cpp): 10,000 messages/s for 10 s over memq://, with the
# handling p99 over all 100,000 messages.
if [ -x "$build/tests/tests_bridge" ]; then
  "$build/tests/tests_bridge" "[flood]" -s 2>/dev/null | grep '^flood:' || echo "flood: the test failed"
fi
