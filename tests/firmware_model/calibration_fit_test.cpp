// Fitting the calibration (firmware_model/calibration_fit.hpp): a point on a previous layer is
// compared with a window that laid the same layers beneath it, as the full engine's run of K + 1
// like layers did, not with a first layer.
#include "firmware_model/calibration_fit.hpp"
#include "firmware_model/realtime_predictor.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>

using namespace recoat::firmware;

namespace {
// A small design on first layers: the grid's corners and thickness ends, then the centre
// (repeated past 7 points), 3 mm passes, made-up engine values (the fit's mechanics are tested,
// not its accuracy).
std::vector<CalibrationPoint> small_design(int n) {
  const double speeds[] = {120, 200, 120, 200, 160, 160};
  const double fractions[] = {0.1, 0.1, 0.5, 0.5, 0.3, 0.3};
  const double thicknesses[] = {0.28, 0.28, 0.28, 0.28, 0.22, 0.34};
  std::vector<CalibrationPoint> points;
  for (int i = 0; i < n; ++i) {
    CalibrationPoint p;
    p.commands.segments[0] = {3.0, i < 6 ? speeds[i] : 160.0, 100.0, 0.05};
    p.commands.silica_mass_fraction = i < 6 ? fractions[i] : 0.3;
    p.commands.thickness_mm = i < 6 ? thicknesses[i] : 0.28;
    p.porosity = 0.80 + 0.01 * i;
    points.push_back(p);
  }
  return points;
}

// The fits here run a short window (1 mm measured: seconds, not minutes).
WindowSettings short_window() {
  WindowSettings s;
  s.measure_mm = 1.0;
  s.cold_warmup_mm = -1;  // a cold start warms up as a warm one does (0.5 mm), to keep runs short
  return s;
}

// Two like layers of `commands` laid by hand in one fresh window of seed 0 (the fit's first
// seed): the first on the rough floor, the second on it.
struct TwoLayers {
  WindowResult first, second;
};
TwoLayers two_layers_by_hand(const LayerCommands& commands) {
  WindowDem window(SandAndMachine{}, window_seed_settings(short_window(), 0));
  const auto never = std::chrono::steady_clock::time_point::max();
  TwoLayers t;
  t.first = window.run(like_layer(commands, 0), 0.15, never);
  t.second = window.run(like_layer(commands, 1), 0.15, never);
  REQUIRE(t.first.error == PredictError::none);
  REQUIRE(t.second.error == PredictError::none);
  return t;
}
}  // namespace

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
  const WindowSettings settings = short_window();
  const SandAndMachine sand;
  std::vector<CalibrationPoint> points = small_design(7);
  points[6].commands.layer = 1;
  points[6].commands.substrate = Substrate::previous_layer;
  CalibrationFitReport report;
  fit_calibration(points, settings, sand, {0.15}, &report, 1);
  REQUIRE(report.window_raw.size() == 7);

  const TwoLayers by_hand = two_layers_by_hand(points[6].commands);
  CHECK(report.window_raw[6] == by_hand.second.porosity);
  CHECK(report.window_raw[6] != by_hand.first.porosity);
}

TEST_CASE("The fitted tier's substrate offset is the window's rise to the next like layer, by the map's slope",
          "[calibration]") {
  // Seven first-layer points, two seeds (one-run map only: no K-run map with fewer than 4). Each
  // (point, seed) run also lays the next like layer on its deposit; the offset is the mean of
  // those rises times one run's map scale, and the rise of point 0, seed 0 is that of laying
  // the two layers by hand.
  const WindowSettings settings = short_window();
  const SandAndMachine sand;
  std::vector<CalibrationPoint> points = small_design(7);
  CalibrationFitReport report;
  const Calibration cal = fit_calibration(points, settings, sand, {0.15}, &report, 2);
  REQUIRE(report.substrate_rise_raw.size() == 14);
  CHECK(report.choice_bootstrap_share.empty());  // one candidate: nothing to choose
  double mean_rise = 0;
  for (double d : report.substrate_rise_raw) mean_rise += d / 14.0;
  REQUIRE(cal.usable_runs(kMaxWindowRuns) == 1);
  CHECK(cal.fitted_previous_layer_offset == Approx(cal.window_scale * mean_rise).epsilon(1e-12));
  CHECK(cal.fitted_previous_layer_offset != 0.0);

  const TwoLayers by_hand = two_layers_by_hand(points[0].commands);
  CHECK(report.substrate_rise_raw[0] == by_hand.second.porosity - by_hand.first.porosity);

  // The predictor's fitted tier adds it on a previous layer, and the report's fitted values
  // for these first layers do not.
  RealtimePredictor predictor(settings, cal, sand);
  const double on_floor = predictor.predict_fitted(points[4].commands).porosity;
  CHECK(on_floor == Approx(report.fitted[4]).epsilon(1e-12));
  CHECK(predictor.predict_fitted(like_layer(points[4].commands, 1)).porosity ==
        Approx(on_floor + cal.fitted_previous_layer_offset).epsilon(1e-12));
}

