// adam evolve: the tree GA co-evolves bodies and controllers (seed chapter 4, issue 5).
//
//   adam evolve [--pop N] [--mut R] [--generations G] [--seed S] [--threads T] [--replace K]
//               [--invalid random|retry] [--fitness NAME] [--time T] [--from FILE]
//               [--range NAME=LO:HI]... [--evolve LIST] [--refine ALGO [--refine-evals N] [--refine-every G]
//               [--refine-top K] [--refine-params LIST]] [--out DIR [--force]] [--quiet | --progress]
//   adam evolve --resume DIR [--generations G] [--threads T]
// The seed's -pop N and -mut R work as aliases of --pop and --mut.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "adam/evolution_run.hpp"
#include "adam/fitness.hpp"
#include "adam/script.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"
#include "cli/mpi_cli.hpp"

namespace adam::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int sig) {
  if (g_stop.exchange(true)) {  // a second signal: stop now
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  const char msg[] = "\nadam evolve: stopping after this generation (checkpoint follows); signal again to abort\n";
  [[maybe_unused]] ssize_t w = ::write(2, msg, sizeof msg - 1);
}

/// Installs the stop handler for SIGINT and SIGTERM for the lifetime of the object.
class StopSignals {
 public:
  StopSignals() {
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &m_old_int);
    sigaction(SIGTERM, &sa, &m_old_term);
  }
  ~StopSignals() {
    sigaction(SIGINT, &m_old_int, nullptr);
    sigaction(SIGTERM, &m_old_term, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction m_old_int {};
  struct sigaction m_old_term {};
};

std::string duration_text(double s) {
  std::ostringstream o;
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60) o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else o << t << "s";
  return o.str();
}

/// The seed's single-dash -pop / -mut become --pop / --mut.
std::vector<std::string> translate_aliases(int argc, char** argv) {
  std::vector<std::string> out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    out.push_back(a == "-pop" ? "--pop" : a == "-mut" ? "--mut" : a);
  }
  return out;
}

}  // namespace

