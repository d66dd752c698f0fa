// The reduced-order window DEM (firmware_model/window_dem.hpp): the firmware rules and the hard
// cases.
//  - Determinism: the same commands and seed give identical bits (no threads, counter-based
//    random numbers), on a fresh core and on one that ran other layers before.
//  - A capacity too small for the window is an error value, not a crash or an exception.
//  - Bad commands (NaN speed) are refused with a value.
//  - Hard cases (the engine issue's: the fastest pass, strong vibration, the thinnest and the
//    thickest layer) stay finite, with porosity in (0, 1]: a failing run would diverge
//    (engine_failed) or overfill the slab. (At 1000 mm/s the pile cannot follow the blade and
//    the layer may come out empty, porosity 1: that is the physics, not a failure.)
//  - The deadline: a run given no time stops at once and says so.
//  - The force loop looks only at the listed pairs within reach (select_near_pairs): every pair
//    it skips is apart, on a first layer and on a previous one, with spheres and with dimers.
#include "firmware_model/window_dem.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>

using namespace recoat::firmware;
using Clock = std::chrono::steady_clock;

namespace {

// A short window so that each run takes a fraction of a second.
WindowSettings quick_settings() {
  WindowSettings s;
  s.measure_mm = 1.0;  // the default prefeed and warm-up (the pile must reach the gap), 2 bins
  s.cold_warmup_mm = -1;  // a cold start warms up as a warm one does (0.5 mm), to keep runs short
  return s;
}

LayerCommands commands(double speed_mm_s, double freq_Hz = 100, double amp_mm = 0.05, double thickness_mm = 0.28) {
  LayerCommands c;
  c.thickness_mm = thickness_mm;
  c.segments[0] = {180.0, speed_mm_s, freq_Hz, amp_mm};
  return c;
}

WindowResult run(WindowDem& w, const LayerCommands& c) { return w.run(c, 0.15, Clock::time_point::max()); }

}  // namespace

TEST_CASE("The window DEM gives identical bits for the same inputs", "[window_dem]") {
  WindowDem a(SandAndMachine{}, quick_settings());
  WindowDem b(SandAndMachine{}, quick_settings());
  const LayerCommands c = commands(160);
  const WindowResult ra = run(a, c);
  // b runs another layer first: state left over must not leak into a fresh job's layer.
  run(b, commands(200));
  b.reset_job();
  const WindowResult rb = run(b, c);
  REQUIRE(ra.error == PredictError::none);
  REQUIRE(ra.bins > 0);
  REQUIRE(std::memcmp(&ra.porosity, &rb.porosity, sizeof(double)) == 0);
  REQUIRE(std::memcmp(&ra.porosity_se, &rb.porosity_se, sizeof(double)) == 0);
  REQUIRE(ra.steps == rb.steps);
  REQUIRE(ra.particle_steps == rb.particle_steps);
}

TEST_CASE("The window DEM reports a capacity overflow as an error value", "[window_dem]") {
  WindowSettings s = quick_settings();
  s.capacity = 120;  // the floor and the feed alone need more
  WindowDem w(SandAndMachine{}, s);
  const WindowResult r = run(w, commands(160));
  REQUIRE(r.error == PredictError::capacity_exceeded);
  REQUIRE(r.peak_spheres <= 120);
}

TEST_CASE("The window DEM refuses a NaN speed without running", "[window_dem]") {
  WindowDem w(SandAndMachine{}, quick_settings());
  LayerCommands c = commands(160);
  c.segments[0].speed_mm_s = std::nan("");
  const WindowResult r = run(w, c);
  REQUIRE(r.error == PredictError::invalid_commands);
  REQUIRE(r.steps == 0);
  std::array<char, 96> msg{};
  REQUIRE_FALSE(check_commands(c, msg));
  REQUIRE(std::string(msg.data()) == "segment 0: speed_mm_s = nan is not finite");
}

