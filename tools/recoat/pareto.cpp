// `recoat pareto`: what accuracy costs in time (issue 5, docs/accuracy.md). Each fidelity
// setting predicts the reference point (the reference study's 160 mm/s, 3:7, 0.28 mm layer at
// 100 Hz, 0.05 mm), and is compared with the finest full-engine run on the same inputs (step
// 0.1 of the Rayleigh time, several seeds). Printed as a table, written as JSON and an SVG chart
// (error against wall time, log axes) with the Pareto front marked.
//
// The settings: the fitted tier; the window DEM at its default settings and with one reduction
// choice changed at a time (width, stiffness, step, measured length, grain scale, shape
// stand-in), each with the calibration map fitted for it on the calibration file's own
// full-engine points (so every window point is calibrated the same way, none by hand); the full
// engine at its default step and at a coarse one.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/realtime_common.hpp"

#include "firmware_model/calibration_fit.hpp"
#include "firmware_model/realtime_predictor.hpp"
#include "sim/calibration/calibration_file.hpp"
#include "sim/output/svg_chart.hpp"
#include "sim/process/full_engine_predictor.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace recoat::cli {
namespace {

struct ParetoPoint {
  std::string setting;
  std::string tier;  // fitted, window_dem, full_engine
  double wall_s = 0;
  double porosity = 0;
  double error_pp = 0;
  bool on_front = false;
  double grid_residual_pp = -1;  // the setting's residual sd over the calibration points (< 0: none)
  double single_run_rms_pp = -1; // rms over the window seeds of one answer's error (< 0: not a window point)
};

struct WindowVariant {
  std::string name;
  firmware::WindowSettings settings;
  double silica_rolling = -1;  // < 0: the calibration's
};

std::vector<WindowVariant> window_variants(bool quick) {
  std::vector<WindowVariant> v;
  const firmware::WindowSettings base;
  // The default's label is written from its settings: a hand-written one went stale when the
  // defaults changed.
  char label[128];
  std::snprintf(label, sizeof label,
                "window default (%g mm wide, E x %g, step %g, cold start %g mm warm-up + %g mm measured)",
                base.width_mm, base.stiffness_factor, base.step_fraction, base.cold_warmup_mm, base.measure_mm);
  v.push_back({label, base, -1});
  if (quick) return v;
  auto with = [&](const char* name, auto change, double rolling = -1) {
    firmware::WindowSettings s = base;
    change(s);
    v.push_back({name, s, rolling});
  };
  with("window quasi-2D (0.48 mm wide)", [](auto& s) { s.width_mm = 0.48; });
  with("window wide (1.2 mm)", [](auto& s) { s.width_mm = 1.2; });
  with("window stiffer (E x 0.03, the default of model versions 4-6)", [](auto& s) { s.stiffness_factor = 0.03; });
  with("window stiffer (E x 0.1, the default until 2026-12-18)", [](auto& s) { s.stiffness_factor = 0.1; });
  with("window softer (E x 0.003)", [](auto& s) { s.stiffness_factor = 0.003; });
  with("window step 0.3 (the default of model versions 2-7)", [](auto& s) { s.step_fraction = 0.3; });
  with("window step 0.15", [](auto& s) { s.step_fraction = 0.15; });
  with("window short (3 mm measured, the default of model version 4)", [](auto& s) { s.measure_mm = 3.0; });
  with("window 4.5 mm measured (the default of model versions 5-6)", [](auto& s) { s.measure_mm = 4.5; });
  with("window longest (9 mm measured)", [](auto& s) { s.measure_mm = 9.0; });
  // The reference point is one cold layer (no pile carried from a layer before), which settles
  // its pile over cold_warmup_mm (model version 9). Version 8 warmed up 0.5 mm and measured the
  // pile before it had settled (2-3 pp raw at 200 mm/s, docs/accuracy.md, "The warm-up is not a
  // steady state"); 3 mm lies between.
  with("window cold start settled over 3 mm", [](auto& s) { s.cold_warmup_mm = 3.0; });
  with("window cold start of model version 8 (0.5 mm warm-up, no pile carried)", [](auto& s) {
    s.cold_warmup_mm = -1;
    s.carry_pile = 0;
  });
  with("window pile kept to the end (model version 4's run-on)", [](auto& s) { s.drop_pile_after_mm = -1; });
  with("window grains x 1.25", [](auto& s) { s.particle_scale = 1.25; });
  with("window settling 5 ms behind the blade", [](auto& s) { s.active_behind_ms = 5.0; });
  with("window silica as equal-volume spheres (model version 3)", [](auto& s) { s.silica_sphere_scale = 1.0; });
  // The other shape stand-in: a rigid dimer as long as the clumps (window_dem.hpp).
  with("window silica as rigid dimers (1.214 x 0.92 of the clump's diameter)",
       [](auto& s) { s.silica_dimer_length = firmware::kSilicaClumpLength; });
  // The calibration's silica rolling friction is a fitted choice among candidates from 0.05, the
  // engine's own, to 0.5; their residuals are flat within noise (model version 3 fitted 0.05,
  // version 4 fits 0.4). This point prices the engine's own, no rolling stand-in at all.
  with("window no rolling stand-in (silica mu_r 0.05, the engine's own)", [](auto&) {}, 0.05);
  return v;
}

void mark_front(std::vector<ParetoPoint>& pts) {
  // On the front: no other point is at least as fast and at least as accurate, and better in one.
  for (auto& p : pts) {
    p.on_front = true;
    for (const auto& q : pts)
      if (&q != &p && q.wall_s <= p.wall_s && std::abs(q.error_pp) <= std::abs(p.error_pp) &&
          (q.wall_s < p.wall_s || std::abs(q.error_pp) < std::abs(p.error_pp)))
        p.on_front = false;
  }
}

}  // namespace

