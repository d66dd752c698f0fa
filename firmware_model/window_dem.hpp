// The reduced-order DEM core: a small window of spheres that travels with the recoater's blade.
//
// What it simulates (docs/accuracy.md has the choices and what each costs):
//  - a strip `width` wide across the bed (x, periodic) and a few millimetres along the travel
//    (y) around the blade: the hopper's slot, the pile in front of the blade, the gap under its
//    edge and the fresh layer behind it;
//  - the machine as in the full engine's default scene (sim/scene/default_scene.toml): a blade
//    of thickness t whose lower edge is at z = 0, the hopper's front wall a slot width ahead of
//    the blade's front face from the slot height up, both oscillating along y at the commanded
//    vibration; sand fed into the slot from above where it has room, at a fixed rate of
//    insertion trials in time (`feed_trials_per_mm2_us`);
//  - what the layer is spread on: a monolayer of fixed grains whose tops are at z = -h, on the
//    platform one grain diameter lower (the rough floor of sim/process/rough_floor.hpp, placed
//    as the full engine places it), or the layer this core laid before, dropped by h, whose
//    grains turn mobile as the blade nears (model version 10: the pass pushes them along);
//  - spheres only: the silica clumps' shape is stood in for by a rolling friction (calibrated);
//  - Hertz-Mindlin contacts and the constant-directional-torque rolling friction on the same
//    contact-law headers as the full engine (firmware_model/contact/), with the Young's modulus
//    softened by `stiffness_factor` and the step at `step_fraction` of the Rayleigh time.
// Grains that left the blade's back face more than `active_behind_ms` of travel ago are frozen
// (fixed, still touched by the active grains), and `frozen_behind_mm` further back they are
// measured and dropped: the window's cost does not grow with the pass length. A segment of constant commands is simulated over
// warmup + measure millimetres of travel, its steady state; the layer's porosity is measured in
// the slab -h < z < 0 as the full engine does (exact sphere-slab volumes).
//
// Written as firmware: every array is reserved at construction from `capacity`; run() does not
// allocate, throw or do I/O; the same inputs give the same bits (no threads, a counter-based
// random number generator).
#pragma once

#include "firmware_model/contact/hertz_mindlin.hpp"
#include "firmware_model/predictor.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace recoat::firmware {

// The sand and machine the core stands for. Defaults: the full engine's default scene
// (sim/scene/default_scene.toml), where each value's source is cited.
struct SandAndMachine {
  double silica_density_kg_m3 = 2650;
  double ceramsite_density_kg_m3 = 3030;
  double youngs_modulus_Pa = 2.5e7;    // the full engine's (already softened) sand modulus
  double poisson_ratio = 0.25;
  double steel_youngs_modulus_Pa = 2.0e11;
  double steel_poisson_ratio = 0.3;
  double restitution = 0.5;
  double sliding_friction = 0.5;       // grain-grain
  double steel_sliding_friction = 0.4; // grain-steel
  double ceramsite_rolling_friction = 0.05;
  // Both sands: truncated normal diameters (70-140 mesh).
  double mean_diameter_mm = 0.1505;
  double sd_diameter_mm = 0.025;
  double min_diameter_mm = 0.106;
  double max_diameter_mm = 0.212;
  // Machine.
  double blade_thickness_mm = 0.3;
  double slot_width_mm = 1.0;
  double slot_height_mm = 0.4;
  // The rough floor's grains: the ceramsite's number-mean diameter of the truncated normal, as
  // the engine lays them (sim/process/recoating_run.cpp; 0.150 until model version 2).
  double floor_grain_diameter_mm = 0.1517384;
  double floor_coverage = 0.5;
  double gravity_m_s2 = 9.81;
};

