// The fidelity ladder (firmware_model/realtime_predictor.hpp): the deadline is honoured, and a
// lower fidelity is flagged when it is too short; never a silent overrun.
#include "firmware_model/realtime_predictor.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

using namespace recoat::firmware;

namespace {
WindowSettings quick_settings() {
  WindowSettings s;
  s.measure_mm = 1.0;  // the default prefeed and warm-up (the pile must reach the gap), 2 bins
  s.cold_warmup_mm = -1;  // a cold start warms up as a warm one does (0.5 mm), to keep runs short
  return s;
}
Calibration simple_calibration() {
  Calibration cal;
  cal.valid = true;
  cal.fitted_coefficients = {0.70, 0.02, 0.0, 0.01, 0.0, -0.01};
  cal.fitted_residual_sd = 0.01;
  cal.window_offset = 0.0;
  cal.window_scale = 1.0;
  cal.window_residual_sd = 0.005;
  return cal;
}
}  // namespace

TEST_CASE("With time enough the predictor answers from the window DEM", "[realtime]") {
  RealtimePredictor p(quick_settings(), simple_calibration());
  LayerCommands c;
  const Prediction r = p.predict(c, 30.0);
  REQUIRE(r.error == PredictError::none);
  REQUIRE(r.fidelity == Fidelity::window_dem);
  REQUIRE(r.deadline_met);
  REQUIRE(r.porosity > 0);
  REQUIRE(r.porosity < 1);
  REQUIRE(r.porosity_sd >= 0.005);  // at least the calibration's residual
  REQUIRE(r.profile_cells == kProfileCells);
}

TEST_CASE("A deadline too short for the window gives the fitted tier, flagged", "[realtime]") {
  RealtimePredictor p(quick_settings(), simple_calibration());
  LayerCommands c;
  const Prediction r = p.predict(c, 1e-4);
  REQUIRE(r.fidelity == Fidelity::fitted);
  REQUIRE(r.deadline_met);
  REQUIRE(std::string(r.message.data()).find("deadline") != std::string::npos);
  // The fitted tier is the calibration's formula: 0.70 + 0.02 v/160 + 0.01 Gamma - 0.01 x_s.
  const double gamma = 0.05e-3 * std::pow(2 * M_PI * 100.0, 2) / 9.81;
  REQUIRE(r.porosity == Approx(0.70 + 0.02 + 0.01 * gamma - 0.01 * 0.3).epsilon(1e-12));
}

TEST_CASE("A cold layer the deadline cannot settle warms up short and says so; the next starts warm", "[realtime]") {
  // The default cold warm-up (cold_warmup_mm 6) is kept: a deadline between what the short and
  // the settled cold start are planned to take must give the short one, flagged, not the
  // fitted tier; and the layer after it starts from the pile it left.
  WindowSettings s = quick_settings();
  s.cold_warmup_mm = WindowSettings{}.cold_warmup_mm;
  RealtimePredictor p(s, simple_calibration());
  LayerCommands c;
  const WindowDem cold(SandAndMachine{}, s);  // a window with no pile, for the plan
  const double settled_s = cold.estimated_particle_steps(c) * p.seconds_per_particle_step();
  const double short_s = cold.estimated_particle_steps(c, true) * p.seconds_per_particle_step();
  REQUIRE(short_s < 0.5 * settled_s);
  const double deadline_s = std::sqrt(settled_s * short_s) / 0.7;  // the ladder plans within 70 %
  const Prediction first = p.predict(c, deadline_s);
  INFO(first.message.data());
  REQUIRE(first.fidelity == Fidelity::window_dem);
  CHECK_FALSE(first.window_warm_start);
  CHECK(std::string(first.message.data()).find("short warm-up") != std::string::npos);
  const Prediction next = p.predict(like_layer(c, 1), 30.0);
  REQUIRE(next.fidelity == Fidelity::window_dem);
  CHECK(next.window_warm_start);
  CHECK(std::string(next.message.data()).find("short warm-up") == std::string::npos);
}

