// One way to spread independent jobs over threads: fidelity checks, the trials of an
// evaluation, the restarts of adam optimize. Each index runs exactly once, on whichever
// thread takes it; results go to slots the caller indexes, so the outcome never depends on
// the number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace adam {

/// `threads` as given (>= 1), or one per core for <= 0.
inline int thread_count(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Calls fn(i) for every i in [0, n), taken in increasing order by up to thread_count(threads)
/// threads (the calling thread is one of them). Once `stop` is set no further index is taken.
/// The first exception fn throws is rethrown on the calling thread after every thread ended.
template <class Fn>
void parallel_for(std::size_t n, int threads, Fn&& fn, const std::atomic<bool>* stop = nullptr) {
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr failure;
  auto work = [&] {
    for (std::size_t i; !(stop && stop->load()) && (i = next.fetch_add(1)) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const auto workers = std::min<std::size_t>(static_cast<std::size_t>(thread_count(threads)), n);
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace adam
