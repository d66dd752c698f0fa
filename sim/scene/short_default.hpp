// The short version of the built-in default scene: the overrides that `recoat run` applies when
// it is given no scene (and no --full), so that the first command a user types answers in about
// a minute and a half on one core. The same list defines the job that the full-engine predictor
// (sim/process/full_engine_predictor.hpp) and the calibration's design of experiments
// (`recoat calibrate`) runs, so that all three describe one job.
//
// One layer on a shorter (4 mm), narrower (1 mm strip) job box, measured over y = 1.5 .. 3.5 mm,
// with a 3.5 mg charge and shortened settling and pre-feed times (docs/cli.md, `recoat run`).
#pragma once

#include <string>
#include <vector>

namespace recoat::sim {

inline const std::vector<std::string>& short_default_overrides() {
  static const std::vector<std::string> list = {
      "process.layers=1",
      "process.strip_width_mm=1.0",
      "process.job_box.length_mm=4.0",
      "process.measure.region_y_mm=[1.5, 3.5]",
      "process.measure.bond_sample_length_mm=1.0",
      "process.sand.charge_mg=3.5",
      "process.timing.settle_before_first_pass_s=0.008",
      "process.timing.prefeed_s=0.005"};
  return list;
}

}  // namespace recoat::sim
