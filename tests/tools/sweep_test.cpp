// Tests of the logic behind `recoat sweep` (tools/recoat/sweep_*.hpp): the plan of points and
// seeds, the identity that decides resume or refusal, run files, the per-point summary with
// Grubbs' screen, the tables and JSON keys the interface contract names, the published table,
// the charts, the child-process pool (limit, crash reporting) and the messages between the
// ranks of an MPI sweep. (The MPI sweep itself runs under mpirun: sweep_mpi_test.sh.)
#include "tools/recoat/sweep_charts.hpp"
#include "tools/recoat/sweep_messages.hpp"
#include "tools/recoat/sweep_plan.hpp"
#include "tools/recoat/sweep_pool.hpp"
#include "tools/recoat/sweep_reference.hpp"
#include "tools/recoat/sweep_results.hpp"

#include "sim/output/csv.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>
#include <unistd.h>

using namespace recoat::cli;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("recoat_sweep_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

SweepPlan ratio_speed_plan(int seeds = 3) {
  return make_sweep_plan("scene.toml", "[scene]\nname = \"t\"\n", {"process.layers=2"},
                         {ratio_axis("1:9,3:7"), speed_axis("120,160,200")}, seeds, 10);
}

// A run result with the given porosity in each of its layers (index 0, 1, ...).
RunRecord fake_record(const SweepRun& run, std::vector<double> porosity, double shear_mN = 500) {
  RunRecord r;
  r.id = run.id;
  r.point = run.point;
  r.seed = run.seed;
  for (std::size_t i = 0; i < porosity.size(); ++i) {
    recoat::sim::LayerMetrics m;
    m.index = int(i);
    m.porosity = porosity[i];
    m.region_volume_mm3 = 2.0;
    m.particle_volume_mm3 = (1 - porosity[i]) * 2.0;
    m.bond_shear_force_mN = shear_mN;
    m.porosity_profile = {porosity[i], porosity[i]};
    m.profile_y_mm = {1, 2};
    r.layers.push_back(m);
  }
  r.wall_time_s = 3;
  r.steps = 100;
  r.log = {"built"};
  return r;
}

}  // namespace

TEST_CASE("sweep axes come from --vary, --ratios and --speeds with short key names", "[sweep]") {
  const SweepAxis r = ratio_axis("1:9,3:7,4:6,5:5");
  CHECK(r.key == "process.sand.silica_mass_fraction");
  CHECK(r.values == std::vector<std::string>{"0.1", "0.3", "0.4", "0.5"});
  CHECK(r.labels.at(1) == "ratio 3:7");
  const SweepAxis s = speed_axis("120, 160,200");
  CHECK(s.key == "process.recoater.speed_mm_s");
  CHECK(s.values == std::vector<std::string>{"120", "160", "200"});
  const SweepAxis v = parse_vary("frequency_Hz=50,100");
  CHECK(v.key == "process.vibration.frequency_Hz");
  CHECK(parse_vary("engine.time_step_fraction=0.1,0.2").key == "engine.time_step_fraction");
  CHECK_THROWS_WITH(parse_vary("speed"), Contains("KEY=v1,v2"));
  CHECK_THROWS_WITH(parse_vary("sped_mm_s=1,2"), Contains("short names"));
  CHECK_THROWS_WITH(parse_vary("scene.seed=1,2"), Contains("--seeds"));
  CHECK_THROWS_WITH(parse_vary("layers=1,,2"), Contains("empty value"));
  CHECK_THROWS_WITH(speed_axis("120,120"), Contains("given twice"));
  CHECK_THROWS_WITH(speed_axis("-5"), Contains("above 0"));
  CHECK_THROWS_WITH(ratio_axis("3-7"), Contains("silica:ceramsite"));
  CHECK_THROWS_WITH(ratio_axis("1:9,2:18"), Contains("same mass fraction"));
}

TEST_CASE("columns are the last key component unless two swept keys share it", "[sweep]") {
  std::vector<SweepAxis> axes = {parse_vary("a.width_mm=1,2"), parse_vary("b.width_mm=3"), speed_axis("100")};
  name_columns(axes);
  CHECK(axes[0].column == "a.width_mm");
  CHECK(axes[1].column == "b.width_mm");
  CHECK(axes[2].column == "speed_mm_s");
  std::vector<SweepAxis> twice = {speed_axis("100"), parse_vary("speed_mm_s=120")};
  CHECK_THROWS_WITH(name_columns(twice), Contains("swept twice"));
}

