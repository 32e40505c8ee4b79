// adam evolve's options as a run's settings (evolve_settings.hpp).
#include "adam/evolve_settings.hpp"

#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include "adam/fitness.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

/// The command line checks these words itself (CLI11's IsMember); adam.evolve relies on this.
void require_one_of(const char* flag, const std::string& value, std::initializer_list<const char*> words) {
  std::string expected;
  for (const char* w : words) {
    if (value == w) return;
    expected += (expected.empty() ? "" : ", ") + std::string(w);
  }
  throw std::invalid_argument(std::string(flag) + ": expected one of " + expected + ", got '" + value + "'");
}

/// "a,b,c" of --bins -> whole numbers.
std::vector<int> parse_bins(const std::string& bins) {
  std::vector<int> out;
  for (const std::string& b : split_list(bins)) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(b, &used);
      if (used != b.size()) throw std::invalid_argument(b);
      out.push_back(v);
    } catch (const std::exception&) {
      throw std::invalid_argument("--bins: expected whole numbers, got '" + b + "'");
    }
  }
  return out;
}

/// The budget, the archive, the operators and the fitness.
void complete_search(RunSettings& s, const EvolveChoices& c) {
  s.generations = c.generations;
  // A budget alone ends the run: no limit on generations unless --generations is given.
  if (c.given.count("--evals") && !c.given.count("--generations")) s.generations = std::numeric_limits<std::int64_t>::max();
  s.threads = c.threads;
  require_one_of("--archive", c.archive, {"grid", "cvt"});
  s.archive.kind = parse_archive_kind(c.archive);
  require_one_of("--mutate", c.mutate, {"all", "children"});
  s.ga.mutate_parents = c.mutate == "all";
  if (!c.features.empty()) s.archive.features = split_list(c.features);
  if (!c.bins.empty()) s.archive.bins = parse_bins(c.bins);
  if (s.archive.kind == ArchiveKind::Cvt && !c.bins.empty()) throw std::invalid_argument("--bins needs --archive grid");
  require_one_of("--invalid", c.invalid, {"random", "retry"});
  s.ga.invalid = parse_invalid_policy(c.invalid);
  for (const std::string& r : c.ranges) set_gene_range(s.ga.operators.ranges, r);
  // A directed task scores progress towards its targets unless told otherwise; progress
  // without a target would score 0 for every robot.
  if (s.simulation.target_distance_m > 0 && !c.given.count("--fitness")) s.fitness = "progress";
  if (s.fitness == "progress" && !(s.simulation.target_distance_m > 0))
    throw std::invalid_argument("--fitness progress needs targets: give --target DISTANCE");
  find_fitness(s.fitness);
  for (const char* flag : {"--refine-evals", "--refine-every", "--refine-top", "--refine-params"})
    if (c.given.count(flag) && !s.refine.enabled()) throw std::invalid_argument(std::string(flag) + " needs --refine ALGO");
}

/// The initial robots: the genes that evolve, their controller, the seed robot.
void complete_robots(RunSettings& s, const EvolveChoices& c) {
  if (!c.evolve.empty()) {
    try {
      s.ga.operators.mask = GeneMask::parameters_only(c.evolve);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--evolve: " + std::string(e.what()));  // the library names no flag
    }
    if (c.from_file.empty()) throw std::invalid_argument("--evolve freezes the structure of a robot: give it with --from FILE");
  }
  if (!c.controller.empty()) {
    if (!c.from_file.empty())
      throw std::invalid_argument("--controller sets the controller of random robots; the --from robot names its "
                                  "own (CONTROLLER in its script)");
    require_one_of("--controller", c.controller, {"sine", "cpg", "neural"});
    s.ga.operators.init.controller = parse_controller_name(c.controller);
  }
  if (!c.from_file.empty()) {
    if (!c.seed_robot) throw std::invalid_argument("--from " + c.from_file + ": no robot given");
    s.ga.seed_robot = c.seed_robot();
    // An invalid robot is refused as check refuses it, before the folder is made.
    PlacementOptions po;
    po.cube_size_m = s.simulation.cube_size_m;
    throw_if_invalid(*s.ga.seed_robot, validate(place(*s.ga.seed_robot, po)));
    s.from_file = c.from_file;
    // Random robots of the run (--invalid random) get the seed's controller too.
    s.ga.operators.init.controller = s.ga.seed_robot->controller();
  }
}

}  // namespace

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string x; std::getline(ss, x, ',');) {
    const std::size_t a = x.find_first_not_of(' '), b = x.find_last_not_of(' ');
    if (a == std::string::npos) throw std::invalid_argument("expected a comma-separated list, got '" + text + "'");
    out.push_back(x.substr(a, b - a + 1));
  }
  return out;
}

void complete_run_settings(RunSettings& s, const EvolveChoices& c) {
  complete_search(s, c);
  complete_robots(s, c);
}

}  // namespace adam
