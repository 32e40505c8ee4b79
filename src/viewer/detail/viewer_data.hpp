// The JSON data of the pages (shared by the replay and the report writers).
#pragma once

#include <nlohmann/json.hpp>

#include "adam/viewer.hpp"

namespace adam::detail {

/// The data of a replay page ({"page": "replay", ...}; web/src/replay.js describes it).
/// Throws std::invalid_argument when the trajectory does not belong to the robot.
nlohmann::json replay_json(const Replay& replay);

}  // namespace adam::detail
