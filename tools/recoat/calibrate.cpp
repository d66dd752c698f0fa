// `recoat calibrate`: fits the real-time core's calibration (firmware_model/calibration.hpp) to
// full-engine runs over a design of experiments, and writes it as DIR/calibration.json
// (sim/calibration/calibration_file.hpp).
//
// The design (docs/accuracy.md, "Calibration") is a set of `recoat sweep` runs of the full-engine
// reference job (sim/scene/reference_job.hpp: an 8 mm box open at its end, bonds off), at 100 Hz:
// a speed x silica-fraction grid, two thicknesses, two vibration amplitudes, and held-out points
// (four off the grid, the eight corners). With --doe DIR the sweeps' results already in
// DIR are read (each subdirectory holding a sweep.json; those whose name begins with
// "validation" are held out); without it the design is run first, as child processes
// `recoat sweep` of this binary into OUT/doe/ (resumable: a rerun redoes only missing runs).
// The calibration points go to firmware::fit_calibration; the held-out points are predicted with
// the fitted calibration (window DEM mapped, and the fitted tier) and compared with the full
// engine. A point may also be the last of K + 1 like layers (a sweep of process.layers = K + 1
// measuring layer K): the window then lays the same K layers beneath it first, and held-out
// points on a previous layer are reported apart from the first layers. Options and every --json
// key: docs/cli.md.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/realtime_common.hpp"
#include "tools/recoat/sweep_point_porosity.hpp"

