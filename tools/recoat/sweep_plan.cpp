#include "tools/recoat/sweep_plan.hpp"

#include "tools/recoat/read_number.hpp"

#include "sim/output/number_text.hpp"

#include <charconv>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

namespace recoat::cli {
namespace {

// The process keys a sweep usually varies (docs/scenes.md, [process]).
const std::map<std::string, std::string>& short_names() {
  static const std::map<std::string, std::string> names = {
      {"speed_mm_s", "process.recoater.speed_mm_s"},
      {"silica_mass_fraction", "process.sand.silica_mass_fraction"},
      {"frequency_Hz", "process.vibration.frequency_Hz"},
      {"amplitude_mm", "process.vibration.amplitude_mm"},
      {"slot_width_mm", "process.recoater.slot_width_mm"},
      {"layer_thickness_mm", "process.layer_thickness_mm"},
      {"layers", "process.layers"},
  };
  return names;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_list(const std::string& list, const std::string& what) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto comma = list.find(',', start);
    const std::string part = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (part.empty()) throw std::invalid_argument(what + ": empty value in '" + list + "'");
    parts.push_back(part);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::set<std::string> seen;
  for (const auto& p : parts)
    if (!seen.insert(p).second) throw std::invalid_argument(what + ": value '" + p + "' is given twice");
  return parts;
}

std::string last_component(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string point_id(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "p%03zu", index);
  return buffer;
}

}  // namespace

std::string resolve_sweep_key(const std::string& key) {
  if (key.find('.') != std::string::npos) return key;
  const auto& names = short_names();
  const auto it = names.find(key);
  if (it != names.end()) return it->second;
  std::string known;
  for (const auto& [name, path] : names) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("'" + key + "' is neither a full scene key (table.key) nor one of the short names " +
                              known);
}

SweepAxis parse_vary(const std::string& argument) {
  const std::string what = "--vary " + argument;
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(what + ": expected KEY=v1,v2,...");
  SweepAxis axis;
  try {
    axis.key = resolve_sweep_key(trim(argument.substr(0, eq)));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  if (axis.key == "scene.seed")
    throw std::invalid_argument(what + ": the seed is not swept with --vary; use --seeds N");
  axis.values = split_list(argument.substr(eq + 1), what);
  for (const auto& v : axis.values) axis.labels.push_back(last_component(axis.key) + " " + v);
  return axis;
}

std::optional<double> silica_mass_fraction_of_ratio(const std::string& ratio) {
  const auto colon = ratio.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const auto silica = parse_number(trim(ratio.substr(0, colon)));
  const auto ceramsite = parse_number(trim(ratio.substr(colon + 1)));
  if (!silica || !ceramsite || !(*silica >= 0) || !(*ceramsite >= 0) || !(*silica + *ceramsite > 0)) return std::nullopt;
  return *silica / (*silica + *ceramsite);
}

SweepAxis ratio_axis(const std::string& list) {
  const std::string what = "--ratios " + list;
  SweepAxis axis;
  axis.key = "process.sand.silica_mass_fraction";
  std::set<std::string> seen;
  for (const auto& part : split_list(list, what)) {
    const auto silica_fraction = silica_mass_fraction_of_ratio(part);
    if (!silica_fraction)
      throw std::invalid_argument(what + ": '" + part +
                                  "' is not silica:ceramsite parts by mass (two numbers >= 0, e.g. 3:7)");
    const std::string fraction = sim::number_text(*silica_fraction);
    if (!seen.insert(fraction).second)
      throw std::invalid_argument(what + ": '" + part + "' is the same mass fraction as an earlier ratio");
    axis.values.push_back(fraction);
    axis.labels.push_back("ratio " + part);
  }
  return axis;
}

SweepAxis speed_axis(const std::string& list) {
  const std::string what = "--speeds " + list;
  SweepAxis axis;
  axis.key = "process.recoater.speed_mm_s";
  for (const auto& part : split_list(list, what)) {
    const auto v = parse_number(part);
    if (!v || !(*v > 0)) throw std::invalid_argument(what + ": '" + part + "' is not a speed in mm/s above 0");
    axis.values.push_back(part);
    axis.labels.push_back("speed " + part);
  }
  return axis;
}

void name_columns(std::vector<SweepAxis>& axes) {
  std::map<std::string, int> uses;
  std::set<std::string> keys;
  for (const auto& a : axes) {
    if (!keys.insert(a.key).second)
      throw std::invalid_argument("the scene key " + a.key + " is swept twice (--vary, --ratios, --speeds)");
    ++uses[last_component(a.key)];
  }
  for (auto& a : axes) a.column = uses[last_component(a.key)] > 1 ? a.key : last_component(a.key);
}

std::optional<double> numeric_value(const std::string& toml_text) {
  std::string t;
  for (char c : toml_text)
    if (c != '_') t += c;  // TOML allows 1_000
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  return parse_number(t);
}

SweepPlan make_sweep_plan(std::string scene_origin, std::string scene_text,
                          std::vector<std::string> common_overrides, std::vector<SweepAxis> axes, int seeds,
                          std::uint64_t base_seed) {
  if (seeds < 1) throw std::invalid_argument("--seeds must be at least 1, got " + std::to_string(seeds));
  if (axes.empty())
    throw std::invalid_argument("nothing to sweep: give --vary KEY=v1,v2,..., --ratios or --speeds");
  for (const auto& a : axes)
    if (a.values.empty()) throw std::invalid_argument("sweep key " + a.key + " has no values");
  name_columns(axes);

  SweepPlan plan;
  plan.scene_origin = std::move(scene_origin);
  plan.scene_text = std::move(scene_text);
  plan.common_overrides = std::move(common_overrides);
  plan.axes = std::move(axes);
  plan.seeds = seeds;
  plan.base_seed = base_seed;

  std::size_t count = 1;
  for (const auto& a : plan.axes) count *= a.values.size();
  for (std::size_t p = 0; p < count; ++p) {
    SweepPoint point;
    point.index = p;
    point.id = point_id(p);
    point.value_index.resize(plan.axes.size());
    std::size_t rest = p;
    for (std::size_t a = plan.axes.size(); a-- > 0;) {  // last axis varies fastest
      point.value_index[a] = rest % plan.axes[a].values.size();
      rest /= plan.axes[a].values.size();
    }
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      const auto& axis = plan.axes[a];
      point.overrides.push_back(axis.key + "=" + axis.values[point.value_index[a]]);
      point.label += (point.label.empty() ? "" : " ") + axis.labels[point.value_index[a]];
    }
    plan.points.push_back(point);
  }
  for (const auto& point : plan.points) {
    for (int k = 0; k < seeds; ++k) {
      SweepRun run;
      run.index = plan.runs.size();
      run.point = point.index;
      run.repeat = k;
      run.seed = base_seed + std::uint64_t(k);
      run.id = point.id + "_seed" + std::to_string(run.seed);
      run.overrides = plan.common_overrides;
      run.overrides.insert(run.overrides.end(), point.overrides.begin(), point.overrides.end());
      run.overrides.push_back("scene.seed=" + std::to_string(run.seed));
      plan.runs.push_back(run);
    }
  }
  return plan;
}

nlohmann::json plan_identity(const SweepPlan& plan) {
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : plan.axes) axes.push_back({{"key", a.key}, {"values", a.values}});
  return {{"format_version", 1},
          {"scene_text", plan.scene_text},
          {"overrides", plan.common_overrides},
          {"axes", axes},
          {"seeds", plan.seeds},
          {"base_seed", plan.base_seed}};
}

