// `recoat predict`: one layer's commands from the command line, one prediction (docs/cli.md);
// with --layers N, a job of N such layers, each on the one before.
// The real-time predictor by default (the window DEM behind its fidelity ladder, with the
// shipped calibration); `--model full` asks the full engine on the same inputs, so a single
// point can be checked against `recoat run`; `--model fitted` the fast tier alone.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/realtime_common.hpp"

#include "firmware_model/realtime_predictor.hpp"
#include "sim/calibration/calibration_file.hpp"
#include "sim/process/full_engine_predictor.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

namespace recoat::cli {

void add_predict_command(CLI::App& app) {
  struct Options {
    CommandOptions commands;
    std::string model = "realtime";
    std::string calibration;
    bool no_calibration = false;
    double deadline_s = 2.0;
    int seeds = 1;
    int window_runs = 1;
    int layers = 1;
    bool no_layer_pooling = false;
    std::vector<std::string> window;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("predict", "predict one layer's porosity from its commands");
  add_command_options(cmd, opt->commands);
  cmd->add_option("--model", opt->model, "realtime (default), fitted or full (the full engine)");
  cmd->add_option("--calibration", opt->calibration, "calibration file (default: the shipped one)");
  cmd->add_flag("--no-calibration", opt->no_calibration, "the window DEM's raw porosity, no fitted tier");
  cmd->add_option("--deadline", opt->deadline_s, "seconds the prediction may take (default 2)");
  cmd->add_option("--seeds", opt->seeds, "--model full: runs averaged (default 1)");
  cmd->add_option("--window-runs", opt->window_runs,
                  "--model realtime: window DEM runs (seeds) averaged, as the deadline allows (default 1; up to 8)")
      ->check(CLI::Range(1, firmware::kMaxWindowRuns));
  cmd->add_option("--layers", opt->layers,
                  "--model realtime: predict N layers of these commands in a row, the first on the rough floor and "
                  "each next on the one before (as a job; default 1)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-layer-pooling", opt->no_layer_pooling,
                "with --layers: answer each layer from its own window runs only (default: pooled with the earlier "
                "like layers', as recoat bridge does)");
  cmd->add_option("--window", opt->window,
                  "a window DEM setting, KEY=VALUE (repeatable; e.g. width_mm=1.2, seed=2); the shipped "
                  "calibration is for the defaults, so use --no-calibration or a calibration made for these")
      ->take_all();
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt] {
    firmware::LayerCommands c;
    firmware::WindowSettings settings;
    try {
      c = layer_commands(opt->commands);
      settings = window_settings(opt->window);
      std::array<char, 96> why{};
      if (!firmware::check_commands(c, why)) throw std::invalid_argument(why.data());
      if (opt->model != "realtime" && opt->model != "fitted" && opt->model != "full")
        throw std::invalid_argument("--model " + opt->model + ": expected realtime, fitted or full");
      if (!(opt->deadline_s > 0)) throw std::invalid_argument("--deadline must be > 0 s");
      if (opt->layers > 1 && opt->model != "realtime")
        throw std::invalid_argument("--layers " + std::to_string(opt->layers) + ": only --model realtime lays a job");
    } catch (const std::exception& e) {
      report_error("predict", e.what());
      set_exit_code(2);
      return;
    }
    try {
      firmware::Prediction p;
      nlohmann::json j;
      if (opt->model == "full") {
        sim::FullEngineOptions fo;
        fo.seeds = opt->seeds;
        sim::FullEnginePredictor full(fo);
        p = full.predict(c, opt->deadline_s);
        j["calibration"] = nullptr;
      } else {
        firmware::Calibration cal;
        if (!opt->no_calibration) cal = load_calibration(opt->calibration, settings);
        firmware::RealtimePredictor rt(settings, cal, {}, opt->window_runs, opt->layers > 1 && !opt->no_layer_pooling);
        if (opt->layers > 1) {
          // A job of like layers: each one's answer as the bridge would give it; the last one's
          // is the answer printed at the top.
          nlohmann::json layers = nlohmann::json::array();
          for (int k = 0; k < opt->layers; ++k) {
            p = rt.predict(firmware::like_layer(c, std::uint32_t(k)), opt->deadline_s);
            nlohmann::json l = prediction_json(p);
            l.erase("porosity_profile");
            l["layer"] = k;
            layers.push_back(l);
            if (!opt->json)
              std::printf("layer %3d: porosity %.4f +- %.4f  %s  %d run(s), %d of earlier layers  %.3f s\n", k,
                          p.porosity, p.porosity_sd, firmware::fidelity_name(p.fidelity), p.window_runs,
                          p.window_runs_from_earlier_layers, p.compute_s);
            if (p.fidelity == firmware::Fidelity::none) break;
          }
          c = firmware::like_layer(c, std::uint32_t(opt->layers - 1));  // layers > 1: on the previous layer
          j["layers"] = layers;
        } else if (c.substrate == firmware::Substrate::previous_layer && opt->model == "realtime") {
          // The layer below is this predictor's own: lay it first with the same commands (the
          // fitted tier needs none: it adds the calibration's substrate offset to the commands).
          const firmware::Prediction laid = rt.predict(firmware::like_layer(c, 0), 1e9);
          if (laid.error != firmware::PredictError::none)
            throw std::runtime_error(std::string("laying the layer below failed: ") +
                                     firmware::predict_error_name(laid.error) + " (" + laid.message.data() + ")");
          c = firmware::like_layer(c, 1);
        }
        if (opt->layers > 1) {
          // answered above
        } else if (opt->model == "fitted") {
          p = rt.predict_fitted(c);
          p.deadline_met = p.compute_s <= opt->deadline_s;  // the fast tier on its own has no ladder to say so
        } else {
          p = rt.predict(c, opt->deadline_s);
        }
        j["calibration"] = opt->no_calibration ? nlohmann::json(nullptr)
                                               : nlohmann::json(opt->calibration.empty() ? shipped_calibration_path()
                                                                                         : opt->calibration);
      }
      j.update(prediction_json(p));
      j["model"] = opt->model;
      j["commands"] = sim::commands_json(c);
      if (opt->json) {
        std::cout << j.dump(2) << "\n";
      } else if (p.fidelity == firmware::Fidelity::none) {
        std::printf("no prediction: %s (%s)\n", firmware::predict_error_name(p.error), p.message.data());
      } else {
        std::printf("porosity %.4f +- %.4f  fidelity %s  compute %.3f s  deadline %s%s%s\n", p.porosity,
                    p.porosity_sd, firmware::fidelity_name(p.fidelity), p.compute_s,
                    p.deadline_met ? "met" : "MISSED", p.message[0] ? "  -- " : "", p.message.data());
      }
      if (p.error == firmware::PredictError::invalid_commands) set_exit_code(2);
      else if (p.fidelity == firmware::Fidelity::none) set_exit_code(1);
    } catch (const std::invalid_argument& e) {  // window settings the core refuses
      report_error("predict", e.what());
      set_exit_code(2);
    } catch (const std::exception& e) {
      report_error("predict", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
