#!/usr/bin/env bash
# `recoat replay` and `recoat report` keep their command-line contract (docs/cli.md):
#  - the demo log replays with every layer at window_dem fidelity, its one bad message rejected
#    as not_finite, and --json carries layers[job_id, layer, porosity, fidelity, deadline_met],
#    accepted, rejected (a count per reason) and wall_s;
#  - the same database again resumes after its last layer: nothing is predicted twice;
#  - a truncated log replays every whole event before the cut, says where it stopped, exit 2;
#  - a file of garbage and a missing file are refused with exit 2;
#  - a log that cannot be written does not stop the predictions (degraded, reported);
#  - `recoat report` prints the job's table and writes its chart, and the log keeps each layer's
#    window runs, pooled from like layers by default.
# Usage: replay_cli_test.sh RECOAT DEMO_LOG
set -euo pipefail
recoat=$1
demo=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
count() { grep -o "$1" <<<"$2" | wc -l; }

# A deadline of 30 s: the fidelity is checked here, not the speed (tools/bench/bridge_speed.sh),
# and a busy test machine must not push a layer down to the fitted tier.
out=$("$recoat" replay "$demo" --db "$work/demo.db" --deadline 30 --json)
for key in layers job_id layer porosity fidelity deadline_met accepted rejected wall_s; do
  grep -q "\"$key\"" <<<"$out" || fail "missing key $key"
done
layers=$(grep -c '"job_id": "demo-0001"' <<<"$out")
[ "$layers" -ge 50 ] || fail "only $layers layers predicted"
[ "$(count '"fidelity": "window_dem"' "$out")" = "$layers" ] || fail "not every layer at window_dem fidelity"
[ "$(count '"deadline_met": true' "$out")" = "$layers" ] || fail "a deadline was missed"
grep -q '"not_finite": 1' <<<"$out" || fail "the demo job's NaN speed was not rejected as not_finite"
grep -q '"rejected_total": 1' <<<"$out" || fail "expected exactly one rejection"

again=$("$recoat" replay "$demo" --db "$work/demo.db" --json 2>"$work/again.err")
grep -q "resuming after it" "$work/again.err" || fail "the second replay did not say it resumes"
grep -q '"layers": \[\]' <<<"$again" || fail "the second replay predicted layers again"
grep -q '"duplicate_layer": 2' <<<"$again" || fail "the last layer's PASS_START and PASS_END again are not duplicates"

report=$("$recoat" report "$work/demo.db" --chart "$work/chart.svg")
grep -q "job demo-0001 .*: $layers layers" <<<"$report" || fail "report: $report"
grep -q "<svg" "$work/chart.svg" || fail "report wrote no chart"
# The log keeps how many window runs made each answer (schema version 3). With layer pooling
# (the default) a layer of the same commands as the ones before averages their runs with its
# own: the demo job's long stretches of like layers reach the 8 the calibration has maps for.
report_json=$("$recoat" report "$work/demo.db" --json)
python3 - "$out" "$report_json" <<'PY' || fail "report: window_runs not as replayed"
import json, sys
replayed, report = json.loads(sys.argv[1]), json.loads(sys.argv[2])
runs = [l["window_runs"] for l in replayed["layers"]]
pooled = [l["window_runs_from_earlier_layers"] for l in replayed["layers"]]
logged = [l["window_runs"] for l in report["layers"]]
assert logged == runs, (logged, runs)
assert max(runs) == 8 and min(runs) == 1, runs
assert all(r - p == 1 for r, p in zip(runs, pooled)), (runs, pooled)  # one run of its own each
PY

size=$(stat -c %s "$demo")
head -c $((size - 37)) "$demo" >"$work/truncated.lcmlog"
set +e
cut=$("$recoat" replay "$work/truncated.lcmlog" --db "$work/cut.db" --deadline 0.001 --json 2>"$work/cut.err"); rc=$?
set -e
[ $rc = 2 ] || fail "truncated log: exit $rc, expected 2"
grep -q "damaged or truncated after event" "$work/cut.err" || fail "truncated log: $(cat "$work/cut.err")"
[ "$(grep -c '"job_id"' <<<"$cut")" -ge $((layers - 1)) ] || fail "truncated log: the layers before the cut were not replayed"

head -c 5000 /dev/urandom >"$work/garbage.lcmlog"
set +e
"$recoat" replay "$work/garbage.lcmlog" --db "$work/garbage.db" --json >/dev/null 2>"$work/garbage.err"; rc=$?
"$recoat" replay "$work/missing.lcmlog" >/dev/null 2>"$work/missing.err"; rc_missing=$?
set -e
[ $rc = 2 ] || fail "garbage log: exit $rc, expected 2"
grep -q "garbage.lcmlog" "$work/garbage.err" || fail "garbage log: $(cat "$work/garbage.err")"
[ $rc_missing = 2 ] || fail "missing log: exit $rc_missing, expected 2"
grep -q "no such file" "$work/missing.err" || fail "missing log: $(cat "$work/missing.err")"

# /proc takes no new files: the log cannot be opened, the predictions go on.
nolog=$("$recoat" replay "$demo" --db /proc/recoat_no_such_dir/x.db --deadline 0.001 --no-layer-pooling --json 2>"$work/nolog.err")
grep -q "log not writable" "$work/nolog.err" || fail "unwritable log not reported: $(cat "$work/nolog.err")"
[ "$(grep -c '"job_id"' <<<"$nolog")" = "$layers" ] || fail "unwritable log stopped the predictions"
echo "replay: $layers layers at window_dem, resume, truncated, garbage, missing and unwritable logs as documented"
