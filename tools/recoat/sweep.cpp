// `recoat sweep [SCENE]`: the recoating job of a scene run over a product of scene-key values
// (mixing ratio, recoating speed, or any key), several seeds per point, in parallel child
// processes; the repeats summarised per point (Grubbs' outlier screen, mean ± sd) into
// DIR/sweep.csv, DIR/runs.csv, DIR/sweep.json and SVG charts beside the published points.
// Resumable: each finished run is a file under DIR/runs/ that is never redone. Options and
// keys: docs/cli.md.
//
// Under mpirun or srun (several ranks) rank 0 hands the runs out to the other ranks instead
// of child processes, one at a time to whichever asks, and writes every file from their replies;
// the output is the same (docs/scale.md).
//
// The plan (sweep_plan.hpp), the run files and summaries (sweep_results.hpp), the charts
// (sweep_charts.hpp), the child processes (sweep_pool.hpp), the MPI task farm (sweep_mpi.hpp)
// and its messages (sweep_messages.hpp) are separate; this file parses the options, validates
// every point's scene before anything runs, and is the one place a run is simulated
// (simulate_run), in a child process or in an MPI worker.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/sweep_charts.hpp"
#include "tools/recoat/sweep_messages.hpp"
#include "tools/recoat/sweep_mpi.hpp"
#include "tools/recoat/sweep_plan.hpp"
#include "tools/recoat/sweep_pool.hpp"
#include "tools/recoat/sweep_reference.hpp"
#include "tools/recoat/sweep_results.hpp"

#include "sim/output/output_file.hpp"
#include "sim/process/recoating_run.hpp"
#include "sim/scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

namespace recoat::cli {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string scene_path;
  std::vector<std::string> vary;
  std::string ratios, speeds;
  int seeds = 5;
  std::vector<std::string> overrides;
  std::string out_dir = "out/sweep";
  int jobs = 0;                 // 0 = every core
  int threads_per_run = 1;
  std::string layers = "all";
  double grubbs_alpha = 0.05;
  bool grubbs_once = false;
  std::string reference;        // empty = the embedded table
  bool restart = false;
  bool paraview = false;
  bool json = false;
};

// Bad arguments, refused before anything runs (exit code 2).
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string duration_text(double s) {
  char buffer[32];
  if (s < 10) std::snprintf(buffer, sizeof buffer, "%.1f s", s);
  else if (s < 90) std::snprintf(buffer, sizeof buffer, "%.0f s", s);
  else if (s < 90 * 60) std::snprintf(buffer, sizeof buffer, "%.0f min", s / 60);
  else std::snprintf(buffer, sizeof buffer, "%.1f h", s / 3600);
  return buffer;
}

std::string run_path(const std::string& dir, const SweepRun& run, const char* ext) {
  return (fs::path(dir) / "runs" / (run.id + ext)).string();
}

void write_text_atomically(const std::string& path, const std::string& text) {
  sim::OutputFile file(path, sim::OutputFile::Mode::replace_atomically);
  file.write(text);
  file.close();
}

// The scene with more overrides, all applied to its text at once, so a set that is valid
// together is accepted whatever its order (applied one by one, shortening the job box before
// moving the measuring region into it would be refused half way).
sim::Scene with_overrides(const sim::Scene& scene, const std::vector<std::string>& more) {
  std::vector<std::string> all = scene.overrides;
  all.insert(all.end(), more.begin(), more.end());
  return sim::parse_scene(scene.source_text, scene.origin, all, scene.base_directory);
}

// The one place a run is simulated: in a child process (run_one) or in an MPI worker
// (run_in_worker). Throws what the scene or the run throws.
sim::RecoatingResult simulate_run(const sim::Scene& start, const SweepRun& run, int threads, bool paraview,
                                  const std::string& out_dir, const std::function<void(const std::string&)>& log) {
  const sim::Scene scene = with_overrides(start, run.overrides);
  sim::RecoatingRunOptions options;
  options.threads = threads;
  options.write_output = paraview;
  if (paraview) options.output_directory = (fs::path(out_dir) / "runs" / run.id).string();
  options.log = log;
  return sim::run_recoating(scene, options);
}