#include "firmware_model/calibration_fit.hpp"
#include "firmware_model/realtime_predictor.hpp"
#include "sim/analysis/statistics.hpp"
#include "sim/calibration/calibration_file.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/reference_job.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace recoat::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CalibrateOptions {
  std::string out_dir = "out/calibration";
  std::string doe_dir;
  std::string points_file;
  int jobs = 2;
  int seeds = 8;  // the shipped calibration's (its engine seed sd of 2-4 pp needs them)
  int window_seeds = 24;  // the shipped calibration's: 6 move the report by tenths of a point
  std::vector<std::string> window;  // --window KEY=VALUE: the window settings to calibrate for
  bool quick = false;
  bool json = false;
  // The stand-in for the clumps' shape is a rolling friction on the silica spheres: the engine's
  // own silica rolling friction, 0.05 (sim/scene/default_scene.toml, a DEM convention for
  // near-spherical grains), plus what the shape adds, which is not negative. So no candidate is
  // below 0.05. (0 was one until 2026-12-17: with 8 engine seeds it came out best by a residual
  // 0.0002 below 0.15's, a difference far inside the noise, for a grain that would roll more
  // freely than the sphere it stands in for.)
  std::vector<double> rolling = {0.05, 0.10, 0.15, 0.20, 0.30, 0.40, 0.50};
};

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One sweep of the design: the full product of its lists (each key named, a single value where
// the sweep does not vary it, so that every sweep.json carries each point's full commands).
struct DesignSweep {
  std::string name;  // subdirectory; "validation*" = held out
  std::string speeds, fractions, thicknesses, amplitudes;
};

// The design of experiments (docs/accuracy.md "Calibration"; the one place it is written).
// 100 Hz throughout.
const std::vector<DesignSweep> kDesign = {
    {"grid_A", "120,160,200", "0.1,0.3,0.5", "0.28", "0.05"},  // speed x silica fraction
    {"grid_B", "160", "0.3", "0.22,0.34", "0.05"},            // layer thickness
    {"grid_C", "160", "0.3", "0.28", "0.0,0.1"},              // vibration amplitude
    {"validation_1", "140", "0.2", "0.25", "0.05"},
    {"validation_2", "180", "0.4", "0.31", "0.05"},
    {"validation_3", "130", "0.45", "0.30", "0.08"},
    {"validation_4", "190", "0.15", "0.24", "0.03"},
    // The 2^3 corners of speed x silica x thickness (2026-12-21): the grid moves one command at
    // a time, the four points above move all a little; these move three at once to the edges.
    {"validation_corners", "120,200", "0.1,0.5", "0.22,0.34", "0.05"},
};

// --quick: seven points (the fewest fit_calibration takes: the six terms of the fitted tier and
// one degree of freedom; three speeds, three fractions, three thicknesses, two amplitudes) and one
// held-out point, one seed each, on a still
// smaller job (the strip and box of tests/sim/process/recoating_run_test.cpp, a smaller charge).
// Checks the command works; its calibration is not meant for use.
const std::vector<DesignSweep> kQuickDesign = {
    {"grid_A", "120,200", "0.1,0.5", "0.28", "0.05"},
    {"grid_B", "160", "0.3", "0.22,0.34", "0.05"},
    {"grid_C", "160", "0.3", "0.28", "0.0"},
    {"validation_1", "140", "0.2", "0.25", "0.05"},
};
const std::vector<std::string> kQuickJob = {"process.strip_width_mm=0.9", "process.job_box.length_mm=3.0",
                                            "process.measure.region_y_mm=[1.0, 2.5]", "process.sand.charge_mg=2.5"};

// The overrides every design run has: the full-engine reference job (quick: smaller still).
std::vector<std::string> design_overrides(bool quick) {
  std::vector<std::string> o = sim::reference_job_overrides();
  if (quick) o.insert(o.end(), kQuickJob.begin(), kQuickJob.end());
  return o;
}

// Runs `<this binary> sweep ARGS` and waits; its stdout goes to our stderr, so that --json
// keeps stdout to itself. Returns the exit status (128 + signal if killed).
int run_self(const std::vector<std::string>& args) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start '" + exe + " sweep': " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

void run_design(const std::string& doe_dir, const CalibrateOptions& opt) {
  const auto& design = opt.quick ? kQuickDesign : kDesign;
  const int seeds = opt.quick ? 1 : opt.seeds;
  for (const auto& s : design) {
    std::vector<std::string> args = {"sweep", "--seeds", std::to_string(seeds), "--jobs", std::to_string(opt.jobs),
                                     "--out", doe_dir + "/" + s.name};
    for (const auto& o : design_overrides(opt.quick)) {
      args.push_back("--set");
      args.push_back(o);
    }
    for (const auto& v : {"speed_mm_s=" + s.speeds, "silica_mass_fraction=" + s.fractions,
                          "layer_thickness_mm=" + s.thicknesses, "amplitude_mm=" + s.amplitudes,
                          std::string("frequency_Hz=100")}) {
      args.push_back("--vary");
      args.push_back(v);
    }
    std::cerr << "calibrate: sweep " << s.name << " into " << doe_dir << "/" << s.name << "\n" << std::flush;
    const int status = run_self(args);
    // A sweep with failed runs exits 1 but keeps the others' results: those points are used.
    if (status == 1)
      std::cerr << "calibrate: sweep " << s.name << " had failed runs (see its sweep.json failed_runs); "
                << "its other points are used\n";
    else if (status != 0)
      throw std::runtime_error("sweep " + s.name + " exited with status " + std::to_string(status));
  }
}

// A full-engine point read back from a sweep.
struct DoePoint {
  firmware::CalibrationPoint point;
  bool validation = false;
  std::string sweep, label;
  std::vector<std::string> overrides;  // the sweep's --set list
};

// Reads every DIR/<sub>/sweep.json: each point's commands are taken from the scene the sweep ran
// (its scene, --set overrides and the point's swept values, parsed as the sweep parsed them), so
// a key the sweep did not vary has the value the run had.
std::vector<DoePoint> read_doe(const std::string& dir) {
  if (!fs::is_directory(dir)) throw BadInput("--doe " + dir + ": not a directory");
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "sweep.json")) subs.push_back(e.path());
  std::sort(subs.begin(), subs.end());
  if (subs.empty()) throw BadInput("--doe " + dir + ": no subdirectory holds a sweep.json (run the sweeps first)");
  std::vector<DoePoint> out;
  for (const auto& sub : subs) {
    const std::string file = (sub / "sweep.json").string();
    json j;
    try {
      std::ifstream f(file);
      j = json::parse(f);
    } catch (const std::exception& e) {
      throw std::runtime_error(file + ": " + e.what());
    }
    const std::string name = sub.filename().string();
    const bool held_out = name.rfind("validation", 0) == 0;
    const std::string scene_name = j.value("scene", std::string("<default scene>"));
    const std::vector<std::string> overrides = j.value("overrides", std::vector<std::string>{});
    for (const auto& p : j.at("points")) {
      const std::string label = p.value("label", p.value("point", std::string("?")));
      if (p.value("seeds", 0) < 1 || !p.contains("porosity_mean") || !p["porosity_mean"].is_number()) {
        std::cerr << "calibrate: " << file << ": point '" << label << "' has no result; left out\n";
        continue;
      }
      std::vector<std::string> o = overrides;
      for (const auto& axis : j.at("swept")) {
        const std::string column = axis.at("column").get<std::string>();
        const json& v = p.at(column);
        o.push_back(axis.at("key").get<std::string>() + "=" + (v.is_string() ? v.get<std::string>() : v.dump()));
      }
      const sim::Scene scene = scene_name == sim::kDefaultSceneOrigin ? sim::default_scene(o)
                                                                      : sim::load_scene_file(scene_name, o);
      if (!scene.process) throw std::runtime_error(file + ": the sweep's scene has no [process]");
      const sim::ProcessSettings& ps = *scene.process;
      // A point is one layer: the first, on the rough floor (a one-layer run), or the last of a
      // run of like layers, on the layers beneath it (`recoat sweep --layers K` with
      // process.layers = K + 1). The window lays the same layers beneath it (layers_beneath).
      const std::string measured = j.value("layers", std::string("all"));
      const int last = ps.layers - 1;
      const bool first_layer = ps.layers == 1 && (measured == "all" || measured == "0");
      if (!first_layer && !(ps.layers > 1 && measured == std::to_string(last)))
        throw BadInput(file + ": point '" + label + "' runs " + std::to_string(ps.layers) + " layers and measures layers '" +
                       measured + "'; a calibration point is one layer on the rough floor, or the last of K + 1 "
                       "like layers (recoat sweep --layers K)");
      DoePoint d;
      d.sweep = name;
      d.label = label;
      d.overrides = overrides;
      d.validation = held_out;
      firmware::LayerCommands& c = d.point.commands;
      c.thickness_mm = ps.layer_thickness_m * 1e3;
      c.silica_mass_fraction = ps.sand.silica_mass_fraction;
      c = firmware::like_layer(c, std::uint32_t(last));
      c.segment_count = 1;
      c.segments[0] = {ps.job_box.length_m * 1e3, ps.recoater.speed_m_s * 1e3, ps.vibration.frequency_Hz,
                       ps.vibration.amplitude_m * 1e3};
      // Over every seed, not the Grubbs-screened porosity_mean (sweep_point_porosity.hpp says why).
      const PointPorosity m = point_porosity_all_seeds(p, file + ": point '" + label + "'");
      d.point.porosity = m.mean;
      d.point.porosity_sd = m.sd;
      d.point.seeds = m.seeds;
      out.push_back(d);
    }
  }
  return out;
}

