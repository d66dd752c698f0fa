// The firmware rule "the step loop allocates nothing" (ARCHITECTURE.md), shown with a counting
// allocator: the project's replacement operator new (tools/allocation_counter/), linked into this
// test executable, counts calls between start and stop.
// The predictor is built first (construction reserves everything), then predictions over
// several layers, commands and substrates run with counting on; the count must stay zero.
#include "firmware_model/realtime_predictor.hpp"
#include "tools/allocation_counter/allocation_counter.hpp"

#include <catch2/catch.hpp>

using namespace recoat::firmware;

TEST_CASE("Predictions allocate nothing on the heap", "[firmware][allocation]") {
  WindowSettings s;
  s.measure_mm = 1.0;  // the default prefeed and warm-up (the pile must reach the gap), 2 bins
  Calibration cal;
  cal.valid = true;  // a fitted tier too, so the short-deadline path runs
  cal.fitted_coefficients = {0.7, 0.01, 0.0, 0.0, 0.0, 0.0};
  RealtimePredictor predictor(s, cal);
  LayerCommands c;
  c.segment_count = 2;
  c.segments[0] = {90.0, 160.0, 100.0, 0.05};
  c.segments[1] = {90.0, 200.0, 0.0, 0.0};

  // The counter itself works: a heap allocation while counting is seen.
  recoat::tools::start_counting_allocations();
  int* probe = new int(1);
  const long seen = recoat::tools::stop_counting_allocations();
  delete probe;
  REQUIRE(seen == 1);

  Prediction p[4];
  recoat::tools::start_counting_allocations();
  p[0] = predictor.predict(c, 30.0);          // window DEM, rough floor
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  p[1] = predictor.predict(c, 30.0);          // window DEM on its previous deposit
  p[2] = predictor.predict(c, 1e-6);          // fitted tier (no time)
  c.segments[0].speed_mm_s = -5;
  p[3] = predictor.predict(c, 30.0);          // refused
  const long allocations = recoat::tools::stop_counting_allocations();
  REQUIRE(allocations == 0);
  REQUIRE(p[0].fidelity == Fidelity::window_dem);
  REQUIRE(p[1].fidelity == Fidelity::window_dem);
  REQUIRE(p[2].fidelity == Fidelity::fitted);
  REQUIRE(p[3].error == PredictError::invalid_commands);
}

TEST_CASE("Averaging window runs, and pooling like layers, allocates nothing on the heap either", "[firmware][allocation]") {
  WindowSettings s;
  s.measure_mm = 1.0;
  Calibration cal;
  cal.valid = true;
  cal.mean_maps[1] = {2, 0.0, 1.0, 0.0};
  cal.mean_maps[2] = {3, 0.0, 1.0, 0.0};
  cal.mean_maps[3] = {4, 0.0, 1.0, 0.0};
  RealtimePredictor predictor(s, cal, {}, 2, true);  // two windows and the pooling ring reserved here
  LayerCommands c;
  Prediction p[3];
  recoat::tools::start_counting_allocations();
  p[0] = predictor.predict(c, 60.0);  // two runs on the rough floor
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  p[1] = predictor.predict(c, 60.0);  // two runs, each on its own previous deposit
  c.layer = 2;
  p[2] = predictor.predict(c, 60.0);  // two runs, pooled with the two of the like layer before
  const long allocations = recoat::tools::stop_counting_allocations();
  REQUIRE(allocations == 0);
  REQUIRE(p[0].window_runs == 2);
  REQUIRE(p[1].window_runs == 2);
  REQUIRE(p[2].window_runs == 4);
  REQUIRE(p[2].window_runs_from_earlier_layers == 2);
}

TEST_CASE("A window of silica dimers allocates nothing on the heap", "[firmware][allocation]") {
  WindowSettings s;
  s.measure_mm = 1.0;
  s.silica_dimer_length = 1.214;
  Calibration cal;
  cal.valid = true;
  RealtimePredictor predictor(s, cal);
  LayerCommands c;
  c.silica_mass_fraction = 0.5;
  Prediction p[2];
  recoat::tools::start_counting_allocations();
  p[0] = predictor.predict(c, 30.0);  // rough floor
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  p[1] = predictor.predict(c, 30.0);  // on its deposit
  const long allocations = recoat::tools::stop_counting_allocations();
  REQUIRE(allocations == 0);
  REQUIRE(p[0].fidelity == Fidelity::window_dem);
  REQUIRE(p[1].fidelity == Fidelity::window_dem);
}