TEST_CASE("Window settings that cannot work are refused at construction", "[window_dem]") {
  WindowSettings s = quick_settings();
  s.width_mm = 0.3;  // under 2.2 largest diameters: a grain would touch two images of another
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("width_mm"));
  s = quick_settings();
  s.step_fraction = 0.8;
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("step_fraction"));
  s = quick_settings();
  s.feed_trials_per_mm2_us = 0;  // no feed: the slot would run dry
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("feed_trials_per_mm2_us"));
  s.feed_trials_per_mm2_us = 1e4;  // thousands of trials a step: unbounded work per step
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("more than 64 feed trials a step"));
  s = quick_settings();
  s.active_behind_ms = -1;
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("active_behind_ms"));
  s = quick_settings();
  s.silica_sphere_scale = 0.4;  // no clump is that flat: a typo, not a shape
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("silica_sphere_scale"));
  s = quick_settings();
  s.silica_dimer_length = 0.9;  // shorter than it is wide
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("silica_dimer_length"));
  s.silica_dimer_length = 1.9;  // over twice its width: the two spheres would not touch
  REQUIRE_THROWS_WITH(WindowDem(SandAndMachine{}, s), Catch::Contains("silica_dimer_length"));
}

TEST_CASE("A silica dimer's step is set by its effective mass at a contact", "[window_dem]") {
  // Rayleigh time ~ R sqrt(rho / G) (PHYSICS.md section 3). A dimer's sphere has radius k R, and
  // a contact on it meets at least the body's effective mass along the normal, m_eff / M =
  // (0.4 + q^2) / (0.4 + 2 q^2), q = h / r = (L - k) / k (rigid-body impulse: 1/m_eff = 1/M +
  // h^2 / I_perp, I_perp = M (0.4 r^2 + h^2)); as a density over that sphere, rho / k^3 x
  // m_eff / M. So its Rayleigh time is sqrt(m_eff / M / k) that of the equal-volume sphere, and
  // at L = 1.214, k = 0.92 (0.950) shorter than the ceramsite's (1.069): it sets the step.
  // Relative 1e-12: the same formula, rounding only.
  WindowSettings s = quick_settings();
  s.silica_sphere_scale = 1.0;
  const double dt1 = WindowDem(SandAndMachine{}, s).time_step_s();
  s.silica_sphere_scale = 0.92;
  s.silica_dimer_length = 1.214;
  const double q = (1.214 - 0.92) / 0.92, f = (0.4 + q * q) / (0.4 + 2 * q * q);
  CHECK(WindowDem(SandAndMachine{}, s).time_step_s() == Approx(dt1 * std::sqrt(f / 0.92)).epsilon(1e-12));
}

TEST_CASE("Silica dimers stay rigid, and a layer of them is the same bits twice", "[window_dem]") {
  WindowSettings s = quick_settings();
  s.silica_dimer_length = 1.214;
  WindowDem a(SandAndMachine{}, s), b(SandAndMachine{}, s);
  LayerCommands c = commands(160);
  c.silica_mass_fraction = 0.5;
  const WindowResult ra = run(a, c), rb = run(b, c);
  REQUIRE(ra.error == PredictError::none);
  REQUIRE(ra.bins > 0);
  REQUIRE(ra.porosity > 0.3);
  REQUIRE(ra.porosity < 1.0);
  // Dimers are left in the window (the active and frozen stretches at the run's end), and each
  // mobile one is as long as it was made: 1e-12, rounding of the normalised axis only.
  REQUIRE(a.dimers() > 0);
  REQUIRE(a.dimer_separation_error() < 1e-12);
  REQUIRE(std::memcmp(&ra.porosity, &rb.porosity, sizeof(double)) == 0);
  REQUIRE(ra.particle_steps == rb.particle_steps);
  // With no silica there is no dimer.
  c.silica_mass_fraction = 0;
  run(a, c);
  REQUIRE(a.dimers() == 0);
}

TEST_CASE("No listed pair the force loop skips as out of reach is touching", "[window_dem]") {
  WindowSettings s = quick_settings();
  s.silica_dimer_length = GENERATE(0.0, kSilicaClumpLength);
  WindowDem audited(SandAndMachine{}, s), plain(SandAndMachine{}, s);
  audited.set_near_pair_audit(true);
  LayerCommands c = commands(200);
  c.silica_mass_fraction = 0.5;
  const WindowResult first = run(audited, c);
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  const WindowResult second = run(audited, c);
  REQUIRE(first.error == PredictError::none);
  REQUIRE(second.error == PredictError::none);
  const auto& audit = audited.near_pair_audit();
  // Not vacuous: pairs are skipped, more than one a step (at the defaults, 160 mm/s, 43 % of
  // the listed pairs a step).
  REQUIRE(audit.skipped > first.steps + second.steps);
  // A touching pair skipped would be a force left out: none may be.
  REQUIRE(audit.touching == 0);
  // The audit only looks: the same bits as without it.
  LayerCommands c1 = commands(200);
  c1.silica_mass_fraction = 0.5;
  const WindowResult p1 = run(plain, c1);
  REQUIRE(std::memcmp(&p1.porosity, &first.porosity, sizeof(double)) == 0);
}