// A point's answers: the window's raw porosity (mean over the window seeds), that mean mapped,
// each seed's run mapped (what one real-time answer would be), and the fitted tier.
// The full-engine points kept in a calibration file (of any model version), as they were read
// from their sweeps: fitting again after the reduced model changed needs no engine run.
std::vector<DoePoint> read_file_points(const std::string& file) {
  std::vector<DoePoint> out;
  int fit = 0, held_out = 0;
  for (const sim::CalibrationFilePoint& p : sim::read_calibration_points(file)) {
    DoePoint d;
    d.point = p.point;
    d.validation = p.validation;
    d.sweep = p.validation ? "validation" : "fit";
    d.label = "p" + std::to_string(p.validation ? held_out++ : fit++);
    d.overrides = design_overrides(false);
    out.push_back(d);
  }
  if (out.empty()) throw BadInput("--points " + file + ": the file holds no points");
  return out;
}

struct Row {
  const DoePoint* doe;
  double window_raw, window_mapped, fitted;
  std::vector<double> window_mapped_runs;
  std::vector<double> window_raw_runs;  // the same runs, raw
};

// A number for the JSON report; null when not finite (JSON has no NaN).
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The rms error, pp, of the mean of K runs mapped by the calibration's map for K: over every
// row and every disjoint group of K consecutive seeds (as the map was fitted). NaN without rows.
double mean_of_runs_rms_pp(const std::vector<Row>& rows, const firmware::Calibration& cal, int K) {
  double s = 0;
  int n = 0;
  for (const Row& r : rows)
    for (std::size_t g = 0; (g + 1) * std::size_t(K) <= r.window_raw_runs.size(); ++g) {
      double mean = 0;
      for (int k = 0; k < K; ++k) mean += r.window_raw_runs[g * std::size_t(K) + std::size_t(k)] / K;
      const double e = cal.map_window_mean(mean, K) - r.doe->point.porosity;
      s += e * e;
      ++n;
    }
  return n > 0 ? 100 * std::sqrt(s / n) : std::nan("");
}

