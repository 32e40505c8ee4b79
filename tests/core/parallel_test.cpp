// parallel_for (src/core/include/adam/parallel.hpp), the one pool that evaluations, the memetic
// step, the suite, fidelity checks and optimize's restarts share.
#include "adam/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace adam {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceAtAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 8, 0}) {
    std::vector<std::atomic<int>> runs(97);
    parallel_for(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i << ", threads " << threads;
  }
  parallel_for(0, 4, [](std::size_t) { FAIL() << "no index to run"; });
}

TEST(ParallelFor, AJobsExceptionReachesTheCallerAfterTheOthersRan) {
  // The memetic step's own pool let an exception end the process (std::terminate on a
  // thread); through parallel_for it is the caller's to handle.
  std::atomic<int> ran{0};
  try {
    parallel_for(20, 3, [&](std::size_t i) {
      ++ran;
      if (i == 5) throw std::runtime_error("job 5 failed");
    });
    FAIL() << "expected the job's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 5 failed");
  }
  EXPECT_EQ(ran.load(), 20);  // the other jobs were not abandoned
}

TEST(ParallelFor, NoIndexIsTakenOnceStopIsSet) {
  std::atomic<bool> stop{false};
  std::atomic<int> ran{0};
  parallel_for(1000, 1, [&](std::size_t i) {
    ++ran;
    if (i == 9) stop = true;
  }, &stop);
  EXPECT_EQ(ran.load(), 10);
}

}  // namespace
}  // namespace adam