TEST_CASE("A silica stand-in keeps its clump's mass, so its Rayleigh time goes as k^-1/2", "[window_dem]") {
  // Rayleigh time ~ R sqrt(rho / G) (PHYSICS.md section 3). A stand-in of scale k has radius k R
  // and the clump's mass, so density rho / k^3: its Rayleigh time is k^-1/2 that of the
  // equal-volume sphere. Above k = 0.875, where k^-1/2 reaches the ceramsite's sqrt(3030 / 2650)
  // (denser, so longer than silica's at k = 1), the stand-in's is the shorter and sets the step
  // (so at the default 0.92 too); below it the ceramsite's does. Relative 1e-12: the same
  // formula, rounding only.
  WindowSettings s = quick_settings();
  s.silica_sphere_scale = 1.0;  // the equal-volume sphere
  const double dt1 = WindowDem(SandAndMachine{}, s).time_step_s();
  s.silica_sphere_scale = 1.2;
  CHECK(WindowDem(SandAndMachine{}, s).time_step_s() == Approx(dt1 / std::sqrt(1.2)).epsilon(1e-12));
  s.silica_sphere_scale = 0.8;
  const SandAndMachine sand;
  CHECK(WindowDem(SandAndMachine{}, s).time_step_s() ==
        Approx(dt1 * std::sqrt(sand.ceramsite_density_kg_m3 / sand.silica_density_kg_m3)).epsilon(1e-12));
}

TEST_CASE("The settings hash ties a calibration to the model, not to the sample", "[window_dem]") {
  // Since model version 3 the seed is left out: a calibration fitted on seeds 1..N holds for any.
  WindowSettings a, b;
  b.seed = 7;
  REQUIRE(a.hash() == b.hash());
  b = a;
  b.feed_trials_per_mm2_us = 0.5;
  REQUIRE(a.hash() != b.hash());
  b = a;
  b.active_behind_ms = 5;
  REQUIRE(a.hash() != b.hash());
  b = a;
  b.silica_sphere_scale = 1.0;
  REQUIRE(a.hash() != b.hash());
  b = a;
  b.silica_dimer_length = 1.214;
  REQUIRE(a.hash() != b.hash());
  b = a;
  b.old_layer_mobile_ahead_mm = 3.5;
  REQUIRE(a.hash() != b.hash());
}

TEST_CASE("The window measures the deposit its pass lays, however far back grains are dropped", "[window_dem]") {
  // Until model version 2 the bins began at the drop line when the warm-up ended. With the drop
  // line 0.3 + 3.0 + 0.4 mm behind the blade's front, the 1 + 1 mm of travel then measured only
  // bed the blade never covered and answered about 0.99. The bins now begin at the blade's back
  // face and the run goes on until the drop line has passed them, so a long active stretch
  // measures a laid layer: the same band as the default (0.5-0.95 holds every layer of the
  // hard cases below at the default 0.28 mm; 0.99 does not).
  WindowSettings s = quick_settings();
  s.active_behind_ms = 18.75;  // 3 mm at 160 mm/s
  WindowDem w(SandAndMachine{}, s);
  const WindowResult r = run(w, commands(160));
  REQUIRE(r.error == PredictError::none);
  REQUIRE(r.bins == 2);
  CHECK(r.porosity > 0.5);
  CHECK(r.porosity < 0.95);
  // No warm-up at all is a valid setting now: the measured stretch starts at the pass's start.
  s = quick_settings();
  s.warmup_mm = 0;
  WindowDem w0(SandAndMachine{}, s);
  const WindowResult r0 = run(w0, commands(160));
  REQUIRE(r0.error == PredictError::none);
  CHECK(r0.porosity < 0.95);
}

