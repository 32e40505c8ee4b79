#include "adam/fitness.hpp"

#include <cmath>
#include <stdexcept>

namespace adam {
namespace {

double planar_distance(const SimResult& r) {
  return std::hypot(r.head_end[0] - r.head_start[0], r.head_end[1] - r.head_start[1]);
}

double distance(const SimResult& r) { return planar_distance(r); }
double forward_x(const SimResult& r) { return r.head_end[0] - r.head_start[0]; }
// Distance per joule of positive motor work. A robot whose motors do less than the floor of
// work did not walk (it fell, or rolled off its settling pose): it scores 0, never infinity.
double efficiency(const SimResult& r) {
  return r.motor_work_j < kEfficiencyMinWorkJ ? 0.0 : planar_distance(r) / r.motor_work_j;
}

}  // namespace

const std::vector<FitnessFunction>& fitness_functions() {
  static const std::vector<FitnessFunction> kTable = {
      {"distance", "m", "distance of the head from its start in the plane, sqrt(x^2+y^2) (seed chapter 6)", distance},
      {"forward", "m", "displacement of the head along +x (may be negative)", forward_x},
      {"efficiency", "m/J", "planar distance per joule of positive motor work; 0 below 1 J of work", efficiency},
      {"progress", "m", "progress towards the trial's target (--target): its distance at the start minus at the end",
       target_progress},
  };
  return kTable;
}

double score(const FitnessFunction& f, const SimResult& r) {
  // An invalid result scores its fitness, which simulate() set to invalid_fitness(): 0, or
  // with a target the floor below every valid progress.
  if (!r.valid) return r.fitness;
  if (r.trials.empty()) return f.score(r);
  std::vector<double> v;
  v.reserve(r.trials.size());
  for (const SimResult& t : r.trials) v.push_back(t.valid ? f.score(t) : t.fitness);
  return apply_statistic(r.statistic, std::move(v));
}

const FitnessFunction& find_fitness(const std::string& name) {
  std::string known;
  for (const FitnessFunction& f : fitness_functions()) {
    if (name == f.name) return f;
    known += (known.empty() ? "" : ", ") + std::string(f.name);
  }
  throw std::invalid_argument("unknown fitness function '" + name + "', expected one of " + known);
}

FidelityScore fidelity_score(const FitnessFunction& f) {
  FidelityScore by;
  by.trial = f.score;
  by.name = f.name;
  by.unit = f.unit;
  return by;
}

}  // namespace adam