// The rms over the runs of one answer's error against the engine, pp: what one real-time answer
// at this point is off by, window noise included.
double single_run_rms_pp(const Row& r) {
  double s = 0;
  for (double m : r.window_mapped_runs) s += (m - r.doe->point.porosity) * (m - r.doe->point.porosity);
  return 100.0 * std::sqrt(s / double(r.window_mapped_runs.size()));
}

json row_json(const Row& r) {
  const auto& pt = r.doe->point;
  return {{"sweep", r.doe->sweep},
          {"label", r.doe->label},
          {"commands", sim::commands_json(pt.commands)},
          {"full_engine_porosity", pt.porosity},
          {"porosity_sd", pt.porosity_sd},
          {"seeds", pt.seeds},
          {"window_raw", r.window_raw},
          {"window_mapped", r.window_mapped},
          {"window_mapped_runs", r.window_mapped_runs},
          {"fitted", r.fitted},
          {"error_pp", 100.0 * (r.window_mapped - pt.porosity)},
          {"single_run_rms_error_pp", single_run_rms_pp(r)},
          {"fitted_error_pp", 100.0 * (r.fitted - pt.porosity)}};
}

// The window's substrate rise (raw, the next like layer less the first), over its runs, in pp.
struct RiseSummary {
  int runs = 0;
  double mean_pp = NAN, sd_pp = NAN;
};
RiseSummary summarize_rise(const std::vector<double>& rise) {
  RiseSummary r;
  r.runs = int(rise.size());
  if (!rise.empty()) r.mean_pp = 100.0 * sim::mean(rise);
  if (rise.size() > 1) r.sd_pp = 100.0 * sim::sample_standard_deviation(rise);
  return r;
}

enum class Answer { window_single_run, window_seed_mean, fitted };

// The rms error over the rows, pp: of one window run (over every point and seed), of the
// window's mean over its seeds, or of the fitted tier.
double rms_pp(const std::vector<Row>& rows, Answer answer) {
  if (rows.empty()) return std::nan("");
  double s = 0;
  for (const auto& r : rows) {
    if (answer == Answer::window_single_run) {
      s += std::pow(single_run_rms_pp(r), 2);
      continue;
    }
    const double e = 100.0 * ((answer == Answer::fitted ? r.fitted : r.window_mapped) - r.doe->point.porosity);
    s += e * e;
  }
  return std::sqrt(s / double(rows.size()));
}

// The sampling noise in the seed-mean comparison, pp, rms over the rows: the engine's standard
// error (its seed sd / sqrt(seeds)) and the window's (the sample sd of its mapped runs /
// sqrt(runs)). Both sides are means of a few runs on a small measured region, so even a model
// whose expected answer were the engine's would show about sqrt(engine^2 + window^2) here.
// `window_corrected_pp` is the seed mean's rms with both taken out in quadrature (0 if the noise
// explains it all): the window's own error.
struct SamplingNoise {
  double engine_pp = std::nan(""), window_pp = std::nan(""), window_corrected_pp = std::nan("");
};
SamplingNoise sampling_noise(const std::vector<Row>& rows) {
  SamplingNoise n;
  if (rows.empty()) return n;
  double engine = 0, window = 0;
  for (const auto& r : rows) {
    const auto& pt = r.doe->point;
    const double se_e = pt.seeds > 0 ? pt.porosity_sd / std::sqrt(double(pt.seeds)) : 0.0;
    const std::size_t k = r.window_mapped_runs.size();
    const double se_w = k > 1 ? sim::sample_standard_deviation(r.window_mapped_runs) / std::sqrt(double(k)) : 0.0;
    engine += 1e4 * se_e * se_e;
    window += 1e4 * se_w * se_w;
  }
  n.engine_pp = std::sqrt(engine / double(rows.size()));
  n.window_pp = std::sqrt(window / double(rows.size()));
  const double m = rms_pp(rows, Answer::window_seed_mean);
  n.window_corrected_pp = std::sqrt(std::max(0.0, m * m - n.engine_pp * n.engine_pp - n.window_pp * n.window_pp));
  return n;
}

