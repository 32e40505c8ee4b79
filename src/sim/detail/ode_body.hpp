// Building ODE bodies from the compiled model (adam/sim_model.hpp): one definition for Adam's
// ODE world and the raw-ODE anchor of `adam bench sim`, so that both have the same bodies.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <vector>

#include "adam/sim_model.hpp"

namespace adam::detail {

/// A rotation matrix in ODE's 3x4 row layout.
inline void to_ode(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0;
  }
}

/// An ODE body for `body`: its compiled mass and inertia, at its frame, with one box geom of
/// edge `cube_size` per cube in `space` (appended to `geoms` in cube order when given).
inline dBodyID create_ode_body(dWorldID world, dSpaceID space, const SimBody& body, double cube_size,
                               std::vector<dGeomID>* geoms = nullptr) {
  dBodyID b = dBodyCreate(world);
  for (const Pose& local : body.cube_local) {
    dMatrix3 r;
    to_ode(local.rotation, r);
    dGeomID g = dCreateBox(space, cube_size, cube_size, cube_size);
    dGeomSetBody(g, b);
    dGeomSetOffsetPosition(g, local.position.x(), local.position.y(), local.position.z());
    dGeomSetOffsetRotation(g, r);
    if (geoms) geoms->push_back(g);
  }
  dMass mass;
  dMassSetZero(&mass);
  mass.mass = body.mass_kg;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) mass.I[4 * i + j] = body.inertia(i, j);
  dBodySetMass(b, &mass);
  dMatrix3 r;
  to_ode(body.frame.rotation, r);
  dBodySetPosition(b, body.frame.position.x(), body.frame.position.y(), body.frame.position.z());
  dBodySetRotation(b, r);
  return b;
}

}  // namespace adam::detail
