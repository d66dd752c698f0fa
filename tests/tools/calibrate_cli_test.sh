#!/usr/bin/env bash
# `recoat calibrate --points` keeps its contract (docs/cli.md): it fits again on the full-engine
# points a calibration file keeps, with no engine run, writes a calibration this build's
# predictor loads, and its --json has the error keys outside checks read (grid and held-out rms,
# one run and the seed mean, per point the mapped runs); with --doe as well it adds the sweeps'
# points, a held-out point on a previous layer reported apart; a sweep measuring two layers at
# once, and a file that is not a calibration, fail naming the problem.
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
    rows = j["points"] if key == "grid_rms_error_pp" else [p for p in j["validation"] if p["commands"]["substrate"] == "rough_floor"]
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
assert j["rolling_candidates"][0]["choice_bootstrap_share"] is None  # one candidate, no choice
# The fitted tier's substrate offset: every first-layer fit point lays a second like layer on
# each of its first min(4, 8) seeds; the mean raw rise times the scale of the map for the most
# runs (here 2) is the offset the file keeps.
rise = j["window_substrate_rise_pp"]
first = [p for p in j["points"] if p["commands"]["substrate"] == "rough_floor"]
assert rise["runs"] == 4 * len(first), (rise, len(first))
assert rise["sd"] > 0 and abs(rise["mean"]) < 50, rise
assert rise["map_scale"] == j["window_mean_maps"][0]["scale"], (rise, j["window_mean_maps"])
assert abs(j["fitted_previous_layer_offset"] - rise["mean"] / 100 * rise["map_scale"]) < 1e-12, j["fitted_previous_layer_offset"]
cal = json.load(open(j["calibration_file"]))
assert cal["model_version"] == 10 and cal["calibration"]["fitted_previous_layer_offset"] == j["fitted_previous_layer_offset"]
PY
# The map study reads this output: its curve, fitted on the means of all the window seeds (the
# raw runs recovered through the calibration's own map), is the calibration's map.
study=$(python3 "$(dirname "$0")/../../tools/calibration/window_map_study.py" "$dir/out.json")
python3 - "$dir/out.json" "$study" <<'PY'
import json, re, sys
j = json.load(open(sys.argv[1]))
m = re.search(r"^curve \| (-?[\d.]+) \+ (-?[\d.]+) x window", sys.argv[2], re.M)
assert m, sys.argv[2]
assert abs(float(m[1]) - j["window_offset"]) < 6e-4 and abs(float(m[2]) - j["window_scale"]) < 6e-4, (m.groups(), j["window_offset"], j["window_scale"])
assert "map with command terms" in sys.argv[2], sys.argv[2]
# With 4 seeds calibrate has a map for 2-run means (2 groups per point) and no other: the same
# curve, and the study's rms of the same groups through it must agree with calibrate's.
maps = j["window_mean_maps"]
assert [m["runs"] for m in maps] == [2], maps
assert maps[0]["offset"] == j["window_offset"] and maps[0]["scale"] == j["window_scale"], maps
m2 = re.search(r"^2 \| ([\d.]+) \| ([\d.]+)", sys.argv[2], re.M)
assert m2, sys.argv[2]
assert abs(float(m2[1]) - maps[0]["grid_rms_error_pp"]) < 6e-3, (m2.groups(), maps[0])
assert abs(float(m2[2]) - maps[0]["validation_rms_error_pp"]) < 6e-3, (m2.groups(), maps[0])
assert 0 < maps[0]["residual_sd"] < 0.1, maps[0]
PY
# The file it wrote is this build's: predict loads it.
"$recoat" predict --calibration "$dir/cal/calibration.json" --deadline 30 --json | grep -q '"fidelity": "window_dem"' ||
  { echo "predict did not answer with the new calibration at window_dem"; exit 1; }

# A calibration for other window settings: the file is tied to them, so predict loads it with
# the same --window and refuses it without.
# Two candidates here (cheap: one short seed each): the choice's bootstrap shares sum to 1.
"$recoat" calibrate --points "$shipped" --rolling 0.1,0.4 --window-seeds 1 --window measure_mm=1.0 \
  --out "$dir/cal_short" --json > "$dir/short.json"
python3 - "$dir/short.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["rolling_candidates"]
shares = [x["choice_bootstrap_share"] for x in c]
assert len(shares) == 2 and all(0 <= s <= 1 for s in shares) and abs(sum(shares) - 1) < 1e-12, shares
PY
"$recoat" predict --calibration "$dir/cal_short/calibration.json" --window measure_mm=1.0 --deadline 30 --json |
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

# --points with --doe: the file's points and the sweeps' together. A held-out point on a previous
# layer, the second of two like layers as `recoat sweep --layers 1 --set process.layers=2` writes
# it (a sweep.json made here: two engine layers are minutes), is read as layer 1 on the previous
# layer, laid on a window layer of its own commands, and reported apart: the first layers' held-out
# error is the same bits as without it.
mkdir -p "$dir/prev/validation_prev" "$dir/prev_all/validation_prev"
python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
overrides = ["process.layers=1", "process.strip_width_mm=1.0", "process.job_box.length_mm=8.0",
             "process.job_box.end_wall=false", "process.measure.region_y_mm=[3.5, 7.5]",
             "process.measure.profile_cells=16", "process.measure.bond_sample_length_mm=1.0",
             "process.measure.bonds=false", "process.sand.charge_mg=7.0",
             "process.timing.settle_before_first_pass_s=0.008", "process.timing.prefeed_s=0.005",
             "process.layers=2"]
