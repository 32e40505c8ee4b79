// adam_soak: builds, validates and briefly simulates many random robots (docs/reliability.md).
//
//   adam_soak [--robots N] [--threads T] [--steps S] [--seed S] [--max-modules M]
//             [--max-growth-mb MB] [--recheck-every K]
//
// Robot i is drawn from its own generator (seed, i), so the robots and every count below
// are the same for any number of threads. Robots come from the GA's own generator
// (random_robot with a random depth and limb count, then 0-4 mutations), the robots a long
// evolution run builds. As in the GA, an invalid draw is counted by cause and replaced by
// the next draw of the same generator, until one can be simulated, so --robots counts
// simulated robots (several times as many are built and validated):
//   built      (random_robot + mutate; more than --max-modules modules: "too large"),
//   validated  (FCL, stop at the first intersection: "self-intersection"),
//   simulated  for --steps steps of the default 0.01 s (an invalid run is counted by its
//              reason, numbers replaced by '#').
// Every --recheck-every-th robot is simulated a second time in a fresh world, which must give
// the same state hash. The run fails (exit 1) on any exception escaping the library (they
// count as crashes; a real crash kills the process and fails too), on any non-deterministic
// re-run, or when the resident memory at the end exceeds the memory after the warm-up (the
// first 5 % of the robots) by more than --max-growth-mb (not under AddressSanitizer).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "adam/genetic_operators.hpp"
#include "adam/placement.hpp"
#include "adam/rng.hpp"
#include "adam/simulation.hpp"
#include "adam/validation.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define ADAM_SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ADAM_SOAK_ASAN 1
#endif
#endif

namespace {

/// Under AddressSanitizer freed memory sits in its quarantine (256 MB), so the resident
/// size grows by design: the bound is not checked there (LeakSanitizer checks leaks instead).
#ifdef ADAM_SOAK_ASAN
constexpr bool kCheckRss = false;
#else
constexpr bool kCheckRss = true;
#endif

/// Draws per robot before giving up on it (counted; never seen with the GA's generator).
constexpr int kMaxDraws = 1000;

struct Settings {
  std::int64_t robots = 1'000'000;  ///< robots simulated
  int threads = 0;
  int steps = 10;
  std::uint64_t seed = 1;
  int max_modules = 50;
  double max_growth_mb = 16.0;
  std::int64_t recheck_every = 10'000;
};

/// Counts of one worker (summed at the end).
struct Counts {
  std::int64_t built = 0;
  std::int64_t too_large = 0;
  std::int64_t intersecting = 0;
  std::int64_t simulated = 0;
  std::int64_t sim_valid = 0;
  std::int64_t exceptions = 0;
  std::int64_t no_valid_draw = 0;
  std::int64_t rechecked = 0;
  std::int64_t nondeterministic = 0;
  std::int64_t modules = 0;
  std::int64_t max_modules = 0;
  std::int64_t steps = 0;
  std::map<std::string, std::int64_t> sim_invalid;  ///< by normalised reason
  std::vector<std::string> exception_messages;      ///< the first few

  void add(const Counts& o) {
    built += o.built;
    too_large += o.too_large;
    intersecting += o.intersecting;
    simulated += o.simulated;
    sim_valid += o.sim_valid;
    exceptions += o.exceptions;
    no_valid_draw += o.no_valid_draw;
    rechecked += o.rechecked;
    nondeterministic += o.nondeterministic;
    modules += o.modules;
    max_modules = std::max(max_modules, o.max_modules);
    steps += o.steps;
    for (const auto& [k, v] : o.sim_invalid) sim_invalid[k] += v;
    for (const auto& m : o.exception_messages)
      if (exception_messages.size() < 10) exception_messages.push_back(m);
  }
};

/// Resident set size of this process (MB), from /proc/self/status.
double rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return -1.0;
}

/// A simulation's invalid reason with every number replaced by '#', so that reasons group.
std::string normalise(const std::string& reason) {
  std::string out;
  for (std::size_t i = 0; i < reason.size();) {
    const char c = reason[i];
    const bool starts_number = (c >= '0' && c <= '9') ||
                               ((c == '-' || c == '.') && i + 1 < reason.size() && reason[i + 1] >= '0' &&
                                reason[i + 1] <= '9');
    if (!starts_number) {
      out += c;
      ++i;
      continue;
    }
    ++i;
    while (i < reason.size() && (std::strchr("0123456789.eE+-", reason[i]) != nullptr)) ++i;
    out += '#';
  }
  return out;
}