TEST_CASE("The fitted tier answers a layer on a previous layer with the calibration's substrate offset",
          "[realtime]") {
  Calibration cal = simple_calibration();
  cal.fitted_previous_layer_offset = 0.04;
  RealtimePredictor p(quick_settings(), cal);
  LayerCommands floor;
  floor.segment_count = 2;
  floor.segments[1] = {60.0, 200.0, 0.0, 0.0};
  const Prediction on_floor = p.predict_fitted(floor);
  const Prediction on_layer = p.predict_fitted(like_layer(floor, 5));
  REQUIRE(on_floor.fidelity == Fidelity::fitted);
  REQUIRE(on_layer.fidelity == Fidelity::fitted);
  CHECK(on_layer.porosity == Approx(on_floor.porosity + 0.04).epsilon(1e-12));
  // The profile too: every cell carries the substrate, not only the layer's mean.
  REQUIRE(on_layer.profile_cells == on_floor.profile_cells);
  for (int i = 0; i < on_floor.profile_cells; ++i)
    CHECK(on_layer.profile[i] == Approx(on_floor.profile[i] + 0.04).epsilon(1e-12));
  // A later layer number on the rough floor is still a first layer.
  LayerCommands later = floor;
  later.layer = 5;
  CHECK(p.predict_fitted(later).porosity == on_floor.porosity);
}

TEST_CASE("Without a calibration and without time there is no answer, and it says why", "[realtime]") {
  RealtimePredictor p(quick_settings(), Calibration{});
  LayerCommands c;
  const Prediction r = p.predict(c, 1e-4);
  REQUIRE(r.fidelity == Fidelity::none);
  REQUIRE(r.error == PredictError::not_calibrated);
  REQUIRE(r.deadline_met);
  REQUIRE(std::string(r.message.data()).find("no calibration") != std::string::npos);
}

TEST_CASE("Segments of different commands give a profile along the pass", "[realtime]") {
  RealtimePredictor p(quick_settings(), simple_calibration());
  LayerCommands c;
  c.segment_count = 2;
  c.segments[0] = {90.0, 120.0, 100.0, 0.05};
  c.segments[1] = {90.0, 200.0, 100.0, 0.05};
  const Prediction r = p.predict(c, 1e-4);  // fitted: deterministic numbers
  REQUIRE(r.fidelity == Fidelity::fitted);
  REQUIRE(r.profile[0] != r.profile[kProfileCells - 1]);
  REQUIRE(r.profile[0] == r.profile[kProfileCells / 2 - 1]);
}

// The K-run rung: the mean of K windows of seeds seed .. seed + K - 1, mapped by the map fitted
// for K-run means (calibration.hpp, Calibration::mean_maps).
namespace {
Calibration calibration_with_mean_maps() {
  Calibration cal = simple_calibration();
  cal.mean_maps[1] = {2, 0.01, 1.02, 0.004};
  cal.mean_maps[2] = {3, 0.02, 1.01, 0.003};
  return cal;
}
}  // namespace

TEST_CASE("With window_runs 3 and time enough the answer is the mapped mean of three seeds", "[realtime]") {
  const Calibration cal = calibration_with_mean_maps();
  RealtimePredictor p(quick_settings(), cal, {}, 3);
  REQUIRE(p.window_runs() == 3);
  LayerCommands c;
  const Prediction r = p.predict(c, 60.0);
  REQUIRE(r.error == PredictError::none);
  REQUIRE(r.fidelity == Fidelity::window_dem);
  REQUIRE(r.window_runs == 3);
  // The same three runs, one window per seed, averaged in the same order: the same bits.
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    WindowSettings s = quick_settings();
    s.seed += std::uint64_t(k);
    WindowDem w(SandAndMachine{}, s);
    sum += w.run(c, cal.silica_rolling_friction, std::chrono::steady_clock::time_point::max()).porosity;
  }
  REQUIRE(r.porosity == cal.map_window_mean(sum / 3, 3));
  REQUIRE(r.porosity != cal.map_window(sum / 3));  // the mean's own map, not one run's
  REQUIRE(r.porosity_sd >= 0.003);                 // at least the 3-run map's residual
}

