// adam evolve: the tree GA co-evolves bodies and controllers (seed chapter 4, issue 5).
//
//   adam evolve [--algorithm ga|random|map-elites] [--evals N] [--archive grid|cvt] [--features LIST]
//               [--bins LIST] [--cells K] [--pop N] [--mut R] [--generations G] [--seed S] [--threads T] [--replace K]
//               [--invalid random|retry] [--fitness NAME] [--time T] [--from FILE]
//               [--range NAME=LO:HI]... [--evolve LIST] [--refine ALGO [--refine-evals N] [--refine-every G]
//               [--refine-top K] [--refine-params LIST]] [--out DIR [--force]] [--quiet | --progress]
//   adam evolve --resume DIR [--generations G] [--threads T]
// The seed's -pop N and -mut R work as aliases of --pop and --mut.

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "adam/evolution_run.hpp"
#include "adam/evolve_settings.hpp"
#include "adam/fidelity.hpp"
#include "adam/fitness.hpp"
#include "adam/morphology.hpp"
#include "adam/progress_line.hpp"
#include "adam/script.hpp"
#include "adam/viewer.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/sim_options.hpp"
#include "cli/mpi_cli.hpp"
#include <nlohmann/json.hpp>

namespace adam::cli {
namespace {

std::atomic<bool> g_stop{false};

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

/// CLI11's check of a range that adam.evolve checks too (evolve_bounds).
template <class T>
CLI::Validator within(OptionBounds<T> b) {
  return CLI::Range(b.lo, b.hi);
}

/// The command line of adam evolve: a new run's settings, or the folder to resume, and how
/// to drive and report it.
struct EvolveFlags {
  RunSettings s;
  EvolveChoices c;  ///< the options complete_run_settings turns into s (--generations, --archive, ...)
  std::string out, resume, from;
  bool force = false, quiet = false, progress = false, no_report = false, json = false;
  SimulationFlags sim_flags;
  MpiOptions mpi_options;  // evaluation over MPI (docs/mpi.md): mpirun -np N adam evolve --mpi ...
  CLI::Option* gen_opt = nullptr;
  CLI::Option* evals_opt = nullptr;
  CLI::Option* threads_opt = nullptr;
  CLI::Option* fitness_opt = nullptr;
  bool out_given = false;