// The reduction choices: the settings whose cost and error `recoat pareto` measures.
struct WindowSettings {
  double width_mm = 0.6;          // periodic width across the bed (4 mean diameters)
  double feed_height_mm = 0.6;    // sand column kept in the slot above its exit
  // Insertion trials per mm^2 of the feed's top band per microsecond: how fast the column is
  // refilled (random sequential adsorption, so it never packs; docs/accuracy.md, "The feed").
  // 0.35 is about the rate of the 8 trials per list rebuild of model versions 1 and 2.
  double feed_trials_per_mm2_us = 0.35;
  // Behind the blade's back face grains still move for this long (the stretch is speed x this):
  // a grain lifted to the blade's edge takes about 4.5 ms to fall the 0.1 mm to the bed. With
  // 10 ms the window's speed response (120 -> 200 mm/s) is 6.4 +- 0.4 pp against the full
  // engine's 6.7 +- 0.8, where the 0.8 mm of model version 2 (4 ms at 200 mm/s) gave 3.7 +- 0.4
  // (docs/accuracy.md, "Model version 3"). The cost per segment is the same at every speed.
  double active_behind_ms = 10.0;
  double frozen_behind_mm = 0.4;  // then fixed, still touched, before they are measured
  // Travel per segment before the measured deposit is laid. 0.5 mm is not the pass's steady
  // state: the pile settles over 6-10 mm, and a 3 / 6 mm warm-up takes 0.32 / 0.46 pp off the
  // held-out error, for 1.43 / 1.9 x the instructions of a layer, more than the 1 s allows
  // (docs/accuracy.md, "The warm-up is not a steady state"). Model version 9 reaches the steady
  // pile another way (carry_pile, cold_warmup_mm, below); this is now the warm-up of a layer
  // that starts from a carried pile, and of every segment after a layer's first.
  double warmup_mm = 0.5;
  // Travel per segment that is measured. One run's scatter is counting noise (its variance
  // goes as 1 / the stretch: raw sd 2.34 / 1.92 / 1.69 pp at 2 / 3 / 4 mm with E x 0.03, over
  // the design at 24 seeds a point), so a longer stretch buys accuracy with time. 4.5 mm since
  // model version 5 (3 mm from 2026-12-18, 2 before): dropping the pile in the run-on
  // (drop_pile_after_mm) made a layer 31 % cheaper, and 4.5 mm with it costs what 3 mm did
  // without (run time 0.99 of version 4's over the design, 8 seeds; 4 mm 0.90, 5 mm 1.11;
  // docs/accuracy.md, "Model version 5").
  // 6 mm since model version 7, when the softer sand (below) paid for it: one run 1.65 / 2.34 pp
  // rms from the engine on the grid / held out against 1.80 / 2.55 with 4.5 mm, both at E x 0.01
  // and skin 0.25 (24 window seeds a point; docs/accuracy.md, "Model version 7").
  double measure_mm = 6.0;
  double bin_mm = 0.5;            // measuring bins along the travel (batch means for the sd)
  // Young's modulus of the sand x this. 0.03 (was 0.1 until 2026-12-18): 45 % fewer steps
  // (the step goes as E^-1/2), the mean overlap 0.4 % of the smaller diameter (0.2 % at 0.1),
  // under the 1 % below which a packing's bulk behaviour does not depend on the stiffness
  // (Lommen, Schott & Lodewijks, Particuology 12 (2014) 107), and the same error over the
  // design (one run: 2.41 against 2.28 pp rms on the grid, 3.33 against 3.37 held out).
  // 0.01 since model version 7: the step 1.73 times longer, the mean overlap about 0.8 % of the
  // smaller diameter by Hertz's scaling (overlap ~ E^-2/3 at a given load), still under the 1 %;
  // over the design, one run 1.80 / 2.55 pp rms on the grid / held out against 1.79 / 2.68 at
  // 0.03, the seed means 1.30 / 2.23 against 1.30 / 2.42 (24 window seeds a point, 4.5 mm
  // measured; docs/accuracy.md, "Model version 7").
  double stiffness_factor = 0.01;
  // Time step / Rayleigh time of the smallest grain. 0.4 since model version 8 (0.3 before; 0.25
  // until model version 2): the largest fraction accepted for DEM (O'Sullivan, Particulate
  // Discrete Element Modelling, 2011, §3.6; the full engine's max_time_step_fraction), with the
  // same error over the design (one run 1.59 / 2.28 pp rms from the engine on the grid / the 12
  // held-out first layers, against 1.64 / 2.28 at 0.3; seed means 1.19 / 1.95 against 1.16 /
  // 1.99; 24 window seeds a point) for 0.78 / 0.86 of the instructions of a layer at 120 / 200
  // mm/s (docs/accuracy.md, "Model version 8").
  double step_fraction = 0.4;
  double particle_scale = 1.0;    // grain diameters x this (changes the gap / diameter ratio!)
  // The shape stand-in's size: a silica sphere's diameter / the equal-volume diameter of the
  // clump it stands for. It keeps the clump's mass, and its volume counted in the porosity is
  // the clump's (so the layer holds the same sand); only the room it takes changes. 0.92 (model
  // version 4): the height of the engine's clumps lying on their broad face, their extent along
  // the shortest principal axis averaged over the default scene's six templates (0.875-0.986;
  // tests/sim/factory/test_clump_templates.cpp checks it). Under a blade gap of 1.5-2.3 grain
  // diameters that height, more than the volume, should decide what passes (our reading; the
  // evidence: the engine's layer gets denser with more silica at 160-200 mm/s, the
  // equal-volume sphere's did not; docs/accuracy.md, "Model version 4").
  double silica_sphere_scale = 0.92;
  // The shape stand-in's length, / the clump's equal-volume diameter: above 0, a silica grain is
  // a rigid dimer (two equal overlapping spheres, tumbling as one body) of that length and of
  // width silica_sphere_scale, with the clump's mass and counted volume, in place of the sphere.
  // A sphere of one size cannot be both as high and as long as a clump, and the engine's
  // thickness response (a gap of 1.5 diameters jams elongated grains more than one of 2.3) is
  // what the sphere does not carry (docs/accuracy.md, "Model version 5"). The clumps' length is
  // kSilicaClumpLength (below). Measured, it is not the default: at the clumps' length the layer's
  // thickness response is flatter, its silica response the wrong way round, and its error over
  // the design larger than the sphere's, for 1.2-1.33 x the instructions (docs/accuracy.md, "A dimer for
  // the clump"). 0: a sphere. Must lie above silica_sphere_scale and at most twice it (the two
  // spheres overlap or touch).
  double silica_dimer_length = 0.0;
  double prefeed_s = 0.004;       // vibrating at rest before the pass, building the pile
  // The run-on after the layer's last measured bin: the drop line must still cross the active and
  // frozen stretches (31-41 % of the travel at 120-200 mm/s), but once the blade's back face is
  // this far past the last bin, the pile, the feed column and the gap ahead of it can no longer
  // touch a measured grain (two mean diameters of laid sand lie in between), so they are dropped
  // and the feed stops: the run-on simulates only the sand settling behind the blade. Raw
  // porosity +0.02 pp (sd 0.03) against keeping them, over the design at 12 seeds, paired; 31 %
  // less time (model version 5). Negative: kept to the end (version 4). Only the last
  // segment's: an earlier one's pile feeds the next segment.
  double drop_pile_after_mm = 0.3;
  // The warm start (model version 9). A layer's porosity over a 1.8 m pass is its commands'
  // steady state, and the pile ahead of the blade takes 6-10 mm of travel to settle into it from
  // an empty start (docs/accuracy.md, "The warm-up is not a steady state"): 0.5 mm of warm-up
  // measures a transient, 2-3 pp too dense at 200 mm/s. So with carry_pile (1) the mobile sand
  // ahead of the blade's back face (the feed column, the slot, the pile and the gap), as it was
  // when the last segment's pile was dropped, is kept, and the next layer starts from it at the
  // same place relative to the blade, without the prefeed: its 0.5 mm warm-up then adapts a
  // steady pile to new commands. (A warm layer still costs 1.24 / 1.29 x version 8's layer at
  // 120 / 200 mm/s, callgrind: its pile is full from the first step, where version 8's grew.) This is a numerical start, not the printer's
  // own state between passes (whose pile is pushed off the bed's end). It is carried only to a
  // layer of the same sand mix (the carried grains are the old mix) and only when the layer
  // before was measured in full; grains that would reach below the new layer's slab top (a
  // thinner layer, or a grain lying in a hollow of the old substrate) are left out. 0: every
  // layer starts empty (version 8).
  double carry_pile = 1.0;
  // The first segment's warm-up when no pile is carried (a job's first layer, a new mix): the
  // travel for the pile to settle from an empty start, so that a cold answer is the same steady
  // state as a warm one (6 mm: the pile's raw porosity is within its 16-seed noise of its 10 mm
  // value there at three corners of the design; docs/accuracy.md, "The warm-up is not a steady
  // state"). Costs 1.49 / 1.61 x a warm layer's instructions at 120 / 200 mm/s (callgrind,
  // `recoat predict`), on that layer only. Negative: the segment's warmup_mm (version 8).
  double cold_warmup_mm = 6.0;
  // A pile laid under other commands (speed, vibration or thickness) keeps a memory of them that
  // no warm-up clears: raw, 12 seeds a pair, a 0.22 mm layer after a 0.34 mm one is 2.2-2.7 pp
  // denser than after its like, after 0.5, 2 or 6 mm of warm-up alike, and vibration 0 -> 0.1 mm
  // gives -0.9 / -2.1 pp after 0.5 / 6 mm; the bench's small steps (0.02-0.04 mm, 20 mm/s) give
  // -0.4 ... +0.9 (docs/accuracy.md, "Model version 9"). With 1, such a layer starts cold instead
  // (cold_warmup_mm): the steady state of its own commands, at a cold layer's cost. 0 (the
  // default): it starts warm, since the bench's job changes its commands every layer.
  double cold_after_change = 0.0;
  // On a previous layer, its grains (centres above the old slab's bottom) turn mobile when the
  // blade's front face comes this close (mm), so that the pass can push and lift them as the
  // full engine's does: there a second pass moves the first layer's grains in the measured
  // stretch 0.31 mm forward on average, and more than half of them over a grain diameter. Fixed
  // (model version 9), the window's second layer on the reference job was 3.6-5.2 pp too dense
  // (mapped, 8 seeds, six points); with this, 0.3-2.2 (docs/accuracy.md, "Model version 10: the
  // old layer moves"). 1.5 mm: the slot's width and half a millimetre, the pile's toe under the
  // hopper's front wall; 3.5 mm (the whole window ahead) gives 1.20 against 1.54 pp rms over those
  // points, within their noise, for 1.7-2.0 x a warm layer's instructions where 1.5 mm costs
  // 1.1-1.2 x (callgrind, 120 / 200 mm/s). Farther ahead the old layer is fixed, as it lies
  // undisturbed; the grains under it (the floor) stay fixed. Negative: the old layer stays fixed,
  // as it does with silica dimers (silica_dimer_length > 0: the old layer is kept as spheres, and
  // a dimer's two overlapping spheres woken apart would fly apart).
  double old_layer_mobile_ahead_mm = 1.5;
  int capacity = 3000;            // spheres reserved (mobile + frozen + floor)
  std::uint64_t seed = 1;

