// The full engine as a Predictor (full_engine_predictor.hpp).
#include "sim/process/full_engine_predictor.hpp"

#include "sim/scene/scene.hpp"
#include "sim/scene/reference_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

namespace recoat::sim {
namespace {

// The shortest decimal text that reads back as the same double (TOML accepts it: "0.1", "160"),
// so an override carries the command to the last bit and stays readable in logs.
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void set_message(firmware::Prediction& p, const std::string& text) {
  const std::size_t n = std::min(text.size(), p.message.size() - 1);
  std::copy_n(text.begin(), n, p.message.begin());
  p.message[n] = '\0';
}

}  // namespace

FullEnginePredictor::FullEnginePredictor(FullEngineOptions options) : options_(std::move(options)) {
  if (options_.seeds < 1)
    throw std::invalid_argument("FullEnginePredictor: seeds must be at least 1, got " + std::to_string(options_.seeds));
  if (options_.threads < 1)
    throw std::invalid_argument("FullEnginePredictor: threads must be at least 1, got " +
                                std::to_string(options_.threads));
}

std::vector<std::string> FullEnginePredictor::overrides_for(const firmware::LayerCommands& c) const {
  // Pass-length-weighted means: the engine's pass has one cruise speed and one vibration.
  double length = 0, speed = 0, frequency = 0, amplitude = 0;
  for (int i = 0; i < c.segment_count; ++i) {
    const firmware::CommandSegment& s = c.segments[std::size_t(i)];
    length += s.length_mm;
    speed += s.length_mm * s.speed_mm_s;
    frequency += s.length_mm * s.frequency_Hz;
    amplitude += s.length_mm * s.amplitude_mm;
  }
  std::vector<std::string> o = reference_job_overrides();
  o.push_back("process.layers=" + std::string(c.substrate == firmware::Substrate::previous_layer ? "2" : "1"));
  o.push_back("process.layer_thickness_mm=" + number_text(c.thickness_mm));
  o.push_back("process.sand.silica_mass_fraction=" + number_text(c.silica_mass_fraction));
  // One segment: its values exactly (a mean of one would round through length * v / length).
  const firmware::CommandSegment& s0 = c.segments[0];
  const bool one = c.segment_count == 1;
  o.push_back("process.recoater.speed_mm_s=" + number_text(one ? s0.speed_mm_s : speed / length));
  o.push_back("process.vibration.frequency_Hz=" + number_text(one ? s0.frequency_Hz : frequency / length));
  o.push_back("process.vibration.amplitude_mm=" + number_text(one ? s0.amplitude_mm : amplitude / length));
  o.insert(o.end(), options_.extra_overrides.begin(), options_.extra_overrides.end());
  return o;
}

firmware::Prediction FullEnginePredictor::predict(const firmware::LayerCommands& commands, double deadline_s) {
  const auto t0 = std::chrono::steady_clock::now();
  firmware::Prediction p;
  last_runs_.clear();
  if (!firmware::check_commands(commands, p.message)) {
    p.error = firmware::PredictError::invalid_commands;
    p.deadline_met = true;
    return p;
  }
  std::vector<RecoatingResult> runs;
  try {
    const std::vector<std::string> overrides = overrides_for(commands);
    const std::uint64_t base_seed = default_scene(overrides).seed;
    RecoatingRunOptions ro;
    ro.threads = options_.threads;
    ro.log = options_.log;
    for (int k = 0; k < options_.seeds; ++k) {
      std::vector<std::string> o = overrides;
      o.push_back("scene.seed=" + std::to_string(base_seed + std::uint64_t(k)));
      RecoatingResult r = run_recoating(default_scene(o), ro);
      const std::size_t want = commands.substrate == firmware::Substrate::previous_layer ? 2 : 1;
      if (r.layers.size() != want)
        throw std::runtime_error("the run measured " + std::to_string(r.layers.size()) + " layers, expected " +
                                 std::to_string(want));
      runs.push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    p.error = firmware::PredictError::engine_failed;
    set_message(p, e.what());
    p.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.deadline_met = p.compute_s <= deadline_s;
    return p;
  }

  // Mean and sample sd over seeds of the reported (last) layer.
  const std::size_t n = runs.size();
  double sum = 0;
  for (const auto& r : runs) sum += r.layers.back().porosity;
  p.porosity = sum / double(n);
  double ss = 0;
  for (const auto& r : runs) ss += (r.layers.back().porosity - p.porosity) * (r.layers.back().porosity - p.porosity);
  p.porosity_sd = n > 1 ? std::sqrt(ss / double(n - 1)) : 0.0;

  // Profile: the run's y cells, averaged over seeds; more cells than fit are averaged down in
  // equal groups of the cells' overlap with each output cell (cells are evenly spaced).
  const std::size_t cells = runs.front().layers.back().porosity_profile.size();
  std::vector<double> mean_profile(cells, 0.0);
  for (const auto& r : runs) {
    const auto& prof = r.layers.back().porosity_profile;
    for (std::size_t i = 0; i < cells && i < prof.size(); ++i) mean_profile[i] += prof[i] / double(n);
  }
  if (cells <= std::size_t(firmware::kProfileCells)) {
    p.profile_cells = int(cells);
    std::copy(mean_profile.begin(), mean_profile.end(), p.profile.begin());
  } else {
    p.profile_cells = firmware::kProfileCells;
    const double ratio = double(cells) / firmware::kProfileCells;  // input cells per output cell
    for (int j = 0; j < firmware::kProfileCells; ++j) {
      const double a = j * ratio, b = (j + 1) * ratio;
      double acc = 0;
      for (std::size_t i = std::size_t(a); i < cells && double(i) < b; ++i)
        acc += mean_profile[i] * (std::min(b, double(i + 1)) - std::max(a, double(i)));
      p.profile[std::size_t(j)] = acc / ratio;
    }
  }

  p.fidelity = firmware::Fidelity::full_engine;
  p.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.deadline_met = p.compute_s <= deadline_s;
  if (!p.deadline_met) {
    char text[96];
    std::snprintf(text, sizeof text, "ran to completion: %.1f s, %.1f s over the %.3g s deadline (cannot stop early)",
                  p.compute_s, p.compute_s - deadline_s, deadline_s);
    set_message(p, text);
  }
  last_runs_ = std::move(runs);
  return p;
}

}  // namespace recoat::sim
