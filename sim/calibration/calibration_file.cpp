// The calibration file, read and written (calibration_file.hpp).
#include "sim/calibration/calibration_file.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace recoat::sim {
namespace {

using nlohmann::json;

std::string hex64(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

// A non-finite number cannot be JSON: null, read back as NaN.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json settings_json(const firmware::WindowSettings& s) {
  json j;
  for (const auto& f : firmware::kWindowSettingFields) j[f.name] = s.*f.member;
  j["capacity"] = s.capacity;
  j["seed"] = s.seed;
  return j;
}

// Reading: every access names the key's path in the file, so a message says what is wrong.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("calibration file '" + file + "': " + what);
  }
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object()) fail("'" + path + "' is not an object");
    auto it = j.find(key);
    if (it == j.end()) fail("missing key '" + (path.empty() ? key : path + "." + key) + "'");
    return *it;
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  double real(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) fail("'" + join(path, key) + "' is not a number: " + v.dump());
    return v.get<double>();
  }
  std::int64_t integer(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_number_integer()) fail("'" + join(path, key) + "' is not an integer: " + v.dump());
    return v.get<std::int64_t>();
  }
  std::uint64_t unsigned_integer(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_number_unsigned()) fail("'" + join(path, key) + "' is not an unsigned integer: " + v.dump());
    return v.get<std::uint64_t>();
  }
  bool boolean(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_boolean()) fail("'" + join(path, key) + "' is not true or false: " + v.dump());
    return v.get<bool>();
  }
  std::string text(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_string()) fail("'" + join(path, key) + "' is not a string: " + v.dump());
    return v.get<std::string>();
  }
  const json& array(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_array()) fail("'" + join(path, key) + "' is not an array");
    return v;
  }
  std::uint64_t hash(const json& j, const std::string& key) const {
    const std::string s = text(j, key, "");
    if (s.size() != 16 || s.find_first_not_of("0123456789abcdef") != std::string::npos)
      fail("'" + key + "' is not 16 lower-case hex digits: \"" + s + "\"");
    return std::stoull(s, nullptr, 16);
  }

  firmware::LayerCommands commands(const json& j, const std::string& path) const {
    firmware::LayerCommands c;
    c.layer = std::uint32_t(integer(j, "layer", path));
    c.thickness_mm = real(j, "thickness_mm", path);
    c.silica_mass_fraction = real(j, "silica_mass_fraction", path);
    const std::string substrate = text(j, "substrate", path);
    if (substrate == "rough_floor")
      c.substrate = firmware::Substrate::rough_floor;
    else if (substrate == "previous_layer")
      c.substrate = firmware::Substrate::previous_layer;
    else
      fail("'" + join(path, "substrate") + "' is \"" + substrate + "\", not rough_floor or previous_layer");
    const json& segs = array(j, "segments", path);
    if (segs.empty() || segs.size() > std::size_t(firmware::kMaxSegments))
      fail("'" + join(path, "segments") + "' has " + std::to_string(segs.size()) + " segments, not 1 .. " +
           std::to_string(firmware::kMaxSegments));
    c.segment_count = int(segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const std::string p = join(path, "segments[" + std::to_string(i) + "]");
      auto& s = c.segments[i];
      s.length_mm = real(segs[i], "length_mm", p);
      s.speed_mm_s = real(segs[i], "speed_mm_s", p);
      s.frequency_Hz = real(segs[i], "frequency_Hz", p);
      s.amplitude_mm = real(segs[i], "amplitude_mm", p);
    }
    return c;
  }

  firmware::WindowSettings settings(const json& j) const {
    const std::string p = "window_settings";
    firmware::WindowSettings s;
    for (const auto& f : firmware::kWindowSettingFields) {
      // A file written before a field existed (WindowSettingField::absent) reads as without it.
      if (f.added_later() && j.is_object() && !j.contains(f.name)) {
        s.*f.member = f.absent;
        continue;
      }
      s.*f.member = real(j, f.name, p);
    }
    s.capacity = int(integer(j, "capacity", p));
    s.seed = unsigned_integer(j, "seed", p);
    return s;
  }
};

}  // namespace

json commands_json(const firmware::LayerCommands& c) {
  json segments = json::array();
  for (int i = 0; i < c.segment_count && i < firmware::kMaxSegments; ++i) {
    const auto& s = c.segments[std::size_t(i)];
    segments.push_back({{"length_mm", number(s.length_mm)},
                        {"speed_mm_s", number(s.speed_mm_s)},
                        {"frequency_Hz", number(s.frequency_Hz)},
                        {"amplitude_mm", number(s.amplitude_mm)}});
  }
  return {{"layer", c.layer},
          {"thickness_mm", number(c.thickness_mm)},
          {"silica_mass_fraction", number(c.silica_mass_fraction)},
          {"substrate", c.substrate == firmware::Substrate::previous_layer ? "previous_layer" : "rough_floor"},
          {"segments", segments}};
}