TEST_CASE("the plan is the full product of the axes with the same seeds at every point", "[sweep]") {
  const SweepPlan plan = ratio_speed_plan(3);
  REQUIRE(plan.points.size() == 6);
  REQUIRE(plan.runs.size() == 18);
  // Last axis fastest: p001 is ratio 1:9 at speed 160.
  CHECK(plan.points[1].label == "ratio 1:9 speed 160");
  CHECK(plan.points[3].label == "ratio 3:7 speed 120");
  CHECK(plan.points[5].id == "p005");
  const SweepRun& run = plan.runs[3 * 4 + 2];  // point 4, k = 2
  CHECK(run.point == 4);
  CHECK(run.seed == 12);
  CHECK(run.id == "p004_seed12");
  CHECK(run.overrides == std::vector<std::string>{"process.layers=2", "process.sand.silica_mass_fraction=0.3",
                                                  "process.recoater.speed_mm_s=160", "scene.seed=12"});
  CHECK(plan.runs[0].seed == 10);
  CHECK_THROWS_WITH(make_sweep_plan("s", "", {}, {}, 3, 1), Contains("nothing to sweep"));
  CHECK_THROWS_WITH(make_sweep_plan("s", "", {}, {speed_axis("1")}, 0, 1), Contains("at least 1"));
}

TEST_CASE("a rerun resumes only with the same scene, overrides, axes and seeds", "[sweep]") {
  const SweepPlan plan = ratio_speed_plan(3);
  const nlohmann::json stored = plan_identity(plan);
  // Through text, as it is stored in plan.json.
  CHECK(plan_differences(nlohmann::json::parse(stored.dump()), plan_identity(ratio_speed_plan(3))).empty());
  const auto seeds = plan_differences(stored, plan_identity(ratio_speed_plan(5)));
  REQUIRE(seeds.size() == 1);
  CHECK_THAT(seeds[0], Contains("seeds: 3 in the directory, 5 now"));
  // More seeds alone grow the sweep (its runs kept); fewer, or more with anything else changed, do not.
  CHECK(adds_seeds_only(stored, plan_identity(ratio_speed_plan(5))));
  CHECK_FALSE(adds_seeds_only(plan_identity(ratio_speed_plan(5)), stored));
  CHECK_FALSE(adds_seeds_only(stored, stored));
  // ... because every run of the 3-seed plan is a run of the 5-seed plan, with the same file name.
  const SweepPlan grown = ratio_speed_plan(5);
  for (const SweepRun& run : plan.runs) {
    const bool found = std::any_of(grown.runs.begin(), grown.runs.end(), [&](const SweepRun& g) {
      return g.id == run.id && g.point == run.point && g.seed == run.seed && g.overrides == run.overrides;
    });
    CHECK(found);
  }
  const SweepPlan other_scene = make_sweep_plan("elsewhere.toml", "[scene]\nname = \"u\"\n", {"process.layers=2"},
                                                {ratio_axis("1:9,3:7"), speed_axis("120,160,200")}, 3, 10);
  const auto scene = plan_differences(stored, plan_identity(other_scene));
  REQUIRE(scene.size() == 1);
  CHECK_THAT(scene[0], Contains("scene text differs"));
  const SweepPlan other_speeds = make_sweep_plan("scene.toml", "[scene]\nname = \"t\"\n", {"process.layers=2"},
                                                 {ratio_axis("1:9,3:7"), speed_axis("120,200")}, 3, 10);
  CHECK(plan_differences(stored, plan_identity(other_speeds)).size() == 1);
  const SweepPlan other_speeds_more_seeds = make_sweep_plan(
      "scene.toml", "[scene]\nname = \"t\"\n", {"process.layers=2"}, {ratio_axis("1:9,3:7"), speed_axis("120,200")}, 5, 10);
  CHECK_FALSE(adds_seeds_only(stored, plan_identity(other_speeds_more_seeds)));
  // Finished runs are not redone.
  std::vector<bool> finished(plan.runs.size(), true);
  finished[4] = finished[17] = false;
  CHECK(runs_to_do(plan, finished) == std::vector<std::size_t>{4, 17});
}

