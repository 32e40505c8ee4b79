#include "adam/mpi_farm.hpp"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <condition_variable>
#include <deque>
#include <exception>
#include <iomanip>
#include <list>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "adam/evaluation.hpp"

namespace adam::mpi {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Bytes;

constexpr int kTagWork = 11;
constexpr int kTagResult = 12;
constexpr int kTagStop = 13;
constexpr int kTagHello = 14;
constexpr int kTagBye = 15;
constexpr int kTagBeat = 16;  // a worker is alive and computing
constexpr int kTagCancel = 17;  // rank 0 stops: cancel the jobs with ids up to the one sent
constexpr std::uint32_t kMagic = 0x4d414441;  // "ADAM"
constexpr std::uint32_t kVersion = 1;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Sleeps a little longer each idle poll, from 20 us up to 250 us: a waiting rank costs
/// almost no CPU (an MPI_Iprobe every 250 us; important when ranks share cores) and still
/// answers within a fraction of a millisecond (adam bench mpi measures the latency).
class Backoff {
 public:
  void idle() {
    std::this_thread::sleep_for(std::chrono::microseconds(m_us));
    m_us = std::min(m_us * 2, 250);
  }
  void reset() { m_us = 20; }

 private:
  int m_us = 20;
};

/// Receives the message that MPI_Iprobe found.
Bytes receive(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  Bytes buf(static_cast<std::size_t>(std::max(count, 0)));
  MPI_Recv(buf.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buf;
}

std::string seconds_text(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << s << " s";
  return o.str();
}

}  // namespace

// ---- Session ---------------------------------------------------------------------------

Session::Session(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
    if (provided < MPI_THREAD_SERIALIZED)
      throw std::runtime_error("this MPI library does not provide MPI_THREAD_SERIALIZED (the workers' heartbeats need it)");
  }
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &m_size);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int len = 0;
  MPI_Get_processor_name(name, &len);
  m_host.assign(name, static_cast<std::size_t>(std::max(len, 0)));
}

Session::~Session() { finish(0); }

int Session::finish(int exit_code, bool abort) {
  if (m_finished) return exit_code;
  m_finished = true;
  if (abort) {
    std::fflush(stdout);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, exit_code);
  }
  MPI_Finalize();
  return exit_code;
}

bool Session::launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

bool Session::recovery_enabled() {
  const char* v = std::getenv("OMPI_MCA_orte_enable_recovery");
  return v && (std::string(v) == "1" || std::string(v) == "true");
}

// ---- Farm ------------------------------------------------------------------------------

struct Farm::InFlight {
  std::size_t job = 0;
  std::uint64_t id = 0;
  Clock::time_point sent;
  double units = 1;
  bool to_idle = false;  // the worker had nothing else in flight
};

struct Farm::Worker {
  int rank = 0;
  std::string host = "?";
  long pid = 0;
  bool alive = true;
  bool bye = false;
  std::uint64_t cancelled_upto = 0;  // the highest job id a cancel was sent for
  Clock::time_point last_heard = Clock::now();   // any message (results, heartbeats)
  Clock::time_point last_result = Clock::now();  // the last result
  std::deque<InFlight> inflight;
};

namespace {
struct PendingSend {
  MPI_Request request = MPI_REQUEST_NULL;
  Bytes buffer;
  int rank = 0;
};
// Sends still pending at shutdown (to ranks that stopped answering) keep their buffers here:
// MPI may read them until the request completes, which for a dead rank is never.
std::list<PendingSend>& abandoned_sends() {
  static auto* list = new std::list<PendingSend>();
  return *list;
}
std::list<PendingSend> g_sends;  // in flight, tested in every poll

void test_sends() {
  for (auto it = g_sends.begin(); it != g_sends.end();) {
    int flag = 0;
    MPI_Test(&it->request, &flag, MPI_STATUS_IGNORE);
    it = flag ? g_sends.erase(it) : std::next(it);
  }
}

/// Starts a send; returns false when MPI refuses it at once.
bool start_send(int rank, int tag, Bytes buffer) {
  g_sends.push_back({MPI_REQUEST_NULL, std::move(buffer), rank});
  PendingSend& s = g_sends.back();
  const int rc = MPI_Isend(s.buffer.data(), static_cast<int>(s.buffer.size()), MPI_BYTE, rank, tag, MPI_COMM_WORLD,
                           &s.request);
  if (rc != MPI_SUCCESS) {
    g_sends.pop_back();
    return false;
  }
  return true;
}
}  // namespace