// A child process's run: it writes its own files (the log as it goes).
int run_one(const sim::Scene& start, const SweepRun& run, const SweepOptions& opt) {
  const std::string error_path = run_path(opt.out_dir, run, ".error");
  std::error_code ignored;
  fs::remove(error_path, ignored);  // from an earlier attempt
  try {
    std::ofstream log(run_path(opt.out_dir, run, ".log"));
    const sim::RecoatingResult result =
        simulate_run(start, run, opt.threads_per_run, opt.paraview, opt.out_dir,
                     [&log](const std::string& line) { log << line << "\n" << std::flush; });
    write_run_record(run_path(opt.out_dir, run, ".json"), run_record(run, result));
    return 0;
  } catch (const std::exception& e) {
    std::ofstream(error_path) << e.what() << "\n";
    return 1;
  }
}

// An MPI worker's run: everything goes back to rank 0 in the reply, which writes the files.
RunReply run_in_worker(const sim::Scene& start, const WorkerSetup& setup, const std::string& task,
                       const std::string& host) {
  const auto started = std::chrono::steady_clock::now();
  RunReply reply;
  reply.host = host;
  try {
    const SweepRun run = task_from_message(task);
    const sim::RecoatingResult result =
        simulate_run(start, run, setup.threads_per_run, setup.paraview, setup.out_dir,
                     [&reply](const std::string& line) { reply.log.push_back(line); });
    reply.record = run_record(run, result);
    reply.ok = true;
  } catch (const std::exception& e) {
    reply.error = e.what();
  }
  reply.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return reply;
}

std::string first_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

void write_plan_file(const SweepPlan& plan, const nlohmann::json& identity, const fs::path& dir) {
  nlohmann::json columns = nlohmann::json::array();
  for (const auto& a : plan.axes) columns.push_back({{"key", a.key}, {"column", a.column}, {"labels", a.labels}});
  const nlohmann::json file = {{"identity", identity},
                               {"scene_origin", plan.scene_origin},
                               {"axes", columns},
                               {"points", plan.points.size()},
                               {"runs", plan.runs.size()}};
  write_text_atomically((dir / "plan.json").string(), file.dump(1) + "\n");
}

// plan.json: resume if it matches (or only adds seeds), refuse if not (unless --restart), write it if new.
void prepare_directory(const SweepPlan& plan, const SweepOptions& opt) {
  const fs::path dir(opt.out_dir);
  const fs::path plan_file = dir / "plan.json";
  const nlohmann::json identity = plan_identity(plan);
  if (fs::exists(plan_file) && !opt.restart) {
    nlohmann::json stored;
    try {
      std::ifstream in(plan_file);
      stored = nlohmann::json::parse(in).at("identity");
    } catch (const std::exception& e) {
      throw BadInput(plan_file.string() + " cannot be read (" + e.what() +
                     "); use --restart to start this directory afresh or --out another directory");
    }
    if (adds_seeds_only(stored, identity)) {
      // More seeds for a sweep that is otherwise the same: its runs are kept, the plan grows.
      std::cerr << "sweep: " << opt.out_dir << " had " << stored.at("seeds").get<int>() << " seeds per point; "
                << plan.seeds << " now (its finished runs are kept)\n";
      write_plan_file(plan, identity, dir);
      fs::create_directories(dir / "runs");
      return;
    }
    const auto differences = plan_differences(stored, identity);
    if (!differences.empty()) {
      std::string text;
      for (const auto& d : differences) text += "; " + d;
      throw BadInput(opt.out_dir + " holds a different sweep" + text +
                     ". Rerun with the same arguments to resume it, --restart to discard its runs, or --out another directory");
    }
    fs::create_directories(dir / "runs");
    return;
  }
  if (opt.restart && fs::exists(dir / "runs")) {
    for (const auto& entry : fs::directory_iterator(dir / "runs")) {
      const auto ext = entry.path().extension();
      if (ext == ".json" || ext == ".log" || ext == ".error" || ext == ".tmp") fs::remove(entry.path());
      else if (entry.is_directory()) fs::remove_all(entry.path());  // --paraview output of a run
    }
  }
  fs::create_directories(dir / "runs");
  write_plan_file(plan, identity, dir);
}