  std::uint64_t hash() const;     // of every field but the seed, to tie a calibration to these settings
};

// The default scene's silica clumps' length / their equal-volume diameter: their extent along the
// longest principal axis, averaged over its six templates (tests/sim/factory/test_clump_templates.cpp
// checks it): the dimer stand-in's length when one is asked for (recoat pareto's row).
inline constexpr double kSilicaClumpLength = 1.214;

// The real-valued settings by name, in one list: the hash, the calibration file and the command
// line's --window all walk it, so that a field is added in one place. (capacity and seed, an int
// and an unsigned, are named beside it by each.) A field added after calibrations were shipped
// names the value that means "as before it existed" (`absent`): at that value it is left out of
// the hash, and a calibration file without it reads as that value, so older calibrations still
// hold for the defaults. NaN: a field every file has.
struct WindowSettingField {
  const char* name;
  double WindowSettings::*member;
  double absent = std::numeric_limits<double>::quiet_NaN();
  bool added_later() const { return !std::isnan(absent); }
};
inline constexpr std::array<WindowSettingField, 19> kWindowSettingFields = {{
    {"width_mm", &WindowSettings::width_mm},
    {"feed_height_mm", &WindowSettings::feed_height_mm},
    {"feed_trials_per_mm2_us", &WindowSettings::feed_trials_per_mm2_us},
    {"active_behind_ms", &WindowSettings::active_behind_ms},
    {"frozen_behind_mm", &WindowSettings::frozen_behind_mm},
    {"warmup_mm", &WindowSettings::warmup_mm},
    {"measure_mm", &WindowSettings::measure_mm},
    {"bin_mm", &WindowSettings::bin_mm},
    {"stiffness_factor", &WindowSettings::stiffness_factor},
    {"step_fraction", &WindowSettings::step_fraction},
    {"particle_scale", &WindowSettings::particle_scale},
    {"prefeed_s", &WindowSettings::prefeed_s},
    {"silica_sphere_scale", &WindowSettings::silica_sphere_scale},
    {"drop_pile_after_mm", &WindowSettings::drop_pile_after_mm},
    {"silica_dimer_length", &WindowSettings::silica_dimer_length, 0.0},  // 2026-12-21; 0: spheres
    {"carry_pile", &WindowSettings::carry_pile, 0.0},                   // model version 9; 0: empty starts
    {"cold_warmup_mm", &WindowSettings::cold_warmup_mm, -1.0},          // model version 9; < 0: warmup_mm
    {"cold_after_change", &WindowSettings::cold_after_change, 0.0},     // model version 9; 0: warm after a change
    {"old_layer_mobile_ahead_mm", &WindowSettings::old_layer_mobile_ahead_mm, -1.0},  // model version 10; < 0: fixed
}};

