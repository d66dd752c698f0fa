// The DEM step loop: velocity-Verlet integration of bodies (translation, and angular momentum
// in the world frame with a unit-quaternion orientation), Verlet-list maintenance, removal of
// bodies that leave the domain, and the effects the scene enabled.
//
// One step (Allen & Tildesley, "Computer Simulation of Liquids", velocity Verlet):
//   v += F/m dt/2,  L += tau dt/2;  x += v dt;  q <- rot(w dt) q with w = R I^-1 R^T L
//   move walls to t + dt; rebuild lists if any element moved more than skin/2 since the last build
//   F, tau <- sum of effects (contact forces use the half-step velocities, as LIGGGHTS does)
//   v += F/m dt/2,  L += tau dt/2
// The loop itself never changes when an effect is added: effects are a list.
#pragma once

#include "sim/effects/effect.hpp"
#include "sim/engine/thread_split.hpp"
#include "sim/engine/world.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace recoat::sim {

struct EngineSettings {
  // Time step as a fraction of the smallest Rayleigh time (PHYSICS.md §3; 0.2 is usual).
  double time_step_fraction = 0.2;
  // Or an explicit step in seconds (> 0 overrides the fraction); still checked against the limit.
  double time_step_s = 0;
  // Largest accepted step as a fraction of the Rayleigh time. Explicit DEM is reported stable
  // up to 0.2-0.4 T_R depending on coordination (O'Sullivan, "Particulate Discrete Element
  // Modelling", 2011, §3.6; Li, Xu & Thornton, Powder Technol. 160 (2005) 219).
  double max_time_step_fraction = 0.4;
  // Verlet skin as a fraction of the largest element diameter.
  double skin_fraction = 0.25;
  // Bodies are re-sorted by cell (for memory locality) every this many list rebuilds; 0 = never.
  int reorder_every_builds = 10;
  // Initial overlaps above this ratio (overlap / smaller diameter) are relaxed before the run
  // starts, quasi-statically (see Engine::relax_initial_overlaps); 0 turns this off.
  double initial_overlap_ratio_limit = 0.01;
  int max_relaxation_iterations = 20000;
  // Worker threads (OpenMP): 0 = every core. Results are bit-identical for any count: every
  // contribution to a body is summed in an order fixed by the data, not by the threads
  // (docs/performance.md, "Threads"; tests/sim/engine/threads_test.cpp).
  int threads = 1;
};

// What initialise() found and did (printed by `recoat run`, kept in the run summary).
struct InitialisationReport {
  double rayleigh_time_s = 0;
  double time_step_s = 0;
  double initial_overlap_ratio = 0;   // before relaxation
  double relaxed_overlap_ratio = 0;   // after it
  int relaxation_iterations = 0;
};

class Engine {
 public:
  Engine(World world, EngineSettings settings);

  void add_effect(std::unique_ptr<Effect> effect);
  const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }

  // Chooses and checks the time step, builds the neighbour lists. Throws std::invalid_argument
  // with the limit in the message if the step is above the stable limit. Called by step() once.
  void initialise();
  void step();
  void run(std::uint64_t steps);

  World& world() { return world_; }
  const World& world() const { return world_; }
  const EngineSettings& settings() const { return settings_; }

  // Smallest Rayleigh time over the bodies present (s), and which material/radius gave it.
  double rayleigh_time_s() const;
  std::string rayleigh_time_origin() const;
  double skin_m() const { return skin_m_; }
  std::uint64_t neighbour_builds() const { return neighbour_builds_; }
  const InitialisationReport& initialisation_report() const { return init_report_; }

  // Adds a body after initialisation (particle factories inserting at a rate); the neighbour
  // lists are rebuilt before the next force evaluation.
  Index add_body(Index shape, const NewBody& body);
  // Moves the given bodies rigidly by offset_m, keeping their velocities and contact histories
  // (the build platform dropping with the bed on it, sim/process); the neighbour lists are
  // rebuilt before the next force evaluation. Throws std::out_of_range for a bad index.
  void translate_bodies(const std::vector<Index>& bodies, const Vec3& offset_m);

 private:
  void rebuild_lists();
  std::pair<double, std::string> smallest_rayleigh_time() const;
  // Clears forces and torques (unless the caller already did), then runs the effects.
  void compute_forces(bool forces_zeroed = false);
  void rotate(Index body, double dt);
  void relax_initial_overlaps();
  bool rebuild_due() const;
  // The same from the largest squared element displacement since the last build (m^2).
  bool rebuild_due(double max_element_displacement2) const;
  void renumber_effects(const std::vector<Index>& old_to_new, std::size_t new_count);

  World world_;
  EngineSettings settings_;
  std::vector<std::unique_ptr<Effect>> effects_;
  PairListBuilder builder_;
  // Where each thread's share of the two integration loops begins, balanced by measured time.
  TimedSplit kick_split_, finish_split_;
  PairList spare_pairs_;
  std::vector<Vec3> build_positions_;
  double skin_m_ = 0;
  bool initialised_ = false;
  bool force_rebuild_ = false;
  std::uint64_t neighbour_builds_ = 0;
  InitialisationReport init_report_;
};

}  // namespace recoat::sim
