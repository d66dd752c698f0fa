#!/usr/bin/env python3
"""tools/calibration/engine_profile.py prints the mean shape of the engine's porosity profile
along the bed: each run's profile less that run's porosity, averaged over the runs, overall and
by speed; a run file that is not a finished run is refused with a message naming it.

A sweep directory is made here by hand (plan.json with two speeds, four runs whose profiles are
known), so the expected rows are exact."""
import json
import os
import subprocess
import sys
import tempfile

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "calibration",
                      "engine_profile.py")


def run(*dirs):
    return subprocess.run([sys.executable, script, *dirs], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    os.makedirs(os.path.join(d, "runs"))
    plan = {"axes": [{"column": "speed_mm_s", "labels": ["speed_mm_s 120", "speed_mm_s 200"]},
                     {"column": "layer_thickness_mm", "labels": ["layer_thickness_mm 0.28"]}]}
    json.dump(plan, open(os.path.join(d, "plan.json"), "w"))
    # (point, seed, profile); porosity = the profile's mean, as the engine's region mean is.
    runs = [(0, 1, [0.90, 0.80, 0.70]), (0, 2, [0.86, 0.80, 0.74]),
            (1, 1, [0.80, 0.90, 1.00]), (1, 2, [0.70, 0.90, 0.80])]
    for point, seed, profile in runs:
        layer = {"porosity": sum(profile) / 3, "porosity_profile": profile, "profile_y_mm": [1.8, 2.5, 3.2]}
        json.dump({"point": point, "seed": seed, "layers": [layer]},
                  open(os.path.join(d, "runs", f"p{point:03d}_seed{seed}.json"), "w"))
    r = run(d)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    rows = {}
    for i, line in enumerate(lines):
        if line.endswith("pp from each run's mean:"):
            rows[line.split(" (")[0]] = [float(v) for v in lines[i + 1].split()[1:]]  # pp, one decimal
    # By speed: 120 mm/s runs fall along y by +8 / 0 / -8 pp (mean of +10/0/-10 and +6/0/-6);
    # 200 mm/s: (-10/0/+10 and -10/+10/0) / 2 = -10 / +5 / +5. All four: -1 / +2.5 / -1.5.
    assert rows["speed_mm_s 120.0"] == [8.0, 0.0, -8.0], rows
    assert rows["speed_mm_s 200.0"] == [-10.0, 5.0, 5.0], rows
    assert rows["all"] == [-1.0, 2.5, -1.5], rows
    assert "4 runs" in r.stdout

    # A truncated run file: refused, and the message names it.
    bad = os.path.join(d, "runs", "p001_seed3.json")
    open(bad, "w").write('{"point": 1, "layers": [')
    r = run(d)
    assert r.returncode != 0 and "p001_seed3.json" in r.stderr, (r.returncode, r.stderr)
print("engine_profile: ok")
