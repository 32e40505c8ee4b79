// Placement and validation cost for robots of 5 to 300 modules: the FCL broadphase
// (DynamicAABBTree + exact box-box on candidate pairs) against the plain all-pairs loop
// over the same boxes, in the same run. Robots are grown valid and deterministic
// (geometry/detail/random_robot.hpp), as worms and as branched trees; a valid robot is
// the worst case for the gate, which then has to test every pair instead of stopping at
// the first intersection.
//
//   adam_geometry_bench --benchmark_filter='Validate|Place' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <map>
#include <utility>

#include "adam/descriptors.hpp"
#include "adam/placement.hpp"
#include "adam/validation.hpp"
#include "detail/random_robot.hpp"

namespace adam {
namespace {

/// The robot of n modules of one shape (0 worm, 1 branched), grown once per process.
const RobotSpec& robot(int n, int shape) {
  static std::map<std::pair<int, int>, RobotSpec> cache;
  auto it = cache.find({n, shape});
  if (it == cache.end()) {
    const auto s = shape == 0 ? detail::RandomShape::Worm : detail::RandomShape::Branched;
    it = cache.emplace(std::make_pair(n, shape), detail::random_valid_robot(n, 1000 + n, s)).first;
  }
  return it->second;
}

void label(benchmark::State& state, const ValidationReport& r) {
  state.counters["cubes"] = static_cast<double>(2 * robot(state.range(0), state.range(1)).size());
  state.counters["tested_pairs"] = static_cast<double>(r.tested_pairs);
  state.SetLabel(state.range(1) == 0 ? "worm" : "branched");
}

void BM_Place(benchmark::State& state) {
  const RobotSpec& r = robot(state.range(0), state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(place(r));
  state.SetLabel(state.range(1) == 0 ? "worm" : "branched");
}

/// Placement + validation by `check`, everything built afresh.
template <class Check>
void place_and_validate(benchmark::State& state, Check check) {
  const RobotSpec& r = robot(state.range(0), state.range(1));
  ValidationReport rep;
  for (auto _ : state) {
    rep = check(place(r));
    benchmark::DoNotOptimize(rep);
  }
  if (!rep.valid) state.SkipWithError("robot is not valid");
  label(state, rep);
}

/// Placement + broadphase validation (the GA's gate).
void BM_PlaceValidateBroadphase(benchmark::State& state) {
  place_and_validate(state, [](const Placement& p) { return validate(p); });
}

/// Placement + all-pairs validation (the reference loop).
void BM_PlaceValidateAllPairs(benchmark::State& state) {
  place_and_validate(state, [](const Placement& p) { return validate_all_pairs(p); });
}

/// Re-validating new placements of one robot with a kept Validator (the hinge sweep).
void BM_RevalidateKeptValidator(benchmark::State& state) {
  const RobotSpec& r = robot(state.range(0), state.range(1));
  const Placement p = place(r);
  Validator v;
  ValidationReport rep = v.validate(p);
  for (auto _ : state) {
    rep = v.validate(p);
    benchmark::DoNotOptimize(rep);
  }
  label(state, rep);
}

void BM_Descriptors(benchmark::State& state) {
  const RobotSpec& r = robot(state.range(0), state.range(1));
  const Placement p = place(r);
  for (auto _ : state) benchmark::DoNotOptimize(compute_descriptors(r, p));
  state.SetLabel(state.range(1) == 0 ? "worm" : "branched");
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int shape : {0, 1})
    for (int n : {5, 10, 30, 100, 300}) b->Args({n, shape});
  b->ArgNames({"modules", "shape"})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_Place)->Apply(sizes);
BENCHMARK(BM_PlaceValidateBroadphase)->Apply(sizes);
BENCHMARK(BM_PlaceValidateAllPairs)->Apply(sizes);
BENCHMARK(BM_RevalidateKeptValidator)->Apply(sizes);
BENCHMARK(BM_Descriptors)->Apply(sizes);

}  // namespace
}  // namespace adam

BENCHMARK_MAIN();
