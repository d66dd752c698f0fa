// `recoat bridge`: the shadow-mode daemon beside a printer controller (docs/cli.md). It listens
// on LCM for the printer's speed, vibration and layer commands, predicts every layer with the
// real-time model, publishes POROSITY_PREDICTION and RECOAT_BRIDGE_STATUS, and logs everything
// to SQLite. It never publishes on a printer -> bridge channel (bridge/shadow_publisher.hpp).
#include <chrono>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <thread>

#include "bridge/channels.hpp"
#include "bridge/live_loop.hpp"
#include "tools/recoat/bridge_common.hpp"
#include "tools/recoat/commands.hpp"

namespace recoat::cli {

void add_bridge_command(CLI::App& app) {
  struct Options {
    std::string lcm_url = bridge::kDefaultLcmUrl;
    BridgeOptions bridge;
    double status_period_s = 1.0;
    double run_for_s = 0;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bridge", "the shadow-mode bridge beside a printer controller (LCM in, SQLite log)");
  cmd->add_option("--lcm", opt->lcm_url, "LCM URL (default udpm://239.255.76.67:7667?ttl=0: nothing leaves the machine)");
  add_bridge_options(cmd, opt->bridge, "out/bridge/recoat.db");
  cmd->add_option("--status-period", opt->status_period_s, "seconds between RECOAT_BRIDGE_STATUS messages (default 1)");
  cmd->add_option("--run-for", opt->run_for_s, "stop after this many seconds (default 0: until SIGINT/SIGTERM)");
  cmd->add_flag("--quiet", opt->quiet, "no line per committed layer");
  cmd->callback([opt] {
    bridge::BridgeSettings settings;
    try {
      settings = bridge_settings(opt->bridge);
      if (!(opt->status_period_s > 0)) throw std::invalid_argument("--status-period must be > 0 s");
      if (!(opt->run_for_s >= 0)) throw std::invalid_argument("--run-for must be >= 0 s");
    } catch (const std::exception& e) {
      report_error("bridge", e.what());
      set_exit_code(2);
      return;
    }
    try {
      lcm::LCM lcm(opt->lcm_url);
      if (!lcm.good()) {
        report_error("bridge", "--lcm " + opt->lcm_url +
                                   ": LCM could not start on this URL (for udpm, is there a multicast route? "
                                   "TOOLCHAIN.md)");
        set_exit_code(2);
        return;
      }
      auto predictor = bridge_predictor(opt->bridge);
      std::string log_problem;
      auto log = open_job_log(opt->bridge.db, log_problem);
      bridge::ShadowPublisher publisher(lcm);
      bridge::ShadowBridge shadow(*predictor, log.get(), &publisher, settings,
                                  committed_layer_printer(!opt->quiet, "committed "));
      report_log_state("bridge", shadow, log.get(), log_problem, opt->bridge.db);
      bridge::LiveSettings live;
      live.status_period_s = opt->status_period_s;
      bridge::LiveLoop loop(lcm, shadow, publisher, live);
      std::fprintf(stderr, "recoat bridge: listening on %s, logging to %s\n", opt->lcm_url.c_str(),
                   log ? opt->bridge.db.c_str() : "(nothing)");
      std::thread timer;
      if (opt->run_for_s > 0)
        timer = std::thread([&loop, s = opt->run_for_s] {
          std::this_thread::sleep_for(std::chrono::duration<double>(s));
          loop.stop();
        });
      loop.run();
      if (timer.joinable()) timer.join();
      shadow.finish();
      const auto c = shadow.counts();
      std::fprintf(stderr, "recoat bridge: accepted %lld, rejected %lld, predicted %lld, committed %lld, dropped %lld\n",
                   static_cast<long long>(c.accepted), static_cast<long long>(c.rejected),
                   static_cast<long long>(c.predictions), static_cast<long long>(c.committed_layers),
                   static_cast<long long>(c.dropped_layers + c.dropped_records));
    } catch (const std::exception& e) {
      report_error("bridge", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
