// Fitting the calibration (firmware_model/calibration_fit.hpp): a point on a previous layer is
// compared with a window that laid the same layers beneath it, as the full engine's run of K + 1
// like layers did, not with a first layer.
#include "firmware_model/calibration_fit.hpp"
#include "firmware_model/realtime_predictor.hpp"

#include <catch2/catch.hpp>

#include <chrono>

using namespace recoat::firmware;

TEST_CASE("A first layer stands on nothing the window must lay", "[calibration]") {
  LayerCommands c;
  CHECK(layers_beneath(c).empty());
  c.layer = 3;  // a later layer number on the rough floor is still a layer on the floor
  CHECK(layers_beneath(c).empty());
}

TEST_CASE("Layer K on a previous layer stands on layers 0 .. K-1 of its commands, layer 0 on the floor",
          "[calibration]") {
  LayerCommands c;
  c.layer = 2;
  c.substrate = Substrate::previous_layer;
  c.thickness_mm = 0.31;
  c.silica_mass_fraction = 0.4;
  c.segments[0].speed_mm_s = 180;
  const auto beneath = layers_beneath(c);
  REQUIRE(beneath.size() == 2);
  CHECK(beneath[0].layer == 0);
  CHECK(beneath[0].substrate == Substrate::rough_floor);
  CHECK(beneath[1].layer == 1);
  CHECK(beneath[1].substrate == Substrate::previous_layer);
  for (const LayerCommands& b : beneath) {
    CHECK(same_commands_but_layer(b, c) == (b.substrate == c.substrate));
    CHECK(b.thickness_mm == c.thickness_mm);
    CHECK(b.silica_mass_fraction == c.silica_mass_fraction);
    CHECK(b.segments[0].speed_mm_s == c.segments[0].speed_mm_s);
  }
}

TEST_CASE("The fit measures a previous-layer point on the deposit of the layer beneath it", "[calibration]") {
  // Seven points (the fewest the fit takes), the last on a previous layer; one seed. The raw
  // window value the report gives for it must be that of a window which laid layer 0 first:
  // the same bits as laying the two layers by hand, and not those of the same commands on the
  // floor (a layer on a layer is looser: docs/accuracy.md, "Pooling like layers").
  WindowSettings settings;
  settings.measure_mm = 1.0;
  const SandAndMachine sand;
  std::vector<CalibrationPoint> points;
  const double speeds[] = {120, 200, 120, 200, 160, 160, 160};
  const double fractions[] = {0.1, 0.1, 0.5, 0.5, 0.3, 0.3, 0.3};
  const double thicknesses[] = {0.28, 0.28, 0.28, 0.28, 0.22, 0.34, 0.28};
  for (int i = 0; i < 7; ++i) {
    CalibrationPoint p;
    p.commands.segments[0] = {3.0, speeds[i], 100.0, 0.05};
    p.commands.silica_mass_fraction = fractions[i];
    p.commands.thickness_mm = thicknesses[i];
    p.porosity = 0.80 + 0.01 * i;
    points.push_back(p);
  }
  points[6].commands.layer = 1;
  points[6].commands.substrate = Substrate::previous_layer;
  CalibrationFitReport report;
  fit_calibration(points, settings, sand, {0.15}, &report, 1);
  REQUIRE(report.window_raw.size() == 7);

  WindowDem by_hand(sand, window_seed_settings(settings, 0));
  const auto never = std::chrono::steady_clock::time_point::max();
  LayerCommands floor = points[6].commands;
  floor.layer = 0;
  floor.substrate = Substrate::rough_floor;
  const WindowResult first = by_hand.run(floor, 0.15, never);
  const WindowResult second = by_hand.run(points[6].commands, 0.15, never);
  REQUIRE(first.error == PredictError::none);
  REQUIRE(second.error == PredictError::none);
  CHECK(report.window_raw[6] == second.porosity);
  CHECK(report.window_raw[6] != first.porosity);
}
