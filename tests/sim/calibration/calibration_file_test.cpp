// The calibration file (sim/calibration/calibration_file.hpp): a round trip gives back every
// number to the bit, and a file that is not this build's (another format or model version,
// another window's settings hash) or is damaged (truncated, a key missing or of the wrong type)
// is refused with a message naming the file and what is wrong.
#include "sim/calibration/calibration_file.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace recoat;
using namespace recoat::sim;
namespace fs = std::filesystem;

namespace {

// A directory of this test's own, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("recoat_calibration_file_test_" + std::to_string(getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// Numbers chosen to need all 17 digits, or to be awkward (subnormal, negative zero, huge).
CalibrationRecord sample_record() {
  CalibrationRecord r;
  r.settings.width_mm = 0.1 + 0.2;
  r.settings.stiffness_factor = 1.0 / 3.0;
  r.settings.capacity = 2500;
  r.settings.seed = 0xfedcba9876543210ull;  // above 2^63: an unsigned in JSON
  firmware::Calibration& c = r.calibration;
  c.valid = true;
  c.fitted_coefficients = {0.8123456789012345, -1.0 / 7.0, 4.9e-324, -0.0, 1e300, 2.0 / 3.0};
  c.fitted_residual_sd = std::sqrt(2.0) / 100;
  c.fitted_previous_layer_offset = 0.0417 + 1e-17;
  c.silica_rolling_friction = 0.15;
  c.window_offset = -0.123456789012345678;
  c.window_scale = 1.0 + 1e-15;
  c.window_residual_sd = 0.0123;
  c.mean_maps[1] = {2, 0.2061, 0.7977, 0.0187};
  c.mean_maps[7] = {8, 0.0389, 1.0 / 3.0, 0.0141};
  c.points = 13;
  c.settings_hash = r.settings.hash();
  CalibrationFilePoint a;
  a.point.commands.thickness_mm = 0.28;
  a.point.commands.silica_mass_fraction = 0.3;
  a.point.commands.segments[0] = {4.0, 160.0, 100.0, 0.05};
  a.point.porosity = 0.81234567890123456;
  a.point.porosity_sd = 0.0061;
  a.point.seeds = 2;
  CalibrationFilePoint b = a;
  b.validation = true;
  b.point.commands.substrate = firmware::Substrate::previous_layer;
  b.point.commands.segment_count = 2;
  b.point.commands.segments[1] = {1.5, 190.0, 0.0, 0.0};
  b.point.porosity = 0.7;
  r.points = {a, b};
  r.created_utc = "2026-01-02T03:04:05Z";
  return r;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Rewrites the file with `edit` applied to its JSON.
template <typename Edit>
void edit_json(const std::string& path, Edit edit) {
  nlohmann::json j = nlohmann::json::parse(read_text(path));
  edit(j);
  write_text(path, j.dump(2));
}

// The message read_calibration_file throws for the file (fails the test if it does not throw).
std::string refusal(const std::string& path, const firmware::WindowSettings& settings) {
  try {
    read_calibration_file(path, settings);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  FAIL("read_calibration_file accepted " << path);
  return "";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("A calibration file reads back every number to the bit", "[calibration]") {
  TempDir dir;
  const CalibrationRecord in = sample_record();
  const std::string path = dir.file("calibration.json");
  write_calibration_file(path, in);
  const CalibrationRecord out = read_calibration_file(path, in.settings);

  const firmware::Calibration &a = in.calibration, &b = out.calibration;
  CHECK(b.format_version == firmware::kCalibrationFormatVersion);
  CHECK(b.model_version == firmware::kRealtimeModelVersion);
  CHECK(b.valid == a.valid);
  for (std::size_t k = 0; k < a.fitted_coefficients.size(); ++k)
    CHECK(same_bits(b.fitted_coefficients[k], a.fitted_coefficients[k]));
  CHECK(same_bits(b.fitted_residual_sd, a.fitted_residual_sd));
  CHECK(same_bits(b.fitted_previous_layer_offset, a.fitted_previous_layer_offset));
  CHECK(same_bits(b.silica_rolling_friction, a.silica_rolling_friction));
  CHECK(same_bits(b.window_offset, a.window_offset));
  CHECK(same_bits(b.window_scale, a.window_scale));
  CHECK(same_bits(b.window_residual_sd, a.window_residual_sd));
  for (std::size_t k = 0; k < a.mean_maps.size(); ++k) {
    CHECK(b.mean_maps[k].runs == a.mean_maps[k].runs);
    CHECK(same_bits(b.mean_maps[k].offset, a.mean_maps[k].offset));
    CHECK(same_bits(b.mean_maps[k].scale, a.mean_maps[k].scale));
    CHECK(same_bits(b.mean_maps[k].residual_sd, a.mean_maps[k].residual_sd));
  }
  CHECK(b.usable_runs(5) == 2);  // maps for 2 and 8 only
  CHECK(b.usable_runs(8) == 8);
  CHECK(b.points == a.points);
  CHECK(b.settings_hash == a.settings_hash);
  CHECK(out.settings.hash() == in.settings.hash());
  CHECK(out.settings.seed == in.settings.seed);
  CHECK(same_bits(out.settings.width_mm, in.settings.width_mm));
  CHECK(out.created_utc == in.created_utc);

  REQUIRE(out.points.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto &p = in.points[i], &q = out.points[i];
    CHECK(q.validation == p.validation);
    CHECK(same_bits(q.point.porosity, p.point.porosity));
    CHECK(same_bits(q.point.porosity_sd, p.point.porosity_sd));
    CHECK(q.point.seeds == p.point.seeds);
    CHECK(q.point.commands.substrate == p.point.commands.substrate);
    CHECK(same_bits(q.point.commands.thickness_mm, p.point.commands.thickness_mm));
    REQUIRE(q.point.commands.segment_count == p.point.commands.segment_count);
    for (int s = 0; s < p.point.commands.segment_count; ++s) {
      CHECK(same_bits(q.point.commands.segments[s].speed_mm_s, p.point.commands.segments[s].speed_mm_s));
      CHECK(same_bits(q.point.commands.segments[s].length_mm, p.point.commands.segments[s].length_mm));
      CHECK(same_bits(q.point.commands.segments[s].amplitude_mm, p.point.commands.segments[s].amplitude_mm));
    }
  }
  // No temporary file left beside it.
  CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("A calibration file of another format or model version is refused, naming both versions", "[calibration]") {
  TempDir dir;
  const CalibrationRecord in = sample_record();
  const std::string path = dir.file("old.json");

  write_calibration_file(path, in);
  edit_json(path, [](nlohmann::json& j) { j["model_version"] = firmware::kRealtimeModelVersion + 1; });
  std::string why = refusal(path, in.settings);
  CHECK_THAT(why, Catch::Contains(path));
  CHECK_THAT(why, Catch::Contains("model_version " + std::to_string(firmware::kRealtimeModelVersion + 1)));
  CHECK_THAT(why, Catch::Contains("this build reads format_version " +
                                  std::to_string(firmware::kCalibrationFormatVersion) + ", model_version " +
                                  std::to_string(firmware::kRealtimeModelVersion)));

  write_calibration_file(path, in);
  edit_json(path, [](nlohmann::json& j) { j["format_version"] = 0; });
  why = refusal(path, in.settings);
  CHECK_THAT(why, Catch::Contains("made for format_version 0"));
}

TEST_CASE("The full-engine points of a file of another model version or window can still be read", "[calibration]") {
  // `recoat calibrate --points`: the points are the full engine's and outlive the reduced model.
  TempDir dir;
  const CalibrationRecord in = sample_record();
  const std::string path = dir.file("other_model.json");
  write_calibration_file(path, in);
  edit_json(path, [](nlohmann::json& j) {
    j["model_version"] = firmware::kRealtimeModelVersion + 1;
    j["settings_hash"] = "0123456789abcdef";
  });
  REQUIRE_THROWS(read_calibration_file(path, in.settings));
  const std::vector<CalibrationFilePoint> points = read_calibration_points(path);
  REQUIRE(points.size() == in.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    CHECK(points[i].validation == in.points[i].validation);
    CHECK(points[i].point.porosity == in.points[i].point.porosity);
    CHECK(points[i].point.porosity_sd == in.points[i].point.porosity_sd);
    CHECK(points[i].point.seeds == in.points[i].point.seeds);
    CHECK(points[i].point.commands.segments[0].speed_mm_s == in.points[i].point.commands.segments[0].speed_mm_s);
    CHECK(points[i].point.commands.substrate == in.points[i].point.commands.substrate);
  }
  // Another layout is still refused: its points may mean something else.
  edit_json(path, [](nlohmann::json& j) { j["format_version"] = 0; });
  try {
    read_calibration_points(path);
    FAIL("a file of format_version 0 was read");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("made for format_version 0"));
  }
}

TEST_CASE("A calibration fitted for other window settings is refused, naming both hashes", "[calibration]") {
  TempDir dir;
  const CalibrationRecord in = sample_record();
  const std::string path = dir.file("calibration.json");
  write_calibration_file(path, in);
  firmware::WindowSettings other = in.settings;
  other.width_mm = 0.7;
  REQUIRE(other.hash() != in.settings.hash());
  const std::string why = refusal(path, other);
  CHECK_THAT(why, Catch::Contains(path));
  CHECK_THAT(why, Catch::Contains("fitted for window settings with hash"));
  char expected[20];
  std::snprintf(expected, sizeof expected, "%016llx", (unsigned long long)other.hash());
  CHECK_THAT(why, Catch::Contains(expected));

  // Another seed is the same model (model version 3 on): the file loads.
  firmware::WindowSettings reseeded = in.settings;
  reseeded.seed = in.settings.seed + 8;
  CHECK_NOTHROW(read_calibration_file(path, reseeded));

  // A file without maps for K-run means (written before them) loads with none; a map for a K
  // outside 2 .. kMaxWindowRuns is refused, naming it.
  {
    const std::string old_path = dir.file("before_mean_maps.json");
    write_calibration_file(old_path, in);
    edit_json(old_path, [](nlohmann::json& j) { j["calibration"].erase("window_mean_maps"); });
    const CalibrationRecord old_file = read_calibration_file(old_path, in.settings);
    CHECK(old_file.calibration.usable_runs(8) == 1);
    edit_json(old_path, [](nlohmann::json& j) {
      j["calibration"]["window_mean_maps"] = {{{"runs", 9}, {"offset", 0.0}, {"scale", 1.0}, {"residual_sd", 0.0}}};
    });
    CHECK_THAT(refusal(old_path, in.settings), Catch::Contains("window_mean_maps[0].runs' = 9"));
  }

  // A file written before a window setting existed (silica_dimer_length, 2026-12-21) reads as
  // without it: the field takes its `absent` value (0, spheres), which the hash leaves out, so
  // the file still matches the defaults; the same key present and on does not hash alike.
  {
    REQUIRE(in.settings.silica_dimer_length == 0);
    const std::string old_path = dir.file("before_dimers.json");
    write_calibration_file(old_path, in);
    edit_json(old_path, [](nlohmann::json& j) { j["window_settings"].erase("silica_dimer_length"); });
    const CalibrationRecord old_file = read_calibration_file(old_path, in.settings);
    CHECK(old_file.settings.silica_dimer_length == 0);
    edit_json(old_path, [](nlohmann::json& j) { j["window_settings"]["silica_dimer_length"] = 1.214; });
    CHECK_THAT(refusal(old_path, in.settings), Catch::Contains("do not hash"));
  }

  // Settings edited by hand so that they no longer hash to the file's hash are refused too.
  edit_json(path, [](nlohmann::json& j) { j["window_settings"]["width_mm"] = 0.9; });
  CHECK_THAT(refusal(path, in.settings), Catch::Contains("do not hash"));
}

TEST_CASE("A truncated or damaged calibration file is refused, saying what is wrong", "[calibration]") {
  TempDir dir;
  const CalibrationRecord in = sample_record();
  const std::string path = dir.file("calibration.json");
  write_calibration_file(path, in);
  const std::string text = read_text(path);

  write_text(path, text.substr(0, text.size() / 2));
  std::string why = refusal(path, in.settings);
  CHECK_THAT(why, Catch::Contains(path));
  CHECK_THAT(why, Catch::Contains("not valid JSON"));

  write_text(path, "");
  CHECK_THAT(refusal(path, in.settings), Catch::Contains("not valid JSON"));

  write_text(path, text);
  edit_json(path, [](nlohmann::json& j) { j["calibration"].erase("window_scale"); });
  CHECK_THAT(refusal(path, in.settings), Catch::Contains("missing key 'calibration.window_scale'"));

  // A model version 5 file has no substrate offset; a version 6 one without it is damaged.
  write_text(path, text);
  edit_json(path, [](nlohmann::json& j) { j["calibration"].erase("fitted_previous_layer_offset"); });
  CHECK_THAT(refusal(path, in.settings), Catch::Contains("missing key 'calibration.fitted_previous_layer_offset'"));

  write_text(path, text);
  edit_json(path, [](nlohmann::json& j) { j["points"][1]["commands"]["segments"][0]["speed_mm_s"] = "fast"; });
  CHECK_THAT(refusal(path, in.settings), Catch::Contains("'points[1].commands.segments[0].speed_mm_s' is not a number"));

  CHECK_THAT(refusal(dir.file("absent.json"), in.settings), Catch::Contains("cannot open"));
}

TEST_CASE("Writing refuses a calibration whose hash is not that of the settings given with it", "[calibration]") {
  TempDir dir;
  CalibrationRecord in = sample_record();
  in.calibration.settings_hash ^= 1;
  CHECK_THROWS_AS(write_calibration_file(dir.file("c.json"), in), std::invalid_argument);
  CHECK_FALSE(fs::exists(dir.file("c.json")));
}