  /// The folder the run is in: --resume's, else --out's.
  const std::string& dir() const { return resume.empty() ? out : resume; }
};

/// Population, operators, algorithm, archive, budget and fitness.
void add_search_options(CLI::App& app, EvolveFlags& f) {
  RunSettings& s = f.s;
  std::string fitness_help = "fitness function:";
  for (const FitnessFunction& ff : fitness_functions()) fitness_help += std::string("\n  ") + ff.name + ": " + ff.description;
  app.add_option("--pop", s.ga.population_size, "population size N (the seed's -pop)")->check(within(evolve_bounds::pop))->capture_default_str();
  app.add_option("--mut", s.ga.operators.mutation_rate, "mutation rate: chance of each value and face mutating (the seed's -mut)")
      ->check(within(evolve_bounds::mut))->capture_default_str();
  f.gen_opt = app.add_option("--generations", f.c.generations, "generations after the initial population (with --resume: in all)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--algorithm", s.search.algorithm,
                 "search algorithm: ga (the tree GA; --mutate all --invalid random make it the seed's), random (random "
                 "sampling: the baseline), map-elites "
                 "(an archive of the best robot of each morphology) or afpo (age-fitness Pareto optimisation); "
                 "docs/quality-diversity.md")
      ->check(CLI::IsMember(search_algorithm_names()))->capture_default_str();
  f.evals_opt = app.add_option("--evals", s.max_evaluations,
                               "budget: stop after this many evaluations, never more (compare algorithms at equal "
                               "cost); without --generations the budget alone ends the run")
                    ->check(within(evolve_bounds::evals));
  app.add_option("--archive", f.c.archive,
                 "the quality-diversity archive every algorithm fills: grid (bins per feature) or cvt (--cells "
                 "centroids)")
      ->check(CLI::IsMember({"grid", "cvt"}))->capture_default_str();
  std::string feature_help = "morphology features of the archive, comma-separated (default modules,limbs):";
  for (const MorphologyFeatureInfo& m : morphology_feature_table()) feature_help += std::string("\n  ") + m.name + ": " + m.description;
  app.add_option("--features", f.c.features, feature_help);
  app.add_option("--bins", f.c.bins, "grid: bins per feature, comma-separated (default: each feature's own)");
  app.add_option("--cells", s.archive.cells, "cvt: number of cells")->check(within(evolve_bounds::cells))->capture_default_str();
  app.add_option("--crossover-rate", s.search.crossover_rate, "map-elites, afpo: chance a child crosses two parents")
      ->check(within(evolve_bounds::crossover_rate))->capture_default_str();
  app.add_option("--selection", s.search.selection,
                 "map-elites: parents drawn from the archive uniformly, by curiosity (elites whose children "
                 "entered the archive more often) or by rank (in proportion to the square of the elite's fitness rank)")
      ->check(CLI::IsMember(selection_names()))->capture_default_str();
  app.add_option("--emitters", s.search.emitters,
                 "map-elites: 0, or K improvement emitters: the children split among K parents, each kept while "
                 "its children enter the archive (docs/quality-diversity.md)")
      ->check(within(evolve_bounds::emitters))->capture_default_str();
  app.add_option("--qd-offset", s.archive.qd_offset,
                 "subtracted from each elite's fitness in the QD-score (0 suits distance and efficiency, which are "
                 "never negative)")
      ->capture_default_str();
  app.add_option("--seed", s.seed, "random seed; the same seed gives the same run")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  f.threads_opt = app.add_option("--threads", f.c.threads, "evaluation workers (0: all cores); results do not depend on it")
      ->check(within(evolve_bounds::threads))->capture_default_str();
  app.add_option("--replace", s.ga.replace, "children per generation k (0: N/10, at least 1)")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--invalid", f.c.invalid, "an invalid new robot is made again (retry) or replaced by a random one (random, the seed's)")
      ->check(CLI::IsMember({"random", "retry"}))->capture_default_str();
  app.add_option("--mutate", f.c.mutate,
                 "what mutation reaches each generation: children (only the new children; their parents survive "
                 "unchanged) or all (every robot but the elite, the seed's)")
      ->check(CLI::IsMember({"all", "children"}))->capture_default_str();
  f.fitness_opt = app.add_option("--fitness", s.fitness, fitness_help + "\n(with --target the default is progress)")
                      ->capture_default_str();
}

/// The simulation, the initial robots, their genes and the memetic refinement.
void add_robot_options(CLI::App& app, EvolveFlags& f) {
  RunSettings& s = f.s;
  add_simulation_options(app, s.simulation, f.sim_flags);
  f.sim_flags.time->check(CLI::PositiveNumber);
  app.add_option("--max-modules", s.ga.operators.max_modules, "largest robot mutation and crossover may make")
      ->check(within(evolve_bounds::max_modules))->capture_default_str();
  app.add_option("--controller", f.c.controller,
                 "controller of the random initial robots: sine (the seed's, the default), cpg or neural; their "
                 "powered hinges draw the controller's genes, which mutate and cross over with them "
                 "(docs/controllers.md). A --from robot keeps the CONTROLLER of its script")
      ->check(CLI::IsMember({"sine", "cpg", "neural"}));
  app.add_option("--frequency", s.ga.operators.init.frequency_hz, "the one oscillation frequency of initial powered hinges (Hz)")
      ->check(within(evolve_bounds::frequency))->capture_default_str();
  std::string range_help = "range a gene is drawn from by initialisation and mutation, NAME=LO:HI (repeatable; initial "
                           "frequencies are --frequency and initial phases multiples of 30 degrees); defaults:";
  range_help += gene_ranges_help(s.ga.operators.ranges);  // every GA row of kGenes (genes.hpp)
  app.add_option("--range", f.c.ranges, range_help);
  app.add_option("--from", f.from, "seed the population with this script's robot and its mutants");
  app.add_option("--evolve", f.c.evolve,
                 "freeze the structure (needs --from) and evolve only these parameters: comma-separated list of "
                 "init_angle, powered, stops, fmax, amplitude, frequency, phase, soft, spring, damping");
  app.add_option("--refine", s.refine.algorithm,
                 "memetic: refine the best robots' hinge parameters with this NLopt algorithm every --refine-every "
                 "generations and write them back (see adam optimize --list-algorithms)");
  app.add_option("--refine-evals", s.refine.evals, "simulations per refined robot")
      ->check(within(evolve_bounds::refine_evals))->capture_default_str();
  app.add_option("--refine-every", s.refine.every, "refine after every G-th generation")
      ->check(within(evolve_bounds::refine_every))->capture_default_str();
  app.add_option("--refine-top", s.refine.top, "how many of the fittest robots are refined")
      ->check(within(evolve_bounds::refine_top))->capture_default_str();
  app.add_option("--refine-params", s.refine.params,
                 "parameters refined, comma-separated, as adam optimize --params (bounds in its --help): " +
                     tuned_param_names() + " (initAngle, loStop, hiStop: aliases)")
      ->capture_default_str();
}

/// The output folder, resuming, what is printed, and MPI.
void add_output_options(CLI::App& app, EvolveFlags& f) {
  app.add_option("--out,-o", f.out,
                 "output folder (settings.json, log.csv, best.adam, checkpoint.json, population/); default: a new "
                 "folder runs/evolve-DATE-TIME");
  app.add_flag("--force", f.force, "replace the run in an existing --out folder");
  app.add_option("--resume", f.resume, "continue the run in this folder (bit-identical to an uninterrupted run)");
  auto* quiet_flag = app.add_flag("--quiet", f.quiet, "no progress line");
  app.add_flag("--no-report", f.no_report, "do not write OUT/report.html");
  app.add_flag("--progress", f.progress, "a progress line even when stderr is not a terminal")->excludes(quiet_flag);
  app.add_flag("--json", f.json, "print the final summary as one JSON object on standard output");
  f.mpi_options.add_to(app, "rank 0 runs the GA, the other MPI ranks evaluate", "its work moves");
}

/// With --resume: the usage error of an option a run cannot change, "" when there is none.
std::string resume_conflict(const CLI::App& app, const EvolveFlags& f) {
  for (const CLI::Option* o : app.get_options()) {
    const std::string name = o->get_name();
    if (o->count() == 0 || o == f.gen_opt || o == f.threads_opt || o == f.evals_opt || name == "--resume" ||
        name == "--quiet" || name == "--progress" || name == "--no-report" || name == "--mpi" ||
        name == "--mpi-timeout" || name == "--json")
      continue;
    return "adam evolve: " + name + " cannot be combined with --resume (a run keeps its settings; "
           "--resume takes --generations, --evals and --threads)";
  }
  return {};
}

/// The settings of a new run from the flags given beside them (f.s holds the options' own
/// values): complete_run_settings, shared with adam.evolve. Throws std::invalid_argument for
/// a combination that makes no run.
void complete_new_run(EvolveFlags& f, const CLI::App& app) {
  EvolveChoices& c = f.c;
  if (!f.from.empty()) {
    c.from_file = valid_utf8(f.from);  // settings.json is JSON; a file name is bytes
    c.seed_robot = [&f] { return expand(load_script(f.from, false)); };
  }
  for (const CLI::Option* o : app.get_options())
    if (o->count()) c.given.insert(o->get_name());
  complete_run_settings(f.s, c);
}

/// What the run shows while it goes on: the progress line, and OUT/report.html refreshed at
/// most every 10 s of wall time (and at the last generation): the report simulates the best
/// robot and describes every individual, which would cost too much at every generation of a
/// small population.
class RunView {
 public:
  explicit RunView(const EvolveFlags& f)
      : m_flags(f),
        m_show(f.progress || (!f.quiet && m_line.tty())),
        m_unit(fitness_unit()) {}

  void on_generation(const ProgressReport& p) {
    if (m_show) {
      std::ostringstream line;
      line << "gen " << p.stats.generation;
      if (p.target_generations < std::numeric_limits<std::int64_t>::max()) line << "/" << p.target_generations;
      if (p.max_evaluations > 0) line << "  evals " << p.stats.evaluations << "/" << p.max_evaluations;
      line << "  best " << std::setprecision(4) << p.stats.best << " " << m_unit << "  mean " << p.stats.mean
           << " " << m_unit << "  cells "
           << std::setprecision(3) << 100 * p.stats.coverage << "%  " << std::fixed << std::setprecision(1)
           << p.evals_per_s << " evals/s  ETA " << duration_text(p.eta_s) << (p.improved ? "  *" : "");
      m_line.update(line.str());
    }
    // While the run goes on; the final page is written after it, when fidelity.json and the
    // archive are there (a page written at the last generation showed the previous
    // champion's fidelity after a resume).
    const auto now = std::chrono::steady_clock::now();
    if (m_flags.dir().empty() || m_flags.no_report || m_report_failed || now - m_last_report < std::chrono::seconds(10))
      return;
    m_last_report = now;
    try {
      EvolutionReportOptions ro;
      ro.running = true;
      ro.fitness_unit = fitness_unit();
      write_evolution_report(m_flags.dir(), ro);
    } catch (const std::exception& e) {
      m_report_failed = true;  // the run goes on; the report is a view, not data
      m_line.end();
      std::cerr << "adam evolve: report.html not written (" << e.what() << "); the run goes on\n";
    }
  }

  /// After the run: the progress line ends, and the final report is written unless the run
  /// was interrupted (or a refresh failed).
  void finish(const std::string& dir, const RunResult& r) {
    m_line.end();
    if (dir.empty() || m_flags.no_report || m_report_failed || r.interrupted) return;
    try {
      write_finished_evolution_report(dir, find_fitness(r.settings.fitness).unit);
    } catch (const std::exception& e) {
      std::cerr << "adam evolve: report.html not written (" << e.what() << ")\n";
    }
  }

 private:
  /// The unit of the run's fitness (read when asked: a new run's settings are completed
  /// after the view is made).
  std::string fitness_unit() const {
    return m_flags.resume.empty() ? find_fitness(m_flags.s.fitness).unit : recorded_fitness_unit(m_flags.resume);
  }

  const EvolveFlags& m_flags;
  ProgressLine m_line;
  bool m_show;
  std::string m_unit;  // of the progress line: the unit when the run starts
  std::chrono::steady_clock::time_point m_last_report = std::chrono::steady_clock::now() - std::chrono::hours(1);
  bool m_report_failed = false;
};

/// Resumes the run of --resume, or completes the new run's settings and starts it.
RunResult run_or_resume(EvolveFlags& f, const CLI::App& app, const RunControl& control) {
  if (!f.resume.empty()) {
    if (resume_restarts(f.resume))
      std::cerr << "adam evolve: " << f.resume << " has no checkpoint (the run stopped before its initial population "
                << "was complete): starting it again from generation 0 with its recorded settings\n";
    return resume_evolution(f.resume, f.gen_opt->count() ? std::optional<std::int64_t>(f.c.generations) : std::nullopt,
                            f.threads_opt->count() ? std::optional<int>(f.c.threads) : std::nullopt, control,
                            f.evals_opt->count() ? std::optional<std::int64_t>(f.s.max_evaluations) : std::nullopt);
  }
  complete_new_run(f, app);
  if (!f.out_given) std::cerr << "adam evolve: no --out given; the run goes to " << f.out << "\n";
  return run_evolution(f.s, control);
}

void print_text_summary(const RunResult& r, const EvolutionSummary& m) {
  const Population& pop = r.population;
  const std::string& dir = m.dir;
  std::cout << "best fitness " << sig(pop.best.fitness, 4) << " " << m.unit << " (" << r.settings.fitness
            << ", generation " << pop.best_generation
            << ", " << pop.evaluations << " evaluation" << (pop.evaluations == 1 ? "" : "s") << ", "
            << std::fixed << std::setprecision(1) << r.total_wall_s << " s)\n";
  std::cout.unsetf(std::ios::floatfield);
  if (!std::isnan(m.held))
    std::cout << "held-out median " << sig(m.held, 4) << " " << m.unit << " (the best robot on " << kHeldOutTrials << " trials it was not "
              << "selected on)\n";
  if (!r.interrupted && !r.rows.empty())
    std::cout << "archive: " << pop.archive.size() << " cells filled (" << sig(100 * r.rows.back().coverage, 3)
              << " %), QD-score " << sig(r.rows.back().qd_score, 4) << " training, " << sig(r.qd_score_held_out, 4)
              << " held-out: " << dir << "/archive.csv\n";
  if (m.fidelity.is_object())
    std::cout << "fidelity: " << (m.fidelity["trustworthy"].get<bool>() ? "trustworthy" : "NOT trustworthy") << " ("
              << dir << "/fidelity.json; the same check: adam fidelity " << dir << "/best.adam)\n";
  std::cout << "best robot: " << dir << "/best.adam\n"
            << "report: " << dir << "/report.html\n"
            << "simulate it: " << m.simulate_it << "\n";
}

/// Reports the run in `dir` (notes on stderr, the summary on stdout); returns the exit code.
int report_run(const EvolveFlags& f, const std::string& dir, const RunResult& r) {
  const Population& pop = r.population;
  if (r.complete_already) {
    std::cerr << "adam evolve: " << dir << " is complete: it ran " << pop.generation << " generation"
              << (pop.generation == 1 ? "" : "s")
              << (f.gen_opt->count() ? " (--generations " + std::to_string(f.c.generations) + " is not above that)" : std::string())
              << " and " << pop.evaluations << " evaluations; nothing to do. A larger --generations (or, for a "
              << "run with a budget, --evals) continues it, e.g. adam evolve --resume " << dir << " --generations "
              << pop.generation + 100 << "\n";
  }
  if (pop.best_generation < 0) {
    return report_error(f.json, "adam evolve: no robot of the run was valid", r.interrupted ? kExitInterrupted : kExitFailure);
  }
  const EvolutionSummary m = summarize_evolution(dir, r);
  if (m.fidelity.is_object() && !m.fidelity["trustworthy"].get<bool>()) {
    std::cerr << "adam evolve: the champion FAILED its fidelity check (NOT trustworthy):";
    for (const auto& reason : m.fidelity["reasons"]) std::cerr << "\n  - " << reason.get<std::string>();
    std::cerr << "\n  the same check: adam fidelity " << dir << "/best.adam (its protocol is recorded in the file)\n";
  }
  if (f.json) print_json(evolution_summary_json(r, m));
  else print_text_summary(r, m);
  if (r.interrupted) {
    std::cerr << "adam evolve: interrupted after generation " << pop.generation;
    if (r.settings.generations < std::numeric_limits<std::int64_t>::max()) std::cerr << " of " << r.settings.generations;
    if (r.settings.max_evaluations > 0)
      std::cerr << " (" << pop.evaluations << " of " << r.settings.max_evaluations << " evaluations)";
    std::cerr << "; the checkpoint is saved; continue with: adam evolve --resume " << dir << "\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

/// Runs (or resumes) the evolution and reports it.
int evolve(EvolveFlags& f, const CLI::App& app, MpiCommand* mpi) {
  RunControl control;
  control.out_dir = f.out;
  control.force = f.force;
  control.stop = &g_stop;
  if (mpi) control.evaluator = mpi->farm().evaluator(f.resume.empty() ? f.s.simulation : recorded_simulation(f.resume));
  RunView view(f);
  control.on_generation = [&view](const ProgressReport& p) { view.on_generation(p); };
  StopOnSignals signals(g_stop, "adam evolve: stopping after this generation (checkpoint follows); signal again to abort");
  if (mpi && !f.dir().empty())
    mpi->note_on_sigterm("adam evolve --mpi: rank 0 got SIGTERM (mpirun ends the whole job when a rank dies, and on "
                         "Ctrl-C). The checkpoint of the last completed generation is intact; continue with: adam "
                         "evolve --resume " + f.dir() + " (with --mpi under mpirun, or alone)");
  const RunResult r = run_or_resume(f, app, control);
  const std::string dir = f.dir();
  view.finish(dir, r);
  return report_run(f, dir, r);
}

}  // namespace

int run_evolve(int argc, char** argv) {
  CLI::App app{"Co-evolve the bodies and controllers of modular robots with the tree GA (seed chapter 4).",
               "adam evolve"};
  EvolveFlags f;
  add_search_options(app, f);
  add_robot_options(app, f);
  add_output_options(app, f);

  std::vector<std::string> args = translate_aliases(argc, argv);
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  if (int rc = parse_args(app, static_cast<int>(cargv.size()), cargv.data()); rc >= 0) return rc;

  if (!f.resume.empty()) {
    if (const std::string conflict = resume_conflict(app, f); !conflict.empty())
      return report_error(f.json, conflict, kExitUsage);
  }
  if (f.resume.empty()) {
    try {
      finish_simulation_options(f.s.simulation, f.sim_flags, app);
    } catch (const std::invalid_argument& e) {
      return report_error(f.json, "adam evolve: " + option_message(e.what()), kExitUsage);
    }
  }
  if (f.mpi_options.refuse_without_flag("evolve")) return kExitUsage;
  std::unique_ptr<MpiCommand> mpi;
  if (f.mpi_options.enabled) {
    mpi = std::make_unique<MpiCommand>("evolve", f.mpi_options.timeout_s, f.c.threads);
    if (mpi->worker()) return mpi->serve();
  }
  // A run is always saved: without --out it goes to a new folder under runs/ (rank 0 only).
  f.out_given = !f.out.empty();
  if (f.resume.empty() && !f.out_given) f.out = default_out_folder("evolve");
  const int rc = guarded("evolve", [&] { return evolve(f, app, mpi.get()); }, f.json);
  return mpi ? mpi->finish(rc) : rc;
}

}  // namespace adam::cli
