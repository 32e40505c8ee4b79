// The small GAs the quick optimisation tests run (tests/optim, tests/crash): a few robots a
// generation, so that a run of real or fake evaluations takes well under a second.
#pragma once

#include "adam/tree_ga.hpp"

namespace adam::test {

/// `population` robots, `replace` children a generation, each value mutating with probability
/// 0.05, robots of at most `max_modules` modules.
inline GaSettings small_ga(int population, int replace, int max_modules) {
  GaSettings s;
  s.population_size = population;
  s.replace = replace;
  s.operators.mutation_rate = 0.05;
  s.operators.max_modules = max_modules;
  return s;
}

}  // namespace adam::test
