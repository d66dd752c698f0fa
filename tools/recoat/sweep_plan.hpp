// The plan of a `recoat sweep`: which scene keys are swept over which values, the points (the
// full product of the value lists), the runs (each point × each seed) with the scene overrides
// each run applies, and the identity of a plan that decides whether a rerun into the same
// output directory resumes it or is refused. No I/O and no simulation here, so that the logic
// is tested on its own (tests/tools/sweep_test.cpp).
//
// Seeds: run k (0-based) of every point sets scene.seed = base_seed + k, base_seed being the
// scene's own seed (after --set overrides). The same seeds at every point make the points
// paired samples: a difference between two points is not a difference of random packings.
//
// Column names: a swept key is named in the tables by its last path component
// (`process.recoater.speed_mm_s` -> `speed_mm_s`) unless two swept keys share it, then by the
// whole path.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace recoat::cli {

struct SweepAxis {
  std::string key;                   // full scene key path, e.g. process.recoater.speed_mm_s
  std::string column;                // name in tables and JSON (set by name_columns)
  std::vector<std::string> values;   // TOML text of each value, as it is set in the scene
  std::vector<std::string> labels;   // how progress lines name each value ("ratio 3:7")
};

// Short names accepted by --vary for the process keys, e.g. speed_mm_s ->
// process.recoater.speed_mm_s. A key containing a '.' is taken as a full path.
std::string resolve_sweep_key(const std::string& key);

// "KEY=v1,v2,..." (--vary). Throws std::invalid_argument naming the argument for a missing '=',
// an empty or repeated value, an unknown short name, or scene.seed (swept with --seeds).
SweepAxis parse_vary(const std::string& argument);
// "3:7" (silica:ceramsite parts by mass) -> 0.3; nothing unless two numbers >= 0 with a
// positive sum. The one reading of a mixing ratio (--ratios here, --mix of predict and bench).
std::optional<double> silica_mass_fraction_of_ratio(const std::string& ratio);
// "1:9,3:7,5:5" (--ratios, silica:ceramsite by mass) -> process.sand.silica_mass_fraction
// 0.1, 0.3, 0.5. Throws std::invalid_argument for a part that is not "a:b" with a, b >= 0,
// a + b > 0.
SweepAxis ratio_axis(const std::string& list);
// "120,160,200" (--speeds, mm/s) -> process.recoater.speed_mm_s. Values must be numbers > 0.
SweepAxis speed_axis(const std::string& list);

// Sets each axis's column (see above). Throws std::invalid_argument if a key is swept twice.
void name_columns(std::vector<SweepAxis>& axes);

// The value as a number if its TOML text is one ("160", "0.3", "1e-3"), for charts.
std::optional<double> numeric_value(const std::string& toml_text);

struct SweepPoint {
  std::size_t index = 0;
  std::string id;                          // "p003": file names, runs.csv
  std::vector<std::size_t> value_index;    // per axis
  std::vector<std::string> overrides;      // "key=value" per axis
  std::string label;                       // "ratio 3:7 speed 160"
};

struct SweepRun {
  std::size_t index = 0;                   // in SweepPlan::runs
  std::size_t point = 0;
  int repeat = 0;                          // k = 0 .. seeds-1
  std::uint64_t seed = 0;                  // base_seed + k
  std::string id;                          // "p003_seed7": runs/<id>.json
  std::vector<std::string> overrides;      // --set ones, the point's, then scene.seed
};

struct SweepPlan {
  std::string scene_origin;                // file path or "<default scene>"
  std::string scene_text;                  // the TOML text the runs start from
  std::vector<std::string> common_overrides;  // --set, in order
  std::vector<SweepAxis> axes;
  int seeds = 0;
  std::uint64_t base_seed = 0;
  std::vector<SweepPoint> points;          // the product of the axes, last axis fastest
  std::vector<SweepRun> runs;              // point-major, then seed
};

// Builds points and runs. Names the columns. Throws std::invalid_argument for seeds < 1, no
// axis, or an axis without values. With no axis at all the plan is refused too: a sweep of
// nothing is `recoat run`.
SweepPlan make_sweep_plan(std::string scene_origin, std::string scene_text,
                          std::vector<std::string> common_overrides, std::vector<SweepAxis> axes,
                          int seeds, std::uint64_t base_seed);

// What a rerun must match to resume: scene text, overrides, axes, seeds and base seed. (The
// scene's path is recorded but not compared: the same text from another path is the same
// sweep. Options that only change how finished runs are summarised are not part of it.)
nlohmann::json plan_identity(const SweepPlan& plan);
// Empty if the two identities are the same sweep, else one line per difference, saying what
// differs ("seeds: 5 in the directory, 3 now").
std::vector<std::string> plan_differences(const nlohmann::json& stored, const nlohmann::json& current);
// True if `current` is `stored` with more seeds and nothing else changed: run k of a point has
// the same scene seed whatever the count, so the runs done are kept and only the new seeds run.
bool adds_seeds_only(const nlohmann::json& stored, const nlohmann::json& current);

// The runs of `plan` that still need doing, given which run files exist.
std::vector<std::size_t> runs_to_do(const SweepPlan& plan, const std::vector<bool>& finished);

}  // namespace recoat::cli
