// Fault injection (docs/reliability.md): a NaN injected into a running simulation, a batch
// evaluator (the worker farm) that dies in the middle of a run.
//
// The NaN is injected without any hook in Adam: this test executable defines ODE's
// dBodyCreate, dWorldQuickStep, dWorldStep and dWorldDestroy itself. The linker resolves
// adam_sim's calls (a static library linked into this executable) to these definitions,
// which record the bodies of every world, call the real functions (dlsym RTLD_NEXT) and,
// when armed, overwrite the linear velocity of every body of a chosen world with NaN after
// a chosen step: the real ODE state then holds a NaN, as after a numerical blow-up.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "adam/evaluation.hpp"
#include "adam/evolution_run.hpp"
#include "adam/script.hpp"
#include "optim/run_files.hpp"
#include "optim/small_ga.hpp"
#include "adam/simulation.hpp"

// ---------------------------------------------------------------------------------------
// The injector.

namespace {

struct WorldRecord {
  std::vector<dBodyID> bodies;
  long steps = 0;
  long index = 0;  ///< creation order of the world (1-based), counted by dBodyCreate
  bool poisoned = false;
};

struct Injector {
  std::mutex mutex;
  std::map<dWorldID, WorldRecord> worlds;
  long worlds_seen = 0;
  // Arming (under the mutex): poison worlds after `after_step` steps when they have
  // `bodies` bodies (0: any) and their index is a multiple of `every` (0: never).
  long after_step = 0;
  std::size_t bodies = 0;
  long every = 0;
  long injected = 0;

  void arm(long step, std::size_t body_count, long every_nth) {
    std::lock_guard<std::mutex> lock(mutex);
    after_step = step;
    bodies = body_count;
    every = every_nth;
    injected = 0;
  }
  void disarm() { arm(0, 0, 0); }
  long injections() {
    std::lock_guard<std::mutex> lock(mutex);
    return injected;
  }
};

Injector& injector() {
  static Injector i;
  return i;
}

template <class Fn>
Fn real(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) std::abort();
  return reinterpret_cast<Fn>(f);
}

void after_step(dWorldID w) {
  Injector& in = injector();
  std::lock_guard<std::mutex> lock(in.mutex);
  auto it = in.worlds.find(w);
  if (it == in.worlds.end()) return;
  WorldRecord& r = it->second;
  ++r.steps;
  if (in.every == 0 || r.poisoned || r.steps != in.after_step || r.index % in.every != 0) return;
  if (in.bodies != 0 && r.bodies.size() != in.bodies) return;
  const dReal nan = std::numeric_limits<dReal>::quiet_NaN();
  for (dBodyID b : r.bodies) dBodySetLinearVel(b, nan, nan, nan);
  r.poisoned = true;
  ++in.injected;
}

}  // namespace

extern "C" {

dBodyID dBodyCreate(dWorldID w) {
  static const auto f = real<dBodyID (*)(dWorldID)>("dBodyCreate");
  dBodyID b = f(w);
  Injector& in = injector();
  std::lock_guard<std::mutex> lock(in.mutex);
  auto [it, fresh] = in.worlds.try_emplace(w);
  if (fresh) it->second.index = ++in.worlds_seen;
  it->second.bodies.push_back(b);
  return b;
}

int dWorldQuickStep(dWorldID w, dReal stepsize) {
  static const auto f = real<int (*)(dWorldID, dReal)>("dWorldQuickStep");
  const int ok = f(w, stepsize);
  after_step(w);
  return ok;
}

int dWorldStep(dWorldID w, dReal stepsize) {
  static const auto f = real<int (*)(dWorldID, dReal)>("dWorldStep");
  const int ok = f(w, stepsize);
  after_step(w);
  return ok;
}

void dWorldDestroy(dWorldID w) {
  static const auto f = real<void (*)(dWorldID)>("dWorldDestroy");
  {
    Injector& in = injector();
    std::lock_guard<std::mutex> lock(in.mutex);
    in.worlds.erase(w);
  }
  f(w);
}

}  // extern "C"

