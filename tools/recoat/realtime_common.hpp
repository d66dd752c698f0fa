// What `recoat predict`, `recoat pareto` and `recoat bench` share about the real-time model:
// the layer's commands from the command line, the shipped calibration, a prediction as JSON
// (the commands as JSON: sim::commands_json, sim/calibration/calibration_file.hpp).
#pragma once

#include "firmware_model/calibration.hpp"
#include "firmware_model/predictor.hpp"
#include "firmware_model/window_dem.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace recoat::cli {

// The calibration shipped with the source (made by `recoat calibrate` from the design of
// experiments, docs/accuracy.md).
std::string shipped_calibration_path();

// One layer's commands as options: --speed, --frequency, --amplitude, --thickness, --mix or
// --silica-mass-fraction, --segments, --substrate.
struct CommandOptions {
  double speed_mm_s = 160;
  double frequency_Hz = 100;
  double amplitude_mm = 0.05;
  double thickness_mm = 0.28;
  std::string mix;                   // "3:7" silica:ceramsite by mass; overrides the fraction
  double silica_mass_fraction = 0.3;
  double pass_length_mm = 180;       // the 1:10 bench's pass (reference README)
  std::vector<std::string> segments; // "LENGTH:SPEED[:FREQ:AMP]" each, replacing the single one
  std::string substrate = "rough_floor";
};
void add_command_options(CLI::App* cmd, CommandOptions& o);
// Throws std::invalid_argument naming the option for text that does not parse.
firmware::LayerCommands layer_commands(const CommandOptions& o);

// Loads `path` for `settings` ("" = the shipped file); throws std::runtime_error with the
// reason (sim/calibration/calibration_file.hpp) when it is missing, of another version or made
// for other settings.
// WindowSettings from "KEY=VALUE" texts (`--window width_mm=1.2`): the defaults with those
// fields changed. Throws std::invalid_argument naming an unknown key, a value that is not a
// number, or settings the window DEM refuses (its constructor's message). A calibration is tied
// to its settings (by hash), so changed settings need their own.
firmware::WindowSettings window_settings(const std::vector<std::string>& assignments);

firmware::Calibration load_calibration(const std::string& path, const firmware::WindowSettings& settings);

nlohmann::json prediction_json(const firmware::Prediction& p);

}  // namespace recoat::cli
