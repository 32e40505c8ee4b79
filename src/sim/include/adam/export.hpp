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
/// With `robot` (the robot `model` was compiled from) and a closed-loop controller, the custom
/// section also holds the controller: a text adam.controller ("cpg" or "neural") and per
/// powered hinge a numeric adam.cpg.<joint> (coupling, phase bias in rad, feedback) or
/// adam.neuron.<joint> (tau, bias, the 14 weights); MuJoCo runs none of it.
struct Terrain;
std::string mjcf(const SimModel& model, const SimulationOptions& options, const std::string& model_name = "adam",
                 const Terrain* terrain = nullptr, const RobotSpec* robot = nullptr);

/// The closed-loop controller of `robot` (CONTROLLER(cpg) or CONTROLLER(neural)) as one JSON
/// object, the sidecar `adam export` writes beside its output (docs/export.md): format,
/// version, controller, control_hz, and per powered hinge (in module order) its joint, its
/// nearest powered ancestor (the CPG's coupling and a neuron's neighbour), its sine and its
/// cpg or neuron genes in the script's units. Empty for the open-loop sine.
std::string controller_json(const RobotSpec& robot, const SimulationOptions& options);

/// A URDF document: one link per rigid group (inertial, box visual and collision per cube),
/// one revolute joint per powered hinge (limits with effort and velocity) and one continuous
/// joint with dynamics damping per elastic hinge. The head's link is the root.
std::string urdf(const SimModel& model, const std::string& robot_name = "adam");

}  // namespace adam
