#include "sim/engine/engine.hpp"

#include "firmware_model/contact/hertz_mindlin.hpp"

#include <algorithm>
#include <omp.h>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace recoat::sim {

Engine::Engine(World world, EngineSettings settings)
    : world_(std::move(world)), settings_(settings) {}

void Engine::add_effect(std::unique_ptr<Effect> effect) { effects_.push_back(std::move(effect)); }

// The smallest Rayleigh time over the bodies present and a description of where it comes from.
std::pair<double, std::string> Engine::smallest_rayleigh_time() const {
  const auto& p = world_.particles;
  double t_min = INFINITY;
  std::string origin = "no particles";
  for (Index b = 0; b < p.body_count(); ++b) {
    const Material& m = world_.materials.material(p.material[b]);
    for (Index e = p.first_element[b]; e < p.first_element[b + 1]; ++e) {
      const double t = contact::rayleigh_time(p.element_radius[e], m.density_kg_m3,
                                              m.youngs_modulus_Pa, m.poisson_ratio);
      if (t < t_min) {
        t_min = t;
        std::ostringstream s;
        s << "material '" << m.name << "', element radius " << p.element_radius[e] << " m";
        origin = s.str();
      }
    }
  }
  return {t_min, origin};
}

double Engine::rayleigh_time_s() const { return smallest_rayleigh_time().first; }
std::string Engine::rayleigh_time_origin() const { return smallest_rayleigh_time().second; }

void Engine::initialise() {
  if (initialised_) return;
  world_.materials.check_complete();
  world_.threads = settings_.threads > 0 ? settings_.threads : omp_get_num_procs();
  const double t_r = rayleigh_time_s();
  if (world_.particles.body_count() > 0) {
    const double limit = settings_.max_time_step_fraction * t_r;
    double dt = settings_.time_step_s > 0 ? settings_.time_step_s : settings_.time_step_fraction * t_r;
    if (!(std::isfinite(dt) && dt > 0))
      throw std::invalid_argument("time step must be > 0");
    if (dt > limit * (1 + 1e-12)) {
      std::ostringstream s;
      s << "time step " << dt << " s is above the stable limit " << limit << " s ("
        << settings_.max_time_step_fraction << " x Rayleigh time " << t_r << " s of "
        << rayleigh_time_origin() << ")";
      throw std::invalid_argument(s.str());
    }
    world_.dt_s = dt;
  } else if (settings_.time_step_s > 0) {
    world_.dt_s = settings_.time_step_s;
  } else {
    throw std::invalid_argument("no particles and no explicit time step: cannot choose a step");
  }
  // The skin scales with the largest element present or registered as a shape (a scene that
  // only inserts during the run has no bodies yet at this point).
  double r_max = 0;
  for (double r : world_.particles.element_radius) r_max = std::max(r_max, r);
  for (const ClumpShape& shape : world_.shapes) r_max = std::max(r_max, shape.max_element_radius_m());
  skin_m_ = settings_.skin_fraction * 2 * r_max;
  for (const auto& e : effects_) {
    if (e->name().find("rolling:epsd") != std::string::npos) world_.pairs.keep_rolling_spring = true;
    if (e->name().find("+jkr") != std::string::npos) world_.pairs.keep_attached = true;
  }
  for (Index b = 0; b < world_.particles.body_count(); ++b) {
    world_.particles.angular_velocity[b] = world_.particles.angular_velocity_from_momentum(b);
    world_.particles.update_elements(b);
  }
  world_.walls.move_to(world_.time_s);
  initialised_ = true;
  rebuild_lists();
  compute_forces();
  init_report_.rayleigh_time_s = t_r;
  init_report_.time_step_s = world_.dt_s;
  init_report_.initial_overlap_ratio = world_.stats.max_overlap_ratio;
  relax_initial_overlaps();
  init_report_.relaxed_overlap_ratio = world_.stats.max_overlap_ratio;
}