TEST_CASE("a run file reads back as written and a wrong or broken one is not taken", "[sweep]") {
  TempDir dir("records");
  const SweepPlan plan = ratio_speed_plan(2);
  RunRecord written = fake_record(plan.runs[3], {0.4, 0.42});
  written.first_charge_kg = 3.25e-6;
  written.warnings = {"the first charge is 3.25 mg of the 3.5 mg asked"};
  write_run_record(dir.file("r.json"), written);
  CHECK_FALSE(fs::exists(dir.file("r.json.tmp")));
  std::string problem;
  const auto back = read_run_record(dir.file("r.json"), plan.runs[3], &problem);
  REQUIRE(back);
  CHECK(problem.empty());
  CHECK(back->layers.size() == 2);
  CHECK(back->layers[1].porosity == 0.42);
  CHECK(back->layers[0].porosity_profile == written.layers[0].porosity_profile);
  CHECK(back->log == written.log);
  CHECK(back->first_charge_kg == 3.25e-6);
  CHECK(back->warnings == written.warnings);
  // A file from before first_charge_kg and warnings were kept reads as none.
  {
    nlohmann::json old = run_record_json(written);
    old.erase("warnings");
    old["mass"].erase("first_charge_kg");
    const RunRecord o = run_record_from_json(old, "old.json");
    CHECK(o.warnings.empty());
    CHECK(o.first_charge_kg == 0);
  }
  // Another run's file, a truncated file, no file.
  CHECK_FALSE(read_run_record(dir.file("r.json"), plan.runs[4], &problem));
  CHECK_THAT(problem, Contains("expected p002_seed10"));
  const std::string text = read_text(dir.file("r.json"));
  std::ofstream(dir.file("cut.json")) << text.substr(0, text.size() / 2);
  problem.clear();
  CHECK_FALSE(read_run_record(dir.file("cut.json"), plan.runs[3], &problem));
  CHECK_FALSE(problem.empty());
  problem.clear();
  CHECK_FALSE(read_run_record(dir.file("none.json"), plan.runs[3], &problem));
  CHECK(problem.empty());
}

TEST_CASE("a run's value is the mean over its layers or over the chosen ones", "[sweep]") {
  const SweepPlan plan = ratio_speed_plan(1);
  const RunRecord r = fake_record(plan.runs[0], {0.30, 0.40, 0.50});
  CHECK(run_values(r, parse_layer_selection("all"))[0] == Approx(0.40));
  CHECK(run_values(r, parse_layer_selection("2"))[0] == Approx(0.50));
  CHECK(run_values(r, parse_layer_selection("1-2"))[0] == Approx(0.45));
  CHECK(run_values(r, parse_layer_selection("1-2"))[1] == Approx(1.1));  // particle volume, mm^3
  CHECK(parse_layer_selection("1-2").text() == "1-2");
  CHECK_THROWS_WITH(run_values(r, parse_layer_selection("5")), Contains("no measured layer in --layers 5"));
  CHECK_THROWS_WITH(parse_layer_selection("2-1"), Contains("K <= M"));
  CHECK_THROWS_WITH(parse_layer_selection("x"), Contains("expected all"));
}