Farm::Farm(Session& session, Handlers handlers, FarmOptions options)
    : m_session(session), m_handlers(std::move(handlers)), m_options(std::move(options)) {
  if (m_options.timeout_s <= 0)
    throw std::invalid_argument("mpi timeout: expected > 0 s, got " + std::to_string(m_options.timeout_s));
  if (m_options.depth < 1) throw std::invalid_argument("mpi depth: expected >= 1, got " + std::to_string(m_options.depth));
  if (!m_handlers.count(kEvaluateKind)) m_handlers[kEvaluateKind] = evaluation_handler(m_options.local_threads);
  for (int r = 1; r < session.size(); ++r) {
    auto w = std::make_unique<Worker>();
    w->rank = r;
    m_workers.push_back(std::move(w));
  }
}

Farm::~Farm() {
  try {
    shutdown();
  } catch (...) {
  }
}

void Farm::event(const std::string& text) const {
  if (m_options.on_event) m_options.on_event(text);
  else std::fprintf(stderr, "adam mpi: %s\n", text.c_str());
}

bool Farm::usable(const Worker& w) const { return w.alive && (m_max_workers < 0 || w.rank <= m_max_workers); }

int Farm::live_workers() const {
  int n = 0;
  for (const auto& w : m_workers) n += usable(*w) ? 1 : 0;
  return n;
}

void Farm::lose(int rank, const std::string& why) {
  Worker& w = *m_workers[static_cast<std::size_t>(rank - 1)];
  if (!w.alive) return;
  w.alive = false;
  std::ostringstream o;
  o << "rank " << rank << " (host " << w.host << ", pid " << w.pid << ") " << why << "; marked lost";
  const int live = live_workers();
  if (!w.inflight.empty())
    o << ", its " << w.inflight.size() << (w.inflight.size() == 1 ? " job goes" : " jobs go") << " to "
      << (live > 0 ? std::to_string(live) + " live rank" + (live == 1 ? "" : "s") : std::string("rank 0 itself"));
  m_lost_text.push_back(o.str());
  event(o.str());
}

bool Farm::poll_one(std::vector<Bytes>& results, std::vector<char>& done, std::size_t& remaining, std::uint32_t kind,
                    const std::function<void(std::size_t, const Bytes&)>& on_result) {
  int flag = 0;
  MPI_Status st{};
  if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag) return false;
  Bytes msg = receive(st);
  const int src = st.MPI_SOURCE;
  if (src < 1 || src > static_cast<int>(m_workers.size())) return true;
  Worker& w = *m_workers[static_cast<std::size_t>(src - 1)];
  if (st.MPI_TAG == kTagHello) {
    wire::Reader r(msg);
    w.pid = static_cast<long>(r.u64());
    w.host = r.str();
    return true;
  }
  if (st.MPI_TAG == kTagBye) {
    w.bye = true;
    return true;
  }
  if (st.MPI_TAG == kTagBeat) {
    w.last_heard = Clock::now();
    return true;
  }
  if (st.MPI_TAG != kTagResult) return true;
  wire::Reader r(msg);
  if (r.u32() != kMagic) throw std::runtime_error("rank " + std::to_string(src) + " sent a message of another program");
  const std::uint64_t id = r.u64();
  const bool ok = r.u8() == 1;
  const double handler_s = r.f64();
  const Bytes payload = r.bytes();
  w.last_heard = w.last_result = Clock::now();
  auto it = std::find_if(w.inflight.begin(), w.inflight.end(), [id](const InFlight& f) { return f.id == id; });
  if (it == w.inflight.end()) return true;  // a result of an earlier call, or of a job moved away
  const InFlight f = *it;
  w.inflight.erase(it);
  if (!ok)
    throw std::runtime_error("rank " + std::to_string(src) + " (host " + w.host + "): job failed: " +
                             std::string(payload.begin(), payload.end()));
  m_stats.bytes_received += static_cast<std::int64_t>(msg.size());
  m_stats.handler_s += handler_s;
  const double rtt = seconds_since(f.sent);
  m_stats.round_trip_s += rtt;
  if (f.to_idle) {
    m_stats.idle_round_trip_s += rtt;
    m_stats.idle_handler_s += handler_s;
    m_stats.idle_units += f.units;
    ++m_stats.idle_jobs;
  }
  // Mean seconds per unit of this kind: the deadline's estimate.
  double& spu = m_seconds_per_unit[kind];
  std::int64_t& n = m_samples[kind];
  spu = (spu * static_cast<double>(n) + handler_s / std::max(f.units, 1e-9)) / static_cast<double>(n + 1);
  ++n;
  if (done[f.job]) return true;
  done[f.job] = 1;
  --remaining;
  ++m_stats.jobs;
  results[f.job] = payload;
  if (on_result) on_result(f.job, results[f.job]);
  return true;
}