std::string mean_sd_text(const QuantitySummary& q, const char* format) {
  if (!std::isfinite(q.mean)) return "-";
  char a[32], b[32];
  std::snprintf(a, sizeof a, format, q.mean);
  if (!std::isfinite(q.sd)) return a;
  std::snprintf(b, sizeof b, format, q.sd);
  return std::string(a) + " \u00b1 " + b;
}

void print_table(const SweepPlan& plan, const std::vector<PointSummary>& points) {
  std::printf("%-6s %-28s %7s  %-18s %-20s %-18s\n", "point", "values", "seeds", "porosity", "particle vol. mm3",
              "shear force mN");
  for (const auto& ps : points) {
    const auto& q = ps.quantities;
    const std::string seeds = std::to_string(q[0].kept) + "/" + std::to_string(ps.finished_seeds.size());
    std::printf("%-6s %-28s %7s  %-18s %-20s %-18s\n", plan.points[ps.point].id.c_str(),
                plan.points[ps.point].label.c_str(), seeds.c_str(), mean_sd_text(q[0], "%.4f").c_str(),
                mean_sd_text(q[1], "%.4g").c_str(), mean_sd_text(q[2], "%.4g").c_str());
  }
}

// Everything a sweep has settled before any run: the plan, the scene the runs start from, the
// runs already done and the ones to do.
struct PreparedSweep {
  SweepOptions opt;
  LayerSelection layers;
  sim::GrubbsSettings grubbs;
  std::vector<PublishedPoint> published;
  SweepPlan plan;
  sim::Scene start;                                // the scene without overrides
  std::vector<std::optional<RunRecord>> records;   // per planned run
  std::vector<std::size_t> todo;
};

// Arguments -> plan, every point's scene validated before anything runs; the output directory
// prepared and what is already done read. opt.jobs is the number of runs at once.
PreparedSweep prepare_sweep(const SweepOptions& opt, const std::string& at_once_how) {
  PreparedSweep s;
  s.opt = opt;
  std::vector<SweepAxis> axes;
  try {
    if (!opt.ratios.empty()) axes.push_back(ratio_axis(opt.ratios));
    if (!opt.speeds.empty()) axes.push_back(speed_axis(opt.speeds));
    for (const auto& v : opt.vary) axes.push_back(parse_vary(v));
    s.layers = parse_layer_selection(opt.layers);
    s.grubbs.alpha = opt.grubbs_alpha;
    s.grubbs.iterate = !opt.grubbs_once;
    sim::grubbs_critical_value(3, s.grubbs.alpha);  // refuses a bad alpha now, not after the runs
    s.published = load_published_study(opt.reference);
  } catch (const std::exception& e) {
    throw BadInput(e.what());
  }
  const sim::Scene base =
      opt.scene_path.empty() ? sim::default_scene(opt.overrides) : sim::load_scene_file(opt.scene_path, opt.overrides);
  try {
    s.plan = make_sweep_plan(base.origin, base.source_text, opt.overrides, axes, opt.seeds, base.seed);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  // Runs apply their overrides on top of the base text, which already has the --set ones.
  s.start = opt.scene_path.empty() ? sim::default_scene() : sim::load_scene_file(opt.scene_path);
  for (const auto& point : s.plan.points) {
    try {
      with_overrides(s.start, s.plan.runs[point.index * std::size_t(s.plan.seeds)].overrides);
    } catch (const sim::SceneError& e) {
      throw BadInput("point " + point.id + " (" + point.label + "): " + e.what());
    }
  }
  prepare_directory(s.plan, opt);

  // What is already done.
  s.records.resize(s.plan.runs.size());
  std::vector<bool> finished(s.plan.runs.size(), false);
  for (const auto& run : s.plan.runs) {
    std::string problem;
    s.records[run.index] = read_run_record(run_path(opt.out_dir, run, ".json"), run, &problem);
    finished[run.index] = s.records[run.index].has_value();
    if (!problem.empty()) std::cerr << "sweep: ignoring " << problem << "; the run is done again\n";
  }
  s.todo = runs_to_do(s.plan, finished);
  const std::size_t total = s.plan.runs.size();
  std::cerr << "sweep: " << s.plan.points.size() << " points x " << s.plan.seeds << " seeds = " << total
            << " runs; " << total - s.todo.size() << " already done in " << opt.out_dir << ", " << s.todo.size()
            << " to run";
  if (!s.todo.empty())
    std::cerr << ", " << std::min<std::size_t>(std::size_t(opt.jobs), s.todo.size()) << " at a time" << at_once_how;
  std::cerr << "\n";
  return s;
}

// How a run ended, whichever way it ran: its record file is written if ok.
struct RunEnd {
  std::size_t run = 0;
  bool ok = false;
  std::string reason;  // when not ok
  double wall_s = 0;
};

// Takes each finished run's record and prints a progress line with the time left.
class SweepProgress {
 public:
  SweepProgress(PreparedSweep& sweep, std::vector<FailedRun>& failed)
      : s_(sweep), failed_(failed), done_(sweep.plan.runs.size() - sweep.todo.size()) {}

  void finished(const RunEnd& end) {
    const SweepRun& run = s_.plan.runs[end.run];
    ++done_;
    ++done_now_;
    std::string what;
    if (end.ok) {
      std::string problem;
      s_.records[run.index] = read_run_record(run_path(s_.opt.out_dir, run, ".json"), run, &problem);
      if (s_.records[run.index]) {
        try {
          char buffer[64];
          std::snprintf(buffer, sizeof buffer, "porosity %.3f", run_values(*s_.records[run.index], s_.layers)[0]);
          what = buffer;
        } catch (const std::exception& e) {
          what = e.what();
        }
      } else {
        failed_.push_back({run.index, "finished but left no readable result: " + problem});
        what = "FAILED, " + failed_.back().reason;
      }
    } else {
      failed_.push_back({run.index, end.reason});
      what = "FAILED (" + end.reason + ")";
    }
    // Time left: the mean wall time of this session's runs, times the runs left, shared among
    // the runs that run at once.
    wall_sum_s_ += end.wall_s;
    const std::size_t total = s_.plan.runs.size();
    const std::size_t runs_left = total - done_;
    const double left =
        wall_sum_s_ / double(done_now_) * double(runs_left) /
        double(std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(s_.opt.jobs), runs_left)));
    std::cerr << "[" << done_ << "/" << total << "] " << s_.plan.points[run.point].label << " seed " << run.seed
              << ": " << what << " (" << duration_text(end.wall_s) << ")";
    if (done_ < total) std::cerr << "; ~" << duration_text(left) << " left";
    std::cerr << std::endl;
    if (end.ok && s_.records[run.index])
      for (const auto& w : s_.records[run.index]->warnings) std::cerr << "  warning: " << w << std::endl;
  }

 private:
  PreparedSweep& s_;
  std::vector<FailedRun>& failed_;
  std::size_t done_;
  std::size_t done_now_ = 0;
  double wall_sum_s_ = 0;
};

