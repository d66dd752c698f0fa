#!/usr/bin/env python3
"""tools/calibration/merge_engine_seeds.py folds new engine seeds into a calibration file's
points exactly: the pooled mean and sd equal those of all the seeds' values together (to 1e-12,
rounding only), the other points are untouched, and a sweep whose seeds overlap those already
counted, or whose point matches none (another layer of the same commands among them), is refused
with a message naming it, and so is a sweep that measures two layers at once.

Usage: merge_engine_seeds_test.py CALIBRATION_JSON (the shipped one: any file with points)"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "calibration",
                      "merge_engine_seeds.py")
cal = json.load(open(sys.argv[1]))
# First layers only, so that another layer of point 0's commands is a point the file lacks.
cal["points"] = [p for p in cal["points"] if p["commands"].get("substrate") != "previous_layer"]
old = [0.7, 0.9]  # the kept point's seeds 1..2, as if they had been run
cal["points"][0].update(full_engine_porosity=statistics.mean(old), porosity_sd=statistics.stdev(old), seeds=2)
c = cal["points"][0]["commands"]
s = c["segments"][0]
new = [0.6, 1.0, 0.83]

with tempfile.TemporaryDirectory() as tmp:
    cal_path = os.path.join(tmp, "cal.json")
    json.dump(cal, open(cal_path, "w"))

    def sweep(name, seeds, sweep_keys=None, **changes):
        point = {"label": "p000", "speed_mm_s": s["speed_mm_s"], "silica_mass_fraction": c["silica_mass_fraction"],
                 "layer_thickness_mm": c["thickness_mm"], "amplitude_mm": s["amplitude_mm"],
                 "frequency_Hz": s["frequency_Hz"], "porosity_values": new, "seed_list": seeds}
        point.update(changes)
        d = os.path.join(tmp, name)
        os.makedirs(d)
        json.dump(dict({"points": [point]}, **(sweep_keys or {})), open(os.path.join(d, "sweep.json"), "w"))
        return d

    out = os.path.join(tmp, "out.json")
    subprocess.run([sys.executable, script, cal_path, out, sweep("good", [3, 4, 5])], check=True, capture_output=True)
    merged = json.load(open(out))
    p = merged["points"][0]
    assert p["seeds"] == 5, p
    assert abs(p["full_engine_porosity"] - statistics.mean(old + new)) < 1e-12, p
    assert abs(p["porosity_sd"] - statistics.stdev(old + new)) < 1e-12, p
    assert merged["points"][1:] == cal["points"][1:], "other points changed"

    r = subprocess.run([sys.executable, script, cal_path, out, sweep("overlap", [2, 3, 4])], capture_output=True, text=True)
    assert r.returncode != 0 and "overlap the 2 already kept" in r.stderr, r.stderr
    r = subprocess.run([sys.executable, script, cal_path, out, sweep("other", [3, 4, 5], speed_mm_s=777.0)],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "matches no point" in r.stderr, r.stderr
    # The same commands' second layer (two-layer run, layer 1 measured) is another point.
    second = {"overrides": ["process.layers=1", "process.layers=2"], "layers": "1"}
    r = subprocess.run([sys.executable, script, cal_path, out, sweep("second", [3, 4, 5], second)],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "matches no point" in r.stderr, r.stderr
    r = subprocess.run([sys.executable, script, cal_path, out,
                        sweep("both", [3, 4, 5], {"overrides": ["process.layers=2"], "layers": "all"})],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "measures layers 'all'" in r.stderr, r.stderr
    # A path that is not a sweep directory (a sweep's .json output, say) is named, not a traceback.
    not_a_sweep = os.path.join(tmp, "sweep_output.json")
    open(not_a_sweep, "w").write("{}")
    r = subprocess.run([sys.executable, script, cal_path, out, not_a_sweep], capture_output=True, text=True)
    assert r.returncode != 0 and "not a sweep directory" in r.stderr and "Traceback" not in r.stderr, r.stderr
    # A kept point on a previous layer takes that layer's seeds.
    cal["points"][0]["commands"].update(layer=1, substrate="previous_layer")
    json.dump(cal, open(cal_path, "w"))
    subprocess.run([sys.executable, script, cal_path, out, sweep("second_ok", [3, 4, 5], second)], check=True,
                   capture_output=True)
    assert json.load(open(out))["points"][0]["seeds"] == 5
print("merge_engine_seeds: pooled mean and sd exact, overlap, unknown point and layer, and a non-sweep path refused")
