// The GA restricted to a fixed structure (`adam evolve --evolve ...`) as a suite method.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::suite {

/// Receives each simulated robot and its score (invalid robots score -1, as for the other
/// methods); returns false once the run's budget is spent.
using GaRecord = std::function<bool(double score, const RobotSpec& robot)>;

/// Runs the tree GA with the structure frozen and only `params` ("phase,amplitude")
/// evolving, from `robot`, handing every simulation to `record` until it returns false.
/// Returns a status ("BUDGET"; "INTERRUPTED" when `stop` was set: the robots still to
/// evaluate are not simulated).
std::string run_restricted_ga(const RobotSpec& robot, const std::string& params, std::uint64_t seed,
                              const SimulationOptions& simulation, const GaRecord& record,
                              const std::atomic<bool>* stop = nullptr);

}  // namespace adam::suite
