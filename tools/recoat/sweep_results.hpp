// The results of a `recoat sweep`: what one run leaves in DIR/runs/<id>.json, and the summary
// of every point over its seeds (Grubbs' outlier screen, mean ± sample sd, per quantity) as the
// tables DIR/sweep.csv and DIR/runs.csv and the document DIR/sweep.json (what --json prints).
//
// One number per run and quantity: the mean over the run's measured layers (every layer
// run_recoating measured, default) or over a chosen range of them (--layers K or K-M, layer
// indices from 0). Each quantity is screened on its own: a seed that is an outlier in porosity
// need not be one in shear force, so each quantity has its own kept count; `kept_seeds` of a
// point is porosity's, the quantity the reference study's repeats are about.
#pragma once

#include "tools/recoat/sweep_plan.hpp"

#include "sim/analysis/layer_metrics.hpp"
#include "sim/analysis/statistics.hpp"
#include "sim/process/recoating_run.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace recoat::cli {

// One layer's metrics as JSON (every LayerMetrics field under its own name; non-finite values
// are written as null) and back (null reads as NaN; throws std::invalid_argument naming `where`
// and the key for a missing or mistyped one). The same object is each entry of `layers` in
// `recoat run --json` and in a sweep's run files.
nlohmann::json layer_json(const sim::LayerMetrics& m);
sim::LayerMetrics layer_from_json(const nlohmann::json& j, const std::string& where);

// What a run file holds.
struct RunRecord {
  std::string id;
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::vector<sim::LayerMetrics> layers;
  sim::MassAccount mass;
  std::uint64_t steps = 0;
  double simulated_time_s = 0;
  double wall_time_s = 0;
  double time_step_s = 0;
  std::size_t peak_bodies = 0;
  double first_charge_kg = 0;           // 0 in run files written before it was kept (2026-12-21)
  std::vector<std::string> log;
  std::vector<std::string> warnings;    // sim::RecoatingResult::warnings (none in older files)
};

RunRecord run_record(const SweepRun& run, const sim::RecoatingResult& result);
nlohmann::json run_record_json(const RunRecord& record);
// Throws std::invalid_argument naming `where` (the file) for a missing or mistyped key.
RunRecord run_record_from_json(const nlohmann::json& j, const std::string& where);

// Writes DIR/runs/<id>.json atomically (temporary, then rename): a run killed while writing
// leaves no file, so it is redone, never half-read.
void write_run_record(const std::string& path, const RunRecord& record);
// The record in the file, or nothing if the file does not exist. A file that exists but cannot
// be read as this run's record (truncated, another run's id) gives nothing and a reason.
std::optional<RunRecord> read_run_record(const std::string& path, const SweepRun& run, std::string* problem);

// Which layers a run's value is the mean of: all (first = last = -1) or first..last inclusive.
struct LayerSelection {
  int first = -1, last = -1;
  bool all() const { return first < 0; }
  std::string text() const;  // "all", "3", "2-4"
};
// "all", "K" or "K-M" (K <= M, layer indices from 0). Throws std::invalid_argument.
LayerSelection parse_layer_selection(const std::string& text);

// The quantities summarised per point: name (the stem of the JSON/CSV keys) and unit.
struct SweepQuantity {
  std::string name;   // porosity, particle_volume_mm3, bond_shear_force_mN, ...
  std::string meaning;
};
const std::vector<SweepQuantity>& sweep_quantities();

// A run's value of each quantity (in sweep_quantities() order), the mean over the selected
// layers. Throws std::invalid_argument naming the run if it has no layer in the selection.
std::vector<double> run_values(const RunRecord& record, const LayerSelection& layers);

struct FailedRun {
  std::size_t run = 0;      // index in SweepPlan::runs
  std::string reason;       // "exit status 1: <message>", "killed by signal 9 (Killed)"
};

struct QuantitySummary {
  std::vector<std::uint64_t> seeds;     // seeds with a value, ascending
  std::vector<double> values;           // one per seed
  std::vector<std::uint64_t> outlier_seeds;  // removed by Grubbs, in removal order
  sim::OutlierScreen screen;            // empty tests when fewer than 3 values
  double mean = 0, sd = 0;              // NaN when nothing is kept / fewer than two kept
  std::size_t kept = 0;
};

struct PointSummary {
  std::size_t point = 0;
  std::vector<std::uint64_t> finished_seeds;
  std::vector<FailedRun> failed;
  std::vector<QuantitySummary> quantities;  // sweep_quantities() order
  double wall_time_s = 0;                   // sum over its finished runs
};

// records[r] is run r's record if it finished. Throws std::invalid_argument if records' size
// differs from the plan's run count, or as run_values.
std::vector<PointSummary> summarise_sweep(const SweepPlan& plan, const std::vector<std::optional<RunRecord>>& records,
                                          const std::vector<FailedRun>& failed, const LayerSelection& layers,
                                          const sim::GrubbsSettings& grubbs);

// The swept values of a point for JSON: a number when the value's text is one, else a string.
nlohmann::json point_values_json(const SweepPlan& plan, const SweepPoint& point);

// DIR/sweep.json and --json: {"format_version", "scene", "swept", "seeds", "layers", "grubbs",
// "points": [...], "failed_runs": [...]}; keys in docs/cli.md.
nlohmann::json sweep_json(const SweepPlan& plan, const std::vector<PointSummary>& points,
                          const std::vector<std::optional<RunRecord>>& records, const LayerSelection& layers,
                          const sim::GrubbsSettings& grubbs);

// sweep.csv: one row per point (swept columns, seeds, kept_seeds, then per quantity
// <q>_mean, <q>_sd, <q>_kept). runs.csv: one row per planned run (run, point, swept columns,
// seed, status, the quantities, wall_s); a run not done has status "failed" or "missing" and
// empty values.
void write_sweep_tables(const std::string& sweep_csv, const std::string& runs_csv, const SweepPlan& plan,
                        const std::vector<PointSummary>& points,
                        const std::vector<std::optional<RunRecord>>& records, const LayerSelection& layers);

}  // namespace recoat::cli