TEST_CASE("A previous-layer point enters the fitted tier's least squares less the substrate offset",
          "[calibration]") {
  // Point 7 is point 6's commands on a previous layer. Taken less the offset it is a first layer
  // of point 6's commands with a value lower by the offset, so the fitted tier must be the one
  // fitted with such a copy of point 6 in its place (whose own offset does not matter: it has
  // no point on a previous layer).
  const WindowSettings settings = short_window();
  const SandAndMachine sand;
  std::vector<CalibrationPoint> on_layer = small_design(8);
  on_layer[7].commands = like_layer(on_layer[6].commands, 1);
  on_layer[7].porosity = on_layer[6].porosity + 0.05;
  CalibrationFitReport report;
  const Calibration with_layer = fit_calibration(on_layer, settings, sand, {0.15}, &report, 1);
  CHECK(report.substrate_rise_raw.size() == 7);  // the first layers only
  const double offset = with_layer.fitted_previous_layer_offset;
  CHECK(offset != 0.0);

  std::vector<CalibrationPoint> copy = on_layer;
  copy[7].commands = on_layer[6].commands;
  copy[7].porosity = on_layer[7].porosity - offset;
  const Calibration plain = fit_calibration(copy, settings, sand, {0.15}, nullptr, 1);
  for (int k = 0; k < kFitTerms; ++k)
    CHECK(with_layer.fitted_coefficients[k] == Approx(plain.fitted_coefficients[k]).margin(1e-9));
  CHECK(with_layer.fitted_residual_sd == Approx(plain.fitted_residual_sd).margin(1e-9));
  CHECK(report.fitted[7] - report.fitted[6] == Approx(offset).margin(1e-12));
}

TEST_CASE("The choice's bootstrap counts, over resamples of the points, which candidate the rule picks",
          "[calibration]") {
  // Thirteen points. Candidate 1's seed means are an exact linear function of the engine's
  // values, so every resample with three or more distinct points (all but about 1e-9 of them)
  // fits it with no residual and picks it; candidate 0 scatters about a line.
  const int n = 13;
  Eigen::VectorXd y(n), exact(n), scattered(n), scattered_too(n);
  for (int i = 0; i < n; ++i) {
    y(i) = 0.78 + 0.007 * i;
    exact(i) = 0.5 + 0.8 * y(i);
    scattered(i) = exact(i) + ((i * 7) % 5 - 2) * 0.004;
    scattered_too(i) = exact(i) + ((i * 3) % 5 - 2) * 0.004;
  }
  const std::vector<double> sure = choice_bootstrap_share({scattered, exact}, y, 500);
  REQUIRE(sure.size() == 2);
  CHECK(sure[0] == 0.0);
  CHECK(sure[1] == 1.0);

  // Two candidates that scatter as much as each other, differently: the resamples split
  // between them, the shares sum to 1, and the same call gives the same shares.
  const std::vector<double> split = choice_bootstrap_share({scattered, scattered_too}, y, 500);
  REQUIRE(split.size() == 2);
  CHECK(split[0] > 0.05);
  CHECK(split[1] > 0.05);
  CHECK(split[0] + split[1] == Approx(1.0).epsilon(1e-12));
  CHECK(choice_bootstrap_share({scattered, scattered_too}, y, 500) == split);
}

TEST_CASE("One run and a mean of runs go through one curve, the engine's porosity on the window's seed means",
          "[calibration]") {
  // Seven points, four seeds, no second layers. The map must be the least squares of the
  // engine's values on the seed means (closed form below), not on single runs, whose scatter
  // would flatten it (regression dilution); the 2-run map is the same curve; the residual sds
  // are the single runs' and the 2-run means' scatter about it (n - 2).
  const WindowSettings settings = short_window();
  const SandAndMachine sand;
  const std::vector<CalibrationPoint> points = small_design(7);
  CalibrationFitReport report;
  const Calibration cal = fit_calibration(points, settings, sand, {0.15}, &report, 4, 0);
  REQUIRE(report.window_raw.size() == 7);
  double mx = 0, my = 0;
  for (int i = 0; i < 7; ++i) {
    mx += report.window_raw[std::size_t(i)] / 7;
    my += points[std::size_t(i)].porosity / 7;
  }
  double sxx = 0, sxy = 0;
  for (int i = 0; i < 7; ++i) {
    sxx += (report.window_raw[std::size_t(i)] - mx) * (report.window_raw[std::size_t(i)] - mx);
    sxy += (report.window_raw[std::size_t(i)] - mx) * (points[std::size_t(i)].porosity - my);
  }
  const double scale = sxy / sxx, offset = my - scale * mx;
  CHECK(cal.window_scale == Approx(scale).epsilon(1e-9));
  CHECK(cal.window_offset == Approx(offset).margin(1e-9));

  double one_run = 0, two_run = 0;
  for (int i = 0; i < 7; ++i) {
    const std::vector<double>& runs = report.window_raw_runs[std::size_t(i)];
    REQUIRE(runs.size() == 4);
    for (double r : runs) one_run += std::pow(points[std::size_t(i)].porosity - (offset + scale * r), 2);
    for (int g = 0; g < 2; ++g)
      two_run += std::pow(points[std::size_t(i)].porosity - (offset + scale * 0.5 * (runs[2 * g] + runs[2 * g + 1])), 2);
  }
  CHECK(cal.window_residual_sd == Approx(std::sqrt(one_run / (28 - 2))).epsilon(1e-9));
  const Calibration::MeanMap two = cal.map_for(2);
  REQUIRE(two.runs == 2);
  CHECK(two.offset == cal.window_offset);
  CHECK(two.scale == cal.window_scale);
  CHECK(two.residual_sd == Approx(std::sqrt(two_run / (14 - 2))).epsilon(1e-9));
  CHECK(cal.map_for(3).runs == 1);  // 4 seeds: no two groups of 3
}
