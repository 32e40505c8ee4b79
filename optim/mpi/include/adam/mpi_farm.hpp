// Evaluation over MPI (issue 8; docs/mpi.md): rank 0 runs the algorithm, ranks >= 1 do jobs.
//
// A job is (kind, bytes) -> bytes; a Handlers table says what each kind does, and the same
// table serves on the worker ranks (serve()) and on rank 0 when no worker is left. Rank 0's
// Farm sends jobs to live workers (at most `depth` in flight each), polls for results with
// MPI_Iprobe (never a blocking call, so a rank that dies or hangs cannot hang rank 0), and
// watches every worker: a worker silent (no result, no heartbeat: workers send one every
// second while they compute) for timeout_s, or alive but running its oldest job longer than
// max(timeout_s, timeout_factor x its expected time, from the measured seconds per unit of
// work), or whose send fails, is lost: its jobs go back to the queue, to a live worker, or
// to rank 0 itself when none is left.
// Results are returned in job order and a job's result depends only on the job, so which
// rank did what never shows in the results (bit-identical to the local farm).
//
// Session is the MPI lifetime: MPI_Init_thread (SERIALIZED: a worker's heartbeat thread
// sends while its main thread computes; evaluate_many's threads never call MPI),
// MPI_ERRORS_RETURN on MPI_COMM_WORLD, and at the end MPI_Finalize, or
// MPI_Abort when a rank was lost and did not say goodbye (a hung rank would keep
// MPI_Finalize waiting forever).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adam/simulation.hpp"
#include "adam/tree_ga.hpp"
#include "adam/wire_format.hpp"

namespace adam::mpi {

/// What a job kind does: its request bytes in, its result bytes out. May throw; the
/// message becomes the job's error on rank 0.
using Handler = std::function<wire::Bytes(const wire::Bytes&)>;
/// Job kinds and their handlers.
using Handlers = std::map<std::uint32_t, Handler>;

/// Job kinds used by Adam.
inline constexpr std::uint32_t kEvaluateKind = 1;  ///< robots -> SimResults (evaluation_handler)
inline constexpr std::uint32_t kSuiteRunKind = 2;  ///< one (task, method, seed) of adam bench suite
inline constexpr std::uint32_t kRefineKind = 3;    ///< one restart of adam optimize

/// The MPI lifetime of a process. One per process; MPI_Init in the constructor.
class Session {
 public:
  /// Initialises MPI. Throws std::runtime_error when MPI cannot start.
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return m_rank; }
  int size() const { return m_size; }
  /// The processor name MPI reports for this rank.
  const std::string& host() const { return m_host; }
  /// Ends MPI: MPI_Finalize, or MPI_Abort(exit_code) when `abort` (a rank was lost).
  /// Returns exit_code (MPI_Abort does not return). Called by the destructor if not before.
  int finish(int exit_code, bool abort = false);

  /// True when this process was started by mpirun/mpiexec/srun (not a singleton).
  static bool launched_by_mpi();
  /// True under `mpirun --enable-recovery` (Open MPI's OMPI_MCA_orte_enable_recovery).
  static bool recovery_enabled();

 private:
  int m_rank = 0, m_size = 1;
  std::string m_host;
  bool m_finished = false;
};

/// How rank 0 farms out jobs (nothing here changes results).
struct FarmOptions {
  double timeout_s = 60.0;      ///< floor of a worker's deadline (s), --mpi-timeout
  double timeout_factor = 10.0; ///< deadline: this many times the expected time of the oldest job
  int depth = 2;                ///< jobs in flight per worker (hides the round trip)
  int local_threads = 0;        ///< evaluation threads of rank 0 when it evaluates itself (<= 0: all cores)
  /// Messages about lost ranks and the like (default: stderr, "adam mpi: ...").
  std::function<void(const std::string&)> on_event;
};

/// Counters of one farm (rank 0), for the benchmark and the end-of-run summary.
struct FarmStats {
  std::int64_t jobs = 0;            ///< jobs completed
  std::int64_t jobs_local = 0;      ///< of them, done by rank 0 itself
  std::int64_t jobs_resent = 0;     ///< jobs moved from a lost worker
  std::int64_t bytes_sent = 0, bytes_received = 0;
  double handler_s = 0.0;           ///< sum of the workers' handler times of completed jobs
  double round_trip_s = 0.0;        ///< sum over remote jobs of (result received - job sent)
  double idle_round_trip_s = 0.0;   ///< same, for jobs sent to an idle worker (no queueing)
  double idle_handler_s = 0.0;      ///< handler time of those jobs
  std::int64_t idle_jobs = 0;
  double idle_units = 0.0;          ///< their units (robots)
};

