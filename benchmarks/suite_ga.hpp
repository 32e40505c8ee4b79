// The GA restricted to a fixed structure (`adam evolve --evolve ...`) as a suite method.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::suite {

/// Runs the tree GA with the structure frozen and only `params` ("phase,amplitude")
/// evolving, from `robot`, until `budget` simulations; appends the best score after each
/// simulation to `best` (invalid robots score -1, as for the other methods). Returns a status
/// ("INTERRUPTED" when `stop` was set: the robots still to evaluate are not simulated).
std::string run_restricted_ga(const RobotSpec& robot, const std::string& params, std::uint64_t seed, int budget,
                              const SimulationOptions& simulation, std::vector<double>& best,
                              const std::atomic<bool>* stop = nullptr);

}  // namespace adam::suite
