// The recoating process end to end on a small strip: the sand's mass is accounted for over a
// multi-layer run, a run is deterministic for its seed and differs across seeds, a first
// charge that cannot be poured in time is refused or reported, a hopper that runs low during a
// pass is reported, and a job box open at its end has no end wall and still accounts for its sand.
//
// The scene is the built-in default with overrides that make it small enough for the test suite:
// ceramsite spheres only (silica clumps have smaller element spheres and so a 2.2x smaller time
// step), a 0.9 mm strip (above the periodic limit of three neighbour cutoffs, 0.8 mm) over a
// 3 mm job box, and a faster return. The process is the same code as the full scene's.
#include "sim/process/recoater_layout.hpp"
#include "sim/process/recoating_run.hpp"
#include "sim/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace recoat::sim;

namespace {

std::vector<std::string> small_strip(int layers, int seed) {
  return {"process.sand.silica_mass_fraction=0.0",
          "process.strip_width_mm=0.9",
          "process.job_box.length_mm=3.0",
          "process.measure.region_y_mm=[1.0, 2.5]",
          "process.measure.bonds=false",
          "process.sand.charge_mg=2.5",
          "process.recoater.return_speed_mm_s=600",
          "process.recoater.acceleration_m_s2=40",
          "process.timing.settle_before_first_pass_s=0.008",
          "process.timing.settle_after_last_pass_s=0.03",
          "process.layers=" + std::to_string(layers),
          "scene.seed=" + std::to_string(seed)};
}

}  // namespace

TEST_CASE("A multi-layer recoating run accounts for all the sand it charged, to one grain", "[process]") {
  const Scene scene = default_scene(small_strip(5, 1));
  const RecoatingResult r = run_recoating(scene);
  REQUIRE(r.layers.size() == 5);
  const MassAccount& m = r.mass;
  INFO("charged " << m.charged_kg << " hopper " << m.in_hopper_kg << " bed " << m.on_bed_kg << " swept "
                  << m.swept_past_end_kg << " elsewhere " << m.elsewhere_kg << " largest grain "
                  << m.largest_grain_kg);
  // Every grain poured is in the hopper, on the bed, past the end (removed from the domain, so
  // counted by the engine's removal bookkeeping, not by the classification) or in between (in
  // flight from the parked hopper into the pit, in front of the blade): nothing is made or lost.
  CHECK(std::abs(m.charged_kg - (m.in_hopper_kg + m.on_bed_kg + m.swept_past_end_kg + m.elsewhere_kg)) <=
        m.largest_grain_kg);
  // What left the hopper went to the bed, past the end or is on its way.
  CHECK(m.left_hopper_kg == Approx(m.on_bed_kg + m.swept_past_end_kg + m.elsewhere_kg).epsilon(1e-9));
  // Sand was spread and some was pushed past the end (the recoater carries a surplus).
  CHECK(m.on_bed_kg > 0);
  CHECK(m.swept_past_end_kg > 0);
  CHECK(m.left_hopper_kg == Approx(m.charged_kg - m.in_hopper_kg));
  // Five layers of 0.28 mm, each on top of the last: the bed holds at least four layers' worth at
  // a solid fraction of 0.3 (far below any packing: a check that the layers were spread at all).
  const double layer_volume = 0.9e-3 * 3e-3 * 0.28e-3;
  CHECK(m.on_bed_kg > 4 * 0.3 * layer_volume * 3030);
  for (const auto& layer : r.layers) {
    CHECK(layer.porosity > 0.2);
    CHECK(layer.porosity < 1.0);  // every layer holds some sand in the measuring region
  }
}

TEST_CASE("A short recoating run is deterministic for its seed and differs across seeds", "[process]") {
  const RecoatingResult a = run_recoating(default_scene(small_strip(1, 1)));
  const RecoatingResult b = run_recoating(default_scene(small_strip(1, 1)));
  const RecoatingResult c = run_recoating(default_scene(small_strip(1, 2)));
  REQUIRE(a.layers.size() == 1);
  CHECK(a.layers[0].porosity == b.layers[0].porosity);          // bit-identical
  CHECK(a.layers[0].particle_volume_mm3 == b.layers[0].particle_volume_mm3);
  CHECK(a.mass.on_bed_kg == b.mass.on_bed_kg);
  CHECK(a.layers[0].particle_volume_mm3 != c.layers[0].particle_volume_mm3);
  // The strip's 2.5 mg charge is poured in full before the first pass: no warning.
  CHECK(a.first_charge_kg >= 0.99 * 2.5e-6);
  CHECK(a.warnings.empty());
}

