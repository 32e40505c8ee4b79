// adam bench mpi: evaluations per second over MPI at 1, 2, ... ranks in one job, the
// communication time per evaluation against the evaluation time, and the numbers of the
// scaling model of docs/mpi.md (at how many ranks rank 0 saturates).
//
//   mpirun -np 3 --oversubscribe adam bench mpi [--pop N] [--time T] [--repeats R]
//
// Rank 0 builds N valid random robots (the GA's initialisation, FCL-gated, seed 1) and
// times the farm's evaluator on them using ranks 1..k for k = 0 (rank 0 alone, the local
// farm), 1, ..., size - 1, best of R, every rank on --threads threads (default 1, so that
// ranks are comparable), checking that every rank count gives bit-identical results. Then:
//   - serialisation: encode + decode of the robots and of the results, per evaluation;
//   - transport: the latency of one job message and its answer (an echo job of the size of
//     an evaluation chunk's request, round trip minus the worker's handler time, median of
//     200), per evaluation at the chunk size the farm uses at the largest rank count;
//   - rank 0's serial cost per evaluation in a real evolution through the farm (GA,
//     bookkeeping, its share of serialisation and messaging: wall minus evaluator time,
//     plus rank 0's serialisation, which happens inside the evaluator).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "adam/evaluation.hpp"
#include "adam/evolution_run.hpp"
#include "adam/genetic_operators.hpp"
#include "adam/mpi_farm.hpp"
#include "adam/validation.hpp"
#include "adam/wire_format.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/mpi_cli.hpp"

namespace adam::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// CPU seconds of this process (all threads).
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// `r` without its wall-clock times, the only fields that may differ between runs: the
/// result's and each of its trials' (a trial's own wall time travels with it).
SimResult without_wall_times(SimResult r) {
  r.wall_time_s = 0;
  for (SimResult& t : r.trials) t = without_wall_times(std::move(t));
  return r;
}

bool same(const std::vector<SimResult>& a, const std::vector<SimResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!wire::identical(without_wall_times(a[i]), without_wall_times(b[i]))) return false;
  return true;
}

/// Serialisation per evaluation, both directions and both sides, best of 5.
struct Serialisation {
  double rank0 = 0;   ///< write the robots, read the results (s per evaluation)
  double worker = 0;  ///< parse the robots, write the results (s per evaluation)
  std::size_t request_bytes = 0, result_bytes = 0;
};

Serialisation measure_serialisation(const SimulationOptions& sim, const std::vector<RobotSpec>& robots,
                                    const std::vector<SimResult>& reference) {
  const int pop = static_cast<int>(robots.size());
  // Serialisation, per evaluation (both directions, both sides).
  double enc = 1e300, dec = 1e300, enc_r = 1e300, dec_r = 1e300;
  std::size_t request_bytes = 0, result_bytes = 0;
  for (int rep = 0; rep < 5; ++rep) {
    auto t = Clock::now();
    const wire::Bytes req = wire::encode_evaluation(sim, robots);
    enc = std::min(enc, since(t));
    SimulationOptions o;
    std::vector<RobotSpec> back;
    t = Clock::now();
    wire::decode_evaluation(req, o, back);
    dec = std::min(dec, since(t));
    t = Clock::now();
    const wire::Bytes res = wire::encode_results(reference);
    enc_r = std::min(enc_r, since(t));
    t = Clock::now();
    (void)wire::decode_results(res);
    dec_r = std::min(dec_r, since(t));
    request_bytes = req.size();
    result_bytes = res.size();
  }
  Serialisation s;
  s.rank0 = (enc + dec_r) / pop;
  s.worker = (dec + enc_r) / pop;
  s.request_bytes = request_bytes;
  s.result_bytes = result_bytes;
  return s;
}

}  // namespace

