// A compiled robot written for other tools (docs/export.md): MJCF for MuJoCo, URDF for ROS,
// Gazebo, Isaac and the like. Both are written from the SimModel (adam/sim_model.hpp), the
// model Adam's own engines are built from; names are the expanded module names.
#pragma once

#include <string>

#include "adam/sim_model.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// A self-contained MJCF document (MuJoCo 2.2): the floor, contact and solver settings, one
/// body per rigid group (nested along the hinges, the head's body free), hinge joints with
/// their stops, springs and dampers, and one velocity actuator per powered hinge that is
/// Adam's servo (docs/simulation.md, "The MuJoCo engine"). Body `name`s are SimBody::name,
/// joints and actuators are named after their module, geoms after their cube.
/// With `terrain` (not flat) the floor is an hfield named "floor" of the terrain's grid
/// (its heights are set in the compiled model, not in the document: MuJoCo 2.2's hfield has
/// no inline data) above a fallback plane "floor_below".
struct Terrain;
std::string mjcf(const SimModel& model, const SimulationOptions& options, const std::string& model_name = "adam",
                 const Terrain* terrain = nullptr);

/// A URDF document: one link per rigid group (inertial, box visual and collision per cube),
/// one revolute joint per powered hinge (limits with effort and velocity) and one continuous
/// joint with dynamics damping per elastic hinge. The head's link is the root.
std::string urdf(const SimModel& model, const std::string& robot_name = "adam");

}  // namespace adam
