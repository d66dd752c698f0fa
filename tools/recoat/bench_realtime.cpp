// The real-time benchmark (bench_realtime.hpp).
//
// Latency: the window DEM itself (not the fitted tier: the deadline is set out of reach so the
// ladder never steps down) over a job whose layers change speed (120-200 mm/s), vibration and
// thickness, each layer on the one before. p50 and p99 over the layers.
// Margin: the recoating time of a pass divided by the compute time of its prediction, at
// 120, 140, ..., 200 mm/s, worst (smallest) over the speeds, each speed's slowest of 3 repeats;
// full scale is the reference machine's 1.8 m pass, bench scale the 1:10 bench's 180 mm
// (reference README). The window simulates each stretch of commands to its steady state, so
// its cost does not grow with the pass length; the margin does.
#include "tools/recoat/bench_realtime.hpp"

#include "tools/allocation_counter/allocation_counter.hpp"
#include "tools/recoat/realtime_common.hpp"

#include "firmware_model/realtime_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/recoat/percentile.hpp"
#include <vector>

namespace recoat::cli {
namespace {

}  // namespace

nlohmann::json realtime_bench(int layers, bool quiet) {
  const firmware::WindowSettings settings;
  firmware::Calibration cal;
  std::string calibration_note = shipped_calibration_path();
  try {
    cal = load_calibration("", settings);
  } catch (const std::exception& e) {
    calibration_note = std::string("none (") + e.what() + ")";
  }
  firmware::RealtimePredictor predictor(settings, cal);
  const double never = 1e9;

  // A job: speeds cycle over 120..200 mm/s, vibration on/off every 7 layers, thickness 0.26 /
  // 0.28 / 0.30, layer 0 on the rough floor, then each on the last.
  std::vector<double> latency;
  int window_layers = 0;
  firmware::Prediction p;
  long allocations = 0;
  for (int k = 0; k < layers; ++k) {
    firmware::LayerCommands c;
    c.layer = std::uint32_t(k);
    c.substrate = k == 0 ? firmware::Substrate::rough_floor : firmware::Substrate::previous_layer;
    c.thickness_mm = 0.26 + 0.02 * (k % 3);
    const double speed = 120 + 20 * (k % 5);
    const bool vib = (k / 7) % 2 == 0;
    c.segments[0] = {180.0, speed, vib ? 100.0 : 0.0, vib ? 0.05 : 0.0};
    tools::start_counting_allocations();
    p = predictor.predict(c, never);
    allocations += tools::stop_counting_allocations();
    latency.push_back(p.compute_s);
    if (p.fidelity == firmware::Fidelity::window_dem) ++window_layers;
    if (!quiet && (k % 10 == 9 || k + 1 == layers))
      std::printf("realtime: layer %d/%d  %.3f s  porosity %.4f\n", k + 1, layers, p.compute_s, p.porosity);
  }

  // The margin, worst over the speeds.
  double worst_full = 1e300, worst_bench = 1e300;
  nlohmann::json per_speed = nlohmann::json::array();
  for (double speed : {120.0, 140.0, 160.0, 180.0, 200.0}) {
    double slowest = 0;
    for (int r = 0; r < 3; ++r) {
      predictor.reset_job();
      firmware::LayerCommands c;
      c.segments[0] = {180.0, speed, 100.0, 0.05};
      tools::start_counting_allocations();
      p = predictor.predict(c, never);
      allocations += tools::stop_counting_allocations();
      slowest = std::max(slowest, p.compute_s);
    }
    const double full = (1800.0 / speed) / slowest, bench = (180.0 / speed) / slowest;
    worst_full = std::min(worst_full, full);
    worst_bench = std::min(worst_bench, bench);
    per_speed.push_back({{"speed_mm_s", speed}, {"compute_s", slowest}, {"margin_full_scale", full},
                         {"margin_bench_scale", bench}});
    if (!quiet)
      std::printf("realtime: %3.0f mm/s  compute %.3f s  margin %.1f (1.8 m pass), %.2f (180 mm)\n", speed, slowest,
                  full, bench);
  }
  return {{"layers", layers},
          {"window_dem_layers", window_layers},
          {"layer_latency_p50_s", percentile(latency, 0.5)},
          {"layer_latency_p99_s", percentile(latency, 0.99)},
          {"layer_latency_max_s", latency.empty() ? 0.0 : *std::max_element(latency.begin(), latency.end())},
          {"realtime_margin_full_scale", worst_full},
          {"realtime_margin_bench_scale", worst_bench},
          {"margin_per_speed", per_speed},
          {"heap_allocations_in_loop", allocations},
          {"calibration", calibration_note}};
}

}  // namespace recoat::cli