void add_pareto_command(CLI::App& app) {
  struct Options {
    std::string calibration;
    std::string out = "out/pareto";
    int reference_seeds = 3;
    int window_seeds = 4;
    double reference_step_fraction = 0.1;
    bool quick = false;
    bool reference_only = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("pareto", "each fidelity setting's porosity error against its wall time");
  cmd->add_option("--calibration", opt->calibration, "calibration file whose points fit each window map (default: shipped)");
  cmd->add_option("--out", opt->out, "directory for pareto.json, pareto.svg and the cached reference run (default out/pareto)");
  cmd->add_option("--reference-seeds", opt->reference_seeds, "seeds of the finest full-engine run (default 3)");
  cmd->add_option("--reference-step-fraction", opt->reference_step_fraction,
                  "its time step, fraction of the Rayleigh time (default 0.1)");
  cmd->add_option("--window-seeds", opt->window_seeds,
                  "window DEM seeds per setting, for its map's fit and its answer at the reference (default 4; --quick: 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--quick", opt->quick, "one window setting, a one-seed reference: checks the command works");
  cmd->add_flag("--reference-only", opt->reference_only, "only run (or show) the cached reference run");
  cmd->add_flag("--json", opt->json, "print pareto.json on stdout");
  cmd->callback([opt] {
    std::ostream& info = opt->json ? std::cerr : std::cout;
    try {
      namespace fs = std::filesystem;
      fs::create_directories(opt->out);
      firmware::LayerCommands ref;  // the reference point: the defaults of LayerCommands
      ref.segments[0] = {180.0, 160.0, 100.0, 0.05};
      const int seeds = opt->quick ? 1 : opt->reference_seeds;

      // The reference, cached: the finest full-engine run takes minutes.
      const std::string ref_file = opt->out + "/reference.json";
      nlohmann::json reference;
      sim::FullEngineOptions fo;
      fo.seeds = seeds;
      fo.extra_overrides = {"engine.time_step_fraction=" + std::to_string(opt->reference_step_fraction)};
      // The job the reference runs, as scene overrides: a cached reference of another job (the
      // reference job changed on 2026-12-21) is run again, not reused.
      sim::FullEnginePredictor full(fo);
      const std::vector<std::string> job = full.overrides_for(ref);
      {
        std::ifstream in(ref_file);
        if (in) {
          try {
            in >> reference;
          } catch (const std::exception&) {
            reference = nullptr;
          }
        }
        const bool same_job = reference.is_object() && reference.contains("overrides") &&
                              reference["overrides"].is_array() &&
                              reference["overrides"] == nlohmann::json(job);
        if (!same_job || reference.value("seeds", 0) != seeds ||
            reference.value("time_step_fraction", 0.0) != opt->reference_step_fraction) {
          info << "reference: the full engine at step " << opt->reference_step_fraction << " of the Rayleigh time, "
               << seeds << " seed(s) (minutes) ...\n";
          const firmware::Prediction p = full.predict(ref, 1e9);
          if (p.error != firmware::PredictError::none)
            throw std::runtime_error(std::string("reference run failed: ") + p.message.data());
          reference = {{"porosity", p.porosity}, {"porosity_sd", p.porosity_sd}, {"seeds", seeds},
                       {"time_step_fraction", opt->reference_step_fraction}, {"wall_s", p.compute_s / seeds},
                       {"overrides", job}};
          std::ofstream(ref_file) << reference.dump(2) << "\n";
        } else {
          info << "reference: cached in " << ref_file << "\n";
        }
      }
      const double ref_porosity = reference["porosity"].get<double>();
      if (opt->reference_only) {
        if (opt->json) std::cout << nlohmann::json{{"reference", reference}}.dump(2) << "\n";
        else std::printf("reference %.4f +- %.4f (%d seeds), cached in %s\n", ref_porosity,
                         reference.value("porosity_sd", 0.0), seeds, ref_file.c_str());
        return;
      }
      const firmware::WindowSettings base;
      const std::string cal_path = opt->calibration.empty() ? shipped_calibration_path() : opt->calibration;
      const sim::CalibrationRecord record = sim::read_calibration_file(cal_path, base);
      std::vector<firmware::CalibrationPoint> fit_points;
      for (const auto& p : record.points)
        if (!p.validation) fit_points.push_back(p.point);
      std::vector<ParetoPoint> pts;
      auto add = [&](std::string setting, std::string tier, double wall_s, double porosity, double grid_pp = -1,
                     double single_run_pp = -1) {
        pts.push_back({std::move(setting), std::move(tier), wall_s, porosity, 100.0 * (porosity - ref_porosity), false,
                       grid_pp, single_run_pp});
        const auto& p = pts.back();
        info << "  " << p.setting << ": porosity " << p.porosity << ", error " << p.error_pp << " pp, " << p.wall_s
             << " s\n";
      };

      // The fitted tier: the shipped calibration's.
      {
        firmware::RealtimePredictor rt(base, record.calibration);
        const auto t0 = std::chrono::steady_clock::now();
        firmware::Prediction p;
        for (int k = 0; k < 1000; ++k) p = rt.predict_fitted(ref);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 1000;
        add("fitted tier", "fitted", s, p.porosity, 100.0 * record.calibration.fitted_residual_sd);
      }
      // The window settings, each with its own map fitted on the calibration points over the
      // window seeds; its answer at the reference is the mean over the same seeds (one run's
      // own scatter, 2 pp at the default, would otherwise decide its place), its wall time the
      // mean per run, and one run's error is reported beside it.
      const int window_seeds = opt->quick ? 1 : opt->window_seeds;
      for (const WindowVariant& v : window_variants(opt->quick)) {
        const double rolling = v.silica_rolling >= 0 ? v.silica_rolling : record.calibration.silica_rolling_friction;
        info << v.name << ": fitting its map on " << fit_points.size() << " points x " << window_seeds
             << " window seeds ...\n";
        firmware::Calibration cal = firmware::fit_calibration(fit_points, v.settings, firmware::SandAndMachine{},
                                                              {rolling}, nullptr, window_seeds, 0);
        cal.fitted_coefficients = record.calibration.fitted_coefficients;
        cal.fitted_residual_sd = record.calibration.fitted_residual_sd;
        cal.fitted_previous_layer_offset = record.calibration.fitted_previous_layer_offset;
        double sum_p = 0, sum_s = 0, sum_e2 = 0;
        for (int k = 0; k < window_seeds; ++k) {
          firmware::RealtimePredictor rt(firmware::window_seed_settings(v.settings, k), cal);
          const firmware::Prediction p = rt.predict(ref, 1e9);
          if (p.fidelity != firmware::Fidelity::window_dem)
            throw std::runtime_error(v.name + ": " + p.message.data());
          sum_p += p.porosity;
          sum_s += p.compute_s;
          sum_e2 += std::pow(100.0 * (p.porosity - ref_porosity), 2);
        }
        add(v.name, "window_dem", sum_s / window_seeds, sum_p / window_seeds, 100.0 * cal.window_residual_sd,
            std::sqrt(sum_e2 / window_seeds));
      }
      // The full engine itself at its default and a coarse step, one seed each.
      if (!opt->quick) {
        for (double f : {0.2, 0.4}) {
          sim::FullEngineOptions fo;
          fo.extra_overrides = {"engine.time_step_fraction=" + std::to_string(f)};
          sim::FullEnginePredictor full(fo);
          info << "full engine, step " << f << " ...\n";
          const firmware::Prediction p = full.predict(ref, 1e9);
          if (p.error != firmware::PredictError::none)
            throw std::runtime_error(std::string("full engine run failed: ") + p.message.data());
          char name[64];
          std::snprintf(name, sizeof name, "full engine, step %.1f, 1 seed", f);
          add(name, "full_engine", p.compute_s, p.porosity);
        }
      }
      mark_front(pts);

      nlohmann::json j;
      j["reference"] = reference;
      j["reference"]["commands"] = sim::commands_json(ref);
      j["calibration_file"] = cal_path;
      j["points"] = nlohmann::json::array();
      for (const auto& p : pts)
        j["points"].push_back({{"setting", p.setting}, {"tier", p.tier}, {"wall_s", p.wall_s},
                               {"porosity", p.porosity}, {"porosity_error_pp", p.error_pp}, {"on_front", p.on_front},
                               {"calibration_residual_sd_pp",
                                p.grid_residual_pp >= 0 ? nlohmann::json(p.grid_residual_pp) : nlohmann::json(nullptr)},
                               {"single_run_rms_error_pp",
                                p.single_run_rms_pp >= 0 ? nlohmann::json(p.single_run_rms_pp) : nlohmann::json(nullptr)}});
      j["window_seeds"] = window_seeds;
      std::ofstream(opt->out + "/pareto.json") << j.dump(2) << "\n";

      // The chart: |error| against wall time, log axes; the front joined.
      sim::Chart chart;
      chart.title = "What accuracy costs: porosity error against wall time (reference point)";
      chart.x = {"wall time per layer, s", true};
      chart.y = {"|porosity error|, percentage points", true};
      sim::ChartSeries front, others;
      front.label = "Pareto front";
      others.label = "other settings";
      others.line = false;
      others.hollow_marker = true;
      std::vector<ParetoPoint> sorted = pts;
      std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.wall_s < b.wall_s; });
      for (const auto& p : sorted)
        (p.on_front ? front : others).points.push_back({p.wall_s, std::max(std::abs(p.error_pp), 0.01), 0});
      chart.series = {front, others};
      chart.notes.push_back("reference: full engine at step " + std::to_string(opt->reference_step_fraction) + ", " +
                            std::to_string(seeds) + " seed(s), porosity " + std::to_string(ref_porosity));
      chart.notes.push_back("errors under 0.01 pp are drawn at 0.01 pp");
      sim::write_svg_chart(opt->out + "/pareto.svg", chart);

      if (opt->json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::printf("%-58s %10s %9s %9s %8s %8s %s\n", "setting", "wall_s", "porosity", "error_pp", "run_pp",
                    "grid_pp", "front");
        for (const auto& p : pts) {
          char grid[16] = "-", run[16] = "-";
          if (p.grid_residual_pp >= 0) std::snprintf(grid, sizeof grid, "%.2f", p.grid_residual_pp);
          if (p.single_run_rms_pp >= 0) std::snprintf(run, sizeof run, "%.2f", p.single_run_rms_pp);
          std::printf("%-58s %10.4g %9.4f %+9.2f %8s %8s %s\n", p.setting.c_str(), p.wall_s, p.porosity, p.error_pp,
                      run, grid, p.on_front ? "*" : "");
        }
        std::printf("reference %.4f +- %.4f (%d seeds); wrote %s/pareto.json and pareto.svg\n", ref_porosity,
                    reference.value("porosity_sd", 0.0), seeds, opt->out.c_str());
      }
    } catch (const std::exception& e) {
      report_error("pareto", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