/// The next robot of a generator: the GA's random_robot with a random shape, then mutations.
adam::RobotSpec make_robot(adam::Rng& rng, int max_modules) {
  adam::OperatorOptions options;
  options.max_modules = max_modules;
  options.init.max_depth = 1 + rng.below(6);
  options.init.max_limbs = 1 + rng.below(3);
  options.mutation_rate = 0.05;
  std::uint64_t counter = 0;
  adam::RobotSpec robot = adam::random_robot(rng, options, counter);
  const int mutations = rng.below(5);
  for (int m = 0; m < mutations; ++m) adam::mutate(robot, rng, options, counter);
  return robot;
}

/// Draws until robot `index` can be simulated, then simulates it.
void soak_one(const Settings& s, std::int64_t index, adam::Validator& validator,
              const adam::SimulationOptions& sim_options, Counts& c) {
  adam::Rng rng(s.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index));
  adam::ValidationOptions first;
  first.stop_at_first = true;
  for (int attempt = 0;; ++attempt) {
    if (attempt == kMaxDraws) {
      ++c.no_valid_draw;
      return;
    }
    // Mutations may grow a robot past the gate, as in the GA, so that the gate has work.
    const adam::RobotSpec robot = make_robot(rng, 2 * s.max_modules);
    ++c.built;
    c.modules += static_cast<std::int64_t>(robot.size());
    c.max_modules = std::max<std::int64_t>(c.max_modules, static_cast<std::int64_t>(robot.size()));
    if (static_cast<int>(robot.size()) > s.max_modules) {
      ++c.too_large;
      continue;
    }
    const adam::Placement placement = adam::place(robot);
    if (!validator.validate(placement, first).valid) {
      ++c.intersecting;
      continue;
    }
    adam::Simulation sim(robot, placement, sim_options);
    const adam::SimResult r = sim.run();
    ++c.simulated;
    c.steps += r.steps;
    if (r.valid)
      ++c.sim_valid;
    else
      ++c.sim_invalid[normalise(r.reason)];
    if (s.recheck_every > 0 && index % s.recheck_every == 0) {
      ++c.rechecked;
      adam::Simulation twin(robot, placement, sim_options);
      const adam::SimResult again = twin.run();
      if (again.state_hash != r.state_hash || again.valid != r.valid || again.steps != r.steps) ++c.nondeterministic;
    }
    return;
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: adam_soak [--robots N] [--threads T] [--steps S] [--seed S] [--max-modules M]\n"
               "                 [--max-growth-mb MB] [--recheck-every K]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    if (a == "--robots") s.robots = std::atoll(v);
    else if (a == "--threads") s.threads = std::atoi(v);
    else if (a == "--steps") s.steps = std::atoi(v);
    else if (a == "--seed") s.seed = std::strtoull(v, nullptr, 10);
    else if (a == "--max-modules") s.max_modules = std::atoi(v);
    else if (a == "--max-growth-mb") s.max_growth_mb = std::atof(v);
    else if (a == "--recheck-every") s.recheck_every = std::atoll(v);
    else return usage();
  }
  if (s.robots < 1 || s.steps < 0 || s.max_modules < 1) return usage();
  const int threads = s.threads > 0 ? s.threads : std::max(1u, std::thread::hardware_concurrency());

  adam::SimulationOptions sim_options = adam::default_simulation_options();
  sim_options.time_s = s.steps * sim_options.dt_s;

  std::printf("adam_soak: %lld robots simulated, %d threads, %d steps of %g s, seed %llu, at most %d modules\n",
              static_cast<long long>(s.robots), threads, s.steps, sim_options.dt_s,
              static_cast<unsigned long long>(s.seed), s.max_modules);
  std::fflush(stdout);
  const double rss_start = rss_mb();
  const auto t0 = std::chrono::steady_clock::now();

  std::atomic<std::int64_t> next{0}, done{0};
  constexpr std::int64_t kChunk = 256;
  std::vector<Counts> counts(threads);
  std::vector<std::thread> workers;
  for (int w = 0; w < threads; ++w) {
    workers.emplace_back([&, w] {
      adam::Validator validator;
      Counts& c = counts[w];
      for (;;) {
        const std::int64_t begin = next.fetch_add(kChunk);
        if (begin >= s.robots) return;
        const std::int64_t end = std::min(s.robots, begin + kChunk);
        for (std::int64_t i = begin; i < end; ++i) {
          try {
            soak_one(s, i, validator, sim_options, c);
          } catch (const std::exception& e) {
            ++c.exceptions;
            if (c.exception_messages.size() < 10)
              c.exception_messages.push_back("robot " + std::to_string(i) + ": " + e.what());
          }
        }
        done.fetch_add(end - begin);
      }
    });
  }

  // Memory after the warm-up (5 % of the robots), and a progress line every 10 %.
  double rss_warm = -1.0;
  std::int64_t next_report = s.robots / 10;
  while (done.load() < s.robots) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::int64_t d = done.load();
    if (rss_warm < 0 && d >= s.robots / 20) rss_warm = rss_mb();
    if (d >= next_report && d < s.robots) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("  %lld robots simulated, %.0f s, RSS %.1f MB\n", static_cast<long long>(d), el, rss_mb());
      std::fflush(stdout);
      next_report += s.robots / 10;
    }
  }
  for (auto& t : workers) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rss_end = rss_mb();
  if (rss_warm < 0) rss_warm = rss_end;

  Counts total;
  for (const Counts& c : counts) total.add(c);
  const std::int64_t invalid_sim = total.simulated - total.sim_valid;
  std::printf("built %lld robots (mean %.1f modules, largest %lld), %lld validated, %lld simulated (%lld steps)\n",
              static_cast<long long>(total.built), static_cast<double>(total.modules) / total.built,
              static_cast<long long>(total.max_modules), static_cast<long long>(total.built - total.too_large),
              static_cast<long long>(total.simulated), static_cast<long long>(total.steps));
  std::printf("valid: %lld robots built, validated and simulated without a blow-up\n",
              static_cast<long long>(total.sim_valid));
  std::printf("invalid by cause:\n");
  std::printf("  %10lld  too large (more than %d modules)\n", static_cast<long long>(total.too_large), s.max_modules);
  std::printf("  %10lld  self-intersection\n", static_cast<long long>(total.intersecting));
  std::printf("  %10lld  simulation flagged invalid\n", static_cast<long long>(invalid_sim));
  if (total.no_valid_draw)
    std::printf("  %10lld  no valid draw in %d (robot skipped)\n", static_cast<long long>(total.no_valid_draw), kMaxDraws);
  for (const auto& [reason, n] : total.sim_invalid)
    std::printf("  %10lld    %s\n", static_cast<long long>(n), reason.c_str());
  std::printf("crashes (exceptions escaping the library): %lld\n", static_cast<long long>(total.exceptions));
  for (const auto& m : total.exception_messages) std::printf("  %s\n", m.c_str());
  std::printf("re-simulated for determinism: %lld, different: %lld\n", static_cast<long long>(total.rechecked),
              static_cast<long long>(total.nondeterministic));
  const double growth = rss_end - rss_warm;
  std::printf("RSS: start %.1f MB, after warm-up %.1f MB, end %.1f MB (growth %.1f MB, bound %.1f MB%s)\n",
              rss_start, rss_warm, rss_end, growth, s.max_growth_mb,
              kCheckRss ? "" : ", not checked under AddressSanitizer");
  std::printf("wall %.1f s: %.0f robots built and validated per second, %.0f simulated per second\n", wall,
              total.built / wall, total.simulated / wall);

  bool ok = true;
  if (total.simulated + total.no_valid_draw + total.exceptions != s.robots) ok = false;
  if (total.exceptions != 0) ok = false;
  if (total.nondeterministic != 0) ok = false;
  if (kCheckRss && growth > s.max_growth_mb) ok = false;
  std::printf("adam_soak: %s\n", ok ? "PASSED" : "FAILED");
  return ok ? 0 : 1;
}