// Grains placed overlapping (a generated packing, a restart with another radius) store elastic
// energy that a dynamic start would release as kinetic energy: 20 % overlap of soft sand
// grains shoots them off at metres per second. Before the run, such overlaps are relaxed
// quasi-statically: repeated steps from rest (each moves a body by F dt^2 / 2m and then zeroes
// its velocity: a damped gradient descent on the contact energy, stable at the run's own step)
// until the largest overlap is below the limit. Time and walls do not advance; initial
// velocities are restored and tangential histories cleared afterwards, so the run starts from
// a relaxed packing with the motion the scene asked for.
void Engine::relax_initial_overlaps() {
  const double limit = settings_.initial_overlap_ratio_limit;
  if (limit <= 0 || world_.stats.max_overlap_ratio <= limit) return;
  ParticleStore& p = world_.particles;
  const std::vector<std::uint64_t> ids = p.id;
  const std::vector<Vec3> v0 = p.velocity, L0 = p.angular_momentum;
  const double dt = world_.dt_s;
  int it = 0;
  for (; it < settings_.max_relaxation_iterations && world_.stats.max_overlap_ratio > limit; ++it) {
    for (Index b = 0; b < p.body_count(); ++b) {
      p.velocity[b] = (0.5 * dt * p.inv_mass[b]) * p.force[b];
      p.angular_momentum[b] = (0.5 * dt) * p.torque[b];
      p.position[b] += dt * p.velocity[b];
      rotate(b, dt);
      p.update_elements(b);
    }
    if (rebuild_due()) rebuild_lists();
    compute_forces();
  }
  init_report_.relaxation_iterations = it;
  // Restore the initial motion by id (bodies may have been reordered or removed meanwhile).
  std::vector<Index> by_id(ids.size() ? *std::max_element(ids.begin(), ids.end()) + 1 : 0, kNoIndex);
  for (Index k = 0; k < ids.size(); ++k) by_id[ids[k]] = k;
  for (Index b = 0; b < p.body_count(); ++b) {
    const Index k = p.id[b] < by_id.size() ? by_id[p.id[b]] : kNoIndex;
    p.velocity[b] = k == kNoIndex ? Vec3::Zero() : v0[k];
    p.angular_momentum[b] = k == kNoIndex ? Vec3::Zero() : L0[k];
    p.angular_velocity[b] = p.angular_velocity_from_momentum(b);
  }
  for (auto& xi : world_.pairs.tangential_xi) xi.setZero();
  for (auto& r : world_.pairs.rolling_spring) r.setZero();
  for (auto& a : world_.pairs.attached) a = 0;
  compute_forces();
}

void Engine::compute_forces(bool forces_zeroed) {
  ParticleStore& p = world_.particles;
  const std::size_t n = p.body_count();
  if (!forces_zeroed) {
#pragma omp parallel for num_threads(world_.threads) schedule(static)
    for (std::size_t b = 0; b < n; ++b) {
      p.force[b].setZero();
      p.torque[b].setZero();
    }
  }
  world_.stats = StepStatistics{};
  for (auto& e : effects_) e->add_forces(world_);
}

Index Engine::add_body(Index shape, const NewBody& body) {
  const ClumpShape& s = world_.shapes.at(shape);
  NewBody nb = body;
  nb.shape = shape;
  const Index b = world_.particles.add_body(
      s, world_.materials.material(body.material).density_kg_m3, nb);
  // A scene that pours all its grains during the run had no element to size the skin by at
  // initialise(); the skin grows with the largest element added (a rebuild follows anyway).
  skin_m_ = std::max(skin_m_, settings_.skin_fraction * 2 * s.max_element_radius_m());
  force_rebuild_ = true;
  return b;
}

void Engine::translate_bodies(const std::vector<Index>& bodies, const Vec3& offset_m) {
  ParticleStore& p = world_.particles;
  for (Index b : bodies) {
    if (b >= p.body_count()) throw std::out_of_range("Engine::translate_bodies: no body " + std::to_string(b));
    p.position[b] += offset_m;
    p.update_elements(b);
  }
  force_rebuild_ = true;
}

bool Engine::rebuild_due() const {
  if (force_rebuild_) return true;
  const auto& x = world_.particles.element_position;
  if (build_positions_.size() != x.size()) return true;
  double max2 = 0;
#pragma omp parallel for num_threads(world_.threads) schedule(static) reduction(max : max2)
  for (std::size_t e = 0; e < x.size(); ++e)
    max2 = std::max(max2, (x[e] - build_positions_[e]).squaredNorm());
  return rebuild_due(max2);
}

bool Engine::rebuild_due(double max_element_displacement2) const {
  const double moved = std::sqrt(max_element_displacement2) + world_.walls.max_displacement_since_mark_m();
  return moved > 0.5 * skin_m_;
}

void Engine::renumber_effects(const std::vector<Index>& old_to_new, std::size_t new_count) {
  for (auto& e : effects_) e->on_renumber(old_to_new, new_count);
}