void write_calibration_file(const std::string& path, const CalibrationRecord& record) {
  const firmware::Calibration& c = record.calibration;
  if (c.format_version != firmware::kCalibrationFormatVersion || c.model_version != firmware::kRealtimeModelVersion)
    throw std::invalid_argument("calibration for '" + path + "' has format_version " +
                                std::to_string(c.format_version) + " and model_version " +
                                std::to_string(c.model_version) + "; this build writes " +
                                std::to_string(firmware::kCalibrationFormatVersion) + " and " +
                                std::to_string(firmware::kRealtimeModelVersion));
  const std::uint64_t hash = record.settings.hash();
  if (c.settings_hash != hash)
    throw std::invalid_argument("calibration for '" + path + "': its settings_hash " + hex64(c.settings_hash) +
                                " is not the hash of the window settings given with it (" + hex64(hash) + ")");
  json points = json::array();
  for (const auto& fp : record.points)
    points.push_back({{"role", fp.validation ? "validation" : "fit"},
                      {"commands", commands_json(fp.point.commands)},
                      {"full_engine_porosity", number(fp.point.porosity)},
                      {"porosity_sd", number(fp.point.porosity_sd)},
                      {"seeds", fp.point.seeds}});
  json coefficients = json::array();
  for (double v : c.fitted_coefficients) coefficients.push_back(number(v));
  json mean_maps = json::array();
  for (const auto& m : c.mean_maps)
    if (m.runs > 0)
      mean_maps.push_back({{"runs", m.runs},
                           {"offset", number(m.offset)},
                           {"scale", number(m.scale)},
                           {"residual_sd", number(m.residual_sd)}});
  const json j = {
      {"format_version", c.format_version},
      {"model_version", c.model_version},
      {"settings_hash", hex64(c.settings_hash)},
      {"created_utc", record.created_utc.empty() ? now_utc() : record.created_utc},
      {"window_settings", settings_json(record.settings)},
      {"calibration",
       {{"valid", c.valid},
        {"fitted_coefficients", coefficients},
        {"fitted_basis", "1, v/160, (v/160)^2, Gamma, h/0.28, silica_mass_fraction"},
        {"fitted_residual_sd", number(c.fitted_residual_sd)},
        {"fitted_previous_layer_offset", number(c.fitted_previous_layer_offset)},
        {"silica_rolling_friction", number(c.silica_rolling_friction)},
        {"window_offset", number(c.window_offset)},
        {"window_scale", number(c.window_scale)},
        {"window_residual_sd", number(c.window_residual_sd)},
        {"window_mean_maps", mean_maps},
        {"points", c.points}}},
      {"points", points}};

  // Atomic: a reader never sees half a file, and an interrupted write leaves the old one.
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write calibration file '" + tmp + "': " + std::strerror(errno));
    f << j.dump(2) << "\n";
    f.close();
    if (!f) throw std::runtime_error("cannot write calibration file '" + tmp + "' (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

namespace {

json parse_calibration_json(const Reader& r, const std::string& path) {
  std::ifstream f(path);
  if (!f) r.fail(std::string("cannot open it: ") + std::strerror(errno));
  std::stringstream buffer;
  buffer << f.rdbuf();
  json j;
  try {
    j = json::parse(buffer.str());
  } catch (const json::parse_error& e) {
    // e.g. "[json.exception.parse_error.101] parse error at line 12, column 3: syntax error
    // while parsing object - unexpected end of input": a truncated file says so.
    r.fail(std::string("not valid JSON (truncated or malformed): ") + e.what());
  }
  if (!j.is_object()) r.fail("the document is not a JSON object");
  return j;
}

std::vector<CalibrationFilePoint> read_points(const Reader& r, const json& j) {
  std::vector<CalibrationFilePoint> out;
  const json& points = r.array(j, "points", "");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string p = "points[" + std::to_string(i) + "]";
    CalibrationFilePoint fp;
    const std::string role = r.text(points[i], "role", p);
    if (role != "fit" && role != "validation") r.fail("'" + p + ".role' is \"" + role + "\", not fit or validation");
    fp.validation = role == "validation";
    fp.point.commands = r.commands(r.at(points[i], "commands", p), p + ".commands");
    fp.point.porosity = r.real(points[i], "full_engine_porosity", p);
    fp.point.porosity_sd = r.real(points[i], "porosity_sd", p);
    fp.point.seeds = int(r.integer(points[i], "seeds", p));
    out.push_back(fp);
  }
  return out;
}

}  // namespace

std::vector<CalibrationFilePoint> read_calibration_points(const std::string& path) {
  const Reader r{path};
  const json j = parse_calibration_json(r, path);
  const std::int64_t format_version = r.integer(j, "format_version", "");
  if (format_version != firmware::kCalibrationFormatVersion)
    r.fail("made for format_version " + std::to_string(format_version) + "; this build reads format_version " +
           std::to_string(firmware::kCalibrationFormatVersion));
  return read_points(r, j);
}

CalibrationRecord read_calibration_file(const std::string& path, const firmware::WindowSettings& expected_settings) {
  const Reader r{path};
  const json j = parse_calibration_json(r, path);

  // Versions first: a file of another layout may have any other keys.
  const std::int64_t format_version = r.integer(j, "format_version", "");
  const std::int64_t model_version = r.integer(j, "model_version", "");
  if (format_version != firmware::kCalibrationFormatVersion || model_version != firmware::kRealtimeModelVersion)
    r.fail("made for format_version " + std::to_string(format_version) + ", model_version " +
           std::to_string(model_version) + "; this build reads format_version " +
           std::to_string(firmware::kCalibrationFormatVersion) + ", model_version " +
           std::to_string(firmware::kRealtimeModelVersion) + " (rerun `recoat calibrate`)");
  const std::uint64_t file_hash = r.hash(j, "settings_hash");
  const std::uint64_t expected_hash = expected_settings.hash();
  if (file_hash != expected_hash)
    r.fail("fitted for window settings with hash " + hex64(file_hash) + ", but the predictor runs settings with hash " +
           hex64(expected_hash) + " (its window_settings list what it was fitted for; rerun `recoat calibrate`)");

  CalibrationRecord rec;
  rec.created_utc = r.text(j, "created_utc", "");
  rec.settings = r.settings(r.at(j, "window_settings", ""));
  if (rec.settings.hash() != file_hash)
    r.fail("its window_settings do not hash to its settings_hash " + hex64(file_hash) + " (edited by hand?)");

  const json& cj = r.at(j, "calibration", "");
  const std::string cp = "calibration";
  firmware::Calibration& c = rec.calibration;
  c.format_version = int(format_version);
  c.model_version = int(model_version);
  c.settings_hash = file_hash;
  c.valid = r.boolean(cj, "valid", cp);
  const json& coefficients = r.array(cj, "fitted_coefficients", cp);
  if (coefficients.size() != c.fitted_coefficients.size())
    r.fail("'calibration.fitted_coefficients' has " + std::to_string(coefficients.size()) + " numbers, not " +
           std::to_string(c.fitted_coefficients.size()));
  for (std::size_t i = 0; i < coefficients.size(); ++i) {
    const json& v = coefficients[i];
    if (!v.is_number() && !v.is_null())
      r.fail("'calibration.fitted_coefficients[" + std::to_string(i) + "]' is not a number: " + v.dump());
    c.fitted_coefficients[i] = v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
  }
  c.fitted_residual_sd = r.real(cj, "fitted_residual_sd", cp);
  c.fitted_previous_layer_offset = r.real(cj, "fitted_previous_layer_offset", cp);
  c.silica_rolling_friction = r.real(cj, "silica_rolling_friction", cp);
  c.window_offset = r.real(cj, "window_offset", cp);
  c.window_scale = r.real(cj, "window_scale", cp);
  c.window_residual_sd = r.real(cj, "window_residual_sd", cp);
  // Optional: files written before the maps for K-run means have none (the predictor then
  // answers with one run).
  if (cj.contains("window_mean_maps")) {
    const json& maps = r.array(cj, "window_mean_maps", cp);
    for (std::size_t i = 0; i < maps.size(); ++i) {
      const std::string mp = cp + ".window_mean_maps[" + std::to_string(i) + "]";
      const std::int64_t runs = r.integer(maps[i], "runs", mp);
      if (runs < 2 || runs > firmware::kMaxWindowRuns)
        r.fail("'" + mp + ".runs' = " + std::to_string(runs) + " is outside 2 .. " +
               std::to_string(firmware::kMaxWindowRuns));
      firmware::Calibration::MeanMap& m = c.mean_maps[std::size_t(runs - 1)];
      m.runs = int(runs);
      m.offset = r.real(maps[i], "offset", mp);
      m.scale = r.real(maps[i], "scale", mp);
      m.residual_sd = r.real(maps[i], "residual_sd", mp);
    }
  }
  c.points = int(r.integer(cj, "points", cp));

  rec.points = read_points(r, j);
  return rec;
}

}  // namespace recoat::sim