TEST_CASE("Dropping the pile in the last run-on leaves what was measured and costs less", "[window_dem]") {
  // drop_pile_after_mm (model version 5): once the blade's back face is 0.3 mm past the last bin,
  // the sand ahead of it can no longer touch a measured grain, so dropping it may change the
  // measured porosity only through the few grains at the stretch's end. Tolerance 0.5 pp: over
  // the design at 12 seeds the paired change was 0.02 +- 0.03 pp (largest 0.08) with 9 bins; it
  // is a quarter of one run's own scatter (2 pp), so a pile still reaching the bins would show.
  WindowSettings keep = quick_settings();
  keep.drop_pile_after_mm = -1;
  const WindowSettings drop = quick_settings();
  REQUIRE(keep.hash() != drop.hash());
  LayerCommands c = commands(160);
  WindowDem a(SandAndMachine{}, keep), b(SandAndMachine{}, drop);
  const WindowResult ra = run(a, c), rb = run(b, c);
  REQUIRE(ra.error == PredictError::none);
  REQUIRE(rb.error == PredictError::none);
  REQUIRE(ra.bins == rb.bins);
  CHECK(std::abs(ra.porosity - rb.porosity) < 0.005);
  CHECK(rb.steps == ra.steps);  // the run-on is as long; only fewer grains step in it
  CHECK(rb.particle_steps < 0.85 * ra.particle_steps);
  // Only the last segment's pile is dropped: the first of two, measured before the second
  // began, is the same bits with and without.
  c.segment_count = 2;
  c.segments[0].length_mm = 90;
  c.segments[1] = {90.0, 200.0, 100.0, 0.05};
  a.reset_job();  // each would start from the pile its layer above left, and those differ
  b.reset_job();
  const WindowResult ta = run(a, c), tb = run(b, c);
  REQUIRE(ta.segment_bins[0] == 2);
  REQUIRE(tb.segment_bins[0] == 2);
  CHECK(std::memcmp(&ta.segment_porosity[0], &tb.segment_porosity[0], sizeof(double)) == 0);
  CHECK(std::abs(ta.segment_porosity[1] - tb.segment_porosity[1]) < 0.005);
}

TEST_CASE("The window DEM stays stable in the hard cases", "[window_dem]") {
  // With either shape stand-in: silica as spheres (the default) or as rigid dimers.
  WindowSettings s = quick_settings();
  s.silica_dimer_length = GENERATE(0.0, 1.214);
  INFO("silica_dimer_length " << s.silica_dimer_length);
  WindowDem w(SandAndMachine{}, s);
  struct Case {
    const char* name;
    LayerCommands c;
  };
  const Case cases[] = {
      {"fastest pass, 1000 mm/s", commands(1000)},
      {"strong vibration, 0.5 mm at 200 Hz (80 g)", commands(160, 200, 0.5)},
      {"thinnest layer, 0.05 mm (a third of a grain)", commands(160, 100, 0.05, 0.05)},
      {"thick layer, 1 mm", commands(120, 100, 0.05, 1.0)},
      {"slowest pass, 10 mm/s, no vibration", commands(10, 0, 0)},
  };
  for (const Case& k : cases) {
    INFO(k.name);
    w.reset_job();
    const WindowResult r = run(w, k.c);
    REQUIRE(r.error == PredictError::none);
    REQUIRE(r.bins > 0);
    REQUIRE(r.porosity > 0.0);
    // Grains in the layer (an empty slab reads 1), except in a slab a third of a grain thick,
    // which the blade may leave empty: there, stable and within [0, 1] is what can be asked.
    if (k.c.thickness_mm > 0.1) REQUIRE(r.porosity < 1.0);
    else REQUIRE(r.porosity <= 1.0);
  }
}

TEST_CASE("The window DEM stops at its deadline and says so", "[window_dem]") {
  WindowDem w(SandAndMachine{}, quick_settings());
  const WindowResult r = w.run(commands(160), 0.15, Clock::now());
  REQUIRE(r.stopped_at_deadline);
  REQUIRE(r.bins == 0);
  REQUIRE(r.error == PredictError::none);
}

TEST_CASE("A layer on the previous layer uses that layer as its substrate", "[window_dem]") {
  WindowDem w(SandAndMachine{}, quick_settings());
  LayerCommands c = commands(160);
  const WindowResult first = run(w, c);
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  const WindowResult second = run(w, c);
  w.reset_job();
  const WindowResult again = run(w, c);  // no previous deposit now: the rough floor
  REQUIRE(first.error == PredictError::none);
  REQUIRE(second.error == PredictError::none);
  REQUIRE(second.bins > 0);
  // A different substrate gives a different layer (the same commands otherwise).
  REQUIRE(second.porosity != again.porosity);
}

