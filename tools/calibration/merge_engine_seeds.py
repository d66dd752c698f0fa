#!/usr/bin/env python3
"""Fold more full-engine seeds into the points a calibration file keeps, for `recoat calibrate
--points` (docs/accuracy.md, "Model version 4").

A calibration file keeps, per design point, the engine's mean over its seeds, their sd and their
count, not the seeds themselves; the sweep directories that made them may be gone. New seeds of
the same commands, run with `recoat sweep ... --set scene.seed=N` so that they are other seeds
than those already counted (run k uses scene.seed + k), are folded in exactly: the pooled mean,
and the pooled sd from the two groups' sums of squares. A sweep point matches a kept point when
its speed, silica mass fraction, thickness, amplitude and frequency are those of the point's one
segment and it measures the same layer: a one-layer sweep a first layer on the rough floor (as the
design's are), a sweep of process.layers = K + 1 measuring `--layers K` layer K on the layers
beneath (`recoat calibrate` reads them so); a sweep point that matches none is an error, and so is
one whose seed list overlaps the count already kept (seeds 1..n), and a sweep that measures more
than one layer.

Every seed the sweep finished is counted (porosity_values), as `recoat calibrate` counts them
(tools/recoat/sweep_point_porosity.hpp), not the sweep's screened mean.

Usage: merge_engine_seeds.py CALIBRATION_JSON OUT_JSON SWEEP_DIR...
"""
import json
import math
import os
import sys


def key(speed, fraction, thickness, amplitude, frequency, layer):
    return tuple(round(float(v), 9) for v in (speed, fraction, thickness, amplitude, frequency)) + (int(layer),)


def sweep_layer(path, sweep):
    """The one layer a sweep measures: 0 for a one-layer run, K for process.layers = K + 1 with
    --layers K (the last --set of process.layers wins, as in the sweep); else exits naming it."""
    layers = 1
    for o in sweep.get("overrides", []):
        if o.startswith("process.layers="):
            layers = int(o.split("=", 1)[1])
    measured = str(sweep.get("layers", "all"))
    if layers == 1 and measured in ("all", "0"):
        return 0
    if layers > 1 and measured == str(layers - 1):
        return layers - 1
    sys.exit("%s: runs %d layers and measures layers '%s': a point is one layer, the first of a one-layer "
             "run or the last of K + 1 (recoat sweep --layers K)" % (path, layers, measured))


def point_key(p):
    c = p["commands"]
    if len(c["segments"]) != 1:
        raise ValueError("a kept point with %d segments: only one-segment design points merge" % len(c["segments"]))
    s = c["segments"][0]
    layer = c["layer"] if c.get("substrate") == "previous_layer" else 0
    return key(s["speed_mm_s"], c["silica_mass_fraction"], c["thickness_mm"], s["amplitude_mm"], s["frequency_Hz"],
               layer)


def merge(n1, mean1, sd1, values):
    """Pooled count, mean and sample sd of n1 values (mean1, sd1) and `values`."""
    n2 = len(values)
    n = n1 + n2
    mean2 = sum(values) / n2
    mean = (n1 * mean1 + n2 * mean2) / n
    ss = (n1 - 1) * sd1 * sd1 + sum((v - mean2) ** 2 for v in values)
    ss += n1 * (mean1 - mean) ** 2 + n2 * (mean2 - mean) ** 2
    return n, mean, math.sqrt(ss / (n - 1))


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    cal_path, out_path, sweeps = argv[1], argv[2], argv[3:]
    cal = json.load(open(cal_path))
    kept = {point_key(p): p for p in cal["points"]}
    for d in sweeps:
        path = os.path.join(d, "sweep.json")
        if not os.path.isfile(path):
            sys.exit("%s: not a sweep directory (no sweep.json in it)" % d)
        sweep = json.load(open(path))
        layer = sweep_layer(path, sweep)
        for sp in sweep["points"]:
            k = key(sp["speed_mm_s"], sp["silica_mass_fraction"], sp["layer_thickness_mm"], sp["amplitude_mm"],
                    sp["frequency_Hz"], layer)
            if k not in kept:
                sys.exit("%s: point %s matches no point of %s" % (path, sp.get("label"), cal_path))
            p = kept[k]
            values = [float(v) for v in sp["porosity_values"]]
            if not values:
                sys.exit("%s: point %s has no finished seed" % (path, sp.get("label")))
            seeds = [int(s) for s in sp["seed_list"]]
            if min(seeds) <= p["seeds"]:
                sys.exit("%s: point %s ran seeds %d..%d, which overlap the %d already kept (seeds 1..%d): "
                         "run them with --set scene.seed=%d" % (path, sp.get("label"), min(seeds), max(seeds),
                                                               p["seeds"], p["seeds"], p["seeds"]))
            n, mean, sd = merge(p["seeds"], p["full_engine_porosity"], p["porosity_sd"], values)
            print("%s %s: %d seeds %.4f -> %d seeds %.4f (sd %.4f)" % (p["role"], sp.get("label"), p["seeds"],
                                                                       p["full_engine_porosity"], n, mean, sd))
            p["seeds"], p["full_engine_porosity"], p["porosity_sd"] = n, mean, sd
    with open(out_path, "w") as f:
        json.dump(cal, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv)