std::vector<Bytes> Farm::run(std::uint32_t kind, const std::vector<Bytes>& jobs, const std::vector<double>& units_in,
                             const std::function<void(std::size_t, const Bytes&)>& on_result,
                             const std::atomic<bool>* stop) {
  const auto handler = m_handlers.find(kind);
  if (handler == m_handlers.end()) throw std::runtime_error("mpi farm: no handler for job kind " + std::to_string(kind));
  if (!units_in.empty() && units_in.size() != jobs.size())
    throw std::invalid_argument("mpi farm: units: expected " + std::to_string(jobs.size()) + " values, got " +
                                std::to_string(units_in.size()));
  const std::size_t n = jobs.size();
  std::vector<Bytes> results(n);
  std::vector<char> done(n, 0);
  std::size_t remaining = n;
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < n; ++i) pending.push_back(i);
  auto units = [&](std::size_t i) { return units_in.empty() ? 1.0 : units_in[i]; };
  auto stopping = [&] { return stop && stop->load(); };
  auto in_flight = [&] {
    std::size_t k = 0;
    for (const auto& w : m_workers) k += w->inflight.size();
    return k;
  };
  Backoff backoff;
  while (remaining > 0) {
    if (stopping() && in_flight() == 0) break;
    // Stopping: the workers cancel the jobs they have (a handler that takes job_stop() ends
    // within a step of its work), so their answers come back at once.
    if (stopping())
      for (auto& wp : m_workers) {
        Worker& w = *wp;
        if (!w.alive || w.inflight.empty() || w.inflight.back().id <= w.cancelled_upto) continue;
        w.cancelled_upto = w.inflight.back().id;
        wire::Writer c;
        c.u64(w.cancelled_upto);
        start_send(w.rank, kTagCancel, c.take());
      }
    // Hand out work.
    for (auto& wp : m_workers) {
      Worker& w = *wp;
      while (usable(w) && !stopping() && !pending.empty() && static_cast<int>(w.inflight.size()) < m_options.depth) {
        const std::size_t job = pending.front();
        pending.pop_front();
        if (done[job]) continue;
        wire::Writer msg;
        msg.u32(kMagic);
        msg.u32(kVersion);
        const std::uint64_t id = m_next_id++;
        msg.u64(id);
        msg.u32(kind);
        msg.bytes(jobs[job]);
        Bytes buf = msg.take();
        m_stats.bytes_sent += static_cast<std::int64_t>(buf.size());
        const bool idle = w.inflight.empty();
        if (idle) w.last_heard = w.last_result = Clock::now();
        w.inflight.push_back({job, id, Clock::now(), units(job), idle});
        if (!start_send(w.rank, kTagWork, std::move(buf))) {
          for (auto it = w.inflight.rbegin(); it != w.inflight.rend(); ++it) pending.push_front(it->job);
          lose(w.rank, "refused a message (MPI_Isend failed)");
          w.inflight.clear();
        }
      }
    }
    // Nobody left: rank 0 does the rest itself, one job at a time.
    if (live_workers() == 0 && in_flight() == 0) {
      while (!pending.empty() && !stopping()) {
        const std::size_t job = pending.front();
        pending.pop_front();
        if (done[job]) continue;
        try {
          results[job] = handler->second(jobs[job]);
        } catch (const std::exception& e) {
          throw std::runtime_error(std::string("rank 0: job failed: ") + e.what());
        }
        done[job] = 1;
        --remaining;
        ++m_stats.jobs;
        ++m_stats.jobs_local;
        if (on_result) on_result(job, results[job]);
      }
      if (stopping()) break;
      continue;
    }
    if (poll_one(results, done, remaining, kind, on_result)) {
      backoff.reset();
      continue;
    }
    test_sends();
    // Deadlines.
    const auto now = Clock::now();
    for (auto& wp : m_workers) {
      Worker& w = *wp;
      if (!w.alive || w.inflight.empty()) continue;
      const InFlight& oldest = w.inflight.front();
      // Silence: no result and no heartbeat (a dead, frozen or unreachable rank).
      const double silent = std::chrono::duration<double>(now - std::max(w.last_heard, oldest.sent)).count();
      // Duration: alive, but its job takes far longer than jobs of its size do (a livelock);
      // only once the kind's time per unit has been measured.
      const auto it = m_seconds_per_unit.find(kind);
      const double expected = it == m_seconds_per_unit.end() ? 0.0 : it->second * oldest.units;
      const double limit = std::max(m_options.timeout_s, m_options.timeout_factor * expected);
      const double running = std::chrono::duration<double>(now - std::max(w.last_result, oldest.sent)).count();
      std::string why;
      if (silent > m_options.timeout_s) why = "sent nothing (no result, no heartbeat) for " + seconds_text(silent);
      else if (expected > 0 && running > limit)
        why = "has run its job for " + seconds_text(running) + ", over " + seconds_text(limit) + " (" +
              seconds_text(expected) + " expected)";
      if (!why.empty()) {
        for (auto f = w.inflight.rbegin(); f != w.inflight.rend(); ++f)
          if (!done[f->job]) {
            pending.push_front(f->job);
            ++m_stats.jobs_resent;
          }
        lose(w.rank, why);
        w.inflight.clear();
      }
    }
    backoff.idle();
  }
  return results;
}