json rms_json(const std::vector<Row>& rows) {
  const SamplingNoise noise = sampling_noise(rows);
  return {{"window_single_run", finite_or_null(rms_pp(rows, Answer::window_single_run))},
          {"window_seed_mean", finite_or_null(rms_pp(rows, Answer::window_seed_mean))},
          {"fitted", finite_or_null(rms_pp(rows, Answer::fitted))},
          {"engine_standard_error", finite_or_null(noise.engine_pp)},
          {"window_standard_error", finite_or_null(noise.window_pp)},
          {"window_noise_corrected", finite_or_null(noise.window_corrected_pp)}};
}

void print_rows(const char* title, const std::vector<Row>& rows) {
  std::printf("\n%s\n", title);
  std::printf("%-13s %6s %6s %6s %6s  %8s %7s  %8s %8s %8s  %7s %7s\n", "sweep", "v_mm_s", "silica", "h_mm", "A_mm",
              "full", "sd", "win_raw", "win_map", "fitted", "err_pp", "fit_pp");
  std::printf("%-13s %6s %6s %6s %6s  %8s %7s  %8s %8s %8s  %7s %7s  %s\n", "", "", "", "", "", "(mean)", "", "(mean)",
              "(mean)", "", "(mean)", "", "one-run rms pp");
  for (const auto& r : rows) {
    const auto& c = r.doe->point.commands;
    std::printf("%-13s %6.0f %6.3f %6.3f %6.3f  %8.4f %7.4f  %8.4f %8.4f %8.4f  %+7.2f %+7.2f  %6.2f\n",
                r.doe->sweep.c_str(), c.segments[0].speed_mm_s, c.silica_mass_fraction, c.thickness_mm,
                c.segments[0].amplitude_mm, r.doe->point.porosity, r.doe->point.porosity_sd, r.window_raw,
                r.window_mapped, r.fitted, 100.0 * (r.window_mapped - r.doe->point.porosity),
                100.0 * (r.fitted - r.doe->point.porosity), single_run_rms_pp(r));
  }
}

