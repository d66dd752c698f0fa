// Threads: a run gives bit-identical positions, velocities, orientations and angular momenta
// with 1, 2 and 4 threads (4 threads on a 2-core machine only share the cores; the split of the
// work still changes). Every contribution to a body is summed in an order fixed by the data,
// and where the threads' shares begin follows measured time, so even two runs with the same
// count split their work differently: the comparison covers that too (docs/performance.md,
// "Threads").
//
// Scenes, each with enough elements (> 1024 rows) that the contact effects really run on
// several threads, and with contacts across the threads' boundaries:
//  - spheres landing between five walls, constant-torque rolling;
//  - 4-sphere clumps in a box periodic in x and y on a floor, elastic-plastic rolling (a
//    spring history per contact, carried over list rebuilds and reorders);
//  - spheres with JKR cohesion, periodic in x and y, on a cohesive floor.
// And the lists a rebuild makes in parallel (pairs with their carried histories, wall
// candidates near planes and meshes) are the same for any thread count.
#include "firmware_model/contact/jkr.hpp"
#include "tests/sim/support/small_world.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <functional>
#include <random>

using namespace recoat::sim;
using namespace recoat::sim::testing;

namespace {

// Bitwise equality of two arrays of Eigen vectors (== would call -0.0 and +0.0 equal).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Index of the first body whose state differs, or -1.
long first_difference(const ParticleStore& a, const ParticleStore& b) {
  if (a.body_count() != b.body_count()) return 0;
  for (std::size_t k = 0; k < a.body_count(); ++k) {
    const bool same = a.id[k] == b.id[k] &&
                      std::memcmp(a.position[k].data(), b.position[k].data(), sizeof(Vec3)) == 0 &&
                      std::memcmp(a.velocity[k].data(), b.velocity[k].data(), sizeof(Vec3)) == 0 &&
                      std::memcmp(a.angular_momentum[k].data(), b.angular_momentum[k].data(), sizeof(Vec3)) == 0 &&
                      std::memcmp(a.orientation[k].coeffs().data(), b.orientation[k].coeffs().data(), 4 * sizeof(double)) == 0;
    if (!same) return long(k);
  }
  return -1;
}

EngineSettings with_threads(int threads) {
  EngineSettings settings;
  settings.threads = threads;
  return settings;
}

RollingSettings rolling_model(RollingModel model) {
  RollingSettings rolling;
  rolling.model = model;
  return rolling;
}

Engine spheres_between_walls(int threads) {
  SmallWorldSpec spec;
  spec.gravity_m_s2 = Vec3(0, 0, -9.81);
  spec.rolling_friction = 0.1;
  spec.domain_lo_m = Vec3(0, 0, -1e-3);
  spec.domain_hi_m = Vec3(2e-3, 2e-3, 4e-3);
  World w = make_world(spec);
  w.walls.add_plane({Vec3::Zero(), Vec3::UnitZ()}, Motion{}, 0, "floor");
  w.walls.add_plane({Vec3::Zero(), Vec3::UnitX()}, Motion{}, 0, "x0");
  w.walls.add_plane({Vec3(2e-3, 0, 0), -Vec3::UnitX()}, Motion{}, 0, "x1");
  w.walls.add_plane({Vec3::Zero(), Vec3::UnitY()}, Motion{}, 0, "y0");
  w.walls.add_plane({Vec3(0, 2e-3, 0), -Vec3::UnitY()}, Motion{}, 0, "y1");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 1500; ++k) {
    const int layer = k / 121;
    const Vec3 x((k % 11 + 0.5) * 0.18e-3, ((k / 11) % 11 + 0.5) * 0.18e-3, (layer + 0.5) * 0.18e-3);
    // Higher layers fall faster, so that they collide and pile up within the run.
    add_sphere(w, 75e-6, x + 10e-6 * Vec3(u(rng), u(rng), u(rng)),
               Vec3(0.05 * u(rng), 0.05 * u(rng), -0.1 - 0.05 * layer));
  }
  return make_engine(std::move(w), with_threads(threads), rolling_model(RollingModel::constant_torque));
}

Engine clumps_in_periodic_box(int threads) {
  SmallWorldSpec spec;
  spec.gravity_m_s2 = Vec3(0, 0, -9.81);
  spec.rolling_friction = 0.1;
  spec.domain_lo_m = Vec3(0, 0, -1e-3);
  spec.domain_hi_m = Vec3(1.53e-3, 1.53e-3, 4e-3);
  spec.periodic = {true, true, false};
  World w = make_world(spec);
  w.walls.add_plane({Vec3::Zero(), Vec3::UnitZ()}, Motion{}, 0, "floor");
  const double r = 40e-6;
  w.shapes.push_back(ClumpShape::from_spheres(
      "tetra", {Vec3(r, 0, 0), Vec3(-r, 0, 0), Vec3(0, r, 0.8 * r), Vec3(0, -r, 0.8 * r)},
      {r, r, 0.9 * r, 0.8 * r}, 40));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> gauss(0, 1);
  const double s = 0.17e-3;  // lattice spacing, above the clump's bounding diameter
  for (int k = 0; k < 540; ++k) {
    NewBody nb;
    nb.shape = 0;
    const int layer = k / 81;
    nb.position_m = Vec3((k % 9 + 0.5) * s, ((k / 9) % 9 + 0.5) * s, (layer + 0.6) * s) +
                    5e-6 * Vec3(u(rng), u(rng), u(rng));
    nb.orientation = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    // Higher layers fall faster, so that layers collide and pile up within the run.
    nb.velocity_m_s = Vec3(0.05 * u(rng), 0.05 * u(rng), -0.1 - 0.06 * layer);
    w.particles.add_body(w.shapes[0], spec.density_kg_m3, nb);
  }
  return make_engine(std::move(w), with_threads(threads), rolling_model(RollingModel::elastic_plastic));
}