TEST_CASE("The old layer's grains move under the next pass, and a first layer is the same bits", "[window_dem]") {
  // Model version 10 (old_layer_mobile_ahead_mm): on a previous layer the old layer's grains turn
  // mobile as the blade nears, as the full engine's move under its second pass; the window's
  // second layer then comes out more porous (its sand sinks into and pushes the old layer, where
  // it lay on top of a fixed one: 3.6-5.2 pp mapped on the reference job, docs/accuracy.md).
  // A twin with a fixed old layer (-1) lays the same first layer, bit for bit (the setting acts
  // on a previous layer only, so a calibration on first layers holds), then a denser second.
  // At the defaults the raw difference is 4.2 pp at 120 mm/s, silica 0.1 (8 seeds; 5.35 with the
  // whole old layer mobile, docs/accuracy.md, "Where a second layer's sand lies"); in these
  // short runs (a 0.5 mm cold warm-up, 3 mm measured) 2.5 pp over 3 seeds (0.871 against 0.846),
  // whose noise is about 1 pp (one run's sd 1.2-1.6 pp): the check is 2 pp.
  double moving = 0, fixed = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    WindowSettings s = quick_settings(), f = quick_settings();
    s.measure_mm = f.measure_mm = 3.0;
    s.seed = f.seed = seed;
    f.old_layer_mobile_ahead_mm = -1;
    WindowDem w(SandAndMachine{}, s), twin(SandAndMachine{}, f);
    LayerCommands c = commands(120);
    c.silica_mass_fraction = 0.1;
    const WindowResult first = w.run(c, 0.5, Clock::time_point::max());
    const WindowResult twin_first = twin.run(c, 0.5, Clock::time_point::max());
    REQUIRE(first.error == PredictError::none);
    REQUIRE(std::memcmp(&first.porosity, &twin_first.porosity, sizeof(double)) == 0);
    c.layer = 1;
    c.substrate = Substrate::previous_layer;
    // The plan counts the old layer's grains that turn mobile.
    REQUIRE(w.estimated_particle_steps(c) > twin.estimated_particle_steps(c));
    const WindowResult second = w.run(c, 0.5, Clock::time_point::max());
    const WindowResult twin_second = twin.run(c, 0.5, Clock::time_point::max());
    REQUIRE(second.error == PredictError::none);
    REQUIRE(twin_second.error == PredictError::none);
    moving += second.porosity / 3;
    fixed += twin_second.porosity / 3;
  }
  INFO("second layer, raw: old layer mobile " << moving << ", fixed " << fixed);
  CHECK(moving > fixed + 0.02);
}

TEST_CASE("A window that adopts another's deposit lays the next layer as that one would", "[window_dem]") {
  // The K-run rung's windows that sit a layer out take the first window's deposit
  // (RealtimePredictor): their next layer must then lie on exactly that layer.
  WindowSettings other_seed = quick_settings();
  other_seed.seed += 5;
  WindowDem first(SandAndMachine{}, quick_settings()), same(SandAndMachine{}, quick_settings()),
      adopter(SandAndMachine{}, quick_settings()), other(SandAndMachine{}, other_seed);
  LayerCommands c = commands(160);
  run(first, c);
  run(same, c);
  run(other, c);  // a different layer 0 ...
  adopter.adopt_deposit(first);  // ... and one that laid none; both take first's
  other.adopt_deposit(first);
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  const double expected = run(same, c).porosity;  // same seed, its own layer 0 = first's
  REQUIRE(run(adopter, c).porosity == expected);
  REQUIRE(run(first, c).porosity == expected);
  // With its own seed the window draws its own layer 1, on first's layer 0.
  REQUIRE(run(other, c).porosity != expected);
}