int run_bench_mpi(int argc, char** argv) {
  CLI::App app{"Evaluation over MPI: evaluations/s at 1..N ranks, communication per evaluation (docs/mpi.md).",
               "adam bench mpi"};
  int pop = 60, repeats = 3, threads = 1, generations = 5;
  double time_s = 10.0;
  app.add_option("--pop", pop, "robots per batch")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--time", time_s, "simulated seconds per evaluation")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--repeats", repeats, "timings per rank count; the best counts")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--threads", threads, "evaluation threads of every rank")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--generations", generations, "generations of the evolution that measures rank 0's serial cost")
      ->check(CLI::PositiveNumber)->capture_default_str();
  if (int rc = parse_args(app, argc, argv); rc >= 0) return rc;
  // The echo job: its answer is as long as the request says (a chunk's results).
  constexpr std::uint32_t kEchoKind = 100;
  mpi::Handlers handlers;
  handlers[kEchoKind] = [](const wire::Bytes& in) {
    wire::Reader r(in);
    return wire::Bytes(static_cast<std::size_t>(r.u64()), 0);
  };
  MpiCommand mpi("bench mpi", kDefaultMpiTimeoutS, threads);
  if (mpi.worker()) return mpi.serve(handlers);
  const int rc = guarded("bench mpi", [&] {
    const std::vector<RobotSpec> robots = valid_random_robots(pop, 1);
    std::size_t modules = 0;
    for (const RobotSpec& r : robots) modules += r.size();
    SimulationOptions sim = default_simulation_options();
    sim.time_s = time_s;
    mpi::Farm& farm = mpi.farm(handlers);
    const BatchEvaluator eval = farm.evaluator(sim);
    const int ranks = mpi.ranks();
    std::printf("adam bench mpi: %d ranks, %d robots (%.2f modules on average), %.1f s simulated each, %d thread%s "
                "per rank, best of %d; load average before: %s\n",
                ranks, pop, static_cast<double>(modules) / pop, time_s, threads, threads == 1 ? "" : "s", repeats,
                load_average().c_str());
    std::vector<SimResult> reference;
    std::vector<double> best(static_cast<std::size_t>(ranks) + 1, 1e300);
    std::vector<double> busy(best.size(), 0.0);  // of the best: evaluation seconds in handlers per robot
    std::vector<double> cpu0(best.size(), 0.0);  // of the best: rank 0's CPU seconds per wall second
    double transport_per_eval = 0, latency_per_job = 0;
    bool identical = true;
    for (int rep = 0; rep < repeats; ++rep) {
      for (int k = 1; k <= ranks; ++k) {
        farm.set_max_workers(k - 1);
        farm.reset_stats();
        const auto t0 = Clock::now();
        const double c0 = cpu_seconds();
        const std::vector<SimResult> res = eval(robots);
        const double wall = since(t0);
        const double cpu = cpu_seconds() - c0;
        if (wall < best[static_cast<std::size_t>(k)]) {
          best[static_cast<std::size_t>(k)] = wall;
          busy[static_cast<std::size_t>(k)] = farm.stats().handler_s / pop;
          cpu0[static_cast<std::size_t>(k)] = cpu / wall;
        }
        if (reference.empty()) reference = res;
        identical = identical && same(res, reference);
      }
    }
    farm.set_max_workers(-1);
    const double t_eval = best[1] / pop;  // rank 0 alone on `threads` threads
    std::printf("\n ranks  evaluations/s  speed-up  wall (s)  evaluating ms/robot  ranks evaluating  rank 0 CPU\n");
    for (int k = 1; k <= ranks; ++k) {
      const double b = busy[static_cast<std::size_t>(k)], w = best[static_cast<std::size_t>(k)];
      std::printf(" %5d  %13.1f  %7.2fx  %8.3f  %19.2f  %16.2f  %10.2f%s\n", k, pop / w, best[1] / w, w, 1e3 * b,
                  b * pop / w, cpu0[static_cast<std::size_t>(k)], k == 1 ? "   (rank 0 alone: the local farm)" : "");
    }
    std::printf(" (evaluating ms/robot: time inside evaluate_many per robot; it grows when the ranks share busy "
                "cores.\n  ranks evaluating: evaluating time / wall = how many ranks were evaluating at once;\n"
                "  rank 0 CPU: its CPU seconds per wall second, while it only waits for the workers: polling cost)\n");
    std::printf(" results identical at every rank count: %s\n", identical ? "yes" : "NO");

    const Serialisation ser = measure_serialisation(sim, robots, reference);
    const double ser_rank0 = ser.rank0, ser_worker = ser.worker;
    const std::size_t request_bytes = ser.request_bytes, result_bytes = ser.result_bytes;
    // Message latency: echo jobs of a chunk's size to rank 1, one at a time.
    const std::size_t chunk = std::max<std::size_t>(1, (robots.size() + 3 * (ranks - 1) - 1) / (3 * std::max(1, ranks - 1)));
    if (ranks > 1) {
      farm.set_max_workers(1);
      std::vector<double> lat;
      for (int i = 0; i < 200; ++i) {
        wire::Writer w;
        w.u64(result_bytes / robots.size() * chunk);
        wire::Bytes job = w.take();
        job.resize(8 + request_bytes / robots.size() * chunk);
        farm.reset_stats();
        farm.run(kEchoKind, {job});
        lat.push_back(std::max(0.0, farm.stats().round_trip_s - farm.stats().handler_s));
      }
      farm.set_max_workers(-1);
      std::sort(lat.begin(), lat.end());
      latency_per_job = lat[lat.size() / 2];
      transport_per_eval = latency_per_job / static_cast<double>(chunk);
    }
    const double comm = ser_rank0 + ser_worker + transport_per_eval;
    std::printf("\n communication per evaluation (robot %.0f B out, result %.0f B back):\n",
                static_cast<double>(request_bytes) / pop, static_cast<double>(result_bytes) / pop);
    std::printf("   serialisation, rank 0 (write robots, read results)     %9.1f us\n", 1e6 * ser_rank0);
    std::printf("   serialisation, worker (parse robots, write results)    %9.1f us\n", 1e6 * ser_worker);
    if (ranks > 1)
      std::printf("   transport: %.3f ms a job of %zu robots (median of 200)     %9.1f us\n", 1e3 * latency_per_job,
                  chunk, 1e6 * transport_per_eval);
    std::printf("   total                                                  %9.1f us\n", 1e6 * comm);
    std::printf("   evaluation time (rank 0 alone, %d thread%s)              %9.1f us\n", threads,
                threads == 1 ? "" : "s", 1e6 * t_eval);
    std::printf("   communication / evaluation                             %9.4f\n", comm / t_eval);

    // Rank 0's serial cost in a real evolution through the farm.
    RunSettings s;
    s.ga.population_size = pop;
    s.simulation = sim;
    s.generations = generations;
    s.seed = 1;
    s.threads = threads;
    RunControl c;
    c.evaluator = eval;
    c.out_dir = (std::filesystem::temp_directory_path() / ("adam_bench_mpi_" + std::to_string(::getpid()))).string();
    const RunResult r = run_evolution(s, c);
    std::error_code ec;
    std::filesystem::remove_all(c.out_dir, ec);
    const double evals = static_cast<double>(r.population.evaluations);
    const double ga = (r.wall_s - r.sim_wall_s) / evals;
    const double per_gen = (evals - pop) / generations;  // evaluated per generation (the batch)
    const double c0 = ga + ser_rank0;
    std::printf("\n rank 0's serial cost per evaluation (evolution: population %d, %d generations, %.0f evaluations, "
                "%d ranks):\n",
                pop, generations, evals, ranks);
    std::printf("   GA, log, checkpoint, best files (wall - evaluator)      %9.1f us\n", 1e6 * ga);
    std::printf("   + rank 0's serialisation = c0                          %9.1f us\n", 1e6 * c0);
    std::printf("   robots evaluated per generation (the batch B)          %9.1f\n", per_gen);
    std::printf("   model (docs/mpi.md): rank 0 saturates at about 1 + t_eval / c0 = %.0f ranks; a generation's batch "
                "keeps at most B = %.0f workers busy\n",
                1.0 + t_eval / c0, per_gen);
    std::printf(" load average after: %s (2 cores; see docs/mpi.md before quoting speed-ups)\n", load_average().c_str());
    return identical ? kExitOk : kExitFailure;
  });
  return mpi.finish(rc);
}

}  // namespace adam::cli