std::vector<std::string> plan_differences(const nlohmann::json& stored, const nlohmann::json& current) {
  std::vector<std::string> out;
  const auto text = [](const nlohmann::json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); };
  for (const auto& [key, now] : current.items()) {
    if (!stored.contains(key)) {
      out.push_back(key + ": missing in the directory's plan");
      continue;
    }
    const auto& before = stored.at(key);
    if (before == now) continue;
    if (key == "scene_text")
      out.push_back("scene: the scene text differs from the one the sweep was started with");
    else
      out.push_back(key + ": " + text(before) + " in the directory, " + text(now) + " now");
  }
  return out;
}

bool adds_seeds_only(const nlohmann::json& stored, const nlohmann::json& current) {
  if (!stored.contains("seeds") || !stored.at("seeds").is_number_integer() || !current.contains("seeds")) return false;
  if (current.at("seeds").get<int>() <= stored.at("seeds").get<int>()) return false;
  nlohmann::json grown = stored;
  grown["seeds"] = current.at("seeds");
  return plan_differences(grown, current).empty();
}

std::vector<std::size_t> runs_to_do(const SweepPlan& plan, const std::vector<bool>& finished) {
  if (finished.size() != plan.runs.size())
    throw std::invalid_argument("runs_to_do: " + std::to_string(finished.size()) + " flags for " +
                                std::to_string(plan.runs.size()) + " runs");
  std::vector<std::size_t> todo;
  for (std::size_t r = 0; r < plan.runs.size(); ++r)
    if (!finished[r]) todo.push_back(r);
  return todo;
}

}  // namespace recoat::cli