int run_evolve(int argc, char** argv) {
  CLI::App app{"Co-evolve the bodies and controllers of modular robots with the tree GA (seed chapter 4).",
               "adam evolve"};
  RunSettings s;
  std::string out, resume, from, evolve, invalid = "random";
  bool force = false, quiet = false, progress = false, no_report = false;
  std::int64_t generations = s.generations;
  int threads = 0;
  std::string fitness_help = "fitness function:";
  for (const FitnessFunction& f : fitness_functions()) fitness_help += std::string("\n  ") + f.name + ": " + f.description;
  app.add_option("--pop", s.ga.population_size, "population size N (the seed's -pop)")->check(CLI::Range(2, 1000000))->capture_default_str();
  app.add_option("--mut", s.ga.operators.mutation_rate, "mutation rate: chance of each value and face mutating (the seed's -mut)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  auto* gen_opt = app.add_option("--generations", generations, "generations after the initial population (with --resume: in all)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--seed", s.seed, "random seed; the same seed gives the same run")->capture_default_str();
  auto* threads_opt = app.add_option("--threads", threads, "evaluation workers (0: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--replace", s.ga.replace, "children per generation k (0: N/10, at least 1)")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--invalid", invalid, "an invalid new robot is replaced by a random one (random, the seed's) or made again (retry)")
      ->check(CLI::IsMember({"random", "retry"}))->capture_default_str();
  app.add_option("--fitness", s.fitness, fitness_help)->capture_default_str();
  SimulationFlags sim_flags;
  add_simulation_options(app, s.simulation, sim_flags);
  sim_flags.time->check(CLI::PositiveNumber);
  app.add_option("--max-modules", s.ga.operators.max_modules, "largest robot mutation and crossover may make")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--frequency", s.ga.operators.init.frequency_hz, "the one oscillation frequency of initial powered hinges (Hz)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  std::vector<std::string> ranges;
  std::string range_help = "range a gene is drawn from by initialisation and mutation, NAME=LO:HI (repeatable; initial "
                           "frequencies are --frequency and initial phases multiples of 30 degrees); defaults:";
  for (const GeneRangeInfo& g : gene_range_table()) {
    const Interval& r = s.ga.operators.ranges.*(g.field);
    range_help += std::string("\n  ") + g.name + "=" + format_number(r.lo) + ":" + format_number(r.hi) + " " + g.unit;
  }
  app.add_option("--range", ranges, range_help);
  app.add_option("--from", from, "seed the population with this script's robot and its mutants");
  app.add_option("--evolve", evolve,
                 "freeze the structure (needs --from) and evolve only these parameters: comma-separated list of "
                 "init_angle, powered, stops, fmax, amplitude, frequency, phase, soft, spring, damping");
  app.add_option("--refine", s.refine.algorithm,
                 "memetic: refine the best robots' hinge parameters with this NLopt algorithm every --refine-every "
                 "generations and write them back (see adam optimize --list-algorithms)");
  app.add_option("--refine-evals", s.refine.evals, "simulations per refined robot")
      ->check(CLI::Range(1, 100000000))->capture_default_str();
  app.add_option("--refine-every", s.refine.every, "refine after every G-th generation")
      ->check(CLI::Range(1, 100000000))->capture_default_str();
  app.add_option("--refine-top", s.refine.top, "how many of the fittest robots are refined")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  app.add_option("--refine-params", s.refine.params,
                 "parameters refined: comma-separated phase, amplitude, frequency, initAngle, loStop, hiStop, fmax")
      ->capture_default_str();
  app.add_option("--out", out, "output folder (settings.json, log.csv, best.adam, checkpoint.json, population/)");
  app.add_flag("--force", force, "replace the run in an existing --out folder");
  app.add_option("--resume", resume, "continue the run in this folder (bit-identical to an uninterrupted run)");
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_flag("--no-report", no_report, "do not write OUT/report.html");
  app.add_flag("--progress", progress, "a progress line even when stderr is not a terminal");
  MpiOptions mpi_options;  // evaluation over MPI (docs/mpi.md): mpirun -np N adam evolve --mpi ...
  mpi_options.add_to(app, "rank 0 runs the GA, the other MPI ranks evaluate", "its work moves");

  std::vector<std::string> args = translate_aliases(argc, argv);
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  if (int rc = parse_args(app, static_cast<int>(cargv.size()), cargv.data()); rc >= 0) return rc;

  if (!resume.empty()) {
    for (const CLI::Option* o : app.get_options()) {
      const std::string name = o->get_name();
      if (o->count() == 0 || o == gen_opt || o == threads_opt || name == "--resume" || name == "--quiet" ||
          name == "--progress" || name == "--no-report" || name == "--mpi" || name == "--mpi-timeout")
        continue;
      std::cerr << "adam evolve: " << name << " cannot be combined with --resume (a run keeps its settings; "
                << "--resume takes --generations and --threads)\n";
      return kExitUsage;
    }
  }

  if (resume.empty()) {
    try {
      finish_simulation_options(s.simulation, sim_flags, app);
    } catch (const std::invalid_argument& e) {
      std::cerr << "adam evolve: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  if (mpi_options.refuse_without_flag("evolve")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  if (mpi_options.enabled) {
    mpi = std::make_unique<MpiCommand>("evolve", mpi_options.timeout_s, threads);
    if (mpi->worker()) return mpi->serve();
  }
  const int rc = guarded("evolve", [&] {
    const bool tty = ::isatty(2) != 0;
    const bool show = progress || (!quiet && tty);
    RunControl control;
    control.out_dir = out;
    control.force = force;
    control.stop = &g_stop;
    if (mpi) control.evaluator = mpi->farm().evaluator(resume.empty() ? s.simulation : recorded_simulation(resume));
    // The progress line, and OUT/report.html refreshed at most every 10 s of wall time (and
    // at the last generation): the report simulates the best robot and describes every
    // individual, which would cost too much at every generation of a small population.
    const std::string report_dir = resume.empty() ? out : resume;
    auto last_report = std::chrono::steady_clock::now() - std::chrono::hours(1);
    bool report_failed = false;
    control.on_generation = [&, tty](const ProgressReport& p) {
      if (show) {
        std::ostringstream line;
        line << "gen " << p.stats.generation << "/" << p.target_generations << "  best " << std::setprecision(4)
             << p.stats.best << "  mean " << p.stats.mean << "  " << std::fixed << std::setprecision(1)
             << p.evals_per_s << " evals/s  ETA " << duration_text(p.eta_s) << (p.improved ? "  *" : "");
        if (tty) std::cerr << "\r\033[K" << line.str() << std::flush;
        else std::cerr << line.str() << "\n";
      }
      const bool last = p.stats.generation >= p.target_generations;
      const auto now = std::chrono::steady_clock::now();
      if (report_dir.empty() || no_report || report_failed || (!last && now - last_report < std::chrono::seconds(10)))
        return;
      last_report = now;
      try {
        EvolutionReportOptions ro;
        ro.running = !last;
        write_evolution_report(report_dir, ro);
      } catch (const std::exception& e) {
        report_failed = true;  // the run goes on; the report is a view, not data
        std::cerr << "\nadam evolve: report.html not written (" << e.what() << "); the run goes on\n";
      }
    };
    StopSignals signals;
    if (mpi && !(resume.empty() ? out : resume).empty())
      mpi->note_on_sigterm("adam evolve --mpi: rank 0 got SIGTERM (mpirun ends the whole job when a rank dies, and on "
                           "Ctrl-C). The checkpoint of the last completed generation is intact; continue with: adam "
                           "evolve --resume " + (resume.empty() ? out : resume) + " (with --mpi under mpirun, or alone)");
    RunResult r;
    std::string dir = out;
    if (!resume.empty()) {
      dir = resume;
      r = resume_evolution(resume, gen_opt->count() ? std::optional<std::int64_t>(generations) : std::nullopt,
                           threads_opt->count() ? std::optional<int>(threads) : std::nullopt, control);
    } else {
      s.generations = generations;
      s.threads = threads;
      s.ga.invalid = parse_invalid_policy(invalid);
      for (const std::string& r : ranges) set_gene_range(s.ga.operators.ranges, r);
      find_fitness(s.fitness);
      for (const CLI::Option* o : app.get_options())
        if (o->count() && o->get_name().rfind("--refine-", 0) == 0 && !s.refine.enabled())
          throw std::invalid_argument(o->get_name() + " needs --refine ALGO");
      if (!evolve.empty()) {
        s.ga.operators.mask = GeneMask::parameters_only(evolve);
        if (from.empty()) throw std::invalid_argument("--evolve freezes the structure of a robot: give it with --from FILE");
      }
      if (!from.empty()) {
        s.ga.seed_robot = expand(load_script(from, false));
        s.from_file = from;
      }
      r = run_evolution(s, control);
    }
    if (show && tty) std::cerr << "\n";
    const Population& pop = r.population;
    if (pop.best_generation < 0) {
      std::cerr << "adam evolve: no robot of the run was valid\n";
      return kExitFailure;
    }
    std::cout << "best fitness " << format_number(pop.best.fitness) << " (generation " << pop.best_generation
              << ", " << pop.evaluations << " evaluations, " << std::fixed << std::setprecision(1)
              << r.total_wall_s << " s)\n";
    if (!dir.empty()) {
      std::cout << "best robot: " << dir << "/best.adam\n"
                << "report: " << dir << "/report.html\n"
                << "simulate it: " << simulate_command(r.settings, dir + "/best.adam") << " [--record run.json]\n";
    } else {
      std::cout << write_robot(pop.best.robot);
    }
    if (r.interrupted)
      std::cerr << "adam evolve: interrupted after generation " << pop.generation
                << (dir.empty() ? std::string() : "; continue with: adam evolve --resume " + dir) << "\n";
    return kExitOk;
  });
  return mpi ? mpi->finish(rc) : rc;
}

}  // namespace adam::cli