TEST_CASE("each point is summarised as mean and sd of the seeds Grubbs' test keeps", "[sweep]") {
  const SweepPlan plan = make_sweep_plan("s", "", {}, {speed_axis("120,160")}, 5, 1);
  std::vector<std::optional<RunRecord>> records(plan.runs.size());
  // Point 0: porosity 0.40, 0.41, 0.39, 0.40, 0.60 (0.60 is an outlier: G = 1.78 > 1.672).
  const double p0[] = {0.40, 0.41, 0.39, 0.40, 0.60};
  for (int k = 0; k < 5; ++k) records[std::size_t(k)] = fake_record(plan.runs[std::size_t(k)], {p0[k], p0[k]});
  // Point 1: seed 3 (k = 2) failed, the others are close.
  const double p1[] = {0.30, 0.31, 0, 0.29, 0.30};
  for (int k : {0, 1, 3, 4}) records[std::size_t(5 + k)] = fake_record(plan.runs[std::size_t(5 + k)], {p1[k]});
  const std::vector<FailedRun> failed = {{7, "killed by signal 9 (Killed)"}};
  const LayerSelection all;
  const auto points = summarise_sweep(plan, records, failed, all, {});
  REQUIRE(points.size() == 2);
  const QuantitySummary& q0 = points[0].quantities[0];
  CHECK(points[0].finished_seeds.size() == 5);
  CHECK(q0.kept == 4);
  CHECK(q0.outlier_seeds == std::vector<std::uint64_t>{5});
  CHECK(q0.mean == Approx(0.40));
  CHECK(q0.sd == Approx(std::sqrt(0.0002 / 3)));
  CHECK(points[1].finished_seeds == std::vector<std::uint64_t>{1, 2, 4, 5});
  CHECK(points[1].quantities[0].kept == 4);
  CHECK(points[1].failed.size() == 1);

  // The JSON keys of the interface contract.
  const nlohmann::json j = sweep_json(plan, points, records, all, {});
  REQUIRE(j.at("points").size() == 2);
  const auto& pt = j.at("points")[0];
  CHECK(pt.at("speed_mm_s") == 120.0);
  CHECK(pt.at("seeds") == 5);
  CHECK(pt.at("kept_seeds") == 4);
  CHECK(pt.at("porosity_mean").get<double>() == Approx(0.40));
  CHECK(pt.at("porosity_sd").get<double>() == Approx(std::sqrt(0.0002 / 3)));
  CHECK(pt.at("bond_shear_force_mN_mean").get<double>() == Approx(500));
  CHECK(pt.at("bond_shear_force_mN_sd").get<double>() == 0.0);
  CHECK(pt.at("particle_volume_mm3_mean").get<double>() == Approx(1.2));
  CHECK(pt.at("porosity_outliers")[0].at("seed") == 5);
  CHECK(pt.at("porosity_values").size() == 5);
  CHECK(j.at("points")[1].at("failed_seeds")[0].at("seed") == 3);
  CHECK(j.at("failed_runs")[0].at("reason") == "killed by signal 9 (Killed)");
  CHECK(j.at("runs")[7].at("status") == "failed");

  TempDir dir("tables");
  write_sweep_tables(dir.file("sweep.csv"), dir.file("runs.csv"), plan, points, records, all);
  const auto sweep = recoat::sim::read_csv(dir.file("sweep.csv"));
  REQUIRE(sweep.size() == 3);
  CHECK(sweep[0][0] == "point");
  CHECK(sweep[0][1] == "speed_mm_s");
  CHECK(sweep[0][2] == "seeds");
  CHECK(sweep[0][4] == "porosity_mean");
  CHECK(sweep[1][1] == "120");
  CHECK(sweep[1][3] == "4");
  CHECK(std::stod(sweep[1][4]) == Approx(0.40));
  const auto runs = recoat::sim::read_csv(dir.file("runs.csv"));
  REQUIRE(runs.size() == 11);
  CHECK(runs[8][0] == "p001_seed3");
  CHECK(runs[8][4] == "failed");
  CHECK(runs[8][5].empty());
}

TEST_CASE("the embedded published table is the repository's copy and reads as published", "[sweep]") {
  const std::string file = std::string(RECOAT_SOURCE_DIR) + "/tools/recoat/data/published_recoating_study.csv";
  CHECK(published_study_csv() == read_text(file));
  const auto points = load_published_study("");
  REQUIRE(points.size() == 7);
  CHECK(points[1].study == "ratio");
  CHECK(points[1].silica_mass_fraction() == Approx(0.3));
  CHECK(points[1].porosity_pct == 21.3);
  CHECK(std::isnan(points[2].porosity_pct));  // 4:6 has only a shear force
  CHECK(points[2].bond_shear_force_mN == 248);
  CHECK(points[5].speed_mm_s == 160);
  CHECK(points[5].porosity_pct == 21.1);
  CHECK_THROWS_WITH(parse_published_study("study,silica_parts\nratio,1\n", "t.csv"), Contains("no column"));
  const std::string header = read_text(file).substr(0, read_text(file).find('\n') + 1);
  CHECK_THROWS_WITH(parse_published_study(header + "ratio,1,9,,abc,,,,,\n", "t.csv"),
                    Contains("t.csv:2: porosity_pct: 'abc'"));
}