BatchEvaluator Farm::evaluator(const SimulationOptions& options) {
  return [this, options](const std::vector<RobotSpec>& robots) -> std::vector<SimResult> {
    if (robots.empty()) return {};
    const int live = live_workers();
    if (live == 0) {
      // One rank (or none left): the local farm itself, no serialisation.
      const auto t = Clock::now();
      auto out = evaluate_many(robots, options, m_options.local_threads);
      m_stats.jobs += 1;
      m_stats.jobs_local += 1;
      m_stats.handler_s += seconds_since(t);
      return out;
    }
    const std::size_t chunks = static_cast<std::size_t>(3 * live);
    const std::size_t size = std::max<std::size_t>(1, (robots.size() + chunks - 1) / chunks);
    std::vector<Bytes> jobs;
    std::vector<double> units;
    for (std::size_t i = 0; i < robots.size(); i += size) {
      const std::size_t end = std::min(robots.size(), i + size);
      jobs.push_back(wire::encode_evaluation(
          options, std::vector<RobotSpec>(robots.begin() + static_cast<std::ptrdiff_t>(i),
                                          robots.begin() + static_cast<std::ptrdiff_t>(end))));
      units.push_back(static_cast<double>(end - i));
    }
    const std::vector<Bytes> out = run(kEvaluateKind, jobs, units);
    std::vector<SimResult> results;
    results.reserve(robots.size());
    for (std::size_t j = 0; j < out.size(); ++j) {
      std::vector<SimResult> part = wire::decode_results(out[j]);
      if (part.size() != static_cast<std::size_t>(units[j]))
        throw std::runtime_error("mpi farm: a chunk of " + std::to_string(static_cast<std::size_t>(units[j])) +
                                 " robots came back with " + std::to_string(part.size()) + " results");
      for (auto& r : part) results.push_back(std::move(r));
    }
    return results;
  };
}

