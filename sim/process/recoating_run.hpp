// A whole recoating job in the full engine: the built scene's job box, hopper and scraper run
// layer after layer (platform drop, pass at the speed profile with the hopper vibrating, settle,
// measure, bond and shear-test the layer, refill, return), and what each layer came out as.
//
// This is what `recoat run` and every point of `recoat sweep` call; it owns no I/O except the
// optional ParaView/CSV output the scene asks for and the log/progress callbacks.
#pragma once

#include "sim/analysis/layer_metrics.hpp"
#include "sim/scene/scene.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace recoat::sim {

// Where the sand went, kg. charged = in_hopper + on_bed + swept_past_end + elsewhere, to within
// rounding; `elsewhere` is sand in flight or in front of the blade at the moment of accounting.
struct MassAccount {
  double charged_kg = 0;          // everything put into the hopper (first charge + refills)
  double left_hopper_kg = 0;      // charged - still in the hopper
  double in_hopper_kg = 0;
  double on_bed_kg = 0;           // inside the job box, below the scraper's lower edge
  double swept_past_end_kg = 0;   // pushed over the job box's end wall (left the domain)
  double elsewhere_kg = 0;
  double largest_grain_kg = 0;    // the tolerance "to one particle"
  std::uint64_t charged_bodies = 0;
};

struct RecoatingRunOptions {
  bool write_output = false;                         // ParaView/CSV as the scene's [output] says
  std::string output_directory;                      // overrides the scene's if not empty
  std::function<void(const std::string&)> log;       // one line per event (may be empty)
  std::function<void(double fraction_done)> progress;  // 0..1 of simulated time (may be empty)
  int threads = 1;
};

struct RecoatingResult {
  std::vector<LayerMetrics> layers;
  MassAccount mass;
  std::uint64_t steps = 0;
  double simulated_time_s = 0;
  double wall_time_s = 0;
  double time_step_s = 0;
  std::size_t peak_bodies = 0;
  std::uint64_t neighbour_builds = 0;
  double first_charge_kg = 0;                        // poured before the first pass (asked: process.sand.charge_mg)
  std::vector<std::string> log;                      // what was chosen and why
  // What the run did other than asked, each also in the log as "warning: ...": a first charge
  // short by more than 1 % (or a grain) of process.sand.charge_mg; a hopper holding under 5 % of
  // its charge (or three of the largest grains) while the blade is over the bed (once per layer,
  // naming the layer, the time and the blade's place).
  std::vector<std::string> warnings;
};

// Throws SceneError for a scene whose [process] section is missing or inconsistent (among them a
// charge that even full batches cannot pour before the first pass), and
// std::runtime_error for an engine failure (divergence), naming the layer and time.
RecoatingResult run_recoating(const Scene& scene, const RecoatingRunOptions& options = {});

}  // namespace recoat::sim