TEST_CASE("A charge the pour cannot place before the first pass is refused or run with a warning", "[process]") {
  // Even full batches (16 until 16 ms, each the pouring region at the loose solid fraction,
  // 2.9 mg) cannot pour 1000 mg: refused before the run, naming the key.
  std::vector<std::string> huge = small_strip(1, 1);
  huge.push_back("process.sand.charge_mg=1000");
  try {
    run_recoating(default_scene(huge));
    FAIL("a 1000 mg charge was not refused");
  } catch (const SceneError& e) {
    CHECK(e.key() == "process.sand.charge_mg");
    CHECK(std::string(e.what()).find("cannot be poured before the first pass") != std::string::npos);
  }
  // With no settling before the first pass a batch finds little room (the one before is still
  // falling through the region): 10 mg comes out near 7.5 (seed 1). The run goes on with it and
  // says what it poured, in its warnings and in its log.
  std::vector<std::string> hurried = small_strip(1, 1);
  hurried.push_back("process.sand.charge_mg=10");
  hurried.push_back("process.timing.settle_before_first_pass_s=0");
  const RecoatingResult r = run_recoating(default_scene(hurried));
  INFO("first charge " << r.first_charge_kg * 1e6 << " mg");
  CHECK(r.first_charge_kg < 0.99 * 10e-6);
  CHECK(r.first_charge_kg > 0);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("mg of the 10 mg asked (process.sand.charge_mg)") != std::string::npos);
  bool logged = false;
  for (const auto& line : r.log) logged = logged || line == "warning: " + r.warnings[0];
  CHECK(logged);
  REQUIRE(r.layers.size() == 1);
}

TEST_CASE("A hopper that runs low during a pass is reported with its layer and the charge key", "[process]") {
  // 0.15 mg (the pour places about 0.30) for a 0.5 mm layer at 0.9 mm across: a 6 mm box at a
  // solid fraction of 0.1 alone would take 0.82 mg, so the hopper runs low with the blade still
  // over the bed (seed 1: about 1 mm along), and the run says so, once.
  std::vector<std::string> scant = small_strip(1, 1);
  scant.push_back("process.sand.charge_mg=0.15");
  scant.push_back("process.layer_thickness_mm=0.5");
  scant.push_back("process.job_box.length_mm=6.0");
  const RecoatingResult r = run_recoating(default_scene(scant));
  REQUIRE(r.warnings.size() == 1);
  INFO(r.warnings[0]);
  CHECK(r.warnings[0].rfind("layer 0: the hopper ran low during the pass", 0) == 0);
  CHECK(r.warnings[0].find("of the 0.15 mg charge or three grains, process.sand.charge_mg") != std::string::npos);
  CHECK(r.warnings[0].find("along the 6 mm box") != std::string::npos);
  bool logged = false;
  for (const auto& line : r.log) logged = logged || line == "warning: " + r.warnings[0];
  CHECK(logged);
  // The 2.5 mg charge of the usual strip holds out: the determinism case above checks that it
  // gives no warning.
}

TEST_CASE("The recoater's timetable: passes at the set speed, a return to the start, the platform drops", "[process]") {
  const Scene scene = default_scene({"process.layers=3"});
  double largest = 0;
  for (const auto& t : scene.particle_types) largest = std::max(largest, t.size.max_m());
  const RecoaterLayout layout = layout_recoater(*scene.process, largest, "test");
  REQUIRE(layout.layers.size() == 3);
  const Motion& blade = layout.walls[layout.blade_wall].motion;
  const Motion& platform = layout.walls[layout.platform_wall].motion;
  const auto& l0 = layout.layers[0];
  // Mid-pass the blade moves at the cruise speed (plus the vibration's velocity along y).
  const double mid = 0.5 * (l0.pass_start_s + l0.pass_end_s);
  const double vib = 2 * M_PI * scene.process->vibration.frequency_Hz * scene.process->vibration.amplitude_m;
  CHECK(std::abs(blade.velocity_m_s(mid).y() - scene.process->recoater.speed_m_s) <= vib + 1e-12);
  // The pass covers the travel; the return brings it back (the vibration ends on whole periods).
  CHECK(blade.displacement_m(l0.measure_s).y() == Approx(layout.travel_m).epsilon(1e-9));
  CHECK(std::abs(blade.displacement_m(l0.return_end_s).y()) < 1e-12);
  // The platform drops one layer thickness at each measurement but the last.
  const double d = scene.process->layer_thickness_m;
  CHECK(platform.displacement_m(l0.measure_s - 1e-9).z() == 0);
  CHECK(platform.displacement_m(l0.measure_s).z() == Approx(-d));
  CHECK(platform.displacement_m(layout.layers[2].measure_s + 1).z() == Approx(-2 * d));
}

TEST_CASE("A job box open at its end has no end wall and the sand pushed past it leaves the domain", "[process]") {
  const auto has_end_wall = [](const Scene& scene) {
    double largest = 0;
    for (const auto& t : scene.particle_types) largest = std::max(largest, t.size.max_m());
    const RecoaterLayout layout = layout_recoater(*scene.process, largest, "test");
    for (const auto& w : layout.walls)
      if (w.name == "job_box_end_wall") return true;
    return false;
  };
  CHECK(has_end_wall(default_scene({})));
  std::vector<std::string> open = small_strip(1, 1);
  open.push_back("process.job_box.end_wall=false");
  const Scene scene = default_scene(open);
  REQUIRE_FALSE(has_end_wall(scene));
  // With no wall to push it over, the pile's surplus falls off the platform's edge: the mass
  // balance still closes to a grain, and what fell off is counted as swept past the end.
  const RecoatingResult r = run_recoating(scene);
  const MassAccount& m = r.mass;
  CHECK(std::abs(m.charged_kg - (m.in_hopper_kg + m.on_bed_kg + m.swept_past_end_kg + m.elsewhere_kg)) <=
        m.largest_grain_kg);
  CHECK(m.on_bed_kg > 0);
  CHECK(m.swept_past_end_kg > 0);
  REQUIRE(r.layers.size() == 1);
  CHECK(r.layers[0].porosity > 0.2);
  CHECK(r.layers[0].porosity < 1.0);
}
