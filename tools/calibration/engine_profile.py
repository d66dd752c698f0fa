#!/usr/bin/env python3
"""How far along the bed the full engine's measured layer is from a steady state
(docs/accuracy.md, "The engine's measured stretch is not a steady state").

The window DEM predicts a layer's steady state (a 1.8 m pass is its commands' steady state); the
engine's runs of the design are short jobs (a 4 mm box measured over 1.5-3.5 mm), whose layer may
still carry the start of the pass and feel the box's end wall. Each run's layer has a porosity
profile along y (process.measure.profile_cells cells over the region); this prints, over the runs
of the sweeps given, the mean profile less each run's own mean (so the points' levels cancel and
only the shape along y is left) with its standard error, overall and by speed and thickness.

Usage: engine_profile.py SWEEP_DIR...   (each holds plan.json and runs/*.json, as `recoat sweep`
writes them)
"""
import glob
import json
import math
import os
import sys


def mean(xs):
    return sum(xs) / len(xs)


def sd(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan")


def point_values(plan, index):
    """{axis column: value} of a sweep's point `index` (the axes' product, the last fastest)."""
    values = {}
    for axis in reversed(plan["axes"]):
        labels = axis["labels"]
        values[axis["column"]] = float(labels[index % len(labels)].split()[-1])
        index //= len(labels)
    return values


def runs(sweep_dir):
    """(the run's point's values, its first layer) for every finished run of a sweep."""
    plan = json.load(open(os.path.join(sweep_dir, "plan.json")))
    for path in sorted(glob.glob(os.path.join(sweep_dir, "runs", "p*_seed*.json"))):
        try:
            run = json.load(open(path))
            yield point_values(plan, int(run["point"])), run["layers"][0]
        except (OSError, ValueError, KeyError, IndexError) as e:
            sys.exit(f"engine_profile: {path}: not a finished run ({e})")


def print_shape(label, layers):
    rows = [[p - l["porosity"] for p in l["porosity_profile"]] for l in layers]
    if not rows:
        return
    if len({len(r) for r in rows}) != 1:
        sys.exit(f"engine_profile: {label}: runs with different profile cells cannot be pooled")
    cols = list(zip(*rows))
    print(f"{label} ({len(rows)} runs), pp from each run's mean:")
    print("  mean " + " ".join(f"{100 * mean(c):+5.1f}" for c in cols))
    print("  se   " + " ".join(f"{100 * sd(c) / math.sqrt(len(c)):5.1f}" for c in cols))


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    layers, by = [], {}
    y = None
    for d in argv[1:]:
        for point, layer in runs(d):
            layers.append(layer)
            y = y or layer.get("profile_y_mm")
            for name in ("speed_mm_s", "layer_thickness_mm"):
                if name in point:
                    by.setdefault((name, point[name]), []).append(layer)
    if not layers:
        sys.exit("engine_profile: no finished runs in " + " ".join(argv[1:]))
    if y:
        print("y mm " + " ".join(f"{v:5.2f}" for v in y))
    print_shape("all", layers)
    for (name, value), group in sorted(by.items()):
        print_shape(f"{name} {value}", group)


if __name__ == "__main__":
    main(sys.argv)
