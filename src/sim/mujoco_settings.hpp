// How Adam's options become MuJoCo's (docs/simulation.md, "The MuJoCo engine"). Shared by the
// MJCF writer and the MuJoCo engine, so that an exported file is the model the engine runs.
#pragma once

#include <algorithm>
#include <cmath>

#include "adam/simulation.hpp"

namespace adam::detail {

struct MujocoSettings {
  const char* integrator = "implicit";
  const char* cone = "pyramidal";
  int iterations = 100;
  double friction = 1.0;
  double solref_timeconst_s = 0.02;
  double solref_dampratio = 1.0;
  double servo_kv = 300.0;
};

/// The servo's velocity gain (N m s/rad), chosen by measurement (docs/simulation.md, "The
/// MuJoCo engine"): at 4 substeps of dt 0.01 a gain of 300 gives the figures of 16 substeps
/// (worm 6.97 against 6.90 m, an evolved champion 4.16 against 4.18 m); 3000, a servo nearer
/// ODE's hard motor constraint, needs 16 substeps to converge (MuJoCo 2.2's implicit step does
/// not differentiate the torque clamp, so a clamped stiff servo under-delivers at coarse steps).
inline constexpr double kServoKv = 300.0;

inline MujocoSettings mujoco_settings(const SimulationOptions& o) {
  MujocoSettings s;
  switch (o.mujoco_integrator) {
    case MujocoIntegrator::Implicit: s.integrator = "implicit"; break;
    case MujocoIntegrator::Euler: s.integrator = "Euler"; break;
    case MujocoIntegrator::Rk4: s.integrator = "RK4"; break;
  }
  // MuJoCo needs a finite coefficient; 1e3 is "does not slip" for any force a robot makes.
  s.friction = std::isfinite(o.friction) ? o.friction : 1e3;
  // MuJoCo's contacts are springs with this time constant; it must span two steps or more
  // (MuJoCo's documentation), its default is 0.02 s.
  s.solref_timeconst_s = std::max(0.02, 2 * o.dt_s / o.mujoco_substeps);
  s.servo_kv = kServoKv;
  return s;
}

}  // namespace adam::detail
