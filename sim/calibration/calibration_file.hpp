// The calibration file: a firmware::Calibration (firmware_model/calibration.hpp) as JSON, with
// what it was made from, written by `recoat calibrate` and read by whatever runs the real-time
// predictor. The firmware layer only holds the numbers; versions, provenance and refusal live
// here, at the edge.
//
// The file (keys: docs/cli.md, `recoat calibrate`) holds:
//  - format_version (firmware::kCalibrationFormatVersion) and model_version
//    (firmware::kRealtimeModelVersion): a file of another layout or made for another reduced
//    model describes something else and is refused;
//  - settings_hash (16 hex digits of WindowSettings::hash()) and the WindowSettings fields
//    themselves, for a reader to see what the window map was fitted for; a file whose hash is not
//    that of the settings the caller runs with is refused (the map offset + scale is only valid
//    for the window it was fitted on);
//  - every Calibration field, the points it was fitted on and the held-out validation points
//    (commands and full-engine porosity), and when it was made (UTC, ISO 8601).
// Numbers are written with the shortest text that reads back as the same double (nlohmann_json),
// so a round trip is bit-exact; a non-finite number is written as null and read back as NaN.
#pragma once

#include "firmware_model/calibration.hpp"
#include "firmware_model/calibration_fit.hpp"
#include "firmware_model/window_dem.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace recoat::sim {

// A full-engine result kept in the file.
struct CalibrationFilePoint {
  firmware::CalibrationPoint point;  // commands, full-engine porosity (mean over seeds), sd, seeds
  bool validation = false;           // held out: not fitted on, kept to check the fit
};

struct CalibrationRecord {
  firmware::Calibration calibration;
  firmware::WindowSettings settings;   // what calibration.settings_hash is the hash of
  std::vector<CalibrationFilePoint> points;
  std::string created_utc;             // "2025-01-31T12:00:00Z"; empty: write() fills in now
};

// Writes the record (atomically: a temporary file beside it, then a rename). Throws
// std::runtime_error naming the file if it cannot be written, and std::invalid_argument if
// calibration.settings_hash is not settings.hash() or the versions are not this build's.
void write_calibration_file(const std::string& path, const CalibrationRecord& record);

// Reads and checks a file. Throws std::runtime_error with a message naming the file when it
// cannot be read, is not valid JSON (truncated, malformed: the parser's position and reason),
// lacks a key or has one of the wrong type (the key is named), has another format_version or
// model_version (both versions named: the file's and this build's), or has a settings_hash
// other than expected_settings.hash() (both hashes named).
CalibrationRecord read_calibration_file(const std::string& path, const firmware::WindowSettings& expected_settings);

// Reads only the full-engine points of a file (to fit again on them, `recoat calibrate
// --points`): any model_version and window settings, as the points are the full engine's and do
// not depend on the reduced model. Refuses, as above, a file that cannot be read or parsed, of
// another format_version, or with a malformed point.
std::vector<CalibrationFilePoint> read_calibration_points(const std::string& path);

// The commands of a layer as the JSON object the file and the commands' --json use (`recoat
// calibrate`, `predict`, `pareto`): layer, thickness_mm, silica_mass_fraction, substrate
// ("rough_floor" / "previous_layer"), segments (array of length_mm, speed_mm_s, frequency_Hz,
// amplitude_mm). Non-finite numbers are null.
nlohmann::json commands_json(const firmware::LayerCommands& commands);

}  // namespace recoat::sim
