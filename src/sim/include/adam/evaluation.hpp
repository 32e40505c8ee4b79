// Parallel evaluation of many robots: the entry point of the GA's evaluation farm.
//
// Each robot is placed and simulated in its own ODE world (simulate()), on one of `workers`
// threads. Results come back in input order and are bit-identical for any number of workers:
// an evaluation reads no state that another evaluation writes (QuickStep's generator is per
// Simulation, see simulation.hpp), and which thread runs it does not matter.
#pragma once

#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam {

/// Simulates every robot for options.time_s with `workers` threads (<= 0: one per hardware
/// thread). results[i] belongs to robots[i]. A robot that cannot be simulated gives an invalid
/// result with the reason; nothing throws except std::bad_alloc and thread creation failure.
std::vector<SimResult> evaluate_many(const std::vector<RobotSpec>& robots, const SimulationOptions& options,
                                     int workers);

}  // namespace adam