/// Rank 0's side. Not thread safe; use it from one thread.
class Farm {
 public:
  /// `session` must outlive the farm; its size - 1 ranks are the workers.
  Farm(Session& session, Handlers handlers, FarmOptions options = {});
  /// Tells every worker to stop (shutdown()).
  ~Farm();
  Farm(const Farm&) = delete;
  Farm& operator=(const Farm&) = delete;

  /// Runs every job and returns the results in job order. units[i] (> 0) weighs job i for
  /// the deadline estimate (e.g. its number of robots); empty: 1 each. `on_result` (if
  /// given) sees each result as it arrives. `stop` (if given and set) stops dispatching and
  /// cancels the jobs in flight (job_stop()): the call returns once they answered (a
  /// cancelled job's answer is whatever its handler returns when stopped), with empty
  /// results for the others.
  /// Throws std::runtime_error when a handler fails (on any rank) or the kind is unknown.
  std::vector<wire::Bytes> run(std::uint32_t kind, const std::vector<wire::Bytes>& jobs,
                               const std::vector<double>& units = {},
                               const std::function<void(std::size_t, const wire::Bytes&)>& on_result = {},
                               const std::atomic<bool>* stop = nullptr);

  /// A BatchEvaluator for the GA: the batch is split into chunks of about
  /// size / (3 x live workers) robots; results in input order.
  BatchEvaluator evaluator(const SimulationOptions& options);

  /// Workers still answering (among the first max_workers).
  int live_workers() const;
  /// Uses only ranks 1..k from now on (k < 0: all). For the benchmark's 1, 2, 3 ranks.
  void set_max_workers(int k) { m_max_workers = k; }
  /// Ranks lost so far, with the reason ("rank 2 (host vm, pid 123): no answer in 3.0 s").
  const std::vector<std::string>& lost() const { return m_lost_text; }
  const FarmStats& stats() const { return m_stats; }
  void reset_stats() { m_stats = {}; }
  /// Sends stop to every worker and waits (a few seconds at most) for their goodbyes.
  /// Returns true when every worker said goodbye (MPI_Finalize is then safe).
  bool shutdown();
  /// After shutdown(): sends `signal` to the lost ranks on rank 0's own host that did not
  /// say goodbye; returns how many. Ranks on other hosts are left to mpirun. Used before
  /// MPI_Abort: SIGCONT always (a stopped rank ignores the SIGTERM that MPI_Abort sends;
  /// seen to keep mpirun waiting), SIGKILL under --enable-recovery only (there MPI_Abort
  /// does not end a job with a stopped process; without recovery a kill races with
  /// MPI_Abort and crashed mpirun 4.1.4 once).
  int signal_silent_local_ranks(int signal);

 private:
  struct Worker;
  struct InFlight;
  void lose(int rank, const std::string& why);
  void event(const std::string& text) const;
  bool poll_one(std::vector<wire::Bytes>& results, std::vector<char>& done, std::size_t& remaining,
                std::uint32_t kind, const std::function<void(std::size_t, const wire::Bytes&)>& on_result);

  Session& m_session;
  Handlers m_handlers;
  FarmOptions m_options;
  std::vector<std::unique_ptr<Worker>> m_workers;  // index rank - 1
  std::vector<std::string> m_lost_text;
  std::map<std::uint32_t, double> m_seconds_per_unit;  // measured, per kind
  std::map<std::uint32_t, std::int64_t> m_samples;
  FarmStats m_stats;
  std::uint64_t m_next_id = 1;
  bool m_shut_down = false;
  int m_max_workers = -1;
  bool usable(const Worker& w) const;
};

/// The worker loop of ranks >= 1: answers jobs with `handlers` until rank 0 says stop (or
/// rank 0 has been silent for idle_timeout_s). While a job runs, a heartbeat thread sends
/// rank 0 a message every heartbeat_s. Returns the process exit code.
int serve(Session& session, const Handlers& handlers, double idle_timeout_s, double heartbeat_s = 1.0);

/// On a worker rank: set while the running job is cancelled. When rank 0's Farm::run is
/// stopped (`stop`), it sends every worker with jobs in flight a cancel of them; the
/// worker's heartbeat thread reads it within half a heartbeat period and sets this flag, and
/// a job received after its cancel starts with it set. A handler that passes it as the stop
/// flag of its work (adam bench suite's runs, adam optimize's restarts) returns within a
/// step of that work, so the stop does not wait for whole jobs. Jobs that ignore it (the GA's
/// evaluation chunks, short) run to the end. Never set on rank 0.
const std::atomic<bool>* job_stop();

/// The evaluation handler: decodes options and robots, evaluate_many on `threads` threads
/// (<= 0: all cores), encodes the results.
Handler evaluation_handler(int threads);

}  // namespace adam::mpi
