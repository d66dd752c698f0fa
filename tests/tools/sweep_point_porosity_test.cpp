// How `recoat calibrate` reads a sweep point's full-engine porosity
// (tools/recoat/sweep_point_porosity.hpp): over every seed, so a loose seed that Grubbs' test
// dropped from the sweep's porosity_mean still counts.
#include "tools/recoat/sweep_point_porosity.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using recoat::cli::point_porosity_all_seeds;

TEST_CASE("calibrate takes the engine's mean over every seed, not the screened one", "[calibrate]") {
  // grid_C's A = 0.10 mm point as the shipped design has it: seed 7 (0.900) was screened out.
  const nlohmann::json p = {
      {"seeds", 8},
      {"kept_seeds", 7},
      {"porosity_mean", 0.8207},
      {"porosity_sd", 0.0118},
      {"porosity_values", {0.8197, 0.8141, 0.8425, 0.8098, 0.8109, 0.8152, 0.9004, 0.8328}},
  };
  const auto m = point_porosity_all_seeds(p, "grid_C p001");
  CHECK(m.seeds == 8);
  CHECK(m.mean == Approx(0.830675).epsilon(1e-12));
  // Sample sd (n - 1) of the eight values, computed by hand: 0.030396
  CHECK(m.sd == Approx(0.0303959).epsilon(1e-5));
  // One seed: its value, sd 0.
  const auto one = point_porosity_all_seeds({{"seeds", 1}, {"porosity_values", {0.81}}}, "one");
  CHECK(one.mean == 0.81);
  CHECK(one.sd == 0.0);
  CHECK(one.seeds == 1);
}

TEST_CASE("a sweep.json from before porosity_values is read from its summary", "[calibrate]") {
  const auto m = point_porosity_all_seeds(
      {{"seeds", 8}, {"kept_seeds", 7}, {"porosity_mean", 0.8207}, {"porosity_sd", nullptr}}, "old");
  CHECK(m.mean == 0.8207);
  CHECK(m.sd == 0.0);
  CHECK(m.seeds == 7);
}

TEST_CASE("bad porosity values are refused, naming the point", "[calibrate]") {
  for (const nlohmann::json& values : {nlohmann::json::array(), nlohmann::json{0.8, "x"}, nlohmann::json{0.8, nullptr},
                                       nlohmann::json("0.8")}) {
    INFO(values.dump());
    try {
      point_porosity_all_seeds({{"seeds", 2}, {"porosity_mean", 0.8}, {"porosity_values", values}}, "grid_X p003");
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("grid_X p003: porosity_values") != std::string::npos);
    }
  }
  CHECK_THROWS_AS(point_porosity_all_seeds({{"seeds", 1}}, "empty"), std::invalid_argument);
}