Engine cohesive_spheres(int threads) {
  SmallWorldSpec spec;
  spec.gravity_m_s2 = Vec3(0, 0, -9.81);
  spec.domain_lo_m = Vec3(0, 0, -1e-3);
  spec.domain_hi_m = Vec3(1.5e-3, 1.5e-3, 3e-3);
  spec.periodic = {true, true, false};
  World w = make_world(spec);
  const double work = 2e-3;  // J/m^2: necks that hold 40 um grains together against gravity
  w.materials.set_interaction(0, 0, {0.5, 0.5, 0.1, work});
  w.walls.add_plane({Vec3::Zero(), Vec3::UnitZ()}, Motion{}, 0, "floor");
  const double r = 40e-6;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 1300; ++k) {
    const int layer = k / 225;
    const Vec3 x((k % 15 + 0.5) * 0.1e-3, ((k / 15) % 15 + 0.5) * 0.1e-3, (layer + 0.5) * 0.1e-3);
    add_sphere(w, r, x + 5e-6 * Vec3(u(rng), u(rng), u(rng)),
               Vec3(0.03 * u(rng), 0.03 * u(rng), -0.05 - 0.03 * layer));
  }
  const RollingSettings rolling = rolling_model(RollingModel::constant_torque);
  const double E_eff = spec.youngs_modulus_Pa / (2 * (1 - spec.poisson_ratio * spec.poisson_ratio));
  const double reach = -recoat::contact::jkr_scales(work, E_eff, r).break_overlap_m();
  Engine e(std::move(w), with_threads(threads));
  e.add_effect(std::make_unique<GravityEffect>());
  e.add_effect(make_pair_contact_effect(rolling, /*periodic=*/true, /*cohesion=*/true));
  e.add_effect(make_wall_contact_effect(rolling, /*cohesion=*/true, reach));
  return e;
}

// Runs the scene with 1, 2 and 4 threads and compares the others with the first.
// Steps `e` `steps` times; returns the grain-grain and grain-wall contacts summed over the steps.
std::pair<std::size_t, std::size_t> run_counting_contacts(Engine& e, std::uint64_t steps) {
  std::size_t particle = 0, wall = 0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    e.step();
    particle += e.world().stats.particle_contacts;
    wall += e.world().stats.wall_contacts;
  }
  return {particle, wall};
}

// The comparison means something only if grains touched each other and the walls many times
// during the run (and, with cohesion, hold on by adhesive necks at its end): the minimum
// contact-steps and necks.
void check_thread_independence(const std::function<Engine(int)>& make, std::uint64_t steps,
                               std::size_t min_particle_contact_steps, std::size_t min_wall_contact_steps,
                               std::size_t min_necks = 0) {
  Engine reference = make(1);
  const auto [particle, wall] = run_counting_contacts(reference, steps);
  const World& w1 = reference.world();
  std::size_t necks = 0;
  for (auto a : w1.pairs.attached) necks += a;
  INFO("contact-steps: grain-grain " << particle << ", grain-wall " << wall << "; in the last step "
       << w1.stats.particle_contacts << " and " << w1.stats.wall_contacts << ", adhesive necks " << necks
       << "; " << reference.neighbour_builds() << " list builds");
  REQUIRE(particle >= min_particle_contact_steps);
  REQUIRE(wall >= min_wall_contact_steps);
  REQUIRE(necks >= min_necks);
  REQUIRE(w1.particles.element_count() > 1024);
  for (int threads : {2, 4}) {
    Engine other = make(threads);
    other.run(steps);
    const World& w = other.world();
    REQUIRE(w.threads == threads);
    INFO(threads << " threads");
    CHECK(first_difference(w1.particles, w.particles) == -1);
    CHECK(same_bits(w1.particles.angular_velocity, w.particles.angular_velocity));
    CHECK(same_bits(w1.particles.force, w.particles.force));
    CHECK(same_bits(w1.particles.torque, w.particles.torque));
    CHECK(w.stats.particle_contacts == w1.stats.particle_contacts);
    CHECK(w.stats.wall_contacts == w1.stats.wall_contacts);
    CHECK(w.stats.max_overlap_ratio == w1.stats.max_overlap_ratio);
    CHECK(same_bits(w1.pairs.tangential_xi, w.pairs.tangential_xi));
    CHECK(same_bits(w1.pairs.rolling_spring, w.pairs.rolling_spring));
    CHECK(same_bits(w1.pairs.attached, w.pairs.attached));
    CHECK(other.neighbour_builds() == reference.neighbour_builds());
  }
}

}  // namespace