bool Farm::shutdown() {
  if (m_shut_down) {
    bool all = true;
    for (const auto& w : m_workers) all = all && w->bye;
    return all;
  }
  m_shut_down = true;
  for (auto& w : m_workers) start_send(w->rank, kTagStop, Bytes{0});
  // A lost rank on this host may merely be stopped (SIGSTOP, Ctrl-Z of its process): resumed,
  // it reads the stop after its job and says goodbye, so the job ends with MPI_Finalize.
  // Open MPI 4.1.4's mpirun once in about ten CI runs never ended after MPI_Abort with a
  // stopped rank even when it was resumed just before; a clean goodbye leaves it no race.
  if (!m_lost_text.empty()) signal_silent_local_ranks(SIGCONT);
  // Goodbyes: a few seconds for the live ones; a lost rank that is merely slow may still
  // answer (it reads the stop after its job), a dead or hung one never does.
  const auto t0 = Clock::now();
  const double wait_s = m_lost_text.empty() ? 30.0 : 3.0;
  Backoff backoff;
  for (;;) {
    bool all = true;
    for (const auto& w : m_workers) all = all && w->bye;
    if (all || seconds_since(t0) > wait_s) break;
    int flag = 0;
    MPI_Status st{};
    if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS && flag) {
      receive(st);
      if (st.MPI_TAG == kTagBye && st.MPI_SOURCE >= 1 && st.MPI_SOURCE <= static_cast<int>(m_workers.size()))
        m_workers[static_cast<std::size_t>(st.MPI_SOURCE - 1)]->bye = true;
      backoff.reset();
      continue;
    }
    test_sends();
    backoff.idle();
  }
  test_sends();
  abandoned_sends().splice(abandoned_sends().end(), g_sends);
  bool all = true;
  for (const auto& w : m_workers) all = all && w->bye;
  return all;
}

int Farm::signal_silent_local_ranks(int signal) {
  int n = 0;
  for (const auto& w : m_workers) {
    if (w->alive || w->bye || w->pid <= 0 || w->host != m_session.host()) continue;
    if (::kill(static_cast<pid_t>(w->pid), signal) == 0) ++n;
  }
  return n;
}

// ---- Workers ---------------------------------------------------------------------------

namespace {

std::atomic<bool> g_job_stop{false};            // the running job is cancelled (job_stop())
std::atomic<std::uint64_t> g_job_id{0};         // the id of the running job
std::atomic<std::uint64_t> g_cancelled_upto{0};  // rank 0 cancelled every job up to this id

/// A cancel from rank 0 (kTagCancel, already probed): every job up to its id is cancelled,
/// the running one included.
void take_cancel(const MPI_Status& probed) {
  const Bytes msg = receive(probed);
  try {
    wire::Reader r(msg);
    const std::uint64_t upto = r.u64();
    if (upto > g_cancelled_upto.load()) g_cancelled_upto = upto;
  } catch (const std::exception&) {
    return;  // not a cancel of this adam: ignored
  }
  if (g_job_id.load() != 0 && g_job_id.load() <= g_cancelled_upto.load()) g_job_stop = true;
}

/// While a job runs (inline, on the main thread), a thread of its own tells rank 0 about
/// every period that this rank is alive, so a long job is never taken for a dead rank. MPI
/// is initialised MPI_THREAD_SERIALIZED: the heartbeat thread calls MPI only while the main
/// thread is inside a job (which makes no MPI call), under a mutex that the main thread
/// takes to leave the job. The thread wakes once a period and is never woken by a job, so
/// a short job costs two uncontended mutex operations and no context switch.
class Heartbeat {
 public:
  explicit Heartbeat(double period_s) : m_period(period_s), m_thread([this] { loop(); }) {}
  ~Heartbeat() {
    {
      std::lock_guard<std::mutex> lock(m_mu);
      m_quit = true;
    }
    m_cv.notify_one();
    m_thread.join();
  }
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  /// Marks the main thread as inside a job for its lifetime.
  class Computing {
   public:
    explicit Computing(Heartbeat& h) : m_h(h) { m_h.set(true); }
    ~Computing() { m_h.set(false); }
    Computing(const Computing&) = delete;
    Computing& operator=(const Computing&) = delete;

   private:
    Heartbeat& m_h;
  };