// ---------------------------------------------------------------------------------------

namespace adam {
namespace {

namespace fs = std::filesystem;

RobotSpec data_robot(const std::string& name) { return load_robot(std::string(ADAM_DATA_DIR) + "/" + name); }

class FaultInjection : public testing::Test {
 protected:
  void TearDown() override { injector().disarm(); }
};

TEST_F(FaultInjection, NanInARunningSimulationStopsItCleanlyAndIsReported) {
  const RobotSpec robot = data_robot("quadruped.adam");
  SimulationOptions o = default_simulation_options();
  o.time_s = 1.0;
  o.trials = 1;  // one world per evaluation, so that "the world at step N" is one run
  const SimResult clean = simulate(robot, o);
  ASSERT_TRUE(clean.valid) << clean.reason;

  injector().arm(/*step=*/30, /*bodies=*/0, /*every=*/1);
  SimResult r;
  ASSERT_NO_THROW(r = simulate(robot, o));
  EXPECT_EQ(injector().injections(), 1);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
  EXPECT_EQ(r.steps, 30) << "the guard stops the run at the step that produced the NaN";
  EXPECT_EQ(r.fitness, 0.0) << "an invalid run is never scored";
  EXPECT_TRUE(std::isfinite(r.fitness));

  // The same through the Stepper::Exact path.
  o.stepper = Stepper::Exact;
  injector().arm(5, 0, 1);
  r = simulate(robot, o);
  EXPECT_EQ(injector().injections(), 1);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.steps, 5);
}

TEST_F(FaultInjection, NanInOneEvaluationOfABatchLeavesTheOthersUntouched) {
  // Eight robots of different body counts; only the one with the poisoned count blows up.
  std::vector<RobotSpec> robots;
  for (const char* f : {"quadruped.adam", "snake.adam", "worm.adam", "elastic.adam", "ha_hb.adam",
                        "quadruped_phases.adam", "limb_on_chain.adam", "rigid_30.adam"})
    robots.push_back(data_robot(f));
  SimulationOptions o = default_simulation_options();
  o.time_s = 0.5;
  o.trials = 1;  // one world per evaluation: the poisoned body count hits one run
  const std::vector<SimResult> clean = evaluate_many(robots, o, 2);

  // Body counts: pick one that exactly one robot has.
  std::map<int, int> count_of_bodies;
  for (const SimResult& r : clean) ++count_of_bodies[r.bodies];
  int victim = -1;
  for (std::size_t i = 0; i < clean.size(); ++i)
    if (count_of_bodies[clean[i].bodies] == 1 && clean[i].valid) {
      victim = static_cast<int>(i);
      break;
    }
  ASSERT_GE(victim, 0) << "no robot with a unique body count";

  injector().arm(10, static_cast<std::size_t>(clean[victim].bodies), 1);
  const std::vector<SimResult> hit = evaluate_many(robots, o, 2);
  EXPECT_EQ(injector().injections(), 1);
  ASSERT_EQ(hit.size(), clean.size());
  for (std::size_t i = 0; i < hit.size(); ++i) {
    SCOPED_TRACE(i);
    if (static_cast<int>(i) == victim) {
      EXPECT_FALSE(hit[i].valid);
      EXPECT_NE(hit[i].reason.find("non-finite"), std::string::npos) << hit[i].reason;
    } else {
      EXPECT_EQ(hit[i].valid, clean[i].valid);
      EXPECT_EQ(hit[i].state_hash, clean[i].state_hash) << "a NaN in one world changed another";
      EXPECT_EQ(hit[i].fitness, clean[i].fitness);
    }
  }
}

RunSettings small_run() {
  RunSettings s;
  s.ga = test::small_ga(12, 3, 12);
  s.simulation.time_s = 0.5;
  s.simulation.trials = 1;  // one world per evaluation ("every 4th world" counts evaluations)
  s.generations = 12;
  s.seed = 5;
  s.threads = 1;  // worlds are created in a fixed order, so "every 4th world" is reproducible
  return s;
}

TEST_F(FaultInjection, EvolutionRunCountsInjectedNansAndGoesOn) {
  const RunSettings s = small_run();
  RunControl c;
  c.out_dir = test::fresh_dir("fault_nan_run").string();
  injector().arm(/*step=*/3, /*bodies=*/0, /*every=*/4);
  RunResult r;
  ASSERT_NO_THROW(r = run_evolution(s, c));
  const long injected = injector().injections();
  injector().disarm();
  ASSERT_GT(injected, 0);
  EXPECT_FALSE(r.interrupted);
  ASSERT_EQ(r.rows.size(), static_cast<std::size_t>(s.generations + 1)) << "a row per generation";
  std::int64_t invalid_simulation = 0;
  for (const GenerationStats& g : r.rows) {
    invalid_simulation += g.invalid.simulation;
    EXPECT_TRUE(std::isfinite(g.best) && std::isfinite(g.mean) && std::isfinite(g.worst));
  }
  // Poisoned evaluations are counted. (Not every poisoned world is one: the held-out re-check
  // of each new best and the final fidelity check build worlds of their own.)
  EXPECT_GT(invalid_simulation, 0);
  std::printf("injected %ld NaNs, log counts %lld invalid simulations in %zu rows\n", injected,
              static_cast<long long>(invalid_simulation), r.rows.size());
  for (const Individual& ind : r.population.individuals) EXPECT_TRUE(std::isfinite(ind.fitness));
  // Everything is on disk: the log has every row, no NaN anywhere, the run can be resumed.
  const std::string log = test::read_text(fs::path(c.out_dir) / "log.csv");
  EXPECT_EQ(log.find("nan"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(c.out_dir) / "best.adam"));
  EXPECT_NO_THROW(load_robot((fs::path(c.out_dir) / "best.adam").string()));
  EXPECT_NO_THROW(resume_evolution(c.out_dir, s.generations + 2, std::nullopt, RunControl{}));
}

TEST_F(FaultInjection, EvaluatorDyingMidRunLosesNothingAndResumeMatches) {
  const RunSettings s = small_run();
  // Uninterrupted reference.
  RunControl ref;
  ref.out_dir = test::fresh_dir("fault_farm_ref").string();
  const RunResult reference = run_evolution(s, ref);

  // The same run whose evaluation farm dies at its 6th batch (generation 5).
  RunControl c;
  c.out_dir = test::fresh_dir("fault_farm_dies").string();
  SimulationOptions o = s.simulation;
  int batches = 0;
  c.evaluator = [&](const std::vector<RobotSpec>& robots) {
    if (++batches == 6) throw std::runtime_error("worker died (injected)");
    return evaluate_many(robots, o, s.threads);
  };
  EXPECT_THROW(run_evolution(s, c), std::runtime_error);
  const fs::path dir = c.out_dir;
  ASSERT_TRUE(fs::exists(dir / "checkpoint.json")) << "the generations before the failure are on disk";
  const std::string partial = test::log_without_wall_time(dir);
  EXPECT_EQ(partial, test::log_without_wall_time(ref.out_dir).substr(0, partial.size()))
      << "the rows written before the failure are the reference's";

  // Resumed with a working farm: the same result as never failing.
  const RunResult resumed = resume_evolution(dir.string(), std::nullopt, std::nullopt, RunControl{});
  EXPECT_EQ(resumed.population.individuals, reference.population.individuals);
  EXPECT_EQ(test::log_without_wall_time(dir), test::log_without_wall_time(ref.out_dir));
  EXPECT_EQ(test::read_text(dir / "best.adam"), test::read_text(fs::path(ref.out_dir) / "best.adam"));
}

}  // namespace
}  // namespace adam
