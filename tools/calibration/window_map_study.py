#!/usr/bin/env python3
"""Two studies of the window DEM's calibration map, from the output of `recoat calibrate --json`
(docs/accuracy.md, "More engine seeds, and where the window's error comes from"):

1. Averaging K window seeds: the mean of K consecutive window seeds per calibration point
   (seeds // K means per point, so with 6 seeds K = 4 uses the first 4), its rms error on the
   grid and on the held-out points (first layers; held-out points on a previous layer, if any,
   in columns of their own, as `recoat calibrate` reports them apart), under two maps:
   - the calibration curve, fitted by least squares of the engine on the means of all the seeds
     (what `recoat calibrate` fits since 2026-12-22, for one run and for K-run means alike: its
     `window_offset`, `window_scale` and `window_mean_maps`; calibrate_cli_test checks the two
     agree); this goes on to every K;
   - a map fitted on the K-seed means themselves (how calibrate fitted each K before): flattened
     by their scatter, most at K = 1 (regression dilution).
2. A map with command terms, porosity = a + b * window + c (h/h0 - 1) + d (v/v0 - 1), fitted on
   every (point, seed) run: a b near 0 says one run adds nothing to what h and v already give.

The window's raw runs are recovered from `window_mapped_runs` through the file's own map, so the
numbers are those of the runs the calibration made. Plain Python (no numpy), so it runs wherever
the tests do.

Usage: window_map_study.py CALIBRATE_JSON
"""
import json
import math
import statistics
import sys

V0_MM_S, H0_MM = 160.0, 0.28  # the fitted tier's reference point (firmware_model/calibration.hpp)


def least_squares(rows, targets):
    """Coefficients minimising |rows c - targets|^2, by the normal equations (a few terms)."""
    k = len(rows[0])
    a = [[sum(r[i] * r[j] for r in rows) for j in range(k)] + [sum(r[i] * t for r, t in zip(rows, targets))]
         for i in range(k)]
    for i in range(k):
        pivot = max(range(i, k), key=lambda r: abs(a[r][i]))
        a[i], a[pivot] = a[pivot], a[i]
        for r in range(k):
            if r != i:
                f = a[r][i] / a[i][i]
                a[r] = [x - f * y for x, y in zip(a[r], a[i])]
    return [a[i][k] / a[i][i] for i in range(k)]


def points(doc, key, previous_layer=False):
    offset, scale = doc["window_offset"], doc["window_scale"]
    out = []
    for p in doc[key]:
        if (p["commands"].get("substrate") == "previous_layer") != previous_layer:
            continue
        segment = p["commands"]["segments"][0]
        out.append({"engine": p["full_engine_porosity"], "v": segment["speed_mm_s"], "h": p["commands"]["thickness_mm"],
                    "raw": [(m - offset) / scale for m in p["window_mapped_runs"]]})
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    doc = json.load(open(sys.argv[1]))
    grid, held = points(doc, "points"), points(doc, "validation")
    previous = points(doc, "validation", previous_layer=True)
    seeds = min(len(p["raw"]) for p in grid + held + previous)

    all_means = [statistics.mean(p["raw"][:seeds]) for p in grid]
    a0, b0 = least_squares([[1.0, m] for m in all_means], [p["engine"] for p in grid])
    print(f"curve | {a0:.3f} + {b0:.3f} x window (fitted on the means of {seeds} seeds)\n")
    print("K window seeds averaged | through the curve: grid rms pp | held-out rms pp"
          + (" | held out on a previous layer, rms pp" if previous else "")
          + " | map fitted on K-seed means | grid rms pp | held-out rms pp"
          + (" | on a previous layer, rms pp" if previous else ""))
    for k in range(1, seeds + 1):
        means = lambda p: [statistics.mean(p["raw"][i:i + k]) for i in range(0, seeds - k + 1, k)]
        a, b = least_squares([[1.0, m] for p in grid for m in means(p)], [p["engine"] for p in grid for m in means(p)])
        rms = lambda ps, a, b: 100 * math.sqrt(statistics.mean((a + b * m - p["engine"]) ** 2 for p in ps for m in means(p)))
        row = lambda a, b: (f"{rms(grid, a, b):.2f} | {rms(held, a, b):.2f}"
                            + (f" | {rms(previous, a, b):.2f}" if previous else ""))
        print(f"{k} | {row(a0, b0)} | {a:.3f} + {b:.3f} x window | {row(a, b)}")

    basis = lambda p, r: [1.0, r, p["h"] / H0_MM - 1, p["v"] / V0_MM_S - 1]
    c = least_squares([basis(p, r) for p in grid for r in p["raw"]], [p["engine"] for p in grid for r in p["raw"]])
    print(f"\nmap with command terms: a = {c[0]:.3f}, b (window) = {c[1]:.3f}, c (h) = {c[2]:.3f}, d (v) = {c[3]:.3f}")


if __name__ == "__main__":
    main()
