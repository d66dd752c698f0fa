// The reduced-order DEM core: a small window of spheres that travels with the recoater's blade.
//
// What it simulates (docs/accuracy.md has the choices and what each costs):
//  - a strip `width` wide across the bed (x, periodic) and a few millimetres along the travel
//    (y) around the blade: the hopper's slot, the pile in front of the blade, the gap under its
//    edge and the fresh layer behind it;
//  - the machine as in the full engine's default scene (sim/scene/default_scene.toml): a blade
//    of thickness t whose lower edge is at z = 0, the hopper's front wall a slot width ahead of
//    the blade's front face from the slot height up, both oscillating along y at the commanded
//    vibration; the platform at z = -h; sand fed into the slot from above where it has room;
//  - what the layer is spread on: a monolayer of fixed grains on the platform (the rough floor
//    of sim/process/rough_floor.hpp), or the layer this core laid before, dropped by h;
//  - spheres only: the silica clumps' shape is stood in for by a rolling friction (calibrated);
//  - Hertz-Mindlin contacts and the constant-directional-torque rolling friction on the same
//    contact-law headers as the full engine (firmware_model/contact/), with the Young's modulus
//    softened by `stiffness_factor` and the step at `step_fraction` of the Rayleigh time.
// Grains left more than `active_behind_mm` behind the blade are frozen (fixed, still touched
// by the active grains), and further back they are measured and dropped: the window's cost does
// not grow with the pass length. A segment of constant commands is simulated over
// warmup + measure millimetres of travel, its steady state; the layer's porosity is measured in
// the slab -h < z < 0 as the full engine does (exact sphere-slab volumes).
//
// Written as firmware: every array is reserved at construction from `capacity`; run() does not
// allocate, throw or do I/O; the same inputs give the same bits (no threads, a counter-based
// random number generator).
#pragma once

#include "firmware_model/predictor.hpp"

#include <chrono>
#include <cstdint>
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
  double floor_grain_diameter_mm = 0.150;  // the rough floor's grains (ceramsite mean)
  double floor_coverage = 0.5;
  double gravity_m_s2 = 9.81;
};

// The reduction choices: the settings whose cost and error `recoat pareto` measures.
struct WindowSettings {
  double width_mm = 0.6;          // periodic width across the bed (4 mean diameters)
  double feed_height_mm = 0.6;    // sand column kept in the slot above its exit
  double active_behind_mm = 0.8;  // behind the blade's back face, grains still move
  double frozen_behind_mm = 0.4;  // then fixed, still touched, before they are measured
  double warmup_mm = 1.0;         // travel per segment before measuring
  double measure_mm = 2.0;        // travel per segment that is measured
  double bin_mm = 0.5;            // measuring bins along the travel (batch means for the sd)
  double stiffness_factor = 0.1;  // Young's modulus of the sand x this
  double step_fraction = 0.25;    // time step / Rayleigh time of the smallest grain
  double particle_scale = 1.0;    // grain diameters x this (changes the gap / diameter ratio!)
  double prefeed_s = 0.004;       // vibrating at rest before the pass, building the pile
  int capacity = 3000;            // spheres reserved (mobile + frozen + floor)
  std::uint64_t seed = 1;

  std::uint64_t hash() const;     // of every field, to tie a calibration to these settings
};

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
  std::uint64_t particle_steps = 0;  // mobile spheres x steps
  int peak_spheres = 0;
  double time_step_s = 0;
};

class WindowDem {
 public:
  // Reserves every array for settings.capacity spheres. The only place that allocates.
  WindowDem(const SandAndMachine& sand, const WindowSettings& settings);

  // Simulates the layer's segments and measures its porosity. Stops early, with
  // stopped_at_deadline set and what was measured so far, when the wall clock reaches `deadline`.
  // `silica_rolling_friction` is the calibrated shape stand-in. Keeps the deposit as the
  // substrate of a following `previous_layer` call. No allocation, no exception.
  WindowResult run(const LayerCommands& commands, double silica_rolling_friction,
                   std::chrono::steady_clock::time_point deadline) noexcept;

  // Forgets the previous layer's deposit.
  void reset_job() noexcept { have_previous_deposit_ = false; }

  // Estimated mobile-sphere steps the commands need (for the fidelity ladder's cost model).
  double estimated_particle_steps(const LayerCommands& commands) const noexcept;

  const WindowSettings& settings() const { return settings_; }
  const SandAndMachine& sand() const { return sand_; }

 private:
  struct Sphere;  // defined in window_dem.cpp
  void clear() noexcept;
  bool add_floor(const LayerCommands& c) noexcept;
  bool feed(double y_blade, double t_s, double silica_number_fraction) noexcept;
  void find_contacts() noexcept;
  void compute_forces(double y_blade, double vib_y, double vib_vy, double h_m, double dt) noexcept;
  void integrate(double dt) noexcept;
  void retire(double y_blade, double h_m, double y_measure_from, double y_measure_to) noexcept;
  bool step_segment(const LayerCommands& c, int segment, double silica_rolling_friction,
                    std::chrono::steady_clock::time_point deadline, WindowResult& r) noexcept;

  SandAndMachine sand_;
  WindowSettings settings_;
  // Structure of arrays, capacity each. Index order is insertion order (deterministic).
  std::vector<double> x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_;  // position, velocity, spin
  std::vector<double> fx_, fy_, fz_, tx_, ty_, tz_;
  std::vector<double> radius_, inv_mass_, inv_inertia_;
  std::vector<std::uint8_t> kind_;     // 0 ceramsite, 1 silica, 2 floor (fixed), 3 frozen
  int count_ = 0;
  // Contact history: up to kSlots tangential springs per sphere, for partners of higher index.
  static constexpr int kSlots = 14;
  std::vector<int> slot_partner_;      // capacity * kSlots, -1 = free
  std::vector<double> slot_xi_;        // capacity * kSlots * 3
  std::vector<std::uint8_t> slot_used_;
  std::vector<int> wall_slot_;         // per sphere: springs for blade, wall, platform (3 each)
  std::vector<double> wall_xi_;
  // Cell grid over the window (x periodic), rebuilt each step.
  std::vector<int> cell_head_, next_in_cell_;
  int cells_x_ = 0, cells_y_ = 0, cells_z_ = 0;
  double cell_m_ = 0, grid_y0_ = 0, grid_z0_ = 0;
  // Contacts found this step: pairs (i, j) with i < j.
  std::vector<int> pair_i_, pair_j_;
  int pairs_ = 0;
  // The previous layer's deposit, kept as the next layer's substrate.
  std::vector<double> deposit_x_, deposit_y_, deposit_z_, deposit_r_;
  int deposit_count_ = 0;
  bool have_previous_deposit_ = false;
  // Measuring bins along the travel: solid volume in the slab, per bin.
  std::vector<double> bin_volume_m3_;
  double measure_y0_ = 0;
  int bins_used_ = 0;
  std::uint64_t random_counter_ = 0;
  double time_s_ = 0;
  double dt_ = 0;
  double material_rolling_[2] = {0, 0};
  bool overflow_ = false;
};

}  // namespace recoat::firmware
