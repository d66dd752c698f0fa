// One time step of a rigid axisymmetric body: the window DEM's silica dimer (two equal spheres
// fixed to each other), stepped as one body from the forces and torques on its two spheres.
//
// Symplectic Euler, as the window steps its spheres: the centre's velocity from the net force,
// the angular velocity from Euler's equations I dw/dt = T - w x (I w) with the inertia of an
// axisymmetric body about its axis u, I = I_perp (1 - u u^T) + I_axis u u^T (e.g. Goldstein,
// Poole & Safko, Classical Mechanics, 3rd ed. 2002, §5.6), then the centre and the axis moved.
// The axis turns by dt w x u and is normalised, so the body's length stays exact; it turns by
// atan(|w| dt) for |w| dt, a relative error of (|w| dt)^2 / 3: 5e-4 for a grain rolling at
// 0.3 m/s (an estimate: w = v / r about 4 400 rad/s, at the window's 8.4 us dimer step |w| dt
// 0.04).
#pragma once

#include "firmware_model/contact/hertz_mindlin.hpp"

#include <Eigen/Geometry>  // cross

namespace recoat::firmware {

struct RigidDimerState {
  contact::Vector3<double> centre, velocity, angular_velocity, axis;  // axis: unit vector
};

// force and torque (about the centre) act on the body for dt. inv_I_perp: 1 / the moment of
// inertia about an axis across the body; inv_I_axis: about its own axis.
inline void step_rigid_dimer(RigidDimerState& s, const contact::Vector3<double>& force,
                             const contact::Vector3<double>& torque, double inv_mass, double inv_I_perp,
                             double inv_I_axis, double dt) noexcept {
  using V3 = contact::Vector3<double>;
  const V3& u = s.axis;
  V3& w = s.angular_velocity;
  const double I_perp = 1 / inv_I_perp, I_axis = 1 / inv_I_axis;
  const V3 Iw = I_perp * w + (I_axis - I_perp) * u.dot(w) * u;
  const V3 rhs = torque - w.cross(Iw);
  w += dt * (inv_I_perp * rhs + (inv_I_axis - inv_I_perp) * u.dot(rhs) * u);
  s.velocity += (dt * inv_mass) * force;
  s.centre += dt * s.velocity;
  s.axis = (u + dt * w.cross(u)).normalized();
}

}  // namespace recoat::firmware