// What one run of the window measured.
struct WindowResult {
  PredictError error = PredictError::none;
  bool stopped_at_deadline = false;
  double porosity = 0;            // raw window porosity (not mapped by the calibration)
  double porosity_se = 0;         // standard error from the bins (batch means)
  int bins = 0;                   // bins measured in all segments
  std::array<double, kMaxSegments> segment_porosity{};
  std::array<int, kMaxSegments> segment_bins{};
  std::uint64_t steps = 0;
  std::uint64_t particle_steps = 0;  // spheres in the window (mobile, frozen, substrate) x steps
  int peak_spheres = 0;
  int lost_ahead = 0;             // grains pushed out of the window's front (should be 0)
  double time_step_s = 0;
  bool warm_start = false;        // began from the pile the previous layer left (carry_pile)
  int carried_spheres = 0;        // spheres of that pile placed (0 on a cold start)
  bool short_cold_start = false;  // a cold start warmed up over warmup_mm, not cold_warmup_mm (asked)
};

class WindowDem {
 public:
  // Reserves every array for settings.capacity spheres. The only place that allocates.
  WindowDem(const SandAndMachine& sand, const WindowSettings& settings);

  // Simulates the layer's segments and measures its porosity. Stops early, with
  // stopped_at_deadline set and what was measured so far, when the wall clock reaches `deadline`.
  // `silica_rolling_friction` is the calibrated shape stand-in. Keeps the deposit as the
  // substrate of a following `previous_layer` call, and its pile for the next layer's warm start
  // (carry_pile). With `short_cold_start` a cold layer warms up over warmup_mm only, not
  // cold_warmup_mm (the fidelity ladder's cheaper rung: the pile short of its steady state; a
  // warm layer is not changed). No allocation, no exception.
  WindowResult run(const LayerCommands& commands, double silica_rolling_friction,
                   std::chrono::steady_clock::time_point deadline, bool short_cold_start = false) noexcept;

