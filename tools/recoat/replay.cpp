// `recoat replay LOG`: a logged print job (an LCM log file, as lcm-logger writes it) through
// the same bridge logic as live traffic, into the same database schema (docs/cli.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <nlohmann/json.hpp>

#include "bridge/replay.hpp"
#include "tools/recoat/bridge_common.hpp"
#include "tools/recoat/commands.hpp"
#include "tools/recoat/percentile.hpp"
#include "tools/recoat/realtime_common.hpp"

namespace recoat::cli {


void add_replay_command(CLI::App& app) {
  struct Options {
    std::string log;
    BridgeOptions bridge;
    double pace = 0;
    std::string lcm_url;
    bool json = false;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("replay", "replay a logged print job (an LCM log) through the bridge");
  cmd->add_option("LOG", opt->log, "the LCM log file (as lcm-logger writes it)")->required();
  add_bridge_options(cmd, opt->bridge, "");  // "" = out/replay/<LOG stem>.db
  cmd->add_option("--pace", opt->pace, "0: as fast as possible (default); 1: recorded pace; 10: ten times faster");
  cmd->add_option("--lcm", opt->lcm_url, "also publish predictions on this LCM URL (default: none)");
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->add_flag("--quiet", opt->quiet, "no line per layer");
  cmd->callback([opt] {
    bridge::BridgeSettings settings;
    try {
      settings = bridge_settings(opt->bridge);
      if (!(opt->pace >= 0)) throw std::invalid_argument("--pace must be >= 0");
      if (!std::filesystem::is_regular_file(opt->log)) throw std::invalid_argument("log " + opt->log + ": no such file");
    } catch (const std::exception& e) {
      report_error("replay", e.what());
      set_exit_code(2);
      return;
    }
    // Nothing may be dropped in a replay: the feeder waits for the model instead.
    settings.wait_when_full = true;
    const std::string db = opt->bridge.db.empty()
                               ? "out/replay/" + std::filesystem::path(opt->log).stem().string() + ".db"
                               : opt->bridge.db;
    try {
      auto predictor = bridge_predictor(opt->bridge);
      std::string log_problem;
      auto log = open_job_log(db, log_problem);
      std::unique_ptr<lcm::LCM> lcm;
      std::unique_ptr<bridge::ShadowPublisher> publisher;
      if (!opt->lcm_url.empty()) {
        lcm = std::make_unique<lcm::LCM>(opt->lcm_url);
        if (!lcm->good()) throw std::invalid_argument("--lcm " + opt->lcm_url + ": LCM could not start on this URL");
        publisher = std::make_unique<bridge::ShadowPublisher>(*lcm);
      }
      bridge::ShadowBridge shadow(*predictor, log.get(), publisher.get(), settings,
                                  committed_layer_printer(!opt->json && !opt->quiet, ""));
      report_log_state("replay", shadow, log.get(), log_problem, db);
      const bridge::ReplayResult r = bridge::replay_log(opt->log, shadow, {opt->pace});
      const bridge::BridgeCounts c = shadow.counts();
      const auto outcomes = shadow.outcomes();
      std::vector<double> handling = shadow.handling_times_s();
      std::sort(handling.begin(), handling.end());

      nlohmann::json j;
      j["log"] = opt->log;
      j["db"] = log ? nlohmann::json(db) : nlohmann::json(nullptr);
      j["log_health"] = shadow.log_health().empty() ? nlohmann::json("ok") : nlohmann::json(shadow.log_health());
      nlohmann::json layers = nlohmann::json::array();
      for (const auto& o : outcomes) {
        nlohmann::json layer = prediction_json(o.prediction);  // as `recoat predict` prints it
        layer["job_id"] = o.job_id;
        layer["layer"] = o.layer;
        layers.push_back(std::move(layer));
      }
      j["layers"] = layers;
      j["accepted"] = c.accepted;
      nlohmann::json rejected = nlohmann::json::object();
      for (int i = 0; i < bridge::kRejectReasonCount; ++i)
        rejected[bridge::reject_reason_name(static_cast<bridge::RejectReason>(i))] = c.rejected_by_reason[i];
      j["rejected"] = rejected;
      j["rejected_total"] = c.rejected;
      j["predictions"] = c.predictions;
      j["committed_layers"] = c.committed_layers;
      j["dropped"] = c.dropped_layers + c.dropped_records;
      j["events"] = r.events;
      j["printer_channel_events"] = r.printer_events;
      j["other_channel_events"] = r.other_events;
      j["channels"] = r.per_channel;
      j["recorded_s"] = r.recorded_s;
      j["wall_s"] = r.wall_s;
      j["speedup"] = r.wall_s > 0 ? r.recorded_s / r.wall_s : 0.0;
      j["message_handling_p50_s"] = percentile_of_sorted(handling, 0.50);
      j["message_handling_p99_s"] = percentile_of_sorted(handling, 0.99);
      j["message_handling_max_s"] = percentile_of_sorted(handling, 1.0);
      j["damage"] = r.damage.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.damage);

      if (opt->json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::printf("replayed %lld events (%.1f s recorded) in %.2f s, %.1fx the recorded pace\n",
                    static_cast<long long>(r.events), r.recorded_s, r.wall_s, j["speedup"].get<double>());
        std::printf("accepted %lld, rejected %lld", static_cast<long long>(c.accepted),
                    static_cast<long long>(c.rejected));
        for (auto& [reason, count] : rejected.items())
          if (count.get<long long>() > 0) std::printf("  %s: %lld", reason.c_str(), count.get<long long>());
        std::printf("\npredicted %lld layers, %lld in the log %s\n", static_cast<long long>(c.predictions),
                    static_cast<long long>(c.committed_layers), log ? db.c_str() : "(none)");
      }
      if (!r.damage.empty()) {
        report_error("replay", r.damage);
        set_exit_code(2);
      }
    } catch (const std::invalid_argument& e) {
      report_error("replay", e.what());
      set_exit_code(2);
    } catch (const std::exception& e) {
      report_error("replay", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
