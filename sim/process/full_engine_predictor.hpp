// The full DEM engine behind the Predictor interface (firmware_model/predictor.hpp), so that the
// bridge, `recoat calibrate` and `recoat pareto` can ask it the same question as the real-time
// core and compare the answers.
//
// A prediction is a full-engine recoating run (sim/process/recoating_run.hpp) of the built-in
// default scene, shortened to the full-engine reference job (sim/scene/reference_job.hpp: a 1 mm
// strip over an 8 mm job box open at its end, measured over y = 3.5 .. 7.5 mm, the binder-bond
// shear test off, since it does not enter porosity), and the layer's commands as scene overrides:
//  - thickness_mm -> process.layer_thickness_mm; silica_mass_fraction ->
//    process.sand.silica_mass_fraction;
//  - speed, vibration frequency and amplitude -> process.recoater.speed_mm_s,
//    process.vibration.frequency_Hz / amplitude_mm, each the pass-length-weighted mean over the
//    segments. The full engine's pass has one cruise speed and one vibration setting (its speed
//    profile is accelerate, cruise, stop), so a layer of several segments is run at their
//    means: segment-by-segment changes are not resolved by this predictor;
//  - Substrate::rough_floor runs one layer on the rough floor; Substrate::previous_layer runs two
//    layers with the same commands and reports the second. The engine keeps no state between
//    calls (each prediction is a fresh job), so reset_job() has nothing to forget.
// With several seeds (scene.seed = the scene's seed + k, k = 0 .. seeds-1, as `recoat sweep`
// numbers them) the porosity is the mean and porosity_sd the sample sd over seeds (0 for one).
// The profile is the layer's porosity_profile over the measuring region's y cells
// (process.measure.profile_cells: 10 in the default scene), i.e. along the measured 2 mm of the
// pass, not the whole pass; more cells than firmware::kProfileCells are averaged down to it.
//
// The run cannot stop early: predict() always runs to completion. When that takes longer than
// the deadline it still returns the full answer, with deadline_met = false and a message saying
// by how much it overran. Errors are values, as the interface asks: commands out of range give
// PredictError::invalid_commands with check_commands' message; an exception from the scene or
// the engine (a rejected override, divergence) gives PredictError::engine_failed with its
// message (cut to the 95 characters the message holds); predict() does not throw.
//
// Not firmware: it allocates, runs for minutes, and is meant for offline use.
#pragma once

#include "firmware_model/predictor.hpp"
#include "sim/process/recoating_run.hpp"

#include <functional>
#include <string>
#include <vector>

namespace recoat::sim {

struct FullEngineOptions {
  int seeds = 1;    // runs per prediction (>= 1)
  int threads = 1;  // engine threads per run
  // Applied after the short default, bonds off and the commands: a caller (a test) can shrink the
  // job further (a smaller charge, a narrower strip) or change any other scene key.
  std::vector<std::string> extra_overrides;
  std::function<void(const std::string&)> log;  // the engine's log lines (may be empty)
};

class FullEnginePredictor final : public firmware::Predictor {
 public:
  // Throws std::invalid_argument for seeds < 1 or threads < 1.
  explicit FullEnginePredictor(FullEngineOptions options = {});

  firmware::Prediction predict(const firmware::LayerCommands& commands, double deadline_s) override;
  void reset_job() override {}  // every prediction is a fresh job (see above)
  const char* name() const override { return "full_engine"; }

  // The scene overrides one prediction runs with, in order: the reference job, the commands,
  // the extra overrides. The seed is not among them: run k sets scene.seed to the
  // scene's seed + k on top. Commands are assumed valid (check_commands).
  std::vector<std::string> overrides_for(const firmware::LayerCommands& commands) const;

  // The full results of the last predict()'s runs, one per seed (empty after an error).
  const std::vector<RecoatingResult>& last_runs() const { return last_runs_; }

 private:
  FullEngineOptions options_;
  std::vector<RecoatingResult> last_runs_;
};

}  // namespace recoat::sim
