#!/usr/bin/env bash
# `recoat calibrate --points` keeps its contract (docs/cli.md): it fits again on the full-engine
# points a calibration file keeps, with no engine run, writes a calibration this build's
# predictor loads, and its --json has the error keys outside checks read (grid and held-out rms,
# one run and the seed mean, per point the mapped runs); --doe with --points, and a file that is
# not a calibration, exit 2 naming the problem.
# Usage: calibrate_cli_test.sh RECOAT SHIPPED_CALIBRATION
set -euo pipefail
recoat=$1
shipped=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# One rolling candidate and four window seeds (so the map for 2-run means is fitted): 17 points
# x 4 runs, seconds.
"$recoat" calibrate --points "$shipped" --rolling 0.1 --window-seeds 4 --out "$dir/cal" --json > "$dir/out.json"
python3 - "$dir/out.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["window_seeds"] == 4, j["window_seeds"]
for key in ("grid_rms_error_pp", "validation_rms_error_pp"):
    for answer in ("window_single_run", "window_seed_mean", "fitted"):
        v = j[key][answer]
        assert isinstance(v, float) and 0 <= v < 100, (key, answer, v)
    # One run scatters about its seeds' mean: its rms error cannot be below the mean's.
    assert j[key]["window_single_run"] >= j[key]["window_seed_mean"] - 1e-9, j[key]
    # The noise-corrected error is the seed mean's with the sampling noise taken out in
    # quadrature: recomputed here from the keys beside it.
    n = j[key]
    for noise in ("engine_standard_error", "window_standard_error"):
        assert isinstance(n[noise], float) and n[noise] > 0, (key, noise, n[noise])
    expect = max(0.0, n["window_seed_mean"]**2 - n["engine_standard_error"]**2 - n["window_standard_error"]**2) ** 0.5
    assert abs(n["window_noise_corrected"] - expect) < 1e-9, (key, n)
    # Both standard errors, recomputed from the points they summarise (the engine's sd and seeds,
    # the window's mapped runs): rms over the points of sd / sqrt(count), in pp.
    import statistics
    rows = j["points"] if key == "grid_rms_error_pp" else j["validation"]
    se_e = (sum((100 * p["porosity_sd"]) ** 2 / p["seeds"] for p in rows) / len(rows)) ** 0.5
    se_w = (sum((100 * statistics.stdev(p["window_mapped_runs"])) ** 2 / len(p["window_mapped_runs"])
                for p in rows) / len(rows)) ** 0.5
    assert abs(n["engine_standard_error"] - se_e) < 1e-9, (key, n["engine_standard_error"], se_e)
    assert abs(n["window_standard_error"] - se_w) < 1e-9, (key, n["window_standard_error"], se_w)
assert len(j["points"]) >= 7 and len(j["validation"]) >= 1
for p in j["points"] + j["validation"]:
    assert len(p["window_mapped_runs"]) == 4, p
    assert p["single_run_rms_error_pp"] >= 0
assert j["silica_rolling_friction"] == 0.1
PY
# The map study reads this output: with K = 1 its least-squares map on the single runs is the
# calibration's own map (the raw runs recovered through that map, refitted the same way).
study=$(python3 "$(dirname "$0")/../../tools/calibration/window_map_study.py" "$dir/out.json")
python3 - "$dir/out.json" "$study" <<'PY'
import json, re, sys
j = json.load(open(sys.argv[1]))
m = re.search(r"^1 \| (-?[\d.]+) \+ (-?[\d.]+) x window", sys.argv[2], re.M)
assert m, sys.argv[2]
assert abs(float(m[1]) - j["window_offset"]) < 6e-4 and abs(float(m[2]) - j["window_scale"]) < 6e-4, (m.groups(), j["window_offset"], j["window_scale"])
assert "map with command terms" in sys.argv[2], sys.argv[2]
# With 4 seeds calibrate fits the map for 2-run means (2 groups per point) and no other; the study
# fits the same map on the same groups from the same runs: they must agree, map and rms.
maps = j["window_mean_maps"]
assert [m["runs"] for m in maps] == [2], maps
m2 = re.search(r"^2 \| (-?[\d.]+) \+ (-?[\d.]+) x window \| ([\d.]+) \| ([\d.]+)", sys.argv[2], re.M)
assert m2, sys.argv[2]
assert abs(float(m2[1]) - maps[0]["offset"]) < 6e-4 and abs(float(m2[2]) - maps[0]["scale"]) < 6e-4, (m2.groups(), maps[0])
assert abs(float(m2[3]) - maps[0]["grid_rms_error_pp"]) < 6e-3, (m2.groups(), maps[0])
assert abs(float(m2[4]) - maps[0]["validation_rms_error_pp"]) < 6e-3, (m2.groups(), maps[0])
assert 0 < maps[0]["residual_sd"] < 0.1, maps[0]
PY
# The file it wrote is this build's: predict loads it.
"$recoat" predict --calibration "$dir/cal/calibration.json" --json | grep -q '"fidelity": "window_dem"' ||
  { echo "predict did not answer with the new calibration at window_dem"; exit 1; }

# A calibration for other window settings: the file is tied to them, so predict loads it with
# the same --window and refuses it without.
"$recoat" calibrate --points "$shipped" --rolling 0.1 --window-seeds 1 --window measure_mm=1.0 \
  --out "$dir/cal_short" > /dev/null
"$recoat" predict --calibration "$dir/cal_short/calibration.json" --window measure_mm=1.0 --json |
  grep -q '"fidelity": "window_dem"' || { echo "predict did not load a calibration made for its --window"; exit 1; }
set +e
err=$("$recoat" predict --calibration "$dir/cal_short/calibration.json" --json 2>&1); rc=$?
set -e
[ $rc -ne 0 ] && grep -q "hash" <<<"$err" || { echo "a calibration for other settings was used (exit $rc): $err"; exit 1; }
# A setting the core refuses exits 2 before anything runs (no design, no window run).
set +e
err=$("$recoat" calibrate --points "$shipped" --window width_mm=0.1 --out "$dir/cal_bad" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "--window width_mm=0.1: exit $rc, expected 2"; exit 1; }
grep -q "width" <<<"$err" || { echo "--window width_mm=0.1: message was: $err"; exit 1; }
[ ! -e "$dir/cal_bad/calibration.json" ] || { echo "a refused --window still wrote a calibration"; exit 1; }

set +e
err=$("$recoat" calibrate --points "$shipped" --doe "$dir" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "--doe with --points: exit $rc, expected 2"; exit 1; }
grep -q -- "--doe and --points" <<<"$err" || { echo "--doe with --points: message was: $err"; exit 1; }
echo '{"format_version": 1}' > "$dir/not_calibration.json"
set +e
err=$("$recoat" calibrate --points "$dir/not_calibration.json" 2>&1); rc=$?
set -e
[ $rc -ne 0 ] || { echo "a file without points was accepted"; exit 1; }
grep -q "not_calibration.json" <<<"$err" || { echo "no points: message was: $err"; exit 1; }
echo "ok"