  // Forgets the previous layer's deposit and pile.
  void reset_job() noexcept { have_previous_deposit_ = false; have_pile_ = false; }
  // Whether run(commands) would start from a carried pile (carry_pile on, a pile kept by the
  // layer before, the same sand mix; with cold_after_change, the same commands too).
  bool will_carry_pile(const LayerCommands& commands) const noexcept;
  // Takes another core's last deposit and pile as its own (same capacity; no allocation): a
  // window that sat out a layer goes on from the layer another one laid.
  void adopt_deposit(const WindowDem& other) noexcept;

  // Estimated mobile-sphere steps the commands need (for the fidelity ladder's cost model).
  double estimated_particle_steps(const LayerCommands& commands, bool short_cold_start = false) const noexcept;

  const WindowSettings& settings() const { return settings_; }
  const SandAndMachine& sand() const { return sand_; }
  double time_step_s() const { return dt_; }
  // The largest relative departure of a mobile dimer's two centres from their set distance (0
  // without dimers): a rigid body must stay rigid (window_dem_test).
  double dimer_separation_error() const noexcept;
  int dimers() const noexcept;  // mobile and frozen dimers in the window now

  // With the audit on, each step also looks at every listed pair the force loop skipped as out
  // of reach (select_near_pairs) and counts those that touch: they must be none (window_dem_test).
  struct NearPairAudit {
    std::uint64_t skipped = 0;  // listed pairs not looked at, summed over the steps
    std::uint64_t touching = 0;  // of those, pairs in contact: a missed force
  };
  void set_near_pair_audit(bool on) noexcept { audit_near_pairs_ = on; }
  const NearPairAudit& near_pair_audit() const noexcept { return near_audit_; }

