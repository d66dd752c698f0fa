#!/usr/bin/env bash
# `recoat predict` keeps its command-line contract (docs/cli.md): --json prints the keys outside
# checks read (porosity, porosity_sd, fidelity, compute_s, deadline_met); a NaN speed and an
# unparsable --mix exit with status 2 and say which option was wrong; a deadline too short for
# the window DEM gives the fitted tier with deadline_met true; the window DEM answers the same
# commands with the same porosity twice (determinism through the whole command); bad --window
# settings exit 2 naming the key; --window-runs averages that many runs.
# Usage: predict_cli_test.sh RECOAT
set -euo pipefail
recoat=$1

# --deadline 30 where the window DEM is expected: on a loaded machine the default 1 s can send
# the answer down the ladder (the deadline's own behaviour is checked with --deadline 0.0001).
out=$("$recoat" predict --speed 160 --mix 3:7 --thickness 0.28 --deadline 30 --json)
for key in porosity porosity_sd fidelity compute_s deadline_met; do
  grep -q "\"$key\"" <<<"$out" || { echo "missing key $key in: $out"; exit 1; }
done
grep -q '"fidelity": "window_dem"' <<<"$out" || { echo "expected the window DEM: $out"; exit 1; }
p1=$(grep '"porosity":' <<<"$out")
p2=$("$recoat" predict --speed 160 --mix 3:7 --thickness 0.28 --deadline 30 --json | grep '"porosity":')
[ "$p1" = "$p2" ] || { echo "not deterministic: $p1 vs $p2"; exit 1; }

# --window-runs: the shipped calibration has maps for K-run means, so with time enough K runs
# are averaged and the answer says so; K outside 1 .. 8 exits 2.
two=$("$recoat" predict --speed 160 --window-runs 2 --deadline 30 --json)
grep -q '"window_runs": 2' <<<"$two" || { echo "expected 2 window runs: $two"; exit 1; }
grep -q '"window_runs": 1' <<<"$out" || { echo "expected 1 window run by default: $out"; exit 1; }
set +e
"$recoat" predict --window-runs 9 >/dev/null 2>&1; rc=$?
set -e
[ $rc -eq 2 ] || { echo "--window-runs 9: exit $rc, expected 2"; exit 1; }

short=$("$recoat" predict --speed 160 --deadline 0.0001 --json)
grep -q '"fidelity": "fitted"' <<<"$short" || { echo "expected the fitted tier: $short"; exit 1; }
grep -q '"deadline_met": true' <<<"$short" || { echo "deadline not met: $short"; exit 1; }

set +e
err=$("$recoat" predict --speed nan 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "NaN speed: exit $rc, expected 2"; exit 1; }
grep -q "speed_mm_s = nan is not finite" <<<"$err" || { echo "NaN speed: message was: $err"; exit 1; }
set +e
err=$("$recoat" predict --mix 3-7 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "bad mix: exit $rc, expected 2"; exit 1; }
grep -q -- "--mix 3-7" <<<"$err" || { echo "bad mix: message was: $err"; exit 1; }
# --window: a fractional capacity and an unknown key are refused with the key named (the list of
# known keys comes from the one field table, firmware_model/window_dem.hpp).
set +e
err=$("$recoat" predict --window capacity=2500.5 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "fractional capacity: exit $rc, expected 2"; exit 1; }
grep -q "capacity must be a whole number" <<<"$err" || { echo "fractional capacity: message was: $err"; exit 1; }
set +e
err=$("$recoat" predict --window widht_mm=1 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "unknown window key: exit $rc, expected 2"; exit 1; }
grep -q "unknown key 'widht_mm' (width_mm, feed_height_mm" <<<"$err" || { echo "unknown window key: message was: $err"; exit 1; }
# A setting the core refuses exits 2 naming it, even with the shipped calibration (made for
# other settings): the setting is the problem, not the missing calibration.
set +e
err=$("$recoat" predict --window silica_sphere_scale=0.3 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "silica_sphere_scale 0.3: exit $rc, expected 2"; exit 1; }
grep -q "silica_sphere_scale = 0.300000 is outside 0.5-1.5" <<<"$err" || { echo "silica_sphere_scale 0.3: message was: $err"; exit 1; }
# --layers: a job of like layers, pooled as the bridge pools them: layer 2 averages its own run
# and layer 1's (layer 0, on the rough floor, is not like them; the shipped calibration has the
# map for a 2-run mean), and nothing is pooled with --no-layer-pooling. Only the real-time model
# lays a job. A long deadline: on a loaded machine the default 1 s can send a layer down the
# ladder to the fitted tier (no window runs), which is the ladder's job, not what this checks.
job=$("$recoat" predict --layers 3 --deadline 30 --json)
python3 - "$job" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
runs = [(l["layer"], l["window_runs"], l["window_runs_from_earlier_layers"]) for l in d["layers"]]
assert runs == [(0, 1, 0), (1, 1, 0), (2, 2, 1)], runs  # layer 0 is on the floor: not like the others
assert d["porosity"] == d["layers"][-1]["porosity"], d
assert d["commands"]["substrate"] == "previous_layer", d["commands"]
PY
job=$("$recoat" predict --layers 3 --no-layer-pooling --deadline 30 --json)
grep -q '"window_runs_from_earlier_layers": 1' <<<"$job" && { echo "--no-layer-pooling pooled: $job"; exit 1; }
set +e
err=$("$recoat" predict --layers 2 --model full 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "--layers with --model full: exit $rc, expected 2"; exit 1; }
grep -q "only --model realtime lays a job" <<<"$err" || { echo "--layers --model full: message was: $err"; exit 1; }
echo "ok"