 private:
  void set(bool computing) {
    std::lock_guard<std::mutex> lock(m_mu);  // waits for a heartbeat being sent
    m_computing = computing;
    if (computing) m_since = Clock::now();
  }
  void loop() {
    std::unique_lock<std::mutex> lock(m_mu);
    while (!m_quit) {
      m_cv.wait_for(lock, m_period / 2, [this] { return m_quit; });
      if (m_quit || !m_computing) continue;
      // Under the mutex, so serialised with the main thread: a cancel from rank 0 (it stops).
      int flag = 0;
      MPI_Status st{};
      if (MPI_Iprobe(0, kTagCancel, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS && flag) take_cancel(st);
      if (Clock::now() - m_since < m_period) continue;
      char b = 0;
      MPI_Send(&b, 1, MPI_BYTE, 0, kTagBeat, MPI_COMM_WORLD);  // under the mutex: serialised
      m_since = Clock::now();
    }
  }

  std::chrono::duration<double> m_period;
  std::mutex m_mu;
  std::condition_variable m_cv;
  bool m_computing = false;
  bool m_quit = false;
  Clock::time_point m_since = Clock::now();
  std::thread m_thread;  // last: starts after the members it uses
};

}  // namespace

int serve(Session& session, const Handlers& handlers, double idle_timeout_s, double heartbeat_s) {
  {
    wire::Writer hello;
    hello.u64(static_cast<std::uint64_t>(::getpid()));
    hello.str(session.host());
    Bytes b = hello.take();
    MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, kTagHello, MPI_COMM_WORLD);
  }
  Heartbeat beat(heartbeat_s);
  Backoff backoff;
  auto idle_since = Clock::now();
  for (;;) {
    int flag = 0;
    MPI_Status st{};
    if (MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS) {
      std::fprintf(stderr, "adam mpi: rank %d: cannot reach rank 0; stopping\n", session.rank());
      return 1;
    }
    if (!flag) {
      if (seconds_since(idle_since) > idle_timeout_s) {
        std::fprintf(stderr, "adam mpi: rank %d: no word from rank 0 for %.0f s; stopping\n", session.rank(),
                     idle_timeout_s);
        return 1;
      }
      backoff.idle();
      continue;
    }
    backoff.reset();
    if (st.MPI_TAG == kTagCancel) {
      take_cancel(st);
      continue;
    }
    const Bytes msg = receive(st);
    if (st.MPI_TAG == kTagStop) {
      char b = 0;
      MPI_Send(&b, 1, MPI_BYTE, 0, kTagBye, MPI_COMM_WORLD);
      return 0;
    }
    if (st.MPI_TAG != kTagWork) continue;
    wire::Writer out;
    out.u32(kMagic);
    const auto t0 = Clock::now();
    std::uint64_t id = 0;
    Bytes result;
    bool ok = true;
    try {
      wire::Reader r(msg);
      const std::uint32_t magic = r.u32(), version = r.u32();
      if (magic != kMagic || version != kVersion)
        throw std::runtime_error("message format " + std::to_string(version) + " is not this adam's (" +
                                 std::to_string(kVersion) + "): run the same adam on every rank");
      id = r.u64();
      const std::uint32_t kind = r.u32();
      const Bytes payload = r.bytes();
      const auto h = handlers.find(kind);
      if (h == handlers.end()) throw std::runtime_error("no handler for job kind " + std::to_string(kind));
      g_job_id = id;
      g_job_stop = id <= g_cancelled_upto.load();  // cancelled while it waited: ends at once
      const Heartbeat::Computing computing(beat);
      result = h->second(payload);
    } catch (const std::exception& e) {
      ok = false;
      const std::string m = e.what();
      result.assign(m.begin(), m.end());
    }
    out.u64(id);
    out.u8(ok ? 1 : 0);
    out.f64(seconds_since(t0));
    out.bytes(result);
    Bytes b = out.take();
    MPI_Request req = MPI_REQUEST_NULL;
    MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD, &req);
    const auto sent = Clock::now();
    for (;;) {
      int done = 0;
      MPI_Test(&req, &done, MPI_STATUS_IGNORE);
      if (done) break;
      if (seconds_since(sent) > idle_timeout_s) {
        std::fprintf(stderr, "adam mpi: rank %d: rank 0 took no result for %.0f s; stopping\n", session.rank(),
                     idle_timeout_s);
        std::fflush(stderr);
        std::_Exit(1);  // the send buffer may still be in use: leave without unwinding
      }
      backoff.idle();
    }
    idle_since = Clock::now();
  }
}

const std::atomic<bool>* job_stop() { return &g_job_stop; }

Handler evaluation_handler(int threads) {
  return [threads](const Bytes& in) {
    SimulationOptions options;
    std::vector<RobotSpec> robots;
    wire::decode_evaluation(in, options, robots);
    return wire::encode_results(evaluate_many(robots, options, threads));
  };
}

}  // namespace adam::mpi
