// What `recoat bridge` and `recoat replay` share: the model behind the bridge (the real-time
// predictor with the shipped calibration), the log (opened or reported as unavailable), and the
// options that set both.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "bridge/job_log.hpp"
#include "bridge/shadow_bridge.hpp"
#include "firmware_model/realtime_predictor.hpp"

namespace recoat::cli {

struct BridgeOptions {
  std::string db;                 // the SQLite log
  std::string calibration;        // "" = the shipped calibration
  bool no_calibration = false;
  double deadline_s = 2.0;
  double stale_after_s = 5.0;
  std::size_t prediction_queue = 32;
  int window_runs = 1;            // window DEM seeds averaged per layer (RealtimePredictor)
  bool no_layer_pooling = false;  // do not pool the runs of earlier like layers (RealtimePredictor)
};
void add_bridge_options(CLI::App* cmd, BridgeOptions& o, const std::string& default_db);

// Throws std::invalid_argument for option values out of range.
bridge::BridgeSettings bridge_settings(const BridgeOptions& o);

// The real-time predictor the bridge asks (window DEM with its ladder, calibrated).
std::unique_ptr<firmware::RealtimePredictor> bridge_predictor(const BridgeOptions& o);

// The line printed per layer once its transaction has committed: what a supervisor (or the
// SIGKILL test) reads as "this layer is safe in the log". `prefix` leads it ("committed " for
// the daemon). Null when `enabled` is false.
std::function<void(const bridge::LayerRecord&)> committed_layer_printer(bool enabled, std::string prefix);

// Tells `bridge` and the user what state the log is in: unavailable (`why`; the bridge reports it
// as degraded and goes on predicting) or holding a job the bridge resumes.
void report_log_state(const std::string& command, bridge::ShadowBridge& bridge, bridge::JobLog* log,
                      const std::string& why, const std::string& db);

// Opens the log (creating its folder). On failure returns null and sets `why`: the bridge then
// runs without a log and reports it in its status (a read-only disk must not stop predictions).
std::unique_ptr<bridge::JobLog> open_job_log(const std::string& path, std::string& why);

}  // namespace recoat::cli