TEST_CASE("charts against ratio and speed draw a series per other value and the published points", "[sweep]") {
  const SweepPlan plan = ratio_speed_plan(2);
  std::vector<std::optional<RunRecord>> records(plan.runs.size());
  for (const auto& run : plan.runs) records[run.index] = fake_record(run, {0.3 + 0.01 * double(run.point)});
  const auto points = summarise_sweep(plan, records, {}, {}, {});
  std::vector<std::string> skipped;
  const auto charts = sweep_charts(plan, points, load_published_study(""), 2.0, {}, &skipped);
  CHECK(skipped.empty());
  std::vector<std::string> names;
  for (const auto& c : charts) names.push_back(c.file_name);
  CHECK(names == std::vector<std::string>{
                     "porosity_vs_silica_mass_fraction.svg", "particle_volume_vs_silica_mass_fraction.svg",
                     "bond_shear_force_vs_silica_mass_fraction.svg", "porosity_vs_speed_mm_s.svg",
                     "particle_volume_vs_speed_mm_s.svg", "bond_shear_force_vs_speed_mm_s.svg"});
  // Porosity against ratio: one series per speed, then the published ratio sweep, whose 4:6
  // point has no porosity and is left out; percent becomes a fraction.
  const auto& by_ratio = charts[0].chart;
  REQUIRE(by_ratio.series.size() == 4);
  CHECK(by_ratio.series[0].label == "ours, speed 120");
  CHECK(by_ratio.series[0].points.size() == 2);
  CHECK(by_ratio.series[0].points[1].x == Approx(0.3));
  CHECK(by_ratio.series[0].points[1].y == Approx(0.33));  // point 3 = ratio 3:7 speed 120
  const auto& theirs = by_ratio.series[3];
  REQUIRE(theirs.points.size() == 3);
  CHECK(theirs.points[0].x == Approx(0.1));
  CHECK(theirs.points[0].y == Approx(0.317));
  // Shear force against ratio keeps the 4:6 point (248 mN).
  CHECK(charts[2].chart.series[3].points.size() == 4);
  // Particle volume as solid fraction: theirs over 2240 mm^3, ours over the region given.
  CHECK(charts[1].chart.series[3].points[0].y == Approx(1530.0 / 2240.0));
  CHECK(charts[1].chart.series[0].points[0].y == Approx((1 - 0.30) * 2.0 / 2.0));
  // Against speed: the published speed sweep (120, 160, 200).
  const auto& by_speed = charts[3].chart;
  REQUIRE(by_speed.series.size() == 3);
  CHECK(by_speed.series[2].points.size() == 3);
  CHECK(by_speed.series[2].points[0].y == Approx(0.141));
  // Every chart renders.
  for (const auto& c : charts) CHECK_NOTHROW(recoat::sim::svg_chart_text(c.chart));
}

TEST_CASE("no more children run at once than --jobs allows and each outcome is reported", "[sweep]") {
  TempDir dir("pool");
  const std::vector<std::size_t> tasks = {0, 1, 2, 3, 4, 5};
  std::vector<ChildOutcome> outcomes;
  run_in_children(
      tasks, 2,
      [&](std::size_t t) {
        using clock = std::chrono::system_clock;
        const auto start = clock::now().time_since_epoch().count();
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
        const auto end = clock::now().time_since_epoch().count();
        std::ofstream(dir.file(std::to_string(t))) << start << " " << end;
        if (t == 3) std::raise(SIGKILL);
        if (t == 4) throw std::runtime_error("boom");
        return t == 5 ? 3 : 0;
      },
      [&](const ChildOutcome& o) { outcomes.push_back(o); });
  REQUIRE(outcomes.size() == 6);
  std::sort(outcomes.begin(), outcomes.end(), [](const auto& a, const auto& b) { return a.task < b.task; });
  CHECK(outcomes[0].ok());
  CHECK(outcomes[0].wall_s >= 0.15);
  CHECK(describe_outcome(outcomes[3]) == "killed by signal 9 (Killed)");
  CHECK(describe_outcome(outcomes[4]) == "exit status 125");
  CHECK(describe_outcome(outcomes[5]) == "exit status 3");
  // At any child's start, at most one other child's interval covers it.
  std::vector<std::pair<long long, long long>> spans;
  for (std::size_t t : tasks) {
    std::ifstream in(dir.file(std::to_string(t)));
    long long a = 0, b = 0;
    in >> a >> b;
    spans.push_back({a, b});
  }
  for (const auto& s : spans) {
    int overlapping = 0;
    for (const auto& o : spans)
      if (o.first <= s.first && s.first < o.second) ++overlapping;
    CHECK(overlapping <= 2);
  }
  CHECK_THROWS_WITH(run_in_children(tasks, 0, [](std::size_t) { return 0; }, [](const ChildOutcome&) {}),
                    Contains("--jobs"));
}

