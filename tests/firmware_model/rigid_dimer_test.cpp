// The rigid-body step of the window's silica dimer (firmware_model/rigid_dimer.hpp).
//  - Free of torque, an axisymmetric body keeps its angular momentum and its kinetic energy
//    (Euler's equations; Goldstein, Poole & Safko 2002, §5.6). The step is first order, so they
//    drift by O(dt): halving the step must halve the drift (ratio 2, within 10 %: the drift's
//    next term is O(dt^2), about 1 % of it at these steps).
//  - Under a constant force the centre's velocity changes by F / M t (Newton; symplectic Euler
//    is exact for the velocity under a constant force, so rounding only: 1e-12).
//  - The axis stays a unit vector (the body's length is exact).
#include "firmware_model/rigid_dimer.hpp"

#include <catch2/catch.hpp>

using namespace recoat::firmware;
using V3 = recoat::contact::Vector3<double>;

namespace {

constexpr double kIPerp = 2.0, kIAxis = 0.8;  // a prolate body, arbitrary units

V3 angular_momentum(const RigidDimerState& s) {
  const V3& u = s.axis;
  const V3& w = s.angular_velocity;
  return kIPerp * w + (kIAxis - kIPerp) * u.dot(w) * u;
}

// Relative drift of |L| and of the kinetic energy after 2 time units of torque-free tumbling.
std::pair<double, double> tumbling_drift(double dt) {
  RigidDimerState s{V3(0, 0, 0), V3(0, 0, 0), V3(3, 0, 1), V3(0, 0, 1)};  // w not along the axis
  const V3 L0 = angular_momentum(s);
  const double E0 = 0.5 * s.angular_velocity.dot(L0);
  const int steps = int(2.0 / dt + 0.5);
  for (int k = 0; k < steps; ++k) step_rigid_dimer(s, V3(0, 0, 0), V3(0, 0, 0), 1.0, 1 / kIPerp, 1 / kIAxis, dt);
  const V3 L = angular_momentum(s);
  REQUIRE(s.axis.norm() == Approx(1.0).epsilon(1e-14));
  return {std::abs(L.norm() / L0.norm() - 1), std::abs(0.5 * s.angular_velocity.dot(L) / E0 - 1)};
}

}  // namespace

TEST_CASE("A torque-free dimer keeps its angular momentum and energy, to first order in the step", "[rigid_dimer]") {
  const auto coarse = tumbling_drift(1e-3), fine = tumbling_drift(5e-4);
  CHECK(coarse.first < 2e-3);  // |w| dt = 3e-3: a drift of that order over 2000 steps
  CHECK(coarse.second < 3e-3);
  CHECK(coarse.first / fine.first == Approx(2.0).epsilon(0.1));
  CHECK(coarse.second / fine.second == Approx(2.0).epsilon(0.1));
}

TEST_CASE("A dimer under a constant force gains F / M t of velocity and does not turn", "[rigid_dimer]") {
  RigidDimerState s{V3(0, 0, 0), V3(0.1, 0, 0), V3(0, 0, 0), V3(1, 0, 0)};
  const V3 F(0, 0, -9.81e-6);
  const double inv_mass = 1e6 / 4.0, dt = 1e-5;
  for (int k = 0; k < 1000; ++k) step_rigid_dimer(s, F, V3(0, 0, 0), inv_mass, 1e12, 2e12, dt);
  CHECK(s.velocity.z() == Approx(F.z() * inv_mass * 1000 * dt).epsilon(1e-12));
  CHECK(s.velocity.x() == Approx(0.1).epsilon(1e-14));
  CHECK(s.axis.x() == 1.0);  // no torque, no spin: the axis is untouched
}
