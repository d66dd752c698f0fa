// The fidelity ladder over the window DEM (realtime_predictor.hpp).
#include "firmware_model/realtime_predictor.hpp"

#include "firmware_model/calibration_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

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

bool same_commands_but_layer(const LayerCommands& a, const LayerCommands& b) {
  if (a.thickness_mm != b.thickness_mm || a.silica_mass_fraction != b.silica_mass_fraction ||
      a.substrate != b.substrate || a.segment_count != b.segment_count)
    return false;
  for (int s = 0; s < a.segment_count; ++s) {
    const CommandSegment &x = a.segments[std::size_t(s)], &y = b.segments[std::size_t(s)];
    if (x.length_mm != y.length_mm || x.speed_mm_s != y.speed_mm_s || x.frequency_Hz != y.frequency_Hz ||
        x.amplitude_mm != y.amplitude_mm)
      return false;
  }
  return true;
}

RealtimePredictor::RealtimePredictor(const WindowSettings& settings, const Calibration& calibration,
                                     const SandAndMachine& sand, int window_runs, bool pool_earlier_layers)
    : calibration_(calibration), window_(sand, settings), pool_earlier_layers_(pool_earlier_layers) {
  if (window_runs < 1 || window_runs > kMaxWindowRuns)
    throw std::invalid_argument("window_runs = " + std::to_string(window_runs) + " is outside 1 .. " +
                                std::to_string(kMaxWindowRuns));
  extra_windows_.reserve(std::size_t(window_runs - 1));
  // The seeds the calibration's maps were fitted on (calibration_fit.hpp).
  for (int k = 1; k < window_runs; ++k) extra_windows_.emplace_back(sand, window_seed_settings(settings, k));
  // Measure the rate once at construction (a short run, not within any deadline), so the
  // first prediction's cost estimate is from this machine.
  LayerCommands probe;
  probe.segments[0] = {1.0, 200.0, 100.0, 0.05};
  const auto t0 = Clock::now();
  const WindowResult r = window_.run(probe, calibration_.silica_rolling_friction, t0 + std::chrono::seconds(30), true);
  // The cost model's unit is the window's own estimate of the work, so the ratio learnt here
  // also absorbs that estimate's bias.
  if (r.particle_steps > 0) seconds_per_particle_step_ = seconds_since(t0) / window_.estimated_particle_steps(probe, true);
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
  // A layer on a previous layer lies looser than one on the floor (calibration.hpp), by the
  // commands alone: a layer the controller calls previous_layer is one, laid here or not.
  const double substrate =
      c.substrate == Substrate::previous_layer ? calibration_.fitted_previous_layer_offset : 0.0;
  // The same fit per segment for the profile; the layer's value from the weighted basis.
  double porosity = substrate;
  for (int k = 0; k < kFitTerms; ++k) porosity += calibration_.fitted_coefficients[k] * phi[k];
  std::array<double, kMaxSegments> seg{};
  for (int s = 0; s < c.segment_count; ++s) {
    LayerCommands one = c;
    one.segment_count = 1;
    one.segments[0] = c.segments[s];
    const auto ps = fit_basis(one);
    seg[s] = substrate;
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

  // A cold layer (no pile carried: a job's first, a new mix) settles its pile over
  // cold_warmup_mm; when that does not fit, the rung below it warms up as a warm layer does and
  // says so: its pile is short of the steady state, but it leaves one for the next layer.
  double planned_s = window_.estimated_particle_steps(c) * seconds_per_particle_step_;
  bool short_cold = false;
  if (deadline_s > 0 && planned_s > kPlanFraction * deadline_s && !window_.will_carry_pile(c)) {
    const double short_s = window_.estimated_particle_steps(c, true) * seconds_per_particle_step_;
    if (short_s < planned_s) {
      planned_s = short_s;
      short_cold = true;
    }
  }
  if (!(deadline_s > 0) || planned_s > kPlanFraction * deadline_s) return fall_back("deadline too short for the window DEM");

  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s * 0.95));
  const WindowResult r = window_.run(c, calibration_.silica_rolling_friction, deadline, short_cold);
  const double used = seconds_since(t0);
  if (r.particle_steps > 1000 && !r.stopped_at_deadline) {
    // Learn the rate, damped (the half step keeps one noisy call from swinging the ladder).
    const double rate = used / window_.estimated_particle_steps(c, short_cold);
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

  // More seeds, while the plan fits the deadline and the calibration has a map for their mean.
  // Only whole runs count (a run stopped at the deadline is dropped).
  const int wanted = r.stopped_at_deadline ? 1 : calibration_.usable_runs(window_runs());
  std::array<WindowResult, kMaxWindowRuns> done;
  done[0] = r;
  int runs = 1;
  for (int k = 1; k < wanted; ++k) {
    if (seconds_since(t0) + planned_s > kPlanFraction * deadline_s) break;
    WindowDem& w = extra_windows_[std::size_t(k - 1)];
    const WindowResult rk = w.run(c, calibration_.silica_rolling_friction, deadline, short_cold);
    if (rk.error != PredictError::none || rk.stopped_at_deadline || rk.bins == 0) break;
    done[std::size_t(runs++)] = rk;
  }
  // A window that sat this layer out, or whose run did not count, goes on from the first one's
  // layer.
  for (int k = runs; k < window_runs(); ++k) extra_windows_[std::size_t(k - 1)].adopt_deposit(window_);
  // The runs averaged: this layer's, then (pooling) earlier like layers', newest first. A run
  // stopped at the deadline is neither pooled nor kept.
  std::array<const WindowResult*, kMaxWindowRuns> use{};
  int used_runs = 0;
  for (int k = 0; k < runs; ++k) use[std::size_t(used_runs++)] = &done[std::size_t(k)];
  const int own_runs = runs;
  if (pool_earlier_layers_ && !r.stopped_at_deadline)
    for (int k = 1; k <= earlier_count_ && used_runs < kMaxWindowRuns; ++k) {
      const EarlierRun& e = earlier_[std::size_t((earlier_next_ - k + 2 * int(earlier_.size())) % int(earlier_.size()))];
      if (same_commands_but_layer(e.commands, c)) use[std::size_t(used_runs++)] = &e.result;
    }
  // The map is for exactly this many runs; with none for them, the most runs that have one.
  runs = calibration_.usable_runs(used_runs);
  const int pooled_runs = std::max(0, runs - own_runs);
  double raw_sum = 0, se2_sum = 0;
  std::array<double, kMaxSegments> seg_sum{};
  std::array<int, kMaxSegments> seg_runs{};
  for (int k = 0; k < runs; ++k) {
    const WindowResult& w = *use[std::size_t(k)];
    raw_sum += w.porosity;
    se2_sum += w.porosity_se * w.porosity_se;
    for (int s = 0; s < c.segment_count; ++s)
      if (w.segment_bins[s] > 0) {
        seg_sum[s] += w.segment_porosity[s];
        ++seg_runs[s];
      }
  }

  p.porosity = calibration_.map_window_mean(raw_sum / runs, runs);
  const Calibration::MeanMap map = calibration_.map_for(runs);
  const double se = std::abs(map.scale) * std::sqrt(se2_sum) / runs;
  p.porosity_sd = std::sqrt(se * se + map.residual_sd * map.residual_sd);
  std::array<double, kMaxSegments> seg{};
  for (int s = 0; s < c.segment_count; ++s)
    seg[s] = seg_runs[s] > 0 ? calibration_.map_window_mean(seg_sum[s] / seg_runs[s], runs) : p.porosity;
  fill_profile(c, seg, p);
  p.fidelity = Fidelity::window_dem;
  p.window_runs = runs;
  p.window_runs_from_earlier_layers = pooled_runs;
  p.window_warm_start = r.warm_start;
  // Keep this layer's whole runs for the layers after it (after the mean: not pooled with itself).
  if (pool_earlier_layers_ && !r.stopped_at_deadline)
    for (int k = 0; k < own_runs; ++k) {
      EarlierRun& e = earlier_[std::size_t(earlier_next_)];
      e.commands = c;
      e.result = done[std::size_t(k)];
      earlier_next_ = (earlier_next_ + 1) % int(earlier_.size());
      earlier_count_ = std::min(earlier_count_ + 1, int(earlier_.size()));
    }
  if (r.stopped_at_deadline)
    std::snprintf(p.message.data(), p.message.size(), "stopped at the deadline: %d bins measured", r.bins);
  else if (r.short_cold_start)
    set_message(p, "cold start, short warm-up (deadline): the pile short of its steady state");
  else if (!calibration_.valid)
    set_message(p, "uncalibrated: raw window porosity");
  else if (pooled_runs > 0)
    std::snprintf(p.message.data(), p.message.size(), "mean of %d window runs: %d this layer's, %d of earlier like layers",
                  runs, runs - pooled_runs, pooled_runs);
  else if (runs < window_runs())
    std::snprintf(p.message.data(), p.message.size(), "%d of %d window runs averaged (deadline or calibration)",
                  runs, window_runs());
  return finish(p);
}

}  // namespace recoat::firmware
