// Fitting a Calibration (calibration.hpp) to full-engine results: what `recoat calibrate` does
// once it has run the full engine over its design of experiments.
//
// Not firmware: runs once, offline, and allocates freely.
#pragma once

#include "firmware_model/calibration.hpp"
#include "firmware_model/window_dem.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace recoat::firmware {

// One full-engine result: the commands and the porosity the engine gave (mean over seeds).
struct CalibrationPoint {
  LayerCommands commands;
  double porosity = 0;
  double porosity_sd = 0;  // seed-to-seed sd of the full engine (0 with one seed)
  int seeds = 1;
};

// Bootstrap resamples of the points for CalibrationFitReport::choice_bootstrap_share.
inline constexpr int kChoiceResamples = 2000;

struct CalibrationFitReport {
  // Per candidate silica rolling friction: the residual sd of the window map it gave.
  // Per candidate: one run's residual sd under its single-run map, and the residual sd of its
  // seed means under their own map (the choice).
  std::vector<double> rolling_candidates, residual_sd, seed_mean_residual_sd;
  // Per candidate: the share of kChoiceResamples bootstrap resamples of the points (drawn with
  // replacement, each candidate's seed-mean map refitted on them) in which it would have been
  // chosen. How firmly the points decide the choice: a near-tie shows as shares split between
  // candidates. Empty with one candidate.
  std::vector<double> choice_bootstrap_share;
  // Per point, at the chosen rolling friction: each window seed's raw porosity, their mean, the
  // mean mapped, and the fitted tier.
  std::vector<std::vector<double>> window_raw_runs;
  std::vector<double> window_raw, window_mapped, fitted;
  // At the chosen rolling friction, per first-layer point and seed (up to kSubstrateRiseSeeds):
  // the raw porosity of the next like layer less that of the first.
  std::vector<double> substrate_rise_raw;
  // The map scale that turned their mean into the offset (the curve's, window_scale).
  double substrate_rise_map_scale = 0;
  double window_seconds = 0;  // wall time of all window runs
};

// The choice's bootstrap (Efron & Tibshirani, An Introduction to the Bootstrap, 1993, ch. 6):
// `resamples` times, the points are drawn with replacement, each candidate's seed means (one per
// point, seed_means[candidate](point)) are mapped onto the engine's y by least squares, and the
// candidate with the smallest residual sd (n - 2) is counted. Returns each candidate's share.
std::vector<double> choice_bootstrap_share(const std::vector<Eigen::VectorXd>& seed_means, const Eigen::VectorXd& y,
                                           int resamples);

// The layers a point stands on, to run before it (oldest first): none for a first layer; for a
// point of layer K > 0 on previous_layer, layers 0 .. K - 1 of the same commands, layer 0 on the
// rough floor, as the full engine's multi-layer run of one set of commands lays them (its layer
// K measured). So a point on a previous layer is compared with a window that laid the same
// layers beneath it, not with a first layer.
std::vector<LayerCommands> layers_beneath(const LayerCommands& point);

// A point's window run: the layers beneath it, then the point itself, by `run` (LayerCommands ->
// WindowResult, a fresh job's window). The fit and `recoat calibrate`'s held-out report both
// measure a point so. On a failure, the failed layer's result and which layer it was.
struct PointWindowRun {
  WindowResult result;
  bool beneath_failed = false;  // result is that of layer `failed_layer` beneath the point
  std::uint32_t failed_layer = 0;
  std::string where() const {
    return beneath_failed ? " (layer " + std::to_string(failed_layer) + " beneath it)" : std::string();
  }
};
template <class Run>
PointWindowRun run_point_window(const LayerCommands& point, Run&& run) {
  PointWindowRun r;
  for (const LayerCommands& below : layers_beneath(point)) {
    r.result = run(below);
    if (r.result.error != PredictError::none) {
      r.beneath_failed = true;
      r.failed_layer = below.layer;
      return r;
    }
  }
  r.result = run(point);
  return r;
}

// Window seeds per point that also lay a second like layer, for the fitted tier's substrate
// offset (Calibration::fitted_previous_layer_offset). 8 x 13 grid points give the mean rise to
// about 0.2-0.25 pp (one rise scatters 2.1-2.8 pp in the calibrations of 2026-12-20); more seeds
// would only lengthen the calibration.
inline constexpr int kSubstrateRiseSeeds = 8;

// The window seeds a fit runs at every point: settings.seed, settings.seed + 1, ... The
// predictor answers with settings.seed alone.
WindowSettings window_seed_settings(const WindowSettings& settings, int k);

// Fits the fast tier (linear least squares on fit_basis) and the window map: for each candidate
// silica rolling friction runs the window at every point (after the layers beneath it) with
// `window_seeds` seeds, fits offset + scale by least squares of the points' engine porosities
// on their window seed means (the calibration curve), and keeps the candidate whose curve comes
// closest to the engine (the stand-in's systematic error; model version 5, before it the single
// runs' residual). One run and a mean of K runs go through that one curve, so that an answer
// off the grid is not pulled toward the grid's mean; the curve's scatter of single runs is
// window_residual_sd, that of K-run means their MeanMap's residual_sd (K up to kMaxWindowRuns,
// with window_seeds >= 2K). More seeds make the curve less noisy, not one run. On its first
// kSubstrateRiseSeeds seeds, each first-layer point also lays the next like layer: the mean rise,
// by the slope of the map for the most runs, is the fitted tier's substrate offset, and the
// tier's least squares takes previous-layer points less it (substrate_rise_seeds 0: no second
// layers, offset 0, for a caller that only wants the window map). Throws std::invalid_argument for fewer
// points than fit terms or fewer than one seed, or a window error (the point is named).
Calibration fit_calibration(const std::vector<CalibrationPoint>& points, const WindowSettings& settings,
                            const SandAndMachine& sand, const std::vector<double>& rolling_candidates,
                            CalibrationFitReport* report = nullptr, int window_seeds = 1,
                            int substrate_rise_seeds = kSubstrateRiseSeeds);

}  // namespace recoat::firmware
