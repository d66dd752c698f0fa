#!/bin/sh
# The design of experiments for calibrating the real-time core (`recoat calibrate`,
# docs/accuracy.md "Calibration"): full-engine runs of the short default recoating job (the one
# `recoat run` runs with no scene, sim/scene/short_default.hpp) at 100 Hz, 2 seeds per point,
# the binder-bond shear test off (it does not enter porosity and costs time).
#
#   grid A   speed_mm_s {120,160,200} x silica_mass_fraction {0.1,0.3,0.5}, 0.28 mm, 0.05 mm
#   grid B   layer thickness {0.22, 0.34} mm at 160 mm/s, fraction 0.3, 0.05 mm
#   grid C   amplitude {0.0, 0.1} mm at 160 mm/s, fraction 0.3, 0.28 mm
#   held-out validation points (never fitted on), one sweep each:
#            (140, 0.2, 0.25, 0.05) (180, 0.4, 0.31, 0.05) (130, 0.45, 0.30, 0.08) (190, 0.15, 0.24, 0.03)
#            as (speed mm/s, silica mass fraction, thickness mm, amplitude mm)
#
# A sweep runs the full product of its --vary lists, so each grid and each validation point is a
# sweep of its own, into DIR/<name>/. Every sweep names all five command keys with --vary (a
# single value where the grid does not vary it) so that every sweep.json carries the complete
# commands of each point. Sweeps are resumable: rerunning this script redoes only runs without a
# result file (docs/cli.md, `recoat sweep`).
#
# Usage: tools/calibration/run_doe.sh [RECOAT_BINARY] [DIR] [JOBS]
#   defaults: build/tools/recoat, out/calibration_doe, 2
set -u
RECOAT=${1:-build/tools/recoat}
DIR=${2:-out/calibration_doe}
JOBS=${3:-2}
SEEDS=2

status=0
sweep() {  # sweep NAME SPEEDS FRACTIONS THICKNESSES AMPLITUDES
  echo "=== $(date -u +%FT%TZ) sweep $1"
  # The short default job (sim/scene/short_default.hpp, the same strings) plus bonds off.
  "$RECOAT" sweep --seeds "$SEEDS" --jobs "$JOBS" --out "$DIR/$1" \
    --set "process.layers=1" \
    --set "process.strip_width_mm=1.0" \
    --set "process.job_box.length_mm=4.0" \
    --set "process.measure.region_y_mm=[1.5, 3.5]" \
    --set "process.measure.bond_sample_length_mm=1.0" \
    --set "process.sand.charge_mg=3.5" \
    --set "process.timing.settle_before_first_pass_s=0.008" \
    --set "process.timing.prefeed_s=0.005" \
    --set "process.measure.bonds=false" \
    --vary speed_mm_s="$2" --vary silica_mass_fraction="$3" \
    --vary layer_thickness_mm="$4" --vary amplitude_mm="$5" --vary frequency_Hz=100 \
    || { echo "=== sweep $1 exited with status $?"; status=1; }
}

sweep grid_A 120,160,200 0.1,0.3,0.5 0.28 0.05
sweep grid_B 160 0.3 0.22,0.34 0.05
sweep grid_C 160 0.3 0.28 0.0,0.1
sweep validation_1 140 0.2 0.25 0.05
sweep validation_2 180 0.4 0.31 0.05
sweep validation_3 130 0.45 0.30 0.08
sweep validation_4 190 0.15 0.24 0.03
echo "=== $(date -u +%FT%TZ) done (status $status)"
exit $status
