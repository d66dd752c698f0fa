#!/usr/bin/env python3
"""tools/calibration/bed_depth_profile.py: the solid in each slab is the spheres' exact slab
volumes, a clump's scaled to its mass over the silica density (its elements overlap), and only
spheres centred in the region along y count; a snapshot without its bodies file is refused with
a message naming it.

The snapshots are written here by hand, in the ascii layout of sim/output/particle_vtp.cpp: a
sphere that lies wholly in [-h, 0], a two-element clump wholly in [-2h, -h] whose elements
overlap (their volumes sum to more than its mass says), and a sphere outside the region. The
expected fractions are exact, so the tolerance is the printed rounding (4 decimals)."""
import math
import os
import subprocess
import sys
import tempfile

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "calibration",
                      "bed_depth_profile.py")


def vtp(arrays):
    body = "".join('<DataArray type="Float64" Name="%s" format="ascii">\n%s\n</DataArray>\n'
                   % (name, " ".join(repr(v) for v in values)) for name, values in arrays)
    return ('<?xml version="1.0"?>\n<VTKFile type="PolyData"><PolyData><FieldData>'
            '<DataArray type="UInt64" Name="step" NumberOfTuples="1" format="ascii">42</DataArray>'
            '</FieldData><Piece>' + body + '</Piece></PolyData></VTKFile>\n')


mm = 1e-3
h = 0.28
r = 0.1 * mm
# Element spheres: a sphere at z = -0.14 mm (in [-h, 0]); a clump of two elements of r at
# z = -0.42 mm, 0.05 mm apart along x (in [-2h, -h]); a sphere at y = 9 mm, outside the region.
radius = [r, r, r, r]
points = [0.5 * mm, 5 * mm, -0.14 * mm,
          0.3 * mm, 5 * mm, -0.42 * mm, 0.35 * mm, 5 * mm, -0.42 * mm,
          0.5 * mm, 9 * mm, -0.14 * mm]
clump = [1, 2, 2, 3]
sphere_volume = 4 / 3 * math.pi * r ** 3
clump_volume = 1.5 * sphere_volume  # what its mass says: less than the elements' 2 x
density = 2650.0
bodies = [("mass", [3030 * sphere_volume, density * clump_volume, 3030 * sphere_volume]),
          ("clump_id", [1, 2, 3]), ("element_count", [1, 2, 1])]

with tempfile.TemporaryDirectory() as d:
    particles = os.path.join(d, "job_particles_000042.vtp")
    open(particles, "w").write(vtp([("radius", radius), ("clump_id", clump), ("Points", points)]))
    r_missing = subprocess.run([sys.executable, script, particles], capture_output=True, text=True)
    assert r_missing.returncode != 0 and "job_bodies_000042.vtp" in r_missing.stderr, r_missing.stderr

    open(os.path.join(d, "job_bodies_000042.vtp"), "w").write(vtp(bodies))
    res = subprocess.run([sys.executable, script, particles, "--region", "3.5", "7.5", "--width", "1.0"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    slabs = {}
    for line in res.stdout.splitlines():
        if line.startswith("["):
            name, fraction, solid = line.split()
            slabs[name] = (float(fraction), float(solid))
    area = 4 * mm * 1 * mm
    expect_top = sphere_volume / (area * h * mm)
    expect_mid = clump_volume / (area * h * mm)
    assert abs(slabs["[-0.28,0]"][0] - expect_top) < 1e-4, (slabs, expect_top)
    assert abs(slabs["[-0.56,-0.28]"][0] - expect_mid) < 1e-4, (slabs, expect_mid)
    assert abs(slabs["[-0.84,-0.56]"][0]) < 1e-4, slabs
    assert abs(slabs["[-0.28,0]"][1] - expect_top * h) < 1e-4, slabs
    # The z bins add up to the same solid (the sphere spans -0.24 .. -0.04 mm).
    bins = [line.split() for line in res.stdout.splitlines() if line[:1] == " " and len(line.split()) == 2]
    in_top = sum(float(f) for z, f in bins if -h < float(z) < 0) * 0.02 / h
    assert abs(in_top - expect_top) < 2e-3, (in_top, expect_top)
print("bed_depth_profile: slab solids exact, clumps scaled to their mass, outside spheres left out")