void Engine::rebuild_lists() {
  ParticleStore& p = world_.particles;
  // New elements (inserted bodies) have no history yet; extend the rows so indices line up.
  if (world_.pairs.rows() < p.element_count())
    world_.pairs.begin.resize(p.element_count() + 1, world_.pairs.begin.back());

  // Wrap bodies across periodic faces; remove bodies that left the box (counted and logged in
  // body order).
  const int threads = world_.threads;
  const std::size_t n = p.body_count();
  const bool periodic = world_.domain.any_periodic();
  int any_removed = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(| : any_removed)
  for (std::size_t b = 0; b < n; ++b) {
    if (periodic) {
      const Vec3 before = p.position[b];
      world_.domain.wrap(p.position[b]);
      if (p.position[b] != before) p.update_elements(Index(b));
    }
    if (world_.domain.outside(p.position[b])) any_removed |= 1;
  }
  if (any_removed) {
    std::vector<unsigned char> remove(n, 0);
    for (Index b = 0; b < n; ++b) {
      if (!world_.domain.outside(p.position[b])) continue;
      remove[b] = 1;
      world_.removed_bodies += 1;
      world_.removed_mass_kg += p.mass[b];
      if (world_.removed_log.size() < World::kRemovedLogCapacity)
        world_.removed_log.push_back({p.id[b], world_.time_s, p.position[b], p.velocity[b]});
    }
    std::vector<Index> body_map, element_map;
    p.remove(remove, body_map, element_map);
    PairListBuilder::remap(world_.pairs, element_map, p.element_count());
    renumber_effects(element_map, p.element_count());
  }

  // Sort bodies along a coarse grid every few builds so neighbours sit close in memory.
  if (settings_.reorder_every_builds > 0 && neighbour_builds_ % settings_.reorder_every_builds == 0 &&
      p.body_count() > 1) {
    const double cell = std::max(4 * skin_m_, 1e-12);
    const Vec3 lo = world_.domain.lo_m;
    std::vector<std::uint64_t> key(p.body_count());
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t b = 0; b < p.body_count(); ++b) {
      const Vec3 u = (p.position[b] - lo) / cell;
      const auto cx = std::uint64_t(std::clamp(u.x(), 0.0, 1048575.0));
      const auto cy = std::uint64_t(std::clamp(u.y(), 0.0, 1048575.0));
      const auto cz = std::uint64_t(std::clamp(u.z(), 0.0, 1048575.0));
      key[b] = (cz << 40) | (cy << 20) | cx;
    }
    std::vector<Index> order(p.body_count());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[a] < key[b]; });
    bool identity = true;
    for (Index k = 0; k < order.size() && identity; ++k) identity = order[k] == k;
    if (!identity) {
      std::vector<Index> element_order;
      p.reorder(order, element_order);
      std::vector<Index> old_to_new(element_order.size());
      for (Index k = 0; k < element_order.size(); ++k) old_to_new[element_order[k]] = k;
      PairListBuilder::remap(world_.pairs, old_to_new, p.element_count());
      renumber_effects(old_to_new, p.element_count());
    }
  }

  builder_.build(p, world_.domain, skin_m_, world_.pairs, spare_pairs_, threads);
  std::swap(world_.pairs, spare_pairs_);
  // Release the old list rather than keep it for the next build: it halves the pair list's
  // share of memory (about 230 bytes per sphere) for one allocation per rebuild.
  spare_pairs_ = PairList{};
  world_.walls.find_candidates(p.element_position, p.element_radius, skin_m_,
                               world_.wall_candidates, world_.wall_candidates_begin, threads);
  world_.walls.mark_for_neighbour_build();
  const std::size_t elements = p.element_count();
  build_positions_.resize(elements);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t e = 0; e < elements; ++e) build_positions_[e] = p.element_position[e];
  ++neighbour_builds_;
  force_rebuild_ = false;
  for (auto& e : effects_) e->after_neighbour_build(world_);
}