TEST_CASE("Without a map for their mean, extra window runs are not used, and the answer says so", "[realtime]") {
  RealtimePredictor p(quick_settings(), simple_calibration(), {}, 3);  // no mean maps
  const Prediction r = p.predict(LayerCommands{}, 60.0);
  REQUIRE(r.fidelity == Fidelity::window_dem);
  REQUIRE(r.window_runs == 1);
  REQUIRE_THAT(std::string(r.message.data()), Catch::Contains("1 of 3 window runs"));
  RealtimePredictor one(quick_settings(), simple_calibration());
  REQUIRE(one.predict(LayerCommands{}, 60.0).porosity == r.porosity);
}

TEST_CASE("window_runs outside 1 .. kMaxWindowRuns is refused at construction", "[realtime]") {
  REQUIRE_THROWS_WITH(RealtimePredictor(quick_settings(), simple_calibration(), {}, 0), Catch::Contains("window_runs"));
  REQUIRE_THROWS_WITH(RealtimePredictor(quick_settings(), simple_calibration(), {}, kMaxWindowRuns + 1),
                      Catch::Contains("window_runs"));
}

TEST_CASE("Pooling like layers: the answer is the mean of this layer's run and the earlier like layers'", "[realtime]") {
  // Three layers of the same commands, then one of other commands, then the first again. With
  // pooling the third layer's answer is the mapped mean of the three runs (the same bits as the
  // three layers' raw porosities averaged newest first), the changed layer has only its own run,
  // and the last pools the three earlier like layers, not the changed one.
  Calibration cal = calibration_with_mean_maps();
  cal.mean_maps[3] = {4, 0.03, 1.0, 0.002};
  RealtimePredictor pooled(quick_settings(), cal, {}, 1, true);
  WindowDem alone(SandAndMachine{}, quick_settings());  // the same window, run by hand
  LayerCommands c;
  c.substrate = Substrate::previous_layer;
  LayerCommands other = c;
  other.segments[0].speed_mm_s = 200;
  const auto forever = std::chrono::steady_clock::time_point::max();
  std::array<double, 5> raw{};
  std::array<Prediction, 5> answer{};
  for (int k = 0; k < 5; ++k) {
    LayerCommands layer = k == 3 ? other : c;
    layer.layer = std::uint32_t(k);
    answer[std::size_t(k)] = pooled.predict(layer, 60.0);
    raw[std::size_t(k)] = alone.run(layer, cal.silica_rolling_friction, forever).porosity;
    REQUIRE(answer[std::size_t(k)].fidelity == Fidelity::window_dem);
  }
  CHECK(answer[0].window_runs == 1);
  CHECK(answer[0].window_runs_from_earlier_layers == 0);
  CHECK(answer[0].porosity == cal.map_window(raw[0]));
  CHECK(answer[2].window_runs == 3);
  CHECK(answer[2].window_runs_from_earlier_layers == 2);
  CHECK(answer[2].porosity == cal.map_window_mean((raw[2] + raw[1] + raw[0]) / 3, 3));
  CHECK_THAT(std::string(answer[2].message.data()), Catch::Contains("2 of earlier like layers"));
  CHECK(answer[3].window_runs == 1);  // other commands: nothing to pool
  CHECK(answer[3].porosity == cal.map_window(raw[3]));
  CHECK(answer[4].window_runs == 4);
  CHECK(answer[4].porosity == cal.map_window_mean((raw[4] + raw[2] + raw[1] + raw[0]) / 4, 4));
  // A new job forgets the earlier layers.
  pooled.reset_job();
  CHECK(pooled.predict(c, 60.0).window_runs == 1);
}

TEST_CASE("Without pooling each layer answers from its own runs", "[realtime]") {
  RealtimePredictor p(quick_settings(), calibration_with_mean_maps());
  LayerCommands c;
  c.substrate = Substrate::previous_layer;
  for (int k = 0; k < 3; ++k) {
    c.layer = std::uint32_t(k);
    const Prediction r = p.predict(c, 60.0);
    CHECK(r.window_runs == 1);
    CHECK(r.window_runs_from_earlier_layers == 0);
  }
  CHECK_FALSE(same_commands_but_layer(c, [&] { LayerCommands d = c; d.thickness_mm += 1e-9; return d; }()));
  CHECK(same_commands_but_layer(c, [&] { LayerCommands d = c; d.layer = 99; return d; }()));
}