// The runs to do in child processes, --jobs at a time.
void run_in_child_processes(PreparedSweep& s, SweepProgress& progress) {
  run_in_children(
      s.todo, s.opt.jobs, [&](std::size_t r) { return run_one(s.start, s.plan.runs[r], s.opt); },
      [&](const ChildOutcome& outcome) {
        RunEnd end{outcome.task, outcome.ok(), "", outcome.wall_s};
        if (!outcome.ok()) {
          end.reason = describe_outcome(outcome);
          const std::string message = first_line_of(run_path(s.opt.out_dir, s.plan.runs[outcome.task], ".error"));
          if (!message.empty() && outcome.signal == 0) end.reason += ": " + message;
        }
        progress.finished(end);
      });
}

// Rank 0 of an MPI sweep: the runs to do handed out to the worker ranks; every file written
// here from their replies (the record with the same function the child processes use).
void run_on_worker_ranks(PreparedSweep& s, SweepProgress& progress) {
  hand_out_tasks(
      s.todo,
      [&](std::size_t r) {
        std::error_code ignored;
        fs::remove(run_path(s.opt.out_dir, s.plan.runs[r], ".error"), ignored);  // from an earlier attempt
        return task_message(s.plan.runs[r]);
      },
      [&](const WorkerReply& w) {
        const SweepRun& run = s.plan.runs[w.task];
        RunEnd end{w.task, false, "", 0};
        const std::string rank = "rank " + std::to_string(w.rank);
        try {
          const RunReply reply = reply_from_message(w.text, "reply from " + rank);
          end.wall_s = reply.wall_s;
          std::string log;
          for (const auto& line : reply.log) log += line + "\n";
          write_text_atomically(run_path(s.opt.out_dir, run, ".log"), log);
          if (!reply.ok) {
            end.reason = "error on " + rank + " (" + reply.host + "): " + reply.error;
            write_text_atomically(run_path(s.opt.out_dir, run, ".error"), reply.error + "\n");
          } else if (reply.record->id != run.id) {
            end.reason = rank + " replied with run " + reply.record->id + " to run " + run.id;
          } else {
            write_run_record(run_path(s.opt.out_dir, run, ".json"), *reply.record);
            end.ok = true;
          }
        } catch (const std::invalid_argument& e) {
          end.reason = e.what();
        }
        progress.finished(end);
      });
}

