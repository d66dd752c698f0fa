// A sweep point's full-engine porosity as `recoat calibrate` reads it from a sweep.json: the mean,
// sample sd and count over every seed the point finished (`porosity_values`), not the sweep's
// Grubbs-screened `porosity_mean`.
//
// Why not the screened mean: the window DEM's runs are not screened, and one real-time answer is
// compared with what the process gives on average. The engine's seeds scatter with a loose tail
// (pooled skew +0.5 over the shipped design, 160 runs: the measured region holds a few dozen
// grains, and now and then a stretch is laid sparse), so Grubbs' test dropped one loose seed at 3
// of the 17 points and none elsewhere: a bias of about 1 pp toward dense at those points only
// (docs/accuracy.md, "The engine's loose seeds"). The screen stays what `recoat sweep` reports.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace recoat::cli {

struct PointPorosity {
  double mean = 0;
  double sd = 0;   // sample sd (n - 1); 0 with one seed
  int seeds = 0;   // values in the mean
};

// From `porosity_values` when the point has it; a sweep.json written before that key existed is
// read from `porosity_mean`, `porosity_sd` (0 if null) and `kept_seeds`. Throws
// std::invalid_argument naming `where` when `porosity_values` holds something other than numbers,
// or neither key gives a number.
PointPorosity point_porosity_all_seeds(const nlohmann::json& point, const std::string& where);

}  // namespace recoat::cli