TEST_CASE("a task, a worker's reply and the setup cross between MPI ranks unchanged", "[sweep]") {
  const SweepPlan plan = ratio_speed_plan(2);
  const SweepRun& run = plan.runs[5];
  const SweepRun task = task_from_message(task_message(run));
  CHECK(task.index == run.index);
  CHECK(task.point == run.point);
  CHECK(task.repeat == run.repeat);
  CHECK(task.seed == run.seed);
  CHECK(task.id == run.id);
  CHECK(task.overrides == run.overrides);

  WorkerSetup setup;
  setup.scene_origin = "scenes/a.toml";
  setup.scene_text = "[scene]\nname = \"t\"\n";
  setup.base_directory = "scenes";
  setup.threads_per_run = 2;
  setup.paraview = true;
  setup.out_dir = "out/x";
  const WorkerSetup back = setup_from_message(setup_message(setup));
  CHECK(back.scene_origin == setup.scene_origin);
  CHECK(back.scene_text == setup.scene_text);
  CHECK(back.base_directory == setup.base_directory);
  CHECK(back.threads_per_run == 2);
  CHECK(back.paraview);
  CHECK(back.out_dir == "out/x");

  // The run file rank 0 writes from a reply is the one the run would have written itself, to
  // the byte: numbers that do not print short, a NaN (null) and a negative zero included.
  RunRecord record = fake_record(run, {0.1 + 0.2, 1.0 / 3.0});
  record.layers[0].bond_shear_force_mN = std::numeric_limits<double>::quiet_NaN();
  record.layers[1].roughness_mm = -0.0;
  record.mass.on_bed_kg = 1.2345678901234567e-7;
  record.wall_time_s = 0.1;
  RunReply reply;
  reply.ok = true;
  reply.record = record;
  reply.log = {"built", "layer 0: porosity 0.3"};
  reply.wall_s = 12.5;
  reply.host = "node7";
  const RunReply got = reply_from_message(reply_message(reply), "reply from rank 2");
  REQUIRE(got.ok);
  REQUIRE(got.record);
  CHECK(got.log == reply.log);
  CHECK(got.wall_s == 12.5);
  CHECK(got.host == "node7");
  TempDir dir("messages");
  write_run_record(dir.file("direct.json"), record);
  write_run_record(dir.file("sent.json"), *got.record);
  CHECK(read_text(dir.file("sent.json")) == read_text(dir.file("direct.json")));

  // A failed run's reply; messages that are not what they should be are refused, naming why.
  RunReply failed;
  failed.error = "scene.toml: process.layers: must be at least 1";
  failed.log = {"built"};
  const RunReply f = reply_from_message(reply_message(failed), "reply from rank 2");
  CHECK_FALSE(f.ok);
  CHECK_FALSE(f.record);
  CHECK(f.error == failed.error);
  CHECK_THROWS_WITH(reply_from_message("{\"message_version\": 1, \"ok\": true}", "reply from rank 2"),
                    Contains("reply from rank 2: missing key"));
  std::string other_version = reply_message(failed);
  other_version.replace(other_version.find("\"message_version\":1"), 19, "\"message_version\":9");
  CHECK_THROWS_WITH(reply_from_message(other_version, "reply from rank 2"), Contains("same build"));
  std::string no_record = reply_message(failed);
  no_record.replace(no_record.find("\"ok\":false"), 10, "\"ok\":true");
  CHECK_THROWS_WITH(reply_from_message(no_record, "reply from rank 2"), Contains("no 'record'"));
  CHECK_THROWS_WITH(task_from_message("not json"), Contains("sweep task from rank 0: not JSON"));
}
