#include "adam/refine_restarts.hpp"

#include <stdexcept>

#include "adam/rng.hpp"

namespace adam {
namespace {

void put_doubles(wire::Writer& w, const std::vector<double>& v) {
  w.u64(v.size());
  for (double x : v) w.f64(x);
}

std::vector<double> get_doubles(wire::Reader& r, std::size_t limit) {
  const std::uint64_t n = r.u64();
  if (n > limit) throw wire::FormatError("vector of " + std::to_string(n) + " values in a short message");
  std::vector<double> v;
  v.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(r.f64());
  return v;
}

}  // namespace

RobotSpec restart_start(const RobotSpec& robot, const ParameterMap& map, std::uint64_t seed, int k) {
  if (k <= 0) return robot;
  Rng rng(seed + static_cast<std::uint64_t>(k));
  std::vector<double> x;
  for (const ParamSlot& s : map.slots()) x.push_back(rng.uniform(s.lower, s.upper));
  return map.decode(robot, x);
}

RefineResult run_restart(const RestartJob& job, const std::function<void(const RefineEval&)>& on_eval,
                         const std::atomic<bool>* stop) {
  const ParameterMap map(job.robot, parse_tuned_params(job.params), job.modules);
  RefineOptions o = job.options;
  o.seed = job.options.seed + static_cast<std::uint64_t>(job.restart);
  o.on_eval = on_eval;
  o.stop = stop;
  return refine(restart_start(job.robot, map, job.options.seed, job.restart), map, o);
}

std::size_t best_restart(const std::vector<RefineResult>& results) {
  if (results.empty()) throw std::invalid_argument("best_restart: expected at least one result, got none");
  std::size_t best = 0;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].best_fitness > results[best].best_fitness) best = i;
  return best;
}

std::optional<CombinedRestarts> combine_restarts(const std::vector<RefineResult>& results) {
  std::vector<RefineResult> done;
  std::vector<int> index;
  for (std::size_t k = 0; k < results.size(); ++k)
    if (!results[k].trace.empty()) done.push_back(results[k]), index.push_back(static_cast<int>(k));
  if (done.empty()) return std::nullopt;
  CombinedRestarts c;
  const std::size_t best = best_restart(done);
  c.result = done[best];
  c.best = index[best];
  c.finished = done.size();
  int total = 0;
  std::vector<RefineEval> trace;
  for (std::size_t i = 0; i < done.size(); ++i) {
    total += done[i].evaluations;
    for (const RefineEval& e : done[i].trace) trace.push_back(e), c.restart_of.push_back(index[i]);
  }
  c.result.start_fitness = done[0].start_fitness;
  c.result.trace = std::move(trace);
  c.result.evaluations = total;
  return c;
}

wire::Bytes encode_restart(const RestartJob& j) {
  wire::Writer w;
  wire::put(w, j.robot);
  w.str(j.params);
  w.u64(j.modules.size());
  for (const std::string& m : j.modules) w.str(m);
  const RefineOptions& o = j.options;
  w.str(o.algorithm);
  w.str(o.local_algorithm);
  w.i32(o.max_evals);
  w.u64(o.seed);
  w.f64(o.initial_step_rel);
  w.f64(o.penalty);
  wire::put(w, o.simulation);
  w.i32(j.restart);
  return w.take();
}

RestartJob decode_restart(const wire::Bytes& in) {
  wire::Reader r(in);
  RestartJob j;
  j.robot = wire::get_robot(r);
  j.params = r.str();
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw wire::FormatError("restart job: " + std::to_string(n) + " modules in a short message");
  for (std::uint64_t i = 0; i < n; ++i) j.modules.push_back(r.str());
  RefineOptions& o = j.options;
  o.algorithm = r.str();
  o.local_algorithm = r.str();
  o.max_evals = r.i32();
  o.seed = r.u64();
  o.initial_step_rel = r.f64();
  o.penalty = r.f64();
  o.simulation = wire::get_simulation_options(r);
  j.restart = r.i32();
  r.expect_end();
  return j;
}

wire::Bytes encode_refine_result(const RefineResult& x) {
  wire::Writer w;
  wire::put(w, x.best_robot);
  put_doubles(w, x.start_x);
  put_doubles(w, x.best_x);
  w.f64(x.start_fitness);
  w.f64(x.best_fitness);
  w.i32(x.evaluations);
  w.str(x.status);
  w.u64(x.trace.size());
  for (const RefineEval& e : x.trace) {
    w.i32(e.index);
    w.f64(e.fitness);
    w.u8(e.valid ? 1 : 0);
    w.str(e.reason);
    w.f64(e.best);
    put_doubles(w, e.x);
  }
  w.u8(x.best_result ? 1 : 0);
  if (x.best_result) wire::put(w, *x.best_result);
  return w.take();
}

RefineResult decode_refine_result(const wire::Bytes& in) {
  wire::Reader r(in);
  RefineResult x;
  x.best_robot = wire::get_robot(r);
  x.start_x = get_doubles(r, in.size());
  x.best_x = get_doubles(r, in.size());
  x.start_fitness = r.f64();
  x.best_fitness = r.f64();
  x.evaluations = r.i32();
  x.status = r.str();
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw wire::FormatError("refine result: " + std::to_string(n) + " trace rows in a short message");
  for (std::uint64_t i = 0; i < n; ++i) {
    RefineEval e;
    e.index = r.i32();
    e.fitness = r.f64();
    e.valid = r.u8() == 1;
    e.reason = r.str();
    e.best = r.f64();
    e.x = get_doubles(r, in.size());
    x.trace.push_back(std::move(e));
  }
  if (r.u8() == 1) x.best_result = wire::get_sim_result(r);
  r.expect_end();
  return x;
}

mpi::Handler refine_handler(int trial_threads, const std::atomic<bool>* stop) {
  return [trial_threads, stop](const wire::Bytes& in) {
    RestartJob job = decode_restart(in);
    job.options.trial_threads = trial_threads;
    return encode_refine_result(run_restart(job, {}, stop));
  };
}

}  // namespace adam