 private:
  static constexpr int kSlots = 16;              // tangential springs per sphere (partners above it)
  static constexpr int kWalls = 3;               // blade, hopper front wall, platform
  static constexpr double kPourSpeed_m_s = 0.3;  // fed grains enter falling at this speed
  static constexpr std::uint64_t kRebuildSteps = 32;
  struct Recoater {
    double y_front;  // the blade's front face, m (vibration included)
    double vy;       // its velocity, m/s
  };
  double uniform() noexcept;
  double draw_diameter_m() noexcept;
  int add_sphere(double x, double y, double z, double r, std::uint8_t material, std::uint8_t state) noexcept;
  // A mobile silica dimer of equal-volume diameter d about (x, y, z), its axis along u: two
  // spheres, the lead at centre + h u at index i and the tail at centre - h u at i + 1.
  // Returns the lead's index, or -1 (capacity).
  int add_dimer(double x, double y, double z, double d, const double u[3]) noexcept;
  void integrate_dimer(int a, double dt) noexcept;
  void make_floor_tile(double tile_length_m) noexcept;
  void place_substrate(double y_to) noexcept;
  // The old layer's dormant grains short of y_to turn mobile (old_layer_mobile_ahead_mm).
  void wake_old_layer(double y_to) noexcept;
  void give_mass(int i) noexcept;  // a mobile sphere's mass and inverses from its radius and material
  void sort_tile() noexcept;
  int cell_index(double x, double y, double z) const noexcept;
  void build_grid(double y_blade) noexcept;
  void link_into_cell(int i, int c) noexcept;
  bool overlaps_any(double x, double y, double z, double r) const noexcept;
  void feed(double y_front, double vy_recoater) noexcept;
  void find_pairs() noexcept;
  // A pair closes by at most the sum of its two spheres' moves since the list was built, so the
  // list holds every contact while the two largest moves add up to less than the skin (exact,
  // and less often than the common "largest move > skin / 2" rule when one grain flies alone).
  bool list_may_miss_contact() const noexcept {
    return std::sqrt(max_move2_) + std::sqrt(second_move2_) >= skin_m_;
  }
  double* pair_spring(int i, int j) noexcept;
  void wall_offset(int i, int w, const Recoater& recoater, double& dy, double& dz) const noexcept;
  void mark_near_walls(const Recoater& recoater) noexcept;
  void compute_forces(const Recoater& recoater, double dt) noexcept;
  void integrate(double dt) noexcept;
  // Grains behind the freeze line stop moving; behind the drop line they are measured and
  // dropped. Both lines move with the blade's cruise position (not its vibration).
  double freeze_line_y() const noexcept;
  // The active stretch behind the blade at a speed, m: the speed x active_behind_ms.
  double active_stretch_m(double speed_mm_s) const noexcept { return speed_mm_s * 1e-3 * settings_.active_behind_ms * 1e-3; }
  double drop_line_y() const noexcept;
  void retire(bool measuring) noexcept;

