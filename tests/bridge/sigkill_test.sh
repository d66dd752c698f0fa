#!/usr/bin/env bash
# SIGKILL at random moments over 20 runs (issue 6, "Must show"): `recoat replay` of the demo
# job into one database, killed with SIGKILL after a random time each run. After every kill the
# database passes `PRAGMA integrity_check` and holds every layer the killed run had reported as
# committed (it prints a layer's line only after its transaction committed); every restart
# resumes the job after its last committed layer. A last run completes the job: each of its
# layers is in the log exactly once.
# Half the runs use a deadline too short for the window DEM, so the fitted tier answers in
# microseconds and the kills land among rapid commits; the others run the window DEM.
# Usage: sigkill_test.sh RECOAT_BINARY DEMO_LOG [SEED]
set -euo pipefail
recoat=$1
demo_log=$2
RANDOM=${3:-20261214}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
layers_total=$("$recoat" replay "$demo_log" --db "$work/count.db" --deadline 0.001 --json --quiet 2>/dev/null |
  sed -n 's/.*"predictions": *\([0-9]*\).*/\1/p')
[ "$layers_total" -gt 0 ] || { echo "FAIL: could not count the demo job's layers" >&2; exit 1; }

completed_jobs=0
db_index=1
db="$work/killed_$db_index.db"
# A log whose job is complete is checked whole and a new one started, so every run has work.
check_complete() {
  local stats
  stats=$(sqlite3 "$1" "select count(*), count(distinct layer), min(layer), max(layer) from predictions")
  [ "$stats" = "$layers_total|$layers_total|0|$((layers_total - 1))" ] ||
    { echo "FAIL: $1: predictions (count|distinct|min|max) = $stats, expected each of $layers_total layers once" >&2; exit 1; }
}
for run in $(seq 1 20); do
  deadline=2
  delay_ms=$((300 + RANDOM % 3000))   # window DEM: start-up (~0.2 s) to about ten layers
  if [ $((run % 2)) = 0 ]; then
    deadline=0.001
    delay_ms=$((150 + RANDOM % 600))  # fitted tier: the whole job takes about a second
  fi
  "$recoat" replay "$demo_log" --db "$db" --deadline $deadline >"$work/run.out" 2>"$work/run.err" &
  pid=$!
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  kill -KILL $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  check=$(sqlite3 "$db" "pragma integrity_check" 2>&1)
  [ "$check" = ok ] || { echo "FAIL run $run: integrity_check says: $check" >&2; exit 1; }
  committed=$(awk '/^job .* layer/ { sub(":", "", $4); print $4 }' "$work/run.out")
  for layer in $committed; do
    n=$(sqlite3 "$db" "select count(*) from predictions where layer = $layer")
    [ "$n" = 1 ] || { echo "FAIL run $run: layer $layer was reported committed but is not in the log" >&2; exit 1; }
  done
  last=$(sqlite3 "$db" "select coalesce(max(layer), -1) from predictions" 2>/dev/null || echo -1)
  echo "run $run: killed after ${delay_ms} ms (deadline $deadline s), $(echo $committed | wc -w) layers committed in the run, log $db_index up to layer $last"
  if [ "$last" = $((layers_total - 1)) ]; then
    check_complete "$db"
    completed_jobs=$((completed_jobs + 1))
    db_index=$((db_index + 1))
    db="$work/killed_$db_index.db"
  fi
done

# The last run completes the job.
"$recoat" replay "$demo_log" --db "$db" --quiet >"$work/final.out" 2>"$work/final.err" ||
  { echo "FAIL: the completing run failed:" >&2; cat "$work/final.err" >&2; exit 1; }
[ "$(sqlite3 "$db" "pragma integrity_check")" = ok ] || { echo "FAIL: integrity_check after the last run" >&2; exit 1; }
check_complete "$db"
resumes=0
for f in "$work"/killed_*.db; do resumes=$((resumes + $(sqlite3 "$f" "select count(*) from events where kind = 'resumed'"))); done
echo "sigkill: 20 kills, integrity ok each time, no committed layer lost; $((completed_jobs + 1)) logs completed, each layer once, after $resumes resumes in all"
