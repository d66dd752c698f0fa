// The real-time predictor: the window DEM (window_dem.hpp) behind a fidelity ladder.
//
// Rungs, cheapest first (predictor.hpp, Fidelity):
//  - fitted: the calibration's fast tier, microseconds, no particles;
//  - window_dem: the reduced-order DEM at this predictor's WindowSettings, its raw porosity
//    mapped through the calibration (offset + scale) when one is loaded; with window_runs K > 1
//    the mean of up to K runs of seeds seed .. seed + K - 1 (as many as the deadline allows and
//    the calibration has a map for), mapped by the calibration's map for K-run means (the same
//    curve as one run's in a file fitted since 2026-12-22, with its own scatter). Each seed
//    is its own window with its own previous layer; one that sits a layer out takes the first
//    one's deposit.
//    With `pool_earlier_layers` the mean also takes the window runs of this job's latest layers
//    whose commands were exactly these (up to kMaxWindowRuns runs in all, newest first): a
//    printed layer's porosity over a 1.8 m pass is its commands' steady state, the window's
//    scatter is its own sampling noise, so the runs of a stretch of like layers are samples of
//    one answer (docs/accuracy.md, "Pooling like layers"). The first layer after a change of
//    commands has only its own runs.
// Before it starts, the ladder estimates the window's cost from the particle-steps it needs and
// the rate measured on earlier calls (and at construction); if that does not fit in the
// deadline it answers from the fitted tier and says why. The window itself stops at the
// deadline: with at least one measured bin it returns that (with its larger uncertainty),
// otherwise the fitted tier. Without a calibration and without time, it returns Fidelity::none
// with deadline_met = true and the reason: it never overruns silently.
//
// Firmware rules: memory reserved at construction; predict() does not allocate or throw.
#pragma once

#include "firmware_model/calibration.hpp"
#include "firmware_model/window_dem.hpp"

#include <array>
#include <vector>

namespace recoat::firmware {

class RealtimePredictor final : public Predictor {
 public:
  // `calibration.valid == false` is allowed: the window then reports its raw porosity and
  // there is no fitted tier. A calibration for other settings or another model version is the
  // caller's to refuse (sim/calibration/calibration_file.hpp does, at load).
  // `window_runs` (1 .. kMaxWindowRuns) windows are reserved here, one per seed.
  RealtimePredictor(const WindowSettings& settings, const Calibration& calibration,
                    const SandAndMachine& sand = {}, int window_runs = 1, bool pool_earlier_layers = false);

  Prediction predict(const LayerCommands& commands, double deadline_s) override;
  void reset_job() override {
    window_.reset_job();
    for (WindowDem& w : extra_windows_) w.reset_job();
    earlier_count_ = 0;
  }
  int window_runs() const { return 1 + int(extra_windows_.size()); }
  const char* name() const override { return "realtime"; }

  // The raw window run (no calibration map, no ladder), for calibration and `recoat pareto`.
  WindowResult run_window(const LayerCommands& commands, double silica_rolling_friction, double deadline_s);

  // The fitted tier on its own.
  Prediction predict_fitted(const LayerCommands& commands) const;

  const Calibration& calibration() const { return calibration_; }
  // Seconds per unit of WindowDem::estimated_particle_steps, as measured so far (the ladder's
  // cost model: estimated work x this).
  double seconds_per_particle_step() const { return seconds_per_particle_step_; }

 private:
  Calibration calibration_;
  WindowDem window_;                     // seed: the one-run answer
  std::vector<WindowDem> extra_windows_;  // seeds + 1 .. + window_runs - 1
  double seconds_per_particle_step_ = 2e-7;
  // This job's latest whole window runs, for pooling like layers: a ring, newest at
  // earlier_next_ - 1. Fixed size, copied by value (no allocation).
  struct EarlierRun {
    LayerCommands commands;
    WindowResult result;
  };
  bool pool_earlier_layers_ = false;
  std::array<EarlierRun, kMaxWindowRuns - 1> earlier_{};
  int earlier_count_ = 0, earlier_next_ = 0;
};

// Whether two layers' commands are the same but for the layer number (exactly: the controller
// sends its recipe's numbers, and a layer that differs at all is not pooled).
bool same_commands_but_layer(const LayerCommands& a, const LayerCommands& b);

}  // namespace recoat::firmware
