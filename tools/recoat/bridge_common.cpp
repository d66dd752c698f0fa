// Options, model and log shared by `recoat bridge` and `recoat replay` (bridge_common.hpp).
#include "tools/recoat/bridge_common.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "tools/recoat/commands.hpp"
#include "tools/recoat/realtime_common.hpp"

namespace recoat::cli {

void add_bridge_options(CLI::App* cmd, BridgeOptions& o, const std::string& default_db) {
  o.db = default_db;
  cmd->add_option("--db", o.db,
                  "the SQLite log (default " + (default_db.empty() ? std::string("out/replay/<LOG stem>.db") : default_db) +
                      "; docs/database.md)");
  cmd->add_option("--calibration", o.calibration, "calibration file (default: the shipped one)");
  cmd->add_flag("--no-calibration", o.no_calibration, "the window DEM's raw porosity, no fitted tier");
  cmd->add_option("--deadline", o.deadline_s, "seconds the model may take per layer (default 2)");
  cmd->add_option("--stale-after", o.stale_after_s,
                  "seconds a message's utime may differ from its receive time (default 5)");
  cmd->add_option("--prediction-queue", o.prediction_queue, "layers that may wait for the model (default 32)");
  cmd->add_option("--window-runs", o.window_runs,
                  "window DEM runs (seeds) averaged per layer, as the deadline allows (default 1; up to 8)");
  cmd->add_flag("--no-layer-pooling", o.no_layer_pooling,
                "answer each layer from its own window runs only (default: with the runs of the job's latest layers "
                "whose commands were the same, up to 8 runs in all)");
}

bridge::BridgeSettings bridge_settings(const BridgeOptions& o) {
  if (!(o.deadline_s > 0)) throw std::invalid_argument("--deadline must be > 0 s");
  if (!(o.stale_after_s > 0)) throw std::invalid_argument("--stale-after must be > 0 s");
  if (o.prediction_queue < 1) throw std::invalid_argument("--prediction-queue must be at least 1");
  if (o.window_runs < 1 || o.window_runs > firmware::kMaxWindowRuns)
    throw std::invalid_argument("--window-runs must be 1 .. " + std::to_string(firmware::kMaxWindowRuns));
  bridge::BridgeSettings s;
  s.deadline_s = o.deadline_s;
  s.limits.stale_after_s = o.stale_after_s;
  s.prediction_queue_capacity = o.prediction_queue;
  s.model_name = o.no_calibration ? "realtime (uncalibrated)" : "realtime";
  return s;
}

std::unique_ptr<firmware::RealtimePredictor> bridge_predictor(const BridgeOptions& o) {
  const firmware::WindowSettings settings;
  firmware::Calibration cal;
  if (!o.no_calibration) cal = load_calibration(o.calibration, settings);
  return std::make_unique<firmware::RealtimePredictor>(settings, cal, firmware::SandAndMachine{}, o.window_runs,
                                                       !o.no_layer_pooling);
}

std::function<void(const bridge::LayerRecord&)> committed_layer_printer(bool enabled, std::string prefix) {
  if (!enabled) return {};
  return [prefix = std::move(prefix)](const bridge::LayerRecord& r) {
    const auto& p = r.prediction;
    std::printf("%sjob %s layer %3u: porosity %.4f +- %.4f  %-10s %.3f s  deadline %s\n", prefix.c_str(),
                r.job_id.c_str(), r.commands.layer, p.porosity, p.porosity_sd, firmware::fidelity_name(p.fidelity),
                p.compute_s, p.deadline_met ? "met" : "MISSED");
    std::fflush(stdout);
  };
}

void report_log_state(const std::string& command, bridge::ShadowBridge& bridge, bridge::JobLog* log,
                      const std::string& why, const std::string& db) {
  if (!log) {
    bridge.set_log_unavailable(why);
    report_error(command, "log not writable, predicting without it: " + why);
  } else if (auto latest = log->latest_job()) {
    std::fprintf(stderr, "recoat %s: %s already holds job %s up to layer %d; resuming after it (a new --db starts afresh)\n",
                 command.c_str(), db.c_str(), latest->job_id.c_str(), latest->last_layer);
  }
}

std::unique_ptr<bridge::JobLog> open_job_log(const std::string& path, std::string& why) {
  try {
    const std::filesystem::path p(path);
    if (path.rfind("file:", 0) != 0 && p.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(p.parent_path(), ec);  // a failure shows in the open below
    }
    return std::make_unique<bridge::JobLog>(path);
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

}  // namespace recoat::cli