// Threads: each loop over bodies below writes every body from one iteration only, and the
// effects sum contact forces in a canonical order (sim/engine/thread_split.hpp), so a step
// gives bit-identical results for any number of threads. The first loop also clears the forces
// (they were used by its half kick) and measures how far elements moved since the last list
// build, which saves two passes over the bodies and two parallel regions per step.
void Engine::step() {
  if (!initialised_) initialise();
  ParticleStore& p = world_.particles;
  const double dt = world_.dt_s;
  const double half = 0.5 * dt;
  const std::size_t n = p.body_count();

  const int threads = world_.threads;
  const bool measure = !force_rebuild_ && build_positions_.size() == p.element_count();
  const Vec3* built = build_positions_.data();
  double max2 = 0;  // largest squared element displacement since the last list build
  kick_split_.set_threads(threads);
#pragma omp parallel num_threads(threads) reduction(max : max2)
  {
    const int t = omp_get_thread_num();
    const double t0 = omp_get_wtime();
    const std::size_t b0 = kick_split_.begin_of(t, n), b1 = kick_split_.begin_of(t + 1, n);
    for (std::size_t b = b0; b < b1; ++b) {
      p.velocity[b] += (half * p.inv_mass[b]) * p.force[b];
      p.angular_momentum[b] += half * p.torque[b];
      p.position[b] += dt * p.velocity[b];
      rotate(Index(b), dt);
      p.update_elements(Index(b));
      p.force[b].setZero();
      p.torque[b].setZero();
      if (measure)
        for (Index e = p.first_element[b]; e < p.first_element[b + 1]; ++e)
          max2 = std::max(max2, (p.element_position[e] - built[e]).squaredNorm());
    }
    kick_split_.record(t, n ? double(b0) / double(n) : 0.0, omp_get_wtime() - t0);
  }
  kick_split_.rebalance();
  world_.time_s += dt;
  world_.walls.move_to(world_.time_s);
  if (!measure || rebuild_due(max2)) rebuild_lists();

  compute_forces(/*forces_zeroed=*/true);

  const std::size_t m = p.body_count();
  int diverged = 0;
  finish_split_.set_threads(threads);
#pragma omp parallel num_threads(threads) reduction(| : diverged)
  {
    const int t = omp_get_thread_num();
    const double t0 = omp_get_wtime();
    const std::size_t b0 = finish_split_.begin_of(t, m), b1 = finish_split_.begin_of(t + 1, m);
    for (std::size_t b = b0; b < b1; ++b) {
      p.velocity[b] += (half * p.inv_mass[b]) * p.force[b];
      p.angular_momentum[b] += half * p.torque[b];
      const Vec3& inv_I = p.inv_principal_inertia[b];
      p.angular_velocity[b] = (inv_I.x() == inv_I.y() && inv_I.y() == inv_I.z())
                                  ? Vec3(inv_I.x() * p.angular_momentum[b])
                                  : p.angular_velocity_from_momentum(Index(b));
      if (!(std::isfinite(p.velocity[b].x()) && std::isfinite(p.velocity[b].y()) &&
            std::isfinite(p.velocity[b].z())))
        diverged |= 1;
    }
    finish_split_.record(t, m ? double(b0) / double(m) : 0.0, omp_get_wtime() - t0);
  }
  finish_split_.rebalance();
  if (diverged) {
    for (Index b = 0; b < m; ++b) {
      if (p.velocity[b].allFinite()) continue;
      std::ostringstream s;
      s << "body " << p.id[b] << " has a non-finite velocity at step " << world_.step << " (t = "
        << world_.time_s << " s): the simulation diverged";
      throw std::runtime_error(s.str());
    }
  }
  ++world_.step;
}

void Engine::rotate(Index b, double dt) {
  ParticleStore& p = world_.particles;
  const Vec3& inv_I = p.inv_principal_inertia[b];
  auto rotation = [](const Vec3& w, double h) {
    const double angle = w.norm() * h;
    return angle > 0 ? Quat(Eigen::AngleAxisd(angle, w / w.norm())) : Quat::Identity();
  };
  if (inv_I.x() == inv_I.y() && inv_I.y() == inv_I.z()) {
    // Isotropic inertia (spheres): w does not depend on the orientation.
    // Isotropic inertia (spheres): w does not depend on the orientation, and the orientation
    // only labels the grain in output, so a first-order quaternion update (renormalised) is
    // enough and avoids a sine and cosine per sphere per step.
    const Vec3 w = inv_I.x() * p.angular_momentum[b];
    p.angular_velocity[b] = w;
    Quat& q = p.orientation[b];
    const Quat spin(0, 0.5 * dt * w.x(), 0.5 * dt * w.y(), 0.5 * dt * w.z());
    q.coeffs() += (spin * q).coeffs();
    q.normalize();
    return;
  }
  // Clumps: w = R I^-1 R^T L depends on the orientation; evaluate it at the half-step
  // orientation (a midpoint rule, second order) so rotational energy does not drift
  // (the first-order rule loses 0.1 % in 1e5 steps of a tumbling clump, tests/sim/engine).
  const Quat q0 = p.orientation[b];
  const Vec3 w0 = p.angular_velocity_from_momentum(b);
  p.orientation[b] = (rotation(w0, 0.5 * dt) * q0).normalized();
  const Vec3 w_mid = p.angular_velocity_from_momentum(b);
  p.orientation[b] = (rotation(w_mid, dt) * q0).normalized();
  p.angular_velocity[b] = p.angular_velocity_from_momentum(b);
}

void Engine::run(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step();
}

}  // namespace recoat::sim