TEST_CASE("spheres landing between walls move bit-identically with 1, 2 and 4 threads", "[threads]") {
  // Measured: 6.0e5 grain-grain and 1.0e5 grain-wall contact-steps.
  check_thread_independence(spheres_between_walls, 4000, 300000, 50000);
}

TEST_CASE("clumps in a periodic box move bit-identically with 1, 2 and 4 threads", "[threads]") {
  // Measured: 8.4e5 element-element and 1.3e5 element-wall contact-steps.
  check_thread_independence(clumps_in_periodic_box, 4000, 400000, 60000);
}

TEST_CASE("cohesive spheres move bit-identically with 1, 2 and 4 threads", "[threads][cohesion]") {
  // Measured: 1.5e6 grain-grain and 3.3e5 grain-wall contact-steps, 908 necks at the end.
  check_thread_independence(cohesive_spheres, 3000, 750000, 150000, 450);
}

TEST_CASE("the pair list and the wall candidates are the same for 1, 2 and 4 threads", "[threads]") {
  // Spheres and 4-sphere clumps in a box periodic in x and y, a plane floor and two meshes.
  ParticleStore p;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1), r(30e-6, 60e-6);
  const double box = 1.5e-3;
  const ClumpShape clump = ClumpShape::from_spheres(
      "tetra", {Vec3(40e-6, 0, 0), Vec3(-40e-6, 0, 0), Vec3(0, 40e-6, 30e-6), Vec3(0, -40e-6, 30e-6)},
      {40e-6, 40e-6, 35e-6, 30e-6}, 40);
  for (int k = 0; k < 6000; ++k) {
    NewBody nb;
    nb.position_m = Vec3(box * u(rng), box * u(rng), 2 * box * u(rng));
    p.add_body(k % 5 == 0 ? clump : ClumpShape::sphere(r(rng)), 2650, nb);
  }
  Domain d;
  d.lo_m = Vec3(0, 0, -0.5e-3);
  d.hi_m = Vec3(box, box, 3.5e-3);
  d.periodic = {true, true, false};
  const double skin = 20e-6;
  PairListBuilder builder;
  PairList previous, empty;
  builder.build(p, d, skin, empty, previous, 1);
  // Histories to carry over: a different value for every pair.
  previous.keep_rolling_spring = previous.keep_attached = true;
  previous.rolling_spring.resize(previous.size());
  previous.attached.resize(previous.size());
  for (std::size_t k = 0; k < previous.size(); ++k) {
    previous.tangential_xi[k] = Vec3(u(rng), u(rng), u(rng));
    previous.rolling_spring[k] = Vec3(u(rng), u(rng), u(rng));
    previous.attached[k] = std::uint8_t(k % 2);
  }
  // Move every element a little, so that some pairs leave the list and others enter it.
  for (auto& x : p.element_position) x += 10e-6 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);

  Walls walls;
  walls.add_plane({Vec3::Zero(), Vec3::UnitZ()}, Motion{}, 0, "floor");
  walls.add_mesh(make_box_mesh(Vec3(0.2e-3, 0.2e-3, 0.5e-3), Vec3(0.9e-3, 0.6e-3, 0.8e-3)), Motion{}, 0, "block");
  walls.add_mesh(make_rectangle_mesh(Vec3(0, 0, 2e-3), Vec3(box, 0, 0), Vec3(0, box, 0.2e-3)), Motion{}, 0, "ramp");

  PairList one;
  builder.build(p, d, skin, previous, one, 1);
  std::vector<WallCandidate> candidates_one;
  std::vector<Index> begin_one;
  walls.find_candidates(p.element_position, p.element_radius, skin, candidates_one, begin_one, 1);
  REQUIRE(one.size() > 10000);
  REQUIRE(candidates_one.size() > 500);
  for (int threads : {2, 4}) {
    INFO(threads << " threads");
    PairList many;
    builder.build(p, d, skin, previous, many, threads);
    CHECK(many.begin == one.begin);
    CHECK(many.j == one.j);
    CHECK(many.shift == one.shift);
    CHECK(same_bits(many.tangential_xi, one.tangential_xi));
    CHECK(same_bits(many.rolling_spring, one.rolling_spring));
    CHECK(many.attached == one.attached);
    std::vector<WallCandidate> candidates;
    std::vector<Index> begin;
    walls.find_candidates(p.element_position, p.element_radius, skin, candidates, begin, threads);
    CHECK(begin == begin_one);
    bool same = candidates.size() == candidates_one.size();
    for (std::size_t k = 0; same && k < candidates.size(); ++k)
      same = candidates[k].wall == candidates_one[k].wall && candidates[k].triangle == candidates_one[k].triangle;
    CHECK(same);
  }
}
