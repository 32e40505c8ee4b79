// The suite's jobs and records as MPI messages, and the runner that sends them to the farm.
#include "adam/suite_farm.hpp"

#include <string>
#include <vector>

namespace adam::suite {

wire::Bytes encode_job(const SuiteJob& j) {
  wire::Writer w;
  w.str(j.task.name);
  w.str(j.task.script);
  w.str(j.task.params);
  w.f64(j.task.time_s);
  w.f64(j.task.target_distance_m);
  w.str(j.task.terrain);
  w.str(j.method);
  w.u64(j.seed);
  w.i32(j.budget);
  wire::put(w, j.simulation);
  return w.take();
}

/// One run; `stop` ends it within an evaluation (on a worker rank: mpi::job_stop(), set
/// when rank 0 stops and cancels its jobs; the record is then kInterrupted and dropped).
wire::Bytes run_encoded_job(const wire::Bytes& in, const std::atomic<bool>* stop) {
  wire::Reader r(in);
  Task t;
  t.name = r.str();
  t.script = r.str();
  t.params = r.str();
  t.time_s = r.f64();
  t.target_distance_m = r.f64();
  t.terrain = r.str();
  const std::string method = r.str();
  const std::uint64_t seed = r.u64();
  const int budget = r.i32();
  const SimulationOptions simulation = wire::get_simulation_options(r);
  r.expect_end();
  const RunRecord rec = run_one(t, method, seed, budget, simulation, stop);
  wire::Writer w;
  w.str(rec.task);
  w.str(rec.method);
  w.u64(rec.seed);
  w.u64(rec.best.size());
  for (double b : rec.best) w.f64(b);
  w.f64(rec.start_fitness);
  w.f64(rec.wall_s);
  w.str(rec.status);
  w.str(rec.robot);
  w.u64(rec.heldout.size());
  for (const auto& [budget, score] : rec.heldout) {
    w.i32(budget);
    w.f64(score);
  }
  return w.take();
}

RunRecord decode_record(const wire::Bytes& in) {
  wire::Reader r(in);
  RunRecord rec;
  rec.task = r.str();
  rec.method = r.str();
  rec.seed = r.u64();
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw wire::FormatError("suite record: " + std::to_string(n) + " scores in a short message");
  for (std::uint64_t i = 0; i < n; ++i) rec.best.push_back(r.f64());
  rec.start_fitness = r.f64();
  rec.wall_s = r.f64();
  rec.status = r.str();
  rec.robot = r.str();
  const std::uint64_t h = r.u64();
  if (h > in.size()) throw wire::FormatError("suite record: " + std::to_string(h) + " held-out scores in a short message");
  for (std::uint64_t i = 0; i < h; ++i) {
    const int budget = r.i32();
    rec.heldout.emplace_back(budget, r.f64());
  }
  r.expect_end();
  return rec;
}

SuiteRunner farm_runner(mpi::Farm& farm, const std::atomic<bool>* stop) {
  return [&farm, stop](const std::vector<SuiteJob>& jobs, const std::function<void(std::size_t, const RunRecord&)>& done) {
    std::vector<wire::Bytes> payloads;
    std::vector<double> units;
    for (const SuiteJob& j : jobs) {
      payloads.push_back(encode_job(j));
      units.push_back(j.budget);
    }
    farm.run(mpi::kSuiteRunKind, payloads, units, [&](std::size_t i, const wire::Bytes& b) { done(i, decode_record(b)); },
             stop);
  };
}

}  // namespace adam::suite