axes = [("speed_mm_s", "process.recoater.speed_mm_s", 160), ("silica_mass_fraction", "process.sand.silica_mass_fraction", 0.3),
        ("layer_thickness_mm", "process.layer_thickness_mm", 0.28), ("amplitude_mm", "process.vibration.amplitude_mm", 0.05),
        ("frequency_Hz", "process.vibration.frequency_Hz", 100)]
point = {"point": "p000", "label": "prev_ref", "seeds": 3, "porosity_mean": 0.87, "porosity_values": [0.85, 0.87, 0.89]}
for column, _, v in axes:
    point[column] = v
sweep = {"format_version": 1, "scene": "<default scene>", "overrides": overrides,
         "swept": [{"key": k, "column": c, "values": [v]} for c, k, v in axes], "seeds": 3, "base_seed": 1,
         "layers": "1", "points": [point]}
json.dump(sweep, open(d + "/prev/validation_prev/sweep.json", "w"))
sweep["layers"] = "all"  # both layers pooled: not one layer's porosity
json.dump(sweep, open(d + "/prev_all/validation_prev/sweep.json", "w"))
PY
"$recoat" calibrate --points "$shipped" --doe "$dir/prev" --rolling 0.1 --window-seeds 4 --out "$dir/cal_prev" \
  --json > "$dir/prev.json"
python3 - "$dir/out.json" "$dir/prev.json" <<'PY'
import json, sys
alone, both = (json.load(open(f)) for f in sys.argv[1:])
assert both["points_file"] == alone["points_file"] != "", (both["points_file"], alone["points_file"])
assert both["doe"].endswith("/prev"), both["doe"]
assert len(both["points"]) == len(alone["points"]), (len(both["points"]), len(alone["points"]))
assert len(both["validation"]) == len(alone["validation"]) + 1, (len(both["validation"]), len(alone["validation"]))
prev = [p for p in both["validation"] if p["label"] == "prev_ref"]
assert len(prev) == 1 and prev[0]["commands"]["layer"] == 1 and prev[0]["commands"]["substrate"] == "previous_layer", prev
assert prev[0]["seeds"] == 3 and abs(prev[0]["full_engine_porosity"] - 0.87) < 1e-12, prev[0]
assert len(prev[0]["window_mapped_runs"]) == 4, prev[0]
# The window laid layer 0 first: its answer is a second layer's, not the reference first layer's.
first = [p for p in alone["points"] if p["commands"]["segments"][0]["speed_mm_s"] == 160
         and p["commands"]["silica_mass_fraction"] == 0.3 and p["commands"]["thickness_mm"] == 0.28
         and p["commands"]["segments"][0]["amplitude_mm"] == 0.05]
assert len(first) == 1, first
assert prev[0]["window_raw"] != first[0]["window_raw"], (prev[0]["window_raw"], first[0]["window_raw"])
# The held-out rows on a previous layer come after the first layers', and their one-run rms error
# is the rms of their rows' (the file's own such points and the sweep's).
subs = [p["commands"]["substrate"] for p in both["validation"]]
assert subs == sorted(subs, key=lambda s: s == "previous_layer"), subs
on_prev = [p for p in both["validation"] if p["commands"]["substrate"] == "previous_layer"]
one_run = (sum(p["single_run_rms_error_pp"] ** 2 for p in on_prev) / len(on_prev)) ** 0.5
assert abs(both["previous_layer_rms_error_pp"]["window_single_run"] - one_run) < 1e-9, (both["previous_layer_rms_error_pp"], one_run)
for answer in ("window_single_run", "window_seed_mean", "fitted"):
    v = both["previous_layer_rms_error_pp"][answer]
    assert isinstance(v, float) and 0 <= v < 100, (answer, v)
    if not any(p["commands"]["substrate"] == "previous_layer" for p in alone["validation"]):
        assert alone["previous_layer_rms_error_pp"][answer] is None, alone["previous_layer_rms_error_pp"]
assert both["validation_rms_error_pp"] == alone["validation_rms_error_pp"], (both["validation_rms_error_pp"], alone["validation_rms_error_pp"])
assert both["grid_rms_error_pp"] == alone["grid_rms_error_pp"]
assert [m["previous_layer_rms_error_pp"] is not None for m in both["window_mean_maps"]] == [True], both["window_mean_maps"]
PY
# A two-layer sweep measuring both layers is not one layer's point: exit 2 naming the point.
set +e
err=$("$recoat" calibrate --points "$shipped" --doe "$dir/prev_all" --rolling 0.1 --window-seeds 1 --out "$dir/cal_bad2" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "a two-layer sweep measuring all layers: exit $rc, expected 2"; exit 1; }
grep -q "prev_ref" <<<"$err" || { echo "two layers, all measured: message was: $err"; exit 1; }
echo '{"format_version": 1}' > "$dir/not_calibration.json"
set +e
err=$("$recoat" calibrate --points "$dir/not_calibration.json" 2>&1); rc=$?
set -e
[ $rc -ne 0 ] || { echo "a file without points was accepted"; exit 1; }
grep -q "not_calibration.json" <<<"$err" || { echo "no points: message was: $err"; exit 1; }
echo "ok"