// A worker rank: waits for rank 0's setup, then runs what it is given until told to stop.
// Returns 2 if rank 0 refused the arguments (it said why).
int serve_as_worker(const MpiSession& mpi) {
  const std::string text = broadcast_text("");
  if (text.empty()) return 2;
  const WorkerSetup setup = setup_from_message(text);
  const sim::Scene start = sim::parse_scene(setup.scene_text, setup.scene_origin, {}, setup.base_directory);
  serve_tasks([&](const std::string& task) { return reply_message(run_in_worker(start, setup, task, mpi.host())); });
  return 0;
}

// Summaries, tables, charts, the report; the exit code.
int finish_sweep(const PreparedSweep& s, const std::vector<FailedRun>& failed) {
  const SweepOptions& opt = s.opt;
  const SweepPlan& plan = s.plan;
  const auto& records = s.records;
  std::vector<PointSummary> points;
  try {
    points = summarise_sweep(plan, records, failed, s.layers, s.grubbs);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  const nlohmann::json document = sweep_json(plan, points, records, s.layers, s.grubbs);
  const fs::path dir(opt.out_dir);
  write_text_atomically((dir / "sweep.json").string(), document.dump(2) + "\n");
  write_sweep_tables((dir / "sweep.csv").string(), (dir / "runs.csv").string(), plan, points, records, s.layers);
  double region_volume_mm3 = NAN;
  for (const auto& r : records)
    if (r && !r->layers.empty()) {
      region_volume_mm3 = r->layers.front().region_volume_mm3;
      break;
    }
  std::vector<std::string> skipped;
  std::vector<std::string> written;
  for (const auto& c : sweep_charts(plan, points, s.published, region_volume_mm3, s.layers, &skipped)) {
    sim::write_svg_chart((dir / c.file_name).string(), c.chart);
    written.push_back(c.file_name);
  }
  for (const auto& sk : skipped) std::cerr << "sweep: " << sk << "\n";

  if (opt.json) {
    std::cout << document.dump(2) << "\n";
  } else {
    print_table(plan, points);
    std::printf("results in %s: sweep.csv, runs.csv, sweep.json", opt.out_dir.c_str());
    for (const auto& w : written) std::printf(", %s", w.c_str());
    std::printf("\n");
  }
  if (!failed.empty()) {
    std::cerr << "sweep: " << failed.size() << " run(s) failed:";
    for (const auto& f : failed)
      std::cerr << " " << plan.points[plan.runs[f.run].point].label << " seed " << plan.runs[f.run].seed << " ("
                << f.reason << ");";
    std::cerr << " rerun the same command to retry them\n";
    return 1;
  }
  return 0;
}

// Rank 0 of an MPI sweep. Until the setup is broadcast the workers wait for it: a refusal
// before then is broadcast as an empty setup, so that they end too. Once the runs are handed
// out, a failure here would leave them waiting: it ends the job.
int run_sweep_on_rank0(SweepOptions opt, const MpiSession& mpi) {
  const int workers = mpi.size() - 1;
  if (opt.jobs != 0) std::cerr << "sweep: --jobs is not used under MPI: each worker rank runs one run at a time\n";
  opt.jobs = workers;
  PreparedSweep s;
  try {
    s = prepare_sweep(opt, " on " + std::to_string(workers) + " MPI worker rank" + (workers == 1 ? "" : "s"));
  } catch (...) {
    broadcast_text("");
    throw;
  }
  WorkerSetup setup;
  setup.scene_origin = s.start.origin;
  setup.scene_text = s.start.source_text;
  setup.base_directory = s.start.base_directory;
  setup.threads_per_run = opt.threads_per_run;
  setup.paraview = opt.paraview;
  setup.out_dir = opt.out_dir;
  broadcast_text(setup_message(setup));
  std::vector<FailedRun> failed;
  try {
    SweepProgress progress(s, failed);
    run_on_worker_ranks(s, progress);
  } catch (const std::exception& e) {
    report_error("sweep", std::string(e.what()) + "; ending the MPI job (finished runs are kept: rerun to resume)");
    mpi.abort(1);
  }
  return finish_sweep(s, failed);
}

int run_sweep(const SweepOptions& in) {
  if (in.threads_per_run < 1) throw BadInput("--threads-per-run must be at least 1");
  if (started_by_mpi_launcher()) {
    MpiSession mpi;
    if (mpi.size() < 2)
      throw BadInput("started by an MPI launcher with one rank: an MPI sweep needs at least 2 (rank 0 hands out "
                     "the runs, the others run them); without the launcher the sweep uses --jobs child processes");
    if (mpi.rank() == 0) return run_sweep_on_rank0(in, mpi);
    try {
      return serve_as_worker(mpi);
    } catch (const std::exception& e) {
      report_error("sweep", "rank " + std::to_string(mpi.rank()) + ": " + e.what() + "; ending the MPI job");
      mpi.abort(1);
    }
  }
  SweepOptions opt = in;
  if (opt.jobs <= 0) opt.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  PreparedSweep s = prepare_sweep(opt, "");
  std::vector<FailedRun> failed;
  SweepProgress progress(s, failed);
  run_in_child_processes(s, progress);
  return finish_sweep(s, failed);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "recoating runs over a product of scene-key values, several seeds each, summarised with charts");
  cmd->add_option("SCENE", opt->scene_path, "scene file (TOML); none sweeps the built-in default scene");
  cmd->add_option("--vary", opt->vary,
                  "KEY=v1,v2,... sweep a scene key over these values (repeatable; the full product is run). "
                  "Short names: speed_mm_s, silica_mass_fraction, frequency_Hz, amplitude_mm, slot_width_mm, "
                  "layer_thickness_mm, layers")
      ->allow_extra_args(false);
  cmd->add_option("--ratios", opt->ratios, "silica:ceramsite mass ratios, e.g. 1:9,3:7,4:6,5:5 (sweeps silica_mass_fraction)");
  cmd->add_option("--speeds", opt->speeds, "recoating speeds in mm/s, e.g. 120,160,200 (sweeps speed_mm_s)");
  cmd->add_option("--seeds", opt->seeds, "runs per point; run k uses scene.seed = the scene's seed + k (default 5)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--set", opt->overrides, "override a scene key in every run, KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--out", opt->out_dir, "output directory (default out/sweep)");
  cmd->add_option("--jobs", opt->jobs, "runs at once, each in its own process (default: the number of cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--threads-per-run", opt->threads_per_run, "engine threads inside each run (default 1)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--layers", opt->layers,
                  "which layers a run's value is the mean of: all (default), K, or K-M (layer indices from 0)");
  cmd->add_option("--grubbs-alpha", opt->grubbs_alpha, "significance of Grubbs' one-sided outlier test (default 0.05)");
  cmd->add_flag("--grubbs-once", opt->grubbs_once, "apply Grubbs' test once per point instead of repeating it");
  cmd->add_option("--reference", opt->reference,
                  "CSV of published points to draw beside ours (default: the embedded published_recoating_study.csv)");
  cmd->add_flag("--restart", opt->restart, "discard the runs already in --out and start the sweep afresh");
  cmd->add_flag("--paraview", opt->paraview, "write each run's ParaView/CSV output under DIR/runs/<run>/");
  cmd->add_flag("--json", opt->json, "print sweep.json on stdout (progress stays on stderr)");
  cmd->callback([opt] {
    try {
      set_exit_code(run_sweep(*opt));
    } catch (const sim::SceneError& e) {
      report_error("sweep", e.what());
      set_exit_code(2);
    } catch (const BadInput& e) {
      report_error("sweep", e.what());
      set_exit_code(2);
    } catch (const std::exception& e) {
      report_error("sweep", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
