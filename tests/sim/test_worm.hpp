// The three-module worm the controller, target and noise tests drive (tests/sim).
#pragma once

#include <string>

#include "adam/script.hpp"

namespace adam::test {

/// Three powered hinges 90 degrees apart in phase, walking along +x; `controller` is its
/// CONTROLLER, `extra` more PARAMETERS lines (genes).
inline RobotSpec worm(const std::string& controller, const std::string& extra = "") {
  return parse_robot("CONTROLLER(" + controller +
                         ")\nSTRUCTURE Ha Hb Hc\nPARAMETERS\n"
                         "  H.powered(true, 60, 60, 100, 40, 1, 0)\n  Hb.powered(true, 60, 60, 100, 40, 1, 90)\n"
                         "  Hc.powered(true, 60, 60, 100, 40, 1, 180)\n" +
                         extra,
                     "worm.adam");
}

}  // namespace adam::test
