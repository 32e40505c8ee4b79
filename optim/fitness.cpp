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
double efficiency(const SimResult& r) { return planar_distance(r) / (r.energy_j + kEfficiencyEnergyFloorJ); }

}  // namespace

const std::vector<FitnessFunction>& fitness_functions() {
  static const std::vector<FitnessFunction> kTable = {
      {"distance", "m", "distance of the head from its start in the plane, sqrt(x^2+y^2) (seed chapter 6)", distance},
      {"forward", "m", "displacement of the head along +x (may be negative)", forward_x},
      {"efficiency", "m/J", "planar distance per unit motor energy, d / (E + 1 J)", efficiency},
  };
  return kTable;
}

const FitnessFunction& find_fitness(const std::string& name) {
  std::string known;
  for (const FitnessFunction& f : fitness_functions()) {
    if (name == f.name) return f;
    known += (known.empty() ? "" : ", ") + std::string(f.name);
  }
  throw std::invalid_argument("unknown fitness function '" + name + "', expected one of " + known);
}

}  // namespace adam
