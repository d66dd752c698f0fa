// The full-engine reference job: the one layer that the full-engine predictor
// (sim/process/full_engine_predictor.hpp), `recoat predict --model full` and the calibration's
// design of experiments (`recoat calibrate`) run, so that the real-time model is fitted to, and
// judged against, the answers the full-engine rung of its ladder gives.
//
// The window DEM predicts a pass's steady state (a printer's 1.8 m pass is its commands' steady
// state), so the reference must be one too. The short default of `recoat run` is not: its 4 mm
// box's end wall stops the pile, which packs a dense band into the last 1-2 mm before the wall,
// over its measured 1.5-3.5 mm, several pp in thick fast layers and at a different place in every
// seed (2-7 pp seed-to-seed sd). Here the box is 8 mm and open at its end (no end wall: the sand
// falls off the platform's edge, as into an overflow), and the layer is measured over 3.5-7.5 mm,
// past the loose start of the pass. On 2026-12-21 that stretch matched the level of a 12 mm walled
// box (0.881 against 0.879 at 200 mm/s, 0.782 against 0.777 at 120, silica 0.1, 0.34 mm) at a
// third to a half of its cost, and one run scattered about 1.2 pp where a short-job run scattered
// 2-7 pp (docs/accuracy.md, "An open end: a level reference at half the cost").
#pragma once

#include <string>
#include <vector>

namespace recoat::sim {

inline const std::vector<std::string>& reference_job_overrides() {
  static const std::vector<std::string> list = {
      "process.layers=1",
      "process.strip_width_mm=1.0",
      "process.job_box.length_mm=8.0",
      "process.job_box.end_wall=false",
      "process.measure.region_y_mm=[3.5, 7.5]",
      "process.measure.profile_cells=16",
      "process.measure.bond_sample_length_mm=1.0",
      "process.measure.bonds=false",
      "process.sand.charge_mg=7.0",
      "process.timing.settle_before_first_pass_s=0.008",
      "process.timing.prefeed_s=0.005"};
  return list;
}

}  // namespace recoat::sim