TEST_CASE("A layer starts from the pile the layer before left, and costs less than a cold start", "[window_dem]") {
  // The warm start (carry_pile, model version 9): the sand ahead of the blade's back face when
  // the last segment's pile was dropped is placed again, relative to the blade, at the next
  // layer's start, without the prefeed. The default cold warm-up (6 mm) is kept here, so a cold
  // layer must cost more than a warm one: if the pile were not carried (or the prefeed and the
  // long warm-up still ran) the step counts would be equal.
  WindowDem w(SandAndMachine{}, WindowSettings{});
  LayerCommands c = commands(200);
  REQUIRE_FALSE(w.will_carry_pile(c));
  const double cold_estimate = w.estimated_particle_steps(c);
  const WindowResult cold = run(w, c);
  REQUIRE(cold.error == PredictError::none);
  REQUIRE_FALSE(cold.warm_start);
  REQUIRE(w.will_carry_pile(c));
  CHECK(w.estimated_particle_steps(c) < 0.7 * cold_estimate);
  const WindowResult warm = run(w, c);
  REQUIRE(warm.error == PredictError::none);
  CHECK(warm.warm_start);
  // The slot, the pile and the gap: a few hundred grains at 0.6 mm wide (336 on average at
  // 200 mm/s, silica 0.3, 16 seeds). A grain or two thrown past the window's front happens on a
  // cold start too (2 here); a pile placed into the walls would throw dozens.
  CHECK(warm.carried_spheres > 150);
  INFO("lost ahead: cold " << cold.lost_ahead << ", warm " << warm.lost_ahead);
  CHECK(warm.lost_ahead <= 5);
  CHECK(warm.steps < 0.6 * cold.steps);  // 0.5 + 6 mm + run-on against 6 + 6 mm + run-on and the prefeed
  CHECK(warm.bins == cold.bins);
  // A laid layer, not a blown-up one (0.5-0.95 holds every default layer; a pile placed into
  // the blade or the floor would throw grains and empty the slab, or overfill it).
  CHECK(warm.porosity > 0.5);
  CHECK(warm.porosity < 0.95);
  // A thinner layer: the grains that would reach below its slab's top are left out, and the
  // rest lays a layer as well. A twin with the same history places the same pile into a layer as
  // thick as the one it was laid under: the thinner layer must place fewer of its spheres.
  WindowDem twin(SandAndMachine{}, WindowSettings{});
  run(twin, c);
  run(twin, c);
  LayerCommands thin = commands(200, 100, 0.05, 0.22);
  const WindowResult t = run(w, thin), same = run(twin, c);
  REQUIRE(t.error == PredictError::none);
  REQUIRE(same.warm_start);
  CHECK(t.warm_start);
  CHECK(t.carried_spheres > 0);
  CHECK(t.carried_spheres < same.carried_spheres);
  CHECK(t.porosity > 0.5);
  CHECK(t.porosity < 0.95);
  // Another sand mix does not start from the old mix's pile; a new job starts empty.
  LayerCommands other_mix = c;
  other_mix.silica_mass_fraction = 0.5;
  REQUIRE_FALSE(w.will_carry_pile(other_mix));
  REQUIRE(w.will_carry_pile(c));
  w.reset_job();
  REQUIRE_FALSE(w.will_carry_pile(c));
  CHECK_FALSE(run(w, c).warm_start);
}

TEST_CASE("A warm start is the same bits for the same layers, and a stopped layer leaves no pile", "[window_dem]") {
  WindowDem a(SandAndMachine{}, quick_settings()), b(SandAndMachine{}, quick_settings());
  const LayerCommands c = commands(160);
  run(a, c);
  run(b, commands(120));  // another layer before: its pile is replaced by the next full layer's
  b.reset_job();
  run(b, c);
  const WindowResult ra = run(a, c), rb = run(b, c);
  REQUIRE(ra.warm_start);
  REQUIRE(rb.warm_start);
  REQUIRE(ra.carried_spheres == rb.carried_spheres);
  REQUIRE(std::memcmp(&ra.porosity, &rb.porosity, sizeof(double)) == 0);
  REQUIRE(ra.particle_steps == rb.particle_steps);
  // A layer cut short by its deadline has no steady pile to pass on.
  const WindowResult stopped = a.run(c, 0.15, Clock::now());
  REQUIRE(stopped.stopped_at_deadline);
  CHECK_FALSE(a.will_carry_pile(c));
}

TEST_CASE("With cold_after_change a pile laid under other commands is not carried", "[window_dem]") {
  // cold_after_change 1: a layer whose speed, vibration or thickness differ from those its pile
  // was laid under starts cold (prefeed and cold warm-up); a like layer still starts warm. Off
  // (the default), both start warm.
  WindowSettings s = quick_settings();
  s.cold_after_change = 1;
  WindowDem strict(SandAndMachine{}, s), plain(SandAndMachine{}, quick_settings());
  run(strict, commands(120));
  run(plain, commands(120));
  for (const LayerCommands& changed : {commands(200), commands(120, 0, 0), commands(120, 100, 0.05, 0.22)}) {
    CHECK_FALSE(strict.will_carry_pile(changed));
    CHECK(plain.will_carry_pile(changed));
  }
  CHECK(strict.will_carry_pile(commands(120)));
  const WindowResult a = run(strict, commands(200)), b = run(plain, commands(200));
  CHECK_FALSE(a.warm_start);
  CHECK(b.warm_start);
  // Both piles are now 200 mm/s piles: a like layer starts warm in both.
  CHECK(run(strict, commands(200)).warm_start);
  CHECK(run(plain, commands(200)).warm_start);
}
