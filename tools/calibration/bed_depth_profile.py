#!/usr/bin/env python3
"""Where the sand lies in depth: the full engine's bed as a solid-fraction profile along z, from
one of its particle snapshots (docs/accuracy.md, "Where a second layer's sand lies").

A layer's porosity is measured in the slab -h < z < 0 under the blade's edge. When a second layer
reads far more porous than the first, the question is whether its pass laid less sand or laid it
lower (into the first layer's voids). This answers it from the snapshots `recoat run` writes with
`--set 'output.formats=["vtk"]' --set output.every_steps=N`: each element sphere's exact volume
in each z bin (sphere-slab caps), summed over the spheres whose centres lie in the measured
region along y, over the strip's width.

Clumps: a silica grain is a clump of overlapping element spheres, so their volumes summed
overcount the grain (by about 1.3 x at silica 0.1). Each clump's element volumes are scaled by the
clump's true volume, its mass (the bodies snapshot beside it, *_bodies_*.vtp) over the silica
density, / their sum. A single sphere counts as it is.

Usage: bed_depth_profile.py SNAPSHOT_particles_N.vtp [--region Y0 Y1] [--width W] [--thickness H]
                            [--bin DZ] [--z-range LO HI] [--density RHO]
  lengths in mm (defaults: the reference job's region 3.5 7.5, width 1.0, h 0.28, bins of 0.02 mm
  over -0.7 .. 0.1), RHO in kg/m3 (silica's 2650, PHYSICS.md). Prints the solid fraction per z bin,
  then the mean solid fraction of the slabs [-h, 0], [-2h, -h], [-3h, -2h] and each slab's solid
  as a thickness (mm of solid). z is the engine's: the blade's edge at 0, the platform dropped by h
  after each layer, so after layer k's drop layer k - j lies in [-(j + 1) h, -j h].
"""
import argparse
import math
import os
import re
import sys


def fail(message):
    print("bed_depth_profile.py: " + message, file=sys.stderr)
    sys.exit(2)


def data_array(text, name, path):
    m = re.search(r'<DataArray[^>]*Name="%s"[^>]*format="ascii"[^>]*>(.*?)</DataArray>' % name, text, re.S)
    if not m:
        fail("%s: no ascii DataArray '%s' (is it a recoat particle snapshot?)" % (path, name))
    try:
        return [float(v) for v in m.group(1).split()]
    except ValueError as e:
        fail("%s: DataArray '%s' holds a value that is not a number (%s)" % (path, name, e))


def read_text(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError as e:
        fail("cannot read %s: %s" % (path, e.strerror))


def cap_volume(r, t):
    """Volume of a sphere of radius r below the height t above its lowest point."""
    t = min(max(t, 0.0), 2 * r)
    return math.pi * t * t * (3 * r - t) / 3


def slab_volume(r, zc, lo, hi):
    return cap_volume(r, hi - (zc - r)) - cap_volume(r, lo - (zc - r))


def read_snapshot(particles_path, silica_density):
    bodies_path = particles_path.replace("_particles_", "_bodies_")
    if bodies_path == particles_path:
        fail("%s: expected a *_particles_*.vtp snapshot (its *_bodies_*.vtp beside it)" % particles_path)
    pt, bt = read_text(particles_path), read_text(bodies_path)
    radius = data_array(pt, "radius", particles_path)
    points = data_array(pt, "Points", particles_path)
    clump = [int(v) for v in data_array(pt, "clump_id", particles_path)]
    body_clump = [int(v) for v in data_array(bt, "clump_id", bodies_path)]
    body_mass = data_array(bt, "mass", bodies_path)
    body_elements = data_array(bt, "element_count", bodies_path)
    if len(points) != 3 * len(radius) or len(clump) != len(radius):
        fail("%s: %d radii, %d coordinates, %d clump ids do not match" %
             (particles_path, len(radius), len(points), len(clump)))
    if not (len(body_clump) == len(body_mass) == len(body_elements)):
        fail("%s: the body arrays differ in length" % bodies_path)
    element_sum = {}
    for c, r in zip(clump, radius):
        element_sum[c] = element_sum.get(c, 0.0) + 4 / 3 * math.pi * r ** 3
    scale = {}
    for c, m, n in zip(body_clump, body_mass, body_elements):
        if n > 1:
            if c not in element_sum:
                fail("%s: clump %d has no elements in %s" % (bodies_path, c, particles_path))
            scale[c] = (m / silica_density) / element_sum[c]
    spheres = [(radius[i], points[3 * i + 1], points[3 * i + 2], scale.get(clump[i], 1.0)) for i in range(len(radius))]
    step = re.search(r'Name="step"[^>]*>\s*(\d+)', pt)
    return (int(step.group(1)) if step else -1), spheres


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("snapshot")
    p.add_argument("--region", nargs=2, type=float, default=[3.5, 7.5], metavar=("Y0", "Y1"))
    p.add_argument("--width", type=float, default=1.0)
    p.add_argument("--thickness", type=float, default=0.28)
    p.add_argument("--bin", type=float, default=0.02)
    p.add_argument("--z-range", nargs=2, type=float, default=[-0.7, 0.1], metavar=("LO", "HI"))
    p.add_argument("--density", type=float, default=2650.0)
    a = p.parse_args()
    y0, y1 = a.region
    for name, ok in (("--region", math.isfinite(y0) and math.isfinite(y1) and y1 > y0),
                     ("--width", math.isfinite(a.width) and a.width > 0),
                     ("--thickness", math.isfinite(a.thickness) and a.thickness > 0),
                     ("--bin", math.isfinite(a.bin) and a.bin > 0),
                     ("--z-range", all(math.isfinite(v) for v in a.z_range) and a.z_range[1] > a.z_range[0]),
                     ("--density", math.isfinite(a.density) and a.density > 0)):
        if not ok:
            fail("%s: must be finite and positive (a range: its end above its start)" % name)
    step, spheres = read_snapshot(a.snapshot, a.density)
    mm = 1e-3
    inside = [s for s in spheres if y0 * mm <= s[1] < y1 * mm]
    area = (y1 - y0) * a.width * mm * mm

    def solid_fraction(lo, hi):
        return sum(slab_volume(r, z, lo * mm, hi * mm) * k for r, _, z, k in inside) / (area * (hi - lo) * mm)

    print("step %d: %d element spheres in y %.3g .. %.3g mm, strip %.3g mm wide" % (step, len(inside), y0, y1, a.width))
    print("z_mm solid_fraction")
    lo, hi = a.z_range
    n = int(math.ceil((hi - lo) / a.bin - 1e-9))
    for b in range(n):
        z = lo + b * a.bin
        print("%8.3f %7.4f" % (z + 0.5 * a.bin, solid_fraction(z, min(z + a.bin, hi))))
    h = a.thickness
    print("slab_mm solid_fraction solid_mm")
    for j in range(3):
        f = solid_fraction(-(j + 1) * h, -j * h)
        print("[%.3g,%.3g] %7.4f %7.4f" % (-(j + 1) * h, -j * h, f, f * h))


if __name__ == "__main__":
    main()
