// Uniform random search: the baseline every method of the suite must beat.
#include "algorithms/families.hpp"

namespace adam::algorithms {
namespace {

class RandomAlgorithm final : public ContinuousAlgorithm {
 public:
  std::string name() const override { return "random"; }

 protected:
  std::string search(const ContinuousProblem& problem, Evaluator& evaluator, std::uint64_t seed) const override {
    // The start point is the first sample, as for every method. Its robot is the start as
    // given, as the suite has always recorded it here (the others record the start written
    // back from x0, phases wrapped into [-180, 180): the same gait, held-out scores that can
    // differ in the last digits); kept so that random's results stay as they were.
    if (!evaluator.done()) evaluator.evaluate(problem.x0(), problem.start());
    SplitMix64 rng(seed * 0x2545F4914F6CDD1Dull + 1);
    while (!evaluator.done()) evaluator.evaluate(uniform_point(problem, rng));
    return evaluator.spent() ? "BUDGET" : "FORCED_STOP";
  }
};

}  // namespace

std::unique_ptr<ContinuousAlgorithm> make_random(const std::string&) { return std::make_unique<RandomAlgorithm>(); }

}  // namespace adam::algorithms
