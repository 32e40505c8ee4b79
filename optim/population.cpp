#include "adam/population.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_set>

#include "adam/genetic_operators.hpp"
#include "adam/script.hpp"
#include "adam/selection.hpp"

namespace adam {
namespace {

using nlohmann::json;

json counts_json(const InvalidCounts& c) {
  return {{"intersection", c.intersection}, {"too_large", c.too_large}, {"simulation", c.simulation}};
}

InvalidCounts counts_from(const json& j) {
  InvalidCounts c;
  c.intersection = j.at("intersection").get<std::int64_t>();
  c.too_large = j.at("too_large").get<std::int64_t>();
  c.simulation = j.at("simulation").get<std::int64_t>();
  return c;
}

json individual_json(const Individual& ind) {
  return {{"robot", ind.robot.empty() ? std::string() : write_robot(ind.robot)},
          {"evaluated", ind.evaluated},
          {"valid", ind.valid},
          {"fitness", ind.fitness},
          {"distance_m", ind.distance_m},
          {"energy_j", ind.energy_j},
          {"head_end", ind.head_end},
          {"state_hash", ind.state_hash},
          {"born", ind.born},
          {"lineage", ind.lineage}};
}

Individual individual_from(const json& j) {
  Individual ind;
  const std::string text = j.at("robot").get<std::string>();
  ind.robot = text.empty() ? RobotSpec{} : parse_robot(text, "<checkpoint>");
  ind.evaluated = j.at("evaluated").get<bool>();
  ind.valid = j.at("valid").get<bool>();
  ind.fitness = j.at("fitness").get<double>();
  ind.distance_m = j.at("distance_m").get<double>();
  ind.energy_j = j.at("energy_j").get<double>();
  ind.head_end = j.at("head_end").get<std::array<double, 3>>();
  ind.state_hash = j.at("state_hash").get<std::uint64_t>();
  ind.born = j.at("born").get<std::int64_t>();
  ind.lineage = j.value("lineage", std::int64_t{0});  // checkpoints before age-fitness Pareto
  return ind;
}

}  // namespace

std::vector<int> rank_order(const Population& pop) {
  std::vector<double> f;
  std::vector<char> v;
  f.reserve(pop.individuals.size());
  v.reserve(pop.individuals.size());
  for (const Individual& ind : pop.individuals) {
    const bool ok = ind.evaluated && ind.valid && std::isfinite(ind.fitness);
    f.push_back(ok ? ind.fitness : 0.0);
    v.push_back(ok ? 1 : 0);
  }
  return rank_order(f, v);
}

GenerationStats statistics(const Population& pop) {
  GenerationStats s;
  s.generation = pop.generation;
  s.evaluations = pop.evaluations;
  s.invalid = pop.invalid_last;
  const std::size_t n = pop.individuals.size();
  if (n == 0) return s;
  std::vector<double> f;
  f.reserve(n);
  std::unordered_set<std::uint64_t> shapes;
  double modules = 0;
  for (const Individual& ind : pop.individuals) {
    const bool ok = ind.evaluated && ind.valid && std::isfinite(ind.fitness);
    f.push_back(ok ? ind.fitness : 0.0);
    s.valid += ok ? 1 : 0;
    shapes.insert(structure_hash(ind.robot));
    modules += static_cast<double>(ind.robot.size());
  }
  std::sort(f.begin(), f.end());
  s.worst = f.front();
  s.best = f.back();
  double sum = 0;
  for (double x : f) sum += x;  // ascending order: a fixed summation order
  s.mean = sum / static_cast<double>(n);
  s.median = n % 2 ? f[n / 2] : 0.5 * (f[n / 2 - 1] + f[n / 2]);
  s.diversity = static_cast<double>(shapes.size()) / static_cast<double>(n);
  s.mean_modules = modules / static_cast<double>(n);
  return s;
}

std::string population_to_json(const Population& pop) {
  json inds = json::array();
  for (const Individual& ind : pop.individuals) inds.push_back(individual_json(ind));
  json j = {{"seed", pop.seed},
            {"rng_state", pop.rng_state},
            {"generation", pop.generation},
            {"evaluations", pop.evaluations},
            {"name_counter", pop.name_counter},
            {"invalid_total", counts_json(pop.invalid_total)},
            {"invalid_last", counts_json(pop.invalid_last)},
            {"evaluated_last", pop.evaluated_last},
            {"best", individual_json(pop.best)},
            {"best_generation", pop.best_generation},
            {"individuals", inds}};
  if (!pop.refined.empty()) j["refined"] = pop.refined;
  if (!pop.emitters.empty()) j["emitters"] = pop.emitters;
  if (!pop.archive.empty()) {
    json a = json::array();
    for (const Elite& e : pop.archive)
      a.push_back({{"cell", e.cell},
                   {"features", e.features},
                   {"evaluation", e.evaluation},
                   {"curiosity", e.curiosity},
                   {"individual", individual_json(e.individual)}});
    j["archive"] = a;
  }
  return j.dump(1);
}

Population population_from_json(const std::string& text) {
  try {
    const json j = json::parse(text);
    Population pop;
    pop.seed = j.at("seed").get<std::uint64_t>();
    pop.rng_state = j.at("rng_state").get<Rng::State>();
    pop.generation = j.at("generation").get<std::int64_t>();
    pop.evaluations = j.at("evaluations").get<std::int64_t>();
    pop.name_counter = j.at("name_counter").get<std::uint64_t>();
    pop.invalid_total = counts_from(j.at("invalid_total"));
    pop.invalid_last = counts_from(j.at("invalid_last"));
    pop.evaluated_last = j.at("evaluated_last").get<std::int64_t>();
    pop.best = individual_from(j.at("best"));
    pop.best_generation = j.at("best_generation").get<std::int64_t>();
    for (const json& e : j.at("individuals")) pop.individuals.push_back(individual_from(e));
    if (j.contains("refined")) pop.refined = j.at("refined").get<std::vector<std::uint64_t>>();
    if (j.contains("emitters")) pop.emitters = j.at("emitters").get<std::vector<std::int64_t>>();
    if (j.contains("archive"))  // absent: no robot was archived (and every run before archives)
      for (const json& a : j.at("archive")) {
        Elite e;
        e.cell = a.at("cell").get<std::int64_t>();
        e.features = a.at("features").get<std::vector<double>>();
        e.evaluation = a.at("evaluation").get<std::int64_t>();
        e.curiosity = a.value("curiosity", 0.0);  // absent before curiosity selection
        e.individual = individual_from(a.at("individual"));
        pop.archive.push_back(std::move(e));
      }
    return pop;
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("population: malformed checkpoint: ") + e.what());
  }
}

}  // namespace adam
