// The full engine behind the Predictor interface (sim/process/full_engine_predictor.hpp): bad
// commands are refused with check_commands' message before anything runs, a scene the engine
// refuses is an engine_failed value (not an exception), the commands reach the scene as the
// overrides the header says (length-weighted means over segments), and a short run gives the same
// porosity, to the bit, as run_recoating on those overrides.
//
// The run is kept small for the test suite with extra overrides (the small strip of
// recoating_run_test.cpp, and commands of ceramsite spheres only: silica clumps have smaller
// element spheres and so a 2.2x smaller time step). One predictor run and one direct run.
#include "sim/process/full_engine_predictor.hpp"
#include "sim/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace recoat;
using namespace recoat::sim;

namespace {

std::vector<std::string> small_job() {
  return {"process.strip_width_mm=0.9",
          "process.job_box.length_mm=3.0",
          "process.measure.region_y_mm=[1.0, 2.5]",
          "process.sand.charge_mg=2.5",
          "process.recoater.return_speed_mm_s=600",
          "process.recoater.acceleration_m_s2=40",
          "process.timing.settle_after_last_pass_s=0.03"};
}

firmware::LayerCommands spheres_only(double speed_mm_s) {
  firmware::LayerCommands c;
  c.silica_mass_fraction = 0.0;
  c.thickness_mm = 0.28;
  c.segments[0] = {3.0, speed_mm_s, 100.0, 0.05};
  return c;
}

bool has_override(const std::vector<std::string>& list, const std::string& o) {
  return std::find(list.begin(), list.end(), o) != list.end();
}

}  // namespace

TEST_CASE("A speed below the command range is refused with check_commands' message, nothing run", "[predictor]") {
  FullEnginePredictor dut({.seeds = 1, .threads = 1, .extra_overrides = small_job(), .log = {}});
  const firmware::Prediction p = dut.predict(spheres_only(5.0), 1e9);
  CHECK(p.error == firmware::PredictError::invalid_commands);
  CHECK(p.fidelity == firmware::Fidelity::none);
  CHECK(std::string(p.message.data()) == "segment 0: speed_mm_s = 5 is outside 10 .. 1000");
  CHECK(dut.last_runs().empty());

  firmware::LayerCommands nan_thickness = spheres_only(160);
  nan_thickness.thickness_mm = std::nan("");
  const firmware::Prediction q = dut.predict(nan_thickness, 1e9);
  CHECK(q.error == firmware::PredictError::invalid_commands);
  CHECK(std::string(q.message.data()).find("thickness_mm = nan is not finite") != std::string::npos);
}

TEST_CASE("A scene the engine refuses is an engine_failed value carrying the reason", "[predictor]") {
  FullEnginePredictor dut({.seeds = 1, .threads = 1, .extra_overrides = {"process.sand.charge_mg=-1"}, .log = {}});
  firmware::Prediction p;
  REQUIRE_NOTHROW(p = dut.predict(spheres_only(160), 1e9));
  CHECK(p.error == firmware::PredictError::engine_failed);
  CHECK(p.fidelity == firmware::Fidelity::none);
  CHECK(std::string(p.message.data()).find("charge_mg") != std::string::npos);
}

TEST_CASE("Commands reach the scene as overrides: several segments at their length-weighted means", "[predictor]") {
  FullEnginePredictor dut;
  firmware::LayerCommands c;
  c.thickness_mm = 0.31;
  c.silica_mass_fraction = 0.4;
  c.substrate = firmware::Substrate::previous_layer;
  c.segment_count = 2;
  c.segments[0] = {30.0, 100.0, 50.0, 0.02};
  c.segments[1] = {10.0, 200.0, 150.0, 0.10};
  const std::vector<std::string> o = dut.overrides_for(c);
  CHECK(has_override(o, "process.recoater.speed_mm_s=125"));    // (30*100 + 10*200) / 40
  CHECK(has_override(o, "process.vibration.frequency_Hz=75"));  // (30*50 + 10*150) / 40
  CHECK(has_override(o, "process.vibration.amplitude_mm=0.04"));
  CHECK(has_override(o, "process.layer_thickness_mm=0.31"));
  CHECK(has_override(o, "process.sand.silica_mass_fraction=0.4"));
  CHECK(has_override(o, "process.layers=2"));  // previous_layer: two layers, the second reported
  CHECK(has_override(o, "process.measure.bonds=false"));
  // The overrides make a valid scene with those values.
  const Scene s = default_scene(o);
  REQUIRE(s.process);
  CHECK(s.process->recoater.speed_m_s == Approx(0.125));
  CHECK(s.process->layers == 2);
}

TEST_CASE("A short full-engine prediction is the porosity run_recoating gives on the same overrides", "[predictor][slow]") {
  FullEnginePredictor dut({.seeds = 1, .threads = 1, .extra_overrides = small_job(), .log = {}});
  const firmware::LayerCommands c = spheres_only(160);
  // A deadline of zero: the engine cannot stop early, so it runs to completion and says so.
  const firmware::Prediction p = dut.predict(c, 0.0);
  INFO(p.message.data());
  REQUIRE(p.error == firmware::PredictError::none);
  CHECK(p.fidelity == firmware::Fidelity::full_engine);
  CHECK(p.porosity > 0.0);
  CHECK(p.porosity < 1.0);
  CHECK(p.porosity_sd == 0.0);  // one seed
  CHECK_FALSE(p.deadline_met);
  CHECK(p.compute_s > 0.0);
  CHECK(std::string(p.message.data()).find("ran to completion") != std::string::npos);
  // The profile is the run's y cells (the reference job's 16 of 0.25 mm, as many as a
  // Prediction holds), whose mean over equal cells is the region's porosity.
  REQUIRE(p.profile_cells == 16);
  double mean = 0;
  for (int i = 0; i < p.profile_cells; ++i) {
    CHECK(p.profile[std::size_t(i)] >= 0.0);
    CHECK(p.profile[std::size_t(i)] <= 1.0);
    mean += p.profile[std::size_t(i)] / p.profile_cells;
  }
  CHECK(mean == Approx(p.porosity).margin(1e-9));

  // The same job run directly: the scene's own seed (1) is the first seed.
  std::vector<std::string> o = dut.overrides_for(c);
  o.push_back("scene.seed=1");
  const RecoatingResult direct = run_recoating(default_scene(o));
  REQUIRE(direct.layers.size() == 1);
  CHECK(p.porosity == direct.layers[0].porosity);  // bit-identical
  REQUIRE(dut.last_runs().size() == 1);
  CHECK(dut.last_runs()[0].mass.on_bed_kg == direct.mass.on_bed_kg);
}
