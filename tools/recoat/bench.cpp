// `recoat bench`: engine throughput in particle-steps per second and peak memory per body, on
// the cases of bench_cases.hpp, each phase timed on its own:
//   settling  - the first N steps after insertion, while grains fall and pile up;
//   dense_bed - after a further untimed stretch in which the bed comes to rest, M steps
//               (the schedule of the LIGGGHTS reference, tools/bench/liggghts/).
// Each case runs in its own child process so that its peak resident memory is its own.
// Prints a table, or with --json one object {"cases": [...]} (keys in docs/cli.md).
#include "tools/recoat/bench_cases.hpp"
#include "tools/recoat/commands.hpp"
#include "tools/recoat/bench_realtime.hpp"
#include "tools/recoat/effects_bench_case.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace recoat::cli {
namespace {

struct BenchOptions {
  std::vector<std::size_t> sizes{20000, 80000};
  std::vector<int> elements{1, 15};
  // The schedule of tools/bench/liggghts/bench_case.in, so both codes time the same states:
  // 20,000 timed steps of settling, 30,000 untimed, 10,000 timed on the bed at rest.
  std::uint64_t settle_steps = 20000;
  std::uint64_t rest_steps = 30000;
  std::uint64_t dense_steps = 10000;
  double skin_fraction = 0.125;  // Verlet skin / diameter
  std::vector<int> threads{1, 0};  // 0 = every core
  bool quick = false;
  bool json = false;
  bool effects = false;      // the effects benchmark instead of the engine cases
  int effects_repeats = 5;
  bool effects_callgrind = false;
  int realtime_layers = 100;  // the real-time benchmark's job length; 0 = skip it
  bool realtime_only = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json phase_result(const std::string& name, const BenchCaseSpec& spec,
                            std::uint64_t steps, double wall_s, const sim::Engine& engine) {
  const auto& w = engine.world();
  const double bodies = double(w.particles.body_count());
  return {{"name", name},
          {"bodies", w.particles.body_count()},
          {"elements_per_body", spec.elements_per_body},
          {"threads", engine.world().threads},
          {"skin_m", engine.skin_m()},
          {"steps", steps},
          {"wall_s", wall_s},
          {"particle_steps_per_s", bodies * double(steps) / wall_s},
          {"element_steps_per_s", double(w.particles.element_count()) * double(steps) / wall_s},
          {"peak_rss_bytes", peak_rss_bytes()},
          {"peak_rss_bytes_per_body", double(peak_rss_bytes()) / bodies},
          {"neighbour_builds", engine.neighbour_builds()},
          {"removed_bodies", w.removed_bodies},
          {"first_removed", w.removed_log.empty() ? nlohmann::json() : nlohmann::json{
              {"time_s", w.removed_log[0].time_s},
              {"position_m", {w.removed_log[0].position_m.x(), w.removed_log[0].position_m.y(), w.removed_log[0].position_m.z()}},
              {"velocity_m_s", {w.removed_log[0].velocity_m_s.x(), w.removed_log[0].velocity_m_s.y(), w.removed_log[0].velocity_m_s.z()}}}},
          {"contacts_per_body", double(w.stats.particle_contacts + w.stats.wall_contacts) / bodies},
          {"mean_speed_m_s", std::sqrt(2 * w.particles.kinetic_energy_J() /
                                       (bodies * w.particles.mass[0]))}};
}

// Runs one case in this process; returns its phases.
nlohmann::json run_case(const BenchCaseSpec& spec, const BenchOptions& opt) {
  sim::Engine engine = make_bench_engine(spec, opt.skin_fraction, spec.threads);
  engine.initialise();
  const std::string base = std::string(spec.elements_per_body == 1 ? "spheres_" : "clumps15_") +
                           std::to_string(spec.bodies / 1000) + "k" +
                           (spec.threads == 1 ? "" : "_threads" + std::to_string(engine.world().threads));
  nlohmann::json phases = nlohmann::json::array();
  auto t0 = std::chrono::steady_clock::now();
  engine.run(opt.settle_steps);
  phases.push_back(phase_result(base + "_settling", spec, opt.settle_steps, seconds_since(t0), engine));

  // Untimed: let the bed come to rest.
  engine.run(opt.rest_steps);
  t0 = std::chrono::steady_clock::now();
  engine.run(opt.dense_steps);
  auto dense = phase_result(base + "_dense_bed", spec, opt.dense_steps, seconds_since(t0), engine);
  dense["steps_before"] = opt.settle_steps + opt.rest_steps;
  phases.push_back(dense);
  return phases;
}

// Forks, runs `work` in the child, reads its JSON back through a pipe.
nlohmann::json run_in_child(const std::function<nlohmann::json()>& work) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe() failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    close(fd[0]);
    std::string text;
    int code = 0;
    try {
      text = work().dump();
    } catch (const std::exception& e) {
      text = nlohmann::json{{"error", e.what()}}.dump();
      code = 1;
    }
    std::size_t off = 0;
    while (off < text.size()) {
      const ssize_t n = write(fd[1], text.data() + off, text.size() - off);
      if (n <= 0) break;
      off += std::size_t(n);
    }
    close(fd[1]);
    _exit(code);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, std::size_t(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (text.empty()) throw std::runtime_error("benchmark child process died without a result");
  auto result = nlohmann::json::parse(text);
  if (result.is_object() && result.contains("error"))
    throw std::runtime_error(result["error"].get<std::string>());
  return result;
}

nlohmann::json run_case_in_child(const BenchCaseSpec& spec, const BenchOptions& opt) {
  return run_in_child([&] { return run_case(spec, opt); });
}

// The effects benchmark's programs, beside this binary (tools/CMakeLists.txt).
std::filesystem::path effects_program(const std::string& name) {
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe").parent_path() / name;
  if (!std::filesystem::exists(exe))
    throw std::runtime_error(exe.string() + " is missing (tools/build builds it beside recoat)");
  return exe;
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// One run of an effects program as a fresh process. Under callgrind, also the instructions
// executed (valgrind's "Collected" total), read from its log.
struct EffectsRun {
  nlohmann::json result;
  double instructions = NAN;
};

struct EffectsCommand {
  std::string program;             // recoat-effects-case or recoat-effects-baseline
  std::vector<std::string> extra;  // scene overrides
};

std::string effects_command_line(const EffectsCommand& c, bool callgrind, const std::string& log) {
  std::string command;
  if (callgrind)
    command = "valgrind --tool=callgrind --callgrind-out-file=/dev/null --log-file=" + shell_quoted(log) + " ";
  command += shell_quoted(effects_program(c.program).string());
  for (const auto& e : c.extra) command += " " + shell_quoted(e);
  return command;
}

EffectsRun finish_effects_run(FILE* pipe, const EffectsCommand& c, bool callgrind, const std::string& log) {
  std::string text;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) text.append(buf, n);
  const int status = pclose(pipe);
  if (status != 0 || text.empty())
    throw std::runtime_error(c.program + " failed" + (callgrind ? " under valgrind (is valgrind installed?)" : ""));
  EffectsRun run;
  run.result = nlohmann::json::parse(text);
  if (callgrind) {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
      const auto k = line.find("Collected :");
      if (k != std::string::npos) run.instructions = std::stod(line.substr(k + 11));
    }
    std::filesystem::remove(log);
    if (!std::isfinite(run.instructions)) throw std::runtime_error("no instruction count in " + log);
  }
  return run;
}

// Runs the commands, `parallel` at a time, each a fresh process; results in the same order.
std::vector<EffectsRun> run_effects_programs(const std::vector<EffectsCommand>& commands, bool callgrind,
                                             std::size_t parallel) {
  std::vector<EffectsRun> runs(commands.size());
  for (std::size_t first = 0; first < commands.size(); first += parallel) {
    const std::size_t last = std::min(commands.size(), first + parallel);
    std::vector<FILE*> pipes;
    std::vector<std::string> logs;
    std::fflush(nullptr);
    for (std::size_t k = first; k < last; ++k) {
      logs.push_back((std::filesystem::temp_directory_path() /
                      ("recoat_effects_callgrind_" + std::to_string(getpid()) + "_" + std::to_string(k) + ".log"))
                         .string());
      FILE* pipe = popen(effects_command_line(commands[k], callgrind, logs.back()).c_str(), "r");
      if (!pipe) throw std::runtime_error("cannot start " + commands[k].program);
      pipes.push_back(pipe);
    }
    for (std::size_t k = first; k < last; ++k)
      runs[k] = finish_effects_run(pipes[k - first], commands[k], callgrind, logs[k - first]);
  }
  return runs;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The four variants: the reference case with cohesion and drag off in the build without them
// (the zero-cost claim's reference) and in this build, then with each on (its cost).
const std::vector<std::pair<std::string, EffectsCommand>>& effects_variants() {
  static const std::vector<std::pair<std::string, EffectsCommand>> v = {
      {"baseline_build", {"recoat-effects-baseline", {}}},
      {"off", {"recoat-effects-case", {"effects.cohesion=off", "effects.drag=off"}}},
      {"cohesion_on", {"recoat-effects-case", {"effects.cohesion=on", "effects.drag=off"}}},
      {"drag_on", {"recoat-effects-case", {"effects.cohesion=off", "effects.drag=on"}}}};
  return v;
}

// Timing: each repeat runs the four variants back to back, one at a time (the first two
// alternate in order), so a ratio within one repeat compares runs made under the same machine
// conditions; ratios are the medians over repeats of these paired ratios of CPU time. These
// machines are noisy (the same run varies by 10 % from one minute to the next), so the
// instruction counts under callgrind (--effects-callgrind) are the firmer measure.
nlohmann::json effects_timing(const BenchOptions& opt) {
  const auto& variants = effects_variants();
  std::map<std::string, std::vector<double>> wall, cpu;
  std::map<std::string, nlohmann::json> last;
  for (int r = 0; r < opt.effects_repeats; ++r) {
    std::vector<std::size_t> order{0, 1, 2, 3};
    if (r % 2) std::swap(order[0], order[1]);
    for (std::size_t k : order) {
      const auto& [name, command] = variants[k];
      const nlohmann::json result = run_effects_programs({command}, false, 1)[0].result;
      wall[name].push_back(result["wall_s"].get<double>());
      cpu[name].push_back(result["cpu_s"].get<double>());
      last[name] = result;
      if (!opt.json) {
        std::printf("effects %-15s run %d: %7.2f s wall, %7.2f s CPU, %llu steps\n", name.c_str(), r + 1,
                    result["wall_s"].get<double>(), result["cpu_s"].get<double>(),
                    (unsigned long long)result["steps"].get<std::uint64_t>());
        std::fflush(stdout);
      }
    }
  }
  if (last["baseline_build"]["steps"] != last["off"]["steps"])
    throw std::runtime_error("the baseline and the default build ran different numbers of steps");
  auto paired = [&](const std::string& a, const std::string& b) {
    std::vector<double> ratios;
    for (std::size_t r = 0; r < cpu[a].size(); ++r) ratios.push_back(cpu[a][r] / cpu[b][r]);
    return ratios;
  };
  const std::vector<double> off_base = paired("off", "baseline_build");
  return {{"case_overrides", effects_bench_case_overrides()},
          {"repeats", opt.effects_repeats},
          {"steps", last["off"]["steps"]},
          {"peak_bodies", last["off"]["peak_bodies"]},
          {"baseline_wall_s", wall["baseline_build"]},
          {"off_wall_s", wall["off"]},
          {"cohesion_on_wall_s", wall["cohesion_on"]},
          {"drag_on_wall_s", wall["drag_on"]},
          {"baseline_cpu_s", cpu["baseline_build"]},
          {"off_cpu_s", cpu["off"]},
          {"cohesion_on_cpu_s", cpu["cohesion_on"]},
          {"drag_on_cpu_s", cpu["drag_on"]},
          {"off_over_baseline_per_repeat", off_base},
          {"off_over_baseline", median(off_base)},
          {"cohesion_on_over_off", median(paired("cohesion_on", "off"))},
          {"drag_on_over_off", median(paired("drag_on", "off"))},
          {"effects_off", last["off"]["effects"]},
          {"effects_cohesion_on", last["cohesion_on"]["effects"]},
          {"effects_drag_on", last["drag_on"]["effects"]}};
}

// The same four variants under callgrind, on a shorter bed (the run is ~50 times slower there),
// two at a time: instructions executed, repeatable to well under 0.1 %.
const std::vector<std::string>& callgrind_case_overrides() {
  static const std::vector<std::string> o = {
      "process.job_box.length_mm=2.0", "process.sand.charge_mg=1.2", "process.measure.region_y_mm=[0.5, 1.5]",
      "process.timing.settle_before_first_pass_s=0.003", "process.timing.prefeed_s=0.002"};
  return o;
}

nlohmann::json effects_callgrind(const BenchOptions& opt) {
  std::vector<EffectsCommand> commands;
  for (const auto& [name, c] : effects_variants()) {
    EffectsCommand shorter = c;
    shorter.extra.insert(shorter.extra.begin(), callgrind_case_overrides().begin(), callgrind_case_overrides().end());
    commands.push_back(shorter);
  }
  if (!opt.json) std::printf("effects under callgrind: 4 runs, 2 at a time (about 10 minutes each)...\n");
  std::fflush(stdout);
  const std::vector<EffectsRun> runs = run_effects_programs(commands, true, 2);
  nlohmann::json instructions;
  for (std::size_t k = 0; k < runs.size(); ++k) instructions[effects_variants()[k].first] = runs[k].instructions;
  const double off = runs[1].instructions;
  return {{"case_overrides_added", callgrind_case_overrides()},
          {"steps", runs[1].result["steps"]},
          {"instructions", instructions},
          {"off_over_baseline", off / runs[0].instructions},
          {"cohesion_on_over_off", runs[2].instructions / off},
          {"drag_on_over_off", runs[3].instructions / off}};
}

void run_effects_bench(const BenchOptions& opt) {
  nlohmann::json j = effects_timing(opt);
  double decisive = j["off_over_baseline"].get<double>();
  j["measure"] = "cpu_time";
  if (opt.effects_callgrind) {
    j["callgrind"] = effects_callgrind(opt);
    decisive = j["callgrind"]["off_over_baseline"].get<double>();
    j["measure"] = "instructions";
  }
  j["within_3_percent"] = decisive <= 1.03;
  if (opt.json) {
    std::cout << nlohmann::json{{"effects", j}}.dump(2) << "\n";
    return;
  }
  std::printf("CPU time, median of paired ratios over %d repeats: off / baseline build %.4f; cohesion on / off "
              "%.3f; drag on / off %.3f\n",
              opt.effects_repeats, j["off_over_baseline"].get<double>(), j["cohesion_on_over_off"].get<double>(),
              j["drag_on_over_off"].get<double>());
  if (opt.effects_callgrind)
    std::printf("instructions (callgrind): off / baseline build %.5f; cohesion on / off %.4f; drag on / off %.4f\n",
                j["callgrind"]["off_over_baseline"].get<double>(), j["callgrind"]["cohesion_on_over_off"].get<double>(),
                j["callgrind"]["drag_on_over_off"].get<double>());
  std::printf("off within 3 %% of the build without the effects (by %s): %s\n",
              j["measure"].get<std::string>().c_str(), decisive <= 1.03 ? "yes" : "NO");
}

void run_bench(const BenchOptions& in) {
  if (in.effects) {
    run_effects_bench(in);
    return;
  }
  BenchOptions opt = in;
  if (opt.quick) {
    opt.sizes = {2000};
    opt.settle_steps = 2000;
    opt.rest_steps = 4000;
    opt.dense_steps = 1000;
  }
  nlohmann::json cases = nlohmann::json::array();
  if (opt.realtime_only) opt.elements.clear();
  for (int elements : opt.elements)
    for (std::size_t n : opt.sizes)
    for (int threads : opt.threads) {
      BenchCaseSpec spec;
      spec.threads = threads;
      spec.bodies = n;
      spec.elements_per_body = elements;
      spec.box_side_m = 6e-3 * std::sqrt(double(n) / 20000.0);
      for (auto& phase : run_case_in_child(spec, opt)) {
        if (!opt.json) {
          std::printf("%-26s %8zu bodies x %2d  %7llu steps  %10.3g particle-steps/s  %6.0f B/body\n",
                      phase["name"].get<std::string>().c_str(), phase["bodies"].get<std::size_t>(),
                      phase["elements_per_body"].get<int>(),
                      (unsigned long long)phase["steps"].get<std::uint64_t>(),
                      phase["particle_steps_per_s"].get<double>(),
                      phase["peak_rss_bytes_per_body"].get<double>());
          std::fflush(stdout);
        }
        cases.push_back(phase);
      }
    }
  nlohmann::json out{{"cases", cases}};
  const int rt_layers = opt.quick ? std::min(opt.realtime_layers, 5) : opt.realtime_layers;
  if (rt_layers > 0) out["realtime"] = realtime_bench(rt_layers, opt.json);
  if (opt.json) std::cout << out.dump(2) << "\n";
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "engine throughput (particle-steps/s) and memory per particle");
  cmd->add_option("--sizes", opt->sizes, "numbers of grains (default 20000 80000)");
  cmd->add_option("--elements", opt->elements, "elements per grain: 1 = spheres, 15 = clumps (default both)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--settle-steps", opt->settle_steps, "timed steps while grains fall and settle");
  cmd->add_option("--dense-steps", opt->dense_steps, "timed steps on the bed at rest");
  cmd->add_option("--rest-steps", opt->rest_steps, "untimed steps between the two timed phases (default 30000)");
  cmd->add_option("--skin-fraction", opt->skin_fraction, "Verlet skin as a fraction of the grain diameter (default 0.125)")
      ->check(CLI::Range(0.01, 2.0));
  cmd->add_option("--threads", opt->threads, "thread counts to run each case with, 0 = every core (default 1 0)");
  cmd->add_flag("--quick", opt->quick, "a small, fast version (2000 grains) to check the command works");
  cmd->add_flag("--json", opt->json, "print one JSON object instead of the table");
  cmd->add_option("--realtime-layers", opt->realtime_layers,
                  "layers of the real-time benchmark's job (default 100; 0 skips it)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--realtime-only", opt->realtime_only, "only the real-time benchmark (no engine cases)");
  cmd->add_flag("--effects", opt->effects,
                "the effects benchmark instead: the spreading case with cohesion and drag off, against a "
                "build without them, and the cost of each when on");
  cmd->add_option("--effects-repeats", opt->effects_repeats, "repeats of the four effects variants (default 5)")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("--effects-callgrind", opt->effects_callgrind,
                "with --effects: also count instructions under valgrind's callgrind (repeatable where wall time "
                "is noisy; about 20 minutes more)");
  cmd->callback([opt] {
    try {
      run_bench(*opt);
    } catch (const std::exception& e) {
      report_error("bench", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
