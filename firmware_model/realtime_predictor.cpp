// The fidelity ladder over the window DEM (realtime_predictor.hpp).
#include "firmware_model/realtime_predictor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace recoat::firmware {
namespace {

using Clock = std::chrono::steady_clock;

// Fraction of the deadline the window may plan to use: the rest covers the cost model's error
// and the return (a rate measured on one call can be off by the machine's noise, ~10 % here).
constexpr double kPlanFraction = 0.7;

void set_message(Prediction& p, const char* text) { std::snprintf(p.message.data(), p.message.size(), "%s", text); }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The profile along the pass: each cell takes the porosity of the segment its centre lies in.
void fill_profile(const LayerCommands& c, const std::array<double, kMaxSegments>& segment_porosity, Prediction& p) {
  const double L = c.pass_length_mm();
  p.profile_cells = kProfileCells;
  for (int k = 0; k < kProfileCells; ++k) {
    const double y = (k + 0.5) * L / kProfileCells;
    double start = 0;
    int s = 0;
    while (s < c.segment_count - 1 && y > start + c.segments[s].length_mm) start += c.segments[s++].length_mm;
    p.profile[k] = segment_porosity[s];
  }
}

}  // namespace

RealtimePredictor::RealtimePredictor(const WindowSettings& settings, const Calibration& calibration,
                                     const SandAndMachine& sand)
    : calibration_(calibration), window_(sand, settings) {
  // Measure the rate once at construction (a short run, not within any deadline), so the
  // first prediction's cost estimate is from this machine.
  LayerCommands probe;
  probe.segments[0] = {1.0, 200.0, 100.0, 0.05};
  const auto t0 = Clock::now();
  const WindowResult r = window_.run(probe, calibration_.silica_rolling_friction, t0 + std::chrono::seconds(30));
  // The cost model's unit is the window's own estimate of the work, so the ratio learnt here
  // also absorbs that estimate's bias.
  if (r.particle_steps > 0) seconds_per_particle_step_ = seconds_since(t0) / window_.estimated_particle_steps(probe);
  window_.reset_job();
}

WindowResult RealtimePredictor::run_window(const LayerCommands& c, double silica_rolling_friction, double deadline_s) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s));
  return window_.run(c, silica_rolling_friction, deadline);
}

Prediction RealtimePredictor::predict_fitted(const LayerCommands& c) const {
  Prediction p;
  if (!calibration_.valid) {
    p.error = PredictError::not_calibrated;
    set_message(p, "no calibration loaded: the fitted tier is not available");
    return p;
  }
  const auto phi = fit_basis(c);
  // The same fit per segment for the profile; the layer's value from the weighted basis.
  double porosity = 0;
  for (int k = 0; k < kFitTerms; ++k) porosity += calibration_.fitted_coefficients[k] * phi[k];
  std::array<double, kMaxSegments> seg{};
  for (int s = 0; s < c.segment_count; ++s) {
    LayerCommands one = c;
    one.segment_count = 1;
    one.segments[0] = c.segments[s];
    const auto ps = fit_basis(one);
    for (int k = 0; k < kFitTerms; ++k) seg[s] += calibration_.fitted_coefficients[k] * ps[k];
  }
  p.porosity = std::clamp(porosity, 0.0, 1.0);
  p.porosity_sd = calibration_.fitted_residual_sd;
  fill_profile(c, seg, p);
  p.fidelity = Fidelity::fitted;
  return p;
}

Prediction RealtimePredictor::predict(const LayerCommands& c, double deadline_s) {
  const auto t0 = Clock::now();
  Prediction p;
  if (!check_commands(c, p.message)) {
    p.error = PredictError::invalid_commands;
    p.compute_s = seconds_since(t0);
    p.deadline_met = p.compute_s <= deadline_s;
    return p;
  }
  auto finish = [&](Prediction out) {
    out.compute_s = seconds_since(t0);
    out.deadline_met = out.compute_s <= deadline_s;
    return out;
  };
  auto fall_back = [&](const char* why) {
    Prediction f = predict_fitted(c);
    if (f.error == PredictError::none) {
      set_message(f, why);
    } else {
      // No fitted tier either: say so, with the reason the window was not used.
      std::snprintf(f.message.data(), f.message.size(), "%s; no calibration for the fitted tier", why);
    }
    return finish(f);
  };

  const double planned_s = window_.estimated_particle_steps(c) * seconds_per_particle_step_;
  if (!(deadline_s > 0) || planned_s > kPlanFraction * deadline_s) return fall_back("deadline too short for the window DEM");

  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s * 0.95));
  const WindowResult r = window_.run(c, calibration_.silica_rolling_friction, deadline);
  const double used = seconds_since(t0);
  if (r.particle_steps > 1000 && !r.stopped_at_deadline) {
    // Learn the rate, damped (the half step keeps one noisy call from swinging the ladder).
    const double rate = used / window_.estimated_particle_steps(c);
    seconds_per_particle_step_ = 0.5 * (seconds_per_particle_step_ + rate);
  }
  if (r.error == PredictError::capacity_exceeded) {
    Prediction e;
    e.error = r.error;
    set_message(e, "window DEM: more spheres or contacts than its capacity");
    return finish(e);
  }
  if (r.error != PredictError::none) return fall_back("window DEM failed (diverged)");
  if (r.bins == 0) return fall_back("deadline reached before the window measured a bin");

  p.porosity = calibration_.map_window(r.porosity);
  const double se = std::abs(calibration_.window_scale_or_one()) * r.porosity_se;
  p.porosity_sd = std::sqrt(se * se + (calibration_.valid ? calibration_.window_residual_sd * calibration_.window_residual_sd : 0.0));
  std::array<double, kMaxSegments> seg{};
  for (int s = 0; s < c.segment_count; ++s)
    seg[s] = r.segment_bins[s] > 0 ? calibration_.map_window(r.segment_porosity[s]) : p.porosity;
  fill_profile(c, seg, p);
  p.fidelity = Fidelity::window_dem;
  if (r.stopped_at_deadline)
    std::snprintf(p.message.data(), p.message.size(), "stopped at the deadline: %d bins measured", r.bins);
  else if (!calibration_.valid)
    set_message(p, "uncalibrated: raw window porosity");
  return finish(p);
}

}  // namespace recoat::firmware
