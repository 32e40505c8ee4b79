#include "adam/evaluation.hpp"

#include "adam/parallel.hpp"

namespace adam {

std::vector<SimResult> evaluate_many(const std::vector<RobotSpec>& robots, const SimulationOptions& options,
                                     int workers) {
  std::vector<SimResult> results(robots.size());
  parallel_for(robots.size(), workers, [&](std::size_t i) { results[i] = simulate(robots[i], options); });
  return results;
}

}  // namespace adam