int run_calibrate(const CalibrateOptions& opt) {
  // Read (and checked by the core) before the design runs: a typo must not cost hours of engine runs.
  const firmware::WindowSettings settings = window_settings(opt.window);
  // --points and --doe together: the file's points and the sweeps' (say, new held-out points).
  std::string doe_dir = opt.doe_dir;
  if (doe_dir.empty() && opt.points_file.empty()) {
    doe_dir = opt.out_dir + (opt.quick ? "/doe_quick" : "/doe");
    run_design(doe_dir, opt);
  }
  std::vector<DoePoint> doe;
  if (!opt.points_file.empty()) doe = read_file_points(opt.points_file);
  if (!doe_dir.empty())
    for (DoePoint& d : read_doe(doe_dir)) doe.push_back(std::move(d));
  std::vector<firmware::CalibrationPoint> fit_points;
  for (const auto& d : doe)
    if (!d.validation) fit_points.push_back(d.point);
  // The sweeps' job should be the one the full-engine predictor runs (the reference job).
  // The layer count is the point's own (a point on a previous layer runs more), not the job's.
  const auto job_of = [](std::vector<std::string> o) {
    o.erase(std::remove_if(o.begin(), o.end(), [](const std::string& v) { return v.rfind("process.layers=", 0) == 0; }),
            o.end());
    return o;
  };
  for (const auto& d : doe)
    if (job_of(d.overrides) != job_of(design_overrides(false)) && job_of(d.overrides) != job_of(design_overrides(true))) {
      std::cerr << "calibrate: note: sweep " << d.sweep
                << " was not run with the design's overrides (the reference job); its porosity is for "
                   "the job it ran\n";
      break;
    }

  const firmware::SandAndMachine sand;
  const std::vector<double> candidates = opt.quick ? std::vector<double>{0.10, 0.20} : opt.rolling;
  const int window_seeds = opt.quick ? 1 : opt.window_seeds;
  std::cerr << "calibrate: fitting on " << fit_points.size() << " points (" << doe.size() - fit_points.size()
            << " held out), " << candidates.size() << " rolling-friction candidates, " << window_seeds
            << " window seeds\n"
            << std::flush;
  firmware::CalibrationFitReport report;
  const firmware::Calibration cal =
      firmware::fit_calibration(fit_points, settings, sand, candidates, &report, window_seeds);

  // Held-out points on a previous layer are reported apart (previous_layer_rows): the headline
  // held-out error stays the first layers' one, comparable with earlier calibrations.
  std::vector<Row> fit_rows, validation_rows, previous_layer_rows;
  std::size_t k = 0;
  for (const auto& d : doe)
    if (!d.validation) {
      Row r{&d, report.window_raw.at(k), report.window_mapped.at(k), report.fitted.at(k), {}, report.window_raw_runs.at(k)};
      for (double raw : report.window_raw_runs.at(k)) r.window_mapped_runs.push_back(cal.map_window(raw));
      fit_rows.push_back(r);
      ++k;
    }
  // The held-out points, answered as the predictor answers (its window, its map), at the same
  // window seeds as the fit: the first is the predictor's own seed.
  std::vector<std::unique_ptr<firmware::RealtimePredictor>> predictors;
  for (int s = 0; s < window_seeds; ++s)
    predictors.push_back(std::make_unique<firmware::RealtimePredictor>(firmware::window_seed_settings(settings, s), cal, sand));
  for (const auto& d : doe)
    if (d.validation) {
      Row r{&d, 0, 0, predictors[0]->predict_fitted(d.point.commands).porosity, {}, {}};
      for (auto& predictor : predictors) {
        predictor->reset_job();
        const firmware::PointWindowRun run = firmware::run_point_window(
            d.point.commands,
            [&](const firmware::LayerCommands& c) { return predictor->run_window(c, cal.silica_rolling_friction, 1e9); });
        const firmware::WindowResult& w = run.result;
        if (w.error != firmware::PredictError::none)
          throw std::runtime_error("window run of held-out point " + d.sweep + " '" + d.label + "'" + run.where() +
                                   " failed: " + firmware::predict_error_name(w.error));
        r.window_raw += w.porosity / window_seeds;
        r.window_mapped_runs.push_back(cal.map_window(w.porosity));
        r.window_raw_runs.push_back(w.porosity);
      }
      r.window_mapped = cal.map_window(r.window_raw);
      (d.point.commands.substrate == firmware::Substrate::previous_layer ? previous_layer_rows : validation_rows)
          .push_back(r);
    }

  sim::CalibrationRecord record;
  record.calibration = cal;
  record.settings = settings;
  for (const auto& d : doe) record.points.push_back({d.point, d.validation});
  const std::string file = opt.out_dir + "/calibration.json";
  sim::write_calibration_file(file, record);

  json j;
  j["calibration_file"] = file;
  j["doe"] = doe_dir.empty() ? opt.points_file : doe_dir;
  j["points_file"] = opt.points_file;
  j["points"] = json::array();
  for (const auto& r : fit_rows) j["points"].push_back(row_json(r));
  j["validation"] = json::array();
  for (const auto& r : validation_rows) j["validation"].push_back(row_json(r));
  for (const auto& r : previous_layer_rows) j["validation"].push_back(row_json(r));
  j["window_residual_sd"] = cal.window_residual_sd;
  j["fitted_residual_sd"] = cal.fitted_residual_sd;
  j["silica_rolling_friction"] = cal.silica_rolling_friction;
  j["window_offset"] = cal.window_offset;
  j["window_scale"] = cal.window_scale;
  j["fitted_coefficients"] = cal.fitted_coefficients;
  j["fitted_previous_layer_offset"] = cal.fitted_previous_layer_offset;
  const RiseSummary rise = summarize_rise(report.substrate_rise_raw);
  j["window_substrate_rise_pp"] = {{"runs", rise.runs},
                                   {"mean", finite_or_null(rise.mean_pp)},
                                   {"sd", finite_or_null(rise.sd_pp)},
                                   {"map_scale", report.substrate_rise_map_scale}};
  j["rolling_candidates"] = json::array();
  for (std::size_t i = 0; i < report.rolling_candidates.size(); ++i)
    j["rolling_candidates"].push_back({{"silica_rolling_friction", report.rolling_candidates[i]},
                                       {"window_residual_sd", i < report.residual_sd.size() ? json(report.residual_sd[i]) : json(nullptr)},
                                       {"seed_mean_residual_sd", i < report.seed_mean_residual_sd.size()
                                                                     ? finite_or_null(report.seed_mean_residual_sd[i])
                                                                     : json(nullptr)},
                                       {"choice_bootstrap_share", i < report.choice_bootstrap_share.size()
                                                                      ? json(report.choice_bootstrap_share[i])
                                                                      : json(nullptr)}});
  j["window_seeds"] = window_seeds;
  j["grid_rms_error_pp"] = rms_json(fit_rows);
  j["validation_rms_error_pp"] = rms_json(validation_rows);
  j["previous_layer_rms_error_pp"] = rms_json(previous_layer_rows);
  j["window_seconds"] = report.window_seconds;
  j["window_mean_maps"] = json::array();
  for (const auto& m : cal.mean_maps)
    if (m.runs > 0)
      j["window_mean_maps"].push_back({{"runs", m.runs},
                                       {"offset", finite_or_null(m.offset)},
                                       {"scale", finite_or_null(m.scale)},
                                       {"residual_sd", finite_or_null(m.residual_sd)},
                                       {"grid_rms_error_pp", finite_or_null(mean_of_runs_rms_pp(fit_rows, cal, m.runs))},
                                       {"validation_rms_error_pp", finite_or_null(mean_of_runs_rms_pp(validation_rows, cal, m.runs))},
                                       {"previous_layer_rms_error_pp",
                                        finite_or_null(mean_of_runs_rms_pp(previous_layer_rows, cal, m.runs))}});
  for (auto* key : {"window_residual_sd", "fitted_residual_sd"})
    if (!std::isfinite(j[key].get<double>())) j[key] = nullptr;
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  print_rows("calibration points (fitted on): porosity, full engine vs window (raw, mapped) and fitted tier", fit_rows);
  print_rows("held-out validation points (not fitted on)", validation_rows);
  if (!previous_layer_rows.empty())
    print_rows("held-out points on a previous layer (the last of like layers; not fitted on)", previous_layer_rows);
  std::printf("\nsilica rolling friction %.3f (candidates:", cal.silica_rolling_friction);
  for (std::size_t i = 0; i < report.rolling_candidates.size(); ++i) {
    std::printf(" %.3g -> seed means sd %.4f, one run sd %.4f", report.rolling_candidates[i],
                i < report.seed_mean_residual_sd.size() ? report.seed_mean_residual_sd[i] : NAN,
                i < report.residual_sd.size() ? report.residual_sd[i] : NAN);
    if (i < report.choice_bootstrap_share.size())  // none with one candidate
      std::printf(", chosen in %.0f %% of resamples", 100 * report.choice_bootstrap_share[i]);
  }
  std::printf(")\nwindow map: full = %.4f + %.4f x window, residual sd %.4f\n", cal.window_offset, cal.window_scale,
              cal.window_residual_sd);
  std::printf("rms error, pp (one window run / the window's mean over %d seeds / fitted tier): "
              "grid %.2f / %.2f / %.2f, held out %.2f / %.2f / %.2f\n",
              window_seeds, rms_pp(fit_rows, Answer::window_single_run), rms_pp(fit_rows, Answer::window_seed_mean),
              rms_pp(fit_rows, Answer::fitted), rms_pp(validation_rows, Answer::window_single_run),
              rms_pp(validation_rows, Answer::window_seed_mean), rms_pp(validation_rows, Answer::fitted));
  const SamplingNoise grid_noise = sampling_noise(fit_rows), held_noise = sampling_noise(validation_rows);
  std::printf("sampling noise in the seed mean, pp (engine / window standard error): grid %.2f / %.2f, held out "
              "%.2f / %.2f; the window's own error with it taken out: grid %.2f, held out %.2f\n",
              grid_noise.engine_pp, grid_noise.window_pp, held_noise.engine_pp, held_noise.window_pp,
              grid_noise.window_corrected_pp, held_noise.window_corrected_pp);
  std::printf("fitted tier residual sd %.4f; on a previous layer it adds %.2f pp (the window's raw rise to the next "
              "like layer %.2f +- %.2f pp over %d runs, sd %.2f, times the map scale %.3f)\n",
              cal.fitted_residual_sd, 100.0 * cal.fitted_previous_layer_offset, rise.mean_pp,
              rise.runs > 0 ? rise.sd_pp / std::sqrt(double(rise.runs)) : NAN, rise.runs, rise.sd_pp,
              report.substrate_rise_map_scale);
  for (const auto& m : cal.mean_maps)
    if (m.runs > 0)
      std::printf("mean of %d window runs: full = %.4f + %.4f x mean, residual sd %.4f; rms error grid %.2f, held out %.2f pp\n",
                  m.runs, m.offset, m.scale, m.residual_sd, mean_of_runs_rms_pp(fit_rows, cal, m.runs),
                  mean_of_runs_rms_pp(validation_rows, cal, m.runs));
  if (!previous_layer_rows.empty()) {
    const SamplingNoise prev_noise = sampling_noise(previous_layer_rows);
    std::printf("held out on a previous layer (%zu points): rms error one window run %.2f, mean over %d seeds %.2f, "
                "fitted tier %.2f pp; engine standard error %.2f, noise-corrected %.2f",
                previous_layer_rows.size(), rms_pp(previous_layer_rows, Answer::window_single_run), window_seeds,
                rms_pp(previous_layer_rows, Answer::window_seed_mean), rms_pp(previous_layer_rows, Answer::fitted),
                prev_noise.engine_pp, prev_noise.window_corrected_pp);
    for (const auto& m : cal.mean_maps)
      if (m.runs > 0) std::printf("; mean of %d runs %.2f", m.runs, mean_of_runs_rms_pp(previous_layer_rows, cal, m.runs));
    std::printf("\n");
  }
  std::printf("wrote %s (window runs %.1f s)\n", file.c_str(), report.window_seconds);
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "fit the real-time core's calibration to full-engine runs over a design of experiments");
  cmd->add_option("--out", opt->out_dir, "output directory: calibration.json, and doe/ when the design is run "
                                         "(default out/calibration)");
  cmd->add_option("--doe", opt->doe_dir,
                  "read the design's full-engine results from the sweep.json files in DIR's subdirectories "
                  "(validation* = held out) instead of running it; with --points, added to the file's points");
  cmd->add_option("--points", opt->points_file,
                  "fit on the full-engine points kept in this calibration file (any model version) instead of "
                  "running the design (with --doe DIR: and DIR's points)");
  cmd->add_option("--jobs", opt->jobs, "full-engine runs at once when running the design (default 2)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--seeds", opt->seeds, "full-engine seeds per design point when running the design (default 8)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--window-seeds", opt->window_seeds,
                  "window DEM seeds per point, for the fit and the error report (default 24, as the shipped calibration; --quick: 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--rolling", opt->rolling,
                  "candidate silica rolling frictions for the window (default 0.05,0.1,0.15,0.2,0.3,0.4,0.5)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--window", opt->window,
                  "a window DEM setting to calibrate for, KEY=VALUE (repeatable; the keys of recoat predict --window); "
                  "default: the shipped settings")
      ->take_all();
  cmd->add_flag("--quick", opt->quick, "a tiny design (7 + 1 points, 1 seed, smaller job) to check the command works");
  cmd->add_flag("--json", opt->json, "print one JSON document on stdout (progress stays on stderr)");
  cmd->callback([opt] {
    try {
      set_exit_code(run_calibrate(*opt));
    } catch (const sim::SceneError& e) {
      report_error("calibrate", e.what());
      set_exit_code(2);
    } catch (const BadInput& e) {
      report_error("calibrate", e.what());
      set_exit_code(2);
    } catch (const std::invalid_argument& e) {
      report_error("calibrate", e.what());
      set_exit_code(2);
    } catch (const std::exception& e) {
      report_error("calibrate", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
