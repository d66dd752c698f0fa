// Shared pieces of the real-time commands (realtime_common.hpp).
#include "tools/recoat/realtime_common.hpp"
#include "tools/recoat/read_number.hpp"
#include "tools/recoat/sweep_plan.hpp"

#include "sim/calibration/calibration_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace recoat::cli {

std::string shipped_calibration_path() { return std::string(RECOAT_SOURCE_DIR) + "/tools/recoat/data/calibration.json"; }

void add_command_options(CLI::App* cmd, CommandOptions& o) {
  cmd->add_option("--speed", o.speed_mm_s, "recoater speed, mm/s (default 160)");
  cmd->add_option("--frequency", o.frequency_Hz, "vibration frequency, Hz (default 100)");
  cmd->add_option("--amplitude", o.amplitude_mm, "vibration amplitude, mm (default 0.05)");
  cmd->add_option("--thickness", o.thickness_mm, "layer thickness, mm (default 0.28)");
  cmd->add_option("--mix", o.mix, "silica:ceramsite by mass, e.g. 3:7 (overrides --silica-mass-fraction)");
  cmd->add_option("--silica-mass-fraction", o.silica_mass_fraction, "silica's share by mass (default 0.3)");
  cmd->add_option("--pass-length", o.pass_length_mm, "pass length, mm (default 180, the 1:10 bench)");
  cmd->add_option("--segments", o.segments,
                  "stretches of the pass, LENGTH_MM:SPEED_MM_S[:FREQ_HZ:AMP_MM] each (replaces --speed etc.)");
  cmd->add_option("--substrate", o.substrate, "rough_floor (first layer) or previous_layer");
}

firmware::LayerCommands layer_commands(const CommandOptions& o) {
  firmware::LayerCommands c;
  c.thickness_mm = o.thickness_mm;
  c.silica_mass_fraction = o.silica_mass_fraction;
  if (!o.mix.empty()) {
    const auto fraction = silica_mass_fraction_of_ratio(o.mix);
    if (!fraction) throw std::invalid_argument("--mix " + o.mix + ": expected SILICA:CERAMSITE, e.g. 3:7");
    c.silica_mass_fraction = *fraction;
  }
  if (o.substrate == "rough_floor") c.substrate = firmware::Substrate::rough_floor;
  else if (o.substrate == "previous_layer") c.substrate = firmware::Substrate::previous_layer;
  else throw std::invalid_argument("--substrate " + o.substrate + ": expected rough_floor or previous_layer");
  if (o.segments.empty()) {
    c.segment_count = 1;
    c.segments[0] = {o.pass_length_mm, o.speed_mm_s, o.frequency_Hz, o.amplitude_mm};
  } else {
    if (int(o.segments.size()) > firmware::kMaxSegments)
      throw std::invalid_argument("--segments: at most " + std::to_string(firmware::kMaxSegments) + " segments");
    c.segment_count = int(o.segments.size());
    for (std::size_t i = 0; i < o.segments.size(); ++i) {
      std::vector<double> v;
      std::istringstream in(o.segments[i]);
      std::string part;
      while (std::getline(in, part, ':')) {
        const std::optional<double> x = parse_number(part);
        if (!x) throw std::invalid_argument("--segments " + o.segments[i] + ": '" + part + "' is not a number");
        v.push_back(*x);
      }
      if (v.size() != 2 && v.size() != 4)
        throw std::invalid_argument("--segments " + o.segments[i] + ": expected LENGTH:SPEED or LENGTH:SPEED:FREQ:AMP");
      c.segments[i] = {v[0], v[1], v.size() == 4 ? v[2] : o.frequency_Hz, v.size() == 4 ? v[3] : o.amplitude_mm};
    }
  }
  return c;
}

firmware::WindowSettings window_settings(const std::vector<std::string>& assignments) {
  firmware::WindowSettings s;
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    const std::string key = a.substr(0, eq), text = eq == std::string::npos ? "" : a.substr(eq + 1);
    const std::optional<double> number = parse_number(text);
    if (eq == std::string::npos || !number) throw std::invalid_argument("--window " + a + ": expected KEY=NUMBER");
    const double v = *number;
    const auto field = std::find_if(firmware::kWindowSettingFields.begin(), firmware::kWindowSettingFields.end(),
                                    [&](const auto& f) { return key == f.name; });
    const bool whole = v == std::floor(v);
    if (field != firmware::kWindowSettingFields.end()) {
      s.*field->member = v;
    } else if (key == "capacity" && whole && v >= 0 && v <= 1e9) {
      s.capacity = int(v);
    } else if (key == "seed" && whole && v >= 0 && v < 1.8e19) {
      s.seed = std::uint64_t(v);
    } else if (key == "capacity" || key == "seed") {
      throw std::invalid_argument("--window " + a + ": " + key + " must be a whole number >= 0");
    } else {
      std::string names;
      for (const auto& f : firmware::kWindowSettingFields) names += std::string(f.name) + ", ";
      throw std::invalid_argument("--window " + a + ": unknown key '" + key + "' (" + names + "capacity, seed)");
    }
  }
  // The core's own checks (they live in its constructor; allocating one window is cheap next to
  // any run): settings it refuses are the problem to report, before a calibration is looked up
  // for them or a design is run with them.
  { const firmware::WindowDem check(firmware::SandAndMachine{}, s); }
  return s;
}

firmware::Calibration load_calibration(const std::string& path, const firmware::WindowSettings& settings) {
  return sim::read_calibration_file(path.empty() ? shipped_calibration_path() : path, settings).calibration;
}

nlohmann::json prediction_json(const firmware::Prediction& p) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json profile = nlohmann::json::array();
  for (int k = 0; k < p.profile_cells; ++k) profile.push_back(number(p.profile[k]));
  const bool answer = p.fidelity != firmware::Fidelity::none;
  return {{"porosity", answer ? number(p.porosity) : nlohmann::json(nullptr)},
          {"porosity_sd", answer ? number(p.porosity_sd) : nlohmann::json(nullptr)},
          {"porosity_profile", profile},
          {"fidelity", firmware::fidelity_name(p.fidelity)},
          {"window_runs", p.window_runs},
          {"window_runs_from_earlier_layers", p.window_runs_from_earlier_layers},
          {"window_warm_start", p.window_warm_start},
          {"compute_s", p.compute_s},
          {"deadline_met", p.deadline_met},
          {"error", firmware::predict_error_name(p.error)},
          {"message", std::string(p.message.data())}};
}

}  // namespace recoat::cli
