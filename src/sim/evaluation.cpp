#include "adam/evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace adam {

std::vector<SimResult> evaluate_many(const std::vector<RobotSpec>& robots, const SimulationOptions& options,
                                     int workers) {
  std::vector<SimResult> results(robots.size());
  if (workers <= 0) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(workers), robots.size()));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < robots.size(); i = next++) results[i] = simulate(robots[i], options);
  };
  if (workers <= 1) {
    work();
    return results;
  }
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  return results;
}

}  // namespace adam
