// Independent restarts of the NLopt refinement (adam optimize --restarts R), local or
// spread over MPI ranks (--mpi). Restart 0 starts from the robot as written, with NLopt seed
// S; restart k >= 1 starts from a point drawn uniformly in the bounds by Rng(S + k) and uses
// NLopt seed S + k. A restart depends only on (robot, settings, k), so where it runs never
// changes its result; the best restart (highest fitness, ties: the lowest k) wins.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adam/mpi_farm.hpp"
#include "adam/refine.hpp"
#include "adam/robot_spec.hpp"

namespace adam {

/// Everything one restart needs (RefineOptions' callbacks and objective are not used: the
/// default objective, fitness, is the one adam optimize has).
struct RestartJob {
  RobotSpec robot;                     ///< the robot as written (the map is built from it)
  std::string params = "phase";        ///< parse_tuned_params() list
  std::vector<std::string> modules;    ///< tuned modules (empty: every powered hinge)
  RefineOptions options;               ///< seed = the run's seed S
  int restart = 0;                     ///< k
};

/// The start robot of restart k (see the file comment).
RobotSpec restart_start(const RobotSpec& robot, const ParameterMap& map, std::uint64_t seed, int k);

/// Runs one restart here. `on_eval` and `stop` as in RefineOptions.
RefineResult run_restart(const RestartJob& job, const std::function<void(const RefineEval&)>& on_eval = {},
                         const std::atomic<bool>* stop = nullptr);

/// Index of the best result: highest best_fitness, ties: the lowest index. Throws
/// std::invalid_argument for an empty list.
std::size_t best_restart(const std::vector<RefineResult>& results);

/// What independent restarts found together (combine_restarts).
struct CombinedRestarts {
  RefineResult result;           ///< the best restart's, with every finished restart's trace and evaluations
  std::vector<int> restart_of;   ///< the restart of each row of result.trace
  std::size_t finished = 0;      ///< restarts that made at least one evaluation
  int best = 0;                  ///< the best one's k
};
/// Combines results[k] of restart k: the restarts that made at least one evaluation (a
/// stopped one may have none), the best of them (best_restart) with the traces of all, in
/// restart order, their evaluations summed, and restart 0's start fitness (restart 0 starts
/// from the robot; the first finished one's when it has none). nullopt when none finished.
std::optional<CombinedRestarts> combine_restarts(const std::vector<RefineResult>& results);

/// Bytes of a job and of a result (doubles bit for bit, robots as script text; the job's
/// options.trial_threads is not sent: decode_restart gives 1).
wire::Bytes encode_restart(const RestartJob& job);
RestartJob decode_restart(const wire::Bytes& in);
wire::Bytes encode_refine_result(const RefineResult& r);
RefineResult decode_refine_result(const wire::Bytes& in);

/// The MPI handler of mpi::kRefineKind: one restart, its evaluations' trials on
/// `trial_threads` threads (RefineOptions::trial_threads; not part of the job, since it
/// changes no result: each rank uses its own). `stop` ends the restart within an evaluation
/// (on a worker rank mpi::job_stop(): rank 0 stopped), keeping its best so far.
mpi::Handler refine_handler(int trial_threads = 1, const std::atomic<bool>* stop = nullptr);

}  // namespace adam
