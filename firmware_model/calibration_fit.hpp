// Fitting a Calibration (calibration.hpp) to full-engine results: what `recoat calibrate` does
// once it has run the full engine over its design of experiments.
//
// Not firmware: runs once, offline, and allocates freely.
#pragma once

#include "firmware_model/calibration.hpp"
#include "firmware_model/window_dem.hpp"

#include <vector>

namespace recoat::firmware {

// One full-engine result: the commands and the porosity the engine gave (mean over seeds).
struct CalibrationPoint {
  LayerCommands commands;
  double porosity = 0;
  double porosity_sd = 0;  // seed-to-seed sd of the full engine (0 with one seed)
  int seeds = 1;
};

struct CalibrationFitReport {
  // Per candidate silica rolling friction: the residual sd of the window map it gave.
  std::vector<double> rolling_candidates, residual_sd;
  // Per point: the raw window porosity at the chosen rolling friction, and the mapped one.
  std::vector<double> window_raw, window_mapped, fitted;
  double window_seconds = 0;  // wall time of all window runs
};

// Fits the fast tier (linear least squares on fit_basis) and the window map: for each candidate
// silica rolling friction runs the window at every point, fits offset + scale by least squares,
// and keeps the candidate with the smallest residual. Throws std::invalid_argument for fewer
// points than fit terms, or a window error (the point is named).
Calibration fit_calibration(const std::vector<CalibrationPoint>& points, const WindowSettings& settings,
                            const SandAndMachine& sand, const std::vector<double>& rolling_candidates,
                            CalibrationFitReport* report = nullptr);

}  // namespace recoat::firmware