  SandAndMachine sand_;
  WindowSettings settings_;
  contact::PairLaw<double> grain_law_{}, steel_law_{};
  double dt_ = 0;
  double d_max_m_ = 0;  // largest scaled grain diameter
  // Spheres, structure of arrays, `capacity` each; index order is insertion order.
  std::vector<double> x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_;
  std::vector<double> fx_, fy_, fz_, tx_, ty_, tz_;
  std::vector<double> radius_, mass_, inv_mass_, inv_inertia_;  // mass and its inverses 0 when fixed
  std::vector<std::uint8_t> material_, state_;
  // Which body a sphere belongs to: a single sphere, or the lead (i) or the tail (i + 1) of a
  // dimer. A dimer's two spheres are always adjacent (added together, retired together, and the
  // compaction keeps the order). Their mass_ is the body's (the contact laws' effective mass,
  // as in the full engine, sim/effects/pair_contact.cpp), the lead's inv_inertia_ is
  // 1 / I about an axis across the dimer, the tail's 1 / I about its own axis.
  std::vector<std::uint8_t> body_;
  bool dimers_ = false;
  double dimer_half_sep_per_radius_ = 0;  // h / r (the width / d_eq is silica_sphere_scale)
  double grain_extent_max_m_ = 0;  // the longest grain's length (the feed's margins)
  int count_ = 0;
  // Contact history: per sphere, kSlots springs of pairs with a partner of higher index.
  std::vector<int> slot_partner_;
  std::vector<std::uint64_t> slot_stamp_;  // step_ of the slot's last contact
  std::vector<double> slot_xi_;
  std::vector<std::uint8_t> wall_used_;
  // Per sphere, a bit per wall it may touch before the next list build (mark_near_walls); the
  // margin: the skin (a sphere's own move) plus the farthest a wall can move in kRebuildSteps
  // steps at this layer's fastest commands (set per run).
  std::vector<std::uint8_t> near_walls_;
  double wall_margin_m_ = 0;
  std::vector<double> wall_xi_;
  std::vector<int> remap_;
  // Cell grid moving with the blade (x periodic): each cell's spheres, and its mobile ones.
  std::vector<int> cell_head_, next_in_cell_, cell_of_;
  std::vector<int> mobile_head_, next_mobile_;
  int cells_x_ = 0, cells_y_ = 0, cells_z_ = 0;
  double cell_m_ = 0, cell_x_m_ = 0, width_m_ = 0, grid_y0_ = 0;
  double active_m_ = 0;  // this segment's active stretch: its speed x active_behind_ms
  double behind_m_ = 0, ahead_m_ = 0, bottom_m_ = 0;
  // Pairs within the Verlet distance at the last list build, i < j, and their gaps then
  // (centre distance less the radii; negative when touching).
  std::vector<int> pair_i_, pair_j_;
  std::vector<double> pair_gap_m_;
  int pairs_ = 0;
  // The listed pairs that can touch now, in list order (select_near_pairs): each sphere is given
  // a reach, its move since the build plus a margin, and a pair whose gap at the build exceeds
  // its two spheres' reaches is still apart, as long as neither has moved beyond its reach
  // (integrate watches; then the pairs are selected again). Most listed pairs are apart (95 %
  // at 160 mm/s) and most spheres move slowly, so the force loop need not look at most pairs.
  std::vector<int> near_i_, near_j_;
  std::vector<double> reach_m_, reach2_m2_;  // per sphere, and its square
  int near_pairs_ = 0;
  bool near_stale_ = true;
  void select_near_pairs() noexcept;
  bool audit_near_pairs_ = false;
  NearPairAudit near_audit_;
  void audit_near_pairs() noexcept;
  // Verlet list state.
  std::vector<double> built_x_, built_y_, built_z_;
  double feed_trials_per_step_ = 0, feed_trials_owed_ = 0;
  double skin_m_ = 0, max_move2_ = 0, second_move2_ = 0;  // the two largest moves since the build, squared
  std::uint64_t built_at_ = 0;
  bool list_valid_ = false;
  // The substrate tile, repeated along y: z relative to the plane z = -h of this layer.
  std::vector<double> tile_x_, tile_y_, tile_z_, tile_r_;
  std::vector<std::uint8_t> tile_material_;
  int tile_count_ = 0, tile_next_ = 0;
  double tile_length_m_ = 0, next_tile_y_ = 0, platform_z_ = 0;
  // This run's old layer turns mobile as the blade nears (wakes_old_layer): its grains centred in
  // its slab (in_old_slab, z relative to the slab's top) are placed dormant.
  bool old_layer_wakes_ = false;
  bool wakes_old_layer(const LayerCommands& c) const noexcept;
  bool in_old_slab(double z_m) const noexcept { return z_m > -previous_thickness_m_; }
  // The last measured stretch of this layer, kept as the next layer's substrate.
  std::vector<double> deposit_x_, deposit_y_, deposit_z_, deposit_r_;
  std::vector<std::uint8_t> deposit_material_;
  int deposit_count_ = 0;
  double deposit_length_m_ = 0, previous_thickness_m_ = 0;
  bool have_previous_deposit_ = false, record_deposit_ = false;
  // The pile carried to the next layer (carry_pile): the mobile spheres ahead of the blade's back
  // face when the last segment's pile was dropped, y relative to the blade's front face and vy
  // to its velocity then. Up to capacity / 2 spheres; a larger pile is not carried.
  std::vector<double> pile_x_, pile_y_, pile_z_, pile_vx_, pile_vy_, pile_vz_, pile_wx_, pile_wy_, pile_wz_;
  std::vector<double> pile_radius_, pile_mass_, pile_inv_mass_, pile_inv_inertia_;
  std::vector<std::uint8_t> pile_material_, pile_body_;
  int pile_count_ = 0;
  double pile_silica_mass_fraction_ = 0;
  CommandSegment pile_segment_{};  // the commands it was laid under (the last segment's)
  double pile_thickness_mm_ = 0;
  bool pile_laid_under_other_commands(const LayerCommands& c) const noexcept;
  bool have_pile_ = false;
  bool keep_pile(double y_from, double y_blade, double vy_blade) noexcept;
  int place_pile(double vy_blade) noexcept;
  // Measuring.
  std::vector<double> bin_volume_m3_;
  double measure_y0_ = 0, thickness_m_ = 0;
  // Mobile grains ahead of this line are dropped unmeasured and the feed is off (the run-on of
  // the layer's last segment, drop_pile_after_mm); +infinity until then.
  double pile_drop_y_ = std::numeric_limits<double>::infinity();
  int bin_base_ = 0, bins_in_segment_ = 0;
  // Run state.
  std::uint64_t random_key_ = 0, random_counter_ = 0;
  std::uint64_t step_ = 0;  // steps of this run (slot stamps)
  double time_s_ = 0, cruise_y_ = 0, silica_number_fraction_ = 0;
  double rolling_[2] = {0, 0};
  double volume_factor_[2] = {1, 1};  // counted volume / sphere's: silica 1 / silica_sphere_scale^3 (constructor)
  int lost_ahead_ = 0;
  bool overflow_ = false, diverged_ = false;
};

}  // namespace recoat::firmware
