#include "adam/search_algorithm.hpp"

#include <algorithm>
#include <stdexcept>

#include "detail/search_algorithms.hpp"

namespace adam {

const std::vector<std::string>& search_algorithm_names() {
  static const std::vector<std::string> kNames = {"ga", "random", "map-elites", "afpo"};
  return kNames;
}

const std::vector<std::string>& selection_names() {
  static const std::vector<std::string> kNames = {"uniform", "curiosity", "rank"};
  return kNames;
}

std::string SearchSettings::check() const {
  bool known = false;
  std::string names;
  for (const std::string& n : search_algorithm_names()) {
    known = known || n == algorithm;
    names += (names.empty() ? "" : ", ") + n;
  }
  if (!known) return "algorithm: expected one of " + names + ", got '" + algorithm + "'";
  if (!(crossover_rate >= 0.0 && crossover_rate <= 1.0))
    return "crossover_rate: expected a value in [0, 1], got " + std::to_string(crossover_rate);
  if (emitters < 0) return "emitters: expected 0 or more, got " + std::to_string(emitters);
  if (emitters > 0 && algorithm != "map-elites")
    return "emitters: expected 0 for " + algorithm + " (emitters are map-elites'), got " + std::to_string(emitters);
  const auto& sel = selection_names();
  if (std::find(sel.begin(), sel.end(), selection) == sel.end())
    return "selection: expected uniform, curiosity or rank, got '" + selection + "'";
  return {};
}

std::unique_ptr<SearchAlgorithm> make_search_algorithm(const SearchSettings& search, const GaSettings& ga) {
  if (const std::string e = search.check(); !e.empty()) throw std::invalid_argument(e);
  if (search.algorithm == "random") return std::make_unique<detail::RandomSearch>(ga);
  if (search.algorithm == "map-elites") return std::make_unique<detail::MapElites>(ga, search.crossover_rate, search.selection,
                                                                                   search.emitters);
  if (search.algorithm == "afpo") return std::make_unique<detail::AgeFitnessPareto>(ga, search.crossover_rate);
  return std::make_unique<TreeGA>(ga);
}

}  // namespace adam
