// `recoat run [SCENE]`: a full-fidelity DEM run of a scene file, or of the built-in default
// scene. Prints what the scene set up, a line per output step, and the run summary (or, with
// --json, only the summary as JSON on stdout). Writes ParaView files, steps.csv and
// summary.json under the output directory. Keys: docs/cli.md.
#include "tools/recoat/commands.hpp"
#include "tools/recoat/effects_json.hpp"

#include "sim/output/csv.hpp"
#include "sim/output/paraview_writer.hpp"
#include "sim/output/run_summary.hpp"
#include "sim/process/recoating_run.hpp"
#include "tools/recoat/sweep_results.hpp"  // layer_json: the same layer object as a sweep's run files
#include "sim/scene/build_scene.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/short_default.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unistd.h>
#include <memory>
#include <nlohmann/json.hpp>

namespace recoat::cli {
namespace {

struct RunOptions {
  std::string scene_path;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool no_output = false;
  bool json = false;
  bool full = false;
  int threads = 1;
  std::string write_default_scene;
};

// `recoat run` with no scene runs the shorter version of the default scene
// (sim/scene/short_default.hpp: one layer on a shorter, narrower job box) so that the first
// command a user types answers in about a minute and a half on one core; --full runs the default
// scene as written (docs/cli.md).
const std::vector<std::string>& kShortDefault = sim::short_default_overrides();

void run_process_command(const RunOptions& opt, const sim::Scene& scene) {
  std::ostream& info = opt.json ? std::cerr : std::cout;
  sim::RecoatingRunOptions ro;
  ro.write_output = !opt.no_output;
  ro.output_directory = !opt.out_dir.empty() ? opt.out_dir : scene.output.directory;
  ro.threads = opt.threads;
  ro.log = [&](const std::string& line) { info << line << "\n" << std::flush; };
  int last_pct = -1;
  const bool tty = isatty(fileno(stderr));
  ro.progress = [&](double f) {
    const int pct = int(f * 100);
    if (pct == last_pct || !tty) return;
    last_pct = pct;
    std::fprintf(stderr, "\r%3d %%", pct);
    if (pct >= 100) std::fprintf(stderr, "\n");
  };
  const sim::RecoatingResult r = sim::run_recoating(scene, ro);

  nlohmann::json j;
  j["format_version"] = 1;
  j["scene"] = scene.name;
  j["steps"] = r.steps;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["time_step_s"] = r.time_step_s;
  j["peak_bodies"] = r.peak_bodies;
  j["neighbour_builds"] = r.neighbour_builds;
  j["effects"] = effect_decisions_json(scene.effect_decisions);
  j["layers"] = nlohmann::json::array();
  for (const auto& m : r.layers) j["layers"].push_back(layer_json(m));
  j["mass"] = {{"charged_mg", r.mass.charged_kg * 1e6},
               {"charged_grains", r.mass.charged_bodies},
               {"left_hopper_mg", r.mass.left_hopper_kg * 1e6},
               {"in_hopper_mg", r.mass.in_hopper_kg * 1e6},
               {"on_bed_mg", r.mass.on_bed_kg * 1e6},
               {"swept_past_end_mg", r.mass.swept_past_end_kg * 1e6},
               {"elsewhere_mg", r.mass.elsewhere_kg * 1e6},
               {"largest_grain_mg", r.mass.largest_grain_kg * 1e6},
               {"first_charge_mg", r.first_charge_kg * 1e6},
               {"asked_charge_mg", scene.process->sand.charge_kg * 1e6}};
  j["warnings"] = r.warnings;
  if (!opt.no_output) {
    std::filesystem::create_directories(ro.output_directory);
    std::ofstream f(ro.output_directory + "/summary.json");
    f << j.dump(2) << "\n";
    std::vector<sim::CsvRow> rows;
    for (const auto& m : r.layers)
      rows.push_back({std::to_string(m.index), sim::csv_number(m.porosity), sim::csv_number(m.particle_volume_mm3),
                      sim::csv_number(m.roughness_mm), sim::csv_number(m.coordination),
                      sim::csv_number(m.silica_fraction), sim::csv_number(m.segregation_index),
                      sim::csv_number(m.bond_shear_force_mN), std::to_string(m.bonds),
                      sim::csv_number(m.bending_strength_MPa)});
    sim::write_csv(ro.output_directory + "/layers.csv",
                   {"index", "porosity", "particle_volume_mm3", "roughness_mm", "coordination", "silica_fraction",
                    "segregation_index", "bond_shear_force_mN", "bonds", "bending_strength_MPa"},
                   rows);
  }
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("\nlayer  porosity  solid_mm3  rough_mm  coord  silica  shear_mN  bending_MPa\n");
  for (const auto& m : r.layers)
    std::printf("%5d  %8.4f  %9.4f  %8.4f  %5.2f  %6.3f  %8.3f  %11.3f\n", m.index, m.porosity,
                m.particle_volume_mm3, m.roughness_mm, m.coordination, m.silica_fraction, m.bond_shear_force_mN,
                m.bending_strength_MPa);
  std::printf("done: %llu steps, %.4f s simulated in %.1f s wall time\n", (unsigned long long)r.steps,
              r.simulated_time_s, r.wall_time_s);
  for (const auto& w : r.warnings) std::printf("warning: %s\n", w.c_str());
  if (!opt.no_output) std::printf("results in %s\n", ro.output_directory.c_str());
}

void run_scene_command(const RunOptions& opt) {
  if (!opt.write_default_scene.empty()) {
    std::ofstream f(opt.write_default_scene);
    f << sim::default_scene_toml();
    f.close();
    if (!f) throw std::runtime_error("cannot write '" + opt.write_default_scene + "'");
    std::cout << "wrote the default scene to " << opt.write_default_scene << "\n";
    return;
  }
  std::vector<std::string> overrides = opt.overrides;
  if (opt.scene_path.empty() && !opt.full) {
    overrides.insert(overrides.begin(), kShortDefault.begin(), kShortDefault.end());
    std::string list;
    for (const auto& o : kShortDefault) list += " --set " + o;
    (opt.json ? std::cerr : std::cout) << "running the short version of the built-in default scene (" << list
                                       << "); --full runs all of it\n";
  }
  const sim::Scene scene = opt.scene_path.empty() ? sim::default_scene(overrides)
                                                  : sim::load_scene_file(opt.scene_path, overrides);
  if (scene.process) {
    run_process_command(opt, scene);
    return;
  }
  sim::BuiltScene built = sim::build_scene(scene);
  std::ostream& info = opt.json ? std::cerr : std::cout;
  for (const auto& line : built.log) info << line << "\n";

  const std::string out_dir = !opt.out_dir.empty() ? opt.out_dir : built.output.directory;
  const bool want_vtk = !opt.no_output && std::count(built.output.formats.begin(), built.output.formats.end(), "vtk");
  std::unique_ptr<sim::ParaViewWriter> writer;
  if (!opt.no_output) std::filesystem::create_directories(out_dir);
  if (want_vtk) writer = std::make_unique<sim::ParaViewWriter>(out_dir, built.name.empty() ? "run" : built.name);

  sim::Engine& engine = built.engine;
  const sim::World& w = engine.world();
  const auto& report = engine.initialisation_report();
  info << "time step " << w.dt_s << " s (Rayleigh time " << report.rayleigh_time_s << " s); "
       << w.particles.body_count() << " bodies, " << w.particles.element_count() << " elements, "
       << w.walls.size() << " walls; " << built.run.steps << " steps\n";
  if (report.relaxation_iterations > 0)
    info << "initial overlaps relaxed from " << report.initial_overlap_ratio << " to "
         << report.relaxed_overlap_ratio << " of a diameter in " << report.relaxation_iterations
         << " iterations\n";

  std::vector<sim::CsvRow> rows;
  double peak_overlap = 0;
  auto record = [&](std::uint64_t step) {
    if (writer) writer->write(w, step);
    rows.push_back({std::to_string(step), sim::csv_number(w.time_s), std::to_string(w.particles.body_count()),
                    sim::csv_number(w.particles.kinetic_energy_J()), sim::csv_number(w.stats.max_overlap_ratio),
                    std::to_string(w.stats.particle_contacts), std::to_string(w.stats.wall_contacts)});
    if (!opt.json)
      std::printf("step %9llu  t = %.6f s  bodies %7zu  KE %.3e J  overlap %.4f  contacts %zu + %zu walls\n",
                  (unsigned long long)step, w.time_s, w.particles.body_count(), w.particles.kinetic_energy_J(),
                  w.stats.max_overlap_ratio, w.stats.particle_contacts, w.stats.wall_contacts);
  };

  const auto t0 = std::chrono::steady_clock::now();
  record(0);
  const std::uint64_t every = built.output.every_steps;
  for (std::uint64_t k = 1; k <= built.run.steps; ++k) {
    sim::step_scene(built);
    peak_overlap = std::max(peak_overlap, w.stats.max_overlap_ratio);
    if ((every > 0 && k % every == 0) || k == built.run.steps) record(k);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (writer) writer->finish();

  sim::RunSummary summary = sim::summary_from_world(w);
  summary.scene = built.name;
  summary.wall_time_s = wall_s;
  summary.neighbour_builds = engine.neighbour_builds();
  summary.peak_overlap_ratio = peak_overlap;
  if (!opt.no_output) {
    sim::write_run_summary(out_dir + "/summary.json", summary);
    sim::write_csv(out_dir + "/steps.csv",
                   {"step", "time_s", "bodies", "kinetic_energy_J", "max_overlap_ratio", "particle_contacts",
                    "wall_contacts"},
                   rows);
  }
  if (opt.json) {
    nlohmann::json j = nlohmann::json::parse(sim::to_json_text(summary));
    j["effects"] = effect_decisions_json(scene.effect_decisions);
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("done: %llu steps, %.6f s simulated in %.1f s wall time; peak overlap %.4f; %zu bodies removed\n",
                (unsigned long long)summary.steps, summary.simulated_time_s, wall_s, peak_overlap,
                std::size_t(summary.removed_bodies));
    if (!opt.no_output) std::printf("results in %s\n", out_dir.c_str());
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "full-fidelity DEM run of a scene (default: the built-in scene)");
  cmd->add_option("SCENE", opt->scene_path, "scene file (TOML); none runs the built-in default scene");
  cmd->add_option("--set", opt->overrides, "override a scene key, KEY=VALUE (repeatable)")->take_all();
  cmd->add_option("--out", opt->out_dir, "output directory (default: the scene's output.directory)");
  cmd->add_flag("--no-output", opt->no_output, "write no files, print only");
  cmd->add_flag("--json", opt->json, "print the run summary as one JSON object");
  cmd->add_flag("--full", opt->full, "with no SCENE: the whole default scene, not its short version");
  cmd->add_option("--threads", opt->threads, "worker threads of the engine (default 1)")->check(CLI::Range(1, 256));
  cmd->add_option("--write-default-scene", opt->write_default_scene, "write the built-in scene to FILE and exit");
  cmd->callback([opt] {
    try {
      run_scene_command(*opt);
    } catch (const sim::SceneError& e) {
      report_error("run", e.what());
      set_exit_code(2);
    } catch (const std::invalid_argument& e) {
      report_error("run", e.what());
      set_exit_code(2);
    } catch (const std::exception& e) {
      report_error("run", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace recoat::cli
